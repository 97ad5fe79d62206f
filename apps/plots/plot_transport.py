#!/usr/bin/env python3
"""Plots of the circulation and transport observers in a gmix results.h5.

usage: plot_transport.py RESULTS.h5 OUT_DIR

Writes, for each observer found (by its model attribute):
  cycle_time        -> <name>_histogram.png   cycle-time histogram with the mean and median
  cg_angular_velocity -> <name>_omega.png      omega map (and phi) in the xy plane
  einstein_dispersion -> <name>_sweep.png      D(dt) and MSD log-log with the alpha fit
  diffusion_model   -> <name>_curves.png       DEM axial M(t') against the model curves
"""
import os
import sys

import h5py
import matplotlib
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
from gmix import attr  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402




def cycle_time(name, g, out):
    edges, counts = np.asarray(g["histogram/edges"]), np.asarray(g["histogram/counts"])
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.bar(edges[:-1], counts, width=np.diff(edges), align="edge", color="0.7", edgecolor="0.3")
    mean, med = attr(g, "mean"), attr(g, "median")
    if np.isfinite(mean):
        ax.axvline(mean, color="C3", label=f"mean {mean:.3f} s ± {attr(g, 'sigma_mean'):.3f}")
        ax.axvline(med, color="C0", ls="--", label=f"median {med:.3f} s")
    ax.set_xlabel("cycle time Δt$^c$ (s)")
    ax.set_ylabel("cycles")
    ax.set_title(f"{name}: {int(attr(g, 'cycles'))} cycles of {int(attr(g, 'particles_tracked'))} "
                 f"particles ({attr(g, 'size_class')})")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}_histogram.png"), dpi=120)
    plt.close(fig)


def cg(name, g, out):
    if "omega" not in g:
        return
    c = np.asarray(g["centres"]) * 1e3
    om, phi = np.asarray(g["omega"]), np.asarray(g["phi"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    ext = [c[0], c[-1], c[0], c[-1]]
    im = axes[0].imshow(phi, origin="lower", extent=ext, cmap="viridis")
    fig.colorbar(im, ax=axes[0], label="φ")
    axes[0].set_title("solid fraction φ")
    lim = np.nanpercentile(np.abs(om), 95) if np.isfinite(om).any() else 1
    im = axes[1].imshow(om, origin="lower", extent=ext, cmap="RdBu_r", vmin=-lim, vmax=lim)
    fig.colorbar(im, ax=axes[1], label="ω (rad/s)")
    axes[1].set_title(f"ω: mean {attr(g, 'omega_mean'):.3f} rad/s, t$_c$ = {attr(g, 't_c'):.3f} s")
    for ax in axes:
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.add_patch(plt.Circle((0, 0), attr(g, "r_exclude") * 1e3, fill=False, ls=":", color="k"))
    fig.suptitle(f"{name}: coarse-grained over {int(attr(g, 'snapshots'))} snapshots, w = "
                 f"{attr(g, 'width') * 1e3:.2f} mm")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}_omega.png"), dpi=120)
    plt.close(fig)


def einstein(name, g, out):
    if "sweep" not in g:
        return
    s = g["sweep"]
    dt, D, sD, msd = (np.asarray(s[k]) for k in ("dt", "D", "sigma_D", "msd"))
    L = attr(g, "length")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    axes[0].errorbar(dt, D, yerr=sD, fmt="o", ms=3)
    axes[0].plot(dt, L * L / (12 * dt), "k:", label="confinement bound L²/(12Δt)")
    axes[0].axvline(attr(g, "einstein_dt"), color="C3", ls="--",
                    label=f"D = {attr(g, 'D'):.3g} ± {attr(g, 'sigma_D'):.2g} m²/s")
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("Δt (s)")
    axes[0].set_ylabel("D$^z$ (m²/s)")
    axes[0].legend(fontsize=8)
    axes[1].loglog(dt, msd, "o", ms=3, label="MSD$_c$")
    axes[1].axhline(L * L / 6, color="k", ls=":", label="L²/6")
    lo, hi, a = attr(g, "alpha_range_low"), attr(g, "alpha_range_high"), attr(g, "alpha")
    sel = (dt > lo) & (dt < hi)
    if np.isfinite(a) and sel.any():
        x = dt[sel]
        y0 = np.exp(np.mean(np.log(msd[sel]) - a * np.log(x)))
        axes[1].plot(x, y0 * x ** a, "C3-", lw=2, label=f"α = {a:.3f} ± {attr(g, 'sigma_alpha'):.3f}")
    axes[1].set_xlabel("Δt (s)")
    axes[1].set_ylabel("MSD (m²)")
    axes[1].legend(fontsize=8)
    fig.suptitle(f"{name}: {int(attr(g, 'particles_used'))} particles, {int(attr(g, 'samples'))} samples")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}_sweep.png"), dpi=120)
    plt.close(fig)


def diffusion(name, g, out):
    c = g["curves"]
    t = np.asarray(c["t"])
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot(t, np.asarray(c["M_dem"]), "ko", ms=3, label="DEM (axial Lacey)")
    for k in c.keys():
        if k.startswith("M_") and k != "M_dem":
            src = k[2:]
            if src == "fit":
                f = g["fit"]
                lab = f"fit: D = {attr(f, 'D'):.3g} ± {attr(f, 'sigma_D'):.2g} m²/s"
            else:
                p = g[f"predictions/{src}"]
                lab = f"{src}: D = {attr(p, 'D'):.3g} m²/s (RMS {attr(p, 'rms'):.3f})"
            ax.plot(t, np.asarray(c[k]), "-", label=lab)
    ax.set_xlabel("t' (s)")
    ax.set_ylabel("M$_z$")
    ax.set_title(f"{name}: 1-D diffusion model, S = {int(attr(g, 'bins'))} ({attr(g, 'denominator')})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}_curves.png"), dpi=120)
    plt.close(fig)


PLOTS = {"cycle_time": cycle_time, "cg_angular_velocity": cg, "einstein_dispersion": einstein,
         "diffusion_model": diffusion}


def main(src, out):
    os.makedirs(out, exist_ok=True)
    n = 0
    with h5py.File(src, "r") as f:
        for name, g in f.get("observers", {}).items():
            fn = PLOTS.get(attr(g, "model"))
            if fn:
                fn(name, g, out)
                n += 1
    if n == 0:
        sys.exit(f"plot_transport: no transport observer in {src}")
    print(f"plot_transport: {n} plots in {out}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
