#!/usr/bin/env python3
"""A weak-scaling model of a distributed gmix run, from the quantities measured on this machine.

Prints markdown tables (docs/performance.md, "Beyond one node: a model"). Every input is either
measured here (the peers' stirred bed, 84 460 spheres, one case over 2 processes against 2 threads,
2026-12-22) or an assumption about the cluster, named as such. Usage:
    python3 docs/results/weak_scaling.py
"""
import math

# --- measured on this machine (docs/performance.md, "One case over two processes") ---------
C1 = 230e-9            # s per particle-step, one core (fused pass, 1 thread: 4.35e6 particle-steps/s)
N_BENCH = 84460        # particles of the measured scene
D_MEAN = 2.00e-3       # m, mean diameter of its spheres (from the data file)
PHI = 0.58             # solid fraction of the bed (the spun bed; the HSBR packing calibration gives 0.57)
V_SOLID = 4.865e-4     # m^3, the spheres' volume (from the data file)
GHOSTS_PER_SIDE = 2228 # ghosts per process with 2 processes (4 457 in all)
L_AXIS = 0.15          # m, the vessel length the one cut crosses (the bed's longest extent)
DUP_PAIRS = 1584       # touching pairs evaluated on two processes, per step
PAIRS = 99906          # touching pairs, per step
ROW_BYTES_GHOST = 72   # bytes per ghost per step (x, v, omega)
COLLECTIVES = 8        # collectives per step (refresh, overlap record, rebuild vote, stop)
REBUILD_EXCESS = 43e-3 # s per full rebuild with 42 230 owned rows per process (2.20 s against 1.08 s, 26 rebuilds)
REBUILD_ROWS = 42230
STEPS_PER_REBUILD = 400 / 26

# --- assumed for a cluster (InfiniBand HDR class; not measured here) -------------------------
ALPHA_P2P = 1.5e-6     # s, latency of one point-to-point message between nodes
BETA = 10e9            # B/s, bandwidth per process for the exchange
ALPHA_STAGE = 2.0e-6   # s, per stage of a tree collective (log2 P stages)
ALPHA_A2A = 0.4e-6     # s per partner of an all-to-all with empty counts (the partners are all visited)

n = N_BENCH / (V_SOLID / PHI)                       # particles per m^3
area = (V_SOLID / PHI) / L_AXIS                      # m^2, the cross-section the cut lies in
delta = GHOSTS_PER_SIDE / (area * n)                 # m, the effective ghost layer
w_ghost = (DUP_PAIRS / (2 * GHOSTS_PER_SIDE)) / (PAIRS / N_BENCH)   # a ghost's work / an owned particle's
row_rebuild = REBUILD_EXCESS / REBUILD_ROWS          # s per row packed and moved at a rebuild


def ghosts(m):
    """Ghosts of an interior cube holding m owned particles (the shell of thickness delta)."""
    side = (m / n) ** (1 / 3)
    return n * ((side + 2 * delta) ** 3 - side ** 3)


def step_time(N, P, variant, g=None):
    m = N / P
    g = ghosts(m) if g is None else g
    compute = C1 * (m + w_ghost * g)
    stages = math.log2(P)
    if variant == "built":      # as built today: an all-to-all refresh, every owned row repacked
        refresh = ALPHA_A2A * (P - 1) + ALPHA_P2P + ROW_BYTES_GHOST * g / BETA
        rebuild = row_rebuild * m / STEPS_PER_REBUILD
    else:                       # neighbour-only exchange (<= 26 partners), rows that stay not moved
        refresh = ALPHA_P2P * min(26, P - 1) + ROW_BYTES_GHOST * g / BETA
        rebuild = row_rebuild * g / STEPS_PER_REBUILD
    collectives = (COLLECTIVES - 1) * ALPHA_STAGE * stages
    total = compute + refresh + rebuild + collectives
    return m, g, compute, refresh, rebuild, collectives, total


def table(variant):
    print(f"\n{variant}: | particles | processes | per process | ghosts / owned | compute | refresh |"
          " rebuild moves | collectives | step | efficiency | particle-steps/s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for N in (1e6, 3e6, 1e7):
        for P in (16, 64, 128, 512):
            m, g, c, r, b, k, t = step_time(N, P, variant)
            eff = C1 * m / t
            print(f"| {N:.0e} | {P} | {m:.0f} | {g / m:.2f} | {c * 1e3:.3f} ms | {r * 1e3:.3f} ms |"
                  f" {b * 1e3:.3f} ms | {k * 1e3:.3f} ms | {t * 1e3:.3f} ms | {eff:.2f} | {N / t:.2e} |")


def lab_hsbr():
    """The lab HSBR at size scale 1: the scale-3 particle counts times 3^3, dt of scale 5 / 5."""
    print("\nlab HSBR, size scale 1, 33 s (3 s filling and spin-up, 30 s production), dt 4.1e-6 s:")
    print("| fill | particles | particle-steps | core-hours (one core, no overhead) | 128 processes | 512 processes |")
    print("|---|---|---|---|---|---|")
    steps = 33.0 / 4.1e-6
    for fill, n3 in (("40 %", 112313), ("70 %", 196000)):
        N = n3 * 27
        ps = N * steps
        row = [fill, f"{N:.2e}", f"{ps:.1e}", f"{ps * C1 / 3600:.0f}"]
        for P in (128, 512):
            t = step_time(N, P, "kept")[-1]
            eff = C1 * N / P / t
            row.append(f"{steps * t / 3600:.1f} h wall (efficiency {eff:.2f})")
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    print(f"derived: {n:.3e} particles/m^3 ({n * D_MEAN ** 3:.2f} per mean diameter cubed),"
          f" ghost layer {delta * 1e3:.2f} mm = {delta / D_MEAN:.2f} mean diameters,"
          f" a ghost's work {w_ghost:.2f} of an owned particle's, {row_rebuild * 1e6:.2f} us per row moved")
    # one node: shared memory, no network: the latencies a tenth, the copy at ~5 GB/s
    m, g, c, r, b, k, t = step_time(N_BENCH, 2, "built", g=GHOSTS_PER_SIDE)
    print(f"check at the measured point (2 processes, one node): model {N_BENCH / t:.2e} particle-steps/s"
          " (a slab, not a cube: ghosts taken as measured)")
    table("built")
    table("kept")
    lab_hsbr()
