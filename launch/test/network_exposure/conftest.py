"""Shared by the network tests: two network namespaces on a veth pair, and a probe of ROS ports."""
import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
PROBE = HERE / "ros_graph_probe.py"
PYTHON = "/usr/bin/python3"
MANAGER = "/imav_manager"
STARTUP_S = 60.0


def sh(*cmd, timeout=30, check=True):
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    if check and done.returncode != 0:
        raise AssertionError("%s failed (%d): %s" % (" ".join(map(str, cmd)), done.returncode, done.stdout))
    return done.stdout


class Network:
    """Namespaces A and B, with A at 10.231.N.1 and B at 10.231.N.2 on a veth pair."""

    def __init__(self):
        tag = "%d" % os.getpid()
        self.a, self.b = "imav-exp-a-" + tag, "imav-exp-b-" + tag
        self.net = 1 + os.getpid() % 250
        self.addr_a = "10.231.%d.1" % self.net
        self.addr_b = "10.231.%d.2" % self.net
        self.close()  # what an interrupted run may have left
        try:
            sh("ip", "netns", "add", self.a)
            sh("ip", "netns", "add", self.b)
            sh("ip", "link", "add", "veth-exp-a", "netns", self.a, "type", "veth", "peer", "name", "veth-exp-b",
               "netns", self.b)
            for ns, dev, host in ((self.a, "veth-exp-a", 1), (self.b, "veth-exp-b", 2)):
                sh("ip", "-n", ns, "addr", "add", "10.231.%d.%d/24" % (self.net, host), "dev", dev)
                sh("ip", "-n", ns, "link", "set", dev, "up")
                sh("ip", "-n", ns, "link", "set", "lo", "up")
        except BaseException:
            self.close()
            raise

    def run(self, ns, *cmd, **kw):
        return sh("ip", "netns", "exec", ns, *cmd, **kw)

    def close(self):
        for ns in (self.a, self.b):
            subprocess.run(["ip", "netns", "del", ns], stderr=subprocess.DEVNULL)


@pytest.fixture(scope="module")
def network():
    """A and B joined by a veth pair, with a TCP connection from B to A checked first, so that no
    test passes for lack of a network. Needs root; fails without it."""
    if os.geteuid() != 0:
        pytest.fail("the exposure test makes network namespaces and a veth pair: run it as root (CI does)")
    net = Network()
    try:
        # The link works: a listener in A is reached from B.
        listener = subprocess.Popen(["ip", "netns", "exec", net.a, PYTHON, "-c",
                                     "import socket; s = socket.socket(); s.bind(('0.0.0.0', 4711)); s.listen(); "
                                     "print('up', flush=True); s.accept()"], stdout=subprocess.PIPE, text=True)
        assert listener.stdout.readline().strip() == "up"
        reached = json.loads(net.run(net.b, PYTHON, str(PROBE), "reach", net.addr_a, "[4711]"))
        listener.wait(timeout=10)
        assert reached == {"4711": "open"}, "B cannot reach A at all: %s" % reached
        yield net
    finally:
        net.close()



@pytest.fixture
def workdir():
    path = tempfile.mkdtemp(prefix="imav-network-test-")
    yield path
    shutil.rmtree(path, ignore_errors=True)


class Stack:
    """scripts/run_mission.sh in namespace A, kept up after the mission (exit_when_done:=false)."""

    def __init__(self, net, workdir, open_network):
        self.net, self.workdir = net, Path(workdir)
        self.registry = self.workdir / "netns"
        env = dict(os.environ, IMAV_RESULTS_DIR=str(self.workdir), IMAV_NETNS_REGISTRY=str(self.registry),
                   ROS_LOG_DIR=str(self.workdir / "ros_logs"))
        env.pop("IMAV_OPEN_NETWORK", None)
        if open_network:
            env["IMAV_OPEN_NETWORK"] = "1"
        self.log = self.workdir / "mission.log"
        self.out = open(self.workdir / "run_mission.out", "w")
        self.process = subprocess.Popen(["ip", "netns", "exec", net.a, str(ROOT / "scripts" / "run_mission.sh"),
                                         "--no-setup", "sensor_profile:=ideal", "exit_when_done:=false"], env=env, stdout=self.out,
                                        stderr=subprocess.STDOUT, start_new_session=True)
        self.namespace_pid = None
        try:
            self.master_uri = self._wait_for(self._master_uri, "roslaunch's ROS_MASTER_URI line in %s" % self.log)
            if not open_network:
                self.namespace_pid = self._wait_for(self._registered,
                                                    "the namespace's registration in %s" % self.registry)
            self.ports = self._wait_for(self._graph_with_manager, "%s with TCPROS ports in the master's lists" % MANAGER)
        except BaseException:
            self.stop()  # a stack that never came up as expected must not outlive the test
            raise

    def _wait_for(self, probe, what):
        deadline = time.monotonic() + STARTUP_S
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise AssertionError("run_mission.sh ended (%s) before %s; its log:\n%s" % (
                    self.process.returncode, what, self.tail()))
            value = probe()
            if value:
                return value
            time.sleep(0.5)
        raise AssertionError("no %s after %.0f s; the log:\n%s" % (what, STARTUP_S, self.tail()))

    def tail(self):
        text = self.log.read_text(errors="replace") if self.log.exists() else ""
        return "\n".join(text.splitlines()[-30:])

    def _master_uri(self):
        found = re.search(r"ROS_MASTER_URI=(http://[^\s\x1b]+)", self.log.read_text(errors="replace")) \
            if self.log.exists() else None
        return found.group(1) if found else None

    def _registered(self):
        entries = [p.name for p in self.registry.glob("*") if p.name.isdigit()] if self.registry.exists() else []
        return int(entries[0]) if len(entries) == 1 else None

    def inside(self, *cmd):
        """Runs cmd where the stack's graph is: its own namespace, or A when open."""
        if self.namespace_pid:
            return sh("nsenter", "--target", str(self.namespace_pid), "--net", *cmd)
        return self.net.run(self.net.a, *cmd)

    def _graph_with_manager(self):
        try:
            graph = json.loads(self.inside(PYTHON, str(PROBE), "ports", self.master_uri))
        except (AssertionError, ValueError):
            return None
        manager = graph["nodes"].get(MANAGER)
        return graph if manager and manager["xmlrpc"] and manager["tcpros"] else None

    def every_port(self):
        ports = {self.ports["master"]}
        for node in self.ports["nodes"].values():
            ports.update(p for p in [node["xmlrpc"]] + node["tcpros"] if p)
        return sorted(ports)

    def stop(self):
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGINT)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()
        self.out.close()
