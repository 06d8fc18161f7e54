"""The campaign's parts without a flight: the plan and the sweep's grid, Wilson intervals, the
tables, which parameter differences a warm stack can reset, the worker fingerprint's comparison,
and scripts/isolated.sh ending what its command left in the namespace."""
import json
import os
import subprocess
import time

import pytest
import yaml

from conftest import ROOT, in_workspace, live, workspace_env

from imav_campaign import paths, plan as P, stack as S, stats, worker as W


@pytest.fixture(scope="module")
def arena():
    with open(paths.ARENA) as f:
        return yaml.safe_load(f)


def test_wilson_interval():
    # Known values (z = 1.96): 0/10, 10/10, 5/10, 45/50.
    for (k, n), (lo, hi) in {(0, 10): (0.0, 0.2775), (10, 10): (0.7225, 1.0), (5, 10): (0.2366, 0.7634),
                             (45, 50): (0.7864, 0.9565)}.items():
        got = stats.wilson(k, n)
        assert got == pytest.approx((lo, hi), abs=1e-4), (k, n, got)
    assert stats.wilson(0, 0) == (0.0, 1.0)


def test_plan_grid_and_flights(arena):
    sweeps = [list(P.parse_sweep("image_noise=0,2,5,10")), list(P.parse_sweep("entry=window,door"))]
    plan = {"runs": 3, "seed": 4, "sweeps": sweeps, "extra": {"pnp_method": "rpnp"}, "pose_source": "ekf",
            "entry": "window"}
    flights = P.make_flights(plan, arena)
    assert len(flights) == 4 * 2 * 3 and len({f["key"] for f in flights}) == len(flights)
    # Every cell flies the same runs: seeds and starts depend on the run alone.
    for run in range(3):
        mine = [f for f in flights if f["run"] == run]
        assert len({(f["args"]["seed"], f["args"]["start_x"], f["args"]["start_yaw"]) for f in mine}) == 1
        assert {(f["args"]["image_noise"], f["args"]["entry"]) for f in mine} == {
            (n, e) for n in ("0", "2", "5", "10") for e in ("window", "door")}
        assert all(f["args"]["pnp_method"] == "rpnp" for f in mine)
    # As the campaign has always drawn them, and repeatable.
    assert flights[0]["drawn"] == P.draw_run(0, 4, arena)
    assert P.make_flights(plan, arena) == flights
    assert P.cells([]) == [{}]
    assert [f["key"] for f in P.make_flights(dict(plan, sweeps=[]), arena)] == ["r000", "r001", "r002"]
    for bad in ("image_noise", "image_noise=", "image_noise=1,,2", "x=1,1"):
        with pytest.raises(ValueError):
            P.parse_sweep(bad)
    assert "image_noise" in P.launch_arguments(paths.MISSION_LAUNCH)


def test_tables(arena):
    centre = arena["landing_zone"]["centre"]
    ok = {"success": True, "reason": "completed", "crossed": True, "collisions": 0, "sim_time_s": 25.0,
          "wall_time_s": 3.0, "final_position": [centre[0] + 0.3, centre[1] + 0.4, 0.0], "entry": "window"}
    bad = dict(ok, success=False, reason="collision", collisions=2)
    by_cell = {0: [{"result": ok}, {"result": bad}], 1: [{"result": None, "error": "x"}]}
    grid = [{"image_noise": "0"}, {"image_noise": "5"}]
    table = stats.sweep_table(grid, by_cell, arena, 2)
    assert table[0]["successes"] == 1 and table[0]["success_rate"] == 0.5
    assert table[0]["landing_error_m"]["mean"] == pytest.approx(0.5)
    assert table[0]["runs_with_collision"] == 1 and table[0]["collisions"] == 2
    assert table[1]["no_result"] == 1 and table[1]["missing"] == 1 and table[1]["success_rate"] == 0.0
    md = stats.sweep_markdown(table, ["image_noise"], "t")
    assert "| 0 | 2 | 50.0 % (1/2) |" in md
    assert stats.sweep_csv(table, ["image_noise"]).splitlines()[1].startswith("0,2,1,0.5,")


def test_what_a_warm_stack_can_reset():
    model = S.LaunchModel(paths.MISSION_LAUNCH)
    base = {"headless": "true", "seed": "3", "start_x": "1.5", "image_noise": "2.0", "entry": "window",
            "exit_when_done": "false", "result": "/tmp/a.json"}
    t = time.monotonic()
    current = model.evaluate(base)
    assert time.monotonic() - t < 5.0
    changes = S.reset_plan(current, model.evaluate(dict(base, seed="4", image_noise="5", entry="door",
                                                        result="/tmp/b.json", ambient="0.4")))
    assert changes == {"/simulator/seed": 4, "/simulator/image_noise_sigma": 5, "/mission/entry": "door",
                       "/mission/result_file": "/tmp/b.json", "/simulator/ambient": 0.4}, changes
    assert type(changes["/simulator/seed"]) is int
    # Read once at start-up, or other nodes: a new launch.
    for other in ({"pnp_method": "rpnp"}, {"pose_source": "ground_truth"}, {"record": "true"},
                  {"command_latency_frames": "0"}):
        assert S.reset_plan(current, model.evaluate(dict(base, **other))) is None, other
    assert S.resettable("/simulator/anything") and not S.resettable("/ekf/pnp_method")
    assert not S.resettable("/mission/pose_source") and S.resettable("/mission/entry")


def test_fingerprint_differences():
    fp = W.fingerprint()
    assert fp["repo"] == str(ROOT) and fp["render"] and fp["llvmpipe_caps"], fp
    assert "LP_NATIVE_VECTOR_WIDTH=256" in fp["render_env"]
    assert W.differences(fp, dict(fp, host="elsewhere", pid=1)) == []
    diff = W.differences(fp, dict(fp, commit="0" * 40, render="x"))
    assert [d[0] for d in diff] == ["commit", "render"]


def test_isolated_sh_ends_what_its_command_left():
    """A process that outlived its command in the namespace (setsid: in no process group of ours,
    as roslaunch's nodes) is ended when the command ends; outside, nothing is touched."""
    outside = subprocess.Popen(["sleep", "60"])
    try:
        done = subprocess.run(in_workspace(ROOT / "scripts" / "isolated.sh", "bash", "-c",
                                           "setsid sleep 300 & echo $!; exit 3"),
                              env=workspace_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        assert done.returncode == 3, done.stderr
        left = int(done.stdout.split()[0])
        assert not live([left]), "the setsid'd process outlived its namespace's command"
        assert live([outside.pid]), "a process outside the namespace was ended"
    finally:
        outside.kill()
        outside.wait()
