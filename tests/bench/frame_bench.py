#!/usr/bin/env python3
"""Host speed of whole renders: the timed frame (foh, zoh), PPS and `mpsim render` end to end,
beside their targets, the real machine's time and a committed baseline.

    frame_bench.py MPSIM [--runs N] [--baseline FILE] [--write-baseline FILE] [--check]
                   [-- RENDER_OPTIONS...]

The host is shared and noisy, so each row is a median, and the cells run interleaved in a
rotating order: a slow stretch of the host then spreads over all rows instead of one.
RENDER_OPTIONS go to every render (the check test's tiny one); targets and real-machine times
hold for the default render only, so they are not shown then.
"""
import argparse
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

# Rows: key, what is timed, target (host s), the real MasPar MP-1 16K's time (s) where the paper
# gives one: Table V's means over its rotations.
ROWS = [
    ("foh_frame", "foh frame (VWS+CS)", 0.25, 0.507),
    ("zoh_frame", "zoh frame (VWS+CS)", 0.1, 0.208),
    ("pps", "PPS (shading), foh runs", 0.3, None),
    ("end_to_end", "mpsim render, end to end", 1.5, None),
]
ROTATE = "40,40,40"
BASELINE_FORMAT = "mpsim-frame-bench-1"


class BenchError(Exception):
    pass


def host_cpu():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def git_commit():
    # The checkout this script is in: `make bench` builds mpsim from the same one. A dirty tree
    # is said, since its numbers belong to no commit.
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        head = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def number(d, key, where):
    v = d.get(key) if isinstance(d, dict) else None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
        raise BenchError(f"{where}: '{key}' is {v!r}, not a non-negative number")
    return float(v)


def read_stats(path, filter_name, strict):
    """Host seconds of the timed frame and of PPS from one run's stats, and what was rendered."""
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        raise BenchError(f"{path}: cannot read the stats: {e}")
    host = d.get("host")
    phases = host.get("phase_seconds") if isinstance(host, dict) else None
    if not isinstance(phases, dict):
        raise BenchError(f"{path}: no host.phase_seconds")
    # The frame is what the renderer timed (VWS and CS unless PPS was put inside the frame).
    render = d.get("render") if isinstance(d.get("render"), dict) else {}
    frame_phases = render.get("frame_phases", ["VWS", "CS"])
    frame = sum(number(phases, p, f"{path}: host.phase_seconds") for p in frame_phases)
    pps = number(phases, "PPS", f"{path}: host.phase_seconds")
    if strict:
        if not str(d.get("format", "")).startswith("mpsim-stats-"):
            raise BenchError(f"{path}: format {d.get('format')!r} is not mpsim stats")
        if render.get("filter") != filter_name:
            raise BenchError(f"{path}: render.filter is {render.get('filter')!r}, expected {filter_name!r}")
        if sorted(frame_phases) != ["CS", "VWS"]:
            raise BenchError(f"{path}: render.frame_phases is {frame_phases!r}, expected VWS and CS")
        for p in ("main", "stats"):
            number(phases, p, f"{path}: host.phase_seconds")
        total = number(host, "seconds", f"{path}: host")
        # Phases are parts of the run; rounding of printed floats aside, they cannot exceed it.
        if sum(phases.values()) > total * 1.001 + 1e-6:
            raise BenchError(f"{path}: host.phase_seconds add up to {sum(phases.values())} s, "
                             f"more than host.seconds {total} s")
    what = f"{d.get('machine')}, {render.get('volume')}, {d.get('fidelity')} fidelity"
    return frame, pps, what


def run(cmd):
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    except OSError as e:
        raise BenchError(f"{cmd[0]}: {e}")
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise BenchError(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr.strip()}")
    return wall


def measure(mpsim, runs, extra, strict, tmp):
    samples = {key: [] for key, *_ in ROWS}
    rendered = []

    def frame_cell(filter_name):
        def cell():
            stats = os.path.join(tmp, f"{filter_name}.json")
            if os.path.exists(stats):
                os.remove(stats)
            run([mpsim, "render", "--rotate", ROTATE, "--filter", filter_name, "--stats", stats] + extra)
            frame, pps, what = read_stats(stats, filter_name, strict)
            rendered.append(what)
            samples[f"{filter_name}_frame"].append(frame)
            # PPS from the foh runs only, so that each row is a median of N runs. Its work
            # depends on the view (at 40,40,40 four times its instructions at 0,0,0), so this
            # is the rotated view's.
            if filter_name == "foh":
                samples["pps"].append(pps)
        return cell

    def end_to_end():
        samples["end_to_end"].append(run([mpsim, "render"] + extra))

    cells = [frame_cell("foh"), frame_cell("zoh"), end_to_end]
    for r in range(runs):
        k = r % len(cells)
        for cell in cells[k:] + cells[:k]:
            cell()
    return {key: statistics.median(v) for key, v in samples.items()}, rendered[-1]


