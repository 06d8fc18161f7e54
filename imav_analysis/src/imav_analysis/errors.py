"""The one exception the tool reports as bad input (exit code 2) instead of a traceback."""


class InputError(Exception):
    """A bag, configuration file or option the analysis cannot use; the message says why."""
