#!/usr/bin/env python3
"""The tip-gap sensitivity figure (docs/hsbr.md, "The tip gap") from the kept case summaries:
t99_xy with the paper's 6 s and the calibrated gap, and every other study answer against the
gap (3 mm blades), each normalised by its value at the calibrated 10 mm.
Usage: python3 docs/results/tipgap/figure.py   (writes docs/results/tipgap/sensitivity.png)"""
import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = pathlib.Path(__file__).resolve().parent
rows = [json.loads(f.read_text()) for f in sorted(here.glob("cases/*/summary.json"))]
rows = [s for s in rows if abs(s["axis:geometry.agitator.blade_thickness"] - 0.003) < 1e-9]
rows.sort(key=lambda s: s["axis:geometry.agitator.tip_clearance"])
gap = [1e3 * s["axis:geometry.agitator.tip_clearance"] for s in rows]
ref = next(s for s in rows if abs(s["axis:geometry.agitator.tip_clearance"] - 0.010) < 1e-9)

fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
t99 = [s["t99_xy"] for s in rows]
err = [math.log(100) * s.get("sigma_tm_xy", 0) for s in rows]
a1.errorbar(gap, t99, yerr=err, fmt="o-", color="C0", capsize=3, label="gmix t99_xy (fit)")
a1.axhline(6.0, color="k", ls="--", lw=1, label="paper: homogeneous at ~6 s (scale 3)")
a1.axvline(10.0, color="C3", ls=":", lw=1.5, label="calibrated gap 10 mm")
a1.set_xlabel("tip gap (mm)")
a1.set_ylabel("cross-section t99_xy = t0 + ln(100) tm_xy (s)")
a1.set_title("40 %, 40 rpm, size scale 5, 10 s of production")
a1.legend(fontsize=8)
for key, label in (("tm_xy", "tm_xy"), ("cycle_mean", "cycle time mean"),
                   ("cycle_median", "cycle time median"), ("cg_t_c", "CG cycle time"),
                   ("D_einstein", "D Einstein"), ("D_cycle", "D cycle"), ("D_model", "D model"),
                   ("power", "power"), ("frac_deep_production", "share > 0.5 R*")):
    y = [s.get(key, float("nan")) / ref[key] for s in rows]
    a2.plot(gap, y, "o-", ms=4, label=label)
a2.axvline(10.0, color="C3", ls=":", lw=1.5)
a2.set_yscale("log")
a2.set_xlabel("tip gap (mm)")
a2.set_ylabel("answer / answer at 10 mm")
a2.set_title("every study answer, relative to the calibrated gap")
a2.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(here / "sensitivity.png", dpi=90)
print(f"wrote {here / 'sensitivity.png'} ({len(rows)} gaps)")
