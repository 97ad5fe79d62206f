#!/usr/bin/env python3
"""Pictures of a gmix run: bed snapshots coloured by the mixing labels, and a one-page report.

usage: gmix plot RESULTS.h5 [--trajectory TRAJECTORY.h5] [--out DIR] [--times t1,t2,...]
       (or gmix_plot.py with the same arguments)

Writes to DIR (default: the folder of RESULTS.h5, subfolder plots/):
  report.png   every observer of the run in one page (Lacey M(t) with the fit, energies, power,
               packing, cycle times, dispersion, coarse-grained omega, diffusion model), with
               the run's name, size, steps and wall time
  report.html  the same page plus the snapshots and the key numbers of each observer
  snapshot_axial_<t>.png   side view (z horizontal, y up) of a central slab |x| < R/4,
                           coloured by the axial label (red below the split at t_L)
  snapshot_radial_<t>.png  cross-section (x, y) of a slab around the mid-length,
                           coloured by the radial label (red outside the mass-median radius)
The snapshots need a trajectory (default: trajectory.h5 next to RESULTS.h5); their labels are
the trajectory's label_axial/label_radial fields, or else are set from the positions at the
Lacey observers' t_label with their split. The agitator and vessel surfaces of the trajectory
are drawn in grey. Times default to t_L and three later times up to the last frame.
"""
import argparse
import html
import os
import sys

import h5py
import matplotlib
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
from gmix import attr, num  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection, PolyCollection  # noqa: E402

RED, BLUE = "#d62728", "#1f77b4"


def fail(msg):
    """Bad input: one line on stderr, exit code 2 (as gmix run and analyze)."""
    print(msg, file=sys.stderr)
    sys.exit(2)






# ---- report panels: one function per observer model, drawing into one Axes -------------------

def p_lacey(ax, name, g):
    t, m = np.asarray(g["t"]), np.asarray(g["M"])
    ax.plot(t, m, "o", ms=3, label="DEM")
    fit = g.get("fit")
    if fit is not None and attr(fit, "status") == "converged":
        tm, stm, t0 = num(fit, "tm"), num(fit, "sigma_tm"), num(fit, "t0")
        tt = np.linspace(max(t0, t.min()), t.max(), 300)
        ax.plot(tt, 1 - np.exp(-(tt - t0) / tm), "-", label=f"fit $t_m$ = {tm:.3g} ± {stm:.2g} s")
    ax.axhline(1, color="0.6", lw=0.8, ls=":")
    ax.set(xlabel="t' (s)", ylabel="M", title=f"{name} ({attr(g, 'mode')})")
    ax.legend(fontsize=7)


def p_energy(ax, name, g):
    t = np.asarray(g["t"])
    for k in ("kinetic_translational", "kinetic_rotational", "elastic", "dissipated"):
        if k in g:
            ax.plot(t, np.asarray(g[k]), label=k.replace("_", " "))
    ax.set(xlabel="t (s)", ylabel="J", title=name)
    ax.legend(fontsize=7)


def p_power(ax, name, g):
    t = np.asarray(g["t"])
    ax.plot(t, np.asarray(g["power"]), lw=0.8)
    ax.set(xlabel="t (s)", ylabel="power (W)",
           title=f"{name}: mean {num(g, 'mean_power'):.3g} W from {num(g, 'average_from'):.3g} s")


def p_packing(ax, name, g):
    ax.plot(np.asarray(g["t"]), np.asarray(g["phi_core"]))
    ax.set(xlabel="t (s)", ylabel="φ core", title=f"{name}: φ = {num(g, 'phi'):.4f}")


def p_cycle_time(ax, name, g):
    if "histogram" in g:
        e, c = np.asarray(g["histogram/edges"]), np.asarray(g["histogram/counts"])
        if c.size:
            ax.bar(e[:-1], c, width=np.diff(e), align="edge", color="0.7", edgecolor="0.3")
    mean = num(g, "mean")
    if np.isfinite(mean):
        ax.axvline(mean, color="C3", label=f"mean {mean:.3g} s")
        ax.legend(fontsize=7)
    ax.set(xlabel="cycle time (s)", ylabel="cycles", title=f"{name}: {int(num(g, 'cycles') or 0)} cycles")


