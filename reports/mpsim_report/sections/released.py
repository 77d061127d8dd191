"""The paper's released tables (VII: 1K -> 16K speedups; VI: other methods), the predictions
without a published figure (the MP-2), and how the machine's units combine into the frame
(overlapped or serialised, and what waits for what). Each section reads the simulated cells and,
where a calibration ran, the same cells re-costed under its fitted values."""
from __future__ import annotations

from statistics import mean

from .. import analysis, charts, paper
from ..measures import timing_of
from ..markdown import md_table, num, pct

TABLE7_TARGET_PERCENT = 10.0   # each mean within this of the paper's
UNCALIBRATED_TARGET_PERCENT = 15.0  # Tables IV and V as derived: the structure carries the model
CONGESTION_TARGET_POINTS = 5.0
LINEAR_SPEEDUP = 16.0
TIMING_STRUCTURE_ANGLES = (0, 40, 80)
SHOWN_SHARE = 0.005            # waits under half a percent of the frame are left out of the table


def findings(rep) -> list:
    """Facts the sections establish about what the model misses, for the summary."""
    if not hasattr(rep, "findings"):
        rep.findings = []
    return rep.findings


def _frame(figures):
    return timing_of(figures, "frame") if figures is not None else None


def speedup_table(points, figures_of) -> dict:
    """(filter, size) -> per-rotation 1K/16K frame-time ratios and their mean, min and max."""
    by = {}
    for p in points:
        key = (p.label("filter"), p.label("size"), p.label("axes"), p.label("angle"))
        by.setdefault(key, {})[p.label("machine")] = _frame(figures_of(p))
    out = {}
    for (f, n, axes, a), t in by.items():
        if t.get("mp1-1k") and t.get("mp1-16k"):
            out.setdefault((f, n), []).append(t["mp1-1k"] / t["mp1-16k"])
    return {k: {"per_angle": v, "mean": mean(v), "min": min(v), "max": max(v)} for k, v in out.items()}


def _cal_figures(rep, key):
    cal_figs = rep.a.get(key, {})
    return lambda p: cal_figs.get(p.cell.name)


def section_table7(rep):
    rep.add("## Table VII: speedup of the 16K MP-1 over the 1K, non-optimised", "")
    if rep.note_if_empty("table7", "Table VII"):
        return
    pts = rep.res.ok_points("table7")
    derived = speedup_table(pts, rep.fig)
    calibrated = speedup_table(pts, _cal_figures(rep, "table7_calibrated")) if rep.a.get("table7_calibrated") else {}
    published = paper.table7()
    details = {}
    for p in pts:
        f = rep.fig(p)
        if f and "render" in f and f["render"].get("mapping_detail"):
            details[p.label("machine")] = f["render"]["mapping_detail"]
    rep.add("The general build (`--build general`: every variable in PE memory, the paper's non-optimised program), "
            "the report's readings on both machines, z-in-cluster mapping ("
            + "; ".join(f"{m}: {d}" for m, d in sorted(details.items())) + "). The 1K machine's PE memory is raised to "
            "hold the float32 arrays (the paper's program held about 4 bytes per voxel, this one 8 and more; memory size "
            "does not enter the timing). Speedup = the 1K frame time over the 16K one, per rotation of Table IV; mean, "
            "minimum and maximum over the 17 rotations.", "")
    rows, hits, n = [], 0, 0
    for (f, size), pub in sorted(published.items()):
        d = derived.get((f, size))
        c = calibrated.get((f, size))
        if d is None:
            continue
        shown = c or d
        diff = 100.0 * (shown["mean"] - pub["mean"]) / pub["mean"]
        n += 1
        hits += abs(diff) <= TABLE7_TARGET_PERCENT
        rows.append([f, f"{size}^3", f"{pub['mean']:.2f} / {pub['min']:.2f} / {pub['max']:.2f}",
                     f"{d['mean']:.2f} / {d['min']:.2f} / {d['max']:.2f}",
                     f"{c['mean']:.2f} / {c['min']:.2f} / {c['max']:.2f}" if c else "-", pct(diff)])
    rep.add(*md_table(["filter", "volume", "paper mean / min / max", "simulated (derived)", "calibrated",
                       "mean diff"], rows))
    series = {"paper": {f: [(s, v["mean"]) for (ff, s), v in published.items() if ff == f] for f in ("foh", "zoh")},
              "simulated": {f: [(s, v["mean"]) for (ff, s), v in (calibrated or derived).items() if ff == f]
                            for f in ("foh", "zoh")}}
    name = charts.speedup_vs_size(rep.fig_dir / "table7_speedup.png", series, LINEAR_SPEEDUP,
                                  "Table VII: 1K -> 16K speedup, mean over the rotations")
    rep.figure(name, "Table VII speedups")
    use = calibrated or derived
    zoh_super = [use[("zoh", s)]["mean"] > LINEAR_SPEEDUP for s in (64, 128, 256) if ("zoh", s) in use]
    sub32 = [use[(f, 32)]["mean"] < 0.8 * LINEAR_SPEEDUP for f in ("foh", "zoh") if (f, 32) in use]
    notes = []
    notes.append(f"zoh supralinear at 64^3 and above (the paper: 17.1 to 20.5): "
                 f"{'reproduced' if zoh_super and all(zoh_super) else 'not reproduced'}")
    notes.append(f"32^3 well below linear (the paper: 9.88 foh, 8.83 zoh): "
                 f"{'reproduced' if sub32 and all(sub32) else 'not reproduced'}")
    rep.add(*[f"- {x}." for x in notes], "")
    rep.add(*router_by_machine(rep, pts), "")
    rep.add(*table7_argument(rep, derived, calibrated), "")
    rep.summary.append(f"- Table VII: {hits} of {n} means within {TABLE7_TARGET_PERCENT:g}% "
                       f"({'calibrated' if calibrated else 'as derived'}); " + "; ".join(notes) + ".")


