#!/usr/bin/env python3
"""Writes a closed drum (a cylinder about z with both end walls) as an ASCII STL.

usage: make_drum_stl.py OUT.stl [--radius 0.04] [--length 0.012] [--segments 96]
                         [--edge E] [--mm]

The side is a prism of SEGMENTS facets whose vertices lie on the circle of RADIUS (m), the end
walls are fans of triangles about the axis at z = 0 and z = LENGTH; normals point out of the
drum. With --edge E (m) the triangles are well shaped instead, edges of about E: the side is
split along its length as well, the end walls are rings of triangles, and SEGMENTS is set by E.
--mm writes millimetres (load it with scale: 0.001).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
import gmix  # noqa: E402


def circle(r, m, z):
    return [(r * math.cos(2 * math.pi * k / m), r * math.sin(2 * math.pi * k / m), z)
            for k in range(m)]


def zip_rings(inner, outer, up):
    """Triangles between two closed rings (inner may be a single point), oriented so that
    their normals point along +z when up, else -z."""
    tris = []
    i = o = 0
    ni, no = len(inner), len(outer)
    while i < ni or o < no:
        # advance on the ring whose next vertex comes first in angle
        if o < no and (i >= ni or (o + 1) / no <= (i + 1) / ni):
            t = (inner[i % ni], outer[o % no], outer[(o + 1) % no])
            o += 1
        else:
            t = (inner[i % ni], outer[o % no], inner[(i + 1) % ni])
            i += 1
        if ni == 1 and t[0] == t[2]:
            continue
        tris.append(t if up else (t[0], t[2], t[1]))
    return tris


def well_shaped(R, L, edge):
    n = max(3, round(2 * math.pi * R / edge))
    nz = max(1, round(L / edge))
    tris = []
    rings = [circle(R, n, L * j / nz) for j in range(nz + 1)]
    for j in range(nz):
        lo, hi = rings[j], rings[j + 1]
        for k in range(n):
            a, b, c, d = lo[k], lo[(k + 1) % n], hi[(k + 1) % n], hi[k]
            tris.append((a, b, c))
            tris.append((a, c, d))
    nr = max(1, round(R / edge))
    for z, up in ((0.0, False), (L, True)):
        prev = [(0.0, 0.0, z)]
        for j in range(1, nr + 1):
            ring = circle(R, n, z) if j == nr else circle(R * j / nr, max(6, round(n * j / nr)), z)
            tris += zip_rings(prev, ring, up)
            prev = ring
    return tris


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--radius", type=float, default=0.04)
    ap.add_argument("--length", type=float, default=0.012)
    ap.add_argument("--segments", type=int, default=96)
    ap.add_argument("--edge", type=float, default=0.0)
    ap.add_argument("--mm", action="store_true")
    a = ap.parse_args()
    if a.radius <= 0 or a.length <= 0 or a.segments < 3 or a.edge < 0:
        ap.error("--radius and --length must be > 0, --segments >= 3, --edge >= 0")
    f = 1000.0 if a.mm else 1.0
    R, L, n = a.radius * f, a.length * f, a.segments
    if a.edge > 0:
        tris = well_shaped(R, L, a.edge * f)
        gmix.write_stl(a.out, tris, "drum", digits=12)
        print(f"wrote {a.out}: {len(tris)} triangles (R = {a.radius} m, L = {a.length} m, "
              f"edges of about {a.edge} m)")
        return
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
