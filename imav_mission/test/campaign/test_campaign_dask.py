"""The campaign on Dask distributed, end to end, on loopback (the issue's acceptance).

A real `dask scheduler` and two `dask worker` processes (conftest.py). In order:
1. a local run (the default local cluster, every flight a fresh launch) of a 6-flight campaign:
   the reference;
2. the same campaign on the Dask cluster, warm (stacks reset between flights), with a third worker
   whose rendering differs (GALLIUM_OVERRIDE_CPU_CAPS): every flight's result equals the local
   run's bit for bit (final position, decisions, command digest, everything but wall-clock times),
   the third worker is refused by name and flies nothing;
3. a warm flight (one that came after a reset) equals a plain `roslaunch` of its arguments;
4. --resume flies exactly the missing flights, and they equal the first ones;
5. a 2 x 2 sweep gives its table (Markdown, CSV, JSON) and its plot;
6. one worker killed by SIGKILL while a flight (a warm one) is in progress on it: all 6 results
   arrive, none twice, equal to the reference, the lost flight flown again on the other worker, and
   no process of the lost flight's stack is left.
7. the median overhead of the warm flights above is at most 1.0 s.
Also: everything Dask that we start (the local cluster) listens on 127.0.0.1 only.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import (PROFILE, RUNS, SEED, comparable, flight_records, in_workspace, live, plain_roslaunch, run_campaign,
                      workspace_env, CAMPAIGN)


@pytest.fixture(scope="module")
def reference(workdir):
    out = workdir / "local"
    text = run_campaign(out, "--runs", RUNS, "--seed", SEED, "--workers", "2", "--fresh", "--", PROFILE)
    records = flight_records(out)
    assert len(records) == RUNS, text
    assert all(r["result"] for r in records.values()), text
    return records


def assert_same_flights(records, reference, what):
    assert sorted(records) == sorted(reference), what
    for key, rec in records.items():
        ref = reference[key]
        assert rec["args"] == ref["args"], (what, key)
        assert rec["result"] is not None, (what, key, rec.get("error"))
        assert comparable(rec["result"]) == comparable(ref["result"]), (
            "%s: flight %s differs from the local run's:\n%s\n%s" % (what, key, comparable(rec["result"]),
                                                                    comparable(ref["result"])))


def listening(pids):
    """(address, port) of every TCP socket that the processes `pids` listen on."""
    inodes = set()
    for pid in pids:
        try:
            for fd in os.listdir("/proc/%d/fd" % pid):
                target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
                if target.startswith("socket:["):
                    inodes.add(target[8:-1])
        except OSError:
            continue
    found = []
    for table, family in (("/proc/net/tcp", 4), ("/proc/net/tcp6", 6)):
        with open(table) as f:
            for line in f.readlines()[1:]:
                parts = line.split()
                if parts[3] == "0A" and parts[9] in inodes:  # LISTEN
                    addr, port = parts[1].split(":")
                    found.append((_address(addr, family), int(port, 16)))
    return found


def _address(hexaddr, family):
    if family == 4:
        return ".".join(str(int(hexaddr[i:i + 2], 16)) for i in (6, 4, 2, 0))
    return hexaddr


def descendants(pid):
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            with open("/proc/%d/task/%d/children" % (p, p)) as f:
                todo += [int(c) for c in f.read().split()]
        except OSError:
            pass
    return out


def test_local_cluster_listens_on_loopback_only():
    from imav_campaign import cluster
    from distributed import Client
    local = cluster.start_local_cluster(1, "127.0.0.1:8787")
    try:
        with Client(local) as c:
            c.wait_for_workers(1, timeout=60)
            sockets = listening(descendants(os.getpid()))
        assert len(sockets) >= 3, sockets  # the scheduler, the nanny and the worker at least
        assert all(addr == "127.0.0.1" for addr, _ in sockets), sockets
    finally:
        cluster.close_local_cluster(local)


def test_dask_campaign_equals_the_local_run(reference, dask_cluster, workdir):
    # A third worker that would render other pixels: refused, by name, before any flight.
    dask_cluster.add_worker("w3-other-cpu", GALLIUM_OVERRIDE_CPU_CAPS="sse4.1")
    dask_cluster.wait_for_workers(3)
    sockets = listening([p.pid for p in dask_cluster.procs.values()])
    assert sockets and all(addr == "127.0.0.1" for addr, _ in sockets), sockets
    out = workdir / "dask"
    text = run_campaign(out, "--runs", RUNS, "--seed", SEED, "--scheduler", dask_cluster.address, "--keep-stacks", "--",
                        PROFILE)
    dask_cluster.stop("w3-other-cpu")
    refused = [line for line in text.splitlines() if line.startswith("refusing worker")]
    assert len(refused) == 1 and "name w3-other-cpu" in refused[0] and "llvmpipe_caps" in refused[0], text
    records = flight_records(out)
    assert_same_flights(records, reference, "dask campaign")
    workers = {r["worker"] for r in records.values()}
    assert len(workers) == 2, workers  # both admitted workers flew
    assert sum(1 for r in records.values() if r.get("warm_reset")) >= RUNS - 2, "warm stacks were not reset"
    summary = json.loads((out / "summary.json").read_text())["summary"]
    assert summary["flights"] == RUNS and summary["missing"] == 0 and not summary["lost"]


def test_warm_flight_equals_a_plain_roslaunch(workdir):
    records = flight_records(workdir / "dask")
    warm = [r for r in records.values() if r.get("warm_reset")]
    rec = warm[-1]
    plain = plain_roslaunch(workdir, rec["args"], "plain_" + rec["key"])
    assert comparable(plain) == comparable(rec["result"]), (comparable(plain), comparable(rec["result"]))


def test_resume_flies_only_the_missing(dask_cluster, workdir):
    out = workdir / "resumed"
    shutil.copytree(workdir / "dask", out)
    before = flight_records(out)
    gone = sorted(before)[1:3]
    for key in gone:
        (out / "flights" / (key + ".json")).unlink()
    text = run_campaign(out, "--resume", out, "--scheduler", dask_cluster.address, "--keep-stacks")
    assert re.search(r"resume: %d of %d flights .* flying the 2 missing" % (RUNS - 2, RUNS), text), text
    after = flight_records(out)
    assert sorted(after) == sorted(before)
    for key in gone:
        assert after[key]["task_wall_s"] != before[key]["task_wall_s"]  # flown again
        assert comparable(after[key]["result"]) == comparable(before[key]["result"])
    for key in set(before) - set(gone):
        assert after[key] == before[key]  # untouched


def test_sweep_two_by_two(dask_cluster, workdir):
    out = workdir / "sweep"
    text = run_campaign(out, "--runs", "1", "--seed", SEED, "--sweep", "image_noise=1,3", "--sweep",
                        "entry=window,door", "--scheduler", dask_cluster.address, "--keep-stacks", "--", PROFILE)
    table = json.loads((out / "sweep.json").read_text())
    assert [c["args"] for c in table["cells"]] == [
        {"image_noise": "1", "entry": "window"}, {"image_noise": "1", "entry": "door"},
        {"image_noise": "3", "entry": "window"}, {"image_noise": "3", "entry": "door"}], text
    for c in table["cells"]:
        assert c["flights"] == 1 and len(c["wilson95"]) == 2 and c["wilson95"][0] <= (c["success_rate"] or 0) <= c["wilson95"][1]
    md = (out / "sweep.md").read_text().splitlines()
    assert sum(1 for line in md if re.match(r"\| [13] \| (window|door) \|", line)) == 4, md
    assert len((out / "sweep.csv").read_text().splitlines()) == 5
    png = (out / "sweep.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    records = flight_records(out)
    entries = {k: r["args"]["entry"] for k, r in records.items()}
    assert sorted(entries.values()) == ["door", "door", "window", "window"]
    # The same run in every cell: one seed and start.
    assert len({(r["args"]["seed"], r["args"]["start_x"]) for r in records.values()}) == 1


def test_worker_killed_mid_flight(reference, dask_cluster, workdir):
    from imav_campaign import stack as S, worker as W
    out = workdir / "killed"
    log = open(workdir / "killed.log", "w")
    campaign = subprocess.Popen(in_workspace(CAMPAIGN, "--out", out, "--runs", RUNS, "--seed", SEED, "--scheduler",
                                             dask_cluster.address, "--", PROFILE), env=workspace_env(), stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
    victim = None
    try:
        with dask_cluster.client() as client:
            deadline = time.monotonic() + 240
            # A flight known to be in progress: flying for half a second, on a stack that flew before.
            while victim is None:
                assert time.monotonic() < deadline, "no flight in progress seen"
                assert campaign.poll() is None, "the campaign ended before a worker could be killed"
                for addr, flights in client.run(W.current_flights, on_error="return").items():
                    for key, f in (flights.items() if isinstance(flights, dict) else []):
                        if f["phase"] == "flying" and f["for_s"] >= 0.5 and f.get("flight_on_stack", 0) >= 1:
                            victim = dict(f, key=key, address=addr)
                            break
                    if victim:
                        break
                time.sleep(0.1)
        pids = S.live_processes(victim["netns"], victim["stack"])
        assert len(pids) >= 4, pids  # isolated.sh's shell, the agent, roslaunch, the master, the manager...
        os.kill(victim["pid"], signal.SIGKILL)
        killed_at = time.monotonic()
        # The lost flight's stack ends itself: no process of it is left.
        while live(pids) or S.live_processes(None, victim["stack"]):
            assert time.monotonic() - killed_at < 40, "processes of the lost flight left: %s" % (
                [(p, open("/proc/%d/cmdline" % p).read().replace("\0", " ")[:120]) for p in live(pids)])
            time.sleep(0.2)
        campaign.wait(timeout=300)
    finally:
        if campaign.poll() is None:
            os.killpg(campaign.pid, signal.SIGKILL)
            campaign.wait()
        log.close()
    text = (workdir / "killed.log").read_text()
    assert campaign.returncode == 0, text[-6000:]
    records = flight_records(out)
    assert_same_flights(records, reference, "campaign with a worker killed")
    assert records[victim["key"]]["worker"] != victim["address"], "the lost flight's record comes from the dead worker"
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["runs"]) == RUNS and len({r["key"] for r in summary["runs"]}) == RUNS
    assert summary["summary"]["retried"] >= 1, summary["summary"]
    assert "worker %s lost" % victim["address"] in text, text[-3000:]


def test_warm_overhead_per_flight(workdir):
    """The issue's target: at most 1.0 s per warm flight beyond the mission's own wall time (the
    median over this file's warm flights, two at a time on this machine; docs/results/
    campaign_overhead.md has the benchmark)."""
    import statistics
    overheads = [r["overhead_s"] for d in ("dask", "sweep", "killed") if (workdir / d).exists()
                 for r in flight_records(workdir / d).values() if r.get("warm_reset") and r.get("overhead_s") is not None]
    assert len(overheads) >= 6, overheads
    assert statistics.median(overheads) <= 1.0, sorted(overheads)
