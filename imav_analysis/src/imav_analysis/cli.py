"""imav_analyze: one bag of the stack against its ground truth. Exit 0 when every requested check
passes, 1 when one is missed, 2 for input the analysis cannot use (the message says which)."""
import argparse
import math
import os
import re
import sys

from . import checks as checks_mod
from . import figures, report
from .analysis import Options, analyse
from .bagdata import read_bag
from .config import Arena, Camera, default_config_path
from .errors import InputError
from .names import Names
from .trajectory import write_tum

EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2


def _positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"'{text}' must be a positive number")
    return v


def _source_limit(text):
    source, sep, value = text.partition("=")
    if not sep or not source:
        raise argparse.ArgumentTypeError(f"'{text}' is not SOURCE=METRES (e.g. rpnp=0.5, ekf=0.2, best=0.4)")
    return source, _positive(value)


def _name_map(text):
    out = {}
    for item in filter(None, text.split(",")):
        key, sep, value = item.partition("=")
        if not sep or key not in report.PAPER_TABLE or not value:
            raise argparse.ArgumentTypeError(
                f"'{item}' is not PAPER=OURS with PAPER one of {', '.join(report.PAPER_TABLE)}")
        out[key] = value
    return out


def parser():
    p = argparse.ArgumentParser(
        prog="imav_analyze",
        description="Evaluates every PnP method and the EKF in a bag against the simulator's ground truth "
                    "(the paper's Table I and Figures 3 and 5), the detector's corners, the Cramér-Rao bound; "
                    "exports TUM trajectories. Exit 0: all checks pass; 1: a check missed; 2: unusable input.",
        epilog="Association: an estimate takes the ground-truth sample with its stamp; else, when both "
               "neighbours lie within the tolerance, the truth interpolated between them (linear, slerp); "
               "else the nearer within tolerance; else it is unmatched (counted).")
    p.add_argument("bag", help="the rosbag to analyse")
    p.add_argument("--out", help="output directory (default: <bag without .bag>_analysis beside the bag)")
    p.add_argument("--tolerance", type=_positive, default=0.01, metavar="S",
                   help="stamp association tolerance, seconds (default 0.01, as evo)")
    p.add_argument("--arena", help="arena file for the façade and frame corners (default: imav_common's arena.yaml)")
    p.add_argument("--camera-info", help="camera_info YAML (default: imav_common's ardrone_front.yaml)")
    p.add_argument("--camera-mount", help="camera mount YAML (default: imav_common's front_camera_mount.yaml)")
    p.add_argument("--names-header", help="names.h to read topic names from (default: imav_common's)")
    p.add_argument("--namespace", default="", help="namespace the stack's topics were recorded under")
    p.add_argument("--sigma-px", type=_positive, metavar="PX",
                   help="corner noise for the Cramér-Rao bound (default: the measured corner error)")
    p.add_argument("--best", metavar="METHOD", help="single-frame method to bound and compare the EKF with "
                                                    "(default: the one with the lowest position RMS)")
    p.add_argument("--bin-width", type=_positive, default=1.0, metavar="M", help="distance bin width (default 1 m)")
    p.add_argument("--require", action="append", default=[], metavar="TOPIC",
                   help="refuse the bag unless it holds TOPIC (repeatable)")
    p.add_argument("--paper-names", type=_name_map, default={}, metavar="PAPER=OURS,...",
                   help="our method names for the paper's iterative, rpnp, epnp (default: the same names)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    g = p.add_argument_group("checks (any missed: exit 1)")
    g.add_argument("--max-rms", type=_source_limit, action="append", default=[], metavar="SOURCE=M",
                   help="position RMS of SOURCE (a method, ekf, or best) at most M metres (repeatable)")
    g.add_argument("--max-ekf-ratio", type=_positive, metavar="R",
                   help="EKF position RMS at most R times the best single-frame method's, over that method's span")
    g.add_argument("--max-crb-ratio", type=_positive, metavar="R",
                   help="best single-frame method's RMS at most R times the Cramér-Rao bound on the same frames")
    g.add_argument("--expect-methods", type=lambda s: [m for m in s.split(",") if m], default=[],
                   metavar="A,B,...", help="these methods must have matched estimates")
    g.add_argument("--min-detection-rate", type=_positive, metavar="F",
                   help="fraction of images with a landmark at least F")
    g.add_argument("--max-corner-rms", type=_positive, metavar="PX",
                   help="detector corner RMS error at most PX pixels")
    return p


def _file_name(name):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)


