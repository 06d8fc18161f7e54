"""Shared by the campaign's tests: the workspace's environment, a real Dask cluster on loopback
(`dask scheduler` and `dask worker` processes, as a user starts them), and the campaign tool run as
a user runs it."""
import json
import os
import shlex
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "imav_mission" / "src"))
CAMPAIGN = ROOT / "imav_mission" / "scripts" / "campaign"
BUILD = Path(os.environ.get("IMAV_BUILD") or ROOT / "build")
# Every result field but the wall-clock ones is fixed by the flight's arguments (lockstep).
WALL_CLOCK_KEYS = ("wall_time_s", "real_time_factor")
RUNS, SEED = 6, 7
# Every flight names its sensor profile, so that the default's flip moves no baseline.
PROFILE = "sensor_profile:=ideal"


def in_workspace(*cmd):
    """cmd with the workspace's environment (scripts/env.sh, the devel space), as a user has it."""
    return ["bash", "-c", 'source "$1/scripts/env.sh"; imav_source_devel; shift; exec "$@"', "ws", str(ROOT)] + \
        [str(c) for c in cmd]


def workspace_env(**extra):
    env = dict(os.environ, IMAV_BUILD=str(BUILD), **extra)
    env.pop("ROS_MASTER_URI", None)
    return env


def comparable(result):
    return {k: v for k, v in result.items() if k not in WALL_CLOCK_KEYS}


def run_campaign(out, *args, timeout=400, **popen):
    """The campaign tool to the end; returns its output (asserting exit 0 unless check=False)."""
    check = popen.pop("check", True)
    done = subprocess.run(in_workspace(CAMPAIGN, "--out", out, *args), env=workspace_env(), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout, **popen)
    if check:
        assert done.returncode == 0, "campaign %s failed (%d):\n%s" % (" ".join(map(str, args)), done.returncode,
                                                                      done.stdout[-6000:])
    return done.stdout


def flight_records(out):
    """{key: record} from a campaign's flights folder (each file is one record)."""
    return {p.stem: json.loads(p.read_text()) for p in sorted(Path(out, "flights").glob("*.json"))}


def live(pids):
    """Those of pids that still run (zombies are dead: only their parent's wait is missing)."""
    alive = []
    for pid in pids:
        try:
            with open("/proc/%d/stat" % pid) as f:
                if f.read().rsplit(")", 1)[1].split()[0] != "Z":
                    alive.append(pid)
        except (OSError, IndexError):
            pass
    return alive


class DaskCluster:
    """`dask scheduler` and `dask worker` processes on 127.0.0.1, each in its own session. --host
    alone is not enough: with --no-dashboard they still serve HTTP (health, metrics) on every
    interface unless --dashboard-address names one."""

    def __init__(self, workdir):
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.scheduler_file = self.workdir / "scheduler.json"
        self.procs = {}
        self.logs = {}
        self.start("scheduler", ["dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                 "--dashboard-address", "127.0.0.1:0",
                                 "--scheduler-file", self.scheduler_file])
        deadline = time.monotonic() + 60
        while not self.scheduler_file.exists():
            assert time.monotonic() < deadline, "no scheduler file; log:\n" + self.log("scheduler")
            assert self.procs["scheduler"].poll() is None, "the scheduler ended:\n" + self.log("scheduler")
            time.sleep(0.2)
        time.sleep(0.2)
        self.address = json.loads(self.scheduler_file.read_text())["address"]

    def start(self, name, cmd, **env):
        self.logs[name] = self.workdir / (name + ".log")
        with open(self.logs[name], "w") as log:
            self.procs[name] = subprocess.Popen(in_workspace(*cmd), env=workspace_env(**env), stdout=log,
                                                stderr=subprocess.STDOUT, start_new_session=True)
        return self.procs[name]

    def add_worker(self, name, **env):
        """A worker without a nanny: the `dask worker` process is the worker, one flight at a time."""
        return self.start(name, ["dask", "worker", "--scheduler-file", self.scheduler_file, "--host", "127.0.0.1",
                                 "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                 "--dashboard-address", "127.0.0.1:0", "--name", name,
                                 "--local-directory", self.workdir / name], **env)

    def client(self):
        from distributed import Client
        return Client(self.address, timeout="30s")

    def wait_for_workers(self, n, timeout=90):
        with self.client() as c:
            c.wait_for_workers(n, timeout=timeout)
            return c.scheduler_info()["workers"]

    def log(self, name):
        p = self.logs.get(name)
        return p.read_text(errors="replace")[-4000:] if p and p.exists() else ""

    def stop(self, name):
        proc = self.procs.pop(name, None)
        if proc and proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()

    def close(self):
        for name in [n for n in self.procs if n != "scheduler"] + ["scheduler"]:
            self.stop(name)


@pytest.fixture(scope="session")
def workdir():
    path = tempfile.mkdtemp(prefix="imav-campaign-test-")
    yield Path(path)
    subprocess.run(["rm", "-rf", path])


@pytest.fixture(scope="session")
def dask_cluster(workdir):
    cluster = DaskCluster(workdir / "cluster")
    try:
        for name in ("w1", "w2"):
            cluster.add_worker(name)
        cluster.wait_for_workers(2)
        yield cluster
    finally:
        cluster.close()


def plain_roslaunch(workdir, args, name):
    """One flight as a user flies it: scripts/isolated.sh roslaunch launch/mission.launch ARGS."""
    result = Path(workdir) / (name + ".json")
    cmd = [ROOT / "scripts" / "isolated.sh", "roslaunch", "-p", "11311", ROOT / "launch" / "mission.launch"] + \
        ["%s:=%s" % kv for kv in sorted(args.items()) if kv[0] not in ("result", "exit_when_done")] + \
        ["result:=%s" % result]
    done = subprocess.run(in_workspace(*cmd), env=workspace_env(ROS_LOG_DIR=str(Path(workdir) / (name + "_logs"))),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    assert done.returncode == 0 and result.exists(), "plain roslaunch failed (%d): %s\n%s" % (
        done.returncode, " ".join(map(shlex.quote, map(str, cmd))), done.stdout[-4000:])
    return json.loads(result.read_text())
