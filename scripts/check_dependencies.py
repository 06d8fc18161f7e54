"""The work of scripts/check_dependencies.sh (see its header comment and docs/dependencies.md).

Collects what the built stack and the repository's scripts need at run time -- shared libraries
(ldd), Python modules (ast + importlib's path finder, no module is imported) and command-line tools
(shell, Python, launch and CMake call sites) -- maps each to the Debian package that owns it
(dpkg -S), and checks that package is installed on a bare Debian 12 root by
scripts/debian-packages.txt: listed, pulled in by a listed package (Depends/Pre-Depends), or part of
debootstrap's minbase. Read-only: it installs nothing and changes nothing outside --save-items.
"""
import argparse
import ast
import collections
import concurrent.futures
import importlib.machinery
import json
import os
import re
import shlex
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

# Searched for tools in this order: env.sh puts /usr/bin first; sbin for ip, nft, debootstrap...
TOOL_DIRS = ["/usr/bin", "/bin", "/usr/sbin", "/sbin", "/usr/local/bin", "/usr/local/sbin"]
# In a `debootstrap --variant=minbase bookworm` root besides Priority: required / Essential: yes.
MINBASE_EXTRA = ["apt", "debian-archive-keyring", "gpgv", "usr-is-merged"]
APT_DEPENDS = ["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts",
               "--no-breaks", "--no-replaces", "--no-enhances"]

SHELL_KEYWORDS = {"if", "then", "else", "elif", "fi", "case", "esac", "for", "select", "while", "until", "do",
                  "done", "in", "function", "time", "{", "}", "!", "[[", "]]", "coproc"}
# Prefix commands: their own options, then a command they run. Per tool: (options taking a value,
# positional arguments before the command, options after which no command follows).
WRAPPERS = {
    "sudo": ({"-u", "-g", "-C", "-D", "-h", "-p", "-r", "-t", "-U", "-T", "--user", "--group", "--chdir",
              "--prompt", "--host", "--role", "--type", "--other-user", "--command-timeout"}, 0,
             {"-l", "-v", "-k", "-K", "-V", "-e", "--list", "--validate", "--edit"}),
    "env": ({"-u", "-C", "--unset", "--chdir"}, 0, set()),
    "timeout": ({"-s", "-k", "--signal", "--kill-after"}, 1, set()),
    "taskset": (set(), 1, {"-p", "--pid"}),
    "nice": ({"-n", "--adjustment"}, 0, set()),
    "ionice": ({"-c", "-n", "--class", "--classdata"}, 0, {"-p", "-P", "-u", "--pid", "--pgid", "--uid"}),
    "chrt": (set(), 1, {"-p", "--pid"}),
    "nohup": (set(), 0, set()),
    "setsid": (set(), 0, set()),
    "stdbuf": ({"-i", "-o", "-e", "--input", "--output", "--error"}, 0, set()),
    "nsenter": ({"-t", "--target", "-S", "--setuid", "-G", "--setgid"}, 0, set()),
    "unshare": ({"-S", "-G", "-R", "-w", "--propagation", "--setgroups", "--setuid", "--setgid", "--root",
                 "--wd", "--map-user", "--map-group", "--map-users", "--map-groups", "--monotonic",
                 "--boottime"}, 0, set()),
    "chroot": ({"--userspec", "--groups"}, 1, set()),
    "flock": ({"-w", "-E", "--timeout", "--conflict-exit-code"}, 1, set()),
    "xargs": ({"-a", "-d", "-E", "-I", "-L", "-n", "-P", "-s", "--arg-file", "--delimiter", "--max-args",
               "--max-procs", "--max-lines", "--max-chars", "--replace", "--process-slot-var"}, 0, set()),
    "time": ({"-o", "-f", "--output", "--format"}, 0, set()),
    "catchsegv": (set(), 0, set()),
}
SHELLS = {"sh", "bash", "dash"}
PYTHON_RE = re.compile(r"^python3(\.\d+)?$")
SUBPROCESS_FUNCS = {"run", "call", "check_call", "check_output", "Popen", "getoutput", "getstatusoutput"}
SHELL_STRING_FUNCS = {"os.system", "os.popen", "subprocess.getoutput", "subprocess.getstatusoutput",
                      "asyncio.create_subprocess_shell"}
# CMake test macros that run a tool (the tests run_tests.sh runs): macro -> (ROS package, tool).
CMAKE_MACROS = {"add_rostest": (None, "rostest"), "add_rostest_gtest": (None, "rostest"),
                "roslaunch_add_file_check": ("roslaunch", "roslaunch-check")}
# Python trees of every file read: child -> parent node, and module-level NAME = value assignments.
PARENTS = {}
MODULE_DEFS = {}
TOOL_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$")
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[[^]]*\])?\+?=")


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


class Items:
    """What the stack needs, by kind: name -> {"path" or "ros", "users": [where]}."""

    KINDS = ("library", "python module", "tool")

    def __init__(self):
        self.found = {k: {} for k in self.KINDS}
        self.unresolved = {k: {} for k in self.KINDS}  # name -> (why, [users])

    def add(self, kind, name, path, user):
        entry = self.found[kind].setdefault(name, {"path": path, "users": []})
        if user not in entry["users"]:
            entry["users"].append(user)

    def missing(self, kind, name, why, user):
        entry = self.unresolved[kind].setdefault(name, [why, []])
        if user not in entry[1]:
            entry[1].append(user)


# ---------------------------------------------------------------------------------------------
# Shell: a lexer good enough for bash scripts (quotes, $(...), backticks, ${...}, heredocs,
# redirections, case patterns, [[ ]], arithmetic) and a parser that yields the command words.

class Word:
    __slots__ = ("text", "raw", "expanded", "pure_var", "line")

    def __init__(self, text, raw, expanded, pure_var, line):
        self.text, self.raw, self.expanded, self.pure_var, self.line = text, raw, expanded, pure_var, line

    @classmethod
    def literal(cls, text, line=0):
        return cls(text, text, False, False, line)

    @classmethod
    def unknown(cls, line=0):
        """A word known only at run time (a Python variable): ends the search for a command."""
        return cls("", "?", True, False, line)


class Op:
    __slots__ = ("op", "line", "body")

    def __init__(self, op, line):
        self.op, self.line, self.body = op, line, None


REDIRECTS = {"<", ">", ">>", "<&", ">&", "<>", ">|", "&>", "&>>", "<<", "<<-", "<<<"}
SEPARATORS = {";", "&", "|", "&&", "||", "|&", "\n", "(", ")", ";;", ";&", ";;&"}