def table7_argument(rep, derived, calibrated) -> list:
    """Why the speedups come out as they do: the fixed per-frame cost the paper's Table V implies,
    against the simulated machine's, from a least-squares line through each filter's sizes."""
    entries = rep.a.get("entries", [])
    cal = rep.a.get("calibration")
    lines = ["What sets these ratios: a frame is about a + b x (voxels per PE); a fixed part a, paid once per "
             "frame on either machine, pulls the speedup below 16 where there is little virtualisation (32^3 on 16K "
             "PEs is 2 voxels per PE). Fitted to Table V's warping-only times:", ""]
    rows = []
    for f in ("foh", "zoh"):
        pub = {n: v["warp"] for (ff, n), v in paper.table5().items() if ff == f}
        sim = {e.labels["size"]: e.simulated for e in (cal.calibration_entries + cal.validation_entries if cal else entries)
               if e.table == "table5" and e.labels.get("filter") == f and e.measure == "warp" and e.simulated}
        fixed = {}
        for who, data in (("paper", pub), ("simulated" + (" (calibrated)" if cal else ""), sim)):
            if len(data) >= 2:
                a, b = line_fit([(n ** 3 / 16384.0, t) for n, t in sorted(data.items())])
                rows.append([f, who, f"{1e3 * a:.2f} ms", f"{1e3 * b:.3f} ms"])
                fixed[who == "paper"] = a
        if len(fixed) == 2 and fixed[True] > 2 * max(fixed[False], 0.0):
            findings(rep).append(f"a fixed per-frame cost of {1e3 * fixed[True]:.1f} ms ({f}) that the paper's Table V "
                                 f"implies, against the simulated frame's {1e3 * fixed[False]:.1f} ms, and that no "
                                 "source explains")
    lines += md_table(["filter", "source", "fixed part a", "per voxel per PE b"], rows)
    lines.append("The paper's fixed part, some 3 to 5 ms a frame, is independent of the volume and the machine; no "
                 "source names a mechanism of that size, and the simulated frame has none (its fixed costs are the "
                 "compositing tree's few router operations). A per-frame cost is also not identifiable from the two "
                 "128^3 calibration cells, where it is 1% of the time, so it is not fitted: the 32^3 speedups stay "
                 "near linear. The zoh's supralinearity needs the 1K machine's router time per voxel to exceed the "
                 "16K's (the table above); the sources say nothing of the 1K machine's router beyond its bandwidth "
                 "per port, the same as the 16K's, so the network model is the same wiring rule on both.")
    return lines


