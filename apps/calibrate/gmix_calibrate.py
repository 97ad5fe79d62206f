#!/usr/bin/env python3
"""gmix calibrate: contact parameters fitted to calibration tests, with their covariance.

usage: gmix calibrate CALIBRATION.yaml [--cores N] [--slurm | --profile DIR] [--out DIR]
                      [--table-only] [--fit-only]

The calibration file (docs/calibration.md) names the parameters with their ranges, the tests
(configs whose observer gives one number, e.g. heap_angle or drum_angle), a design of runs and
the targets (given values, or measured by running a test at a reference point). Every set of
runs is a study (gmix study: Snakemake, local or Slurm, resumable, finished cases kept); then a
response surface is fitted per test and the parameters that meet every target are found with
their covariance. Output in OUT: calibration.csv (the runs), surfaces.json (coefficients and
covariances), result.json, calibrated.yaml (the keys to paste, with provenance), one figure per
test (surface_<test>.png: the surface, its target band, the design and the solution with its
error ellipse) and, with truth:, the recovery check (recovery.json).
"""
import argparse
import csv
import datetime
import json
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "../common"))
import calib_math as cm  # noqa: E402
import gmix_tools  # noqa: E402

ANSWERS = {"heap_angle": "heap_angle", "drum_angle": "drum_angle"}
DEFAULT_TP = {"particle_steps_per_second": 3.5e6,
              "source": "hsbr scale 5, one case per core, 2026-12 (docs/performance.md)"}


class CalibrationError(Exception):
    pass


def need(cond, msg):
    if not cond:
        raise CalibrationError(msg)


def number(v, where):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise CalibrationError(f"{where}: expected a number, got {v!r}")
    need(math.isfinite(x), f"{where}: expected a finite number, got {v!r}")
    return x


def seeds_of(v, where):
    need(isinstance(v, list) and v and all(isinstance(s, int) and s >= 0 for s in v)
         and len(set(v)) == len(v), f"{where}: give a list of distinct whole numbers >= 0, "
         f"e.g. [1, 2, 3]")
    return v


