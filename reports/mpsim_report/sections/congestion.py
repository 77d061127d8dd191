"""Congestion: the paper's measure, (T(theta) - T(0)) / T(theta), on the simulated and calibrated
frames, beside the router model's own share of blocked cycles."""
from __future__ import annotations

from collections import defaultdict

from .. import analysis, charts, paper
from ..markdown import md_table, pct, write_csv
from ..measures import timing_of

TARGET_CONGESTION_POINTS = 5.0
CONGESTION_REFERENCE_ANGLE = 80      # the paper's quoted ranges match (T(80) - T(0)) / T(80)


def section_congestion(rep):
    rep.add("## Congestion", "")
    rep.add("The paper's measure is (T(theta) - T(0)) / T(theta) of the frame time, taking the "
            "0-degree time as congestion-free; the router model's own measure is the share of the "
            "frame spent in router cycles beyond the conflict-free time (blocked attempts, retries).", "")
    empty = rep.note_if_empty("table4", "Congestion simulation")
    pts = rep.res.ok_points("figure9") or rep.res.ok_points("table4")
    t0 = {p.label("filter"): timing_of(rep.fig(p), "frame") for p in pts if p.label("angle") == 0}
    sim, share = defaultdict(list), defaultdict(list)
    table = {}
    for p in pts:
        flt, axes, a = p.label("filter"), p.label("axes"), p.label("angle")
        t = timing_of(rep.fig(p), "frame")
        if a and flt in t0 and t:
            sim[(flt, axes)].append((a, 100.0 * (t - t0[flt]) / t))
            share[(flt, axes)].append((a, router_share(rep.fig(p))))
            table[(flt, axes, a)] = (100.0 * (t - t0[flt]) / t, router_share(rep.fig(p)))
    # The same measure on the calibrated times: the paper's T(0) holds every overhead of the real
    # machine, and the calibrated model is the one whose times the tables compare, so its
    # (T-T0)/T is the like-for-like figure; the uncalibrated one is shown beside it.
    cal = {(e.labels["filter"], e.labels["axes"], e.labels["angle"]): rep.calibrated_value(e)
           for e in rep.a["entries"] if e.table == "table4" and e.measure == "frame"}
    cal_t0 = {flt: t for (flt, axes, a), t in cal.items() if a == 0 and t}

    def cal_congestion(flt, axes, a):
        t = cal.get((flt, axes, a))
        return 100.0 * (t - cal_t0[flt]) / t if t and flt in cal_t0 else None

    published = paper.table4_congestion()
    rows, csv_rows, gaps, cal_gaps = [], [], [], []
    for (flt, axes, a), pc in sorted(published.items(), key=lambda kv: (kv[0][0], analysis.AXES_ORDER.index(kv[0][1]), kv[0][2])):
        c, r = table.get((flt, axes, a), (None, None))
        cc = cal_congestion(flt, axes, a)
        if c is not None:
            gaps.append(abs(c - 100 * pc))
        if cc is not None:
            cal_gaps.append(abs(cc - 100 * pc))
        rows.append([flt, axes, a, pct(100 * pc, False), pct(c, False), "-" if c is None else f"{c - 100 * pc:+.1f}",
                     pct(cc, False), "-" if cc is None else f"{cc - 100 * pc:+.1f}", pct(r, False)])
        csv_rows.append([flt, axes, a, 100 * pc, c, None if c is None else c - 100 * pc,
                         cc, None if cc is None else cc - 100 * pc, r])
    rep.add(*md_table(["filter", "axes", "angle", "paper (T-T0)/T", "simulated (T-T0)/T", "diff (points)",
                       "calibrated (T-T0)/T", "diff (points)", "router congestion share"], rows))
    write_csv(rep.data_dir / "congestion.csv", ["filter", "axes", "angle_deg", "paper_percent", "simulated_percent",
                                                  "diff_points", "calibrated_percent", "calibrated_diff_points",
                                                  "router_congestion_percent"], csv_rows)
    ranges = paper.congestion_ranges()
    rows = []

    def span(values):
        return f"{min(values):.1f}% to {max(values):.1f}%" if values else "-"

    for flt, (lo, hi) in sorted(ranges.items()):
        axes_sets = ("x", "y", "z", "xyz")
        at = [table[(flt, axes, CONGESTION_REFERENCE_ANGLE)][0] for axes in axes_sets
              if (flt, axes, CONGESTION_REFERENCE_ANGLE) in table]
        cal_at = [v for v in (cal_congestion(flt, axes, CONGESTION_REFERENCE_ANGLE) for axes in axes_sets)
                  if v is not None]
        rows.append([flt, f"{lo:g}% to {hi:g}%", span(at), span(cal_at)])
    rep.add(f"The paper's quoted ranges against the simulated ones at {CONGESTION_REFERENCE_ANGLE} degrees "
            "(the angle whose Table IV values reproduce the quoted ranges):", "",
            *md_table(["filter", "paper", "simulated", "calibrated"], rows))
    if gaps:
        worst = max(cal_gaps) if cal_gaps else max(gaps)
        rep.summary.append(f"- Congestion (the paper's definition): largest gap {worst:.1f} points over "
                           f"{len(gaps)} cells on the calibrated times ({max(gaps):.1f} uncalibrated; "
                           f"target: within {TARGET_CONGESTION_POINTS:g} points): "
                           f"{'met' if worst <= TARGET_CONGESTION_POINTS else 'missed'}.")
    paper_pts = defaultdict(list)
    for (flt, axes, a), pc in published.items():
        paper_pts[(flt, axes)].append((a, 100 * pc))
    if not empty:
        name = charts.congestion(rep.fig_dir / "congestion_vs_angle.png", sim, share, paper_pts,
                                 "Congestion against angle, 128^3 on mp1-16k")
        rep.figure(name, "congestion against angle")


def router_share(figures) -> float | None:
    """The router model's own congestion: router cycles beyond the conflict-free time, as a share
    of the frame (render) or of the run."""
    if figures is None:
        return None
    if "render" in figures and figures["render"].get("frame_router"):
        fr = figures["render"]["frame_router"]
        frame_cycles = figures["render"]["frame_seconds"] * figures["clock_hz"]
        return 100.0 * fr["congestion_cycles"] / frame_cycles if frame_cycles else None
    return 100.0 * figures["router"]["congestion_cycles"] / figures["cycles"] if figures["cycles"] else None
