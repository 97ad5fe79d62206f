#!/usr/bin/env python3
"""The accuracy map from a finished accuracy study (configs/accuracy/accuracy.yaml).

usage: accuracy_map.py STUDY_OUT OUT_DIR [--source TEXT]

Reads STUDY_OUT/table.csv (one row per case, written by gmix study) and writes to OUT_DIR:
  map.csv            one row per setting and answer: value, change relative to the reference
                     mean, the reference's seed spread, significant or not, relative cost (the
                     runs' CPU time when the study recorded it, else their wall time)
  map.md             the same as a Markdown table (for docs/accuracy.md)
  accuracy_map.png   |change| of each answer against the relative wall time of each setting
  accuracy_map.yaml  what gmix check quotes next to its time-step report
  cases.csv          the table's rows that the map used (small: scalars only)

The reference is the case whose axes are all at their first listed value; every other case
differs from it in exactly one axis (one setting at a time). A change is called significant when
it exceeds twice the standard deviation of the reference's seeds (a single run against the spread
of single runs); with three seeds that spread is itself uncertain by about +-50 %.
"""
import csv
import json
import math
import os
import sys

ANSWERS = [  # column, label, unit
    ("tm_xy", "cross-section mixing time tm_xy", "s"),
    ("cycle_mean", "cycle time (trajectories), mean", "s"),
    ("cycle_median", "cycle time (trajectories), median", "s"),
    ("cg_t_c", "cycle time (coarse-grained)", "s"),
    ("D_einstein", "axial dispersion D, Einstein", "m^2/s"),
    ("D_cycle", "axial dispersion D, per cycle", "m^2/s"),
    ("D_model", "axial dispersion D, diffusion model", "m^2/s"),
    ("tm_z_pred_model", "axial mixing time predicted from D", "s"),
    ("power", "power draw", "W"),
    ("max_overlap", "largest overlap", "R*"),
]
SHORT = {"tm_xy": "tm_xy", "cycle_mean": "cycle mean", "cycle_median": "cycle median",
         "cg_t_c": "CG cycle", "D_einstein": "D Einstein", "D_cycle": "D cycle",
         "D_model": "D model", "tm_z_pred_model": "tm_z from D", "power": "power",
         "max_overlap": "max overlap"}
