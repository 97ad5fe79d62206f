#!/usr/bin/env python3
"""Floating-point operations per phase from a callgrind profile with per-instruction counts.

usage: count_flops.py CALLGRIND_OUT --code gmix|liggghts [--steps N --particles P]

Run the program under
    valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file=OUT PROGRAM ...
then this script disassembles every object the profile names (objdump -d), weighs each executed
instruction by its floating-point operations and sums them per phase (functions grouped by
name, as in docs/results/cachegrind_hsbr.md):
  scalar add/sub/mul/div/sqrt/min/max (sd, ss): 1; packed (pd, ps): one per lane (xmm 2 or 4,
  ymm 4 or 8); fused multiply-add: 2 per lane. Compares, conversions, moves and the sign tricks
  (xorpd, andpd) are not counted.
It prints, per phase, the executed instructions, the floating-point instructions, the flops and
flops per instruction; with --steps and --particles also per particle-step. The profile includes
the start-up, so per-step figures are upper bounds for phases that also run at start-up; the
ratios (flops per instruction) are what docs/performance.md applies to cachegrind's
per-particle-step counts.
"""
import argparse
import collections
import re
import subprocess
import sys

PHASES = {
    "gmix": [
        ("fused pair pass", r"ContactEngine::fused_pairs|compute_pairs|hm::N_|one_vector|"
                            r"scatter3"),
        ("pass 1 (touching test)", r"touching_pairs"),
        ("contact law (slots)", r"LawModel|HertzMindlin|::compute\(gmix::ContactBatch"),
        ("kinematics + wall queries", r"ContactEngine::kinematics|wall_kinematics|batch_pairs|"
                                      r"split_velocity|::query\(|note_overlap|TriMesh|Cylinder|"
                                      r"Agitator"),
        ("neighbour", r"ContactEngine::rebuild|needs_rebuild|rebuild_walls|ContactStore::|"
                      r"sort|Neighbo|partners|make_grid|bin_cells|grid_bounds|index_pairs|"
                      r"id_order"),
        ("assembly", r"ContactEngine::assemble|accept_loads"),
        ("integration, gravity", r"VelocityVerlet|Gravity|gravity|integrat"),
    ],
    "liggghts": [
        ("contact law (pair)", r"PairGran|Granular|ContactModels|RollingModel|NormalModel|"
                               r"TangentialModel|CohesionModel|SurfaceModel"),
        ("neighbour", r"Neighbor|NPair|NBin|half_bin|granular_bin|bin_atoms|coord2bin"),
        ("walls (mesh + primitive)", r"FixWallGran|TriMesh|FixMesh|MultiNodeMesh|"
                                     r"FixContactHistoryMesh|Region|Primitive"),
        ("integration, gravity", r"FixNVE|FixGravity|Verlet::|FixNveSphere"),
    ],
}

ARITH = {"add", "sub", "mul", "div", "sqrt", "min", "max"}


def flops_of(mnem, ops):
    m = mnem.lower()
    fma = re.fullmatch(r"vf(n?)m(add|sub|addsub|subadd)(132|213|231)?(sd|ss|pd|ps)", m)
    if fma:
        kind = fma.group(4)
        return 2 * lanes(kind, ops)
    base = m[1:] if m.startswith("v") else m
    mm = re.fullmatch(r"(add|sub|mul|div|sqrt|min|max)(sd|ss|pd|ps)", base)
    if mm:
        return lanes(mm.group(2), ops)
    mm = re.fullmatch(r"h(add|sub)(pd|ps)", base)
    if mm:
        return lanes(mm.group(2), ops)
    mm = re.fullmatch(r"dp(pd|ps)", base)
    if mm:
        return 2 * lanes(mm.group(1), ops)
    return 0


def lanes(kind, ops):
    if kind in ("sd", "ss"):
        return 1
    wide = "ymm" in ops
    if kind == "pd":
        return 4 if wide else 2
    return 8 if wide else 4


