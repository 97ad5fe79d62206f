#!/usr/bin/python3
"""Static beds of about 10k, 40k and 160k particles from the peers' settled bed (84 460 spheres,
LAMMPS data layout) for the scaling benchmark: the first two keep the particles below a height z
(the bed is uniform along the axis), the third is the bed followed by a copy shifted by L = 0.15 m
along the axis (run it with geometry.0.z_max=0.3).

usage: make_scaling_beds.py BED_STATIC.data OUT_DIR   ->  OUT_DIR/bed_{10k,40k,160k}.data
"""
import os
import sys


def read(path):
    atoms, vel, sec = [], {}, None
    for line in open(path):
        t = line.split()
        if not t:
            continue
        if t[0][0].isalpha():
            sec = t[0]
            continue
        if sec == "Atoms":
            atoms.append(t)
        elif sec == "Velocities":
            vel[t[0]] = t
    return atoms, vel


def write(path, rows):
    with open(path + ".part", "w") as f:
        f.write(f"gmix scaling bed\n\n{len(rows)} atoms\n1 atom types\n\nAtoms\n\n")
        for k, (a, _) in enumerate(rows):
            f.write(" ".join([str(k + 1)] + a[1:7]) + " 0 0 0\n")
        f.write("\nVelocities\n\n")
        for k, (_, v) in enumerate(rows):
            f.write(" ".join([str(k + 1)] + (v[1:7] if v else ["0"] * 6)) + "\n")
    os.replace(path + ".part", path)


def main(src, out):
    atoms, vel = read(src)
    rows = sorted(((a, vel.get(a[0])) for a in atoms), key=lambda r: float(r[0][6]))
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "bed_10k.data"), rows[:10000])
    write(os.path.join(out, "bed_40k.data"), rows[:40000])
    shifted = [(a[:6] + [repr(float(a[6]) + 0.15)] + a[7:], v) for a, v in rows]
    write(os.path.join(out, "bed_160k.data"), rows + shifted[: 160000 - len(rows)])
    print(f"wrote bed_10k, bed_40k, bed_160k ({160000} particles) in {out}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
