#!/usr/bin/env python3
"""gmix study: a matrix of cases (fills x speeds x seeds, any config key an axis) run through
Snakemake, locally or on a Slurm cluster, ending in one results table and figures.

usage: gmix study STUDY.yaml [--cores N] [--slurm | --profile DIR] [--dry-run] [--table-only]
                  [--interim] [--out DIR] [-- SNAKEMAKE ARGS...]

The study file (see docs/study.md) names a base scene, the axes and the overrides of each case.
This tool writes one runnable config per case (OUT/cases/<id>/config.yaml, via gmix check, so
every case is validated before anything runs), prints the case table with the cost of each
case, writes OUT/study.json and runs the project's Snakefile on it. Internal subcommands used
by the Snakefile: run-case, summarize, table, figures.
"""
import argparse
import ast
import csv
import itertools
import json
import math
import operator
import os
import re
import shutil
import shlex
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "../common"))
import gmix_tools  # noqa: E402


class StudyError(Exception):
    pass


class StudyMathError(StudyError):
    """An arithmetic override that parses but cannot be evaluated (e.g. a division by zero)."""


def die(msg, code=2):
    print(f"gmix study: error: {msg}", file=sys.stderr)
    sys.exit(code)


# ---- study file ---------------------------------------------------------------------------

_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Pow: operator.pow, ast.USub: operator.neg,
        ast.UAdd: operator.pos}
_FUNCS = {"sqrt": math.sqrt, "pi": math.pi, "round": round, "int": int, "float": float,
          "min": min, "max": max}


MAX_EXPONENT = 64        # |b| of a ** b in a study's arithmetic
MAX_MAGNITUDE = 1e300    # |result| of any step (a larger integer is refused, not computed)


def _bounded(op, a, b, expr, where):
    """One binary step of the arithmetic, refusing what would take forever or mean nothing."""
    if op is ast.Pow:
        if isinstance(b, (int, float)) and abs(b) > MAX_EXPONENT:
            raise StudyMathError(f"{where}: '{expr}' cannot be evaluated (exponent {b:g} is "
                                 f"larger than {MAX_EXPONENT})")
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and a != 0 and \
                abs(b) * math.log10(abs(a)) > 300:
            raise StudyMathError(f"{where}: '{expr}' cannot be evaluated (the result is larger "
                                 f"than 1e300)")
    r = _OPS[op](a, b)
    if isinstance(r, (int, float)) and not isinstance(r, bool) and abs(r) > MAX_MAGNITUDE:
        raise StudyMathError(f"{where}: '{expr}' cannot be evaluated (an intermediate result is "
                             f"larger than 1e300)")
    return r


def arith(expr, names, where):
    """Evaluate +-*/** arithmetic over numbers, the axis values and a few functions, with
    bounded exponents and intermediate results (no expression can hang the study)."""
    def ev(n):
        if isinstance(n, ast.Expression):
            return ev(n.body)
        if isinstance(n, ast.Constant) and isinstance(n.value, (int, float)):
            return n.value
        if isinstance(n, ast.BinOp) and type(n.op) in _OPS:
            return _bounded(type(n.op), ev(n.left), ev(n.right), expr, where)
        if isinstance(n, ast.UnaryOp) and type(n.op) in _OPS:
            return _OPS[type(n.op)](ev(n.operand))
        if isinstance(n, ast.Name):
            if n.id in names:
                return names[n.id]
            if n.id in _FUNCS and not callable(_FUNCS[n.id]):
                return _FUNCS[n.id]
            raise StudyError(f"{where}: unknown name '{n.id}' in '{expr}' (axes: "
                             f"{', '.join(names) or 'none'})")
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in _FUNCS \
                and callable(_FUNCS[n.func.id]) and not n.keywords:
            return _FUNCS[n.func.id](*[ev(a) for a in n.args])
        raise StudyError(f"{where}: '{expr}' is not arithmetic over numbers and axis names")
    try:
        tree = ast.parse(expr, mode="eval")
    except SyntaxError:
        raise StudyError(f"{where}: '{expr}' is not a valid expression")
    except (RecursionError, MemoryError):
        raise StudyError(f"{where}: '{expr[:40]}...' is nested too deeply")
    try:
        return ev(tree)
    except (ZeroDivisionError, OverflowError, ValueError, TypeError) as e:
        raise StudyMathError(f"{where}: '{expr}' cannot be evaluated ({e})")
    except RecursionError:
        raise StudyError(f"{where}: '{expr[:40]}...' is nested too deeply")


def as_number(v):
    """YAML 1.1 reads 1e-3 as a string; accept it as a number."""
    if isinstance(v, bool):
        return v
    if isinstance(v, str):
        try:
            return int(v)
        except ValueError:
            try:
                return float(v)
            except ValueError:
                return v
    return v


def fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        r = repr(v)
        return r if ("e" in r or "." in r or "inf" in r or "nan" in r) else r + ".0"
    return str(v)


def substitute(value, names, where):
    """A string with {axis} placeholders: '{rpm}' alone gives the axis value; otherwise the
    placeholders are replaced and, if the result is arithmetic ('{fill} * 2.1e-3 * 368'), it is
    evaluated to a number, else the text is kept ('scale{scale}/f40_n40.yaml'). '{{' and '}}'
    are literal braces, for YAML flow maps in a value ('[{{species: [a, b], mu_s: {mu}}}]')."""
    if not isinstance(value, str) or "{" not in value:
        return as_number(value)
    # scan left to right: '{{' and '}}' are literal braces (YAML flow maps), '{name}' an axis
    parts, i = [], 0  # (is_axis, text)
    while i < len(value):
        if value.startswith("{{", i) or value.startswith("}}", i):
            parts.append((False, value[i]))
            i += 2
        elif value[i] == "{":
            j = value.find("}", i)
            if j < 0:
                raise StudyError(f"{where}: unclosed '{{' in {value!r} (write '{{{{' for a "
                                 f"literal brace)")
            k = value[i + 1:j]
            if k not in names:
                raise StudyError(f"{where}: '{{{k}}}' is not an axis (axes: {', '.join(names)}; "
                                 f"write '{{{{' and '}}}}' for literal braces)")
            parts.append((True, k))
            i = j + 1
        else:
            parts.append((False, value[i]))
            i += 1
    axes_used = [t for is_axis, t in parts if is_axis]
    if len(axes_used) == 1 and not "".join(t for is_axis, t in parts if not is_axis).strip():
        return names[axes_used[0]]
    text = "".join(fmt_value(names[t]) if is_axis else t for is_axis, t in parts)
    if "{" in text or "}" in text:
        return text
    try:
        return arith(text, {}, where)
    except StudyMathError:
        raise
    except StudyError:
        return text


def short_name(axis):
    return axis.split(".")[-1]


def case_id(axes_values, shorts):
    parts = []
    for k, v in axes_values.items():
        s = fmt_value(v)
        s = s[:-2] if s.endswith(".0") else s
        parts.append(f"{shorts[k]}{s}")
    cid = "_".join(parts)
    return re.sub(r"[^A-Za-z0-9_.+-]", "-", cid)


