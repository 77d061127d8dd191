"""Filter quality: Tables II and III from the filter-error hook's results, Figures 7 and 8 (the
maximum error against angle) and the simulated frame time against the error."""
from __future__ import annotations

from collections import defaultdict

from .. import charts, paper, quality
from ..markdown import md_table, pct
from ..measures import timing_of

TARGET_QUALITY_MEAN_PERCENT = 2.0
TARGET_QUALITY_MAX_PERCENT = 5.0


def section_quality(rep):
    rep.add("## Filter quality: Tables II and III, Figures 7 and 8; time against quality", "")
    q = rep.a.get("quality")
    if q is None:
        src = rep.plan.quality
        rep.add(f"*Skipped: no filter-error results yet. HOOK: volren-host writes them as JSON "
                f"(format `{src.format if src else '-'}`, layout in `reports/mpsim_report/quality.py`) "
                f"into `{src.directory if src else '-'}/`; the report then fills Tables II and III, the "
                "maximum-error charts and the time-against-quality chart.*", "")
        return
    t = quality.tables(q)
    t2, t3 = paper.table2(), paper.table3()
    rows, diffs = [], []
    for key, pv in sorted(t2.items()):
        v = t["table2"].get(key)
        d = None if v is None else 100.0 * (v - pv) / pv
        if d is not None:
            diffs.append(abs(d))
        rows.append([*key, f"{pv:g}", "-" if v is None else f"{v:.0f}", pct(d)])
    rep.add(f"Table II (mean over rays, averaged over (a, a, a) for a in "
            f"{', '.join(f'{a:g}' for a in t['table2_angles'])} degrees):", "",
            *md_table(["filter", "object", "paper", "measured", "diff"], rows))
    rows = []
    for key, pv in sorted(t3.items()):
        v = t["table3"].get(key, {})
        dm = None if "mean" not in v else 100.0 * (v["mean"] - pv["mean"]) / pv["mean"]
        dx = None if "max" not in v else 100.0 * (v["max"] - pv["max"]) / pv["max"]
        diffs += [abs(d) for d in (dm, dx) if d is not None]
        rows.append([*key, f"{pv['mean']:g}", "-" if dm is None else f"{v['mean']:.0f}", pct(dm),
                     f"{pv['max']:g}", "-" if dx is None else f"{v['max']:.0f}", pct(dx)])
    rep.add("Table III (45, 45, 45 degrees):", "", *md_table(
        ["filter", "object", "paper mean", "measured", "diff", "paper max", "measured", "diff"], rows))
    if diffs:
        rep.summary.append(f"- Filter error over {len(diffs)} of the 18 published numbers: mean |diff| "
                           f"{sum(diffs) / len(diffs):.2f}%, largest {max(diffs):.1f}% (targets "
                           f"{TARGET_QUALITY_MEAN_PERCENT:g}% and {TARGET_QUALITY_MAX_PERCENT:g}%).")
    series = defaultdict(list)
    for f in quality.QUALITY_FILTERS:
        for o in quality.QUALITY_OBJECTS:
            series[(f, o)] = [(a, r["max"]) for a, r in quality.diagonal(q["rows"], f, o).items()]
    name = charts.max_error_vs_angle(rep.fig_dir / "figures7_8_max_error.png", series, quality.TABLE3_ANGLE,
                                     {k: v["max"] for k, v in t3.items()}, "Maximum error against angle")
    rep.figure(name, "maximum error against angle; circles: the paper's Table III maxima")
    times = mean_frame_at_128(rep)
    pts = [(f, o, err, times[f]) for (f, o), err in t["table2"].items() if f in times]
    if pts:
        name = charts.time_vs_quality(rep.fig_dir / "time_vs_quality.png", pts,
                                      "Simulated frame time against filter error, 128^3")
        rep.figure(name, "time against quality")
    else:
        rep.add("*Time against quality: no 128^3 frame times for these filters in this mode.*", "")


def mean_frame_at_128(rep) -> dict:
    """filter (quality naming) -> mean frame seconds at 128^3 over Table V's rotations."""
    out = {}
    by_filter = defaultdict(list)
    for p in rep.res.ok_points("table5") + rep.res.ok_points("multipass"):
        if p.label("size") == 128:
            by_filter[p.label("filter")].append(timing_of(rep.fig(p), "frame"))
    for f, ts in by_filter.items():
        out["trilinear" if f == "foh" else f] = sum(ts) / len(ts)
    return out
