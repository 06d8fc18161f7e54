"""The table as Markdown, CSV and JSON, the distance bins, and the paper's Table I beside ours."""
import csv
import json
import math

import numpy as np

# The paper's Table I (one simulated flight): SRMQ, Max (axis), Min (axis), in metres.
PAPER_TABLE = {
    "iterative": ("OpenCV PnP (iterative)", 0.6571, 2.696, "x", 5e-4, "z"),
    "rpnp": ("RPnP", 0.3711, 2.6081, "x", 4e-5, "z"),
    "epnp": ("EPnP", 2.4342, 16.5752, "x", 3e-5, "z"),
}

COLUMNS = ["source", "matched", "success_rate", "rms_m", "rms_x_m", "rms_y_m", "rms_z_m", "mean_m", "std_m",
           "median_m", "max_abs_m", "max_abs_axis", "min_abs_m", "min_abs_axis", "rot_rms_deg", "latency_median_s"]


def table_rows(results):
    rows = []
    for name, s in results.summaries.items():
        p, o, lat = s["position"], s["orientation"], s["latency"]
        has = p["n"] > 0
        rows.append({
            "source": name,
            "matched": s["matched"],
            "success_rate": s.get("success_rate"),
            "rms_m": p["rms"] if has else None,
            "rms_x_m": p["rms_axis"]["x"] if has else None,
            "rms_y_m": p["rms_axis"]["y"] if has else None,
            "rms_z_m": p["rms_axis"]["z"] if has else None,
            "mean_m": p.get("mean"),
            "std_m": p.get("std"),
            "median_m": p.get("median"),
            "max_abs_m": p.get("max_abs"),
            "max_abs_axis": p.get("max_abs_axis", ""),
            "min_abs_m": p.get("min_abs"),
            "min_abs_axis": p.get("min_abs_axis", ""),
            "rot_rms_deg": o.get("rms_deg"),
            "latency_median_s": lat.get("median_s"),
        })
    return rows


def _num(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, (int, np.integer)):
        return str(v)
    return f"{v:.{digits}f}" if abs(v) >= 0.01 or v == 0 else f"{v:.1e}"


def markdown(results, checks=()):
    out = ["| source | n | success | RMS 3D (m) | RMS x | RMS y | RMS z | mean | std | median | "
           "max abs (axis) | min abs (axis) | rot RMS (deg) | latency (ms) |",
           "|" + " --- |" * 14]
    for r in table_rows(results):
        success = "n/a" if r["success_rate"] is None else f"{100 * r['success_rate']:.1f} %"
        lat = "n/a" if r["latency_median_s"] is None else f"{1e3 * r['latency_median_s']:.1f}"
        mx = "n/a" if r["max_abs_m"] is None else f"{_num(r['max_abs_m'])} ({r['max_abs_axis']})"
        mn = "n/a" if r["min_abs_m"] is None else f"{_num(r['min_abs_m'])} ({r['min_abs_axis']})"
        out.append(f"| {r['source']} | {r['matched']} | {success} | {_num(r['rms_m'])} | {_num(r['rms_x_m'])} | "
                   f"{_num(r['rms_y_m'])} | {_num(r['rms_z_m'])} | {_num(r['mean_m'])} | {_num(r['std_m'])} | "
                   f"{_num(r['median_m'])} | {mx} | {mn} | {_num(r['rot_rms_deg'], 2)} | {lat} |")
    out.append("")
    d = results.detector
    rate = "n/a" if d.get("rate") is None else f"{100 * d['rate']:.1f} %"
    lat = d["latency"]
    lat = f"; detector latency median {1e3 * lat['median_s']:.1f} ms" if lat.get("n") else ""
    out.append(f"- Detection rate: {rate} ({d['frames_with_landmark']} of {d['images']} images, counted on the "
               f"{d['images_counted_on']}){lat}.")
    c = results.corners
    if c.get("n"):
        out.append(f"- Corner error (detector vs ground-truth corners, {c['n']} corners): RMS {c['rms_px']:.3f} px, "
                   f"per coordinate {c['rms_per_coordinate_px']:.3f} px, median {c['median_px']:.3f} px, "
                   f"max {c['max_px']:.3f} px; {c['false_landmarks']} false and {c['missed_landmarks']} missed landmarks.")
    else:
        out.append(f"- Corner error: n/a ({c.get('note', 'no matched corners')}).")
    b = results.bound
    if "ratio" in b:
        out.append(f"- Cramér-Rao bound on the position along the flight ({b['method']}'s {b['frames']} frames, "
                   f"sigma {b['sigma_px']:.3f} px from {b['sigma_source']}): RMS {b['bound_rms_m']:.4f} m; "
                   f"{b['method']} reaches {b['method_rms_m']:.4f} m there, {b['ratio']:.2f} x the bound (medians "
                   f"{b['method_median_m']:.4f} and {b['bound_median_m']:.4f} m; error above 3 x the frame's bound on "
                   f"{100 * b['gross_error_rate']:.1f} % of frames).")
        if b.get("frames_point_count_mismatch"):
            out.append(f"  On {b['frames_point_count_mismatch']} frames {b['method']} used another number of corners "
                       f"than the detector marked valid, which the bound takes.")
    else:
        out.append(f"- Cramér-Rao bound: {b.get('note', 'n/a')}.")
    if results.best:
        w = results.ekf_window
        if results.ekf_ratio is None:
            out.append(f"- Best single-frame method: {results.best}; EKF RMS / its RMS: n/a.")
        else:
            out.append(f"- Best single-frame method: {results.best}; over its span ({w['from_s']:.2f}-{w['to_s']:.2f} s) "
                       f"the EKF's RMS is {w['rms']:.4f} m ({w['n']} poses), {results.ekf_ratio:.3f} x its RMS.")
    for w in results.warnings:
        out.append(f"- Warning: {w}.")
    for c in checks:
        out.append(f"- Check {c['name']}: {'pass' if c['passed'] else 'FAIL'} ({c['detail']}).")
    return "\n".join(out) + "\n"


