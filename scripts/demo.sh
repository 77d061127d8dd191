#!/usr/bin/env bash
# The demo: the paper's renderer on a simulated 16K-PE MP-1. The MRI head shipped with Debian's
# VolPack examples (128 x 128 x 84), zero-padded to 128^3 so that its time compares with the
# paper's 128^3 figures, rendered with the permutation warp (trilinear) under the readings the
# report times the paper's tables with (mpsim render's defaults), so that the figures printed
# beside the paper's compare like with like; a second frame at 0 degrees gives the paper's
# congestion measure, (T(view) - T(0)) / T(view). The head fills its box in x and y, where the
# edge ring would add the samples at its faces and, on the SIMD array, double the warp's time; the
# paper's program had no ring, so the demo leaves it out (--edge-ring no).
set -euo pipefail
build=${1:-build}
mpsim="$build/sim/cli/mpsim"
out=out
mkdir -p "$out"
view="-20,-40,0"
common=(--machine mp1-16k --volume head@pad:128 --filter foh --edge-ring no --quantum 100000)

echo "== mpsim render ${common[*]} --rotate $view --image $out/head.png"
"$mpsim" render "${common[@]}" --rotate "$view" --image "$out/head.png" --stats "$out/head.json"
echo
echo "== the same at 0 degrees (no congestion, the paper's reference)"
"$mpsim" render "${common[@]}" --rotate 0,0,0 --image "$out/head0.png" --stats "$out/head0.json" | grep -E "^frame|golden"
echo
# The calibrated model (reports/data/calibration.json: two global parameters fitted on Table IV's
# 0-degree cells by `make report`): the same runs re-timed from their traces, not simulated again.
sets=$(python3 -c 'import json, sys
print(" ".join("--set %s=%s" % (p["key"], p["after"]) for p in json.load(open(sys.argv[1]))["parameters"]))' reports/data/calibration.json)
for run in head head0; do
  # shellcheck disable=SC2086
  "$mpsim" recost "$out/$run.json" --machine "$out/$run.model.toml" $sets > "$out/$run.recost.txt"
done
python3 - "$out/head.json" "$out/head0.json" "$sets" <<'PY'
import json, sys
view, zero = (json.load(open(p)) for p in sys.argv[1:3])
sets = sys.argv[3]

def frame_and_warp(stats, recost_path):
    """The frame's and the warp's seconds re-costed: the phases the frame timer spanned, summed."""
    cycles = {}
    for line in open(recost_path):
        parts = line.split()
        if len(parts) >= 3 and parts[1].isdigit() and parts[2].isdigit():
            cycles[parts[0]] = int(parts[2])
    clock = stats["clock_hz"]
    r = stats["render"]
    return (sum(cycles[p] for p in r["frame_phases"]) / clock, sum(cycles[p] for p in r["warp_phases"]) / clock)

t, t0 = view["render"]["frame_seconds"], zero["render"]["frame_seconds"]
w = view["render"]["warp_seconds"]
ct, cw = frame_and_warp(view, sys.argv[1].replace(".json", ".recost.txt"))
ct0, _ = frame_and_warp(zero, sys.argv[2].replace(".json", ".recost.txt"))
r = view["total"]["router"]
print("simulated MP-1 16K, 128^3, trilinear   as derived   calibrated   paper (Wittenbrink & Somani, Tables IV, V)")
print(f"  frame                              {t:7.3f} s    {ct:7.3f} s    0.507 s (mean over angles)")
print(f"  warping                            {w:7.3f} s    {cw:7.3f} s    0.502 s")
print(f"  at 0 degrees                       {t0:7.3f} s    {ct0:7.3f} s    0.434 s")
print(f"  congestion (T - T0) / T            {100 * (t - t0) / t:6.1f} %    {100 * (ct - ct0) / ct:6.1f} %     19-29 % (permutation warp)")
print(f"  router      {r['rounds']} rounds for a lower bound of {r['lower_bound_rounds']}, {r['blocked_wire_busy']} attempts blocked in the network")
print(f"  golden      {view['render']['golden']}")
print(f"calibrated: {sets} (reports/REPORT.md, section Calibration)")
print(f"image: {sys.argv[1].replace('.json', '.png')}")
PY