def load_study(path):
    import yaml
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise StudyError(f"cannot read the study file '{path}': {e.strerror}")
    try:
        S = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise StudyError(f"{path}: not valid YAML: {e}")
    if not isinstance(S, dict):
        raise StudyError(f"{path}: expected a mapping with study:, base:, axes:")
    known = {"study", "description", "base", "out", "axes", "matrix", "set", "threads", "tasks",
             "throughput", "slurm", "figures", "reports", "protocol", "keep"}
    for k in S:
        if k not in known:
            raise StudyError(f"{path}: unknown key '{k}' (known: {', '.join(sorted(known))})")
    name = S.get("study")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_-]+", name):
        raise StudyError(f"{path}: 'study' must be a name of letters, digits, _ and - "
                         f"(got {name!r})")
    if not isinstance(S.get("base"), str):
        raise StudyError(f"{path}: 'base' must name the scene config (relative to the study "
                         f"file; may use {{axis}} placeholders)")
    axes = S.get("axes")
    if not isinstance(axes, dict) or not axes:
        raise StudyError(f"{path}: 'axes' must map each axis name to a list of values, e.g. "
                         f"axes: {{rpm: [10, 40], seed: [1, 2]}}")
    for k, v in axes.items():
        if not isinstance(v, list) or not v:
            raise StudyError(f"{path}: axes.{k} must be a non-empty list of values")
        axes[k] = [as_number(x) for x in v]
        check_distinct(axes[k], f"{path}: axes.{k}")
    matrix = S.get("matrix")
    if matrix is None:
        matrix = [{}]
    if not isinstance(matrix, list) or not all(isinstance(m, dict) for m in matrix):
        raise StudyError(f"{path}: 'matrix' must be a list of mappings axis -> values")
    for i, m in enumerate(matrix):
        for k, v in m.items():
            if k not in axes:
                raise StudyError(f"{path}: matrix[{i}].{k} is not an axis (axes: "
                                 f"{', '.join(axes)})")
            if not isinstance(v, list) or not v:
                raise StudyError(f"{path}: matrix[{i}].{k} must be a non-empty list")
            m[k] = [as_number(x) for x in v]
            check_distinct(m[k], f"{path}: matrix[{i}].{k}")
    sets = S.get("set") or {}
    if not isinstance(sets, dict):
        raise StudyError(f"{path}: 'set' must map config keys (a.b.0.c) to values")
    threads = S.get("threads", 1)
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
        raise StudyError(f"{path}: 'threads' must be a whole number >= 1 (threads per case)")
    tasks = S.get("tasks", 1)
    if not isinstance(tasks, int) or isinstance(tasks, bool) or tasks < 1:
        raise StudyError(f"{path}: 'tasks' must be a whole number >= 1 (MPI processes per case; "
                         f"more than 1 needs a gmix built with -DGMIX_MPI=ON)")
    tp = S.get("throughput") or {}
    if not isinstance(tp, dict):
        raise StudyError(f"{path}: 'throughput' must be a mapping (particle_steps_per_second, "
                         f"source)")
    pss = as_number(tp.get("particle_steps_per_second", 3.0e6))
    if not isinstance(pss, (int, float)) or pss <= 0:
        raise StudyError(f"{path}: throughput.particle_steps_per_second must be > 0")
    keep = S.get("keep")
    if keep is not None and (not isinstance(keep, str) or not keep.strip()):
        raise StudyError(f"{path}: 'keep' must name a folder (relative to the study file) that "
                         f"receives each finished case's small results")
    if keep is not None and not os.path.isabs(keep):
        keep = os.path.join(os.path.dirname(os.path.abspath(path)), keep)
    slurm = S.get("slurm") or {}
    if not isinstance(slurm, dict):
        raise StudyError(f"{path}: 'slurm' must be a mapping")
    for k in slurm:
        if k not in {"partition", "account", "time_factor", "min_minutes", "max_minutes",
                     "mem_factor", "min_mem_mb", "extra"}:
            raise StudyError(f"{path}: unknown key slurm.{k}")
    return {
        "study": name, "description": S.get("description", ""), "base": S["base"],
        "out": S.get("out"), "axes": axes, "matrix": matrix, "set": sets, "threads": threads,
        "tasks": tasks,
        "throughput": {"particle_steps_per_second": float(pss),
                       "source": str(tp.get("source", "gmix's default planning value"))},
        "slurm": slurm, "figures": check_figures(S.get("figures"), axes, path),
        "reports": bool(S.get("reports", True)),
        "protocol": check_protocol(S.get("protocol") or {}, axes, path),
        "keep": os.path.normpath(keep) if keep else None,
    }


def check_distinct(values, where):
    """An axis value given twice would make two cases of one name, one overwriting the other."""
    seen = set()
    for v in values:
        key = fmt_value(v)
        if key in seen:
            raise StudyError(f"{where} lists {key} twice: every value of an axis must be "
                             f"different (remove the repeat)")
        seen.add(key)


FIGURE_KEYS = ("x", "group", "froude", "where", "name", "errors")
# error bars: 'seeds' the s.e. over a group's own seeds, else its mean fit sigma; 'pooled' the
# s.e. from the relative seed spread pooled over all replicated groups, for every group
ERROR_BARS = ("seeds", "pooled")


def check_figures(F, axes, path):
    """The figure sets of a study: one mapping or a list of them (x, group, froude, where,
    name), each checked against the axes now, not when the last case has finished."""
    plain = [k for k in axes if not is_seed_axis(k)]
    if (F is None and not plain) or F == []:
        return []  # e.g. replicates of one case: the table and groups.csv give mean and spread
    if F is None:
        F = [{}]
    if isinstance(F, dict):
        F = [F]
    if not isinstance(F, list) or not F or not all(isinstance(f, dict) for f in F):
        raise StudyError(f"{path}: 'figures' must be a mapping (x:, group:, froude:, where:) or "
                         f"a list of them, one per set of figures")
    out, names = [], set()
    for i, f in enumerate(F):
        at = "figures" if len(F) == 1 else f"figures[{i}]"
        for k in f:
            if k not in FIGURE_KEYS:
                raise StudyError(f"{path}: unknown key {at}.{k} ({', '.join(FIGURE_KEYS)})")
        x = f.get("x", plain[0] if plain else None)
        if x not in plain:
            raise StudyError(f"{path}: {at}.x = {x!r} is not an axis of the study (axes other "
                             f"than the seed: {', '.join(plain) or 'none'})")
        grp = f.get("group", next((k for k in plain if k != x), None))
        if grp is not None and (grp not in plain or grp == x):
            raise StudyError(f"{path}: {at}.group = {grp!r} must be another axis than x "
                             f"({', '.join(k for k in plain if k != x) or 'none'})")
        where = f.get("where") or {}
        if not isinstance(where, dict):
            raise StudyError(f"{path}: {at}.where must map axes to one value each")
        for k in where:
            if k not in plain:
                raise StudyError(f"{path}: {at}.where.{k} is not an axis (axes other than the "
                                 f"seed: {', '.join(plain)})")
        fr = f.get("froude")
        if fr is not None and not isinstance(fr, dict):
            raise StudyError(f"{path}: {at}.froude must be a mapping (radius: m, g: m/s^2)")
        name = f.get("name", "" if i == 0 else f"vs_{x}")
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_-]*", name):
            raise StudyError(f"{path}: {at}.name must be letters, digits, _ and - (it names "
                             f"the PNG files)")
        if name in names:
            raise StudyError(f"{path}: {at}.name {name!r} is used twice: give each set of "
                             f"figures its own name")
        names.add(name)
        err = f.get("errors", "seeds")
        if err not in ERROR_BARS:
            raise StudyError(f"{path}: {at}.errors = {err!r}: use seeds (each group's own seed "
                             f"s.e., else its fit sigma) or pooled (the seed spread pooled over "
                             f"the replicated groups)")
        out.append({"x": x, "group": grp, "froude": fr, "where": where, "name": name,
                    "errors": err})
    return out


def check_protocol(P, axes, path):
    if not isinstance(P, dict):
        raise StudyError(f"{path}: 'protocol' must be a mapping (windows:, where:)")
    for k in P:
        if k not in ("windows", "where"):
            raise StudyError(f"{path}: unknown key protocol.{k} (windows, where)")
    if not P:
        return {}
    w = P.get("windows")
    if not isinstance(w, list) or not w or not all(
            isinstance(as_number(x), (int, float)) and as_number(x) > 0 for x in w):
        raise StudyError(f"{path}: protocol.windows must list production windows in s, e.g. "
                         f"[10, 20, 40]")
    where = P.get("where") or {}
    for k in where:
        if k not in axes:
            raise StudyError(f"{path}: protocol.where.{k} is not an axis ({', '.join(axes)})")
    return {"windows": [float(as_number(x)) for x in w],
            "where": {k: as_number(v) for k, v in where.items()}}


def expand_cases(S, where):
    axes = S["axes"]
    shorts = {}
    for k in axes:
        s = short_name(k)
        if s in shorts.values():
            s = re.sub(r"\W", "_", k)
        shorts[k] = s
    cases, seen = [], set()
    for m in S["matrix"]:
        lists = [m.get(k, axes[k]) for k in axes]
        for combo in itertools.product(*lists):
            vals = dict(zip(axes, combo))
            cid = case_id(vals, shorts)
            if cid in seen:
                continue
            seen.add(cid)
            sets = []
            for k, v in vals.items():
                if "." in k or k == "seed":
                    sets.append((k, v))
            for k, v in S["set"].items():
                sets.append((str(k), substitute(v, vals, f"{where}: set.{k}")))
            base = substitute(S["base"], vals, f"{where}: base")
            cases.append({"id": cid, "axes": vals, "base": str(base), "set": sets})
    return cases


# ---- the study command ----------------------------------------------------------------------

def gmix_exe():
    found = gmix_tools.gmix_exe(HERE, "study")
    if not found:
        raise StudyError(gmix_tools.missing_gmix("study"))
    return found


