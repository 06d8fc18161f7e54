"""The whole analysis of one bag: every source against ground truth, the detector, the bound."""
import os

import numpy as np

from . import crb
from .detector import corner_stats, detection_rate
from .metrics import Evaluation, distance_bins, position_stats

EKF = "ekf"


class Options:
    def __init__(self, tolerance_s=0.01, bin_width_m=1.0, sigma_px=None, best=None):
        self.tolerance_s = tolerance_s
        self.bin_width_m = bin_width_m
        self.sigma_px = sigma_px
        self.best = best


class Results:
    """What the reports, figures and checks read."""

    def __init__(self):
        self.evaluations = {}   # source name -> Evaluation (the PnP methods, then "ekf")
        self.methods = []       # the PnP methods, in name order
        self.summaries = {}     # source name -> summary dict
        self.best = None        # the single-frame method with the lowest position RMS
        self.ekf_ratio = None   # EKF RMS / best method's RMS, over the best method's time span
        self.ekf_window = {}    # the EKF's statistics over that span
        self.detector = {}
        self.corners = {}
        self.bound = {}
        self.bound_series = (np.zeros(0, dtype=np.int64), np.zeros(0))
        self.distance_bins = []
        self.facade_x = 0.0
        self.info = {}
        self.warnings = []      # things a reader of the table must know


def _corner_points(data, arena, stamp):
    """The world corners the PnP saw at this image: the detector's valid corners of known
    landmarks, else (no detector in the bag) the simulator's valid ones."""
    source = data.detections.get(stamp)
    if source is None:
        truth = data.gt_corners.get(stamp)
        source = list(truth.values()) if truth else []
    pts = [arena.corners[lm.id][lm.valid] for lm in source if lm.id in arena.corners]
    return np.vstack(pts) if pts else np.zeros((0, 3))


def _sigma(options, corners, data):
    if options.sigma_px is not None:
        return options.sigma_px, "--sigma-px"
    if corners.get("n"):
        return corners["rms_per_coordinate_px"], "detector corner error (RMS per coordinate)"
    sig = [s for lms in data.detections.values() for lm in lms for s, v in zip(lm.sigma, lm.valid) if v]
    sig = [s for s in sig if np.isfinite(s) and s > 0]
    if sig:
        return float(np.sqrt(np.mean(np.square(sig)))), "detector's reported sigma_px (RMS)"
    return None, "none: give --sigma-px or record ground_truth/corners"


def _bound(results, data, arena, camera, options):
    ev = results.evaluations.get(results.best)
    sigma, source = _sigma(options, results.corners, data)
    out = {"method": results.best, "sigma_px": sigma, "sigma_source": source}
    if ev is None or sigma is None or not (sigma > 0):
        out["note"] = "not computed: " + ("no single-frame method with estimates" if ev is None else source)
        return out
    frames = [(t, p, q, _corner_points(data, arena, t))
              for t, p, q in zip(ev.matched.stamps_ns, ev.gt_positions, ev.gt_quaternions)]
    stamps, bounds, skipped = crb.flight_bound(camera, frames, sigma)
    results.bound_series = (stamps, bounds)
    # The bound takes the corners the detector marked valid, as the PnP does; where the method
    # reports another count, the bound describes a different problem: say how often.
    used = data.pnp_num_points.get(results.best, {})
    mismatched = sum(1 for t, _, _, pts in frames if used.get(t) and used[t] != len(pts))  # 0: not filled in
    out.update({"frames": len(stamps), "frames_skipped": skipped, "frames_point_count_mismatch": mismatched})
    if len(stamps) == 0:
        out["note"] = "not computed: no frame with at least three known corners in front of the camera"
        return out
    same = np.isin(ev.matched.stamps_ns, stamps)  # flight_bound keeps the order of the stamps
    norm = np.linalg.norm(ev.errors[same], axis=1)
    method_rms = float(np.sqrt(np.mean(norm ** 2)))
    bound_rms = float(np.sqrt(np.mean(bounds ** 2)))
    # Four coplanar corners admit a second pose: such gross errors, not noise, dominate an RMS, so
    # say how often the error exceeds three times the frame's bound (rare for Gaussian noise).
    out.update({"bound_rms_m": bound_rms, "bound_median_m": float(np.median(bounds)),
                "method_rms_m": method_rms, "method_median_m": float(np.median(norm)),
                "gross_error_rate": float(np.mean(norm > 3.0 * bounds)), "ratio": method_rms / bound_rms})
    return out


