"""A worker's flight stacks: one `roslaunch launch/mission.launch` each, in a loopback-only network
namespace of its own, held by the campaign's agent (agent.py) and driven from outside it.

Warm (the default): a stack is launched once with exit_when_done:=false and flies flight after
flight. For each flight the launch file is evaluated with the flight's arguments as roslaunch would
evaluate it (roslaunch's own XmlLoader, without starting anything); when the nodes are the same and
every parameter that differs from what is on the stack's server is one that its module rereads on
~reset (RESETTABLE), those parameters are set and /monitor/reset_stack resets the whole stack for
the new flight; otherwise the stack is taken down and launched anew with the flight's arguments.
After each flight the simulator is paused (~stop), so a stack waiting for its next flight costs no
CPU, and every flight starts from the same state. Fresh (--fresh): one launch per flight, ended by
the mission (exit_when_done), as a plain roslaunch flies it.
"""
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import threading
import time
import uuid

from imav_campaign import paths

# Parameters that their module rereads on ~reset (the nodelets' headers say which): the simulator
# all of its own; the mission its run parameters; the detector its options; PnP its arena and
# threshold; the EKF the filter's. Any other difference means a new launch.
RESETTABLE = (
    re.compile(r"^/simulator/"),
    re.compile(r"^/mission/(arena_file|mission_file|result_file|entry|max_tilt_deg|max_vz|max_yaw_rate_deg|"
               r"exit_when_done)$"),
    re.compile(r"^/detector/"),
    re.compile(r"^/pnp/(arena_file|max_reproj_rms_px)$"),
    re.compile(r"^/ekf/(?!pnp_method$|publish_tf$)"),
)
# Reproducible software rendering, pinned for every flight (docs: imav_mission/README.md).
RENDER_ENV = {"GALLIUM_DRIVER": "llvmpipe", "LP_NATIVE_VECTOR_WIDTH": "256"}


def resettable(name):
    return any(p.match(name) for p in RESETTABLE)


class LaunchModel:
    """What a launch file makes of a set of arguments: its parameters and its nodes."""

    def __init__(self, launch_file):
        self.launch_file = launch_file

    def evaluate(self, args):
        import roslaunch.config
        import roslaunch.xmlloader
        config = roslaunch.config.ROSLaunchConfig()
        loader = roslaunch.xmlloader.XmlLoader()
        argv = ["roslaunch"] + ["%s:=%s" % kv for kv in sorted(args.items())]
        loader.load(self.launch_file, config, argv=argv, verbose=False)
        params = {name: p.value for name, p in config.params.items()}
        nodes = tuple(sorted(repr((n.package, n.type, n.name, n.namespace, n.args, sorted(n.env_args),
                                   sorted(n.remap_args), n.launch_prefix, n.required, n.respawn, n.output,
                                   n.cwd, n.machine_name)) for n in config.nodes))
        tests = tuple(sorted(repr((t.package, t.type, t.name)) for t in config.tests))
        return params, (nodes, tests)


def reset_plan(current, wanted):
    """The parameters to set to turn the stack's `current` (params, nodes) into `wanted`, or None
    when a reset cannot (other nodes, a parameter added or removed, or one read once only)."""
    (cur_params, cur_nodes), (new_params, new_nodes) = current, wanted
    if cur_nodes != new_nodes or set(cur_params) != set(new_params):
        return None
    changed = {k: v for k, v in new_params.items() if cur_params[k] != v or type(cur_params[k]) is not type(v)}
    if any(not resettable(k) for k in changed):
        return None
    return changed


def netns_inode(pid):
    try:
        return os.stat("/proc/%d/ns/net" % pid).st_ino
    except OSError:
        return None