class ShellLexer:
    def __init__(self, text, on_substitution):
        self.s = text
        self.n = len(text)
        self.line = 1
        self.on_sub = on_substitution  # called with (shell text, line) of every $(...), `...`, <(...)

    def _count(self, a, b):
        self.line += self.s.count("\n", a, b)

    def lex(self, i=0, stop_at_paren=False):
        """Tokens from i; with stop_at_paren, up to the ')' closing a $( or <( (returns its index)."""
        s, n = self.s, self.n
        toks, depth, pending_heredocs = [], 0, []
        while i < n:
            c = s[i]
            if c in " \t":
                i += 1
            elif c == "\\" and i + 1 < n and s[i + 1] == "\n":
                i += 2
                self.line += 1
            elif c == "#":
                while i < n and s[i] != "\n":
                    i += 1
            elif c == "\n":
                toks.append(Op("\n", self.line))
                i += 1
                self.line += 1
                for op, delim, strip in pending_heredocs:
                    i = self._heredoc(i, op, delim, strip)
                pending_heredocs = []
            elif c == ")" and stop_at_paren and depth == 0:
                return toks, i
            elif s.startswith("((", i) and (not toks or isinstance(toks[-1], Op) or toks[-1].raw in SHELL_KEYWORDS):
                j = self._skip_parens(i + 1)  # an arithmetic command
                self._count(i, j)
                toks.append(Word.literal("((", self.line))
                i = j
            elif c in "<>" and i + 1 < n and s[i + 1] == "(":
                j = self._substitution(i + 2)  # process substitution: a word
                toks.append(Word("<(...)", s[i:j], True, False, self.line))
                i = j
            elif c in ";&|()<>":
                op = c
                for cand in (";;&", "&>>", "<<<", "<<-", ";;", ";&", "&&", "||", "|&", ">>", "<&", ">&", "<>",
                             ">|", "&>", "<<"):
                    if s.startswith(cand, i):
                        op = cand
                        break
                i += len(op)
                if op == "(":
                    depth += 1
                elif op == ")":
                    depth -= 1
                tok = Op(op, self.line)
                toks.append(tok)
                if op in ("<<", "<<-"):
                    while i < n and s[i] in " \t":
                        i += 1
                    word, i = self._word(i)
                    toks.append(word)
                    quoted = any(q in word.raw for q in "'\"\\")
                    pending_heredocs.append((tok, (word.text, quoted), op == "<<-"))
            else:
                if c.isdigit():  # 2>&1, 3<file: the fd belongs to the redirection
                    j = i
                    while j < n and s[j].isdigit():
                        j += 1
                    if j < n and s[j] in "<>" and not (j + 1 < n and s[j + 1] == "("):
                        i = j
                        continue
                word, i = self._word(i)
                toks.append(word)
        return toks, i

    def _heredoc(self, i, op, delim, strip):
        text, quoted = delim
        body, first_line = [], self.line
        while i < self.n:
            j = self.s.find("\n", i)
            j = self.n if j < 0 else j
            line = self.s[i:j]
            self.line += 1
            i = j + 1
            if (line.lstrip("\t") if strip else line) == text:
                break
            body.append(line)
        op.body = "\n".join(body)
        if not quoted:
            for m in re.finditer(r"\$\((?!\()", op.body):
                sub = ShellLexer(op.body, lambda body, line: self.on_sub(body, first_line + line - 1))
                sub.line = 1 + op.body.count("\n", 0, m.start())
                sub._substitution(m.end())
        return i

    def _skip_parens(self, i):
        """From just after an opening '(', the index after its matching ')' (no quote handling)."""
        depth = 1
        while i < self.n and depth:
            depth += {"(": 1, ")": -1}.get(self.s[i], 0)
            i += 1
        return i

    def _substitution(self, i):
        """Lexes a command substitution's body from i (just after '$(') and reports it."""
        line = self.line
        start = i
        _, j = self.lex(i, stop_at_paren=True)
        self.on_sub(self.s[start:j], line)
        return j + 1

    def _dollar(self, i):
        """At s[i] == '$': returns (end, is_expansion, literal text)."""
        s, n = self.s, self.n
        if s.startswith("$((", i):
            j = self._skip_parens(i + 2)
            if j < n and s[j] == ")":
                j += 1
            self._count(i, j)
            return j, True, None
        if s.startswith("$(", i):
            return self._substitution(i + 2), True, None
        if s.startswith("${", i):
            j, depth = i + 2, 1
            while j < n and depth:
                if s.startswith("$(", j) and not s.startswith("$((", j):
                    j = self._substitution(j + 2)
                    continue
                if s[j] == "\\":
                    j += 2
                    continue
                depth += {"{": 1, "}": -1}.get(s[j], 0)
                j += 1
            self._count(i, j)
            return j, True, None
        if s.startswith("$'", i):
            j = i + 2
            while j < n and s[j] != "'":
                j += 2 if s[j] == "\\" else 1
            return j + 1, False, s[i + 2:j]
        m = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*|[0-9@*#?$!-])").match(s, i)
        if m:
            return m.end(), True, None
        return i + 1, False, "$"

    def _backtick(self, i):
        j = i + 1
        while j < self.n and self.s[j] != "`":
            j += 2 if self.s[j] == "\\" else 1
        line = self.line
        self._count(i, j)
        self.on_sub(self.s[i + 1:j].replace("\\`", "`"), line)
        return j + 1

    def _word(self, i):
        s, n = self.s, self.n
        start, line = i, self.line
        text, expanded, parts = [], False, 0
        while i < n:
            c = s[i]
            if c in " \t\n;&|()<>":
                if c == "(" and ASSIGNMENT.match("".join(text)) and "".join(text).endswith("="):
                    j = self._skip_parens(i + 1)  # an array assignment
                    self._count(i, j)
                    text.append(s[i:j])
                    i = j
                    continue
                break
            parts += 1
            if c == "\\":
                if i + 1 < n and s[i + 1] == "\n":
                    i += 2
                    self.line += 1
                    continue
                text.append(s[i + 1:i + 2])
                i += 2
            elif c == "'":
                j = s.find("'", i + 1)
                j = n if j < 0 else j
                text.append(s[i + 1:j])
                self._count(i, j)
                i = j + 1
            elif c == '"':
                i += 1
                while i < n and s[i] != '"':
                    if s[i] == "\\" and i + 1 < n:
                        text.append(s[i + 1])
                        if s[i + 1] == "\n":
                            self.line += 1
                        i += 2
                    elif s[i] == "$":
                        i, exp, lit = self._dollar(i)
                        expanded |= exp
                        text.append("$" if exp else lit)
                    elif s[i] == "`":
                        i = self._backtick(i)
                        expanded = True
                        text.append("$")
                    else:
                        if s[i] == "\n":
                            self.line += 1
                        text.append(s[i])
                        i += 1
                i += 1
            elif c == "$":
                i, exp, lit = self._dollar(i)
                expanded |= exp
                text.append("$" if exp else lit)
            elif c == "`":
                i = self._backtick(i)
                expanded = True
                text.append("$")
            else:
                text.append(c)
                i += 1
        raw = s[start:i]
        joined = "".join(text)
        pure_var = expanded and joined == "$"
        return Word(joined, raw, expanded, pure_var, line), i


class ShellScanner:
    """Reports the commands a shell script (or a command line) calls."""

    def __init__(self, checker, source):
        self.checker = checker
        self.source = source  # "path" for messages

    def scan(self, text, line0=0):
        subs = []
        lexer = ShellLexer(text, lambda body, line: subs.append((body, line)))
        toks, _ = lexer.lex()
        self._parse(toks, line0)
        for body, line in subs:
            self.scan(body, line0 + line - 1)

    def _parse(self, toks, line0):
        i, n = 0, len(toks)
        cmd_pos = True
        case_depth = 0
        pattern_mode = False
        while i < n:
            t = toks[i]
            if pattern_mode:  # case patterns up to ')'
                if isinstance(t, Word) and t.text == "esac":
                    pattern_mode = False
                    case_depth -= 1
                    cmd_pos = False
                elif isinstance(t, Op) and t.op == ")":
                    pattern_mode = False
                    cmd_pos = True
                i += 1
                continue
            if isinstance(t, Op):
                if t.op in (";;", ";&", ";;&") and case_depth:
                    pattern_mode = True
                elif t.op in REDIRECTS:
                    i += 2  # and its target
                    continue
                cmd_pos = t.op in SEPARATORS
                i += 1
                continue
            if not cmd_pos:
                i += 1
                continue
            w = t.text if not t.expanded else None
            if w in SHELL_KEYWORDS and not t.raw.startswith(("'", '"')):
                i += 1
                if w in ("for", "select"):
                    while i < n and not (isinstance(toks[i], Word) and toks[i].text == "do"
                                         and isinstance(toks[i - 1], Op)):
                        i += 1
                    i += 1
                elif w == "case":
                    while i < n and not (isinstance(toks[i], Word) and toks[i].text == "in"):
                        i += 1
                    i += 1
                    case_depth += 1
                    pattern_mode = True
                elif w == "[[":
                    while i < n and not (isinstance(toks[i], Word) and toks[i].text == "]]"):
                        i += 1
                    i += 1
                    cmd_pos = False
                elif w == "function":
                    if i < n and isinstance(toks[i], Word):
                        self.checker.shell_functions.add(toks[i].text)
                    i += 1
                    while i < n and isinstance(toks[i], Op) and toks[i].op in "()":
                        i += 1
                elif w in ("}", "fi", "done", "esac", "]]"):
                    if w == "esac":
                        case_depth -= 1
                    cmd_pos = False
                elif w == "time":
                    if i < n and isinstance(toks[i], Word) and toks[i].text == "-p":
                        i += 1
                continue
            if w == "((":
                i += 1
                cmd_pos = False
                continue
            if (i + 2 < n and isinstance(toks[i + 1], Op) and toks[i + 1].op == "(" and isinstance(toks[i + 2], Op)
                    and toks[i + 2].op == ")"):
                self.checker.shell_functions.add(t.text)  # name() { ...; }
                i += 3
                continue
            if t.raw == "((" and not t.expanded:  # arithmetic after a keyword (while ((...)))
                i += 1
                cmd_pos = False
                continue
            # A simple command: its words up to a separator; redirections and their targets dropped.
            words, heredocs = [], []
            while i < n:
                t = toks[i]
                if isinstance(t, Op):
                    if t.op in REDIRECTS:
                        if t.op in ("<<", "<<-"):
                            heredocs.append(t)
                        i += 2
                        continue
                    break
                words.append(t)
                i += 1
            cmd_pos = False
            while words and ASSIGNMENT.match(words[0].raw):
                words.pop(0)
            if words:
                self.command(words, line0, heredocs)

    def command(self, words, line0=0, heredocs=()):
        """One command line, as words: reports its command and whatever it runs in turn."""
        checker = self.checker
        if words and words[0].pure_var and words[0].raw in ('"$@"', "$@", '"${@}"'):
            checker.arg_runners.add(os.path.basename(self.source.split(":")[0]))  # runs its arguments
        while words and words[0].pure_var:  # `$sudo apt-get ...`: the variable may be empty or a prefix
            checker.note_ignored(words[0].raw, "%s:%d" % (self.source, line0 + words[0].line),
                                 "a variable as the command: the next word is taken as one too")
            words = words[1:]
        while words and ASSIGNMENT.match(words[0].raw):
            words = words[1:]
        if not words:
            return
        w0 = words[0]
        where = "%s:%d" % (self.source, line0 + w0.line) if w0.line else self.source
        if w0.expanded:
            if os.path.basename(w0.text) in checker.arg_runners:  # "$IMAV_ROOT/scripts/isolated.sh" CMD...
                self.command(words[1:], line0)
                return
            checker.note_ignored(w0.raw, where, "known only at run time (a variable; our own files)")
            return
        name, args = w0.text, words[1:]
        literal = [a.text if not a.expanded else None for a in args]
        if name in checker.builtins or name in checker.shell_functions:
            if name == "exec":
                k = 0
                while k < len(args) and literal[k] in ("-c", "-l"):
                    k += 1
                if k < len(args) and literal[k] == "-a":
                    k += 2
                self.command(args[k:], line0)
            elif name in ("command", "builtin"):
                if args and literal[0] in ("-v", "-V"):
                    return
                self.command([a for a in args if a.text != "-p"], line0)
            elif name == "eval" and all(x is not None for x in literal):
                self.scan(" ".join(literal), line0 + w0.line - 1)
            return
        base = os.path.basename(name)
        if base in checker.arg_runners and ("/" in name or name in checker.own_names):
            self.command(args, line0)  # our own wrapper: what it runs
            return
        checker.tool(name, where)
        if base in WRAPPERS:
            self.command(self._after_options(base, args), line0)
        elif base in SHELLS:
            for k, a in enumerate(literal[:-1]):
                if a is not None and a.startswith("-") and "c" in a and not a.startswith("--"):
                    if literal[k + 1] is not None:
                        self.scan(literal[k + 1], line0 + w0.line - 1)
                    break
        elif PYTHON_RE.match(base):
            for k, a in enumerate(literal):
                if a == "-c" and k + 1 < len(literal) and literal[k + 1] is not None:
                    checker.scan_python_source(literal[k + 1], where + " (python -c)", None)
                    break
                if a == "-m" and k + 1 < len(literal) and literal[k + 1] is not None:
                    checker.python_module(literal[k + 1], where + " (python -m)", None)
                    break
                if a is None or a == "-" or not a.startswith("-"):
                    break  # the script: the rest are its arguments
            if "-" in literal:
                for h in heredocs:
                    if h.body is not None:
                        checker.scan_python_source(h.body, where + " (heredoc)", None)
        elif base == "rosrun" and len(literal) >= 2 and literal[0] and literal[1]:
            checker.ros_node(literal[0], literal[1], where)
        elif base == "find":
            for k, a in enumerate(literal):
                if a in ("-exec", "-execdir", "-ok", "-okdir"):
                    end = k + 1
                    while end < len(literal) and literal[end] not in (";", "+"):
                        end += 1
                    self.command(args[k + 1:end], line0)
        elif base == "ip" and literal[:2] == ["netns", "exec"]:
            self.command(args[3:], line0)
        elif base == "flock" and "-c" in literal:
            k = literal.index("-c")
            if k + 1 < len(literal) and literal[k + 1] is not None:
                self.scan(literal[k + 1], line0 + w0.line - 1)

    @staticmethod
    def _after_options(base, args):
        with_value, positional, no_command = WRAPPERS[base]
        k = 0
        while k < len(args):
            a = args[k]
            t = a.text if not a.expanded else ""
            if t == "--":
                k += 1
                break
            if t in no_command:
                return []
            if t.startswith("-") and len(t) > 1 and not a.expanded:
                if t == "-S" and base == "env":  # env -S 'cmd args': one string, split
                    return [Word.literal(x, a.line) for x in shlex.split(args[k + 1].text)] if k + 1 < len(args) else []
                k += 2 if (t in with_value and "=" not in t) else 1
                continue
            if base in ("sudo", "env") and ASSIGNMENT.match(a.raw):
                k += 1
                continue
            break
        return args[k + positional:]


# ---------------------------------------------------------------------------------------------

class Checker:
    def __init__(self, repo, build, verbose):
        self.repo = os.path.realpath(repo)
        self.build = os.path.realpath(build)
        self.devel = os.path.join(self.build, "devel")
        self.devel_py = os.path.join(self.devel, "lib", "python3", "dist-packages")
        self.verbose = verbose
        self.items = Items()
        self.ignored = []  # (word, where, why), shown with --verbose
        self.shell_functions = set()
        self.arg_runners = set()  # our scripts that run their arguments as a command (isolated.sh)
        self.builtins = set(run(["bash", "-c", "compgen -b"]).stdout.split())
        self.tracked = run(["git", "-C", self.repo, "ls-files", "-z"]).stdout.split("\0")
        self.tracked = [f for f in self.tracked if f and os.path.isfile(os.path.join(self.repo, f))]
        # Our own commands: tracked executables and what the build made.
        self.own_names = {os.path.basename(f) for f in self.tracked if os.access(os.path.join(self.repo, f), os.X_OK)}
        self.own_ros_packages = set()
        for f in self.tracked:
            if os.path.basename(f) == "package.xml":
                try:
                    self.own_ros_packages.add(ET.parse(os.path.join(self.repo, f)).getroot().findtext("name").strip())
                except (ET.ParseError, AttributeError):
                    pass
        for d in (os.path.join(self.devel, "lib"), os.path.join(self.devel, "bin")):
            for root, _, files in os.walk(d):
                self.own_names.update(files)
        # The repository's Python roots: the folder above each top-level package (imav_analysis/src).
        roots = set()
        for f in self.tracked:
            if os.path.basename(f) == "__init__.py":
                pkg = os.path.dirname(os.path.join(self.repo, f))
                while os.path.isfile(os.path.join(os.path.dirname(pkg), "__init__.py")):
                    pkg = os.path.dirname(pkg)
                roots.add(os.path.dirname(pkg))
        self.py_roots = sorted(roots) + [self.devel_py]
        self.base_path = [p for p in sys.path[1:] if p and os.path.realpath(p) != self.repo]
        self.py_done = set()  # files scanned
        self.py_queue = []
        self.py_via = {}  # file -> where it was imported first
        self.py_templates = {}  # file -> its command helpers (command_templates)
        self.ros_prefixes = [p for p in os.environ.get("CMAKE_PREFIX_PATH", "").split(":") if p] + ["/usr"]

    # -- where things come from ------------------------------------------------------------------
    def ours(self, path):
        p = os.path.realpath(path)
        return p == self.repo or p.startswith(self.repo + os.sep) or p.startswith(self.build + os.sep)

    def rel(self, path):
        p = os.path.realpath(path)
        for base, label in ((self.build, "$IMAV_BUILD/"), (self.repo, "")):
            if p.startswith(base + os.sep):
                return label + os.path.relpath(p, base)
        return path

    def note_ignored(self, word, where, why):
        self.ignored.append((word, where, why))

    # -- shared libraries --------------------------------------------------------------------------
    def scan_libraries(self):
        elves = []
        for root, _, files in os.walk(os.path.join(self.devel, "lib")):
            for f in files:
                p = os.path.join(root, f)
                if os.path.islink(p) or not (os.access(p, os.X_OK) or ".so" in f):
                    continue
                with open(p, "rb") as fh:
                    if fh.read(4) == b"\x7fELF":
                        elves.append(p)
        elves.sort()

        def ldd(p):
            return p, run(["ldd", p])

        with concurrent.futures.ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
            for p, r in pool.map(ldd, elves):
                user = self.rel(p)
                if r.returncode != 0 and "not a dynamic executable" in (r.stdout + r.stderr):
                    continue
                for line in r.stdout.splitlines():
                    line = line.strip()
                    m = re.match(r"^(\S+) => (.*?)(?: \(0x[0-9a-f]+\))?$", line)
                    if m:
                        name, target = m.groups()
                        if target == "not found":
                            self.items.missing("library", name, "not found by the dynamic loader", user)
                            continue
                    else:
                        m = re.match(r"^(/\S+) \(0x[0-9a-f]+\)$", line)  # the loader itself
                        if not m:
                            continue  # linux-vdso.so.1: the kernel's
                        target = m.group(1)
                        name = os.path.basename(target)
                    if self.ours(target):
                        continue
                    self.items.add("library", name, target, user)
        return len(elves)

    # -- Python ------------------------------------------------------------------------------------
    def python_files(self):
        out = []
        for f in self.tracked:
            p = os.path.join(self.repo, f)
            if f.endswith(".py"):
                out.append(p)
                continue
            with open(p, "rb") as fh:
                head = fh.readline(200)
            if head.startswith(b"#!") and b"python" in head:
                out.append(p)
        return out

    def shell_files(self):
        out = []
        for f in self.tracked:
            p = os.path.join(self.repo, f)
            if f.endswith(".sh") or f == ".ci/run":
                out.append(p)
                continue
            with open(p, "rb") as fh:
                head = fh.readline(200)
            if re.match(rb"^#!\s*\S*(/|env\s+)(ba|da)?sh\b", head):
                out.append(p)
        return out

    def scan_python(self):
        """Reads every Python file (following imports into ours), then looks at their calls: a
        file's calls may use helpers and constants of another (conftest.py's)."""
        for p in self.python_files():
            self.queue_python(p, script=True)
        while self.py_queue:
            parsed = []
            while self.py_queue:
                p = self.py_queue.pop()
                try:
                    with open(p, encoding="utf-8") as fh:
                        src = fh.read()
                except (OSError, UnicodeDecodeError) as e:
                    self.items.missing("python module", self.rel(p), "unreadable: %s" % e, self.rel(p))
                    continue
                tree = self.python_imports(src, self.rel(p), p)
                if tree is not None:
                    parsed.append((tree, self.rel(p), p))
            for tree, where, p in parsed:
                self.python_index(tree, p)
            for tree, where, p in parsed:
                self.python_calls(tree, where, p)

    def scan_python_source(self, src, where, path):
        """A snippet (python3 -c CODE, a heredoc): its imports and its calls at once."""
        tree = self.python_imports(src, where, path)
        if tree is not None:
            self.python_index(tree, path)
            self.python_calls(tree, where, path)

    def queue_python(self, path, where=None, script=False):
        path = os.path.realpath(path)
        if path not in self.py_done and (script or path.endswith(".py")):
            self.py_done.add(path)
            self.py_queue.append(path)
            if where:
                self.py_via[self.rel(path)] = where

    def via(self, where):
        """Who made us read the file of `where` (a generated module): the first repository file."""
        seen = set()
        f = where.rsplit(":", 1)[0]
        while f.startswith("$IMAV_BUILD/") and f in self.py_via and f not in seen:
            seen.add(f)
            where = self.py_via[f]
            f = where.rsplit(":", 1)[0]
        return where

    def python_imports(self, src, where, path):
        try:
            tree = ast.parse(src)
        except SyntaxError as e:
            self.items.missing("python module", where, "does not parse: %s" % e, where)
            return None
        # A script's (or a test's: pytest inserts it) own folder is on its path; a package's is not.
        here = os.path.dirname(path) if path else None
        search = ([here] if here and not os.path.isfile(os.path.join(here, "__init__.py")) else []) + \
            self.py_roots + self.base_path
        for node in ast.walk(tree):
            for child in ast.iter_child_nodes(node):
                PARENTS[child] = node
            line = "%s:%d" % (where, getattr(node, "lineno", 0)) if path else where
            if isinstance(node, ast.Import):
                for a in node.names:
                    self.python_module(a.name, line, search)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    self.relative_import(path, node, line)
                else:
                    for a in node.names:
                        self.python_module(node.module, line, search, a.name if a.name != "*" else None)
        return tree

    def python_index(self, tree, path):
        """A file's module-level assignments and command helpers, for the calls of any file."""
        for n in tree.body:
            if isinstance(n, ast.Assign):
                for t in n.targets:
                    if isinstance(t, ast.Name):
                        MODULE_DEFS.setdefault(t.id, []).append(n.value)
        if path:
            self.py_templates[path] = command_templates(tree)

    def templates_for(self, path):
        """The helpers a file's calls may use: its own, else its folder's (conftest.py), else any
        one file's that no other file defines under that name."""
        out, seen = {}, collections.Counter()
        for p, t in self.py_templates.items():
            seen.update(t.keys())
        for p, t in self.py_templates.items():
            for name, tmpl in t.items():
                if seen[name] == 1:
                    out[name] = tmpl
        if path:
            here = os.path.dirname(path)
            for p, t in self.py_templates.items():
                if os.path.dirname(p) == here:
                    out.update(t)
            out.update(self.py_templates.get(path, {}))
        return out

    def python_calls(self, tree, where, path):
        wrappers = self.templates_for(path)
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                line = "%s:%d" % (where, node.lineno) if path else where
                self.python_call(node, line, PARENTS, wrappers)

    def python_module(self, dotted, where, search, attr=None):
        """Resolves `import dotted` (or `from dotted import attr`) without importing it."""
        if search is None:
            search = self.py_roots + self.base_path
        parts = dotted.split(".")
        if parts[0] in sys.builtin_module_names:
            self.items.add("python module", parts[0], os.path.realpath(sys.executable), where)
            return
        spec = importlib.machinery.PathFinder.find_spec(parts[0], search)
        if spec is None:
            self.items.missing("python module", dotted, "not found (is it installed here?)", where)
            return
        names = parts + ([attr] if attr else [])
        outside = None
        for k in range(1, len(names) + 1):
            if k > 1:
                locs = spec.submodule_search_locations
                if not locs:
                    break  # an attribute, not a module (os.path, from x import name)
                sub = importlib.machinery.PathFinder.find_spec(".".join(names[:k]), list(locs))
                if sub is None:
                    if k <= len(parts):
                        self.items.missing("python module", ".".join(names[:k]), "not found (is it installed here?)",
                                           where)
                    break
                spec = sub
            origin = spec.origin if spec.has_location else None
            if origin is None:
                continue  # a namespace package: look at what is in it
            if self.ours(origin):
                self.queue_python(origin, where)
                continue
            outside = (".".join(names[:k]), origin)
            break  # the first module outside: its own imports are its package's business
        if outside:
            self.items.add("python module", outside[0], outside[1], where)
            if where.startswith("$IMAV_BUILD/"):  # a generated module: say which of ours imports it
                root = self.via(where)
                if root != where:
                    self.items.add("python module", outside[0], outside[1], "%s via %s" % (root, where))

    def relative_import(self, path, node, where):
        if path is None:
            return
        base = os.path.dirname(path)
        for _ in range(node.level - 1):
            base = os.path.dirname(base)
        mod = os.path.join(base, *node.module.split(".")) if node.module else base
        found = False
        for cand in (mod + ".py", os.path.join(mod, "__init__.py")):
            if os.path.isfile(cand):
                self.queue_python(cand, where)
                found = True
        if os.path.isfile(os.path.join(base, "__init__.py")):
            self.queue_python(os.path.join(base, "__init__.py"), where)
        for a in node.names:
            sub = os.path.join(mod, a.name)
            for cand in (sub + ".py", os.path.join(sub, "__init__.py")):
                if os.path.isfile(cand):
                    self.queue_python(cand, where)
        if not found:
            self.items.missing("python module", "." * node.level + (node.module or ""),
                               "relative import not found next to %s" % self.rel(path), where)

    def python_call(self, node, where, parents, wrappers):
        name = dotted_name(node.func)
        if name is None:
            return
        if name in ("importlib.import_module", "__import__") and node.args and isinstance(node.args[0], ast.Constant):
            self.python_module(node.args[0].value, where, None)
            return
        kind = subprocess_kind(name)
        short = name.split(".")[-1]
        scanner = ShellScanner(self, where)
        if kind is None:
            if short in wrappers:  # one of our helpers that runs what it is given
                words = instantiate(wrappers[short], node, parents)
                if words:
                    scanner.command(words)
            return
        if not node.args:
            return
        shell = any(k.arg == "shell" and isinstance(k.value, ast.Constant) and k.value.value for k in node.keywords)
        if kind == "shell" or shell:
            s = constant_string(node.args[0], node, parents)
            if s is not None:
                scanner.scan(s)
            return
        if kind == "path":  # os.exec*, os.spawn*: the program is the first argument
            words = [python_word(node.args[0], node, parents)]
        else:
            words = python_words(node.args[0], node, parents)
        if words:
            scanner.command(words)

    # -- tools -------------------------------------------------------------------------------------
    def tool(self, name, where):
        if "/" in name:
            if not name.startswith("/"):
                return  # a relative path: one of our own scripts
            if self.ours(name):
                return
            path = name
            if not os.path.exists(path):
                self.items.missing("tool", name, "no such file", where)
                return
            self.items.add("tool", name, path, where)
            return
        if name in self.own_names:
            return
        if not TOOL_NAME.match(name):
            self.note_ignored(name, where, "not a command name")
            return
        for d in TOOL_DIRS + [p for p in os.environ.get("PATH", "").split(":") if p]:
            p = os.path.join(d, name)
            if os.path.isfile(p) and os.access(p, os.X_OK):
                if self.ours(p):
                    return
                self.items.add("tool", name, p, where)
                return
        self.items.missing("tool", name, "not found on PATH (is it installed here?)", where)

    def ros_package_dir(self, pkg):
        for prefix in self.ros_prefixes:
            d = os.path.join(prefix, "share", pkg)
            if os.path.isfile(os.path.join(d, "package.xml")):
                return prefix, d
        return None, None

    def ros_node(self, pkg, node_type, where):
        """<node pkg type>, rosrun PKG TYPE, $(find PKG): the package's executable (or package.xml)."""
        if pkg in self.own_ros_packages or "$" in pkg:
            return
        label = "%s/%s" % (pkg, node_type) if node_type else "ROS package " + pkg
        prefix, share = self.ros_package_dir(pkg)
        if share is None:
            self.items.missing("tool", label, "no ROS package %s in %s" % (pkg, ":".join(self.ros_prefixes)), where)
            return
        if node_type is None:
            self.items.add("tool", label, os.path.join(share, "package.xml"), where)
            return
        if "$" in node_type:
            return
        cands = [os.path.join(prefix, "lib", pkg, node_type)]
        for root, _, files in os.walk(share):
            if node_type in files:
                cands.append(os.path.join(root, node_type))
        for c in cands:
            if os.path.isfile(c) and os.access(c, os.X_OK):
                self.items.add("tool", label, c, where)
                return
        self.items.missing("tool", label, "ROS package %s has no executable %s" % (pkg, node_type), where)

    def scan_shell(self):
        files = self.shell_files()
        texts = {}
        for p in files:
            with open(p, encoding="utf-8", errors="replace") as fh:
                texts[p] = fh.read()
        # A first pass for what one script tells about another: env.sh's functions, called by the
        # scripts that source it, and the scripts that run their arguments as a command (`exec
        # "$@"`, `env X=y "$@"`), so that a call of one (scripts/isolated.sh roslaunch ...) is a
        # call of what it runs. What it finds otherwise is dropped; the second pass records.
        items, ignored = self.items, self.ignored
        self.items, self.ignored = Items(), []
        try:
            for p in files:
                ShellScanner(self, self.rel(p)).scan(texts[p])
        finally:
            self.items, self.ignored = items, ignored
        for p in files:
            ShellScanner(self, self.rel(p)).scan(texts[p])
        return len(files)

    def scan_launch(self):
        files = [os.path.join(self.repo, f) for f in self.tracked if f.endswith((".launch", ".test"))]
        for p in files:
            where = self.rel(p)
            try:
                root = ET.parse(p).getroot()
            except ET.ParseError as e:
                self.items.missing("tool", where, "launch file does not parse: %s" % e, where)
                continue
            for el in root.iter():
                for attr, value in el.attrib.items():
                    for m in re.finditer(r"\$\(find\s+([^)\s]+)\)", value):
                        self.ros_node(m.group(1), None, where)
                if el.tag in ("node", "test") and el.get("pkg") and el.get("type"):
                    self.ros_node(el.get("pkg"), el.get("type"), where)
                    if el.get("pkg") == "nodelet" and el.get("type") == "nodelet":
                        args = el.get("args", "").split()  # load PKG/TYPE MANAGER, standalone PKG/TYPE
                        if len(args) >= 2 and args[0] in ("load", "standalone") and "/" in args[1]:
                            self.ros_node(args[1].split("/")[0], None, where)
                for attr in ("launch-prefix", "command"):
                    # <param command="..."> runs a command; <rosparam command="load"> names a verb.
                    if el.get(attr) and not (attr == "command" and el.tag == "rosparam"):
                        for line in launch_command_lines(el.get(attr)):
                            ShellScanner(self, where).scan(line)
        return len(files)

    def scan_cmake(self):
        for f in self.tracked:
            if not (os.path.basename(f) == "CMakeLists.txt" or f.endswith(".cmake")):
                continue
            with open(os.path.join(self.repo, f), encoding="utf-8", errors="replace") as fh:
                text = fh.read()
            text = re.sub(r"#[^\n]*", "", text)
            for m in re.finditer(r"\b([A-Za-z_]+)\s*\(", text):
                macro = m.group(1)
                line = text.count("\n", 0, m.start()) + 1
                where = "%s:%d" % (f, line)
                if macro in CMAKE_MACROS:
                    pkg, tool = CMAKE_MACROS[macro]
                    if pkg:
                        self.ros_node(pkg, tool, where)
                    else:
                        self.tool(tool, where)
            for m in re.finditer(r"\bCOMMAND\s+(\"(?:[^\"\\]|\\.)*\"|\S+)", text):
                cmd = m.group(1)
                where = "%s:%d" % (f, text.count("\n", 0, m.start()) + 1)
                cmd = cmd[1:-1].replace('\\"', '"') if cmd.startswith('"') else cmd
                cmd = re.sub(r"\$\{[^}]*\}", "@cmake@", cmd)  # a value we do not know: never a command name
                ShellScanner(self, f).scan(cmd, text.count("\n", 0, m.start()))

    # -- packages ----------------------------------------------------------------------------------
    def owners(self):
        """dpkg -S once for every candidate path of every item: item -> (path, [packages])."""
        cands = {}
        for kind in Items.KINDS:
            for name, entry in self.items.found[kind].items():
                cands[(kind, name)] = candidate_paths(entry["path"])
        allpaths = sorted({p for c in cands.values() for p in c})
        known = collections.defaultdict(list)
        for chunk in range(0, len(allpaths), 2000):
            r = run(["dpkg-query", "-S"] + allpaths[chunk:chunk + 2000])
            for line in r.stdout.splitlines():
                if line.startswith("diversion ") or ": " not in line:
                    continue
                pkgs, path = line.split(": ", 1)
                known[path].extend(p.strip().split(":")[0] for p in pkgs.split(","))
        result = {}
        for key, paths in cands.items():
            for p in paths:
                if p in known:
                    result[key] = (p, sorted(set(known[p])))
                    break
            else:
                result[key] = (paths[0], [])
        return result


def candidate_paths(path):
    """The path as printed, its /usr-merged twin, its folder resolved, and its realpath (and twins)."""
    out = []

    def add(p):
        for q in (p, ("/usr" + p) if re.match(r"^/(lib|lib32|lib64|libx32|bin|sbin)/", p) else p[4:]
                  if re.match(r"^/usr/(lib|lib32|lib64|libx32|bin|sbin)/", p) else p):
            if q not in out:
                out.append(q)

    add(path)
    add(os.path.join(os.path.realpath(os.path.dirname(path)), os.path.basename(path)))
    add(os.path.realpath(path))
    return out


def subprocess_kind(name):
    """How a call runs a program: "exec" (a list or program), "shell" (a command line), "path"."""
    if name is None:
        return None
    if name in SHELL_STRING_FUNCS:
        return "shell"
    if (name.startswith("subprocess.") and name.split(".", 1)[1] in SUBPROCESS_FUNCS) or name == "Popen" \
            or name == "asyncio.create_subprocess_exec":
        return "exec"
    if re.match(r"^os\.(exec|spawn|posix_spawn)", name):
        return "path"
    return None


def dotted_name(node):
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


def enclosing_scope(node, parents):
    while node in parents:
        node = parents[node]
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Module)):
            return node
    return node


