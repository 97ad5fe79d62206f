#!/usr/bin/python3
"""Checks a gmix trajectory (H5MD) and its XDMF sidecar without ParaView.

usage: check_trajectory.py TRAJECTORY.h5 TRAJECTORY.xdmf [RESULTS.h5]

- H5MD: /h5md version 1.1 and creator; every element of /particles/<group> has step, time and
  value with the same number of frames, and the same times as position;
- geometry: /geometry/<name>/{triangles, vertices/{step,time,value}} with the frames of position;
- XDMF: every HDF DataItem names an existing dataset of the declared shape and number type,
  every hyperslab lies inside it, one grid per frame with the frame's time, and the point count
  equals the rows;
- with RESULTS.h5: the last frame equals the run's final state (/final/position by /final/id).
Prints 'N passed, 0 failed' or the first failure, and exits non-zero on failure.
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

checks = 0


def ok(cond, what):
    global checks
    if not cond:
        sys.exit(f"check_trajectory: FAILED: {what}")
    checks += 1


def main(h5, xdmf, results=None):
    with h5py.File(h5, "r") as f:
        ok(list(f["h5md"].attrs["version"]) == [1, 1], "/h5md version is [1, 1]")
        ok("name" in f["h5md/creator"].attrs, "/h5md/creator has a name")
        groups = list(f["particles"].keys())
        ok(len(groups) >= 1, "a particle group exists")
        g = f["particles"][groups[0]]
        t = np.asarray(g["position/time"])
        rows = g["position/value"].shape[1]
        if "mass" in g:
            ok(g["mass"].shape == (rows,), "mass: one value per row")
        for name, el in g.items():
            if name == "box" or not isinstance(el, h5py.Group):
                continue
            for k in ("step", "time", "value"):
                ok(k in el, f"{name}/{k} exists")
            ok(el["value"].shape[0] == len(t) == el["step"].shape[0], f"{name}: frames agree")
            ok(np.array_equal(np.asarray(el["time"]), t), f"{name}: times equal position's")
            ok(el["value"].shape[1] == rows, f"{name}: rows agree")
        root = ET.parse(xdmf).getroot()
        frames = root.findall("./Domain/Grid/Grid")
        ok(len(frames) == len(t), f"one XDMF grid per frame ({len(frames)} vs {len(t)})")
        base = os.path.dirname(os.path.abspath(xdmf))
        geo = f["geometry"] if "geometry" in f else {}
        for k, fr in enumerate(frames):
            ok(abs(float(fr.find("Time").get("Value")) - t[k]) <= 1e-9 * max(1.0, abs(t[k])),
               f"grid {k} time")
            if fr.get("GridType") == "Collection":  # particles + one triangle grid per geometry
                parts = [x for x in fr.findall("Grid") if x.get("Name") == "particles"]
                ok(len(parts) == 1, f"frame {k}: one particle grid")
                surf = [x for x in fr.findall("Grid") if x.get("Name") != "particles"]
                ok(sorted(x.get("Name") for x in surf) == sorted(geo.keys()),
                   f"frame {k}: a surface grid per /geometry group")
                for sg in surf:
                    tri = geo[sg.get("Name")]["triangles"]
                    ok(int(sg.find("Topology").get("NumberOfElements")) == tri.shape[0],
                       f"frame {k} {sg.get('Name')}: triangle count")
                    ok(tri[()].min() >= 0 and tri[()].max() <
                       geo[sg.get("Name")]["vertices/value"].shape[1], "triangle indices valid")
                gr = parts[0]
            else:
                gr = fr
            ok(int(gr.find("Topology").get("NumberOfElements")) == rows, f"grid {k} point count")
            for item in fr.iter("DataItem"):
                if item.get("Format") == "HDF":
                    fname, path = item.text.strip().split(":", 1)
                    ok(os.path.exists(os.path.join(base, fname)), f"{fname} exists next to the XDMF")
                    ds = f[path]
                    dims = tuple(int(v) for v in item.get("Dimensions").split())
                    ok(dims == ds.shape, f"{path}: declared {dims} == stored {ds.shape}")
                    kind = "i" if item.get("NumberType") == "Int" else "f"
                    ok(ds.dtype.kind == kind and ds.dtype.itemsize == int(item.get("Precision")),
                       f"{path}: number type")
            for slab in fr.iter("DataItem"):
                if slab.get("ItemType") != "HyperSlab":
                    continue
                sel, src = list(slab)
                ds = f[src.text.strip().split(":", 1)[1]]
                v = np.array([int(x) for x in sel.text.split()]).reshape(3, -1)
                start, stride, count = v
                ok(np.all(start + (count - 1) * stride < np.array(ds.shape)), "slab inside")
                ok(tuple(int(x) for x in slab.get("Dimensions").split()) == tuple(count[1:]),
                   "slab dimensions are the count without the frame axis")
        for name, gg in geo.items() if geo else []:
            ok(gg["vertices/value"].shape[0] == len(t) and
               np.array_equal(np.asarray(gg["vertices/time"]), t), f"geometry {name}: frames")
        if results:
            with h5py.File(results, "r") as r:
                ids = np.asarray(r["final/id"])
                pos = np.asarray(r["final/position"])
                last = np.asarray(g["position/value"][-1])
                idr = np.asarray(g["id/value"][-1]) if "id" in g else np.arange(rows)
                row = {int(i): k for k, i in enumerate(idr) if i >= 0}
                ok(len(row) == len(ids), "every particle has a row in the last frame")
                ok(np.array_equal(last[[row[int(i)] for i in ids]], pos),
                   "last frame == final state of results.h5 (bitwise)")
    print(f"{checks} passed, 0 failed")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(*sys.argv[1:])
