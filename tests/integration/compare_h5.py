#!/usr/bin/python3
"""Compare two HDF5 files bitwise: every dataset and attribute under the given groups.

usage: compare_h5.py A.h5 B.h5 [--only GROUP]... [--skip PATH or PATH@ATTRIBUTE]...
Exits 1 naming the first differences (NaN equals NaN; values must be identical, not close).
"""
import sys

import h5py
import numpy as np


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    if a.dtype.kind in "fiu":
        return a.dtype == b.dtype and a.tobytes() == b.tobytes()  # bitwise
    return bool(np.array_equal(a, b))


def main(argv):
    files = [a for a in argv if not a.startswith("--")]
    only, skip = [], []
    it = iter(range(len(argv)))
    for k in it:
        if argv[k] == "--only":
            only.append(argv[k + 1])
            next(it)
        elif argv[k] == "--skip":
            skip.append(argv[k + 1])
            next(it)
    files = [f for f in files if f not in only and f not in skip]
    if len(files) != 2:
        print(__doc__)
        return 2
    fa, fb = h5py.File(files[0], "r"), h5py.File(files[1], "r")
    items = {}

    def collect(f, tag):
        def visit(name, obj):
            path = "/" + name
            if any(path == s or path.startswith(s + "/") for s in skip):
                return
            if only and not any(path == o or path.startswith(o + "/") or o.startswith(path + "/")
                                for o in only):
                return
            if only and not any(path == o or path.startswith(o + "/") for o in only):
                return
            if isinstance(obj, h5py.Dataset):
                items.setdefault(path, {})[tag] = obj[()]
            for k, v in obj.attrs.items():
                if path + "@" + k not in skip:
                    items.setdefault(path + "@" + k, {})[tag] = v
        f.visititems(visit)

    collect(fa, "a")
    collect(fb, "b")
    bad = []
    for path in sorted(items):
        d = items[path]
        if "a" not in d or "b" not in d:
            bad.append(f"{path}: only in {'A' if 'a' in d else 'B'}")
        elif not same(d["a"], d["b"]):
            bad.append(f"{path}: differs")
    n = len(items)
    if bad:
        print(f"compare_h5: {len(bad)} of {n} items differ between {files[0]} and {files[1]}:")
        for b in bad[:20]:
            print("  " + b)
        return 1
    if n == 0:
        print("compare_h5: nothing compared (check --only)")
        return 1
    print(f"compare_h5: {n} datasets and attributes identical")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
