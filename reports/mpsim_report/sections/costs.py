"""Where the time goes (cycles by phase and by area) and how it moves with each cost parameter
(the sensitivity tornadoes, with the open questions' other readings beside them)."""
from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from .. import charts
from ..markdown import md_table, pct, s, write_csv
from ..measures import AREAS, RENDER_PHASES
from .switches import switch_alternatives

SENSITIVITY_TABLE_ROWS = 12
TIME_GOES_ANGLES = (0, 40, 80)       # where-the-time-goes bars: Table IV's identity, middle, end


def section_time_goes(rep):
    rep.add("## Where the time goes", "")
    pts = [p for p in rep.res.ok_points("table4") if p.label("axes") == "xyz" and p.label("angle") in TIME_GOES_ANGLES]
    if pts:
        time_goes_bars(rep, "render", pts, lambda p: f"{p.label('filter')} {p.label('angle')}deg", "128^3 about x, y and z")
    else:
        rep.note_if_empty("table4", "Render cells")
    ex = [p for p in rep.res.ok_points("examples") if p.label("machine") == "mp1-16k" and p.label("fidelity") == "cycle"]
    if ex:
        # Their totals span decades (one program is most of the sum): on a linear axis only it shows.
        time_goes_bars(rep, "examples", ex, lambda p: Path(p.label("program")).stem, "example programs, mp1-16k",
                       spread=True)


def time_goes_bars(rep, tag, pts, label, what, spread=False):
    """Cycles by phase and by area, stacked in seconds; spread: phases side by side on a log scale
    and areas as 100%-stacked shares, for cells whose totals differ by orders of magnitude."""
    pts = sorted(pts, key=label)
    cats = [label(p) for p in pts]
    clock = [rep.fig(p)["clock_hz"] for p in pts]
    phase_names = sorted({n for p in pts for n in rep.fig(p)["phases"]},
                         key=lambda n: (RENDER_PHASES.index(n) if n in RENDER_PHASES else len(RENDER_PHASES), n))
    by_phase = {n: [rep.fig(p)["phases"].get(n, 0) / c for p, c in zip(pts, clock)] for n in phase_names}
    areas = [counted_areas(rep.fig(p)) for p in pts]
    by_area = {a: [ar.get(a, 0) / c for ar, c in zip(areas, clock)] for a in AREAS}
    phase_path, area_path = rep.fig_dir / f"time_by_phase_{tag}.png", rep.fig_dir / f"time_by_area_{tag}.png"
    if spread:
        n1 = charts.grouped_bars_log(phase_path, cats, by_phase, f"Time by phase: {what}", "seconds")
        n2 = charts.stacked_bars(area_path, cats, by_area, f"Time by area: {what}", "seconds", share=True)
        alt1 = "time by phase, log scale (each program's phases side by side)"
        alt2 = "time by area, 100%-stacked (each program's total time beside its name)"
    else:
        n1 = charts.stacked_bars(phase_path, cats, by_phase, f"Time by phase: {what}", "seconds")
        n2 = charts.stacked_bars(area_path, cats, by_area, f"Time by area: {what}", "seconds")
        alt1, alt2 = "time by phase", "time by area"
    rows = [[c] + [pct(100.0 * ar.get(a, 0) / sum(ar.values()), False) if sum(ar.values()) else "-" for a in AREAS]
            for c, ar in zip(cats, areas)]
    scope = "the timed frame's phases" if tag == "render" else "the whole run"
    rep.add(f"Share of the cycles by area ({what}; {scope}):", "",
            *md_table(["cell", *AREAS], rows))
    rep.figure(n1, alt1)
    rep.figure(n2, alt2)


