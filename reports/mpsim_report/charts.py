"""The report's charts (matplotlib, Agg). Each function takes plain data and writes one PNG; the
PNG carries no software or date metadata, so the same data give the same file."""
from __future__ import annotations

import math
from pathlib import Path

from .paths import write_atomically

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110
WIDE = (9.0, 4.8)
SQUARE = (6.0, 5.6)
TORNADO_BARS = 15            # the parameters that move the time most; the rest are in the table
FILTER_COLOURS = {"foh": "tab:blue", "trilinear": "tab:blue", "zoh": "tab:orange", "multipass": "tab:green"}
AXES_STYLES = {"x": "-", "y": "--", "z": "-.", "xyz": ":"}
AXES_MARKERS = {"x": "o", "y": "s", "z": "^", "xyz": "D"}

plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.3, "savefig.bbox": "tight"})


def save(fig, path: Path) -> str:
    write_atomically(path, lambda tmp: fig.savefig(tmp, dpi=DPI, metadata={"Software": None}))
    plt.close(fig)
    return path.name


def time_vs_angle(path, series: dict, paper_points: dict, title: str) -> str:
    """Figure 9: series[(filter, axes)] = [(angle, frame s, warp s)]; paper_points[(filter, axes)] =
    [(angle, s)]. Rendering solid, warping-only thin; one panel per filter."""
    filters = sorted({f for f, _ in series} | {f for f, _ in paper_points})
    fig, axs = plt.subplots(1, len(filters), figsize=WIDE, squeeze=False)
    for ax, f in zip(axs[0], filters):
        for axes in AXES_STYLES:
            pts = sorted(series.get((f, axes), []))
            if pts:
                a, frame, warp = zip(*pts)
                ax.plot(a, frame, AXES_STYLES[axes], color=FILTER_COLOURS.get(f), label=f"{axes}: rendering")
                ax.plot(a, warp, AXES_STYLES[axes], color="grey", linewidth=0.8, label=f"{axes}: warping only")
            pp = sorted(paper_points.get((f, axes), []))
            if pp:
                ax.plot(*zip(*pp), AXES_MARKERS[axes], color="black", fillstyle="none", label=f"{axes}: paper")
        ax.set_title(f"{f}")
        ax.set_xlabel("rotation angle (degrees)")
        ax.set_ylabel("time (s)")
        ax.legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    return save(fig, path)


def time_vs_size(path, series: dict, paper_points: dict, title: str) -> str:
    """Figure 10: series[filter] = [(size, frame s, warp s)], paper likewise; log-log."""
    fig, ax = plt.subplots(figsize=SQUARE)
    for f in sorted(set(series) | set(paper_points)):
        c = FILTER_COLOURS.get(f)
        if series.get(f):
            n, frame, warp = zip(*sorted(series[f]))
            voxels = [s ** 3 for s in n]
            ax.plot(voxels, frame, "-", color=c, label=f"{f}: rendering (simulated)")
            ax.plot(voxels, warp, "--", color=c, linewidth=0.8, label=f"{f}: warping only (simulated)")
        if paper_points.get(f):
            n, frame, warp = zip(*sorted(paper_points[f]))
            voxels = [s ** 3 for s in n]
            ax.plot(voxels, frame, "o", color=c, fillstyle="none", label=f"{f}: rendering (paper)")
            ax.plot(voxels, warp, "x", color=c, label=f"{f}: warping only (paper)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("voxels")
    ax.set_ylabel("time (s)")
    ax.set_title(title)
    ax.legend(fontsize=7)
    return save(fig, path)


def congestion(path, simulated: dict, router_share: dict, paper_points: dict, title: str) -> str:
    """Per filter: the paper's measure (T(theta) - T(0)) / T(theta) from the simulated frames
    (solid), the router model's own congestion share of the frame (dashed), the paper's (marks)."""
    filters = sorted({f for f, _ in simulated} | {f for f, _ in paper_points})
    fig, axs = plt.subplots(1, max(1, len(filters)), figsize=WIDE, squeeze=False)
    for ax, f in zip(axs[0], filters):
        for axes in AXES_STYLES:
            if simulated.get((f, axes)):
                ax.plot(*zip(*sorted(simulated[(f, axes)])), AXES_STYLES[axes], color=FILTER_COLOURS.get(f),
                        label=f"{axes}: (T-T0)/T, simulated")
            if router_share.get((f, axes)):
                ax.plot(*zip(*sorted(router_share[(f, axes)])), AXES_STYLES[axes], color="grey", linewidth=0.8,
                        label=f"{axes}: router congestion share")
            if paper_points.get((f, axes)):
                ax.plot(*zip(*sorted(paper_points[(f, axes)])), AXES_MARKERS[axes], color="black",
                        fillstyle="none", label=f"{axes}: paper")
        ax.set_title(f)
        ax.set_xlabel("rotation angle (degrees)")
        ax.set_ylabel("share of the frame (%)")
        ax.legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    return save(fig, path)


def speed_accuracy(path, points: list, floor_seconds: float | None, title: str, error_label: str) -> str:
    """points: [(level, host seconds per frame, error %)]; floor: the functional level's host time."""
    fig, ax = plt.subplots(figsize=SQUARE)
    for level, host, err in points:
        ax.plot([host], [err], "o", markersize=8, label=f"{level}: {host:.3g} s, {err:.2f}%")
        ax.annotate(level, (host, err), textcoords="offset points", xytext=(6, 6))
    if floor_seconds:
        ax.axvline(floor_seconds, color="grey", linestyle="--", label=f"functional (no timing): {floor_seconds:.3g} s")
    ax.set_xscale("log")
    ax.set_xlabel("host seconds per cell")
    ax.set_ylabel(error_label)
    ax.set_title(title)
    ax.legend(fontsize=7)
    return save(fig, path)


def time_vs_quality(path, points: list, title: str) -> str:
    """points: [(filter, object, error, frame seconds)]; one panel per object."""
    objects = sorted({o for _, o, _, _ in points})
    fig, axs = plt.subplots(1, max(1, len(objects)), figsize=WIDE, squeeze=False)
    for ax, o in zip(axs[0], objects):
        for f, obj, err, t in sorted(points):
            if obj == o:
                ax.plot([err], [t], "o", color=FILTER_COLOURS.get(f), markersize=8, label=f)
                ax.annotate(f, (err, t), textcoords="offset points", xytext=(6, 4))
        ax.set_title(o)
        ax.set_xlabel("mean absolute summed error over rays (Table II reading)")
        ax.set_ylabel("simulated frame time (s)")
        ax.legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, path)


