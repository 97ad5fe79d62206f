#!/usr/bin/env python3
"""Writes a closed drum (a cylinder about z with both end walls) as an ASCII STL.

usage: make_drum_stl.py OUT.stl [--radius 0.04] [--length 0.012] [--segments 96] [--mm]

The side is a prism of SEGMENTS facets whose vertices lie on the circle of RADIUS (m), the end
walls are fans of triangles about the axis at z = 0 and z = LENGTH; normals point out of the
drum. --mm writes millimetres (load it with scale: 0.001).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
import gmix  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--radius", type=float, default=0.04)
    ap.add_argument("--length", type=float, default=0.012)
    ap.add_argument("--segments", type=int, default=96)
    ap.add_argument("--mm", action="store_true")
    a = ap.parse_args()
    if a.radius <= 0 or a.length <= 0 or a.segments < 3:
        ap.error("--radius and --length must be > 0 and --segments >= 3")
    f = 1000.0 if a.mm else 1.0
    R, L, n = a.radius * f, a.length * f, a.segments
    ring = [(R * math.cos(2 * math.pi * k / n), R * math.sin(2 * math.pi * k / n))
            for k in range(n)]
    tris = []
    for k in range(n):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % n]
        # side, outward: counter-clockwise seen from outside
        tris.append(((x0, y0, 0), (x1, y1, 0), (x1, y1, L)))
        tris.append(((x0, y0, 0), (x1, y1, L), (x0, y0, L)))
        tris.append(((0, 0, 0), (x1, y1, 0), (x0, y0, 0)))  # z = 0 wall, normal -z
        tris.append(((0, 0, L), (x0, y0, L), (x1, y1, L)))  # z = L wall, normal +z
    gmix.write_stl(a.out, tris, "drum", digits=12)
    print(f"wrote {a.out}: {len(tris)} triangles (R = {a.radius} m, L = {a.length} m)")


if __name__ == "__main__":
    main()
