"""Where the workspace is: this library's own checkout, and its build."""
import os

# The repository this library belongs to (imav_mission/src/imav_campaign/ -> the root).
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
AGENT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "agent.py")
ISOLATED = os.path.join(REPO, "scripts", "isolated.sh")
MISSION_LAUNCH = os.path.join(REPO, "launch", "mission.launch")
ARENA = os.path.join(REPO, "src", "imav_common", "config", "arena.yaml")


def build_dir():
    """The catkin build this process runs from: $IMAV_BUILD (scripts/env.sh sets it), else <repo>/build."""
    return os.path.abspath(os.environ.get("IMAV_BUILD") or os.path.join(REPO, "build"))