def live_processes(netns=None, marker=None):
    """PIDs of the processes (not zombies) in network namespace `netns` or carrying the stack marker."""
    needle = ("IMAV_CAMPAIGN_STACK=%s" % marker).encode() if marker else None
    found = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        pid = int(name)
        try:
            with open("/proc/%d/stat" % pid) as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                    continue
            if netns is not None and os.stat("/proc/%d/ns/net" % pid).st_ino == netns:
                found.append(pid)
                continue
            if needle:
                with open("/proc/%d/environ" % pid, "rb") as f:
                    if needle in f.read().split(b"\0"):
                        found.append(pid)
        except (OSError, IndexError):
            continue
    return found


class StackError(Exception):
    """The stack failed (not the mission): it is taken down, and the next flight launches anew."""


class Stack:
    """One roslaunch in a namespace of its own, held by an agent that dies with this process."""

    def __init__(self, workdir, launch_file, warm=True):
        self.id = uuid.uuid4().hex[:12]
        self.dir = os.path.join(workdir, "stack-" + self.id)
        os.makedirs(self.dir, exist_ok=True)
        self.log_path = os.path.join(self.dir, "roslaunch.log")
        self.launch_file = launch_file
        self.warm = warm
        self.model = LaunchModel(launch_file)
        self.state = None  # (params, nodes) on the stack's server
        self.flights = 0
        self.agent = None
        self.keep = False  # a stack that failed keeps its folder (logs) for the reader
        self.holder_pid = None
        self.netns = None
        self.replies = queue.Queue()

    # The agent.
    def _start_agent(self):
        env = dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""), ROS_HOSTNAME="localhost",
                   ROS_LOG_DIR=os.path.join(self.dir, "ros_logs"), IMAV_CAMPAIGN_STACK=self.id,
                   IMAV_CAMPAIGN_OUTER_NETNS=str(netns_inode(os.getpid())), **RENDER_ENV)
        env.pop("ROS_MASTER_URI", None)
        with open(os.path.join(self.dir, "agent.log"), "ab") as err:
            # Its own session: a signal to the worker's process group does not reach it; it ends
            # when this process's end of its stdin closes (agent.py).
            self.agent = subprocess.Popen([paths.ISOLATED, "/usr/bin/python3", paths.AGENT, "--log", self.log_path],
                                          stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, env=env,
                                          start_new_session=True, close_fds=True)
        self.holder_pid = self.agent.pid
        threading.Thread(target=self._read_replies, args=(self.agent,), daemon=True).start()

    def _read_replies(self, agent):
        for line in agent.stdout:
            self.replies.put(json.loads(line))
        self.replies.put(None)

    def _call(self, request, timeout_s):
        try:
            self.agent.stdin.write((json.dumps(request) + "\n").encode())
            self.agent.stdin.flush()
        except OSError as e:
            raise StackError("the stack's agent is gone (%s); log %s" % (e, self.log_path))
        try:
            reply = self.replies.get(timeout=timeout_s)
        except queue.Empty:
            raise StackError("the stack's agent did not answer %s within %.0f s" % (request["op"], timeout_s))
        if reply is None:
            raise StackError("the stack's agent ended (%s); log %s" % (self.agent.poll(), self.log_path))
        return reply

    def alive(self):
        return self.agent is not None and self.agent.poll() is None

    def processes(self):
        """The stack's live processes (its namespace's, and those with its marker)."""
        return live_processes(self.netns, self.id)

    def close(self):
        """The stack down: the agent takes down the launch and every process of it, then ends; its
        folder goes too, unless something failed in it."""
        self._stop_agent()
        if not self.keep:
            shutil.rmtree(self.dir, ignore_errors=True)

    def _stop_agent(self):
        if self.agent is None:
            return
        if self.agent.poll() is None:
            try:
                self._call({"op": "stop"}, 40.0)
            except StackError:
                pass
            try:
                self.agent.stdin.close()
            except OSError:
                pass
            try:
                self.agent.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.agent.pid, signal.SIGKILL)
                self.agent.wait()
        self.agent = None
        self.state = None

    # Flights.
    def _launch(self, args):
        self._stop_agent()
        self.replies = queue.Queue()
        self._start_agent()
        reply = self._call({"op": "launch", "argv": [self.launch_file] + ["%s:=%s" % kv for kv in args.items()]}, 60.0)
        if not reply.get("ok"):
            raise StackError("launch: %s" % reply.get("error"))
        self.netns = netns_inode(self.holder_pid) if reply.get("netns") is not None else None
        self.flights = 0

    def fly(self, key, args, timeout_s, on_phase=lambda phase, **info: None):
        """Flies one flight; returns (result dict or None, info dict). Raises StackError when the
        stack itself failed (it is then down)."""
        result_file = os.path.join(self.dir, re.sub(r"[^A-Za-z0-9_.-]", "_", key) + ".json")
        if os.path.exists(result_file):
            os.remove(result_file)
        args = dict(args, result=result_file)
        if self.warm:
            args["exit_when_done"] = "false"
        info = {"stack": self.id, "warm_reset": False, "reset_s": None}
        start = time.monotonic()
        try:
            wanted = self.model.evaluate(args) if self.warm else None
            changes = reset_plan(self.state, wanted) if (self.warm and self.alive() and self.state) else None
            if changes is not None:
                on_phase("resetting")
                reply = self._call({"op": "reset", "params": changes, "timeout": 60.0}, 90.0)
                if not reply.get("ok"):
                    raise StackError(reply.get("error"))
                info.update(warm_reset=True, reset_s=round(reply["reset_s"], 3), params_set=len(changes))
            else:
                on_phase("launching")
                self._launch(args)
            self.state = wanted
            info["flight_on_stack"] = self.flights
            self.flights += 1
            on_phase("flying", flight_on_stack=info["flight_on_stack"])
            reply = self._call({"op": "wait", "result": result_file, "timeout": timeout_s,
                                "until_exit": not self.warm, "pause": self.warm}, timeout_s + 60.0)
        except StackError:
            self.keep = True
            self.close()
            raise
        info["stack_wall_s"] = round(time.monotonic() - start, 3)
        if not reply.get("ok"):
            self.keep = True
            self.close()
            return None, dict(info, error="%s; log %s" % (reply.get("error"), self.log_path))
        try:
            os.remove(result_file)  # the record carries it
        except OSError:
            pass
        if not self.warm:
            self.close()
        elif reply.get("paused") is False:
            info["warning"] = "the simulator could not be paused after the flight"
        return json.loads(reply["result"]), info


