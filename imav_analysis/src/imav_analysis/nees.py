"""The EKF's position consistency over a Monte Carlo of flights (Bar-Shalom, Li and Kirubarajan,
Estimation with Applications to Tracking and Navigation, 2001, sec. 5.4).

For one flight, at each EKF pose matched with ground truth, the normalised estimation error squared
is e' P^-1 e, with e the position error and P the position block of the pose's covariance. A filter
whose covariance is right gives NEES ~ chi2(3). Over N flights, the mean NEES across the flights at
one instant, times N, is ~ chi2(3 N): the two-sided 95 % band on the mean is
[chi2_0.025(3 N) / N, chi2_0.975(3 N) / N]. Instants are bins of sim time, which starts at 0 in
every flight; a bin counts the flights that have a pose in it, and takes one sample per flight, its
first pose in the bin, so that the samples of a bin are independent as the band assumes."""
import math

import numpy as np

from .trajectory import associate

DOF = 3  # position only: the EKF's odometry and the ground truth share the world frame


def chi2_cdf(x, k):
    """P(chi2(k) <= x): the regularised lower incomplete gamma P(k/2, x/2), by its series below
    a + 1 and by the continued fraction of the upper one above (Numerical Recipes, sec. 6.2)."""
    if x <= 0.0:
        return 0.0
    a, y = 0.5 * k, 0.5 * x
    log_front = a * math.log(y) - y - math.lgamma(a)
    if y < a + 1.0:
        term = total = 1.0 / a
        n = a
        while abs(term) > 1e-15 * abs(total):
            n += 1.0
            term *= y / n
            total += term
        return math.exp(log_front) * total
    # Lentz's method for the continued fraction of Q(a, y).
    tiny = 1e-300
    b = y + 1.0 - a
    c, d = 1.0 / tiny, 1.0 / b
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return 1.0 - math.exp(log_front) * h


def chi2_quantile(p, k):
    """The x with P(chi2(k) <= x) = p, by bisection on chi2_cdf (to 1e-12 relative)."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"quantile of probability {p}")
    lo, hi = 0.0, max(1.0, k + 20.0 * math.sqrt(2.0 * k))
    while chi2_cdf(hi, k) < p:
        hi *= 2.0
    while hi - lo > 1e-12 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if chi2_cdf(mid, k) < p else (lo, mid)
    return 0.5 * (lo + hi)


def band(flights, dof=DOF, level=0.95):
    """The two-sided band on the mean NEES over `flights` independent flights."""
    a = (1.0 - level) / 2.0
    return chi2_quantile(a, dof * flights) / flights, chi2_quantile(1.0 - a, dof * flights) / flights


class FlightNees:
    """One flight's NEES series: times (s of the flight's sim clock), values; and the poses that
    could not be judged, by reason."""

    def __init__(self, name, times, values, skipped):
        self.name, self.times, self.values, self.skipped = name, times, values, skipped


def flight_nees(name, ekf, ground_truth, tolerance_s=0.01):
    """NEES of every EKF pose that has ground truth within the tolerance and a positive definite
    position covariance."""
    if ekf is None or len(ekf) == 0:
        return FlightNees(name, np.zeros(0), np.zeros(0), {"no ekf poses": 1})
    if ekf.position_cov is None:
        return FlightNees(name, np.zeros(0), np.zeros(0), {"no covariance in ekf/odom": len(ekf)})
    matched, gt_p, _ = associate(ground_truth, ekf.stamps_ns, tolerance_s)
    errors = ekf.positions[matched] - gt_p
    covs = ekf.position_cov[matched]
    times = ekf.times[matched]
    skipped = {"no ground truth within tolerance": int(np.count_nonzero(~matched))}
    values, keep = np.zeros(len(errors)), np.zeros(len(errors), dtype=bool)
    for i, (e, p) in enumerate(zip(errors, covs)):
        try:
            l = np.linalg.cholesky(0.5 * (p + p.T))
        except np.linalg.LinAlgError:
            continue
        w = np.linalg.solve(l, e)
        values[i], keep[i] = float(w @ w), True
    skipped["covariance not positive definite"] = int(np.count_nonzero(~keep))
    return FlightNees(name, times[keep], values[keep], {k: v for k, v in skipped.items() if v})


class MonteCarlo:
    """The mean NEES per time bin over the flights, against its band for the flights in the bin."""

    def __init__(self, flights, bin_s=0.1, from_s=0.0, min_flights=2):
        self.flights = flights
        self.bin_s, self.from_s = bin_s, from_s
        per_bin = {}
        for f in flights:
            keep = f.times >= from_s
            times, values = f.times[keep], f.values[keep]
            order = np.argsort(times, kind="stable")
            bins = np.floor(times[order] / bin_s).astype(np.int64)
            first = np.ones(len(bins), dtype=bool)
            first[1:] = bins[1:] != bins[:-1]
            for b, v in zip(bins[first], values[order][first]):
                per_bin.setdefault(int(b), []).append(float(v))
        self.bins = []  # (start s, flights, mean NEES, low, high)
        for b in sorted(per_bin):
            samples = per_bin[b]
            if len(samples) < min_flights:
                continue
            lo, hi = band(len(samples))
            self.bins.append((b * bin_s, len(samples), float(np.mean(samples)), lo, hi))

    def summary(self):
        if not self.bins:
            return {"bins": 0, "flights": len(self.flights)}
        mean = np.array([b[2] for b in self.bins])
        lo, hi = np.array([b[3] for b in self.bins]), np.array([b[4] for b in self.bins])
        values = np.concatenate([f.values[f.times >= self.from_s] for f in self.flights])
        return {
            "flights": len(self.flights),
            "bins": len(self.bins),
            "bin_s": self.bin_s,
            "from_s": self.from_s,
            "inside": float(np.mean((mean >= lo) & (mean <= hi))),
            "above": float(np.mean(mean > hi)),   # overconfident
            "below": float(np.mean(mean < lo)),   # conservative
            "mean_nees": float(np.mean(values)) if len(values) else None,
            "median_nees": float(np.median(values)) if len(values) else None,
            "dof": DOF,
            "skipped": {f.name: f.skipped for f in self.flights if f.skipped},
        }
