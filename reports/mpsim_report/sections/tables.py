"""Tables IV and V: the paper's timing tables beside the simulated and calibrated times, with
Figures 9 and 10, the frame rates and the foh/zoh ratio."""
from __future__ import annotations

from collections import defaultdict

from .. import charts, paper
from ..markdown import md_table, pct, s, write_csv
from ..measures import timing_of
from .congestion import router_share


def section_table4(rep):
    rep.add("## Table IV: 128^3 on the 16K MP-1, time against angle", "")
    empty = rep.note_if_empty("table4", "Table IV simulation")
    entries = [e for e in rep.a["entries"] if e.table == "table4"]
    rows, csv_rows = [], []
    for e in entries:
        cal = rep.calibrated_value(e)
        share = router_share(rep.fig(e.points[0])) if e.points else None
        rows.append([e.labels["filter"], e.labels["axes"], e.labels["angle"], s(e.paper), s(e.simulated),
                     pct(e.error_percent()), s(cal), pct(e.error_percent(cal)), pct(share, False)])
        csv_rows.append([e.labels["filter"], e.labels["axes"], e.labels["angle"], e.paper, e.simulated,
                         e.error_percent(), cal, e.error_percent(cal), share])
    hdr = ["filter", "axes", "angle", "paper s", "simulated s", "diff", "calibrated s", "diff", "router congestion"]
    rep.add(*md_table(hdr, rows))
    write_csv(rep.data_dir / "table4.csv", ["filter", "axes", "angle_deg", "paper_s", "simulated_s", "diff_percent",
                                              "calibrated_s", "calibrated_diff_percent", "router_congestion_percent"], csv_rows)
    if empty:
        return
    series = defaultdict(list)
    for p in rep.res.ok_points("figure9") or rep.res.ok_points("table4"):
        f = rep.fig(p)
        series[(p.label("filter"), p.label("axes"))].append(
            (p.label("angle"), timing_of(f, "frame"), timing_of(f, "warp")))
    paper_pts = defaultdict(list)
    for (flt, axes, a), t in paper.table4().items():
        paper_pts[(flt, axes)].append((a, t))
    name = charts.time_vs_angle(rep.fig_dir / "figure9_time_vs_angle.png", series, paper_pts,
                                "Time against rotation angle, 128^3 on mp1-16k (cf. the paper's Figure 9)")
    rep.figure(name, "time against angle")


def section_table5(rep):
    rep.add("## Table V: time against volume size; frame rates", "")
    empty = rep.note_if_empty("table5", "Table V simulation")
    angles = rep.plan.extra.get("table5_angles", ())
    rep.add(f"Mean over the rotations of Table IV: the identity and {', '.join(str(a) for a in angles if a)} "
            "degrees about x, y, z and all three (the paper says \"all angles\" without naming them).", "")
    entries = [e for e in rep.a["entries"] if e.table == "table5"]
    rows, csv_rows = [], []
    for e in entries:
        cal = rep.calibrated_value(e)
        m = "rendering" if e.measure == "frame" else "warping only"
        rows.append([e.labels["filter"], f"{e.labels['size']}^3", m, s(e.paper), s(e.simulated),
                     pct(e.error_percent()), s(cal), pct(e.error_percent(cal)), len(e.points)])
        csv_rows.append([e.labels["filter"], e.labels["size"], e.measure, e.paper, e.simulated,
                         e.error_percent(), cal, e.error_percent(cal), len(e.points)])
    rep.add(*md_table(["filter", "volume", "time", "paper s", "simulated s", "diff", "calibrated s", "diff", "cells"], rows))
    write_csv(rep.data_dir / "table5.csv", ["filter", "size", "measure", "paper_s", "simulated_s", "diff_percent",
                                              "calibrated_s", "calibrated_diff_percent", "cells"], csv_rows)
    series, paper_pts = defaultdict(list), defaultdict(list)
    frame = {(e.labels["filter"], e.labels["size"]): e.simulated for e in entries if e.measure == "frame"}
    warp = {(e.labels["filter"], e.labels["size"]): e.simulated for e in entries if e.measure == "warp"}
    for (flt, n), t in frame.items():
        if t is not None and warp.get((flt, n)) is not None:
            series[flt].append((n, t, warp[(flt, n)]))
    for (flt, n), v in paper.table5().items():
        paper_pts[flt].append((n, v["frame"], v["warp"]))
    if not empty:
        name = charts.time_vs_size(rep.fig_dir / "figure10_time_vs_size.png", series, paper_pts,
                                   "Time against volume size, mp1-16k (cf. the paper's Figure 10)")
        rep.figure(name, "time against volume size")
    cal_frame = {(e.labels["filter"], e.labels["size"]): rep.calibrated_value(e)
                 for e in entries if e.measure == "frame"}

    def rate(t):
        return 1.0 / t if t else None

    rows = []
    for (flt, n), fps in sorted(paper.frame_rates().items()):
        sim, cal_sim = rate(frame.get((flt, n))), rate(cal_frame.get((flt, n)))
        rows.append([flt, f"{n}^3", f"{fps:g}",
                     "-" if sim is None else f"{sim:.3g}", pct(None if sim is None else 100.0 * (sim - fps) / fps),
                     "-" if cal_sim is None else f"{cal_sim:.3g}",
                     pct(None if cal_sim is None else 100.0 * (cal_sim - fps) / fps)])
    rep.add("Frame rates (1 / mean rendering time):", "",
            *md_table(["filter", "volume", "paper frames/s", "simulated frames/s", "diff",
                       "calibrated frames/s", "diff"], rows))

    def ratio(times, n):
        return f"{times[('foh', n)] / times[('zoh', n)]:.2f}" if times.get(("foh", n)) and times.get(("zoh", n)) else "-"

    ratios = [[f"{n}^3", ratio(frame, n), ratio(cal_frame, n),
               f"{paper.table5()[('foh', n)]['frame'] / paper.table5()[('zoh', n)]['frame']:.2f}"]
              for n in sorted({n for _, n in frame}) if frame.get(("foh", n)) and frame.get(("zoh", n))]
    if ratios:
        rep.add("foh time over zoh time (the paper: \"73% to 146% less time\", i.e. 1.73 to 2.46):", "",
                *md_table(["volume", "simulated", "calibrated", "paper (Table V)"], ratios))
