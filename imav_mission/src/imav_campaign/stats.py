"""What a campaign's flights say: per cell of a sweep, the success rate with its Wilson 95 %
interval, collisions, landing error and flight time; as Markdown, CSV and JSON, and a plot of the
success rate against each swept argument."""
import csv
import io
import math
import statistics

Z95 = 1.959963984540054  # the normal's 97.5 % quantile


def wilson(successes, n, z=Z95):
    """Wilson's score interval for a binomial proportion: (low, high); (0, 1) when n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def _stats(values):
    return {"mean": round(statistics.mean(values), 3), "min": round(min(values), 3),
            "max": round(max(values), 3)} if values else None


def landing_error(result, arena):
    """Horizontal distance from the landing zone's centre, for a flight that crossed its entry."""
    centre = arena["landing_zone"]["centre"]
    if result and result.get("final_position") and result.get("crossed"):
        return math.hypot(result["final_position"][0] - centre[0], result["final_position"][1] - centre[1])
    return None


def cell_summary(records, arena, expected):
    """One cell: `records` are its flights' records; `expected` how many it should have."""
    results = [r["result"] for r in records if r.get("result")]
    ok = sum(1 for r in results if r.get("success"))
    n = len(records)
    low, high = wilson(ok, n)
    errors = [e for e in (landing_error(r, arena) for r in results) if e is not None]
    reasons = {}
    for r in records:
        reason = r["result"]["reason"] if r.get("result") else "no_result"
        reasons[reason] = reasons.get(reason, 0) + 1
    return {
        "flights": n,
        "missing": max(0, expected - n),
        "successes": ok,
        "success_rate": round(ok / n, 4) if n else None,
        "wilson95": [round(low, 4), round(high, 4)],
        "no_result": n - len(results),
        "runs_with_collision": sum(1 for r in results if r.get("collisions", 0) > 0),
        "collisions": sum(r.get("collisions", 0) for r in results),
        "landing_error_m": _stats(errors),
        "flight_time_s": _stats([r["sim_time_s"] for r in results]),
        "mission_wall_s": _stats([r["wall_time_s"] for r in results]),
        "reasons": reasons,
    }


def sweep_table(grid, by_cell, arena, runs):
    """[{"cell": i, "args": {...}, **cell_summary}] for every cell of the grid."""
    return [dict({"cell": i, "args": cell}, **cell_summary(by_cell.get(i, []), arena, runs)) for i, cell in enumerate(grid)]


def _fmt(s, key="mean", digits=2):
    return ("%.*f" % (digits, s[key])) if s else "-"


def sweep_markdown(table, swept, title):
    head = swept + ["flights", "success", "Wilson 95 %", "with collision", "collisions", "landing error (m)",
                    "flight time (s)", "no result"]
    lines = ["# " + title, "", "| " + " | ".join(head) + " |", "| " + " | ".join(["---"] * len(head)) + " |"]
    for row in table:
        rate = "%.1f %% (%d/%d)" % (100 * row["success_rate"], row["successes"], row["flights"]) if row["flights"] else "-"
        lo, hi = row["wilson95"]
        lines.append("| " + " | ".join([str(row["args"][k]) for k in swept] + [
            str(row["flights"]), rate, "%.1f-%.1f %%" % (100 * lo, 100 * hi), str(row["runs_with_collision"]),
            str(row["collisions"]), _fmt(row["landing_error_m"]), _fmt(row["flight_time_s"], digits=1),
            str(row["no_result"])]) + " |")
    lines += ["", "Success: completed, crossed, no collision, landed in the zone (ground truth). Landing error: "
              "mean horizontal distance from the zone's centre over the flights that crossed. Flight time: mean "
              "mission sim time. A flight without a result counts as a failure."]
    return "\n".join(lines) + "\n"


def sweep_csv(table, swept):
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(swept + ["flights", "successes", "success_rate", "wilson95_low", "wilson95_high", "runs_with_collision",
                        "collisions", "landing_error_mean_m", "flight_time_mean_s", "no_result", "missing"])
    for row in table:
        w.writerow([row["args"][k] for k in swept] + [
            row["flights"], row["successes"], row["success_rate"], row["wilson95"][0], row["wilson95"][1],
            row["runs_with_collision"], row["collisions"],
            row["landing_error_m"]["mean"] if row["landing_error_m"] else "",
            row["flight_time_s"]["mean"] if row["flight_time_s"] else "", row["no_result"], row["missing"]])
    return out.getvalue()


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def sweep_plot(table, sweeps, path, title):
    """One panel per swept argument: the success rate against its values, one line per combination
    of the other swept arguments, with Wilson 95 % intervals as error bars."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n, _ in sweeps]
    fig, axes = plt.subplots(1, len(sweeps), figsize=(4.8 * len(sweeps), 3.8), squeeze=False)
    for ax, (name, values) in zip(axes[0], sweeps):
        numeric = all(_number(v) is not None for v in values)
        xs = {v: (_number(v) if numeric else i) for i, v in enumerate(values)}
        others = [n for n in names if n != name]
        groups = {}
        for row in table:
            groups.setdefault(tuple(row["args"][o] for o in others), []).append(row)
        nudge = 0.0 if len(groups) == 1 else 0.02 * ((max(xs.values()) - min(xs.values())) or 1.0)
        order = {n: vals for n, vals in sweeps}

        def in_sweep_order(item):
            return [order[o].index(v) for o, v in zip(others, item[0])]

        for g, (label, rows) in enumerate(sorted(groups.items(), key=in_sweep_order)):
            rows = sorted((r for r in rows if r["flights"]), key=lambda r: xs[r["args"][name]])
            x = [xs[r["args"][name]] + (g - (len(groups) - 1) / 2) * nudge for r in rows]
            y = [r["success_rate"] for r in rows]
            err = [[r["success_rate"] - r["wilson95"][0] for r in rows], [r["wilson95"][1] - r["success_rate"] for r in rows]]
            text = ", ".join("%s=%s" % kv for kv in zip(others, label)) or "success rate"
            ax.errorbar(x, y, yerr=err, marker="o", capsize=4, label=text)
        ax.set_xlabel(name)
        if not numeric:
            ax.set_xticks(list(xs.values()))
            ax.set_xticklabels(values)
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("success rate (Wilson 95 %)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
