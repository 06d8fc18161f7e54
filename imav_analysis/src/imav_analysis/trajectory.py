"""Timed poses, their association with ground truth by stamp, and the TUM export."""
import numpy as np

from . import rotations


class Trajectory:
    """Poses of one source: stamps (int ns), positions (N, 3), orientations (N, 4, x y z w), and
    for each the time the bag received it (int ns) for latency. Sorted by stamp, stamps unique
    (a repeated stamp keeps its last message, as a consumer that overwrites by stamp would).
    position_cov (N, 3, 3), when the source reports one (the EKF), or None."""

    def __init__(self, name, stamps_ns, positions, quaternions, received_ns=None, position_cov=None):
        self.name = name
        t = np.asarray(stamps_ns, dtype=np.int64).reshape(-1)
        p = np.asarray(positions, dtype=float).reshape(-1, 3)
        q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
        r = t.copy() if received_ns is None else np.asarray(received_ns, dtype=np.int64).reshape(-1)
        order = np.argsort(t, kind="stable")
        t, p, q, r = t[order], p[order], q[order], r[order]
        last = np.ones(len(t), dtype=bool)
        last[:-1] = t[1:] != t[:-1]
        self.duplicates = int(np.count_nonzero(~last))
        self.stamps_ns, self.positions, self.quaternions, self.received_ns = t[last], p[last], q[last], r[last]
        self.position_cov = None
        if position_cov is not None:
            self.position_cov = np.asarray(position_cov, dtype=float).reshape(-1, 3, 3)[order][last]

    def __len__(self):
        return len(self.stamps_ns)

    @property
    def times(self):
        return self.stamps_ns.astype(float) * 1e-9

    def latencies(self):
        """Seconds from the described moment (stamp) to the bag's receive time."""
        return (self.received_ns - self.stamps_ns).astype(float) * 1e-9

    def subset(self, mask):
        cov = None if self.position_cov is None else self.position_cov[mask]
        return Trajectory(self.name, self.stamps_ns[mask], self.positions[mask], self.quaternions[mask],
                          self.received_ns[mask], cov)


def associate(reference, stamps_ns, tolerance_s):
    """Ground truth at the given stamps.

    A stamp equal to a reference stamp takes that sample. Otherwise, when both neighbours lie within
    the tolerance, the reference is interpolated between them (position linearly, orientation by
    slerp); when only one does, the nearer within tolerance is taken; else the stamp is unmatched.
    Returns (matched mask, positions (M, 3), quaternions (M, 4)) for the matched stamps."""
    stamps_ns = np.asarray(stamps_ns, dtype=np.int64)
    ref_t = reference.stamps_ns
    n = len(ref_t)
    if n == 0 or len(stamps_ns) == 0:
        return np.zeros(len(stamps_ns), dtype=bool), np.zeros((0, 3)), np.zeros((0, 4))
    tol = int(round(tolerance_s * 1e9))
    nxt = np.searchsorted(ref_t, stamps_ns, side="left")
    prv = nxt - 1
    has_next = nxt < n
    has_prev = prv >= 0
    nxt_c, prv_c = np.minimum(nxt, n - 1), np.maximum(prv, 0)
    dt_next = np.where(has_next, ref_t[nxt_c] - stamps_ns, np.iinfo(np.int64).max)
    dt_prev = np.where(has_prev, stamps_ns - ref_t[prv_c], np.iinfo(np.int64).max)
    exact = dt_next == 0
    between = ~exact & (dt_next <= tol) & (dt_prev <= tol)
    nearest_next = ~exact & ~between & (dt_next <= tol) & (dt_next <= dt_prev)
    nearest_prev = ~exact & ~between & ~nearest_next & (dt_prev <= tol)
    matched = exact | between | nearest_next | nearest_prev

    # Interpolation weight from the previous sample (0) to the next (1); the other cases pick one.
    span = np.where(between, ref_t[nxt_c] - ref_t[prv_c], 1)
    w = np.where(between, dt_prev / span, np.where(nearest_prev, 0.0, 1.0))
    lo = np.where(exact | nearest_next, nxt_c, prv_c)
    hi = np.where(between, nxt_c, lo)
    sel = matched
    p_lo, p_hi, ws = reference.positions[lo[sel]], reference.positions[hi[sel]], w[sel]
    positions = np.where(between[sel, None], p_lo + (p_hi - p_lo) * ws[:, None], p_lo)
    q_lo, q_hi = reference.quaternions[lo[sel]], reference.quaternions[hi[sel]]
    quats = np.where(between[sel, None], rotations.slerp(q_lo, q_hi, ws), rotations.normalised(q_lo))
    return matched, positions, quats


def tum_lines(trajectory):
    """TUM format, one pose a line: `t tx ty tz qx qy qz qw` (seconds, metres; w last)."""
    lines = []
    for t, p, q in zip(trajectory.stamps_ns, trajectory.positions, trajectory.quaternions):
        sec, nsec = divmod(int(t), 1_000_000_000)
        lines.append(f"{sec}.{nsec:09d} " + " ".join(f"{v:.9f}" for v in (*p, *q)))
    return lines


def write_tum(trajectory, path):
    with open(path, "w", encoding="utf-8") as f:
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for line in tum_lines(trajectory):
            f.write(line + "\n")