def write_outputs(results, data, checks, out, no_figures, paper_names):
    os.makedirs(os.path.join(out, "tum"), exist_ok=True)
    write_tum(data.ground_truth, os.path.join(out, "tum", "ground_truth.tum"))
    for name, ev in results.evaluations.items():
        write_tum(ev.estimate, os.path.join(out, "tum", _file_name(name) + ".tum"))
    table = report.markdown(results, checks)
    paper = report.paper_markdown(results, paper_names)
    with open(os.path.join(out, "table.md"), "w", encoding="utf-8") as f:
        f.write(f"# {os.path.basename(data.path)}\n\n{table}\n## The paper's Table I beside ours\n\n{paper}\n"
                f"## Error against distance to the façade\n\n{report.distance_markdown(results)}")
    with open(os.path.join(out, "paper_table.md"), "w", encoding="utf-8") as f:
        f.write(paper)
    report.write_csv(report.table_rows(results), report.COLUMNS, os.path.join(out, "table.csv"))
    report.write_csv(results.distance_bins, ["source", "from_m", "to_m", "n", "rms", "median"],
                     os.path.join(out, "distance_bins.csv"))
    report.write_json(results, checks, os.path.join(out, "results.json"))
    if not no_figures:
        figures.estimates_vs_truth(results, data.ground_truth, os.path.join(out, "fig3_estimates.png"))
        figures.absolute_error(results, data.ground_truth, os.path.join(out, "fig5_abs_error.png"))
        figures.error_vs_distance(results, os.path.join(out, "error_vs_distance.png"))
        figures.bound_along_flight(results, data.ground_truth, os.path.join(out, "crb_bound.png"))
    return table, paper


def run(argv):
    args = parser().parse_args(argv)
    names = Names(args.names_header, args.namespace)
    arena = Arena(args.arena or default_config_path("arena.yaml"))
    camera = Camera(args.camera_info or default_config_path("ardrone_front.yaml"),
                    args.camera_mount or default_config_path("front_camera_mount.yaml"))
    data = read_bag(args.bag, names, args.require)
    if args.best and args.best not in data.pnp:
        raise InputError(f"--best {args.best}: the bag has no such method (it has: {', '.join(data.pnp) or 'none'})")
    results = analyse(data, arena, camera, Options(args.tolerance, args.bin_width, args.sigma_px, args.best),
                      names.world_frame)
    checks = checks_mod.evaluate(results, args.max_rms, args.max_ekf_ratio, args.max_crb_ratio, args.expect_methods,
                                 args.min_detection_rate, args.max_corner_rms)
    out = args.out or os.path.splitext(args.bag)[0] + "_analysis"
    try:
        table, paper = write_outputs(results, data, checks, out, args.no_figures, args.paper_names)
    except OSError as e:
        raise InputError(f"cannot write the results to {out}: {e.strerror or e}")
    print(table)
    print(paper)
    print(f"imav_analyze: results in {out}")
    failed = [c for c in checks if not c["passed"]]
    for c in failed:
        print(f"imav_analyze: check missed: {c['name']}: {c['detail']}", file=sys.stderr)
    return EXIT_CHECK_FAILED if failed else 0


def main(argv=None):
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except InputError as e:
        print(f"imav_analyze: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
