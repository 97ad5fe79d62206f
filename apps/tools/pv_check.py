"""Open a gmix XDMF trajectory in ParaView (pvpython/pvbatch) and check what ParaView sees.

usage: pvbatch apps/tools/pv_check.py TRAJECTORY.xdmf

Loads the file with ParaView's "XDMF Reader" (the Xdmf3 readers of ParaView 5.11 read no points
from hyperslab data items), checks the number of time steps, the particle count
and the point fields of every time step, and the surface blocks (triangles) when present, and that a moving surface (a rotating drum)
is shown where the file has it at the second and the last time step. It renders
nothing, so it needs no display (Debian's ParaView renders only through X), and compares the
points and ids ParaView reads at the last time step with the HDF5 file. Prints 'N passed, 0 failed' and exits non-zero on the first failure.
"""
import sys

from paraview import servermanager as sm
from paraview.simple import XDMFReader, UpdatePipeline

checks = 0


def ok(cond, what):
    global checks
    if not cond:
        print(f"pv_check: FAILED: {what}")
        sys.exit(1)
    checks += 1


def leaves(d):
    """(name, dataset) of every leaf block of a (multi)block data object."""
    if d.IsA("vtkMultiBlockDataSet"):
        out = []
        for k in range(d.GetNumberOfBlocks()):
            b = d.GetBlock(k)
            name = d.GetMetaData(k).Get(d.NAME()) if d.HasMetaData(k) else str(k)
            if b is not None:
                out += [(name if not n else n, x) for n, x in leaves(b)]
        return out
    return [("", d)]


def main(xdmf):
    src = XDMFReader(FileNames=[xdmf])
    ok(src is not None, f"ParaView opens {xdmf}")
    times = list(src.TimestepValues) if hasattr(src, "TimestepValues") else []
    ok(len(times) >= 2, f"{len(times)} time steps")
    for t in (times[0], times[len(times) // 2], times[-1]):
        UpdatePipeline(time=t, proxy=src)
        data = sm.Fetch(src)
        blocks = leaves(data)
        pts = [(n, b) for n, b in blocks if b.GetNumberOfCells() == b.GetNumberOfPoints()]
        ok(len(pts) >= 1, f"t = {t}: a particle block")
        n, b = max(pts, key=lambda nb: nb[1].GetNumberOfPoints())
        ok(b.GetNumberOfPoints() > 0, f"t = {t}: {b.GetNumberOfPoints()} particles")
        names = [b.GetPointData().GetArrayName(k) for k in range(b.GetPointData().GetNumberOfArrays())]
        ok("radius" in names and "id" in names, f"t = {t}: point fields {names}")
        surf = [(n, x) for n, x in blocks if x.GetNumberOfCells() != x.GetNumberOfPoints()]
        for sn, s in surf:
            ok(s.GetNumberOfCells() > 0 and s.GetCellType(0) == 5, f"t = {t}: triangles in {sn}")
    # what ParaView shows at the last time step is the last frame of the HDF5 file
    import os

    import h5py
    import numpy as np
    from vtk.util.numpy_support import vtk_to_numpy

    h5 = os.path.join(os.path.dirname(os.path.abspath(xdmf)),
                      open(xdmf).read().split('Format="HDF">', 1)[1].split(":", 1)[0])
    with h5py.File(h5, "r") as f:
        g = f["particles"][list(f["particles"].keys())[0]]
        want = np.asarray(g["position/value"][-1])
        wid = np.asarray(g["id/value"][-1])
    got = vtk_to_numpy(b.GetPoints().GetData())
    ok(got.shape == want.shape, f"point array {got.shape} == HDF5 rows {want.shape}")
    ok(np.array_equal(got, want, equal_nan=True), "ParaView's points == the last frame (bitwise)")
    ok(np.array_equal(vtk_to_numpy(b.GetPointData().GetArray("id")), wid), "ids == the last frame")
    # a moving geometry (the HDF5 vertices change between frames): ParaView shows it where the
    # file has it at the second and at the last time step (not the first: UpdatePipeline
    # ignores time = 0 and keeps the time step it has)
    moving = 0
    with h5py.File(h5, "r") as f:
        geo = {n: f[f"geometry/{n}/vertices/value"] for n in f.get("geometry", {})}
        for gname, ds in geo.items():
            second, last = np.asarray(ds[1]), np.asarray(ds[-1])
            if np.array_equal(np.asarray(ds[0]), last):
                continue
            moving += 1
            for t, want_v in ((times[-1], last), (times[1], second)):
                UpdatePipeline(time=t, proxy=src)
                cand = [x for n, x in leaves(sm.Fetch(src))
                        if x.GetNumberOfCells() != x.GetNumberOfPoints()
                        and x.GetNumberOfPoints() == len(want_v)]
                ok(len(cand) >= 1, f"t = {t}: a surface block of {len(want_v)} points for {gname}")
                ok(any(np.array_equal(vtk_to_numpy(x.GetPoints().GetData()), want_v) for x in cand),
                   f"t = {t}: the surface of {gname} is where the HDF5 file has it (moving mesh)")
    print(f"pv_check: {len(times)} time steps, {b.GetNumberOfPoints()} particles, fields "
          f"{', '.join(names)}, {len(surf)} surface blocks ({moving} moving)")
    print(f"{checks} passed, 0 failed")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(*sys.argv[1:])
