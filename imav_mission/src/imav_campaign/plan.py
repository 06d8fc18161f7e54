"""The flights of a campaign: a grid of launch arguments (the sweep's cells) x runs.

Run i of a campaign with seed S draws its conditions from random.Random(S * 100003 + i): the start
over the take-off area (6-12 m before the façade, +-3 m lateral, yaw +-30 deg), lighting and image
noise. Every cell flies the same runs (the same seeds and starts: common random numbers, so that
cells differ by their swept arguments only); a swept argument overrides the drawn value of the
same name, and so does an extra argument given after `--`.
"""
import hashlib
import itertools
import json
import random
import xml.etree.ElementTree as ET

# The drawn conditions, in the order they are passed to roslaunch.
DRAWN = ("seed", "start_x", "start_y", "start_yaw", "ambient", "sun", "exposure", "image_noise")


def draw_run(index, seed, arena):
    """The randomised conditions of run `index` (as the campaign has always drawn them)."""
    rng = random.Random(seed * 100003 + index)
    facade_x = arena["house"]["min"][0]
    takeoff = arena.get("points", {}).get("takeoff", [0.0, 0.0, 0.0])
    return {
        "seed": rng.randrange(1, 2**31),
        "start_x": round(facade_x - rng.uniform(6.0, 12.0), 3),
        "start_y": round(takeoff[1] + rng.uniform(-3.0, 3.0), 3),
        "start_yaw": round(rng.uniform(-30.0, 30.0), 2),
        "ambient": round(rng.uniform(0.40, 0.70), 3),
        "sun": round(rng.uniform(0.30, 0.60), 3),
        "exposure": round(rng.uniform(0.85, 1.15), 3),
        "image_noise": round(rng.uniform(1.0, 4.0), 2),
    }


def parse_sweep(text):
    """'name=v1,v2,...' -> (name, [v1, v2, ...]) with the values as strings, as roslaunch takes them."""
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name or not values:
        raise ValueError("a sweep is NAME=V1,V2,...: got %r" % text)
    vals = [v.strip() for v in values.split(",")]
    if any(not v for v in vals):
        raise ValueError("empty value in sweep %r" % text)
    if len(set(vals)) != len(vals):
        raise ValueError("a value twice in sweep %r" % text)
    return name, vals


def parse_extra(items):
    """['name:=value', ...] -> {name: value}."""
    out = {}
    for a in items:
        name, sep, value = a.partition(":=")
        if not sep or not name:
            raise ValueError("extra arguments are roslaunch arguments name:=value, got %r" % a)
        out[name] = value
    return out


def launch_arguments(launch_file):
    """The names of the arguments a launch file declares (top level, as roslaunch takes them)."""
    root = ET.parse(launch_file).getroot()
    return {a.get("name") for a in root.findall("arg")}


def cells(sweeps):
    """The grid: a list of {name: value} (one empty cell when nothing is swept), first sweep slowest."""
    names = [n for n, _ in sweeps]
    if len(set(names)) != len(names):
        raise ValueError("an argument swept twice: %s" % names)
    return [dict(zip(names, combo)) for combo in itertools.product(*[v for _, v in sweeps])]


def cell_label(cell):
    return ", ".join("%s=%s" % kv for kv in cell.items()) or "all"


def flight_key(cell_index, run_index, n_cells):
    return ("c%02d-r%03d" % (cell_index, run_index)) if n_cells > 1 else ("r%03d" % run_index)


def make_flights(plan, arena):
    """Every flight of the plan (a dict: runs, seed, sweeps [[name, [values]]], extra {name: value},
    pose_source, entry), in the order they are submitted: run by run, each run's cells together, so
    that a campaign stopped early still covers every cell."""
    grid = cells(plan["sweeps"])
    draws = [draw_run(i, plan["seed"], arena) for i in range(plan["runs"])]
    flights = []
    for i, drawn in enumerate(draws):
        for c, cell in enumerate(grid):
            args = {"headless": "true", "pose_source": plan["pose_source"], "entry": plan["entry"]}
            args.update({k: str(v) for k, v in drawn.items()})
            args.update(plan["extra"])
            args.update(cell)
            flights.append({"key": flight_key(c, i, len(grid)), "run": i, "cell": c, "cell_args": cell,
                            "drawn": drawn, "args": args})
    return flights


def plan_id(plan):
    """A short digest of the plan: the Dask keys of its flights, and what --resume checks."""
    return hashlib.sha1(json.dumps(plan, sort_keys=True).encode()).hexdigest()[:10]
