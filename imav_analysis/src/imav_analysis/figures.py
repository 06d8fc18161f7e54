"""The paper's figures as PNG: estimate against ground truth per axis (its Figure 3), absolute error
per axis over time (Figure 5), and the error against distance to the façade."""
import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import EKF  # noqa: E402
from .metrics import AXES  # noqa: E402


def _grid(n_rows, title):
    fig, axes = plt.subplots(n_rows, 3, figsize=(13, 2.6 * n_rows + 0.8), sharex=True, squeeze=False)
    fig.suptitle(title)
    return fig, axes


def _save(fig, path):
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.45 / fig.get_size_inches()[1]))  # room for the title
    fig.savefig(path, dpi=110)
    plt.close(fig)


def estimates_vs_truth(results, ground_truth, path):
    evs = list(results.evaluations.values())
    fig, axes = _grid(max(len(evs), 1), "Estimate against ground truth, per axis (paper's Figure 3)")
    t0 = ground_truth.times[0]
    for row, ev in enumerate(evs):
        for k in range(3):
            ax = axes[row, k]
            ax.plot(ground_truth.times - t0, ground_truth.positions[:, k], "k-", lw=1.0, label="ground truth")
            style = "-" if ev.name == EKF else "."  # the filter's output is continuous
            ax.plot(ev.times - t0, ev.matched.positions[:, k], style, ms=2.5, lw=1.0, label=ev.name)
            ax.set_ylabel(f"{ev.name}: {AXES[k]} (m)")
            ax.grid(alpha=0.3)
        axes[row, 0].legend(loc="best", fontsize=7)
    for k in range(3):
        axes[-1, k].set_xlabel("time (s)")
    _save(fig, path)


def absolute_error(results, ground_truth, path):
    evs = list(results.evaluations.values())
    fig, axes = _grid(max(len(evs), 1), "Absolute position error per axis (paper's Figure 5)")
    t0 = ground_truth.times[0]
    for row, ev in enumerate(evs):
        for k in range(3):
            ax = axes[row, k]
            ax.plot(ev.times - t0, np.abs(ev.errors[:, k]), ".", ms=2.5)
            ax.set_ylabel(f"{ev.name}: |e_{AXES[k]}| (m)")
            ax.grid(alpha=0.3)
    for k in range(3):
        axes[-1, k].set_xlabel("time (s)")
    _save(fig, path)


def error_vs_distance(results, path):
    fig, ax = plt.subplots(figsize=(8, 5))
    for ev in results.evaluations.values():
        d = results.facade_x - ev.gt_positions[:, 0]
        line = ax.plot(d, np.linalg.norm(ev.errors, axis=1), ".", ms=2.5, alpha=0.5, label=ev.name)[0]
        bins = [b for b in results.distance_bins if b["source"] == ev.name]
        if bins:
            centres = [(b["from_m"] + b["to_m"]) / 2 for b in bins]
            ax.plot(centres, [b["rms"] for b in bins], "-o", color=line.get_color(), ms=4)
    ax.set_xlabel("distance to the façade (m)")
    ax.set_ylabel("3D position error (m); lines: RMS per bin")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8)
    _save(fig, path)


def bound_along_flight(results, ground_truth, path):
    """The best single-frame method's 3D error beside the Cramér-Rao bound at the same frames."""
    stamps, bounds = results.bound_series
    ev = results.evaluations.get(results.best)
    if ev is None or len(stamps) == 0:
        return False
    t0 = ground_truth.times[0]
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(ev.times - t0, np.linalg.norm(ev.errors, axis=1), ".", ms=2.5, label=f"{ev.name}: |e|")
    ax.plot(stamps * 1e-9 - t0, bounds, "r-", lw=1.0, label="Cramér-Rao bound, sqrt(trace Cov_p)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("position error (m)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8)
    _save(fig, path)
    return True
