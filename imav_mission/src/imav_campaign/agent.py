#!/usr/bin/python3
"""The campaign's agent inside one flight stack's network namespace.

A campaign worker (imav_campaign.stack) starts it as `scripts/isolated.sh /usr/bin/python3 agent.py
--log FILE`, so that it runs in the stack's loopback-only namespace while the Dask worker stays
outside; it speaks JSON lines on its stdin and stdout, one answer per request:

  {"op": "launch", "argv": [...], "env": {...}}   roslaunch -p PORT ARGV... on a free port here
  {"op": "reset", "params": {name: value}}        setParam each, then /monitor/reset_stack
  {"op": "wait", "result": FILE, "timeout": S, "until_exit": bool, "pause": bool}
        the result file (or, until_exit, the launch's end); pause: then ~stop the simulator, so that
        a warm stack waits idle for its next flight instead of simulating on
  {"op": "stop"}                                  the launch and everything of it down, then exit

It is the stack's holder: whatever ends it, nothing of the stack is left running.
- The worker dies (even by SIGKILL): its end of the stdin pipe closes; the agent sees the end of
  file (also while it waits for a flight), takes the stack down and removes the stack's folder.
- The shell of isolated.sh that holds the namespace dies: PR_SET_PDEATHSIG sends this agent SIGTERM,
  which takes the stack down too. The agent itself killed: isolated.sh kills every process left in
  its namespace when its command ends.
Taking the stack down: SIGINT to roslaunch's process group, SIGKILL after a grace period, then
every process left in this network namespace (when it is one of its own) and every process whose
environment carries this stack's IMAV_CAMPAIGN_STACK marker (roslaunch starts its nodes with
setsid, so no process group holds them all): SIGTERM, then SIGKILL.

Self-contained (the standard library; rospy and std_srvs only when a reset is asked for), so that
it runs from its path alone.
"""
import argparse
import ctypes
import json
import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client

PR_SET_PDEATHSIG = 1
CALLER_ID = "/imav_campaign_agent"


def set_parent_death_signal(sig):
    """Linux only: `sig` to this process when the thread that made it ends."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0)
    except (OSError, AttributeError):
        pass


def netns_inode(pid="self"):
    try:
        return os.stat("/proc/%s/ns/net" % pid).st_ino
    except OSError:
        return None


def stack_processes(marker, netns, exclude):
    """PIDs of the processes of this stack: those in the network namespace `netns` (None: none is
    ours alone) and those whose environment holds IMAV_CAMPAIGN_STACK=marker."""
    needle = ("IMAV_CAMPAIGN_STACK=%s" % marker).encode()
    found = []
    for name in os.listdir("/proc"):
        if not name.isdigit() or int(name) in exclude:
            continue
        pid = int(name)
        try:
            if netns is not None and os.stat("/proc/%d/ns/net" % pid).st_ino == netns:
                found.append(pid)
                continue
            with open("/proc/%d/environ" % pid, "rb") as f:
                if needle in f.read().split(b"\0"):
                    found.append(pid)
        except OSError:
            continue
    return found


def kill_all(find, grace_s=5.0):
    """SIGTERM to every process `find()` returns, then SIGKILL to those still there after grace_s."""
    pids = find()
    for pid in pids:
        try:
            os.kill(pid, signal.SIGTERM)
        except OSError:
            pass
    deadline = time.monotonic() + grace_s
    while pids and time.monotonic() < deadline:
        time.sleep(0.05)
        pids = find()
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


class Eof(Exception):
    """The worker's end of the pipe closed: the worker is gone."""


