#!/usr/bin/env python3
"""Plot every lacey observer in a gmix results.h5: M(t') with the fitted mixing curve.

usage: plot_lacey.py RESULTS.h5 OUT.png
"""
import os
import sys

import matplotlib
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
import gmix  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    groups = gmix.Results(src).by_model("lacey")
    if not groups:
        sys.exit(f"plot_lacey: no lacey observer in {src}")
    fig, axes = plt.subplots(1, len(groups), figsize=(6 * len(groups), 4.5), squeeze=False)
    for ax, g in zip(axes[0], groups):
        t, m = g["t"], g["M"]
        ax.plot(t, m, "o", ms=3, label=f"{g.name}: DEM ({g.attr('mode')}, {int(g.num('bins'))} "
                f"bins, {g.attr('denominator')})")
        fit = g.groups.get("fit")
        if fit is not None and fit.attr("status") == "converged":
            tm, stm, t0, st0 = (fit.num(k) for k in ("tm", "sigma_tm", "t0", "sigma_t0"))
            tt = np.linspace(t.min(), t.max(), 400)
            ax.plot(tt, 1 - np.exp(-(tt - t0) / tm), "-",
                    label=f"fit: $t_m$ = {tm:.4g} ± {stm:.2g} s, $t_0$ = {t0:.3g} ± {st0:.2g} s, "
                          f"$R^2$ = {fit.num('R2'):.3f}")
        elif fit is not None:
            ax.plot([], [], " ", label=f"fit: {fit.attr('status')}")
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        ax.set(xlabel=f"t' = t - t_L ({g.unit('t') or 's'})", ylabel="Lacey index M",
               title=g.name)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print(f"wrote {dst}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