# how each axis of the accuracy study appears in a config (what gmix check matches)
AXES = {
    "dt": {"label": "dt {v} x Rayleigh", "block": "time", "key": "dt.rayleigh_fraction"},
    "kappa": {"label": "stiffness_scale {v}", "block": "contact", "model": "hertz",
              "key": "stiffness_scale"},
    "scale": {"label": "size scale {v}", "block": "particles", "key": "radius.psd.size_scale"},
    "mu_r": {"label": "rolling mu_r {v}", "block": "contact", "model": "rolling", "key": "mu_r"},
    "tdamp": {"label": "tangential dashpot {v}", "block": "contact", "model": "mindlin",
              "key": "tangential_damping"},
    "wall_mu": {"label": "wall friction {v}", "block": "contact", "model": "mindlin",
                "key": "pairs.mu_s"},
}


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def die(msg):
    print(f"accuracy_map: error: {msg}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    source = None
    if len(argv) == 5 and argv[3] == "--source":
        source = argv[4]
    elif len(argv) != 3:
        die("usage: accuracy_map.py STUDY_OUT OUT_DIR [--source TEXT]")
    src, out = argv[1], argv[2]
    if source is None:
        source = f"the study in {os.path.abspath(src)}"
    table = os.path.join(src, "table.csv")
    study = os.path.join(src, "study.json")
    if not os.path.exists(table) or not os.path.exists(study):
        die(f"'{src}' has no table.csv and study.json: run gmix study on "
            f"configs/accuracy/accuracy.yaml first (it writes them when the cases are done)")
    with open(study) as f:
        S = json.load(f)
    import yaml
    try:
        with open(S["study_file"]) as f:
            axes_values = yaml.safe_load(f)["axes"]
    except (OSError, KeyError, TypeError, yaml.YAMLError) as e:
        die(f"cannot read the axes of the study file {S.get('study_file')!r} ({e})")
    axes = {k: [fnum(x) if not isinstance(x, bool) and not math.isnan(fnum(x)) else x
                for x in v] for k, v in axes_values.items() if k != "seed"}
    unknown = [k for k in axes if k not in AXES]
    if unknown:
        die(f"{study}: axes {unknown} are not accuracy-map axes ({', '.join(AXES)})")
    ref = {k: v[0] for k, v in axes.items()}
    with open(table) as f:
        rows = list(csv.DictReader(f))

    def axis_value(r, k):
        v = r[f"axis:{k}"]
        x = fnum(v)
        return v.lower() if math.isnan(x) else x

    def same(a, b):
        if isinstance(a, float) or isinstance(b, float):
            return fnum(a) == fnum(b)
        return str(a).lower() == str(b).lower()

    refs, variants = [], []
    for r in rows:
        diff = [k for k in axes if not same(axis_value(r, k), ref[k])]
        if not diff:
            refs.append(r)
        elif len(diff) == 1:
            variants.append((diff[0], axis_value(r, diff[0]), r))
        else:
            die(f"case {r['case']} differs from the reference in {diff}: one at a time only")
    if len(refs) < 2:
        die(f"the reference ({ref}) needs at least two seeds for a noise floor; "
            f"found {len(refs)} finished")
    stats = {}
    cost = "cpu_seconds" if all(not math.isnan(fnum(r.get("cpu_seconds"))) for r in rows) \
        else "wall_seconds"
    for col, _, _ in ANSWERS + [(cost, "", ""), ("particle_steps_per_second", "", "")]:
        vals = [fnum(r.get(col)) for r in refs]
        vals = [v for v in vals if not math.isnan(v)]
        n = len(vals)
        m = sum(vals) / n if n else float("nan")
        sd = math.sqrt(sum((v - m) ** 2 for v in vals) / (n - 1)) if n >= 2 else float("nan")
        stats[col] = (m, sd, n)
    os.makedirs(out, exist_ok=True)
    wall_ref = stats[cost][0]

    def label(k, v):
        if isinstance(v, float) and v == int(v) and k in ("scale",):
            v = int(v)
        return AXES[k]["label"].format(v=v)

    out_rows = []
    ref_label = "reference (" + ", ".join(label(k, v) for k, v in ref.items()) + ")"
    for col, name, unit in ANSWERS:
        m, sd, n = stats[col]
        out_rows.append({"setting": "reference", "axis": "", "value_of_axis": "",
                         "answer": col, "value": m, "unit": unit, "change": 0.0,
                         "noise": sd / abs(m) if m else float("nan"), "significant": "",
                         "relative_cost": 1.0, "seeds": n})
    for k, v, r in sorted(variants, key=lambda t: (list(axes).index(t[0]), str(t[1]))):
        rel_cost = fnum(r.get(cost)) / wall_ref if wall_ref else float("nan")
        for col, name, unit in ANSWERS:
            m, sd, n = stats[col]
            x = fnum(r.get(col))
            ch = (x - m) / abs(m) if m and not math.isnan(x) else float("nan")
            noise = sd / abs(m) if m else float("nan")
            sig = (abs(ch) > 2 * noise) if not (math.isnan(ch) or math.isnan(noise)) else None
            out_rows.append({"setting": label(k, v), "axis": k, "value_of_axis": v,
                             "answer": col, "value": x, "unit": unit, "change": ch,
                             "noise": noise,
                             "significant": "" if sig is None else ("yes" if sig else "no"),
                             "relative_cost": rel_cost, "seeds": 1})
    cols = ["setting", "axis", "value_of_axis", "answer", "value", "unit", "change", "noise",
            "significant", "relative_cost", "seeds"]
    with open(os.path.join(out, "map.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in out_rows:
            w.writerow({c: (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in cols})
    keep = ["case"] + [f"axis:{k}" for k in list(axes) + ["seed"]] + [a for a, _, _ in ANSWERS] + [
        "wall_seconds", "cpu_seconds", "particle_steps_per_second", "particles", "steps", "dt"]
    with open(os.path.join(out, "cases.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keep, extrasaction="ignore")
        w.writeheader()
        for r in refs + [r for _, _, r in variants]:
            w.writerow(r)

    # Markdown: one row per setting, one column per answer (change in %, * = significant)
    settings = ["reference"] + [label(k, v) for k, v, _ in
                                sorted(variants, key=lambda t: (list(axes).index(t[0]),
                                                                str(t[1])))]
    by = {(r["setting"], r["answer"]): r for r in out_rows}
    kind = "CPU" if cost == "cpu_seconds" else "wall"
    lines = [f"| setting | {kind} time | " + " | ".join(SHORT[a] for a, _, _ in ANSWERS) + " |",
             "|---|---|" + "---|" * len(ANSWERS)]
    cells = []
    for a, _, unit in ANSWERS:
        m, sd, n = stats[a]
        ok = m and not math.isnan(m)
        cells.append((f"{m:.3g} {unit}" + (f" ± {100 * sd / abs(m):.1f} %" if not math.isnan(sd)
                                            else "")) if ok else "–")
    lines.append(f"| {ref_label}, {stats['tm_xy'][2]} seeds: mean ± seed sd | 1 | "
                 + " | ".join(cells) + " |")
    for s in settings[1:]:
        row = [s, f"{by[(s, ANSWERS[0][0])]['relative_cost']:.2f}"]
        for a, _, _ in ANSWERS:
            r = by[(s, a)]
            if math.isnan(r["change"]):
                row.append("–")
            else:
                row.append(f"{100 * r['change']:+.1f} %" + (" *" if r["significant"] == "yes"
                                                           else ""))
        lines.append("| " + " | ".join(row) + " |")
    with open(os.path.join(out, "map.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    # what gmix check quotes: per axis and measured value, the changes in words
    def words(s):
        parts, sig_parts = [], []
        for a, _, _ in ANSWERS:
            if a == "max_overlap":
                continue
            r = by[(s, a)]
            if math.isnan(r["change"]):
                continue
            t = f"{SHORT[a]} {100 * r['change']:+.0f} %"
            (sig_parts if r["significant"] == "yes" else parts).append(t)
        if not sig_parts:
            return "no answer moves beyond the seed noise"
        return "beyond the seed noise: " + ", ".join(sig_parts) + (
            "; the others within it" if parts else "")
    entries = []
    for k, v, r in variants:
        s = label(k, v)
        e = dict(AXES[k])
        e.pop("label")
        e.update({"value": v, "setting": s,
                  "relative_cost": round(by[(s, ANSWERS[0][0])]["relative_cost"], 3),
                  "says": words(s)})
        entries.append(e)
    for k, v in ref.items():
        e = dict(AXES[k])
        e.pop("label")
        e.update({"value": v, "setting": label(k, v), "relative_cost": 1.0,
                  "says": "the map's reference"})
        entries.append(e)
    noise = ", ".join(f"{SHORT[a]} {100 * stats[a][1] / abs(stats[a][0]):.0f} %"
                      for a, _, _ in ANSWERS if stats[a][0] and a != "max_overlap"
                      and not math.isnan(stats[a][1] / stats[a][0]))
    with open(os.path.join(out, "accuracy_map.yaml"), "w") as f:
        f.write("# written by apps/tools/accuracy_map.py from the accuracy study; gmix check "
                "quotes it\n")
        f.write(f"scene: {json.dumps(S.get('description', ''))}\n")
        f.write(f"source: {json.dumps(source)}\n")
        f.write(f"noise: {json.dumps('seed spread (sd of single runs) at the reference: ' + noise)}\n")
        f.write("entries:\n")
        for e in entries:
            f.write("  - " + json.dumps(e) + "\n")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        die("matplotlib is needed for the figure (apt-get install python3-matplotlib)")
    fig, ax = plt.subplots(figsize=(8.5, 5.5))
    markers = "osD^v<>pPX*"
    for i, (a, _, _) in enumerate([x for x in ANSWERS if x[0] != "max_overlap"]):
        xs, ys = [], []
        for s in settings[1:]:
            r = by[(s, a)]
            if not math.isnan(r["change"]):
                xs.append(r["relative_cost"])
                ys.append(100 * abs(r["change"]))
        ax.scatter(xs, ys, marker=markers[i % len(markers)], label=SHORT[a], alpha=0.8)
    for s in settings[1:]:
        r = by[(s, "tm_xy")]
        top = max(100 * abs(by[(s, a)]["change"]) for a, _, _ in ANSWERS
                  if a != "max_overlap" and not math.isnan(by[(s, a)]["change"]))
        ax.annotate(s, (r["relative_cost"], top), textcoords="offset points",
                    xytext=(4, 4), fontsize=7)
    nz = [100 * 2 * stats[a][1] / abs(stats[a][0]) for a, _, _ in ANSWERS
          if stats[a][0] and a != "max_overlap" and not math.isnan(stats[a][1] / stats[a][0])]
    ax.axhspan(0, max(nz), color="0.9", zorder=0,
               label=f"2 x seed spread (up to {max(nz):.0f} %)")
    ax.set_xscale("log")
    ax.set_xlabel(("CPU" if cost == "cpu_seconds" else "wall") + " time relative to the reference")
    ax.set_ylabel("|change of the answer| relative to the reference mean (%)")
    ax.set_title("What accuracy costs: " + S.get("description", ""), fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "accuracy_map.png"), dpi=120)
    print(f"accuracy_map: {len(refs)} reference seeds, {len(variants)} settings -> {out}")


if __name__ == "__main__":
    main(sys.argv)