def distance_markdown(results):
    out = [f"Position error against distance to the façade (x = {results.facade_x:g} m), RMS of the 3D error:", "",
           "| source | from (m) | to (m) | n | RMS (m) | median (m) |", "| --- | --- | --- | --- | --- | --- |"]
    for b in results.distance_bins:
        out.append(f"| {b['source']} | {b['from_m']:g} | {b['to_m']:g} | {b['n']} | {_num(b['rms'])} | {_num(b['median'])} |")
    return "\n".join(out) + "\n"


def paper_markdown(results, paper_names):
    """Our rows beside the paper's Table I; paper_names maps the paper's method to ours."""
    out = ["| method | paper SRMQ (m) | ours RMS (m) | paper max (m) | ours max (m) | paper min (m) | ours min (m) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for key, (label, rms, mx, mx_axis, mn, mn_axis) in PAPER_TABLE.items():
        ours = results.summaries.get(paper_names.get(key, key), {}).get("position", {"n": 0})
        if ours["n"]:
            o = (_num(ours["rms"]), f"{_num(ours['max_abs'])} ({ours['max_abs_axis']})",
                 f"{_num(ours['min_abs'])} ({ours['min_abs_axis']})")
        else:
            o = ("absent", "absent", "absent")
        out.append(f"| {label} | {rms:g} | {o[0]} | {mx:g} ({mx_axis}) | {o[1]} | {mn:g} ({mn_axis}) | {o[2]} |")
    return "\n".join(out) + "\n"


def write_csv(rows, columns, path):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else (repr(r[k]) if isinstance(r[k], float) else r[k]))
                        for k in columns})


def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return [_plain(x) for x in v.tolist()]
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def write_json(results, checks, path):
    doc = {
        "info": results.info,
        "sources": results.summaries,
        "best_single_frame_method": results.best,
        "ekf_to_best_rms_ratio": results.ekf_ratio,
        "ekf_over_best_span": results.ekf_window,
        "detector": results.detector,
        "corners": results.corners,
        "cramer_rao_bound": results.bound,
        "distance_bins": results.distance_bins,
        "checks": list(checks),
    }
    with open(path, "w", encoding="utf-8") as f:
        json.dump(_plain(doc), f, indent=2, sort_keys=False)
        f.write("\n")