def assigned_value(name, at, parents):
    """The last value assigned to `name` before `at` in its function, else in its module, else
    in another module it is imported from (from conftest import PYTHON) when one defines it."""
    scope = enclosing_scope(at, parents)
    best = None
    for n in ast.walk(scope):
        if isinstance(n, ast.Assign) and getattr(n, "lineno", 0) <= getattr(at, "lineno", 0):
            for t in n.targets:
                if isinstance(t, ast.Name) and t.id == name:
                    if best is None or n.lineno >= best.lineno:
                        best = n
    mod = scope
    while mod in parents:
        mod = parents[mod]
    if best is None and not isinstance(scope, ast.Module):
        for n in mod.body if isinstance(mod, ast.Module) else []:
            if isinstance(n, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in n.targets):
                best = n
    if best is not None:
        return best.value
    imported = any(isinstance(n, ast.ImportFrom) and any((a.asname or a.name) == name for a in n.names)
                   for n in ast.walk(mod))
    if imported and len(MODULE_DEFS.get(name, [])) == 1:
        return MODULE_DEFS[name][0]
    return None


def constant_string(expr, at, parents, depth=0):
    if isinstance(expr, ast.Constant) and isinstance(expr.value, str):
        return expr.value
    if isinstance(expr, ast.Name) and depth < 5:
        v = assigned_value(expr.id, at, parents)
        return constant_string(v, v, parents, depth + 1) if v is not None else None
    return None


