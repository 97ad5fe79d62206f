#!/usr/bin/python3
"""Plot gmix bench accuracy output: errors against steps per collision and relative cost."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for case, marker in (("wall", "o"), ("pair", "s")):
        for kappa in sorted({float(r["stiffness_scale"]) for r in rows}):
            sel = [r for r in rows if r["case"] == case and float(r["stiffness_scale"]) == kappa]
            if not sel:
                continue
            spc = [float(r["steps_per_collision"]) for r in sel]
            label = f"{case}, kappa={kappa:g}"
            axes[0].loglog(spc, [abs(float(r["restitution_error"])) + 1e-12 for r in sel], marker=marker, label=label)
            axes[1].loglog(spc, [abs(float(r["overlap_error"])) + 1e-12 for r in sel], marker=marker, label=label)
            axes[2].loglog([float(r["relative_cost"]) for r in sel], [abs(float(r["restitution_error"])) + 1e-12 for r in sel],
                           marker=marker, label=label)
    axes[0].set(xlabel="steps per collision", ylabel="RMS |e_eff - e|", title="restitution error (e = 0.5)")
    axes[1].set(xlabel="steps per collision", ylabel="RMS |d_max / d_max,ref - 1|", title="peak-overlap error")
    axes[2].set(xlabel="cost: steps per simulated second / (0.2 Rayleigh, kappa 1e-3)", ylabel="RMS |e_eff - e|",
                title="accuracy against cost")
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