def tornado(path, parameters: list, readings: list, base: float, title: str, percent: float) -> str:
    """parameters: [(label, low time, high time)], a cost parameter at -percent and +percent;
    readings: [(label, time)], another reading of an open question (simulated); each list largest
    change first, bars relative to base (%). The readings get a panel and a scale of their own: a
    reading changes the program, and its change can be many times a parameter's, which on one axis
    flattens every parameter bar."""
    panels = [(rows[:TORNADO_BARS], kind) for rows, kind in ((parameters, "parameters"), (readings, "readings")) if rows]
    height = max(len(rows) for rows, _ in panels)
    fig, axs = plt.subplots(1, len(panels), figsize=(8.0 if len(panels) == 1 else 12.0, 0.32 * height + 1.6),
                            squeeze=False, layout="constrained")
    for ax, (rows, kind) in zip(axs[0], panels):
        # Largest at the top, at the same heights in both panels, so bars have one thickness.
        ys = [height - 1 - i for i in range(len(rows))]
        if kind == "parameters":
            ax.barh(ys, [100.0 * (low - base) / base for _, low, _ in rows], color="tab:blue", label=f"-{percent:g}%")
            ax.barh(ys, [100.0 * (high - base) / base for _, _, high in rows], color="tab:red", label=f"+{percent:g}%")
            ax.set_title(f"cost parameters, each at -{percent:g}% and +{percent:g}%", fontsize=9)
        else:
            ax.barh(ys, [100.0 * (t - base) / base for _, t in rows], color="tab:grey", label="another reading (simulated)")
            ax.set_title("the open questions' other readings (simulated; own scale)", fontsize=9)
        ax.set_yticks(ys)
        ax.set_yticklabels([r[0] for r in rows], fontsize=7)
        ax.set_ylim(-0.6, height - 0.4)
        ax.axvline(0, color="black", linewidth=0.8)
        ax.set_xlabel("change of the time (%)")
        ax.legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, path)


def correlation(path, groups: dict, stats: dict, title: str) -> str:
    """Accel-Sim style: groups[name] = [(measured, simulated)], log-log, y = x, Correl and MAE."""
    fig, ax = plt.subplots(figsize=SQUARE)
    values = [v for pts in groups.values() for p in pts for v in p if v > 0]
    for name, pts in sorted(groups.items()):
        if pts:
            ax.plot(*zip(*pts), "o", fillstyle="none", label=name)
    if values:
        lo, hi = min(values) / 1.5, max(values) * 1.5
        ax.plot([lo, hi], [lo, hi], "r-", linewidth=1, label="y = x")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("measured (paper), s")
    ax.set_ylabel("simulated, s")
    r, mae = stats.get("correlation_log"), stats.get("mape")
    ax.set_title(title)
    handles, labels = ax.get_legend_handles_labels()
    summary = f"Correl={r:.3f}  MAE={mae:.2f}%" if r is not None and not math.isnan(r) else f"MAE={mae:.2f}%"
    ax.legend(handles, labels, title=summary, fontsize=7)
    return save(fig, path)