def path_tail(expr, at, parents, depth=0):
    """The last component of a path built at run time: os.path.join(ROOT, "scripts", "x.sh"),
    ROOT / "x.sh", str(...) of either, or a variable assigned one."""
    if isinstance(expr, ast.Call) and dotted_name(expr.func) == "str" and len(expr.args) == 1:
        return path_tail(expr.args[0], at, parents, depth)
    if isinstance(expr, ast.Call) and dotted_name(expr.func) == "os.path.join" and expr.args:
        last = expr.args[-1]
        return last.value if isinstance(last, ast.Constant) and isinstance(last.value, str) else None
    if isinstance(expr, ast.BinOp) and isinstance(expr.op, ast.Div) and isinstance(expr.right, ast.Constant):
        return expr.right.value if isinstance(expr.right.value, str) else None
    if isinstance(expr, ast.Name) and depth < 5:
        v = assigned_value(expr.id, at, parents)
        return path_tail(v, v, parents, depth + 1) if v is not None else None
    return None


def python_word(expr, at, parents):
    if dotted_name(expr) == "sys.executable":
        return Word.literal(sys.executable if os.path.isabs(sys.executable) else "python3")
    s = constant_string(expr, at, parents)
    if s is not None:
        return Word.literal(s)
    tail = path_tail(expr, at, parents)
    if tail:  # a path of ours, known only at run time; its name tells our wrapper scripts
        return Word("$/" + tail, ast.unparse(expr), True, False, 0)
    return Word.unknown()