def disassemble(path):
    """address -> flops of the instruction there"""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", path], capture_output=True,
                         text=True)
    if out.returncode != 0:
        return None
    table = {}
    pat = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    for line in out.stdout.splitlines():
        m = pat.match(line)
        if not m:
            continue
        table[int(m.group(1), 16)] = flops_of(m.group(2), m.group(3))
    return table


def parse_callgrind(path):
    """(object, function, address) -> executed instructions (self cost), from --dump-instr"""
    names = {"ob": {}, "fn": {}}
    cost = collections.Counter()
    ob = fn = None
    positions = ["line"]
    last = []
    skip_next = False
    with open(path, errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            if line.startswith("positions:"):
                positions = line.split()[1:]
                continue
            c = line[0]
            if c.isdigit() or c in "+-*":
                parts = line.split()
                last = resolve(parts[:len(positions)], last)
                if skip_next:  # the inclusive cost of a call: not self cost
                    skip_next = False
                    continue
                ir = int(parts[len(positions)]) if len(parts) > len(positions) else 0
                cost[(ob, fn, last[0])] += ir
                continue
            key, _, val = line.partition("=")
            if key in ("ob", "fn"):
                m = re.match(r"\((\d+)\)(?:\s+(.*))?$", val)
                if m:
                    if m.group(2) is not None:
                        names[key][m.group(1)] = m.group(2)
                    name = names[key].get(m.group(1), m.group(1))
                else:
                    name = val
                if key == "ob":
                    ob = name
                else:
                    fn = name
            elif key in ("cob", "cfn"):
                m = re.match(r"\((\d+)\)(?:\s+(.*))?$", val)
                if m and m.group(2) is not None:
                    names[key[1:]][m.group(1)] = m.group(2)
            elif key == "calls":
                skip_next = True
    return cost


def resolve(pos, last):
    out = []
    for i, p in enumerate(pos):
        prev = last[i] if i < len(last) else 0
        if p == "*":
            out.append(prev)
        elif p.startswith("+"):
            out.append(prev + int(p[1:], 0))
        elif p.startswith("-"):
            out.append(prev - int(p[1:], 0))
        else:
            out.append(int(p, 0))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("profile")
    ap.add_argument("--code", choices=sorted(PHASES), required=True)
    ap.add_argument("--steps", type=int, default=0)
    ap.add_argument("--particles", type=int, default=0)
    a = ap.parse_args()
    cost = parse_callgrind(a.profile)
    objs = {}
    per = collections.defaultdict(lambda: [0, 0, 0])  # instructions, fp instructions, flops
    missing = 0
    for (ob, fn, addr), ir in cost.items():
        if ob not in objs:
            objs[ob] = disassemble(ob) if ob and ob.startswith("/") else None
        table = objs[ob]
        fl = 0
        if table is not None:
            if addr in table:
                fl = table[addr]
            else:
                missing += ir
        phase = "other"
        for name, pat in PHASES[a.code]:
            if fn and re.search(pat, fn):
                phase = name
                break
        p = per[phase]
        p[0] += ir
        p[1] += ir if fl else 0
        p[2] += ir * fl
    total = [sum(v[i] for v in per.values()) for i in range(3)]
    scale = a.steps * a.particles
    head = "| phase | instructions | fp instructions | flops | flops per instruction |"
    if scale:
        head += " flops per particle-step |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    order = [n for n, _ in PHASES[a.code]] + ["other"]
    for name in order + ["total"]:
        v = total if name == "total" else per.get(name)
        if not v:
            continue
        row = f"| {name} | {v[0]:.4g} | {v[1]:.4g} | {v[2]:.4g} | {v[2] / max(v[0], 1):.3f} |"
        if scale:
            row += f" {v[2] / scale:.1f} |"
        print(row)
    if total[0]:
        print(f"\ninstructions at addresses objdump did not list: {missing / total[0]:.2%}",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