def p_cycle_dispersion(ax, name, g):
    dz = np.asarray(g["cycles/dz"]) if "cycles" in g else np.array([])
    if dz.size:
        ax.hist(dz * 1e3, bins=30, color="0.7", edgecolor="0.3")
    ax.set(xlabel="Δz per cycle (mm)", ylabel="cycles",
           title=f"{name}: D_c = {num(g, 'Dc'):.3g} m²/cycle, D = {num(g, 'D'):.3g} m²/s")


def p_einstein(ax, name, g):
    if "sweep" not in g:
        return False
    s = g["sweep"]
    dt, D = np.asarray(s["dt"]), np.asarray(s["D"])
    ok = np.isfinite(D) & (D > 0)
    if ok.any():
        ax.loglog(dt[ok], D[ok], "o", ms=3)
    ax.set(xlabel="Δt (s)", ylabel="D$^z$ (m²/s)",
           title=f"{name}: D = {num(g, 'D'):.3g} m²/s, α = {num(g, 'alpha'):.2f}")


def p_cg(ax, name, g):
    if "omega" not in g:
        return False
    c = np.asarray(g["centres"]) * 1e3
    om = np.asarray(g["omega"])
    lim = np.nanpercentile(np.abs(om), 95) if np.isfinite(om).any() else 1
    im = ax.imshow(om, origin="lower", extent=[c[0], c[-1], c[0], c[-1]], cmap="RdBu_r", vmin=-lim,
                   vmax=lim)
    plt.colorbar(im, ax=ax, label="ω (rad/s)")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", title=f"{name}: ω̄ = {num(g, 'omega_mean'):.3g} rad/s")


def p_diffusion(ax, name, g):
    if "curves" not in g:
        return False
    c = g["curves"]
    t = np.asarray(c["t"])
    ax.plot(t, np.asarray(c["M_dem"]), "ko", ms=3, label="DEM")
    for k in c.keys():
        if k.startswith("M_") and k != "M_dem":
            ax.plot(t, np.asarray(c[k]), "-", label=k[2:])
    ax.set(xlabel="t' (s)", ylabel="M_z", title=f"{name}: diffusion model")
    ax.legend(fontsize=7)


PANELS = {"lacey": p_lacey, "energy": p_energy, "power_draw": p_power,
          "packing_fraction": p_packing, "cycle_time": p_cycle_time,
          "cycle_dispersion": p_cycle_dispersion, "einstein_dispersion": p_einstein,
          "cg_angular_velocity": p_cg, "diffusion_model": p_diffusion}


def key_numbers(g):
    """Scalar attributes of an observer group (and of its fit), for the HTML report."""
    out = []
    for obj, prefix in ((g, ""), (g.get("fit"), "fit.")):
        if obj is None or not isinstance(obj, h5py.Group):
            continue
        for k, v in obj.attrs.items():
            v = attr(obj, k)
            if isinstance(v, (int, float, np.floating, np.integer)):
                out.append((prefix + k, f"{float(v):.6g}"))
            elif isinstance(v, str) and len(v) < 80:
                out.append((prefix + k, v))
    return out


def report(res, out, snapshots):
    with h5py.File(res, "r") as f:
        obs = [(n, g, attr(g, "model")) for n, g in f.get("observers", {}).items()]
        drawn = [(n, g, m) for n, g, m in obs if m in PANELS]
        run = f.get("run")
        head = (f"gmix {attr(f, 'gmix_version')} — run '{attr(f, 'name')}': "
                f"{int(num(run, 'particles'))} particles, {int(num(run, 'steps'))} steps of "
                f"{num(run, 'dt'):.3g} s to t = {num(run, 't_end'):.4g} s, wall "
                f"{num(run, 'wall_seconds'):.1f} s") if run is not None else str(res)
        n = max(1, len(drawn))
        cols = min(3, n)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.9 * rows), squeeze=False)
        for ax in axes.flat[len(drawn):]:
            ax.axis("off")
        for ax, (name, g, model) in zip(axes.flat, drawn):
            try:
                if PANELS[model](ax, name, g) is False:
                    ax.text(0.5, 0.5, f"{name}: no data", ha="center", transform=ax.transAxes)
            except (KeyError, ValueError) as e:  # a panel must not stop the report
                ax.text(0.5, 0.5, f"{name}: {e}", ha="center", transform=ax.transAxes, fontsize=7)
            ax.grid(alpha=0.3)
        fig.suptitle(head, fontsize=10)
        fig.tight_layout(rect=(0, 0, 1, 0.96))
        png = os.path.join(out, "report.png")
        fig.savefig(png, dpi=100)
        plt.close(fig)
        rows_html = []
        for name, g, model in obs:
            kv = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>"
                         for k, v in key_numbers(g))
            rows_html.append(f"<h3>{html.escape(name)} <small>({html.escape(str(model))})</small>"
                             f"</h3><table>{kv}</table>")
    snaps = "".join(f'<figure><img src="{os.path.basename(s)}" width="480">'
                    f"<figcaption>{html.escape(os.path.basename(s))}</figcaption></figure>"
                    for s in snapshots)
    with open(os.path.join(out, "report.html"), "w") as h:
        h.write(f"<!doctype html><html><head><meta charset='utf-8'><title>gmix report</title>"
                f"<style>body{{font-family:sans-serif;margin:2em}}td{{padding:0 1em}}"
                f"figure{{display:inline-block}}</style></head><body><h1>{html.escape(head)}</h1>"
                f"<img src='report.png' width='100%'><h2>Snapshots</h2>{snaps or '(none)'}"
                f"<h2>Observers</h2>{''.join(rows_html)}</body></html>\n")
    return png


