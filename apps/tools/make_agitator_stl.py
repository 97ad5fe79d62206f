#!/usr/bin/env python3
"""Writes the agitator of a gmix config (an hsbr_agitator with a blades: table) as an STL.

usage: make_agitator_stl.py CONFIG.yaml OUT.stl [--geometry NAME] [--shaft-segments 720]

The shaft is an open cylinder of SHAFT_SEGMENTS facets (vertices on the shaft radius) from z = 0
to the agitator's length; each blade is a closed box (12 triangles) from r_in to r_out along
its angle at t = 0, `thickness` wide across it, over its z range: the sharp blades of
hsbr_agitator with blade_edge_radius 0. Load it with the mesh geometry and
motion: {axis: [0, 0, 1], rpm: ...} (metres, scale 1).
"""
import argparse
import math
import os
import sys

import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
import gmix  # noqa: E402


def box(r0, r1, t, z0, z1, a):
    c, s = math.cos(a), math.sin(a)

    def p(u, v, z):
        return (c * u - s * v, s * u + c * v, z)

    k = [p(r1 if q & 1 else r0, (0.5 if q & 2 else -0.5) * t, z1 if q & 4 else z0)
         for q in range(8)]
    # faces as quads of corner indices, outward (counter-clockwise seen from outside)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for q in quads:
        tris.append((k[q[0]], k[q[1]], k[q[2]]))
        tris.append((k[q[0]], k[q[2]], k[q[3]]))
    return tris


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("out")
    ap.add_argument("--geometry", help="the agitator's name (default: the first hsbr_agitator)")
    ap.add_argument("--shaft-segments", type=int, default=720)
    a = ap.parse_args()
    cfg = yaml.safe_load(open(a.config))
    ag = [g for g in cfg.get("geometry", []) if g.get("model") == "hsbr_agitator"
          and (a.geometry is None or g.get("name") == a.geometry)]
    if not ag:
        sys.exit(f"make_agitator_stl: {a.config}: no hsbr_agitator"
                 f"{' named ' + a.geometry if a.geometry else ''} under geometry:")
    g = ag[0]
    if "blades" not in g:
        sys.exit(f"make_agitator_stl: {a.config}: the agitator has no blades: table")
    rs = 0.5 * float(g.get("shaft_diameter", 0.02))
    length = float(g.get("length", 0.15))
    thick = float(g.get("blade_thickness", 0.003))
    n = a.shaft_segments
    tris = []
    ring = [(rs * math.cos(2 * math.pi * k / n), rs * math.sin(2 * math.pi * k / n))
            for k in range(n)]
    for k in range(n):
        p0, p1 = ring[k], ring[(k + 1) % n]
        tris.append(((*p0, 0.0), (*p1, 0.0), (*p1, length)))
        tris.append(((*p0, 0.0), (*p1, length), (*p0, length)))
    for b in g["blades"]:
        z0, z1 = (float(v) for v in b["z"])
        tris += box(float(b.get("r_in", rs)), float(b["r_out"]), float(b.get("thickness", thick)),
                    z0, z1, math.radians(float(b["angle_deg"])))
    gmix.write_stl(a.out, tris, "agitator")
    print(f"wrote {a.out}: shaft of {n} facets and {len(g['blades'])} blades, {len(tris)} triangles")


if __name__ == "__main__":
    main()
