"""How good the timing is, three ways: the fidelity levels' host time against their error, the
correlation of simulated with measured times, and the example programs' analytic level against
their cycle level."""
from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from .. import analysis, charts
from ..analysis import OUTLIER_PERCENT
from ..markdown import md_table, num, pct, s


def section_fidelity(rep):
    rep.add("## Speed against accuracy: the fidelity levels", "")
    rep.add("Host seconds per cell against the mean absolute percentage error over the Table IV "
            "and V cells, for each level that produces timing; `functional` (no timing) gives the "
            "floor of host time.", "")
    if rep.note_if_empty("fidelity", "Fidelity comparison"):
        return
    pts = rep.res.ok_points("fidelity")
    cal = rep.plan.calibration
    is_cal = cal.is_calibration_cell if cal else (lambda p: False)
    rows, chart_pts, floor = [], [], None
    for level in ("analytic", "cycle", "functional"):
        lp = [p for p in pts if p.label("fidelity") == level]
        if not lp:
            continue
        host = [rep.res.outcomes[p.cell.name].host["host_seconds"] for p in lp]
        mean_host = sum(h for h in host if h is not None) / max(1, len(host))
        if level == "functional":
            floor = mean_host
            rows.append([level, len(lp), "no timing"])
            continue
        ents = analysis.evaluate(
            analysis.table4_entries([p for p in lp if p.label("table") == "table4"], is_cal)
            + analysis.table5_entries([p for p in lp if p.label("table") == "table5"], is_cal), rep.fig)
        m = analysis.mape(ents)
        rows.append([level, len(lp), pct(m, False)])
        chart_pts.append((level, mean_host, m))
    rep.a["fidelity_points"] = chart_pts + ([("functional", floor, None)] if floor is not None else [])
    rep.add(*md_table(["level", "cells", "MAPE vs paper (model as derived)"], rows))
    rep.add("The host seconds behind the chart are in the last section (they vary from run to run).", "")
    if chart_pts:
        name = charts.speed_accuracy(rep.fig_dir / "speed_vs_accuracy.png", chart_pts, floor,
                                     "Host time against timing error (Table IV and V cells)", "MAPE vs paper (%)")
        rep.figure(name, "speed against accuracy")
        rep.summary.append("- Speed against accuracy: " + "; ".join(
            f"{lvl} {m:.2f}% MAPE" for lvl, _, m in chart_pts if m is not None) + " (host seconds per cell: last section).")


def section_correlation(rep):
    rep.add("## Correlation (Accel-Sim style)", "")
    entries = rep.a.get("entries", [])
    cal = rep.a.get("calibration")
    shown = (cal.calibration_entries + cal.validation_entries) if cal else entries
    shown = [e for e in shown if e.simulated is not None]
    if len(shown) < 2:
        rep.add("*Skipped: fewer than two paper cells simulated in this mode.*", "")
        return
    stats = analysis.correlation(shown)
    groups = defaultdict(list)
    for e in shown:
        groups[f"{e.table} {'rendering' if e.measure == 'frame' else 'warping'}"].append((e.paper, e.simulated))
    which = "calibrated" if cal else "model as derived"
    name = charts.correlation(rep.fig_dir / "correlation.png", groups, stats,
                              f"Simulated against measured, Table IV and V ({which})")
    rep.figure(name, "correlation")
    rep.add(f"Correlation of log times {stats['correlation_log']:.3f}, MAPE {stats['mape']:.2f}% over {stats['n']} entries.", "")
    if stats["outliers"]:
        rep.add(f"Outliers (beyond {OUTLIER_PERCENT:g}%):", "",
                *md_table(["entry", "paper s", "simulated s", "diff"],
                          [[e.name, s(e.paper), s(e.simulated), pct(e.error_percent())] for e in stats["outliers"]]))
    else:
        rep.add(f"No outliers beyond {OUTLIER_PERCENT:g}%.", "")


def section_examples(rep):
    rep.add("## Pipeline check: the example programs", "")
    rep.add("The example programs go through the same machinery as the renderer's cells (Dask, the "
            "cache, re-costing, the charts) and are quick enough for the quick mode. Their reference is the "
            "simulator's own cycle level, not a measurement.", "")
    if rep.note_if_empty("examples", "Example programs"):
        return
    pts = rep.res.ok_points("examples")
    by = {(p.label("program"), p.label("machine"), p.label("fidelity")): rep.fig(p)["cycles"] for p in pts}
    rows = []
    for prog, m in sorted({(p.label("program"), p.label("machine")) for p in pts}):
        c, a = by.get((prog, m, "cycle")), by.get((prog, m, "analytic"))
        rows.append([Path(prog).stem, m, num(c), num(a), pct(None if not c or a is None else 100.0 * (a - c) / c)])
    rep.add(*md_table(["program", "machine", "cycles (cycle level)", "cycles (analytic)", "analytic vs cycle"], rows))
    chart_pts, floor = [], None
    for level in ("analytic", "cycle", "functional"):
        lp = [p for p in pts if p.label("fidelity") == level]
        host = [rep.res.outcomes[p.cell.name].host["host_seconds"] or 0.0 for p in lp]
        mean_host = sum(host) / len(host) if host else None
        if level == "functional":
            floor = mean_host
            continue
        errs = [abs(100.0 * (rep.fig(p)["cycles"] - by[(p.label("program"), p.label("machine"), "cycle")])
                    / by[(p.label("program"), p.label("machine"), "cycle")])
                for p in lp if by.get((p.label("program"), p.label("machine"), "cycle"))]
        if errs and mean_host:
            chart_pts.append((level, mean_host, sum(errs) / len(errs)))
    if chart_pts:
        name = charts.speed_accuracy(rep.fig_dir / "speed_vs_accuracy_examples.png", chart_pts, floor,
                                     "Example programs: host time against error vs the cycle level",
                                     "mean |cycles - cycle level| (%)")
        rep.figure(name, "speed against accuracy, examples")
