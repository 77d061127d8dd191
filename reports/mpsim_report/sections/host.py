"""The last sections: what was skipped and where the sweep is declared, and this run's host
figures (timings that vary from run to run and are never compared)."""
from __future__ import annotations

from collections import defaultdict

from ..markdown import md_table, pct


def section_skipped(rep):
    rep.add("## Skipped experiments; where the sweep is declared", "")
    if rep.res.skipped:
        rep.add(*md_table(["experiment", "reason", "points"],
                          [[e, reason, n] for e, reason, n in sorted(rep.res.skipped)]))
    else:
        rep.add("Nothing skipped.", "")
    hooks = rep.plan.extra.get("hooks", ())
    if hooks:
        rep.add("Where the sweep is declared:", "",
                *md_table(["where", "what"], [[f"`{w}`", what] for w, what in hooks]))
    if rep.res.failures:
        rep.add("Failed cells:", "", *md_table(["cell", "error"], [[f"`{n}`", e.splitlines()[0] if e else ""]
                                                                   for n, e in sorted(rep.res.failures)]))


def section_host(rep):
    """Host figures: this run's timings. Not compared, not deterministic."""
    r = rep.res
    rep.add("## Host figures (this run; not compared)", "",
            f"- engine: {r.engine}",
            f"- cells simulated this run: {r.counts['simulated']}, from the cache: {r.counts['cached']}; "
            f"re-costs run: {r.counts['recost_run']}, from the cache: {r.counts['recost_cached']}",
            f"- wall time of the whole command: {rep.a.get('wall_seconds', 0.0):.1f} s", "")
    if rep.a.get("fidelity_points"):
        rep.add("Speed against accuracy (the chart's points):", "", *md_table(
            ["level", "host s per cell", "MAPE vs paper"],
            [[lvl, f"{h:.4g}", pct(m, False)] for lvl, h, m in rep.a["fidelity_points"]]))
    by_level = defaultdict(list)
    for o in r.outcomes.values():
        if o.host and o.host.get("host_seconds") is not None:
            by_level[(o.cell.command, o.cell.fidelity)].append(o.host["host_seconds"])
    if by_level:
        rep.add(*md_table(["command", "fidelity", "cells", "mean host s", "max host s"],
                          [[c, f, len(v), f"{sum(v) / len(v):.4g}", f"{max(v):.4g}"] for (c, f), v in sorted(by_level.items())]))
