"""Calibration: the fitted global parameters, and the error on the cells they were fitted on
apart from the cells they predict."""
from __future__ import annotations

import json

from .. import analysis
from ..markdown import md_table, pct
from ..paths import write_text_atomically

TARGET_CELL_PERCENT = 10.0
TARGET_MEAN_PERCENT = 5.0


def section_calibration(rep):
    rep.add("## Calibration", "")
    cal = rep.a.get("calibration")
    decl = rep.plan.calibration
    if cal is None:
        rep.add("*Skipped: no calibration cells in this mode (" + (decl.subset_name if decl else "none declared")
                + ").*", "")
        entries = rep.a.get("entries", [])
        if entries and any(e.simulated is not None for e in entries):
            rep.summary.append(f"- Table IV and V, model as derived: MAPE {pct(analysis.mape(entries), False)} "
                               f"over {sum(e.simulated is not None for e in entries)} entries.")
        return
    rep.add(f"Two global parameters, each a physical quantity with a unit, fitted by least squares on relative "
            f"error over {cal.subset_name} only, through exact re-timing of their runs (Gauss-Newton: the "
            "units overlap, so a time is not linear in a parameter); no per-cell tuning. They apply unchanged "
            "to every other cell, table and machine, the MP-2 included. The uncalibrated error (as derived) is "
            "the model's own measure.", "")
    if cal.note:
        rep.add(f"*{cal.note}.*", "")
    rep.add(*md_table(["parameter", "meaning", "unit", "as derived", "fitted", "plausible range", "in range"],
                      [[f"`{p['key']}`", p.get("meaning", ""), p.get("unit", ""), p["before"], p["after"],
                        f"{p['plausible'][0]:g} to {p['plausible'][1]:g}" if p.get("plausible") else "-",
                        "yes" if p.get("in_range") else "**no**"] for p in cal.parameters]))
    for p in cal.parameters:
        if p.get("why_plausible"):
            rep.add(f"- `{p['key']}`: {p['why_plausible']}.")
    rep.add("")
    entries = rep.a["entries"]
    calib_derived = [e for e in entries if e.calibration]
    valid_derived = [e for e in entries if not e.calibration]
    rows = [["calibration cells", len(cal.calibration_entries), pct(analysis.mape(calib_derived), False),
             pct(analysis.mape(cal.calibration_entries), False)],
            ["validation cells (prediction)", len(cal.validation_entries), pct(analysis.mape(valid_derived), False),
             pct(analysis.mape(cal.validation_entries), False)]]
    rep.add(*md_table(["entries", "n", "MAPE as derived", "MAPE calibrated"], rows))
    allc = cal.calibration_entries + cal.validation_entries
    within = sum(1 for e in allc if e.simulated is not None and abs(e.error_percent()) <= TARGET_CELL_PERCENT)
    n = sum(1 for e in allc if e.simulated is not None)
    rep.summary.append(f"- Table IV and V, calibrated ({', '.join(p['key'] + '=' + str(p['after']) for p in cal.parameters)}): "
                       f"MAPE {pct(analysis.mape(cal.calibration_entries), False)} on the calibration cells, "
                       f"{pct(analysis.mape(cal.validation_entries), False)} on the {len(cal.validation_entries)} "
                       f"validation entries; {within} of {n} within {TARGET_CELL_PERCENT:g}% "
                       f"(targets: every entry within {TARGET_CELL_PERCENT:g}%, mean under {TARGET_MEAN_PERCENT:g}%).")
    write_text_atomically(rep.data_dir / "calibration.json",
                          json.dumps({"subset": cal.subset_name, "parameters": cal.parameters,
                                      "mape_calibration": analysis.mape(cal.calibration_entries),
                                      "mape_validation": analysis.mape(cal.validation_entries)}, indent=1, sort_keys=True) + "\n")
