#!/usr/bin/python3
"""Plot every lacey observer in a gmix results.h5: M(t') with the fitted mixing curve.

usage: plot_lacey.py RESULTS.h5 OUT.png
"""
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def attr(obj, key, default=None):
    v = obj.attrs.get(key, default)
    return v.decode() if isinstance(v, bytes) else v


def main(src, dst):
    with h5py.File(src, "r") as f:
        groups = [(name, g) for name, g in f.get("observers", {}).items() if attr(g, "model") == "lacey"]
        if not groups:
            sys.exit(f"plot_lacey: no lacey observer in {src}")
        fig, axes = plt.subplots(1, len(groups), figsize=(6 * len(groups), 4.5), squeeze=False)
        for ax, (name, g) in zip(axes[0], groups):
            t, m = np.asarray(g["t"]), np.asarray(g["M"])
            ax.plot(t, m, "o", ms=3, label=f"{name}: DEM ({attr(g, 'mode')}, {int(attr(g, 'bins'))} bins, {attr(g, 'denominator')})")
            fit = g.get("fit")
            if fit is not None and attr(fit, "status") == "converged":
                tm, stm, t0, st0 = (float(attr(fit, k)) for k in ("tm", "sigma_tm", "t0", "sigma_t0"))
                tt = np.linspace(t.min(), t.max(), 400)
                ax.plot(tt, 1 - np.exp(-(tt - t0) / tm), "-",
                        label=f"fit: $t_m$ = {tm:.4g} ± {stm:.2g} s, $t_0$ = {t0:.3g} ± {st0:.2g} s, $R^2$ = {float(attr(fit, 'R2')):.3f}")
            elif fit is not None:
                ax.plot([], [], " ", label=f"fit: {attr(fit, 'status')}")
            ax.axhline(1.0, color="grey", lw=0.8, ls=":")
            ax.set(xlabel="t' = t - t_L (s)", ylabel="Lacey index M", title=name)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower right")
        fig.tight_layout()
        fig.savefig(dst, dpi=110)
    print(f"wrote {dst}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