def check_case(gmix, study_dir, out, c, S):
    base = c["base"] if os.path.isabs(c["base"]) else os.path.join(study_dir, c["base"])
    if not os.path.exists(base):
        raise StudyError(f"case {c['id']}: base config '{base}' does not exist (base: "
                         f"{S['base']!r} in the study file)")
    cfg = os.path.join(out, "cases", c["id"], "config.yaml")
    found = os.path.join(out, "cases", c["id"], "check.json")   # what gmix check found
    cmd = [gmix, "check", base, "--write-config", cfg, "--json", found]
    for k, v in c["set"] + [("name", f"{S['study']}_{c['id']}")]:
        cmd += ["--set", f"{k}={fmt_value(v)}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise StudyError(f"case {c['id']}: {last.replace('gmix: error: ', '')}")
    try:
        J = json.load(open(found))
    except (OSError, ValueError) as e:
        raise StudyError(f"case {c['id']}: gmix check wrote no readable {found} ({e}): is "
                         f"{gmix} older than this study tool?")
    c["config"] = os.path.relpath(cfg, out)
    c["particles"] = int(J["particles"])
    c["steps"] = int(J["steps"])
    c["dt"] = float(J["dt"])
    c["memory_mb"] = float(J["memory_mb"])
    c["particle_steps"] = c["particles"] * c["steps"]
    return c


MAX_CASES = 1000      # gmix study refuses more cases unless --max-cases says otherwise
TABLE_SAMPLE = 64     # --table-only checks at most this many cases (evenly spread)


def sample_cases(cases):
    """The cases --table-only checks: all of a small study, else TABLE_SAMPLE evenly spread
    ones (the first and the last among them)."""
    if len(cases) <= TABLE_SAMPLE:
        return cases
    step = (len(cases) - 1) / (TABLE_SAMPLE - 1)
    return [cases[round(k * step)] for k in range(TABLE_SAMPLE)]


def estimate_unchecked(cases, sample):
    """Cases --table-only did not check take the numbers of the last checked case before them
    (marked estimated); nothing is written for them."""
    checked = {id(c) for c in sample}
    last = sample[0]
    for c in cases:
        if id(c) in checked:
            last = c
            continue
        for k in ("particles", "steps", "dt", "memory_mb", "particle_steps"):
            c[k] = last[k]
        c["config"] = os.path.join("cases", c["id"], "config.yaml")
        c["estimated"] = True


def human_time(s):
    if s < 90:
        return f"{s:.0f} s"
    if s < 5400:
        return f"{s / 60:.0f} min"
    if s < 2 * 86400:
        return f"{s / 3600:.1f} h"
    return f"{s / 86400:.1f} d"


def cmd_study(argv):
    ap = argparse.ArgumentParser(prog="gmix study", add_help=True)
    ap.add_argument("study")
    ap.add_argument("--cores", type=int, default=None)
    ap.add_argument("--slurm", action="store_true",
                    help="run every case as a Slurm job (the project's profile)")
    ap.add_argument("--profile", default=None, help="a Snakemake profile folder")
    ap.add_argument("--dry-run", "-n", action="store_true")
    ap.add_argument("--table-only", action="store_true",
                    help="print the case table and stop")
    ap.add_argument("--interim", action="store_true",
                    help="build the tables and figures of the cases finished so far (in the "
                         "study folder or kept) into OUT/interim, run nothing, and stop")
    ap.add_argument("--out", default=None)
    ap.add_argument("--max-cases", type=int, default=MAX_CASES,
                    help=f"refuse a study of more cases than this (default {MAX_CASES})")
    ap.add_argument("--keep", default=None,
                    help="a folder that receives each finished case's small results (config, "
                         "summary, attempts) and supplies them to later calls; overrides keep:")
    rest = []
    if "--" in argv:
        i = argv.index("--")
        argv, rest = argv[:i], argv[i + 1:]
    a = ap.parse_args(argv)
    if a.cores is not None and a.cores < 1:
        raise StudyError(f"--cores {a.cores}: give a whole number >= 1")
    if a.slurm and a.profile:
        raise StudyError("give --slurm (the project's Slurm profile) or --profile DIR, not both")
    if a.max_cases < 1:
        raise StudyError(f"--max-cases {a.max_cases}: give a whole number >= 1")
    S = load_study(a.study)
    study_dir = os.path.dirname(os.path.abspath(a.study))
    out = os.path.abspath(a.out or S["out"] or os.path.join("out", S["study"]))
    gmix = gmix_exe()
    n_max = sum(math.prod(len(m.get(k, S["axes"][k])) for k in S["axes"]) for m in S["matrix"])
    if n_max > a.max_cases:
        raise StudyError(f"{a.study}: the axes give {n_max} cases, more than --max-cases "
                         f"{a.max_cases}: shorten the axes (or a matrix:), or raise --max-cases")
    cases = expand_cases(S, a.study)
    print(f"study '{S['study']}': {len(cases)} cases; checking them with gmix check ...",
          flush=True)
    keep = os.path.abspath(a.keep) if a.keep else S["keep"]
    if keep and os.path.exists(keep) and not os.path.isdir(keep):
        raise StudyError(f"keep folder '{keep}' is a file: name a folder")
    os.makedirs(out, exist_ok=True)
    sample = sample_cases(cases) if a.table_only else cases
    for c in sample:
        check_case(gmix, study_dir, out, c, S)
    if len(sample) < len(cases):
        estimate_unchecked(cases, sample)
    plan_resources(cases, S)
    proto_ids = [c["id"] for c in cases if S["protocol"] and all(
        c["axes"].get(k) == v for k, v in S["protocol"]["where"].items())]
    stale = {}
    for c in cases:
        c["kept"], why = kept_case(keep, out, c, c["id"] in proto_ids)
        if why:
            stale[c["id"]] = why
    state = {
        "study": S["study"], "description": S["description"], "study_file": os.path.abspath(a.study),
        "gmix": gmix, "python": sys.executable or "python3",
        "tool": os.path.abspath(__file__), "threads": S["threads"], "tasks": S["tasks"],
        "retries": max(c["allocations"] for c in cases) + 2,
        "slurm_extra": slurm_extra(S["slurm"]), "axes": list(S["axes"]),
        "figures": S["figures"], "reports": S["reports"], "throughput": S["throughput"],
        "cases": cases, "protocol": S["protocol"],
        "protocol_cases": proto_ids, "keep": keep,
    }
    if len(sample) == len(cases):  # a sampled --table-only writes nothing the workflow reads
        write_state(out, state, S["figures"])
    sj = os.path.join(out, "study.json")
    print_cases(S, cases, sample, out, keep, stale)
    if a.table_only:
        return 0
    if a.interim:
        return interim(cases, keep, out, sj)
    os.execv(*snakemake_cmd(a, out, sj, rest))


def plan_resources(cases, S):
    """Each case's predicted wall time and its Slurm time, allocations and memory."""
    pss = S["throughput"]["particle_steps_per_second"]
    sl = S["slurm"]
    tf = float(as_number(sl.get("time_factor", 1.5)))
    tmin = int(as_number(sl.get("min_minutes", 5)))
    tmax = int(as_number(sl.get("max_minutes", 1440)))
    mf = float(as_number(sl.get("mem_factor", 4)))
    mmin = int(as_number(sl.get("min_mem_mb", 1000)))
    for c in cases:
        c["predicted_s"] = c["particle_steps"] / pss
        need = math.ceil(c["predicted_s"] * tf / 60)
        c["runtime_min"] = max(tmin, min(tmax, need))
        c["allocations"] = max(1, math.ceil(need / c["runtime_min"]))
        c["mem_mb"] = max(mmin, int(math.ceil(c["memory_mb"] * mf)))


def slurm_extra(sl):
    extra = []
    if sl.get("partition"):
        extra.append(f"--partition={sl['partition']}")
    if sl.get("account"):
        extra.append(f"--account={sl['account']}")
    if sl.get("extra"):
        extra.append(str(sl["extra"]))
    return " ".join(extra)


def write_state(out, state, figures):
    """study.json for the rules; figures.json, the figure sets alone, so that a changed set
    redraws the figures (and nothing else); each written only when its text changes."""
    for name, obj in (("study.json", state), ("figures.json", figures)):
        text = json.dumps(obj, indent=1, sort_keys=True) + "\n"
        fp = os.path.join(out, name)
        old = open(fp).read() if os.path.exists(fp) else None
        if old != text:
            with open(fp + ".tmp", "w") as f:
                f.write(text)
            os.replace(fp + ".tmp", fp)


def print_cases(S, cases, sample, out, keep, stale):
    """The case table: axes, particles, steps, predicted time; what is finished, kept, to run."""
    pss = S["throughput"]["particle_steps_per_second"]
    names = list(S["axes"])
    print(f"study '{S['study']}': {len(cases)} cases, {S['threads']} thread(s) per case, "
          f"out {out}")
    if len(sample) < len(cases):
        print(f"  --table-only: {len(sample)} of the {len(cases)} cases checked; the others "
              f"(marked ~) take the particles and steps of the nearest checked case before them")
    print(f"  predicted wall time from {pss:.3g} particle-steps/s per case "
          f"({S['throughput']['source']})")
    head = "  " + " ".join(f"{short_name(n):>8}" for n in names) + \
        f" {'particles':>10} {'steps':>10} {'part-steps':>11} {'predicted':>10}  case"
    print(head)
    tot_ps, tot_s = 0, 0.0
    for c in cases:
        vals = " ".join(f"{fmt_value(c['axes'][n]):>8}" for n in names)
        mark = "~" if c.get("estimated") else " "
        print(f"  {vals} {c['particles']:>10} {c['steps']:>10} {c['particle_steps']:>11.3g} "
              f"{human_time(c['predicted_s']):>10} {mark}{c['id']}")
        tot_ps += c["particle_steps"]
        tot_s += c["predicted_s"]
    print(f"  total {tot_ps:.3g} particle-steps, {human_time(tot_s)} of one case's cores "
          f"({human_time(tot_s * S['threads'])} core time)")
    done = sum(os.path.exists(os.path.join(out, "cases", c["id"], "results.h5")) for c in cases)
    part = sum(os.path.exists(os.path.join(out, "cases", c["id"], "checkpoint.h5")) and not
               os.path.exists(os.path.join(out, "cases", c["id"], "results.h5")) and
               not c["kept"] for c in cases)
    kept = sum(bool(c["kept"]) for c in cases)
    print(f"  finished {done}" + (f" (and {kept} kept in {keep})" if kept else "") +
          f", with a checkpoint {part}, to run {len(cases) - done - part - kept}")
    for cid, why in stale.items():
        print(f"  {cid}: kept in {keep} for another config ({why}): it runs again")


def snakemake_cmd(a, out, sj, rest):
    """The Snakemake command line (program, argv) that runs the study folder."""
    snake = shutil.which("snakemake")
    if not snake:
        raise StudyError("snakemake is not installed (Debian: apt-get install snakemake)")
    cmd = [snake, "--snakefile", os.path.join(HERE, "Snakefile"), "--directory", out,
           "--configfile", sj, "--rerun-incomplete", "--rerun-triggers", "mtime", "input",
           "--keep-going"]
    if a.slurm:
        cmd += ["--profile", os.path.join(HERE, "slurm")]
    elif a.profile:
        cmd += ["--profile", os.path.abspath(a.profile)]
    if a.cores is not None:
        cmd += ["--cores", str(a.cores)]
    elif not (a.slurm or a.profile):
        cmd += ["--cores", "1"]
    if a.dry_run:
        cmd += ["--dry-run"]
    cmd += rest
    print("  " + " ".join(cmd), flush=True)
    return snake, cmd


def interim(cases, keep, out, sj):
    """The table, groups, seed spread and figures of the cases finished so far, in OUT/interim,
    while the rest are still to run; nothing runs."""
    done = []
    for c in cases:
        here = os.path.join(out, "cases", c["id"], "summary.json")
        if c["kept"]:
            done.append(os.path.join(c["kept"], "summary.json"))
        elif os.path.isfile(here) and os.path.exists(os.path.join(out, "cases", c["id"],
                                                                  "results.h5")):
            done.append(here)
    if not done:
        raise StudyError(f"--interim: no case of the study has finished yet (in {out} or its "
                         f"keep folder); start it without --interim")
    d = os.path.join(out, "interim")
    os.makedirs(d, exist_ok=True)
    cmd_table(["--study", sj, "--out", d] + done)
    cmd_figures(["--study", sj, "--table", d, "--out", os.path.join(d, "figures")])
    print(f"  interim: {len(done)} of {len(cases)} cases in {d} (table.csv, groups.csv, "
          f"seed_spread.csv, figures/)")
    return 0


# ---- kept results: what survives the study folder -------------------------------------------
# With keep: (or --keep), every finished case's config.yaml, summary.json, segments.json (and the
# short-run protocol's short.json) are copied to KEEP/cases/<id>/. A later call whose study folder
# lacks the case's results takes its answers from there instead of running it again, as long as
# the kept config equals the one this call generates (a changed config runs the case anew).

KEPT_FILES = ["config.yaml", "summary.json", "segments.json"]


def kept_case(keep, out, c, protocol):
    """(the keep folder of the case, None) when its answers are taken from there; else (None,
    why it is not) where something is kept for it, (None, None) where nothing is."""
    if not keep or os.path.exists(os.path.join(out, "cases", c["id"], "results.h5")):
        return None, None
    d = os.path.join(keep, "cases", c["id"])
    if not os.path.isfile(os.path.join(d, "config.yaml")):
        return None, None
    with open(os.path.join(d, "config.yaml")) as f1, open(os.path.join(out, c["config"])) as f2:
        a, b = f1.read().splitlines(), f2.read().splitlines()
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return None, f"line {i + 1} differs: {x.strip()[:60]!r} kept, {y.strip()[:60]!r} now"
    if len(a) != len(b):
        return None, f"{len(a)} lines kept, {len(b)} now"
    need = KEPT_FILES + (["short.json"] if protocol else [])
    if not all(os.path.isfile(os.path.join(d, f)) for f in need):
        return None, "the kept files are incomplete"
    return d, None


def keep_files(st, case_dir, names):
    keep = st.get("keep")
    if not keep:
        return
    d = os.path.join(keep, "cases", os.path.basename(os.path.normpath(case_dir)))
    os.makedirs(d, exist_ok=True)
    for n in names:
        src = os.path.join(case_dir, n)
        if os.path.isfile(src):
            shutil.copyfile(src, os.path.join(d, n + ".tmp"))
            os.replace(os.path.join(d, n + ".tmp"), os.path.join(d, n))


# ---- run one case (Snakemake's run rule) ------------------------------------------------------

def steps_run(d):
    """The steps this segment ran, from the run's own files: results.h5 (/run steps, the
    segment's own count) after a finished run, else None."""
    import h5py
    res = os.path.join(d, "results.h5")
    try:
        with h5py.File(res, "r") as f:
            return int(f["run"].attrs["steps"])
    except (OSError, KeyError):
        return None


def cmd_run_case(argv):
    ap = argparse.ArgumentParser(prog="gmix_study.py run-case")
    ap.add_argument("--gmix", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--tasks", type=int, default=1)
    a = ap.parse_args(argv)
    d = a.case
    # a case over several MPI processes: mpirun (in a Slurm job it takes the job's tasks), or
    # the launcher named by GMIX_MPIEXEC (e.g. "srun", "mpirun --oversubscribe")
    launch = []
    if a.tasks > 1:
        launch = shlex.split(os.environ.get("GMIX_MPIEXEC", "mpirun")) + ["-np", str(a.tasks)]
    cfg = os.path.join(d, "config.yaml")
    ckpt = os.path.join(d, "checkpoint.h5")
    seglog = os.path.join(d, "segments.json")
    segs = json.load(open(seglog)) if os.path.exists(seglog) else []
    child = {"p": None}
    started = {"at": ""}

    def forward(sig, _frame):
        if child["p"] is not None and child["p"].poll() is None:
            child["p"].send_signal(sig)

    signal.signal(signal.SIGTERM, forward)
    signal.signal(signal.SIGINT, forward)

    def run(restart):
        cmd = launch + [a.gmix, "run", cfg, "--out", d, "--threads", str(a.threads)]
        if restart:
            cmd += ["--restart", ckpt]
        print(f"[{time.strftime('%Y-%m-%d %H:%M:%S')}] {' '.join(cmd)}", flush=True)
        started["at"] = time.strftime("%Y-%m-%dT%H:%M:%S")
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             bufsize=1)
        child["p"] = p
        text = []
        for line in p.stdout:
            sys.stdout.write(line)
            sys.stdout.flush()
            text.append(line)
        # wait4: the child's CPU time too (the wall time counts the waits of a shared machine)
        _, status, ru = os.wait4(p.pid, 0)
        rc = os.waitstatus_to_exitcode(status)
        p.returncode = rc
        child["p"] = None
        started["cpu"] = ru.ru_utime + ru.ru_stime
        return rc, time.monotonic() - t0, "".join(text)

    restart = os.path.exists(ckpt)
    rc, wall, text = run(restart)
    if restart and rc == 2 and ("another configuration" in text or "another build" in text or
                                "is not a gmix checkpoint" in text):
        stale = os.path.join(d, "checkpoint.stale.h5")
        os.replace(ckpt, stale)
        print(f"gmix study: the checkpoint of case {d} belongs to another config or build; "
              f"kept as {stale}, starting the case afresh", flush=True)
        segs = []
        restart = False
        rc, wall, text = run(False)
    segs.append({"started": started["at"], "wall_seconds": wall, "cpu_seconds": started["cpu"],
                 "restart": restart, "exit": rc, "steps": steps_run(d)})
    with open(seglog + ".tmp", "w") as f:
        json.dump(segs, f, indent=1)
    os.replace(seglog + ".tmp", seglog)
    if rc == 0 and not os.path.exists(os.path.join(d, "results.h5")):
        print(f"gmix study: case {d} stopped without results (exit 0); run it again",
              flush=True)
        return 1
    return rc


# ---- per-case summary ---------------------------------------------------------------------------

def _attr(g, k, default=float("nan")):
    v = g.attrs.get(k, default)
    if isinstance(v, bytes):
        v = v.decode()
    if hasattr(v, "item") and getattr(v, "size", 2) == 1:
        v = v.item()
    return v


def _num(g, k):
    try:
        return float(_attr(g, k))
    except (TypeError, ValueError):
        return float("nan")


def summarize(results, case=None):
    """The scalar answers of one run (results.h5) as a flat dict."""
    import h5py
    row = {}
    with h5py.File(results, "r") as f:
        run = f["run"]
        row["particles"] = int(_num(run, "particles"))
        row["steps"] = int(_num(run, "steps") + _num(run, "first_step"))
        row["dt"] = _num(run, "dt")
        row["t_end"] = _num(run, "t_end")
        row["max_overlap"] = _num(run, "max_overlap")
        row["git_commit"] = str(_attr(f, "git_commit", ""))
        row["gmix_version"] = str(_attr(f, "gmix_version", ""))
        ov = run.get("overlap")
        if ov is not None:
            for ph in ov:
                row[f"max_overlap_{ph}"] = _num(ov[ph], "max")
                row[f"contacts_over_{ph}"] = int(_num(ov[ph], "deep_pp") + _num(ov[ph], "deep_pw"))
                # the deep-contact measure: shares of the contact-steps deeper than count_above
                # (0.3 R*) and deep_above (0.5 R*), and the contact-time-weighted mean depth
                row[f"frac_above_{ph}"] = _num(ov[ph], "fraction_above")
                row[f"frac_deep_{ph}"] = _num(ov[ph], "fraction_deep")
                row[f"mean_depth_{ph}"] = _num(ov[ph], "mean_depth")
        obs = f.get("observers", {})
        for name in obs:
            g = obs[name]
            model = _attr(g, "model", "")
            if model == "lacey":
                tag = "z" if _attr(g, "mode", "") == "axial" else "xy"
                fit = g.get("fit")
                if fit is None:
                    continue
                row[f"tm_{tag}"] = _num(fit, "tm")
                row[f"sigma_tm_{tag}"] = _num(fit, "sigma_tm")
                row[f"t0_{tag}"] = _num(fit, "t0")
                row[f"R2_{tag}"] = _num(fit, "R2")
                row[f"t99_{tag}"] = _num(fit, "t99_fit")
                row[f"status_{tag}"] = str(_attr(fit, "status", ""))
                # the production the fit saw (its last point, s since t_label)
                row[f"window_{tag}"] = _num(fit, "t_end")
                M = g.get("M")
                row[f"M_last_{tag}"] = float(M[-1]) if M is not None and len(M) else float("nan")
            elif model == "cycle_time":
                row["cycle_mean"] = _num(g, "mean")
                row["sigma_cycle_mean"] = _num(g, "sigma_mean")
                row["cycle_median"] = _num(g, "median")
                row["cycle_sd"] = _num(g, "sd")
                row["cycle_n"] = int(_num(g, "cycles")) if not math.isnan(_num(g, "cycles")) else 0
            elif model == "cg_angular_velocity":
                row["cg_t_c"] = _num(g, "t_c")
                row["cg_omega"] = _num(g, "omega_mean")
                row["cg_t_c_large"] = _num(g, "t_c_p_large")
            elif model == "einstein_dispersion":
                row["D_einstein"] = _num(g, "D")
                row["sigma_D_einstein"] = _num(g, "sigma_D")
                row["D_einstein_fixed_dt"] = _num(g, "D_fixed_dt")
                row["sigma_D_einstein_fixed_dt"] = _num(g, "sigma_D_fixed_dt")
                row["D_confinement_bound"] = _num(g, "D_confinement_bound")
                row["einstein_alpha"] = _num(g, "alpha")
                row["einstein_estimator"] = str(_attr(g, "estimator", ""))
            elif model == "cycle_dispersion":
                row["D_cycle"] = _num(g, "D")
                row["sigma_D_cycle"] = _num(g, "sigma_D")
            elif model == "diffusion_model":
                fit = g.get("fit")
                if fit is not None:
                    row["D_model"] = _num(fit, "D")
                    row["sigma_D_model"] = _num(fit, "sigma_D")
                    row["tm_z_pred_model"] = _num(fit, "tm_pred")
                    row["sigma_tm_z_pred_model"] = _num(fit, "sigma_tm_pred")
                # the axial mixing time the diffusion model predicts from each measured D
                pred = g.get("predictions", {})
                for d in pred:
                    dm = _attr(obs[d], "model", "") if d in obs else ""
                    tag = {"einstein_dispersion": "einstein",
                           "cycle_dispersion": "cycle"}.get(dm, d)
                    row[f"tm_z_pred_{tag}"] = _num(pred[d], "tm_pred")
                    row[f"sigma_tm_z_pred_{tag}"] = _num(pred[d], "sigma_tm_pred")
            elif model in ("heap_angle", "drum_angle"):
                # the angle-of-repose tests of gmix calibrate (docs/calibration.md)
                row[model] = _num(g, "angle_deg")
                row[f"sigma_{model}"] = _num(g, "sigma_angle_deg")
                row[f"{model}_sd"] = _num(g, "sd_deg")
            elif model == "power_draw":
                row["power"] = _num(g, "mean_power")
                row["torque"] = _num(g, "mean_shaft_torque")
    if case:
        seglog = os.path.join(case, "segments.json")
        segs = json.load(open(seglog)) if os.path.exists(seglog) else []
        row["segments"] = len(segs)
        row["wall_seconds"] = sum(s["wall_seconds"] for s in segs) if segs else float("nan")
        cpu = [s.get("cpu_seconds") for s in segs]
        row["cpu_seconds"] = sum(cpu) if segs and None not in cpu else float("nan")
    if row.get("wall_seconds", float("nan")) > 0:
        row["particle_steps_per_second"] = row["particles"] * row["steps"] / row["wall_seconds"]
    return row


def cmd_summarize(argv):
    ap = argparse.ArgumentParser(prog="gmix_study.py summarize")
    ap.add_argument("--case", required=True)
    ap.add_argument("--study", required=True)
    ap.add_argument("--output", required=True)
    a = ap.parse_args(argv)
    st = json.load(open(a.study))
    cid = os.path.basename(os.path.normpath(a.case))
    c = next((c for c in st["cases"] if c["id"] == cid), None)
    if c is None:
        raise StudyError(f"case {cid} is not in {a.study}")
    row = {"case": cid}
    row.update({f"axis:{k}": v for k, v in c["axes"].items()})
    row.update(summarize(os.path.join(a.case, "results.h5"), a.case))
    with open(a.output + ".tmp", "w") as f:
        json.dump(row, f, indent=1, sort_keys=True)
    os.replace(a.output + ".tmp", a.output)
    keep_files(st, a.case, KEPT_FILES)
    return 0


# ---- the table -------------------------------------------------------------------------------

ANSWERS = ["tm_z_reported", "tm_z", "tm_z_pred_einstein", "tm_z_pred_cycle", "tm_z_pred_model",
           "tm_xy", "t99_z", "t99_xy", "cycle_mean", "cycle_median", "cycle_sd",
           "cycle_n", "cg_t_c", "D_einstein", "D_einstein_fixed_dt", "D_cycle", "D_model",
           "D_confinement_bound", "power", "particles", "max_overlap", "wall_seconds",
           "cpu_seconds", "particle_steps_per_second", "heap_angle", "drum_angle"]
SIGMA = {"heap_angle": "sigma_heap_angle", "drum_angle": "sigma_drum_angle",
         "tm_z": "sigma_tm_z", "tm_xy": "sigma_tm_xy", "tm_z_reported": "sigma_tm_z_reported",
         "tm_z_pred_model": "sigma_tm_z_pred_model",
         "tm_z_pred_einstein": "sigma_tm_z_pred_einstein",
         "tm_z_pred_cycle": "sigma_tm_z_pred_cycle", "cycle_mean": "sigma_cycle_mean",
         "D_einstein": "sigma_D_einstein", "D_einstein_fixed_dt": "sigma_D_einstein_fixed_dt",
         "D_cycle": "sigma_D_cycle", "D_model": "sigma_D_model"}


def is_seed_axis(name):
    return name == "seed" or name.endswith(".seed")


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


# A direct Lacey fit of the axial curve is reported once the production it saw covers two
# mixing times; on a shorter curve the fit is biased low by more than its sigma says (the
# short-run protocol in docs/study.md: -7.5 % at 1.2 tm, -24 % at 0.4 tm) and the axial mixing
# time the diffusion model predicts from the D fitted to the same curve is reported instead
# (+3 to +5 % from 0.8 tm on, +13 % at 0.4 tm).
FIT_WINDOW_TMS = 2.0


def fit_window(row, summary_path):
    """The production the axial fit saw (s): recorded by the summary, or for a summary written
    before it was, t_end minus the labelling time of the case's config beside it."""
    w = fnum(row.get("window_z"))
    if not math.isnan(w):
        return w
    import yaml
    try:
        with open(os.path.join(os.path.dirname(summary_path), "config.yaml")) as f:
            cfg = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError):
        return float("nan")
    obs = [o for o in cfg.get("observers") or [] if isinstance(o, dict)]
    # the axial Lacey observer's own t_label, else the one labelling time of mixing_labels
    t_l = [o.get("t_label") for o in obs if o.get("model") == "lacey" and
           o.get("mode") == "axial" and "t_label" in o]
    t_l += [o.get("time") for o in obs if o.get("model") == "mixing_labels"]
    return fnum(row.get("t_end")) - fnum(as_number(t_l[0])) if t_l else float("nan")


