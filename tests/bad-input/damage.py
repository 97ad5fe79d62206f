#!/usr/bin/env python3
"""Damaged copies of a good checkpoint and a good trajectory, for the bad-input catalogue.

Usage: damage.py CHECKPOINT.h5 TRAJECTORY.h5 OUT_DIR
Each file OUT_DIR/<kind>_<what>.h5 is the original with one thing broken, as a disk error, a
foreign tool or a hand edit would break it. gmix must refuse every one with one clear line.
"""
import shutil
import sys

import h5py
import numpy as np

ck, traj, out = sys.argv[1], sys.argv[2], sys.argv[3]


def damaged(src, name, fn):
    dst = f"{out}/{name}.h5"
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as f:
        fn(f)


def replace(f, path, data):
    del f[path]
    f[path] = data


P = "state/particles"
damaged(ck, "ck_missing_x", lambda f: f.__delitem__(f"{P}/x"))
damaged(ck, "ck_short_x", lambda f: replace(f, f"{P}/x", f[f"{P}/x"][:-6]))
damaged(ck, "ck_nan_x", lambda f: f[f"{P}/x"].__setitem__(0, np.nan))
damaged(ck, "ck_negative_radius", lambda f: f[f"{P}/radius"].__setitem__(3, -1e-3))
damaged(ck, "ck_species_range", lambda f: f[f"{P}/species"].__setitem__(0, 7))
damaged(ck, "ck_duplicate_id", lambda f: f[f"{P}/id"].__setitem__(1, f[f"{P}/id"][0]))
damaged(ck, "ck_contact_index", lambda f: f["state/contacts/pp/j"].__setitem__(0, 999999))
damaged(ck, "ck_contact_short", lambda f: replace(f, "state/contacts/pp/i",
                                                  f["state/contacts/pp/i"][:-1]))
damaged(ck, "ck_format", lambda f: replace(f, "state/meta/format", "gmix-checkpoint-999"))
damaged(ck, "ck_no_meta", lambda f: f.__delitem__("state/meta"))
damaged(ck, "ck_text_as_number", lambda f: replace(f, "state/scene/dt", "fast"))
damaged(ck, "ck_no_observers", lambda f: f.__delitem__("state/observers"))

A = "particles/all"
damaged(traj, "traj_no_position", lambda f: f.__delitem__(f"{A}/position"))
damaged(traj, "traj_nan_position",
        lambda f: f[f"{A}/position/value"].__setitem__((1, 0, 0), np.nan))
damaged(traj, "traj_time_backwards",
        lambda f: f[f"{A}/position/time"].__setitem__(2, -1.0))
damaged(traj, "traj_step_overflow",
        lambda f: f[f"{A}/position/step"].__setitem__(0, -(2**63)))
damaged(traj, "traj_short_radius", lambda f: replace(f, f"{A}/radius/value",
                                                     f[f"{A}/radius/value"][:, :-1]))
damaged(traj, "traj_no_particles", lambda f: f.__delitem__("particles"))
damaged(traj, "traj_duplicate_id", lambda f: f[f"{A}/id/value"].__setitem__((3, 1), 0))
damaged(traj, "traj_two_groups", lambda f: f.copy(f"{A}", "particles/large") or
        f.move(f"{A}", "particles/small"))
damaged(traj, "traj_zero_radius", lambda f: f[f"{A}/radius/value"].__setitem__(
    (f[f"{A}/radius/value"].shape[0] - 1, 0), 0.0))
