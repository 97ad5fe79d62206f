#!/usr/bin/env python3
"""Per-phase costs per particle-step from two cachegrind runs of gmix (N and 2N steps).

The difference of the two profiles, function by function, is the cost of N steps without the
start-up; divided by N x particles it is the cost per particle-step. Functions are grouped into
the phases of the step by name (the first pattern that matches wins).

usage: cachegrind_phases.py SHORT.out LONG.out STEPS PARTICLES [--top K]
       (STEPS: the difference of the two runs' step counts)
"""
import re
import sys
from collections import defaultdict

# (phase, name patterns): searched in order in the demangled function name
PHASES = [
    ("neighbour", [r"::rebuild", r"::partners", r"make_grid", r"bin_cells", r"grid_bounds",
                   r"ContactStore::replace", r"index_pairs", r"index_walls", r"needs_rebuild",
                   r"sort_wall_keys", r"renumber", r"::permute", r"spatial_order", r"id_order",
                   r"csr_by", r"csr_starts"]),
    ("pass 1 (touching test)", [r"touching_pairs"]),
    ("fused pair pass", [r"fused_pairs", r"compute_pairs", r"PairsLanes", r"hm_fused",
                         r"N_AVX3::", r"N_AVX2::", r"N_SSE4::", r"N_SCALAR::", r"N_EMU128::"]),
    ("kinematics + wall queries (batch path)", [r"wall_kinematics", r"batch_pairs", r"::query",
                                   r"ContactEngine::kinematics"]),
    ("slot laws (batch path)", [r"LawModel", r"run_models", r"compute_slots"]),
    ("assembly", [r"assemble"]),
    ("integration, gravity", [r"VelocityVerlet", r"body_forces"]),
]
EVENTS = ["Ir", "Dr", "Dw", "D1mr", "D1mw", "DLmr", "DLmw", "Bc", "Bcm", "Bi", "Bim"]


def read(path):
    """Function name -> {event: count} of one cachegrind output file."""
    cost = defaultdict(lambda: defaultdict(int))
    events, fn = None, None
    with open(path) as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("fn="):
                fn = line[3:].strip()
            elif fn and line[:1].isdigit():
                v = line.split()
                for e, x in zip(events, v[1:]):
                    cost[fn][e] += int(x)
    return cost


def phase_of(name):
    for ph, pats in PHASES:
        if any(re.search(p, name) for p in pats):
            return ph
    return "other"


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    top = int(sys.argv[sys.argv.index("--top") + 1]) if "--top" in sys.argv else 15
    if "--top" in sys.argv:
        args.remove(str(top))
    if len(args) != 4:
        sys.exit(__doc__.strip().splitlines()[-2].strip())
    a, b = read(args[0]), read(args[1])
    per = float(args[2]) * float(args[3])
    diff = {}
    for fn in set(a) | set(b):
        diff[fn] = {e: (b.get(fn, {}).get(e, 0) - a.get(fn, {}).get(e, 0)) / per for e in EVENTS}
    phases = defaultdict(lambda: defaultdict(float))
    for fn, c in diff.items():
        for e in EVENTS:
            phases[phase_of(fn)][e] += c[e]
            phases["total"][e] += c[e]
    order = [p for p, _ in PHASES] + ["other", "total"]
    branches = phases["total"]["Bc"] > 0  # a run with --branch-sim=yes
    print("| phase | instructions | loads | stores | L1 misses (load + store) |"
          " last-level misses (load + store) |" + (" branches | mispredicted |" if branches else ""))
    print("|---|---|---|---|---|---|" + ("---|---|" if branches else ""))
    for p in order:
        c = phases.get(p)
        if not c:
            continue
        print(f"| {p} | {c['Ir']:.0f} | {c['Dr']:.0f} | {c['Dw']:.0f} | "
              f"{c['D1mr']:.1f} + {c['D1mw']:.1f} | {c['DLmr']:.2f} + {c['DLmw']:.2f} |"
              + (f" {c['Bc'] + c['Bi']:.0f} | {c['Bcm'] + c['Bim']:.2f} |" if branches else ""))
    print()
    print(f"| instructions | phase | function (the {top} costliest) |")
    print("|---|---|---|")
    for fn, c in sorted(diff.items(), key=lambda kv: -kv[1]["Ir"])[:top]:
        print(f"| {c['Ir']:.1f} | {phase_of(fn)} | {fn[:110]} |")


if __name__ == "__main__":
    main()
