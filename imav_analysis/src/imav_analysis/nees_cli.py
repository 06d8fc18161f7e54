"""imav_nees: the EKF's position NEES over a Monte Carlo of recorded flights, against its 95 % band.
Exit 0 when the share of time bins inside the band reaches --min-inside and no more than
--max-above are above it (overconfident); 1 when not; 2 for input it cannot use."""
import argparse
import json
import math
import os
import sys

from .bagdata import read_bag
from .cli import _positive
from .errors import InputError
from .names import Names
from .nees import MonteCarlo, flight_nees


def _fraction(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not (math.isfinite(v) and 0.0 <= v <= 1.0):
        raise argparse.ArgumentTypeError(f"'{text}' must lie in [0, 1]")
    return v


def parser():
    p = argparse.ArgumentParser(prog="imav_nees", description=__doc__.splitlines()[0])
    p.add_argument("bags", nargs="+", help="one recorded flight per bag (record:=true), ground truth included")
    p.add_argument("--bin", type=_positive, default=0.5, metavar="S", help="time bin, seconds (default 0.5)")
    p.add_argument("--from", dest="from_s", type=float, default=4.0, metavar="S",
                   help="sim time from which bins count (default 4: after take-off and the first fix)")
    p.add_argument("--tolerance", type=_positive, default=0.01, metavar="S", help="ground-truth association, s")
    p.add_argument("--namespace", default="", help="namespace the stack's topics were recorded under")
    p.add_argument("--min-inside", type=_fraction, default=0.9, metavar="F",
                   help="share of bins whose mean NEES lies inside the band (default 0.9)")
    p.add_argument("--max-above", type=_fraction, default=0.05, metavar="F",
                   help="share of bins above the band, overconfident (default 0.05)")
    p.add_argument("--json", metavar="FILE", help="write the summary and every bin there")
    return p


def run(argv):
    args = parser().parse_args(argv)
    if len(args.bags) < 2:
        raise InputError("a Monte Carlo needs at least two flights")
    names = Names(None, args.namespace)
    flights = []
    for path in args.bags:
        data = read_bag(path, names)
        flights.append(flight_nees(os.path.basename(path), data.ekf, data.ground_truth, args.tolerance))
    mc = MonteCarlo(flights, args.bin, args.from_s)
    s = mc.summary()
    if not s["bins"]:
        raise InputError("no time bin holds poses of two flights or more")
    print(f"imav_nees: {s['flights']} flights, {s['bins']} bins of {args.bin} s from {args.from_s} s: "
          f"{100 * s['inside']:.1f} % inside the 95 % band, {100 * s['above']:.1f} % above (overconfident), "
          f"{100 * s['below']:.1f} % below; mean NEES {s['mean_nees']:.2f}, median {s['median_nees']:.2f} "
          f"(chi2 with {s['dof']} dof: mean {s['dof']})")
    for name, why in s["skipped"].items():
        print(f"imav_nees: {name}: poses left out: {why}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"summary": s, "bins": [dict(zip(("from_s", "flights", "mean_nees", "low", "high"), b))
                                              for b in mc.bins]}, f, indent=1)
    ok = s["inside"] >= args.min_inside and s["above"] <= args.max_above
    if not ok:
        print(f"imav_nees: check missed: inside {s['inside']:.3f} (at least {args.min_inside}), above "
              f"{s['above']:.3f} (at most {args.max_above})", file=sys.stderr)
    return 0 if ok else 1


def main(argv=None):
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except InputError as e:
        print(f"imav_nees: error: {e}", file=sys.stderr)
        return 2