def section_sensitivity(rep):
    rep.add("## Sensitivity: each cost parameter moved either way (re-costed, not re-simulated)", "")
    for sens in rep.plan.sensitivities:
        rows_all = rep.a.get("sensitivity", {}).get(sens.name)
        rep.add(f"### {sens.title}", "")
        if not rows_all:
            rep.note_if_empty(f"sensitivity:{sens.name}", sens.title)
            continue
        rep.add(f"Each parameter at -{sens.percent:g}% and +{sens.percent:g}% of its value; integer parameters "
                "that act linearly are scaled exactly from unit steps (marked linear), the others re-costed at the "
                "nearest integers (their actual change shown).", "")
        by_base = defaultdict(list)
        for r in rows_all:
            by_base[r["point"].cell.name].append(r)
        csv_rows = []
        for base_name in sorted(by_base):
            rows = sorted(by_base[base_name], key=lambda r: (-r["swing"], r["key"]))
            p = rows[0]["point"]
            tag = "_".join(Path(str(v)).stem for v in p.labels.values())
            t0 = rows[0]["base"]
            moving = [r for r in rows if r["swing"] > 0]
            alternatives = switch_alternatives(rep, p.cell, sens.measure)
            rep.add(f"Base: `{base_name}` ({sens.measure}: {s(t0)} s).", "")
            tornado_figure(rep, sens, p, tag, t0, moving, alternatives)
            if alternatives:
                rep.add("The open questions' other readings, simulated at the same view (one-sided bars): "
                        + ", ".join(f"{label} {pct(100 * (t - t0) / t0)}" for label, t in alternatives) + ".", "")
            table = [[f"`{r['key']}`", r["value"], pct(100 * (r["low"] - t0) / t0), pct(100 * (r["high"] - t0) / t0),
                      f"{r['low_change']:+.0f}% / {r['high_change']:+.0f}%", "yes" if r["linear"] else "no"]
                     for r in moving[:SENSITIVITY_TABLE_ROWS]]
            rep.add(*md_table(["parameter", "value", "time at low", "time at high", "parameter change", "linear"], table))
            zero = [r for r in rows if r["value"] == 0 and r["slope_per_unit"] != 0]
            if zero:
                rep.add("Zero-valued parameters that would move the time (per unit added): " + ", ".join(
                    f"`{r['key']}` {100 * r['slope_per_unit'] / t0:+.3f}%" for r in sorted(zero, key=lambda r: r["key"])) + ".", "")
            for r in rows:
                csv_rows.append([base_name, r["key"], r["value"], r["base"], r["low"], r["high"], r["low_change"],
                                 r["high_change"], r["slope_per_unit"], int(r["linear"])])
        write_csv(rep.data_dir / f"sensitivity_{sens.name}.csv",
                  ["cell", "parameter", "value", "base_s", "low_s", "high_s", "low_change_percent",
                   "high_change_percent", "slope_s_per_unit", "linear"], csv_rows)


def tornado_figure(rep, sens, point, tag, t0, moving, alternatives):
    """The tornado of one base cell: the parameters that move its time, and beside them the open
    questions' readings that do (the default's own cell is among the readings, unchanged)."""
    parameters = sorted([(r["key"], r["low"], r["high"]) for r in moving], key=lambda b: (-abs(b[2] - b[1]), b[0]))
    readings = sorted([a for a in alternatives if a[1] != t0], key=lambda a: (-abs(a[1] - t0), a[0]))
    if not parameters and not readings:
        return
    name = charts.tornado(rep.fig_dir / f"tornado_{sens.name}_{tag}.png", parameters, readings, t0,
                          f"Sensitivity: {' '.join(str(v) for v in point.labels.values())}", sens.percent)
    left = f"the cost parameters at -{sens.percent:g}% and +{sens.percent:g}%"
    right = "the open questions' other readings"
    if parameters and readings:
        rep.figure(name, f"tornado chart: {left} (left) and {right} (right), each panel on its own scale")
    else:
        rep.figure(name, f"tornado chart: {left if parameters else right}")


def counted_areas(figures) -> dict:
    """Cycles by area: over the timed frame's phases for a render cell, the whole run otherwise."""
    if "render" in figures and figures["render"].get("frame_phases"):
        out = defaultdict(int)
        for name in figures["render"]["frame_phases"]:
            for a, c in figures["by_area_per_phase"].get(name, {}).items():
                out[a] += c
        return dict(out)
    return figures["by_area"]
