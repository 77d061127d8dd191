"""What the paper leaves open: each reading of an open question simulated at Table IV's views,
scored against the table and its congestion, and argued from the text and the timing."""
from __future__ import annotations

from .. import paper
from ..markdown import md_table, pct, s
from ..measures import timing_of
from .congestion import CONGESTION_REFERENCE_ANGLE, router_share


def section_switches(rep):
    rep.add("## What the paper leaves open: each reading's timing", "")
    published = paper.table4()
    paper_congestion = paper.table4_congestion()
    calibrated = rep.a.get("switch_calibrated", {})
    rep.add("Each reading simulated at 0, 40 and 80 degrees about x, y, z and all three (128^3, mp1-16k), the "
            "other readings at their defaults. Error against Table IV as derived and under the calibrated "
            "parameters (the same two global values as the tables, re-costed); the congestion gap is the "
            "mean distance, in points, of the calibrated (T-T0)/T from the paper's; the spread is the "
            f"largest minus the smallest frame time over the axis sets at {CONGESTION_REFERENCE_ANGLE} degrees (the paper's: "
            + ", ".join(f"{flt} {s(v)}" for flt, v in sorted(axis_spread(published).items()))
            + " s), which the cluster mapping and the router decide.", "")
    any_shown = False
    for sw in rep.plan.switches:
        name = f"switch:{sw.name}"
        rep.add(f"### {sw.name}", "", f"Question: {sw.question}. Readings: "
                + ", ".join(f"`--{sw.option} {r}`" + (" (default)" if r == sw.default else "") for r in sw.readings) + ".", "")
        if rep.note_if_empty(name, sw.name):
            continue
        any_shown = True
        pts = rep.res.ok_points(name)
        rows, scores = [], {}
        for reading in sw.readings:
            rp = [p for p in pts if p.label("reading") == reading]
            derived = {(p.label("filter"), p.label("axes"), p.label("angle")): timing_of(rep.fig(p), "frame")
                       for p in rp}
            cal = {(p.label("filter"), p.label("axes"), p.label("angle")):
                   timing_of(calibrated[p.cell.name], "frame") if p.cell.name in calibrated else None for p in rp}
            err, cal_err = mean_error(derived, published), mean_error(cal, published)
            gap = congestion_gap(cal, paper_congestion)
            shares = [router_share(rep.fig(p)) for p in rp]
            spread = axis_spread(derived)
            scores[reading] = (cal_err, gap)
            rows.append([reading, len(rp), pct(err, False), pct(cal_err, False),
                         "-" if gap is None else f"{gap:.1f}",
                         pct(sum(shares) / len(shares) if shares else None, False),
                         ", ".join(f"{f} {s(v)}" for f, v in sorted(spread.items()))])
            if sw.stats_field and reading == sw.default:
                seen = sorted({str(rep.fig(p)["render"].get(sw.stats_field)) for p in rp})
                if seen != [reading]:
                    rep.add(f"*Check: the default cells report {sw.stats_field} = {', '.join(seen)}, not "
                            f"{reading}: HOOK (renderer), correct the switch's default in reports/experiments.py.*", "")
        rep.add(*md_table(["reading", "cells", "MAPE vs Table IV", "calibrated MAPE", "congestion gap (points)",
                           "mean router congestion", f"axis-set spread at {CONGESTION_REFERENCE_ANGLE} degrees (s)"], rows))
        rep.add(*switch_argument(sw, scores), "")
    if not any_shown:
        rep.add("*No switch variant ran in this mode.*", "")


def axis_spread(times) -> dict:
    """Largest minus smallest frame time over the axis sets at the reference angle, per filter."""
    out = {}
    for flt in ("foh", "zoh"):
        at = [t for (f, axes, a), t in times.items() if f == flt and a == CONGESTION_REFERENCE_ANGLE and t]
        if at:
            out[flt] = max(at) - min(at)
    return out


def mean_error(times, published):
    errs = [abs(100.0 * (t - published[k]) / published[k]) for k, t in times.items() if t and published.get(k)]
    return sum(errs) / len(errs) if errs else None


def congestion_gap(times, paper_congestion):
    """Mean |(T-T0)/T simulated - paper| in points over a reading's rotated cells."""
    t0 = {f: t for (f, axes, a), t in times.items() if a == 0 and t}
    gaps = [abs(100.0 * (t - t0[f]) / t - 100.0 * paper_congestion[(f, axes, a)])
            for (f, axes, a), t in times.items()
            if a and t and f in t0 and (f, axes, a) in paper_congestion]
    return sum(gaps) / len(gaps) if gaps else None


def switch_argument(sw, scores) -> list:
    """The argument for a reading: what the text says, then what the timing says, then which way
    the report leans and why. The text decides where it speaks; the timing where it is silent."""
    def best(i):
        have = {r: v[i] for r, v in scores.items() if v[i] is not None}
        return min(have, key=have.get) if have else None
    by_error, by_congestion = best(0), best(1)
    out = [f"- The text: {sw.evidence or 'silent'}."]
    if by_error is None:
        out.append("- The timing: no calibrated cells in this run.")
        return out
    out.append(f"- The timing: lowest calibrated error `{by_error}` ({scores[by_error][0]:.1f}%); "
               + (f"congestion pattern closest to the paper's `{by_congestion}` ({scores[by_congestion][1]:.1f} points)."
                  if by_congestion else "no congestion figures."))
    speaks = bool(sw.evidence) and not sw.evidence.startswith("silent")
    if speaks:
        agree = by_error == sw.default
        out.append(f"- Reading used: `{sw.default}`, as the text says; the timing "
                   + ("agrees." if agree else f"would prefer `{by_error}`, by "
                      f"{scores[sw.default][0] - scores[by_error][0]:.1f} points of error, which the text outweighs."))
    else:
        agree = by_error == sw.default and by_congestion in (None, sw.default)
        out.append(f"- Reading used: `{sw.default}`; "
                   + ("the timing favours it on both counts." if agree else
                      f"the timing favours `{by_error}` on error and `{by_congestion}` on congestion: an open "
                      "question, which a measurement on the real machine would settle (the default stays, so "
                      "that the tables do not depend on a reading fitted to them)."))
    return out


def switch_alternatives(rep, base_cell, measure) -> list:
    """(label, time) of each switch reading simulated at the base cell's view: the base's
    options plus the switch's. These are simulated, not re-costed (a reading changes the code)."""
    base_opts = dict(base_cell.options)
    out = []
    for sw in rep.plan.switches:
        # Timing cells carry every reading explicitly: compare without the switch's own.
        base_rest = {k: v for k, v in base_opts.items() if k != sw.option}
        for p in rep.res.ok_points(f"switch:{sw.name}"):
            opts = dict(p.cell.options)
            reading = opts.pop(sw.option, None)
            if reading is not None and opts == base_rest and p.cell.fidelity == base_cell.fidelity:
                out.append((f"switch {sw.option}={reading}", timing_of(rep.fig(p), measure)))
    return sorted(out)