def load(path):
    import yaml
    try:
        C = yaml.safe_load(open(path))
    except OSError as e:
        raise CalibrationError(f"cannot read the calibration file '{path}': {e.strerror}")
    except yaml.YAMLError as e:
        raise CalibrationError(f"{path}: not valid YAML: {e}")
    need(isinstance(C, dict), f"{path}: expected a mapping with calibration:, parameters:, "
         f"tests:, design:, targets:")
    known = {"calibration", "description", "parameters", "tests", "design", "targets", "surface",
             "truth", "threads", "throughput", "keep", "slurm"}
    for k in C:
        need(k in known, f"{path}: unknown key '{k}' (known: {', '.join(sorted(known))})")
    name = C.get("calibration")
    need(isinstance(name, str) and re.fullmatch(r"[A-Za-z0-9_-]+", name or ""),
         f"{path}: 'calibration' must be a name of letters, digits, _ and - (got {name!r})")
    base = os.path.dirname(os.path.abspath(path))
    P = C.get("parameters")
    need(isinstance(P, dict) and P, f"{path}: 'parameters' must map names to {{key, range}}, "
         f"e.g. mu_s: {{key: contact.hertz_mindlin_rolling.mu_s, range: [0.3, 1.0]}}")
    params = []
    for pn, spec in P.items():
        w = f"{path}: parameters.{pn}"
        need(re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", pn), f"{w}: a name of letters, digits, _")
        need(isinstance(spec, dict) and isinstance(spec.get("key"), str) and "." in spec["key"],
             f"{w}: give key: (the config key path, e.g. contact.hertz_mindlin_rolling.mu_s) and range:")
        r = spec.get("range")
        need(isinstance(r, list) and len(r) == 2, f"{w}.range: give [low, high]")
        lo, hi = number(r[0], f"{w}.range"), number(r[1], f"{w}.range")
        need(lo < hi, f"{w}.range: low {lo:g} must be below high {hi:g}")
        scale = spec.get("scale", "linear")
        need(scale in ("linear", "log"), f"{w}.scale: give linear or log (got {scale!r})")
        need(scale == "linear" or lo > 0, f"{w}.scale: log needs a range above 0")
        for k in spec:
            need(k in ("key", "range", "scale"), f"{w}: unknown key '{k}' (key, range, scale)")
        params.append({"name": pn, "key": spec["key"], "lo": lo, "hi": hi, "log": scale == "log"})
    T = C.get("tests")
    need(isinstance(T, dict) and T, f"{path}: 'tests' must map names to {{config, answer}}")
    tests = []
    for tn, spec in T.items():
        w = f"{path}: tests.{tn}"
        need(isinstance(spec, dict) and isinstance(spec.get("config"), str),
             f"{w}: give config: (a scene, relative to this file) and answer:")
        cfg = os.path.normpath(os.path.join(base, spec["config"]))
        need(os.path.isfile(cfg), f"{w}.config: no file '{cfg}'")
        ans = spec.get("answer")
        need(ans in ANSWERS, f"{w}.answer: '{ans}' is not a test answer (known: "
             f"{', '.join(ANSWERS)})")
        tests.append({"name": tn, "config": cfg, "answer": ans})
    D = C.get("design") or {}
    need(isinstance(D, dict), f"{path}: 'design' must be a mapping")
    for k in D:
        need(k in {"grid", "space_filling", "seeds", "seed"},
             f"{path}: unknown key design.{k} (known: grid, space_filling, seeds, seed)")
    need(("grid" in D) != ("space_filling" in D),
         f"{path}: design: give grid: [levels per parameter] or space_filling: N, not both")
    if "grid" in D:
        g = D["grid"]
        need(isinstance(g, list) and len(g) == len(params) and
             all(isinstance(n, int) and n >= 1 for n in g),
             f"{path}: design.grid: give one number of levels (>= 1) per parameter "
             f"({len(params)})")
        units = cm.grid_design(g)
    else:
        n = D["space_filling"]
        need(isinstance(n, int) and n >= 2, f"{path}: design.space_filling: give N >= 2 points")
        units = cm.space_filling_design(n, len(params), seed=int(D.get("seed", 1)))
    design_seeds = seeds_of(D.get("seeds", [1]), f"{path}: design.seeds")
    surface = C.get("surface", "quadratic")
    need(surface in ("linear", "interaction", "quadratic"),
         f"{path}: surface: give linear, interaction or quadratic (got {surface!r})")
    TG = C.get("targets")
    need(isinstance(TG, dict), f"{path}: 'targets' must give one target per test")
    targets = {}
    for t in tests:
        w = f"{path}: targets.{t['name']}"
        spec = TG.get(t["name"])
        need(isinstance(spec, dict), f"{w}: missing; give {{value, sigma}} or {{measure: "
             f"{{config, seeds, set}}}}")
        if "measure" in spec:
            m = spec["measure"]
            need(isinstance(m, dict), f"{w}.measure: a mapping {{config, seeds, set}}")
            cfg = os.path.normpath(os.path.join(base, m.get("config", t["config"])))
            need(os.path.isfile(cfg), f"{w}.measure.config: no file '{cfg}'")
            sets = m.get("set") or {}
            need(isinstance(sets, dict), f"{w}.measure.set: map parameters or keys to values")
            targets[t["name"]] = {"measure": {"config": cfg, "set": sets,
                                              "seeds": seeds_of(m.get("seeds", [1, 2, 3]),
                                                                f"{w}.measure.seeds")}}
        else:
            targets[t["name"]] = {"value": number(spec.get("value"), f"{w}.value"),
                                  "sigma": number(spec.get("sigma"), f"{w}.sigma")}
            need(targets[t["name"]]["sigma"] > 0, f"{w}.sigma: must be > 0")
    for k in TG:
        need(k in {t["name"] for t in tests}, f"{path}: targets.{k} is not a test")
    truth = C.get("truth")
    if truth is not None:
        need(isinstance(truth, dict) and set(truth) == {p["name"] for p in params},
             f"{path}: truth: give every parameter's value ({', '.join(p['name'] for p in params)})")
        truth = {k: number(v, f"{path}: truth.{k}") for k, v in truth.items()}
    keep = C.get("keep")
    if keep is not None:
        need(isinstance(keep, str) and keep.strip(), f"{path}: 'keep' must name a folder")
        keep = os.path.normpath(os.path.join(base, keep))
    threads = C.get("threads", 1)
    need(isinstance(threads, int) and threads >= 1, f"{path}: 'threads' must be a whole number "
         f">= 1")
    return {"name": name, "description": str(C.get("description", "")), "path": path,
            "params": params, "tests": tests, "units": units, "design_seeds": design_seeds,
            "surface": surface, "targets": targets, "truth": truth, "keep": keep,
            "threads": threads, "throughput": C.get("throughput") or DEFAULT_TP,
            "slurm": C.get("slurm") or {}}


def fmt_value(x):
    return float(f"{x:.4g}")


def design_points(C):
    pts = []
    for u in C["units"]:
        pts.append({p["name"]: fmt_value(float(cm.from_unit(uk, p["lo"], p["hi"], p["log"])))
                    for p, uk in zip(C["params"], u)})
    return pts


def write_study(C, out, name, config, points, seeds, fixed):
    """A study file for one set of runs: the design points (a matrix of one point each) or one
    reference point, times the seeds."""
    import yaml
    names = [p["name"] for p in C["params"]]
    sdir = os.path.join(out, "studies")
    os.makedirs(sdir, exist_ok=True)
    S = {"study": name, "description": f"{C['name']}: {name}",
         "base": os.path.relpath(config, sdir), "threads": C["threads"],
         "throughput": C["throughput"], "reports": False, "set": {}}
    if points:
        S["axes"] = {n: sorted({pt[n] for pt in points}) for n in names}
        S["axes"]["seed"] = list(seeds)
        S["matrix"] = [{n: [pt[n]] for n in names} for pt in points]
        S["set"] = {p["key"]: f"{{{p['name']}}}" for p in C["params"]}
        S["figures"] = {"x": names[0], "group": names[1] if len(names) > 1 else None}
    else:
        S["axes"] = {"seed": list(seeds)}
        byname = {p["name"]: p["key"] for p in C["params"]}
        S["set"] = {byname.get(k, k): v for k, v in fixed.items()}
    if C["slurm"]:
        S["slurm"] = C["slurm"]
    if C["keep"]:
        S["keep"] = os.path.relpath(os.path.join(C["keep"], name), sdir)
    f = os.path.join(sdir, name + ".yaml")
    text = yaml.safe_dump(S, sort_keys=False, default_flow_style=None, width=100)
    old = open(f).read() if os.path.exists(f) else None
    if old != text:
        with open(f, "w") as fh:
            fh.write(text)
    return f


def gmix_exe():
    found = gmix_tools.gmix_exe(HERE, "calibrate")
    need(found, gmix_tools.missing_gmix("calibrate"))
    return found


def run_study(study_file, out, a, table_only):
    cmd = [gmix_exe(), "study", study_file, "--out", out]
    if table_only:
        cmd.append("--table-only")
    if a.cores:
        cmd += ["--cores", str(a.cores)]
    if a.slurm:
        cmd.append("--slurm")
    if a.profile:
        cmd += ["--profile", a.profile]
    print("gmix calibrate: " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd)
    if r.returncode != 0:
        raise CalibrationError(f"the study {study_file} stopped with exit code {r.returncode}; "
                               f"run the same command again to continue it")


def read_table(out, answer):
    path = os.path.join(out, "table.csv")
    need(os.path.isfile(path), f"{path}: missing (the study did not finish)")
    rows = list(csv.DictReader(open(path)))
    need(rows and answer in rows[0], f"{path}: no column '{answer}': the test's config has no "
         f"{answer} observer")
    return rows


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def measured_target(rows, answer):
    y = [fnum(r[answer]) for r in rows if math.isfinite(fnum(r[answer]))]
    need(len(y) >= 2, f"a measured target needs 2 or more finished seeds with a {answer} "
         f"(have {len(y)})")
    m = sum(y) / len(y)
    sd = math.sqrt(sum((v - m) ** 2 for v in y) / (len(y) - 1))
    return {"value": m, "sigma": sd / math.sqrt(len(y)), "sd_single": sd, "runs": y}


def calibrate(C, design_rows, targets):
    """Surfaces, solution, covariance and warnings from the design's runs and the targets."""
    import numpy as np
    names = [p["name"] for p in C["params"]]
    lo = np.array([p["lo"] for p in C["params"]])
    hi = np.array([p["hi"] for p in C["params"]])
    lg = np.array([p["log"] for p in C["params"]])
    surfaces = []
    for t in C["tests"]:
        rows = design_rows[t["name"]]
        x = np.array([[fnum(r[f"axis:{n}"]) for n in names] for r in rows])
        y = np.array([fnum(r[t["answer"]]) for r in rows])
        try:
            surfaces.append(cm.Surface(cm.to_unit(x, lo, hi, lg), y, C["surface"]))
        except ValueError as e:
            raise CalibrationError(f"test {t['name']}: {e}")
    yt = np.array([targets[t["name"]]["value"] for t in C["tests"]])
    st = np.array([targets[t["name"]]["sigma"] for t in C["tests"]])
    sols = cm.solve(surfaces, yt, st)
    u = sols[0][0]
    cov_u, sv = cm.covariance(surfaces, st, u)
    D = np.diag(cm.dx_du(u, lo, hi, lg))
    cov = D @ cov_u @ D
    x = cm.from_unit(u, lo, hi, lg)
    warn = cm.diagnose(len(C["tests"]), names, sols, cov_u, sv, surfaces=surfaces,
                       tests=[t["name"] for t in C["tests"]])
    return {"surfaces": surfaces, "x": x, "cov": cov, "u": u, "chi2": sols[0][1],
            "solutions": [(cm.from_unit(v, lo, hi, lg), c) for v, c in sols], "warnings": warn,
            "lo": lo, "hi": hi, "log": lg, "targets": yt, "sigmas": st}


def write_outputs(C, out, design_rows, targets, R, recovery):
    import numpy as np
    names = [p["name"] for p in C["params"]]
    # the runs
    with open(os.path.join(out, "calibration.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["test"] + names + ["seed", "answer", "value"])
        for t in C["tests"]:
            for r in design_rows[t["name"]]:
                w.writerow([t["name"]] + [r[f"axis:{n}"] for n in names] +
                           [r.get("axis:seed", ""), t["answer"], r[t["answer"]]])
    surf = {}
    for t, s in zip(C["tests"], R["surfaces"]):
        surf[t["name"]] = {"kind": s.kind, "units": "u = 2 (x - lo) / (hi - lo) - 1 per parameter "
                           "(x, lo, hi their logarithms for a parameter with scale: log)",
                           "log": [bool(p["log"]) for p in C["params"]],
                           "beta": s.beta.tolist(), "cov": s.cov.tolist(), "runs": s.n,
                           "dof": s.dof, "residual_sd": math.sqrt(s.s2), "R2": s.r2,
                           "replicate_sd": math.sqrt(s.pure_error[0])
                           if s.pure_error[1] else None, "replicate_dof": s.pure_error[1],
                           "lack_of_fit_F": cm.lack_of_fit(s)[0]}
    json.dump(surf, open(os.path.join(out, "surfaces.json"), "w"), indent=1)
    sd = np.sqrt(np.diag(R["cov"]))
    corr = R["cov"][0, 1] / (sd[0] * sd[1]) if len(sd) == 2 and np.all(np.isfinite(sd)) \
        else None
    res = {"calibration": C["name"], "parameters": {n: {"value": float(v), "sigma": float(e)}
                                                    for n, v, e in zip(names, R["x"], sd)},
           "covariance": R["cov"].tolist(), "correlation": corr, "chi2": R["chi2"],
           "targets": {t["name"]: {k: v for k, v in targets[t["name"]].items()}
                       for t in C["tests"]},
           "predicted": {t["name"]: {"value": float(s(R["u"])[0]),
                                     "sigma_surface": float(math.sqrt(s.var(R["u"])[0]))}
                         for t, s in zip(C["tests"], R["surfaces"])},
           "solutions": [{"x": v.tolist(), "chi2": c} for v, c in R["solutions"]],
           "warnings": R["warnings"], "recovery": recovery}
    json.dump(res, open(os.path.join(out, "result.json"), "w"), indent=1)
    stamp = datetime.date.today().isoformat()
    lines = [f"# gmix calibrate {os.path.basename(C['path'])} ({C['name']}), {stamp}:",
             "# " + ", ".join(f"{t['name']} {t['answer']} target {targets[t['name']]['value']:.4g}"
                              f" +- {targets[t['name']]['sigma']:.2g}" for t in C["tests"]),
             f"# design {len(C['units'])} points x {len(C['design_seeds'])} seed(s), "
             f"{C['surface']} surfaces; chi^2 {R['chi2']:.3g}"
             + (f"; correlation {corr:+.2f}" if corr is not None else "")]
    lines += [f"# WARNING: {w}" for w in R["warnings"]]
    for p, v, e in zip(C["params"], R["x"], sd):
        lines.append(f"{p['key']}: {v:.4g}   # +- {e:.2g} (1 sigma)")
    with open(os.path.join(out, "calibrated.yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return res


def figures(C, out, design_rows, R, truth):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    names = [p["name"] for p in C["params"]]
    if len(names) != 2:
        return []
    lo, hi = R["lo"], R["hi"]
    g = np.linspace(-1, 1, 81)
    U = np.array([[a, b] for b in g for a in g])
    X1, X2 = [cm.from_unit(g, lo[k], hi[k], R["log"][k]) for k in range(2)]
    drawn = []
    for t, s, yt, st in zip(C["tests"], R["surfaces"], R["targets"], R["sigmas"]):
        Z = s(U).reshape(len(g), len(g))
        fig, ax = plt.subplots(figsize=(6, 5))
        cs = ax.contourf(X1, X2, Z, 20, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=f"{t['answer']} (surface)")
        ax.contour(X1, X2, Z, [yt], colors="w", linewidths=2)
        ax.contour(X1, X2, Z, [yt - st, yt + st], colors="w", linestyles="--", linewidths=1)
        rows = design_rows[t["name"]]
        ax.plot([fnum(r[f"axis:{names[0]}"]) for r in rows],
                [fnum(r[f"axis:{names[1]}"]) for r in rows], "ko", ms=5, mfc="none",
                clip_on=False, label="design runs")
        x = R["x"]
        if np.all(np.isfinite(R["cov"])):
            for chi2, ls in ((cm.CHI2_68[2], "-"), (cm.CHI2_95[2], ":")):
                e = cm.ellipse(x, R["cov"], chi2)
                ax.plot(e[:, 0], e[:, 1], "r" + ls, lw=1.5)
        ax.plot(x[0], x[1], "r*", ms=14, label="calibrated (1 and 2 sigma)")
        if truth:
            ax.plot(truth[names[0]], truth[names[1]], "wx", ms=12, mew=3, label="truth")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        if R["log"][0]:
            ax.set_xscale("log")
        if R["log"][1]:
            ax.set_yscale("log")
        ax.set_xlabel(f"{names[0]} ({C['params'][0]['key']})")
        ax.set_ylabel(f"{names[1]} ({C['params'][1]['key']})")
        ax.set_title(f"{t['name']}: target {yt:.3g} +- {st:.2g} (white)")
        ax.legend(loc="best", fontsize=8)
        fp = os.path.join(out, f"surface_{t['name']}.png")
        fig.tight_layout()
        fig.savefig(fp, dpi=90)
        plt.close(fig)
        drawn.append(fp)
    return drawn


def recovery_check(C, design_rows, targets, R):
    """With truth: whether the calibration recovers the point the targets were measured at, and
    how often each seed's single measurement, used as the target, gives a region that holds it."""
    import numpy as np
    names = [p["name"] for p in C["params"]]
    truth = np.array([C["truth"][n] for n in names])
    out = {"truth": truth.tolist()}
    if np.all(np.isfinite(R["cov"])):
        d2 = cm.mahalanobis2(truth, R["x"], R["cov"])
        out["mean_target"] = {"d2": d2, "inside_1sigma": d2 <= cm.CHI2_68[len(names)],
                              "inside_2sigma": d2 <= cm.CHI2_95[len(names)]}
    runs = [targets[t["name"]].get("runs") for t in C["tests"]]
    if all(runs) and len({len(r) for r in runs}) == 1:
        per = []
        for k in range(len(runs[0])):
            tk = {t["name"]: {"value": runs[i][k], "sigma": targets[t["name"]]["sd_single"]}
                  for i, t in enumerate(C["tests"])}
            Rk = calibrate(C, design_rows, tk)
            if np.all(np.isfinite(Rk["cov"])):
                per.append(cm.mahalanobis2(truth, Rk["x"], Rk["cov"]))
        n = len(per)
        out["single_seed"] = {
            "runs": n, "d2": per,
            "inside_1sigma": sum(d <= cm.CHI2_68[len(names)] for d in per),
            "inside_2sigma": sum(d <= cm.CHI2_95[len(names)] for d in per),
            "expected_1sigma": 0.6827 * n, "expected_2sigma": 0.9545 * n}
    return out


def keep_results(C, out, files):
    """The outputs into KEEP/<calibration>/ (the runs are kept in KEEP/<study>/)."""
    if not C["keep"]:
        return
    d = os.path.join(C["keep"], C["name"])
    os.makedirs(d, exist_ok=True)
    for f in files:
        if os.path.isfile(f):
            shutil.copyfile(f, os.path.join(d, os.path.basename(f)))


def main(argv):
    ap = argparse.ArgumentParser(prog="gmix calibrate", description=__doc__.splitlines()[0])
    ap.add_argument("calibration")
    ap.add_argument("--cores", type=int, default=None)
    ap.add_argument("--slurm", action="store_true", help="every run a Slurm job")
    ap.add_argument("--profile", default=None, help="a Snakemake profile folder")
    ap.add_argument("--out", default=None, help="folder (default out/<calibration>)")
    ap.add_argument("--table-only", action="store_true",
                    help="print what every set of runs costs and stop")
    ap.add_argument("--fit-only", action="store_true",
                    help="fit the finished (or kept) runs again without running anything")
    a = ap.parse_args(argv)
    need(a.cores is None or a.cores >= 1, f"--cores {a.cores}: give a whole number >= 1")
    C = load(a.calibration)
    out = os.path.abspath(a.out or os.path.join("out", C["name"]))
    os.makedirs(out, exist_ok=True)
    points = design_points(C)
    studies = []   # (study file, folder, test, role)
    for t in C["tests"]:
        # the design runs are named by the test's scene, so that calibrations that keep their
        # runs in one folder share them; the target runs by the calibration and the test
        stem = os.path.splitext(os.path.basename(t["config"]))[0]
        name = re.sub(r"[^A-Za-z0-9_-]", "_", f"design_{stem}")
        f = write_study(C, out, name, t["config"], points, C["design_seeds"], {})
        studies.append((f, os.path.join(out, name), t, "design"))
        tg = C["targets"][t["name"]]
        if "measure" in tg:
            m = tg["measure"]
            name = f"target_{C['name']}_{t['name']}"
            f = write_study(C, out, name, m["config"], [], m["seeds"], m["set"])
            studies.append((f, os.path.join(out, name), t, "target"))
    print(f"calibration '{C['name']}': {len(C['params'])} parameters "
          f"({', '.join(p['name'] for p in C['params'])}), {len(C['tests'])} tests, "
          f"{len(points)} design points x {len(C['design_seeds'])} seed(s), out {out}", flush=True)
    if not a.fit_only:
        for f, d, _, _ in studies:
            run_study(f, d, a, True)
        cost = sum(c.get("predicted_s", 0) for f, d, _, _ in studies
                   for c in json.load(open(os.path.join(d, "study.json")))["cases"]
                   if not c.get("kept"))
        print(f"calibration '{C['name']}': what is left to run costs {cost / 3600:.2f} h of one "
              f"case's cores ({C['threads']} thread(s) each)", flush=True)
        if a.table_only:
            return 0
        for f, d, _, _ in studies:
            run_study(f, d, a, False)
    design_rows, targets = {}, {}
    for f, d, t, role in studies:
        rows = read_table(d, t["answer"])
        if role == "design":
            design_rows[t["name"]] = rows
        else:
            targets[t["name"]] = measured_target(rows, t["answer"])
    for t in C["tests"]:
        targets.setdefault(t["name"], C["targets"][t["name"]])
    R = calibrate(C, design_rows, targets)
    recovery = recovery_check(C, design_rows, targets, R) if C["truth"] else None
    res = write_outputs(C, out, design_rows, targets, R, recovery)
    drawn = figures(C, out, design_rows, R, C["truth"])
    keep_results(C, out, [os.path.join(out, n) for n in
                          ("calibration.csv", "surfaces.json", "result.json", "calibrated.yaml")]
                 + drawn)
    report(C, res, out)
    return 0


def report(C, res, out):
    print(f"calibration '{C['name']}':")
    for n, v in res["parameters"].items():
        print(f"  {n} = {v['value']:.4g} +- {v['sigma']:.2g}")
    if res["correlation"] is not None:
        print(f"  correlation {res['correlation']:+.2f}, chi^2 {res['chi2']:.3g}")
    for tn, tv in res["targets"].items():
        pv = res["predicted"][tn]
        print(f"  {tn}: target {tv['value']:.4g} +- {tv['sigma']:.2g}, surface at the solution "
              f"{pv['value']:.4g} +- {pv['sigma_surface']:.2g}")
    rc = res.get("recovery")
    if rc:
        if "mean_target" in rc:
            m = rc["mean_target"]
            print(f"  recovery: truth at Mahalanobis d^2 = {m['d2']:.3g} from the calibrated "
                  f"point ({'inside' if m['inside_1sigma'] else 'outside'} 1 sigma, "
                  f"{'inside' if m['inside_2sigma'] else 'outside'} 2 sigma)")
        if "single_seed" in rc:
            s = rc["single_seed"]
            print(f"  single seeds as targets: truth inside 1 sigma {s['inside_1sigma']} of "
                  f"{s['runs']} (expected {s['expected_1sigma']:.1f}), inside 2 sigma "
                  f"{s['inside_2sigma']} (expected {s['expected_2sigma']:.1f})")
    for w in res["warnings"]:
        print(f"gmix calibrate: warning: {w}")
    print(f"  {out}/calibrated.yaml, result.json, surfaces.json, calibration.csv, "
          f"surface_<test>.png")


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except CalibrationError as e:
        print(f"gmix calibrate: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("gmix calibrate: interrupted; run the same command again to continue",
              file=sys.stderr)
        sys.exit(130)
