"""H5MD trajectories written by gmix's h5md_writer (/particles/<group>, /geometry, /parameters)."""
import h5py
import numpy as np

from .results import attr


class Trajectory:
    """Frames of a trajectory. The file stays open; use it in a with-block or call close()."""

    def __init__(self, path, group=None):
        self.path = str(path)
        self.file = h5py.File(self.path, "r")
        groups = list(self.file.get("particles", {}))
        if not groups:
            raise ValueError(f"{self.path}: no /particles group (not a gmix trajectory)")
        self.group = group or ("all" if "all" in groups else groups[0])
        self.particles = self.file["particles"][self.group]
        self.times = np.asarray(self.particles["position/time"])
        self.steps = np.asarray(self.particles["position/step"])
        self.fields = [k for k in self.particles if "value" in self.particles[k]]
        self.mass = np.asarray(self.particles["mass"]) if "mass" in self.particles else None
        par = self.file.get("parameters")
        self.dt = float(attr(par, "dt")) if par is not None and "dt" in par.attrs else None
        names = attr(par, "species_names", "") if par is not None else ""
        self.species_names = [s for s in names.split("\n") if s]
        self.geometries = list(self.file.get("geometry", {}))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        self.file.close()

    def __len__(self):
        return len(self.times)

    def unit(self, field):
        """The unit of a field ('' when none, e.g. id or species)."""
        return attr(self.particles[f"{field}/value"], "unit", "") or ""

    def index(self, t):
        """The frame nearest to time t (s)."""
        return int(np.argmin(np.abs(self.times - t)))

    def rows(self, field, k):
        """One field of frame k, every row (rows of particles not yet inserted hold NaN / -1)."""
        return np.asarray(self.particles[f"{field}/value"][k])

    def frame(self, k, fields=None):
        """The particles that exist in frame k: {field: array} plus 'mass' when stored and
        't', 'step'."""
        k = range(len(self.times))[k]
        ids = self.rows("id", k)
        keep = ids >= 0
        out = {"t": float(self.times[k]), "step": int(self.steps[k])}
        for f in fields or self.fields:
            out[f] = self.rows(f, k)[keep]
        if self.mass is not None:
            out["mass"] = self.mass[keep]
        return out

    def surface(self, name, k):
        """(vertices at frame k, triangles) of a geometry's surface mesh."""
        g = self.file["geometry"][name]
        v = g["vertices/value"]
        return np.asarray(v[min(k, v.shape[0] - 1)]), np.asarray(g["triangles"])

    def __repr__(self):
        return (f"Trajectory({self.path!r}, {len(self)} frames, fields={self.fields}, "
                f"geometries={self.geometries})")