# ---- snapshots --------------------------------------------------------------------------------

def lacey_labelling(res):
    """(t_label, axial split, radial split) from the run's labeller (mixing_labels) or its
    Lacey observers, or None."""
    ax_split = rad_split = None
    t_label = None
    with h5py.File(res, "r") as f:
        for name, g in f.get("observers", {}).items():
            if attr(g, "model") == "mixing_labels" and num(g, "labelled") == 1:
                return num(g, "labelled_at"), num(g, "axial_split"), num(g, "radial_split")
        for name, g in f.get("observers", {}).items():
            if attr(g, "model") != "lacey" or "label_split" not in g.attrs:
                continue
            t_label = num(g, "label_time")
            labels = attr(g, "labels", "")
            if labels.startswith("axial_split"):
                ax_split = num(g, "label_split")
            elif labels.startswith("radial_split"):
                rad_split = num(g, "label_split")
    return t_label, ax_split, rad_split


def frame_labels(p, k, res):
    """Axial and radial labels of frame k by row (-1 unlabelled)."""
    ids = np.asarray(p["id/value"][k])
    if "label_axial" in p and "label_radial" in p:
        return np.asarray(p["label_axial/value"][k]), np.asarray(p["label_radial/value"][k])
    t_label, sa, sr = lacey_labelling(res)
    if t_label is None:
        return np.full(ids.shape, -1), np.full(ids.shape, -1)
    times = np.asarray(p["position/time"])
    kl = int(np.searchsorted(times, t_label - 1e-12))
    x0 = np.asarray(p["position/value"][min(kl, len(times) - 1)])
    la = np.where(np.isfinite(x0[:, 2]), (x0[:, 2] < sa) if sa is not None else -1, -1)
    r0 = np.hypot(x0[:, 0], x0[:, 1])
    lr = np.where(np.isfinite(r0), (r0 > sr) if sr is not None else -1, -1)
    if times[k] + 1e-12 < t_label:
        la[:], lr[:] = -1, -1
    return la.astype(int), lr.astype(int)


def surfaces(f, k, proj):
    """Grey polygons of the geometry triangles of frame k, projected with proj (x, y, z -> 2-D)."""
    polys = []
    for name, g in f.get("geometry", {}).items():
        tri = np.asarray(g["triangles"])
        v = np.asarray(g["vertices/value"][min(k, g["vertices/value"].shape[0] - 1)])
        if name in ("vessel",):  # the shell would hide everything: outline only
            continue
        polys.extend(proj(v[t]) for t in tri)
    return polys