def command_templates(tree):
    """Our Python helpers that run a command they are given, as templates of the command's words:
    ("expr", node) a word written in the helper, ("arg", i) the caller's i-th argument as one word,
    ("args", i) the caller's arguments from i on, ("cmd", i) the caller's i-th argument as a whole
    command. Found through subprocess calls and through each other (def sh(*cmd):
    subprocess.run(cmd); def run(self, ns, *cmd): return sh("ip", "netns", "exec", ns, *cmd))."""
    funcs = []
    for cls in [tree] + [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]:
        for f in cls.body:
            if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef)):
                params = [x.arg for x in f.args.posonlyargs + f.args.args]
                if isinstance(cls, ast.ClassDef) and params[:1] in (["self"], ["cls"]):
                    params = params[1:]
                funcs.append((f, params, f.args.vararg.arg if f.args.vararg else None))
    templates = {}

    def element(e, params, vararg):
        if isinstance(e, ast.Starred) and isinstance(e.value, ast.Name) and e.value.id == vararg:
            return [("args", len(params))]
        if isinstance(e, ast.Name) and e.id in params:
            return [("arg", params.index(e.id))]
        return [("expr", e)]

    def from_command(e, params, vararg):
        if isinstance(e, ast.Name) and e.id == vararg:
            return [("args", len(params))]
        if isinstance(e, ast.Name) and e.id in params:
            return [("cmd", params.index(e.id))]
        if isinstance(e, (ast.List, ast.Tuple)):
            return [x for elt in e.elts for x in element(elt, params, vararg)]
        if isinstance(e, ast.BinOp) and isinstance(e.op, ast.Add):
            left, right = from_command(e.left, params, vararg), from_command(e.right, params, vararg)
            return left + right if left is not None and right is not None else None
        return [("expr", e)]

    for _ in range(4):  # helpers of helpers
        changed = False
        for f, params, vararg in funcs:
            if f.name in templates:
                continue
            for call in ast.walk(f):
                if not isinstance(call, ast.Call):
                    continue
                name = dotted_name(call.func)
                t = None
                if subprocess_kind(name) == "exec" and call.args:
                    t = from_command(call.args[0], params, vararg)
                elif name and name.split(".")[-1] in templates and call.func is not f:
                    t = []
                    for kind, v in templates[name.split(".")[-1]]:
                        if kind == "expr":
                            t.append((kind, v))
                        elif kind == "arg" and v < len(call.args):
                            t += element(call.args[v], params, vararg)
                        elif kind == "args":
                            for a in call.args[v:]:
                                t += element(a, params, vararg)
                        elif kind == "cmd" and v < len(call.args):
                            t += from_command(call.args[v], params, vararg) or []
                if t and any(kind != "expr" for kind, _ in t):
                    templates[f.name] = t
                    changed = True
                    break
        if not changed:
            break
    return templates