def reported_tm_z(row, summary_path):
    """tm_z_reported with its sigma and tm_z_source: 'fitted' (the Lacey fit, its window at
    least FIT_WINDOW_TMS mixing times), 'predicted' (the diffusion model from the D fitted to the
    curve) or 'none'; window_z and window_over_tm_z say where the case stands."""
    tm, sig = fnum(row.get("tm_z")), fnum(row.get("sigma_tm_z"))
    pm, ps = fnum(row.get("tm_z_pred_model")), fnum(row.get("sigma_tm_z_pred_model"))
    if math.isnan(ps):  # sigma_tm_pred = tm_pred sigma_D / D (the model scales as L^2/D)
        D, sD = fnum(row.get("D_model")), fnum(row.get("sigma_D_model"))
        ps = pm * sD / D if D > 0 else float("nan")
    T = fit_window(row, summary_path)
    if str(row.get("status_z")) == "converged" and tm > 0 and T >= FIT_WINDOW_TMS * tm:
        src, val, err = "fitted", tm, sig
    elif pm > 0:
        src, val, err = "predicted", pm, ps
    else:
        src, val, err = "none", float("nan"), float("nan")
    row.update({"tm_z_reported": val, "sigma_tm_z_reported": err, "tm_z_source": src,
                "sigma_tm_z_pred_model": ps, "window_z": T,
                "window_over_tm_z": T / val if val > 0 else float("nan")})


