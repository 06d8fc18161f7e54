"""Error statistics of one estimate source against ground truth, as the paper's Table I states them.

Position error e = estimate - ground truth (world, metres). The paper's "SRMQ" is the RMS of |e|
(3D); its "Max" and "Min" are the largest and smallest per-axis absolute error over the flight,
with the axis where they occur. Standard deviations are population ones (numpy's default, as evo)."""
import numpy as np

from . import rotations
from .trajectory import associate

AXES = "xyz"


def position_stats(errors, times):
    """Statistics of position errors (N, 3) at times (N,), seconds. Empty input gives n = 0 only."""
    errors = np.asarray(errors, dtype=float).reshape(-1, 3)
    n = len(errors)
    if n == 0:
        return {"n": 0}
    norm = np.linalg.norm(errors, axis=1)
    absolute = np.abs(errors)
    i_max, i_min = np.argmax(absolute), np.argmin(absolute)  # over the flattened (N, 3)
    return {
        "n": n,
        "rms": float(np.sqrt(np.mean(norm ** 2))),
        "rms_axis": {a: float(v) for a, v in zip(AXES, np.sqrt(np.mean(errors ** 2, axis=0)))},
        "mean_axis": {a: float(v) for a, v in zip(AXES, np.mean(errors, axis=0))},
        "mean": float(np.mean(norm)),
        "std": float(np.std(norm)),
        "median": float(np.median(norm)),
        "max_3d": float(np.max(norm)),
        "max_abs": float(absolute.flat[i_max]),
        "max_abs_axis": AXES[i_max % 3],
        "max_abs_time": float(times[i_max // 3]),
        "min_abs": float(absolute.flat[i_min]),
        "min_abs_axis": AXES[i_min % 3],
        "min_abs_time": float(times[i_min // 3]),
    }


def orientation_stats(angles_rad):
    if len(angles_rad) == 0:
        return {"n": 0}
    deg = np.degrees(np.asarray(angles_rad, dtype=float))
    return {"n": len(deg), "rms_deg": float(np.sqrt(np.mean(deg ** 2))), "mean_deg": float(np.mean(deg)),
            "median_deg": float(np.median(deg)), "max_deg": float(np.max(deg))}


def latency_stats(latencies_s):
    if len(latencies_s) == 0:
        return {"n": 0}
    lat = np.asarray(latencies_s, dtype=float)
    return {"n": len(lat), "mean_s": float(np.mean(lat)), "median_s": float(np.median(lat)),
            "max_s": float(np.max(lat)), "min_s": float(np.min(lat))}


class Evaluation:
    """One source matched to ground truth: the matched estimates, their ground truth and errors."""

    def __init__(self, estimate, ground_truth, tolerance_s):
        matched, gt_p, gt_q = associate(ground_truth, estimate.stamps_ns, tolerance_s)
        self.name = estimate.name
        self.estimate = estimate
        self.unmatched = int(np.count_nonzero(~matched))
        self.matched = estimate.subset(matched)
        self.gt_positions = gt_p
        self.gt_quaternions = gt_q
        self.errors = self.matched.positions - gt_p
        self.angles = rotations.angle_between(gt_q, self.matched.quaternions) if len(gt_q) else np.zeros(0)

    @property
    def times(self):
        return self.matched.times

    def summary(self):
        return {
            "estimates": len(self.estimate),
            "matched": len(self.matched),
            "unmatched": self.unmatched,
            "duplicate_stamps": self.estimate.duplicates,
            "position": position_stats(self.errors, self.times),
            "orientation": orientation_stats(self.angles),
            "latency": latency_stats(self.estimate.latencies()),
        }


def distance_bins(evaluations, facade_x, bin_width):
    """RMS of the 3D position error per bin of distance to the façade (facade_x - ground truth x).

    Bins are [k w, (k + 1) w) over the distances the flight covered; empty bins are left out."""
    rows = []
    all_d = np.concatenate([facade_x - e.gt_positions[:, 0] for e in evaluations] or [np.zeros(0)])
    if len(all_d) == 0:
        return rows
    k0, k1 = int(np.floor(all_d.min() / bin_width)), int(np.floor(all_d.max() / bin_width))
    for ev in evaluations:
        d = facade_x - ev.gt_positions[:, 0]
        k = np.floor(d / bin_width).astype(int)
        norm = np.linalg.norm(ev.errors, axis=1)
        for b in range(k0, k1 + 1):
            sel = k == b
            if np.any(sel):
                rows.append({"source": ev.name, "from_m": b * bin_width, "to_m": (b + 1) * bin_width,
                             "n": int(np.count_nonzero(sel)), "rms": float(np.sqrt(np.mean(norm[sel] ** 2))),
                             "median": float(np.median(norm[sel]))})
    return rows