def instantiate(template, call, parents):
    """The words of a call of one of our helpers (see command_templates)."""
    words = []
    for kind, v in template:
        if kind == "expr":
            words.append(Word.unknown() if isinstance(v, ast.Starred) else python_word(v, v, parents))
        elif kind in ("arg", "args"):
            for a in (call.args[v:v + 1] if kind == "arg" else call.args[v:]):
                words.append(Word.unknown() if isinstance(a, ast.Starred) else python_word(a, call, parents))
        elif kind == "cmd" and v < len(call.args):
            words += python_words(call.args[v], call, parents)
    return words


def python_words(expr, at, parents, depth=0):
    """The words of a command given as a list (literal, a variable, list + list, shlex.split)."""
    if isinstance(expr, (ast.List, ast.Tuple)):
        words = []
        for e in expr.elts:
            if isinstance(e, ast.Starred):
                words.append(Word.unknown())
            else:
                words.append(python_word(e, at, parents))
        return words
    if isinstance(expr, ast.BinOp) and isinstance(expr.op, ast.Add):
        return python_words(expr.left, at, parents, depth) + python_words(expr.right, at, parents, depth)
    if isinstance(expr, ast.Name) and depth < 5:
        v = assigned_value(expr.id, at, parents)
        return python_words(v, v, parents, depth + 1) if v is not None else []
    if isinstance(expr, ast.Call) and dotted_name(expr.func) == "shlex.split" and expr.args:
        s = constant_string(expr.args[0], at, parents)
        return [Word.literal(x) for x in shlex.split(s)] if s is not None else []
    s = constant_string(expr, at, parents)
    if s is not None:
        return [Word.literal(s)]  # a program name given alone
    return [Word.unknown()] if not isinstance(expr, ast.Name) else []


