#!/usr/bin/env python3
"""The run table of the paper configs (docs/hsbr.md, "The paper configs run"): each generated
config run unchanged to t_L + 2 s. From a run's folder it keeps a small summary here (per phase
the largest overlap, the deep-contact shares and the mean depth; the particles outside the
vessel in every trajectory frame and at the end; the run's exit and cost); without arguments it
prints the Markdown table of the kept summaries.
usage: table.py [RUN_DIR ...]   (RUN_DIR holds results.h5, trajectory.h5 and resolved.yaml)"""
import json
import math
import pathlib
import sys

here = pathlib.Path(__file__).resolve().parent
R_V, L = 0.067, 0.15


def outside(x):
    """Centres outside the vessel (radius R_V, 0 < z < L); rows not yet inserted are NaN."""
    return int(sum(not (math.hypot(p[0], p[1]) < R_V and 0 < p[2] < L) for p in x
                   if all(math.isfinite(c) for c in p)))


def collect(d):
    import h5py
    d = pathlib.Path(d)
    row = {"run": d.name}
    with h5py.File(d / "results.h5", "r") as f:
        run = f["run"]
        for k in ("particles", "steps", "t_end", "wall_seconds", "max_overlap"):
            row[k] = float(run.attrs[k])
        row["pairs_simd"] = run.attrs.get("pairs_simd", b"").decode()
        row["phases"] = {}
        for ph, g in run["overlap"].items():
            row["phases"][ph] = {k: float(g.attrs[k]) for k in
                                 ("max", "fraction_above", "fraction_deep", "mean_depth",
                                  "t_from", "t_to")}
        row["outside_final"] = outside(f["final/position"][:])
    frames = []
    tr = d / "trajectory.h5"
    if tr.exists():
        with h5py.File(tr, "r") as f:
            pos = f["particles/all/position/value"]
            frames = [outside(pos[k]) for k in range(pos.shape[0])]
    row["outside_frames"] = frames
    (here / f"{d.name}.json").write_text(json.dumps(row, indent=1) + "\n")
    return row


def table():
    rows = [json.loads(p.read_text()) for p in sorted(here.glob("*.json"))]
    print("| config | particles | filling: max, > 0.3 R*, > 0.5 R* | settling: max, > 0.3, > 0.5 "
          "| production: max, > 0.3, > 0.5, mean depth | outside (frames, end) | wall time |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        cells = []
        for ph in ("filling", "settling", "production"):
            p = r["phases"].get(ph)
            if p is None:
                cells.append("–")
                continue
            c = f"{p['max']:.3g} R*, {p['fraction_above']:.2g}, {p['fraction_deep']:.2g}"
            if ph == "production":
                c += f", {p['mean_depth']:.3g} R*"
            cells.append(c)
        out = f"{max(r['outside_frames'], default=0)} in {len(r['outside_frames'])}, " \
              f"{r['outside_final']}"
        print(f"| {r['run']} | {r['particles']:.0f} | {' | '.join(cells)} | {out} | "
              f"{r['wall_seconds'] / 60:.0f} min |")


if __name__ == "__main__":
    for a in sys.argv[1:]:
        collect(a)
    table()
