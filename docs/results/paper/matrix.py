#!/usr/bin/env python3
"""The paper's matrix as tables: one per answer, fills down, speeds across, from a study's
groups.csv (gmix study, or gmix study --interim while it runs).

usage: matrix.py GROUPS.csv [SEED_SPREAD.csv] > matrix.md

Each cell is the group mean with its error: the standard error from the seed spread pooled
over the replicated groups (pooled_se_*), or the fits' error of the mean where that is larger;
in brackets the group's own seed s.e. and its number of seeds where it has two or more.
The axial mixing time carries "p" where it is the diffusion model's prediction (the
production covers less than two mixing times) and "f" where it is the Lacey fit; "-" is a
case not run yet.
"""
import csv
import math
import sys

ANSWERS = [
    ("tm_z_reported", "axial mixing time tm_z (s)", 1.0, "{:.1f}"),
    ("tm_xy", "cross-section mixing time tm_xy (s)", 1.0, "{:.2f}"),
    ("cycle_mean", "mean cycle time of the large particles, d > d_v75 (s)", 1.0, "{:.2f}"),
    ("cg_t_c", "cycle time from the coarse-grained angular velocity (s)", 1.0, "{:.2f}"),
    ("D_einstein", "axial dispersion D_z, Einstein (1e-5 m^2/s)", 1e5, "{:.2f}"),
    ("D_cycle", "axial dispersion D_z, per cycle (1e-5 m^2/s)", 1e5, "{:.2f}"),
    ("D_model", "axial dispersion D_z, diffusion model fit (1e-5 m^2/s)", 1e5, "{:.2f}"),
    ("power", "power draw (W)", 1.0, "{:.3f}"),
    ("max_overlap", "largest overlap (R*)", 1.0, "{:.2f}"),
]


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def cell(r, key, scale, fmt):
    v = num(r.get(key)) * scale
    if math.isnan(v):
        return "-"
    s = fmt.format(v)
    n = int(num(r.get("replicates")) or 1)
    # as the figures' errors: pooled: the pooled seed s.e., never below the fits' error of
    # the mean (mean fit sigma / sqrt(n))
    err = num(r.get(f"pooled_se_{key}")) * scale
    fit = num(r.get(f"mean_fit_sigma_{key}")) * scale / math.sqrt(n)
    if not math.isnan(fit) and not fit <= err:
        err = fit
    if not math.isnan(err):
        s += f" ± {err:.2g}"
    se = num(r.get(f"se_{key}")) * scale
    if n > 1 and not math.isnan(se):
        s += f" ({se:.2g}, x{n})"
    if key == "tm_z_reported":
        src = str(r.get("tm_z_source", ""))
        s += " " + "/".join({"fitted": "f", "predicted": "p"}.get(x, x) for x in src.split("/"))
    return s


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(argv[1])))
    fills = sorted({num(r["axis:fill"]) for r in rows})
    rpms = sorted({num(r["axis:rpm"]) for r in rows})
    by = {(num(r["axis:fill"]), num(r["axis:rpm"])): r for r in rows}
    out = [f"{len(rows)} groups of the matrix finished. Error: the s.e. from the seed spread "
           "pooled over the replicated groups, or the fits' error of the mean where that is "
           "larger; in brackets the group's own s.e. and its seeds.", ""]
    if len(argv) > 2:
        sp = {r["answer"]: r for r in csv.DictReader(open(argv[2]))}
        out += ["Pooled relative seed spread of one case (dof):", ""]
        out += ["| " + " | ".join(a for a, *_ in ANSWERS if a in sp) + " |",
                "|" + "---|" * sum(a in sp for a, *_ in ANSWERS)]
        out += ["| " + " | ".join(f"{100 * num(sp[a]['relative_sd']):.2g} % ({sp[a]['dof']})"
                                  for a, *_ in ANSWERS if a in sp) + " |", ""]
    for key, label, scale, fmt in ANSWERS:
        out += [f"**{label}**", "",
                "| fill \\ speed | " + " | ".join(f"{r:g} rpm" for r in rpms) + " |",
                "|---|" + "---|" * len(rpms)]
        for f in fills:
            out.append(f"| {f:g} % | " + " | ".join(
                cell(by[(f, r)], key, scale, fmt) if (f, r) in by else "-" for r in rpms) + " |")
        out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv)