def seed_spread(groups):
    """The relative seed-to-seed standard deviation of one answer pooled over every group with
    two or more values, and its degrees of freedom: s^2 = sum_g sum_i (v_i/m_g - 1)^2 /
    sum_g (n_g - 1)."""
    ss, dof = 0.0, 0
    for vals in groups:
        m = sum(vals) / len(vals) if vals else 0.0
        if len(vals) < 2 or m == 0:
            continue
        ss += sum((v / m - 1) ** 2 for v in vals)
        dof += len(vals) - 1
    return (math.sqrt(ss / dof), dof) if dof else (float("nan"), 0)


def group_rows(rows, axes):
    keys = [k for k in axes if not is_seed_axis(k)]
    groups = {}
    for r in rows:
        g = tuple(r[f"axis:{k}"] for k in keys)
        groups.setdefault(g, []).append(r)
    values = {a: [[v for v in (fnum(r.get(a)) for r in rs) if not math.isnan(v)]
                  for rs in groups.values()] for a in ANSWERS}
    spread = {a: seed_spread(values[a]) for a in ANSWERS}
    out = []
    for g, rs in groups.items():
        row = {f"axis:{k}": v for k, v in zip(keys, g)}
        row["replicates"] = len(rs)
        for a in ANSWERS:
            vals = [fnum(r.get(a)) for r in rs]
            vals = [v for v in vals if not math.isnan(v)]
            n = len(vals)
            row[a] = sum(vals) / n if n else float("nan")
            row[f"n_{a}"] = n
            if n >= 2:
                m = row[a]
                sd = math.sqrt(sum((v - m) ** 2 for v in vals) / (n - 1))
                row[f"se_{a}"] = sd / math.sqrt(n)
            else:
                row[f"se_{a}"] = float("nan")
            # the s.e. of the mean from the seed spread pooled over all replicated groups
            if spread[a][1] and n:
                row[f"pooled_se_{a}"] = spread[a][0] * abs(row[a]) / math.sqrt(n)
            if a in SIGMA:
                sig = [fnum(r.get(SIGMA[a])) for r in rs]
                sig = [s for s in sig if not math.isnan(s)]
                row[f"mean_fit_sigma_{a}"] = sum(sig) / len(sig) if sig else float("nan")
        for col in ("status_z", "status_xy", "tm_z_source"):
            st = sorted({str(r.get(col, "")) for r in rs})
            row[col] = "/".join(s for s in st if s)
        out.append(row)
    return out, [{"answer": a, "relative_sd": spread[a][0], "dof": spread[a][1],
                  "groups": sum(len(v) >= 2 for v in values[a])}
                 for a in ANSWERS if spread[a][1]]


