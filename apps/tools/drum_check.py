#!/usr/bin/env python3
"""Solid-body rotation and dynamic angle of repose of a rotating drum, from its trajectory.

usage: drum_check.py TRAJECTORY.h5 --radius R --rpm N [--from T] [--ratio LO,HI]
                     [--angle LO,HI] [--json OUT]
       drum_check.py 'DUMP_GLOB' --liggghts-dt DT --radius R --rpm N ...
                     (LIGGGHTS custom dumps with id x y z vx vy vz radius mass; t = step x DT)

For every frame at t >= T (s) (the drum at its constant speed N rev/min about +z, axis through
x = y = 0, gravity -y):
- solid-body ratio: the mean azimuthal velocity of the particles deep in the bed (r > 0.7 R,
  within 40 degrees of the direction of the bed's centroid, i.e. below the middle of the free
  surface and away from where the flowing layer lands) over omega r, mass-weighted; 1 = the bed
  turns with the drum; and the mean radial velocity there over omega R (0 for a solid body);
- dynamic angle of repose: the inclination of the free surface from the mass centroid of the
  bed's cross-section (c_x, c_y): for a bed whose surface is a plane chord the centroid lies on
  the chord's perpendicular through the axis, so the surface angle is atan(c_x / -c_y).
Prints the mean and standard deviation over the frames; --ratio / --angle (degrees) make it a
check (exit 1 outside the range). --json writes the numbers.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
import gmix  # noqa: E402


def gmix_frames(path):
    with gmix.Trajectory(path) as tr:
        for k in range(len(tr.times)):
            fr = tr.frame(k, ["position", "velocity"])
            yield float(tr.times[k]), fr["position"], fr["velocity"], fr["mass"]


def liggghts_frames(pattern, dt):
    """LIGGGHTS/LAMMPS custom dumps (one frame per file or several), sorted by time step."""
    import glob
    found = []
    for path in sorted(glob.glob(pattern)):
        with open(path) as f:
            lines = f.read().split("\n")
        i = 0
        while i < len(lines):
            if lines[i].startswith("ITEM: TIMESTEP"):
                step = int(lines[i + 1])
                n = int(lines[i + 3])
                cols = lines[i + 8].split()[2:]
                rows = np.array([[float(w) for w in ln.split()] for ln in lines[i + 9:i + 9 + n]])
                c = {name: rows[:, j] for j, name in enumerate(cols)}
                x = np.column_stack([c["x"], c["y"], c["z"]])
                v = np.column_stack([c["vx"], c["vy"], c["vz"]])
                found.append((step * dt, x, v, c["mass"]))
                i += 9 + n
            else:
                i += 1
    if not found:
        sys.exit(f"drum_check: no LIGGGHTS dump frames in '{pattern}'")
    return sorted(found, key=lambda fr: fr[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trajectory")
    ap.add_argument("--radius", type=float, required=True, help="drum radius (m)")
    ap.add_argument("--rpm", type=float, required=True, help="constant drum speed (rev/min)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0, help="first time (s)")
    ap.add_argument("--ratio", help="LO,HI: required range of the solid-body ratio")
    ap.add_argument("--angle", help="LO,HI: required range of the angle of repose (degrees)")
    ap.add_argument("--json", help="write the numbers to this file")
    ap.add_argument("--liggghts-dt", type=float,
                    help="read LIGGGHTS custom dump files (the trajectory argument is a glob) "
                         "written every so many steps of this dt (s)")
    a = ap.parse_args()
    w = a.rpm * 2 * math.pi / 60
    if w <= 0 or a.radius <= 0:
        ap.error("--rpm and --radius must be > 0")
    ratio, radial, angle, used = [], [], [], []
    frames = liggghts_frames(a.trajectory, a.liggghts_dt) if a.liggghts_dt else \
        gmix_frames(a.trajectory)
    for t, x, v, m in frames:
        if t < a.t_from:
            continue
        r = np.hypot(x[:, 0], x[:, 1])
        vt = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / r
        vr = (x[:, 0] * v[:, 0] + x[:, 1] * v[:, 1]) / r
        cx, cy = np.sum(m * x[:, 0]) / m.sum(), np.sum(m * x[:, 1]) / m.sum()
        c = math.hypot(cx, cy)
        # deep in the bed: the outer 30 % of the radius within 40 degrees of the centroid
        deep = (r > 0.7 * a.radius) & ((x[:, 0] * cx + x[:, 1] * cy) > r * c * math.cos(
            math.radians(40)))
        if deep.sum() < 5:
            continue
        mb = m[deep]
        ratio.append(np.sum(mb * vt[deep]) / np.sum(mb * w * r[deep]))
        radial.append(np.sum(mb * vr[deep]) / (np.sum(mb) * w * a.radius))
        angle.append(math.degrees(math.atan2(cx, -cy)))
        used.append(float(t))
    if not used:
        sys.exit(f"drum_check: no frame at t >= {a.t_from} s with particles deep in the bed")
    res = {"frames": len(used), "t_first": used[0], "t_last": used[-1],
           "solid_body_ratio": float(np.mean(ratio)), "solid_body_ratio_std": float(np.std(ratio)),
           "radial_velocity_ratio": float(np.mean(radial)),
           "angle_of_repose_deg": float(np.mean(angle)),
           "angle_of_repose_std_deg": float(np.std(angle))}
    print(f"drum_check {a.trajectory}: {res['frames']} frames, t = {used[0]:.3g}..{used[-1]:.3g} s")
    print(f"  solid-body ratio   {res['solid_body_ratio']:.4f} +- {res['solid_body_ratio_std']:.4f}"
          f"  (radial {res['radial_velocity_ratio']:+.4f})")
    print(f"  angle of repose    {res['angle_of_repose_deg']:.2f} +- "
          f"{res['angle_of_repose_std_deg']:.2f} deg")
    if a.json:
        with open(a.json, "w") as o:
            json.dump(res, o, indent=1)
    bad = []
    for key, rng in (("solid_body_ratio", a.ratio), ("angle_of_repose_deg", a.angle)):
        if rng:
            lo, hi = (float(s) for s in rng.split(","))
            if not lo <= res[key] <= hi:
                bad.append(f"{key} = {res[key]:.4g} outside [{lo}, {hi}]")
    if bad:
        sys.exit("drum_check: FAILED: " + "; ".join(bad))
    print("drum_check: passed" if (a.ratio or a.angle) else "", end="\n" if (a.ratio or a.angle) else "")


if __name__ == "__main__":
    main()