def read_baseline(path):
    try:
        with open(path) as f:
            b = json.load(f)
    except (OSError, ValueError) as e:
        raise BenchError(f"{path}: cannot read the baseline: {e}")
    if not isinstance(b, dict) or b.get("format") != BASELINE_FORMAT:
        raise BenchError(f"{path}: not a frame benchmark baseline ({BASELINE_FORMAT})")
    medians = b.get("median_seconds")
    if not isinstance(medians, dict):
        raise BenchError(f"{path}: no median_seconds")
    for key, *_ in ROWS:
        number(medians, key, f"{path}: median_seconds")
    for key in ("date", "host_cpu", "mpsim_commit"):
        if not isinstance(b.get(key), str):
            raise BenchError(f"{path}: no {key}")
    if not isinstance(b.get("runs"), int) or not isinstance(b.get("render_options"), list):
        raise BenchError(f"{path}: no runs or render_options")
    return b


def baseline_record(medians, runs, extra):
    return {
        "format": BASELINE_FORMAT,
        "what": f"medians of {runs} interleaved runs of host seconds on a shared host "
                f"(tests/bench/frame_bench.py)",
        "date": datetime.date.today().isoformat(),
        "host_cpu": host_cpu(),
        "host_cores": os.cpu_count(),
        "runs": runs,
        "mpsim_commit": git_commit(),
        "render_options": extra,
        "median_seconds": {key: float(f"{medians[key]:.4g}") for key, *_ in ROWS},
    }


def table(medians, rendered, runs, extra, baseline):
    default_render = not extra
    # A baseline of another render would compare different work.
    base = baseline["median_seconds"] if baseline and baseline["render_options"] == extra else None
    head = ["row", "median host s", "target s", "meets target", "real machine s", "ratio host/real",
            "baseline s", "change vs baseline"]
    lines = []
    for key, name, target, real in ROWS:
        m = medians[key]
        t = target if default_render else None
        rm = real if default_render else None
        b = base[key] if base else None
        lines.append([
            name, f"{m:.3f}",
            f"{t:g}" if t is not None else "-",
            ("yes" if m <= t else "no") if t is not None else "-",
            f"{rm:.3f}" if rm is not None else "-",
            f"{m / rm:.2f}" if rm is not None else "-",
            f"{b:.3f}" if b is not None else "-",
            f"{(m - b) / b * 100:+.0f}%" if b else "-",
        ])
    widths = [max(len(r[i]) for r in [head] + lines) for i in range(len(head))]
    fmt = lambda r: "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))
    runs_said = f"medians of {runs} interleaved runs" if runs > 1 else "1 run"
    options = f" (options {' '.join(extra)})" if extra else ""
    out = [f"mpsim frame benchmark: {rendered}{options}; frames at --rotate {ROTATE}, "
           f"end to end with no other options",
           f"{runs_said} on a shared host ({host_cpu()}, {os.cpu_count()} cores); "
           f"single runs vary by about 30%",
           "", fmt(head), fmt(["-" * w for w in widths])]
    out += [fmt(r) for r in lines]
    out.append("")
    out.append("real machine: MasPar MP-1 16K, the paper's Table V mean over its rotations")
    if baseline:
        note = "" if base else " (not compared: it was measured on another render)"
        out.append(f"baseline: {baseline['date']}, {baseline['runs']} runs, mpsim {baseline['mpsim_commit'][:12]}, "
                   f"{baseline['host_cpu']}{note}")
    if not default_render:
        out.append("targets and the real machine's times are for the default render, so not shown")
    return "\n".join(out)


def main(argv):
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mpsim", help="path of the mpsim binary")
    ap.add_argument("--runs", type=int, default=5, help="runs per row; the median is shown (default 5)")
    ap.add_argument("--baseline", help="baseline JSON to compare with")
    ap.add_argument("--write-baseline", metavar="FILE", help="write these medians as a baseline")
    ap.add_argument("--check", action="store_true",
                    help="also validate the stats and baselines (for a test; no timing is asserted)")
    a = ap.parse_args(argv)
    if a.runs < 1:
        ap.error("--runs must be at least 1")
    try:
        baseline = read_baseline(a.baseline) if a.baseline else None
        with tempfile.TemporaryDirectory(prefix="mpsim-frame-bench-") as tmp:
            medians, rendered = measure(a.mpsim, a.runs, extra, a.check, tmp)
        print(table(medians, rendered, a.runs, extra, baseline), flush=True)
        if a.write_baseline:
            record = baseline_record(medians, a.runs, extra)
            tmpfile = a.write_baseline + ".tmp"
            with open(tmpfile, "w") as f:
                json.dump(record, f, indent=2)
                f.write("\n")
            os.replace(tmpfile, a.write_baseline)
            if a.check and read_baseline(a.write_baseline) != record:
                raise BenchError(f"{a.write_baseline}: reads back different from what was written")
            print(f"wrote {a.write_baseline}")
    except BenchError as e:
        print(f"frame_bench: error: {e}", file=sys.stderr)
        return 1
    if a.check:
        print("frame bench check ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
