"""Writing triangle surfaces as ASCII STL (for the mesh geometry)."""
import math


def write_stl(path, triangles, name="gmix", digits=17):
    """Write triangles ((x, y, z) x 3 each, counter-clockwise seen from outside) to path; the
    facet normals are computed from the vertex order; vertices get `digits` significant digits."""
    with open(path, "w") as o:
        o.write(f"solid {name}\n")
        for t in triangles:
            u = [t[1][i] - t[0][i] for i in range(3)]
            v = [t[2][i] - t[0][i] for i in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            s = math.sqrt(sum(c * c for c in n))
            o.write(f" facet normal {n[0] / s:.9g} {n[1] / s:.9g} {n[2] / s:.9g}\n  outer loop\n")
            for p in t:
                o.write("   vertex " + " ".join(f"{c:.{digits}g}" for c in p) + "\n")
            o.write("  endloop\n endfacet\n")
        o.write(f"endsolid {name}\n")