def ordered_columns(rows):
    """case and axes first, then the answers with their errors, then the rest."""
    seen = []
    for r in rows:
        for k in r:
            if k not in seen:
                seen.append(k)
    first = [k for k in ("case", "replicates") if k in seen]
    first += [k for k in seen if k.startswith("axis:")]
    for a in ANSWERS:
        for k in (a, f"se_{a}", f"pooled_se_{a}", f"mean_fit_sigma_{a}", SIGMA.get(a),
                  f"n_{a}"):
            if k and k in seen and k not in first:
                first.append(k)
    return first + [k for k in seen if k not in first]


def write_csv(path, rows):
    cols = ordered_columns(rows)
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: (fmt_value(v) if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(path + ".tmp", path)
    return cols


def write_h5(path, tables):
    import h5py
    import numpy as np
    tmp = path + ".tmp"
    with h5py.File(tmp, "w") as f:
        for name, rows in tables.items():
            g = f.create_group(name)
            cols = ordered_columns(rows)
            for k in cols:
                vals = [r.get(k) for r in rows]
                ds = k.replace("/", "_")
                if all(isinstance(v, (int, float)) and not isinstance(v, bool) or v is None
                       for v in vals):
                    g.create_dataset(ds, data=np.array([fnum(v) for v in vals]))
                else:
                    g.create_dataset(ds, data=np.array(["" if v is None else str(v)
                                                        for v in vals], dtype=h5py.string_dtype()))
            g.attrs["columns"] = ",".join(cols)
    os.replace(tmp, path)


def cmd_table(argv):
    ap = argparse.ArgumentParser(prog="gmix_study.py table")
    ap.add_argument("--study", required=True)
    ap.add_argument("--out", required=True, help="folder for table.csv, groups.csv, table.h5")
    ap.add_argument("summaries", nargs="+")
    a = ap.parse_args(argv)
    st = json.load(open(a.study))
    rows = []
    for s in a.summaries:
        rows.append(json.load(open(s)))
        reported_tm_z(rows[-1], s)
    order = {c["id"]: i for i, c in enumerate(st["cases"])}
    rows.sort(key=lambda r: order.get(r["case"], 1 << 30))
    # the axis values come from the study, not the summary: a case kept before an axis was
    # added to the study has the same config but lacks that axis's column in its summary
    axes = {c["id"]: c["axes"] for c in st["cases"]}
    for r in rows:
        r.update({f"axis:{k}": v for k, v in axes.get(r["case"], {}).items()})
    groups, spread = group_rows(rows, st["axes"])
    write_csv(os.path.join(a.out, "table.csv"), rows)
    write_csv(os.path.join(a.out, "groups.csv"), groups)
    write_csv(os.path.join(a.out, "seed_spread.csv"), spread)
    write_h5(os.path.join(a.out, "table.h5"), {"cases": rows, "groups": groups})
    return 0


# ---- figures ---------------------------------------------------------------------------------

FIGS = [("tm_z_reported", "axial mixing time tm_z, fitted or predicted (s)"),
        ("tm_z", "axial mixing time tm_z, Lacey fit (s)"),
        ("tm_xy", "cross-section mixing time tm_xy (s)"),
        ("cycle_mean", "cycle time, trajectories (s)"),
        ("cg_t_c", "cycle time, coarse-grained (s)"),
        ("D_einstein", "axial dispersion D_z, Einstein (m^2/s)"),
        ("D_cycle", "axial dispersion D_z, per cycle (m^2/s)"),
        ("D_model", "axial dispersion D_z, diffusion model (m^2/s)"), ("power", "power draw (W)")]


def trend(xs, ys, errs=None):
    """Slope of y on x with its standard error and the reduced chi^2 of the line. With an
    error for every point (seed s.e. or fit sigma), a weighted fit with those errors as known
    (2 points suffice), its s.e. widened by sqrt(chi^2/dof) where the points scatter about the
    line more than their errors allow (a curved dependence); otherwise an unweighted fit whose
    error comes from the residuals (3 points or more). None if neither."""
    known = errs is not None and all(e > 0 for e in errs)
    pts = [(x, y, 1 / e ** 2 if known else 1.0) for x, y, e in
           zip(xs, ys, errs or [1.0] * len(xs)) if not (math.isnan(x) or math.isnan(y))]
    if len(pts) < (2 if known else 3):
        return None
    W = sum(p[2] for p in pts)
    xm = sum(p[0] * p[2] for p in pts) / W
    ym = sum(p[1] * p[2] for p in pts) / W
    sxx = sum(p[2] * (p[0] - xm) ** 2 for p in pts)
    if sxx <= 0:
        return None
    b = sum(p[2] * (p[0] - xm) * (p[1] - ym) for p in pts) / sxx
    a0 = ym - b * xm
    res = sum(p[2] * (p[1] - a0 - b * p[0]) ** 2 for p in pts)
    dof = len(pts) - 2
    if known:
        if dof == 0:
            return b, math.sqrt(1 / sxx), float("nan")
        chi2 = res / dof
        return b, math.sqrt(max(1.0, chi2) / sxx), chi2
    return b, math.sqrt(res / dof / sxx), float("nan")


def steps(xs, ys, errs):
    """The sign of each step between neighbouring points along x, '+' or '-', in brackets where
    the step is smaller than twice its error (the two points' errors combined), followed by '?'
    where a point has no error to judge it by."""
    pts = sorted((x, y, e) for x, y, e in zip(xs, ys, errs) if not (math.isnan(x) or math.isnan(y)))
    out = []
    for (x0, y0, e0), (x1, y1, e1) in zip(pts, pts[1:]):
        sgn = "+" if y1 > y0 else "-"
        if not (e0 > 0 and e1 > 0):
            out.append(sgn + "?")
        else:
            out.append(sgn if abs(y1 - y0) > 2 * math.hypot(e0, e1) else f"({sgn})")
    return " ".join(out)


def error_bar(r, key, mode):
    """The error bar of one group's answer and what it is. 'seeds': the group's own seed s.e.,
    else its mean fit sigma ('fit'). 'pooled': the s.e. from the seed spread pooled over the
    replicated groups, but never below what the fits alone give the mean (mean fit sigma /
    sqrt(n)): a spread estimated from few seeds can come out below the fits' own errors, which
    are lower bounds themselves. 'none' where neither exists."""
    se, pse = fnum(r.get(f"se_{key}")), fnum(r.get(f"pooled_se_{key}"))
    fs = fnum(r.get(f"mean_fit_sigma_{key}"))
    n = fnum(r.get(f"n_{key}"))
    fit = fs / math.sqrt(n) if n >= 1 else fs
    if mode == "pooled" and not math.isnan(pse):
        return (fit, "fit") if fit > pse else (pse, "pooled")
    if not math.isnan(se):
        return se, "seeds"
    if not math.isnan(fs):
        return fs, "fit"
    return 0.0, "none"


def figure_axes(fs):
    """(PNG suffix, x label, transform) for the set's x: the axis itself, and for a speed in rpm
    with froude: the Froude numbers Omega^2 R/g and Omega^2 D/g."""
    x, fr = fs["x"], fs["froude"]
    xs = [("", x, lambda v: v)]
    if fr:
        R = float(as_number(fr.get("radius", 0.067)))
        g = float(as_number(fr.get("g", 9.81)))
        om = lambda n: (2 * math.pi * n / 60) ** 2  # noqa: E731
        xs += [("_Fr", "Fr = Omega^2 R/g", lambda n: om(n) * R / g),
               ("_Frpaper", "Fr_paper = Omega^2 D/g", lambda n: om(n) * 2 * R / g)]
    return xs


def draw_line(ax, rs, fs, key, xf, gv):
    """One group's line of one answer; predicted axial mixing times as open markers. Returns
    X, Y, E and the kinds of error bar drawn."""
    x, grp = fs["x"], fs["group"]
    rs = sorted(rs, key=lambda r: fnum(r[f"axis:{x}"]))
    X = [xf(fnum(r[f"axis:{x}"])) for r in rs]
    Y = [fnum(r.get(key)) for r in rs]
    EB = [error_bar(r, key, fs["errors"]) for r in rs]
    E = [e for e, _ in EB]
    if all(math.isnan(y) for y in Y):  # a group without this answer (yet): no line
        return X, Y, E, set()
    line = ax.errorbar(X, Y, yerr=E, marker="o", capsize=3,
                       label=f"{grp} = {gv}" if grp else None)
    if key == "tm_z_reported":
        P = [(xv, yv) for xv, yv, r in zip(X, Y, rs) if "predicted" in str(r.get("tm_z_source"))]
        if P:
            ax.plot([p[0] for p in P], [p[1] for p in P], "o", mfc="white",
                    mec=line[0].get_color(), zorder=3)
    return X, Y, E, {w for _, w in EB}


def draw_set(fs, all_rows, out, plt):
    """The figures of one set; returns the PNG names and the trend rows."""
    x, grp, where = fs["x"], fs["group"], fs["where"]
    rows = [r for r in all_rows if all(fnum(r.get(f"axis:{k}")) == fnum(v) or
                                       r.get(f"axis:{k}") == str(v) for k, v in where.items())]
    groups = sorted({r.get(f"axis:{grp}") for r in rows}, key=fnum) if grp else [None]
    stem = f"_{fs['name']}" if fs["name"] else ""
    pngs, trends = [], []
    for key, label in FIGS:
        if all(math.isnan(fnum(r.get(key))) for r in rows):
            continue
        for suffix, xlabel, xf in figure_axes(fs):
            fig, ax = plt.subplots(figsize=(5.2, 3.8))
            kinds = set()
            for gv in groups:
                rs = [r for r in rows if grp is None or r.get(f"axis:{grp}") == gv]
                X, Y, E, k = draw_line(ax, rs, fs, key, xf, gv)
                kinds |= k
                t = trend(X, Y, E) if suffix == "" else None
                if t:
                    trends.append((x, grp, label, gv, t[0], t[1], t[2], steps(X, Y, E),
                                   len([y for y in Y if not math.isnan(y)]), "/".join(sorted(k))))
            ax.set_xlabel(xlabel if suffix else x)
            ax.set_ylabel(label)
            if grp:
                ax.legend(fontsize=8)
            note = {"pooled": "pooled seed spread", "seeds": "s.e. over seeds",
                    "fit": "mean fit sigma", "none": "none"}
            title = "error bars: " + ", ".join(note[k] for k in sorted(kinds))
            if key == "tm_z_reported":
                title += "; open: predicted"
            ax.set_title(title, fontsize=8)
            fig.tight_layout()
            name = f"{key}{stem}{suffix}.png"
            fig.savefig(os.path.join(out, name), dpi=110)
            plt.close(fig)
            pngs.append(name)
    return pngs, trends


def index_html(st, cases, all_rows, pngs, trends, out):
    import html
    h = [f"<html><head><meta charset='utf-8'><title>study {html.escape(st['study'])}</title>"
         "<style>body{font-family:sans-serif}td,th{padding:2px 6px;border-bottom:1px solid #ddd}"
         "</style></head><body>", f"<h1>Study {html.escape(st['study'])}</h1>",
         f"<p>{html.escape(st.get('description', ''))}</p>",
         f"<p>{len(cases)} cases, {len(all_rows)} groups over the axes "
         f"{html.escape(', '.join(st['axes']))}; error bars (per figure set): the standard "
         "error over a group's seeds where it has two or more, else the mean fit sigma, or "
         "(errors: pooled) the standard error from the relative seed spread pooled over all "
         "replicated groups. The axial mixing time tm_z_reported is the Lacey fit where the "
         f"production covers {FIT_WINDOW_TMS:g} mixing times, else the diffusion model's "
         "prediction (open markers).</p>",
         "<h2>Trends</h2><table><tr><th>answer</th><th>against</th><th>group</th>"
         "<th>slope per unit of x</th><th>s.e.</th><th>chi&sup2;/dof</th><th>points</th>"
         "<th>sign</th><th>steps</th><th>errors</th></tr>"]
    for x, grp, label, gv, b, se, chi2, st_, n, kind in trends:
        sig = "significant" if se > 0 and abs(b) > 2 * se else "not significant (|slope| < 2 s.e.)"
        sign = "+" if b > 0 else "-"
        g = f"{grp} = {gv}" if grp else "all"
        h.append(f"<tr><td>{html.escape(label)}</td><td>{html.escape(str(x))}</td>"
                 f"<td>{html.escape(g)}</td><td>{b:.4g}</td><td>{se:.2g}</td><td>{chi2:.3g}</td>"
                 f"<td>{n}</td><td>{sign}, {sig}</td><td>{html.escape(st_)}</td>"
                 f"<td>{html.escape(kind)}</td></tr>")
    h.append("</table><p>The slope is a weighted line through the points (the error bars as "
             "weights), its s.e. widened by sqrt(chi&sup2;/dof) where the points scatter about "
             "the line more than their error bars allow; steps: the sign of each step along x, "
             "in brackets where it is within twice its error, with ? where a point has no error "
             "bar.</p><h2>Figures</h2>")
    for p in pngs:
        h.append(f"<img src='{p}' style='max-width:48%'>")
    cols = ["tm_z_reported", "tm_z_source", "tm_xy", "cycle_mean", "cg_t_c", "D_einstein",
            "power", "max_overlap", "wall_seconds"]
    h.append("<h2>Cases</h2><table><tr><th>case</th>" +
             "".join(f"<th>{html.escape(k)}</th>" for k in cols) + "<th>report</th></tr>")
    for c in cases:
        rep = os.path.join("..", "cases", c["case"], "plots", "report.html")
        link = f"<a href='{rep}'>report</a>" if os.path.exists(os.path.join(out, rep)) else ""
        cells = [html.escape(str(c.get(k, ""))) if k == "tm_z_source" else f"{fnum(c.get(k)):.4g}"
                 for k in cols]
        h.append(f"<tr><td>{html.escape(c['case'])}</td>" +
                 "".join(f"<td>{v}</td>" for v in cells) + f"<td>{link}</td></tr>")
    h.append("</table></body></html>")
    with open(os.path.join(out, "index.html.tmp"), "w") as f:
        f.write("\n".join(h))
    os.replace(os.path.join(out, "index.html.tmp"), os.path.join(out, "index.html"))


def cmd_figures(argv):
    ap = argparse.ArgumentParser(prog="gmix_study.py figures")
    ap.add_argument("--study", required=True)
    ap.add_argument("--table", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    st = json.load(open(a.study))
    sets = check_figures(st.get("figures"), st["axes"], a.study)
    all_rows = list(csv.DictReader(open(os.path.join(a.table, "groups.csv"))))
    cases = list(csv.DictReader(open(os.path.join(a.table, "table.csv"))))
    os.makedirs(a.out, exist_ok=True)
    pngs, trends = [], []
    for fs in sets:
        p, t = draw_set(fs, all_rows, a.out, plt)
        pngs += p
        trends += t
    for f in os.listdir(a.out):  # PNGs of sets or answers no longer drawn
        if f.endswith(".png") and f not in pngs:
            os.remove(os.path.join(a.out, f))
    index_html(st, cases, all_rows, pngs, trends, a.out)
    with open(os.path.join(a.out, "trends.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["answer", "x", "group axis", "group", "slope per unit of x", "se", "points",
                    "significant (|slope| > 2 se)", "chi2/dof", "steps", "errors"])
        for x, grp, label, gv, b, se, chi2, st_, n, kind in trends:
            w.writerow([label, x, grp or "", "" if gv is None else gv, repr(b), repr(se), n,
                        "yes" if abs(b) > 2 * se else "no", repr(chi2), st_, kind])
    return 0


# ---- the short-run protocol: the same observers on the first T seconds of a trajectory --------

def yaml_scalar(v):
    if isinstance(v, str) and (v == "" or re.search(r"[,\[\]{}:#&*!|>'\"%@`]", v) or
                               v != v.strip()):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return str(v)


def yaml_flow(v):
    """YAML flow text of a structure of strings (as read by yaml.BaseLoader), scalars kept as
    written in the config (1.0e-3 stays 1.0e-3)."""
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {yaml_flow(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(yaml_flow(x) for x in v) + "]"
    return yaml_scalar(v)


SHORT_MODELS = ("lacey", "einstein_dispersion", "cycle_dispersion", "diffusion_model")


def short_analysis(cfg, frame_dt):
    """The analysis config of the short-run protocol from a case config: its axial Lacey, the
    dispersion observers and the diffusion model, sampling at multiples of the frame interval."""
    keep = []
    for o in cfg.get("observers", []):
        m = o.get("model")
        if m not in SHORT_MODELS or (m == "lacey" and o.get("mode", "axial") != "axial"):
            continue
        o = dict(o)
        if "interval" in o or m != "diffusion_model":
            iv = float(o.get("interval", frame_dt))
            k = max(1, math.ceil(iv / frame_dt - 1e-3))  # gmix rounds intervals to steps
            o["interval"] = repr(k * frame_dt)
        keep.append(o)
    names = {o.get("name", o.get("model")) for o in keep}
    for o in keep:  # the diffusion model may only name observers that are kept
        if o.get("model") == "diffusion_model":
            d = o.get("dispersion", [])
            o["dispersion"] = [x for x in (d if isinstance(d, list) else [d]) if x in names]
    out = {"name": str(cfg.get("name", "case")) + "_short"}
    for k in ("species", "geometry", "plugins"):
        if k in cfg:
            out[k] = cfg[k]
    out["observers"] = keep
    return "\n".join(f"{k}: {yaml_flow(v)}" for k, v in out.items()) + "\n"


def cmd_short(argv):
    ap = argparse.ArgumentParser(prog="gmix_study.py short")
    ap.add_argument("--gmix", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--windows", required=True, help="production windows T (s), comma-separated")
    ap.add_argument("--output", required=True)
    ap.add_argument("--study", default=None, help="study.json (for its keep folder)")
    a = ap.parse_args(argv)
    import h5py
    import yaml
    cfg = yaml.load(open(os.path.join(a.case, "config.yaml")), Loader=yaml.BaseLoader)
    obs = cfg.get("observers", [])
    lac = [o for o in obs if o.get("model") == "lacey" and o.get("mode", "axial") == "axial"]
    writer = [o for o in obs if o.get("model") == "h5md_writer"]
    if not lac or not writer:
        raise StudyError(f"{a.case}: the short-run protocol needs an axial lacey observer and "
                         f"an h5md_writer trajectory in the case config")
    t_label = float(lac[0].get("t_label", 0))
    traj = os.path.join(a.case, writer[0].get("file", "trajectory.h5"))
    with h5py.File(traj, "r") as f:
        times = f["particles/all/position/time"][()]
    if len(times) < 3:
        raise StudyError(f"{traj}: too few frames for the short-run protocol")
    frame_dt = float(times[1] - times[0])
    d = os.path.join(a.case, "short")
    os.makedirs(d, exist_ok=True)
    acfg = os.path.join(d, "analysis.yaml")
    with open(acfg, "w") as f:
        f.write(short_analysis(cfg, frame_dt))
    windows = [float(w) for w in a.windows.split(",") if w.strip()]
    res = {"t_label": t_label, "frame_interval": frame_dt, "t_end": float(times[-1]),
           "windows": {}}
    for T in windows + [float("inf")]:
        tag = "all" if math.isinf(T) else f"T{fmt_value(T)}"
        out = os.path.join(d, tag)
        cmd = [a.gmix, "analyze", traj, "--config", acfg, "--out", out]
        if not math.isinf(T):
            if t_label + T > times[-1] + 1e-9:
                print(f"gmix study: window {T} s ends after the trajectory ({times[-1]} s); "
                      f"skipped", flush=True)
                continue
            cmd += ["--until", repr(t_label + T)]
        print(" ".join(cmd), flush=True)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise StudyError(f"{a.case}: gmix analyze for T = {T} s failed: "
                             f"{(r.stderr.strip().splitlines() or ['?'])[-1]}")
        row = summarize(os.path.join(out, "results.h5"))
        row["window"] = T
        res["windows"][tag] = row
    with open(a.output + ".tmp", "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
    os.replace(a.output + ".tmp", a.output)
    if a.study:
        keep_files(json.load(open(a.study)), a.case, [os.path.basename(a.output)])
    return 0


PROTOCOL_COLS = ["tm_z", "sigma_tm_z", "status_z", "tm_z_pred_einstein",
                 "sigma_tm_z_pred_einstein", "tm_z_pred_cycle", "sigma_tm_z_pred_cycle",
                 "tm_z_pred_model", "D_einstein", "sigma_D_einstein", "D_cycle", "D_model"]


def cmd_protocol(argv):
    """protocol.csv: per case and window the answers of the short analysis, with the full
    run's in-situ tm_z and the fraction of the production time the window costs."""
    ap = argparse.ArgumentParser(prog="gmix_study.py protocol")
    ap.add_argument("--study", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("shorts", nargs="+")
    a = ap.parse_args(argv)
    rows = []
    for sj in a.shorts:
        case_dir = os.path.dirname(sj)
        cid = os.path.basename(case_dir)
        full = json.load(open(os.path.join(case_dir, "summary.json")))
        s = json.load(open(sj))
        prod = s["t_end"] - s["t_label"]
        for tag, w in sorted(s["windows"].items(), key=lambda kv: fnum(kv[1]["window"])):
            T = w["window"] if not math.isinf(fnum(w["window"])) else prod
            r = {"case": cid, "window": tag, "production_s": T,
                 "cost_fraction": (s["t_label"] + T) / s["t_end"],
                 "tm_z_full_run": full.get("tm_z"), "sigma_tm_z_full_run": full.get("sigma_tm_z")}
            for k in PROTOCOL_COLS:
                r[k] = w.get(k)
            for k in ("tm_z_pred_einstein", "tm_z_pred_cycle", "tm_z_pred_model", "tm_z"):
                ref = fnum(full.get("tm_z"))
                r[f"{k}_over_full"] = fnum(w.get(k)) / ref if ref > 0 else float("nan")
            rows.append(r)
    path = os.path.join(a.out, "protocol.csv")
    cols = list(rows[0]) if rows else ["case"]
    with open(path + ".tmp", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=cols)
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (fmt_value(v) if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(path + ".tmp", path)
    return 0


def main(argv):
    sub = argv[0] if argv else ""
    try:
        if sub == "run-case":
            return cmd_run_case(argv[1:])
        if sub == "summarize":
            return cmd_summarize(argv[1:])
        if sub == "table":
            return cmd_table(argv[1:])
        if sub == "figures":
            return cmd_figures(argv[1:])
        if sub == "short":
            return cmd_short(argv[1:])
        if sub == "protocol":
            return cmd_protocol(argv[1:])
        if not argv or sub in ("-h", "--help"):
            print(__doc__)
            return 0 if argv else 2
        return cmd_study(argv)
    except StudyError as e:
        die(str(e))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
