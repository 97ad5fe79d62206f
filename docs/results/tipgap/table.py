#!/usr/bin/env python3
"""The tip-gap sensitivity table (docs/hsbr.md, "The tip gap") from the kept case summaries: the
gaps (docs/results/tipgap) and the blade thicknesses at the calibrated 7 mm gap
(docs/results/tipgap_blade, whose gap is set, not an axis).
Usage: python3 docs/results/tipgap/table.py   (prints a Markdown table, one row per case)"""
import json
import pathlib

here = pathlib.Path(__file__).resolve().parent
rows = []
for f in sorted(here.glob("cases/*/summary.json")) + sorted(here.parent.glob("tipgap_blade/cases/*/summary.json")):
    s = json.loads(f.read_text())
    s.setdefault("axis:geometry.agitator.tip_clearance", 0.007)  # the blade study's set gap
    rows.append(s)
rows.sort(key=lambda s: (s["axis:geometry.agitator.blade_thickness"], s["axis:geometry.agitator.tip_clearance"]))


def pm(s, k):
    v, e = s.get(k), s.get("sigma_" + k)
    if v is None:
        return "–"
    return f"{v:.3g} ± {e:.2g}" if e is not None else f"{v:.3g}"


print("| tip gap (mm) | blade (mm) | tm_xy (s) | t99_xy (s) | cycle mean (s) | cycle median (s) | CG cycle (s) "
      "| D Einstein (m²/s) | D cycle | D model | power (W) | deep share, production | max overlap (R*) | CPU (min) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in rows:
    print(f"| {1e3 * s['axis:geometry.agitator.tip_clearance']:.0f} | {1e3 * s['axis:geometry.agitator.blade_thickness']:.0f} "
          f"| {pm(s, 'tm_xy')} | {s['t99_xy']:.2f} | {pm(s, 'cycle_mean')} | {s['cycle_median']:.3g} | {s['cg_t_c']:.3g} "
          f"| {pm(s, 'D_einstein')} | {pm(s, 'D_cycle')} | {pm(s, 'D_model')} | {s['power']:.3g} "
          f"| {s['frac_deep_production']:.2g} | {s['max_overlap']:.3g} | {s['cpu_seconds'] / 60:.0f} |")
