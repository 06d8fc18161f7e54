"""Thresholds asked for on the command line; each becomes a named pass/fail with its numbers."""
from .analysis import EKF


def _check(name, value, limit, passed, detail=None):
    return {"name": name, "value": value, "limit": limit, "passed": bool(passed),
            "detail": detail or f"{value:.4g} against {limit:g}"}


def evaluate(results, max_rms=(), max_ekf_ratio=None, max_crb_ratio=None, expect_methods=(),
             min_detection_rate=None, max_corner_rms=None):
    """max_rms: [(source, metres)], source a method, "ekf" or "best". Returns the list of checks."""
    out = []
    for source, limit in max_rms:
        name = results.best if source == "best" else source
        s = results.summaries.get(name) if name else None
        if not s or s["position"]["n"] == 0:
            out.append(_check(f"max-rms {source}", None, limit, False, f"no matched estimates of {source}"))
        else:
            rms = s["position"]["rms"]
            out.append(_check(f"max-rms {source}", rms, limit, rms <= limit))
    if max_ekf_ratio is not None:
        if results.ekf_ratio is None:
            why = "no EKF estimates" if EKF not in results.summaries else "no single-frame method to compare with"
            out.append(_check("max-ekf-ratio", None, max_ekf_ratio, False, why))
        else:
            out.append(_check("max-ekf-ratio", results.ekf_ratio, max_ekf_ratio, results.ekf_ratio <= max_ekf_ratio,
                              f"EKF RMS / {results.best} RMS = {results.ekf_ratio:.4g} against {max_ekf_ratio:g}"))
    if max_crb_ratio is not None:
        ratio = results.bound.get("ratio")
        if ratio is None:
            out.append(_check("max-crb-ratio", None, max_crb_ratio, False, results.bound.get("note", "no bound")))
        else:
            out.append(_check("max-crb-ratio", ratio, max_crb_ratio, ratio <= max_crb_ratio,
                              f"{results.bound['method']} RMS / bound RMS = {ratio:.4g} against {max_crb_ratio:g}"))
    for m in expect_methods:
        n = results.summaries.get(m, {}).get("position", {}).get("n", 0)
        out.append(_check(f"expect-method {m}", n, 1, n > 0, f"{n} matched estimates"))
    if min_detection_rate is not None:
        rate = results.detector.get("rate")
        out.append(_check("min-detection-rate", rate, min_detection_rate,
                          rate is not None and rate >= min_detection_rate,
                          "no images" if rate is None else f"{rate:.4g} against {min_detection_rate:g}"))
    if max_corner_rms is not None:
        rms = results.corners.get("rms_px")
        out.append(_check("max-corner-rms", rms, max_corner_rms, rms is not None and rms <= max_corner_rms,
                          results.corners.get("note", "no matched corners") if rms is None
                          else f"{rms:.4g} px against {max_corner_rms:g} px"))
    return out