class StackPool:
    """A worker's stacks: one per flight in progress, kept warm between flights; those idle for
    idle_s are taken down."""

    def __init__(self, workdir, idle_s=600.0):
        self.workdir = workdir
        self.idle_s = idle_s
        self.lock = threading.Lock()
        self.free = []  # (stack, idle since)
        self.busy = set()
        self.reaper = None

    def acquire(self, launch_file, warm):
        with self.lock:
            for i, (stack, _) in enumerate(self.free):
                if stack.launch_file == launch_file and stack.warm == warm:
                    del self.free[i]
                    self.busy.add(stack)
                    return stack
            stack = Stack(self.workdir, launch_file, warm)
            self.busy.add(stack)
            if self.reaper is None:
                self.reaper = threading.Thread(target=self._reap, daemon=True)
                self.reaper.start()
            return stack

    def release(self, stack):
        with self.lock:
            self.busy.discard(stack)
            if stack.alive():
                self.free.append((stack, time.monotonic()))

    def _reap(self):
        while True:
            time.sleep(min(30.0, self.idle_s / 4))
            with self.lock:
                old = [s for s, since in self.free if time.monotonic() - since > self.idle_s]
                self.free = [(s, t) for s, t in self.free if s not in old]
            for stack in old:
                stack.close()

    def close(self):
        with self.lock:
            stacks = [s for s, _ in self.free] + list(self.busy)
            self.free, self.busy = [], set()
        for stack in stacks:
            stack.close()
