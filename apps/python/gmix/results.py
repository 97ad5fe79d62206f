"""results.h5 of gmix run / gmix analyze: /run, /final, /observers/<name>."""
import re

import h5py
import numpy as np


def attr(obj, key, default=None):
    """An HDF5 attribute as a Python value: bytes decoded, one-element arrays unwrapped."""
    v = obj.attrs.get(key, default)
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.size == 1:
        return v.item()
    return v


def num(obj, key):
    """An attribute as a float (NaN when absent or not a number)."""
    v = attr(obj, key)
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def parse_units(text):
    """An observer's 'units' attribute as {column: unit}. Columns sharing a unit are listed
    before it: 't: s since t_label; M, sigma2, f: -' -> {'t': 's', 'M': '-', 'sigma2': '-',
    'f': '-'}; remarks in parentheses and after 'since' are dropped."""
    out, pending = {}, []
    for part in re.split(r"[;,]", text or ""):
        if ":" not in part:
            if part.strip():
                pending.append(part.strip())
            continue
        k, v = part.split(":", 1)
        unit = v.split("(")[0].split(" since ")[0].strip()
        for name in pending + [k.strip()]:
            out[name] = unit
        pending = []
    return out


class Observer:
    """One observer's output: its table columns and datasets (as arrays), attributes and units;
    sub-groups (a fit, a histogram) are Observers too, in .groups, and their datasets are also
    reachable by path (obs["histogram/edges"])."""

    def __init__(self, name, group):
        self.name = name
        self.model = attr(group, "model", "")
        self.attrs = {k: attr(group, k) for k in group.attrs}
        self.units = parse_units(self.attrs.get("units", ""))
        self.data, self.groups = {}, {}
        for k, item in group.items():
            if isinstance(item, h5py.Dataset):
                self.data[k] = np.asarray(item)
            else:
                sub = Observer(k, item)
                self.groups[k] = sub
                self.data.update({f"{k}/{p}": v for p, v in sub.data.items()})

    def __getitem__(self, key):
        return self.data[key]

    def __contains__(self, key):
        return key in self.data

    def columns(self):
        """The table's columns in order (from the 'columns' attribute), or every dataset."""
        cols = self.attrs.get("columns")
        return cols.split(",") if cols else list(self.data)

    def attr(self, key, default=None):
        return self.attrs.get(key, default)

    def num(self, key):
        v = self.attrs.get(key)
        try:
            return float(v)
        except (TypeError, ValueError):
            return float("nan")

    def unit(self, key):
        """The unit of a column ('' when the file does not give one)."""
        return self.units.get(key, "")

    def __repr__(self):
        return f"Observer({self.name!r}, model={self.model!r}, columns={self.columns()})"


class Results:
    """A results.h5: run attributes, the final state and every observer, read at once."""

    def __init__(self, path):
        self.path = str(path)
        with h5py.File(self.path, "r") as f:
            self.run = {k: attr(f["run"], k) for k in f["run"].attrs} if "run" in f else {}
            self.final = ({k: np.asarray(v) for k, v in f["final"].items()
                           if isinstance(v, h5py.Dataset)} if "final" in f else {})
            self.observers = {n: Observer(n, g) for n, g in f.get("observers", {}).items()}

    def observer(self, name):
        if name not in self.observers:
            raise KeyError(f"{self.path} has no observer '{name}' (it has "
                           f"{', '.join(self.observers) or 'none'})")
        return self.observers[name]

    def by_model(self, model):
        """The observers of one model (e.g. 'lacey'), in file order."""
        return [o for o in self.observers.values() if o.model == model]

    def __repr__(self):
        return f"Results({self.path!r}, observers={list(self.observers)})"
