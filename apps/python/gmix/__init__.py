"""gmix results in Python: run results (results.h5) and trajectories (H5MD) as numpy arrays.

    import gmix
    r = gmix.Results("out/demo/results.h5")
    lacey = r.observer("lacey_axial")        # or r.observers["lacey_axial"]
    t, M = lacey["t"], lacey["M"]             # table columns as arrays
    lacey.unit("t"), lacey.attr("tm")        # 's', the fitted mixing time
    tr = gmix.Trajectory("out/demo/trajectory.h5")
    f = tr.frame(-1)                          # the particles that exist in the last frame
    f["position"], f["radius"], tr.unit("position")

Needs numpy and h5py (Debian: python3-numpy, python3-h5py). All quantities are SI, as written
by gmix; units come from the files (the 'units' attribute of an observer, the 'unit' attribute
of a trajectory dataset).
"""
from .results import Observer, Results, attr, num, parse_units
from .stl import write_stl
from .trajectory import Trajectory

__all__ = ["Results", "Observer", "Trajectory", "attr", "num", "parse_units", "write_stl"]