def router_by_machine(rep, pts) -> list:
    """The router's part of the frame on each machine: its cycles per voxel per PE (what a linear
    speedup keeps equal) and the share of it spent beyond the conflict-free rounds."""
    rows = []
    for f in ("foh", "zoh"):
        for n in (64, 128, 256):
            cells = {}
            for p in pts:
                if p.label("filter") == f and p.label("size") == n:
                    fig = rep.fig(p)
                    if fig and "frame_router" in fig.get("render", {}):
                        cells.setdefault(p.label("machine"), []).append(fig["render"]["frame_router"])
            if len(cells) < 2:
                continue
            row = [f, f"{n}^3"]
            for m in ("mp1-1k", "mp1-16k"):
                rs = cells.get(m, [])
                per_pe = n ** 3 / {"mp1-1k": 1024, "mp1-16k": 16384}[m]
                cyc = mean(r["cycles"] for r in rs)
                cong = sum(r["congestion_cycles"] for r in rs) / max(1, sum(r["cycles"] for r in rs))
                row += [f"{cyc / per_pe:,.0f}", pct(100.0 * cong, False)]
            rows.append(row)
    if not rows:
        return []
    zoh = [r for r in rows if r[0] == "zoh"]
    if zoh and all(float(r[2].replace(",", "")) < float(r[4].replace(",", "")) for r in zoh):
        findings(rep).append("the router: its time per voxel is lower on the simulated 1K machine than on the 16K, "
                             "where the paper's supralinear zoh speedups need it higher")
    return (["The router on each machine, mean over the rotations: its cycles per voxel per PE (equal on both "
             "machines for a linear speedup) and the share of its time beyond the conflict-free rounds:", ""]
            + md_table(["filter", "volume", "1K: router cycles per voxel/PE", "1K: congestion",
                        "16K: router cycles per voxel/PE", "16K: congestion"], rows))


def line_fit(xy):
    n = len(xy)
    mx = sum(x for x, _ in xy) / n
    my = sum(y for _, y in xy) / n
    sxx = sum((x - mx) ** 2 for x, _ in xy)
    b = sum((x - mx) * (y - my) for x, y in xy) / sxx if sxx else 0.0
    return my - b * mx, b


def section_table6(rep):
    rep.add("## Table VI: rotation-only times of other methods against the permutation warp", "")
    entries = rep.a.get("entries", [])
    cal = rep.a.get("calibration")
    warp = {}
    for e in entries:
        if e.table == "table5" and e.measure == "warp" and e.simulated is not None:
            warp[(e.labels["filter"], e.labels["size"])] = [e.simulated, None]
    if cal:
        for e in cal.calibration_entries + cal.validation_entries:
            key = (e.labels.get("filter"), e.labels.get("size"))
            if e.table == "table5" and e.measure == "warp" and key in warp:
                warp[key][1] = e.simulated
    if not warp:
        rep.add("*Skipped: no Table V warp cells in this mode.*", "")
        return
    rep.add("The paper's speedup column is the other method's time over the permutation warp's warping-only time of "
            "Table V (the zoh's, except Vezina et al.'s foh rows); here it is recomputed from the simulated Table V "
            "(optimised build, 16K MP-1, mean over Table IV's rotations).", "")
    rows = []
    for r in paper.table6():
        key = (r["compared_filter"], int(r["size"]))
        if key not in warp:
            continue
        d, c = warp[key]
        ms = r["milliseconds"]
        rows.append([r["method"], r["computer"], r["volume"], num(ms), f"{r['paper_speedup']:.3f}",
                     f"{ms / (1e3 * d):.3f}", f"{ms / (1e3 * c):.3f}" if c else "-"])
    rep.add(*md_table(["method", "computer", "volume", "time ms", "paper's speedup", "simulated (derived)",
                       "calibrated"], rows))
    sim = {k: v[1] or v[0] for k, v in warp.items()}
    rep.add(f"Simulated warping-only times used: " + ", ".join(f"{f} {n}^3 {1e3 * t:.1f} ms" for (f, n), t in sorted(sim.items())
                                                                  if n in (128, 256)) + ".", "")


def section_predictions(rep):
    rep.add("## Predictions without a published figure: the MP-2", "")
    if rep.note_if_empty("predictions", "The MP-2 predictions"):
        return
    rep.add("Stated before any comparison, so that a later check scores them blind. Non-optimised build (as Table VII), "
            "128^3, mean, minimum and maximum of the frame time over Table IV's 17 rotations. The MP-2's model is from "
            "sources alone (models/mp2.toml: the 32-bit ALU at the source's peak instruction rate, a 32-bit memory "
            "interface shared by a chip's two clusters, the MP-1's router rates); the calibrated column applies the "
            "two parameters fitted on the MP-1 unchanged.", "")
    pts = rep.res.ok_points("predictions")
    cal_of = _cal_figures(rep, "predictions_calibrated")
    rows = []
    for m in sorted({p.label("machine") for p in pts}):
        for f in ("foh", "zoh"):
            mine = [p for p in pts if p.label("machine") == m and p.label("filter") == f]
            d = [_frame(rep.fig(p)) for p in mine]
            c = [_frame(cal_of(p)) for p in mine] if rep.a.get("predictions_calibrated") else []
            c = [x for x in c if x is not None]
            if not d:
                continue
            rows.append([m, f, f"{mean(d):.4g} / {min(d):.4g} / {max(d):.4g}",
                         f"{mean(c):.4g} / {min(c):.4g} / {max(c):.4g}" if len(c) == len(d) else "-", len(d)])
    rep.add(*md_table(["machine", "filter", "derived: mean / min / max s", "calibrated: mean / min / max s", "rotations"],
                      rows))