def _frame_warnings(data, world_frame):
    out = []
    for what, frames in (("ground truth", data.ground_truth_frames), ("ekf/odom", data.ekf_frames)):
        if frames[0] and frames[0] != world_frame:
            out.append(f"{what} is in frame '{frames[0]}', not '{world_frame}': compared as if it were")
    for m, n in data.pnp_non_finite.items():
        if n:
            out.append(f"{m}: {n} estimates marked ok carry a non-finite pose (left out)")
    if data.ekf_non_finite:
        out.append(f"ekf: {data.ekf_non_finite} non-finite poses (left out)")
    return out


def _ekf_against_best(ekf, best, best_rms):
    """The EKF over the stretch of flight where the best single-frame method gave estimates (before
    the first frame the filter has had no vision, and the method none either), and the ratio of
    its RMS to the method's."""
    t0, t1 = best.matched.stamps_ns[0], best.matched.stamps_ns[-1]
    inside = (ekf.matched.stamps_ns >= t0) & (ekf.matched.stamps_ns <= t1)
    stats = position_stats(ekf.errors[inside], ekf.times[inside])
    stats.update({"from_s": t0 * 1e-9, "to_s": t1 * 1e-9, "method": best.name})
    if not stats["n"]:
        return stats, None
    return stats, (stats["rms"] / best_rms if best_rms > 0 else float("inf"))


def analyse(data, arena, camera, options, world_frame="world"):
    r = Results()
    r.warnings = _frame_warnings(data, world_frame)
    r.facade_x = arena.facade_x
    r.methods = sorted(data.pnp)
    for m in r.methods:
        r.evaluations[m] = Evaluation(data.pnp[m], data.ground_truth, options.tolerance_s)
    if data.ekf is not None:
        r.evaluations[EKF] = Evaluation(data.ekf, data.ground_truth, options.tolerance_s)
    for name, ev in r.evaluations.items():
        s = ev.summary()
        if name in data.pnp:
            s["frames"] = data.pnp_frames if data.pnp_frames else None
            s["failures"] = data.pnp_failures.get(name, {})
            s["non_finite"] = data.pnp_non_finite.get(name, 0)
            s["success_rate"] = len(ev.estimate) / data.pnp_frames if data.pnp_frames else None
        else:
            s["non_finite"] = data.ekf_non_finite
            s["frames_id"] = list(data.ekf_frames)
        r.summaries[name] = s

    rated = [m for m in r.methods if r.summaries[m]["position"]["n"] > 0]
    if options.best is not None:
        r.best = options.best if options.best in rated else None
    elif rated:
        r.best = min(rated, key=lambda m: r.summaries[m]["position"]["rms"])
    if r.best and EKF in r.evaluations:
        r.ekf_window, r.ekf_ratio = _ekf_against_best(r.evaluations[EKF], r.evaluations[r.best],
                                                   r.summaries[r.best]["position"]["rms"])

    r.detector = detection_rate(data)
    r.corners = corner_stats(data)
    r.bound = _bound(r, data, arena, camera, options)
    r.distance_bins = distance_bins(list(r.evaluations.values()), arena.facade_x, options.bin_width_m)
    gt = data.ground_truth
    r.info = {
        # File names, not paths: a committed report must not carry the machine it was made on.
        "bag": os.path.basename(data.path),
        "ground_truth": {"poses": len(gt), "frames_id": list(data.ground_truth_frames),
                         "start_s": float(gt.times[0]), "end_s": float(gt.times[-1])},
        "pnp_source": data.pnp_source,
        "pnp_frames": data.pnp_frames,
        "tolerance_s": options.tolerance_s,
        "facade_x_m": arena.facade_x,
        "arena": os.path.basename(arena.path),
        "ekf_status_last": data.ekf_status,
        "warnings": r.warnings,
        "topics": {t: {"type": ty, "messages": n} for t, (ty, n) in sorted(data.topics.items())},
    }
    return r