def stacked_bars(path, categories: list, stacks: dict, title: str, ylabel: str, share: bool = False,
                 unit: str = "s") -> str:
    """stacks[part] = [value per category], in the order given. share: each bar scaled to 100%,
    its total (in unit) beside its name, for categories whose totals differ so much that on one
    linear axis only the largest would show."""
    fig, ax = plt.subplots(figsize=(max(6.0, 0.55 * len(categories) + 2.5), 4.8))
    totals = [sum(v[i] for v in stacks.values()) for i in range(len(categories))]
    bottom = [0.0] * len(categories)
    for part, values in stacks.items():
        if share:
            values = [100.0 * v / t if t else 0.0 for v, t in zip(values, totals)]
        ax.bar(range(len(categories)), values, bottom=bottom, label=part)
        bottom = [b + v for b, v in zip(bottom, values)]
    ax.set_xticks(range(len(categories)))
    if share:
        ax.set_xticklabels([f"{c} ({t:.3g} {unit})" for c, t in zip(categories, totals)], rotation=35, ha="right", fontsize=7)
        ax.set_ylabel("share of the bar's total (%), 100%-stacked")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))  # a full bar leaves no room inside
    else:
        ax.set_xticklabels(categories, rotation=35, ha="right", fontsize=7)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    ax.set_title(title)
    return save(fig, path)


def grouped_bars_log(path, categories: list, stacks: dict, title: str, ylabel: str) -> str:
    """stacks[part] = [value per category], in the order given: each category's non-zero parts side
    by side on a log scale. Not stacked: on a log axis a stacked segment's height would not be its
    value. For categories whose totals span decades, where a linear axis shows only the largest."""
    parts = list(stacks)
    colours = {part: f"C{i % 10}" for i, part in enumerate(parts)}
    fig, ax = plt.subplots(figsize=(max(6.0, 0.8 * len(categories) + 2.5), 4.8))
    labelled = set()
    for i in range(len(categories)):
        present = [p for p in parts if stacks[p][i] > 0]
        width = 0.8 / max(1, len(present))
        for j, part in enumerate(present):
            x = i - 0.4 + width * (j + 0.5)
            ax.bar(x, stacks[part][i], width=width, color=colours[part],
                   label=None if part in labelled else part)
            labelled.add(part)
    ax.set_yscale("log")
    ax.set_ylabel(f"{ylabel} (log scale)")
    ax.set_xticks(range(len(categories)))
    ax.set_xticklabels(categories, rotation=35, ha="right", fontsize=7)
    ax.set_title(title)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: parts.index(labels[k]))
    ax.legend([handles[k] for k in order], [labels[k] for k in order], fontsize=7, loc="upper left",
              bbox_to_anchor=(1.0, 1.0))
    return save(fig, path)


def max_error_vs_angle(path, series: dict, paper_angle: float, paper_max: dict, title: str) -> str:
    """Figures 7/8: series[(filter, object)] = [(angle, max error)]; paper's Table III maxima marked."""
    objects = sorted({o for _, o in series})
    # Constrained layout: each panel's y label clears its neighbour's tick labels.
    fig, axs = plt.subplots(1, max(1, len(objects)), figsize=WIDE, squeeze=False, layout="constrained")
    for ax, o in zip(axs[0], objects):
        for (f, obj), pts in sorted(series.items()):
            if obj == o and pts:
                ax.plot(*zip(*sorted(pts)), "-", color=FILTER_COLOURS.get(f), label=f"{f}: measured")
                if (f, o) in paper_max:
                    ax.plot([paper_angle], [paper_max[(f, o)]], "o", color=FILTER_COLOURS.get(f), fillstyle="none",
                            label=f"{f}: paper (Table III, {paper_angle:g} degrees)")
        ax.set_title(o)
        ax.set_xlabel("rotation about all axes (degrees)")
        ax.set_ylabel("maximum absolute summed error")
        ax.legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, path)


def speedup_vs_size(path, series: dict, linear: float, title: str) -> str:
    """Table VII: series[who][filter] = [(size, mean speedup)], who = "paper" or "simulated"."""
    fig, ax = plt.subplots(figsize=SQUARE)
    for who, style in (("paper", "o--"), ("simulated", "s-")):
        for f, pts in sorted(series.get(who, {}).items()):
            if pts:
                n, v = zip(*sorted(pts))
                ax.plot(n, v, style, color=FILTER_COLOURS.get(f), fillstyle="none" if who == "paper" else "full",
                        label=f"{f}: {who}")
    ax.axhline(linear, color="grey", linewidth=0.8, label=f"linear ({linear:g})")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("volume edge (voxels)")
    ax.set_ylabel("speedup, 1K -> 16K PEs")
    ax.legend(fontsize=7)
    ax.set_title(title)
    return save(fig, path)