def section_timing_structure(rep):
    rep.add("## How the units combine: overlap, and what waits", "")
    entries = rep.a.get("entries", [])
    serial = rep.a.get("serialised")
    if not entries or serial is None:
        rep.add("*Skipped: no Table IV and V cells in this mode.*", "")
        return
    rep.add("The memory units serve their queue beside the PE ALU and the ACU runs ahead of the array "
            "(`timing.overlap = true`, the sources' reading); serialised, every instruction waits for the one before "
            "(the plain sum of costs). Both from the same runs: the serialised times re-time each run's trace.", "")
    ser_entries = analysis.evaluate([analysis.Entry(e.table, e.labels, e.paper, e.points, e.measure, e.calibration)
                                     for e in entries], lambda p: serial.get(p.cell.name))
    cal = rep.a.get("calibration")
    cal_ser = rep.a.get("calibration_serialised")
    rows = [["overlap (used)", pct(analysis.mape(entries), False),
             pct(analysis.mape(cal.validation_entries), False) if cal else "-",
             ", ".join(f"{p['key']}={p['after']}" for p in cal.parameters) if cal else "-"],
            ["serialised", pct(analysis.mape(ser_entries), False),
             pct(analysis.mape(cal_ser.validation_entries), False) if cal_ser else "-",
             ", ".join(f"{p['key']}={p['after']}" for p in cal_ser.parameters) if cal_ser else "-"]]
    rep.add(*md_table(["reading", "Tables IV and V MAPE as derived", "validation MAPE calibrated", "fitted"], rows))
    # Where the time waits, on the 128^3 frames of Table IV's all-axes row.
    pts = [p for p in rep.res.ok_points("table4") if p.label("axes") == "xyz" and p.label("angle") in TIMING_STRUCTURE_ANGLES]
    srows = []
    for p in sorted(pts, key=lambda p: (p.label("filter"), p.label("angle"))):
        f = rep.fig(p)
        if not f or "stalls" not in f:
            continue
        frame_cycles = sum(f["phases"].get(n, 0) for n in f["render"]["frame_phases"])
        if not frame_cycles:
            continue
        row = [p.label("filter"), p.label("angle"), pct(100.0 * f["memory_busy"] / frame_cycles, False)]
        for unit in ("acu", "array", "memory"):
            waits = sorted(((v["cycles"], k) for k, v in f["stalls"].items()
                            if v["unit"] == unit and v["cycles"] >= SHOWN_SHARE * frame_cycles), reverse=True)
            row.append("; ".join(f"{k} {100.0 * c / frame_cycles:.0f}%" for c, k in waits[:3]) or "-")
        srows.append(row)
    if srows:
        rep.add("The memory units' busy time, and what each unit waited for, as shares of the frame's cycles (a unit "
                "waits for one thing at a time, so its shares add up to at most 100%; the ACU runs ahead, so it waits "
                "most of the time):", "")
        rep.add(*md_table(["filter", "angle (all axes)", "memory units busy", "ACU waited for", "array waited for",
                           "memory units waited for"], srows))


def summary_targets(rep):
    """The figures the timing work is judged by, in the summary, with the mechanism where one is missed."""
    entries = rep.a.get("entries", [])
    if not entries or not any(e.simulated is not None for e in entries):
        return
    derived = analysis.mape(entries)
    rep.summary.insert(0, f"- Tables IV and V as derived (no fitted parameter): MAPE {pct(derived, False)} over "
                          f"{sum(e.simulated is not None for e in entries)} entries (target: at most "
                          f"{UNCALIBRATED_TARGET_PERCENT:g}%): {'met' if derived <= UNCALIBRATED_TARGET_PERCENT else 'missed'}.")
    if rep.res.ok_points("predictions"):
        rep.summary.append("- The MP-2 (no published figure here; the paper's Table VIII is kept back): predictions stated "
                           "in the section \"Predictions without a published figure\".")
    findings = getattr(rep, "findings", [])
    if findings:
        rep.summary.append("- What the misses point to (evidence in the Table VII section): " + "; ".join(findings) + ".")
