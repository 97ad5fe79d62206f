#!/usr/bin/env python3
"""The gmix Python package against the files it reads: short runs of mixing_box.yaml (lacey with
its fit and tables) and trajectory_box.yaml (two trajectories).

usage: python_results.py GMIX SOURCE_DIR WORK_DIR
Checks that Results and Trajectory return exactly what h5py reads from the same datasets, the
units the files state, that a frame holds only the particles that exist, and the error for a
missing observer. Prints 'N passed, 0 failed'.
"""
import os
import subprocess
import sys

import h5py
import numpy as np

gmix_exe, src, work = sys.argv[1:4]
sys.path.insert(0, os.path.join(src, "apps", "python"))
import gmix  # noqa: E402

checks = 0


def ok(cond, what):
    global checks
    if not cond:
        sys.exit(f"python_results: FAILED: {what}")
    checks += 1


out = os.path.join(work, "run")
subprocess.run([gmix_exe, "run", os.path.join(src, "configs/examples/trajectory_box.yaml"),
                "--out", out], check=True, stdout=subprocess.DEVNULL)
mix = os.path.join(work, "mix")
subprocess.run([gmix_exe, "run", os.path.join(src, "configs/examples/mixing_box.yaml"), "--out", mix,
                "--set", "particles.0.count=40", "--set", "particles.1.count=40", "--set",
                "time.end=0.05"], check=True, stdout=subprocess.DEVNULL)
lac = gmix.Results(os.path.join(mix, "results.h5")).by_model("lacey")
ok(len(lac) >= 1, "a lacey observer")
ok("fit" in lac[0].groups and lac[0].groups["fit"].attr("status") is not None,
   "the fit sub-group")
ok(lac[0].unit("t") == "s", f"unit of t: {lac[0].unit('t')!r}")
ok(len(lac[0]["t"]) == len(lac[0]["M"]) > 2, "t and M columns")
for path in (os.path.join(out, "results.h5"), os.path.join(mix, "results.h5")):
    res = gmix.Results(path)
    ok(len(res.observers) >= 1, f"observers read: {list(res.observers)}")
    with h5py.File(path, "r") as f:
        for name, o in res.observers.items():
            g = f["observers"][name]
            ok(o.model == g.attrs["model"].decode(), f"{name}: model")
            g.visititems(lambda k, ds: ok(np.array_equal(o[k], ds[()], equal_nan=True),
                                          f"{name}/{k} equals h5py")
                         if isinstance(ds, h5py.Dataset) else None)
            for col in o.columns():
                ok(col in o, f"{name}: column {col} present")
        ok(np.array_equal(res.final["position"], f["final/position"][()]), "final/position")
try:
    res.observer("no_such_observer")
    ok(False, "a missing observer raises KeyError")
except KeyError as e:
    ok("no_such_observer" in str(e), "the KeyError names the observer")
tr_path = os.path.join(out, "trajectory.h5")
with gmix.Trajectory(tr_path) as tr, h5py.File(tr_path, "r") as f:
    p = f["particles/all"]
    ok(np.array_equal(tr.times, p["position/time"][()]), "times")
    ok(tr.unit("position") == "m" and tr.unit("velocity") == "m s-1", "units from the file")
    for k in (0, len(tr) // 2, -1):
        fr = tr.frame(k)
        ids = p["id/value"][k]
        ok(np.array_equal(fr["position"], p["position/value"][k][ids >= 0]), f"frame {k} position")
        ok(np.array_equal(fr["id"], ids[ids >= 0]), f"frame {k}: only particles that exist")
        ok(len(fr["mass"]) == len(fr["id"]), f"frame {k}: a mass per particle")
    ok(tr.index(tr.times[-1] + 1.0) == len(tr) - 1, "index of a later time is the last frame")
    ok(tr.dt is not None and tr.dt > 0, "dt from /parameters")
print(f"{checks} passed, 0 failed")