def snapshot(f, k, res, out, kind, radius_hint):
    p = f["particles"][list(f["particles"].keys())[0]]
    x = np.asarray(p["position/value"][k])
    r = np.asarray(p["radius/value"][k])
    t = float(p["position/time"][k])
    la, lr = frame_labels(p, k, res)
    ok = np.isfinite(x[:, 0])
    R = radius_hint or np.nanmax(np.hypot(x[ok, 0], x[ok, 1]) + r[ok])
    fig, ax = plt.subplots(figsize=(6.4, 5.4) if kind == "axial" else (5.2, 5.2))
    if kind == "axial":
        sel = ok & (np.abs(x[:, 0]) < 0.25 * R)
        order = np.argsort(x[sel, 0])  # back to front
        xy = np.column_stack([x[sel, 2], x[sel, 1]])[order]
        lab = la[sel][order]
        proj = lambda v: v[:, [2, 1]]  # noqa: E731
        ax.set(xlabel="z (m)", ylabel="y (m)")
        title = f"side view, |x| < {0.25 * R * 1e3:.0f} mm, coloured by the axial label"
        zs = x[ok, 2]
        ax.set_xlim(min(0.0, zs.min()), zs.max() + r.max())
        ax.set_ylim(-R * 1.05, R * 1.05)
    else:
        zmid = 0.5 * (np.nanmin(x[ok, 2]) + np.nanmax(x[ok, 2]))
        dz = 4 * np.nanmean(r[ok])
        sel = ok & (np.abs(x[:, 2] - zmid) < dz)
        order = np.argsort(-x[sel, 2])
        xy = np.column_stack([x[sel, 0], x[sel, 1]])[order]
        lab = lr[sel][order]
        proj = lambda v: v[:, [0, 1]]  # noqa: E731
        ax.set(xlabel="x (m)", ylabel="y (m)")
        title = f"cross-section, |z - {zmid * 1e3:.0f} mm| < {dz * 1e3:.1f} mm, radial label"
        ax.add_patch(plt.Circle((0, 0), R, fill=False, color="0.4", lw=1))
        ax.set_xlim(-R * 1.05, R * 1.05)
        ax.set_ylim(-R * 1.05, R * 1.05)
    rr = r[sel][order]
    colours = np.where(lab == 1, RED, np.where(lab == 0, BLUE, "0.75"))
    polys = surfaces(f, k, proj)
    if polys:
        ax.add_collection(PolyCollection(polys, facecolor="0.55", edgecolor="0.45", lw=0.2,
                                         alpha=0.5, zorder=1))
    ax.add_collection(EllipseCollection(2 * rr, 2 * rr, np.zeros_like(rr), units="xy",
                                        offsets=xy, offset_transform=ax.transData,
                                        facecolors=colours, edgecolors="k", linewidths=0.1,
                                        zorder=2))
    ax.set_aspect("equal")
    ax.set_title(f"t = {t:.3f} s: {title}", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, f"snapshot_{kind}_{t:.3f}.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def snapshots(traj, res, out, times):
    done = []
    with h5py.File(traj, "r") as f:
        p = f["particles"][list(f["particles"].keys())[0]]
        ft = np.asarray(p["position/time"])
        if times is None:
            t_label = lacey_labelling(res)[0] if res else None
            t0 = t_label if t_label is not None else ft[0]
            times = list(np.linspace(t0, ft[-1], 4))
        R = None
        if "geometry" in f and "vessel" in f["geometry"]:
            v = np.asarray(f["geometry/vessel/vertices/value"][0])
            R = float(np.max(np.hypot(v[:, 0], v[:, 1])))
        for t in times:
            k = int(np.argmin(np.abs(ft - t)))
            for kind in ("axial", "radial"):
                done.append(snapshot(f, k, res, out, kind, R))
    return done


def main(argv):
    ap = argparse.ArgumentParser(prog="gmix plot", description=__doc__.split("\n")[0])
    ap.add_argument("results", help="results.h5 of a run (or of gmix analyze)")
    ap.add_argument("--trajectory", help="trajectory for the snapshots (default: next to results)")
    ap.add_argument("--out", help="output folder (default: <results folder>/plots)")
    ap.add_argument("--times", help="snapshot times in s, comma-separated")
    a = ap.parse_args(argv)
    if not os.path.exists(a.results):
        fail(f"gmix plot: error: '{a.results}' does not exist")
    try:
        h5py.File(a.results, "r").close()
    except OSError:
        fail(f"gmix plot: error: '{a.results}' is not a readable HDF5 file")
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.results)), "plots")
    os.makedirs(out, exist_ok=True)
    traj = a.trajectory or os.path.join(os.path.dirname(os.path.abspath(a.results)), "trajectory.h5")
    times = None
    if a.times:
        try:
            times = [float(v) for v in a.times.split(",")]
        except ValueError:
            fail(f"gmix plot: error: --times expects numbers in s, got '{a.times}'")
    snaps = []
    if os.path.exists(traj):
        snaps = snapshots(traj, a.results, out, times)
    elif a.trajectory:
        fail(f"gmix plot: error: trajectory '{traj}' does not exist")
    png = report(a.results, out, snaps)
    print(f"gmix plot: {png}, {os.path.join(out, 'report.html')}, {len(snaps)} snapshots in {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