def launch_command_lines(value):
    """The command lines a launch attribute can become: $(eval EXPR)'s strings, else the text."""
    m = re.match(r"^\s*\$\(eval\s+(.*)\)\s*$", value, re.S)
    if m:
        try:
            tree = ast.parse(m.group(1), mode="eval")
        except SyntaxError:
            return []
        return [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return [re.sub(r"\$\([^)]*\)", "x", value)]


# ---------------------------------------------------------------------------------------------
# Debian: the closure of the list, the minbase set.

def parse_apt_depends(text):
    """apt-cache depends output -> package -> [[alternative, ...] per dependency], where an
    alternative is (name, providers): providers listed for a virtual name (<name>)."""
    deps, cur, group = {}, None, []
    for line in text.splitlines():
        if not line.strip():
            continue
        if not line.startswith(" "):
            cur = line.strip()
            deps.setdefault(cur, [])
            group = []
            continue
        m = re.match(r"^ ( |\|)(Depends|PreDepends): (.*)$", line)
        if m:
            alt, name = m.group(1) == "|", m.group(3).strip()
            group.append([name, []])
            if not alt:
                deps[cur].append(group)
                group = []
            continue
        if line.startswith("    ") and cur is not None:
            # a provider of the last virtual alternative
            target = group[-1] if group else (deps[cur][-1][-1] if deps[cur] else None)
            if target is not None:
                target[1].append(line.strip())
    return deps


class Debian:
    def __init__(self):
        self.deps = {}
        st = run(["dpkg-query", "-W", "-f=${Package} ${db:Status-Abbrev}\n"]).stdout.splitlines()
        self.installed = {l.split()[0] for l in st if len(l.split()) > 1 and l.split()[1].startswith("ii")}

    def fetch(self, pkgs):
        pkgs = [p for p in pkgs if p not in self.deps]
        if not pkgs:
            return
        r = run(APT_DEPENDS + pkgs)
        if r.returncode != 0:  # some name unknown to apt: find which (quick without --recurse)
            known = [p for p in pkgs if run(["apt-cache", "depends", p]).returncode == 0]
            for p in set(pkgs) - set(known):
                self.deps[p] = None
            r = run(APT_DEPENDS + known) if known else r
            pkgs = known
        self.deps.update(parse_apt_depends(r.stdout) if pkgs else {})
        for p in pkgs:
            self.deps.setdefault(p, None)

    def minbase_seeds(self):
        r = run(["bash", "-c", "apt-cache dumpavail | grep -E '^(Package: |Priority: required$|Essential: yes$)'"])
        seeds, pkg = set(), None
        for line in r.stdout.splitlines():
            if line.startswith("Package: "):
                pkg = line[9:].strip()
            elif line in ("Priority: required", "Essential: yes") and pkg:
                seeds.add(pkg)
        how = "the archive's Priority: required and Essential: yes (apt-cache dumpavail)"
        if not seeds:  # no apt lists: the installed packages' fields
            r = run(["dpkg-query", "-W", "-f=${Package} ${Essential} ${Priority}\n"])
            for line in r.stdout.splitlines():
                f = line.split()
                if len(f) >= 2 and ("yes" in f[1:2] or "required" in f[1:]):
                    seeds.add(f[0])
            how = "the installed packages' Priority: required and Essential: yes (no apt lists here)"
        return sorted(seeds | set(MINBASE_EXTRA)), how

    def real_name(self, name):
        return re.sub(r":(any|native|amd64|i386|all)$", "", name.strip("<>"))

    def choices(self, alternatives):
        """The real packages that can satisfy one dependency, apt's order, installed ones first."""
        out = []
        for name, providers in alternatives:
            real = self.real_name(name)
            if not name.startswith("<"):  # a real package (apt-cache marks virtual ones <name>)
                out.append(real)
            elif providers:
                out.extend(self.real_name(p) for p in providers)
            elif self.deps.get(real) is not None:  # <python3:any> without providers: python3 itself
                out.append(real)
        return out

    def closure(self, seeds, present=()):
        """Every package that installing `seeds` (with --no-install-recommends) brings, given that
        `present` is there already. Alternatives: satisfied by any package already in; else the
        one installed on this machine, else the first (as apt picks it)."""
        self.fetch(list(seeds))
        have = set(present)
        queue = collections.deque()
        for s in seeds:
            if s not in have:
                have.add(s)
                queue.append(s)
        while queue:
            p = queue.popleft()
            groups = self.deps.get(p)
            if groups is None:
                self.fetch([p])
                groups = self.deps.get(p) or []
            for g in groups:
                cands = self.choices(g)
                if not cands or any(c in have for c in cands):
                    continue
                pick = next((c for c in cands if c in self.installed), cands[0])
                have.add(pick)
                queue.append(pick)
        return have


def read_list(path):
    pkgs = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            line = line.split("#", 1)[0].strip()
            if line:
                pkgs.extend(line.split())
    return pkgs


def read_exceptions(path):
    """KIND NAME lines (kind: library, module, tool); everything after '#' is the reason."""
    out = {}
    if not path or not os.path.isfile(path):
        return out
    kinds = {"library": "library", "module": "python module", "tool": "tool"}
    with open(path, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            body, _, reason = line.partition("#")
            f = body.split()
            if not f:
                continue
            if len(f) != 2 or f[0] not in kinds or not reason.strip():
                raise SystemExit("check_dependencies: %s:%d: want `KIND NAME  # reason` (KIND: %s)"
                                 % (path, n, ", ".join(kinds)))
            out[(kinds[f[0]], f[1])] = reason.strip()
    return out


def users_text(users):
    users = sorted(users, key=lambda u: (u.startswith("$IMAV_BUILD/"), " via " in u))
    return users[0] + (" and %d more" % (len(users) - 1) if len(users) > 1 else "")


def main():
    ap = argparse.ArgumentParser(prog="scripts/check_dependencies.sh", description=__doc__)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--list", dest="listfile")
    ap.add_argument("--build")
    ap.add_argument("--exceptions")
    ap.add_argument("--verbose", "-v", action="store_true")
    ap.add_argument("--save-scan", metavar="FILE", help="write what was found and apt's data to FILE (JSON)")
    ap.add_argument("--scan", metavar="FILE", help="check against an earlier --save-scan instead of scanning")
    ap.add_argument("--print-closure", action="store_true", help="print what the list installs beyond minbase")
    ap.add_argument("--print-owners", action="store_true", help="print PACKAGE<tab>KIND<tab>ITEM per item found")
    ap.add_argument("--print-leaves", action="store_true",
                    help="print LEAF<tab>PACKAGES per listed package no other pulls in: what it alone brings")
    a = ap.parse_args()
    t0 = time.monotonic()
    repo = os.path.realpath(a.repo)
    listfile = a.listfile or os.path.join(repo, "scripts", "debian-packages.txt")
    build = a.build or os.environ.get("IMAV_BUILD") or os.path.join(repo, "build")
    exceptions_file = a.exceptions or os.path.join(repo, "scripts", "dependency-exceptions.txt")
    listed = read_list(listfile)
    listname = os.path.relpath(listfile, repo) if os.path.realpath(listfile).startswith(repo + os.sep) else listfile
    problems = []

    deb = Debian()
    if a.scan:
        with open(a.scan, encoding="utf-8") as fh:
            saved = json.load(fh)
        found, unresolved, ignored, counts = saved["found"], saved["unresolved"], saved["ignored"], saved["counts"]
        owners = {tuple(k.split("\t", 1)): v for k, v in saved["owners"].items()}
        deb.deps.update(saved["apt"])
        seeds, minbase_how = saved["seeds"], saved["minbase_how"]
        deb.fetch(listed + seeds)  # only what the saved data lacks
    else:
        if not os.path.isdir(os.path.join(build, "devel", "lib")):
            print("check_dependencies: error: %s/devel/lib is missing: build first (scripts/setup.sh), or give "
                  "--build / $IMAV_BUILD" % build, file=sys.stderr)
            return 2
        # apt's answers take seconds: asked while the repository and the build are scanned.
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            seeds_job = pool.submit(deb.minbase_seeds)
            deps_job = pool.submit(deb.fetch, listed)
            ck = Checker(repo, build, a.verbose)
            counts = {"elf": ck.scan_libraries()}
            counts["shell"] = ck.scan_shell()
            ck.scan_python()
            counts["python"] = len(ck.py_done)
            counts["launch"] = ck.scan_launch()
            ck.scan_cmake()
            found, unresolved, ignored = ck.items.found, ck.items.unresolved, ck.ignored
            owners = ck.owners()
            seeds, minbase_how = seeds_job.result()
            deps_job.result()
        deb.fetch(seeds)
    unknown = [p for p in listed if deb.deps.get(p) is None]
    for p in unknown:
        problems.append("listed package %s: apt knows no such package" % p)
    minbase = deb.closure(seeds)
    closure = deb.closure([p for p in listed if p not in unknown], minbase)
    if a.save_scan:
        with open(a.save_scan, "w", encoding="utf-8") as fh:
            json.dump({"found": found, "unresolved": unresolved, "ignored": ignored, "counts": counts,
                       "owners": {"\t".join(k): v for k, v in owners.items()}, "apt": deb.deps,
                       "seeds": seeds, "minbase_how": minbase_how}, fh)
    if a.print_closure:
        for p in sorted(closure - minbase):
            print(p)
        return 0
    if a.print_leaves:
        kept = [p for p in listed if p not in unknown]
        for p in dict.fromkeys(kept):
            without = deb.closure([q for q in kept if q != p], minbase)
            if p not in without:
                print("%s\t%s" % (p, " ".join(sorted(closure - without))))
        return 0
    if a.print_owners:
        for kind in Items.KINDS:
            for name in sorted(found[kind]):
                for p in owners[(kind, name)][1]:
                    print("%s\t%s\t%s" % (p, kind, name))
        return 0

    exceptions = read_exceptions(exceptions_file)
    used_exceptions = set()
    needed = set()
    for kind in Items.KINDS:
        for name, (why, users) in sorted(unresolved[kind].items()):
            if (kind, name) in exceptions:
                used_exceptions.add((kind, name))
                if a.verbose:
                    print("  %-13s %-40s exception: %s" % (kind, name, exceptions[(kind, name)]))
                continue
            problems.append("%s %s (%s): %s, so no Debian package can be named for it"
                            % (kind, name, users_text(users), why))
        for name, entry in sorted(found[kind].items()):
            path, pkgs = owners[(kind, name)]
            users = entry["users"]
            if (kind, name) in exceptions:
                used_exceptions.add((kind, name))
                if a.verbose:
                    print("  %-13s %-40s exception: %s" % (kind, name, exceptions[(kind, name)]))
                continue
            if not pkgs:
                problems.append("%s %s (%s): %s belongs to no Debian package (installed by hand?)"
                                % (kind, name, users_text(users), path))
                continue
            needed.update(pkgs)
            hit = [p for p in pkgs if p in closure]
            if a.verbose:
                how = "NOT INSTALLED by the list" if not hit else \
                    "listed" if hit[0] in listed else "minbase" if hit[0] in minbase else "pulled in"
                print("  %-13s %-40s %-28s %s (%s)" % (kind, name, ",".join(pkgs), how, users_text(users)))
            if not hit:
                problems.append("%s %s (%s) is in %s, which %s neither lists nor pulls in"
                                % (kind, name, users_text(users), " or ".join(pkgs), listname))
    for key in sorted(set(exceptions) - used_exceptions):
        problems.append("exception %s %s in %s matches nothing found: remove it"
                        % (key[0], key[1], os.path.relpath(exceptions_file, repo)))
    if a.verbose:
        for word, where, why in ignored:
            print("  ignored word %r at %s: %s" % (word, where, why))
        print("  minbase: %d packages, from %s" % (len(minbase), minbase_how))
    secs = time.monotonic() - t0
    for p in problems:
        print("check_dependencies: " + p)
    n = {k: len(found[k]) for k in Items.KINDS}
    if problems:
        print("check_dependencies: FAILED: %d problems (%s; %d libraries, %d Python modules, %d tools checked)"
              % (len(problems), listname, n["library"], n["python module"], n["tool"]))
        return 1
    print("check_dependencies: ok: %d libraries (of %d ELF files), %d Python modules (%d files), %d tools "
          "(%d shell scripts, %d launch files) need %d Debian packages, all installed by %s (%d listed, %d with "
          "their dependencies, %d in minbase)%s, %.1f s"
          % (n["library"], counts["elf"], n["python module"], counts["python"], n["tool"], counts["shell"],
             counts["launch"], len(needed), listname, len(listed), len(closure - minbase), len(minbase),
             "; %d exceptions (%s)" % (len(used_exceptions), os.path.relpath(exceptions_file, repo))
             if used_exceptions else "", secs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