class Agent:
    def __init__(self, log_path):
        self.log = open(log_path, "ab", buffering=0)
        self.launch = None
        self.port = None
        self.pending = b""
        self.marker = os.environ.get("IMAV_CAMPAIGN_STACK", "")
        # The namespace is the stack's own unless isolated.sh could not make one (or was told not
        # to): then it is the one the worker runs in, and only the marker tells the stack's processes.
        here = netns_inode()
        self.netns = here if here is not None and str(here) != os.environ.get("IMAV_CAMPAIGN_OUTER_NETNS") else None

    def note(self, text):
        self.log.write(("[campaign agent %.3f] %s\n" % (time.time(), text)).encode())

    # The pipe to the worker.
    def read_request(self):
        while b"\n" not in self.pending:
            chunk = os.read(0, 65536)
            if not chunk:
                raise Eof()
            self.pending += chunk
        line, self.pending = self.pending.split(b"\n", 1)
        return json.loads(line)

    def check_worker(self):
        """Raises Eof when the worker's end of the pipe has closed (nothing else comes mid-request)."""
        while select.select([0], [], [], 0)[0]:
            chunk = os.read(0, 65536)
            if not chunk:
                raise Eof()
            self.pending += chunk
            return

    def answer(self, obj):
        try:
            os.write(1, (json.dumps(obj) + "\n").encode())
        except OSError as e:  # BrokenPipe: the worker is gone
            raise Eof() from e

    # Requests.
    def op_launch(self, req):
        if self.launch is not None:
            return {"ok": False, "error": "one launch per agent: a new launch is a new stack"}
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % self.port, ROS_HOSTNAME="localhost")
        env.update(req.get("env", {}))
        cmd = ["roslaunch", "-p", str(self.port)] + list(req["argv"])
        self.note("launch: " + " ".join(cmd))
        # Its own process group, so that SIGINT reaches roslaunch alone; it dies with this agent.
        self.launch = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL, stdout=self.log, stderr=subprocess.STDOUT,
                                       start_new_session=True,
                                       preexec_fn=lambda: set_parent_death_signal(signal.SIGTERM))
        return {"ok": True, "port": self.port, "pid": self.launch.pid, "netns": self.netns}

    def master(self):
        return xmlrpc.client.ServerProxy("http://localhost:%d" % self.port)

    def call_trigger(self, service, timeout_s):
        # rospy's ServiceProxy needs no init_node (rosservice calls it so) and looks the service up
        # at the master that ROS_MASTER_URI names when it is called.
        os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % self.port
        import rospy
        from std_srvs.srv import Trigger
        proxy = rospy.ServiceProxy(service, Trigger)
        proxy.wait_for_service(timeout=timeout_s)
        res = proxy()
        return res.success, res.message

    def op_reset(self, req):
        if not self.launch or self.launch.poll() is not None:
            return {"ok": False, "error": "no launch is running"}
        start = time.monotonic()
        master = self.master()
        for name, value in req.get("params", {}).items():
            code, status, _ = master.setParam(CALLER_ID, name, value)
            if code != 1:
                return {"ok": False, "error": "setParam %s: %s" % (name, status)}
        ok, message = self.call_trigger("/monitor/reset_stack", req.get("timeout", 60.0))
        self.note("reset_stack: %s %s" % (ok, message))
        return {"ok": ok, "error": None if ok else "reset_stack: " + message, "reset_s": time.monotonic() - start}

    def op_wait(self, req):
        path, until_exit = req["result"], req.get("until_exit", False)
        deadline = time.monotonic() + float(req.get("timeout", 900.0))
        start = time.monotonic()
        while True:
            self.check_worker()
            exited = self.launch is None or self.launch.poll() is not None
            if (exited or not until_exit) and os.path.exists(path):
                break
            if exited:
                return {"ok": False, "error": "the launch ended (exit code %s) without a result" % (
                    self.launch.returncode if self.launch else None), "exit_code": self.launch and self.launch.returncode}
            if time.monotonic() > deadline:
                self.stop_launch()
                return {"ok": False, "error": "no result within %.0f wall s: the launch was taken down" % req["timeout"]}
            time.sleep(0.01)
        waited = time.monotonic() - start
        with open(path) as f:
            text = f.read()
        paused = None
        if req.get("pause") and not exited:
            try:
                paused = self.call_trigger("/simulator/stop", 10.0)[0]
            except Exception as e:  # the flight is over and its result in hand: a failed pause only costs CPU
                self.note("could not pause the simulator: %s" % e)
                paused = False
        return {"ok": True, "result": text, "wait_s": waited, "paused": paused,
                "exit_code": self.launch.returncode if exited and self.launch else None}

    def stop_launch(self):
        if self.launch and self.launch.poll() is None:
            try:
                os.killpg(self.launch.pid, signal.SIGINT)
            except OSError:
                pass
            try:
                self.launch.wait(timeout=15)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(self.launch.pid, signal.SIGKILL)
                except OSError:
                    pass
                self.launch.wait()
        self.launch = None

    def take_down(self):
        """The launch, then every process of this stack, down."""
        self.stop_launch()
        exclude = {os.getpid(), os.getppid()}  # the parent: isolated.sh, which ends after this agent
        if self.marker or self.netns is not None:
            kill_all(lambda: stack_processes(self.marker, self.netns, exclude))

    def serve(self):
        handlers = {"launch": self.op_launch, "reset": self.op_reset, "wait": self.op_wait}
        try:
            while True:
                req = self.read_request()
                op = req.get("op")
                if op == "stop":
                    self.take_down()
                    self.answer({"ok": True})
                    return
                try:
                    reply = handlers[op](req)
                except Eof:
                    raise
                except Exception as e:
                    reply = {"ok": False, "error": "%s: %s" % (type(e).__name__, e)}
                self.answer(reply)
        except Eof:
            self.note("the worker is gone: taking the stack down")
            self.take_down()
            # Its flight is flown again elsewhere; nobody is left to read or remove this stack's
            # folder (its logs), nor the dead worker's once empty.
            folder = os.path.dirname(os.path.abspath(self.log.name))
            shutil.rmtree(folder, ignore_errors=True)
            try:
                os.rmdir(os.path.dirname(folder))
            except OSError:
                pass


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--log", required=True)
    args = parser.parse_args()
    agent = Agent(args.log)

    def on_term(signum, _frame):
        agent.note("signal %d: taking the stack down" % signum)
        agent.take_down()
        os._exit(128 + signum)

    signal.signal(signal.SIGTERM, on_term)
    signal.signal(signal.SIGHUP, on_term)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C in the worker's terminal: the worker decides
    set_parent_death_signal(signal.SIGTERM)
    if os.getppid() == 1:  # the parent died before the line above
        on_term(signal.SIGTERM, None)
    agent.note("up in network namespace %s (marker %s)" % (agent.netns, agent.marker))
    agent.serve()


if __name__ == "__main__":
    main()
