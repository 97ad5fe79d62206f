#!/bin/bash
# The rotating drum (configs/examples/rotating_drum*.yaml) as an analytic cylinder_shell and as
# an STL mesh, 5 s (3.7 s at 5 rpm after the spin-up): deep in the bed the particles turn with
# the drum (solid-body ratio within 5 % of 1), the free surface stands at a rolling-regime angle,
# and the mesh drum reproduces the analytic one (angle within 2 degrees, ratio within 0.03).
# Then power_draw about an axis off the origin: one sphere resting in the mesh drum moved to
# x = 0.1 m and turning about its own axis there needs no shaft torque (the torque about the
# origin would be 0.1 m x its weight).
# usage: rotating_drum.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 work=$3
py=${GMIX_PYTHON:-/usr/bin/python3}
rm -rf "$work" && mkdir -p "$work"
for c in rotating_drum rotating_drum_mesh; do
    "$gmix" run "$src/configs/examples/$c.yaml" --out "$work/$c" --set time.end=5.0 \
        > "$work/$c.log" 2>&1 || { tail -5 "$work/$c.log"; exit 1; }
    "$py" "$src/apps/tools/drum_check.py" "$work/$c/trajectory.h5" --radius 0.04 --rpm 5 \
        --from 3 --ratio 0.95,1.03 --angle 25,45 --json "$work/$c.json"
done
"$py" - "$work" <<'PYEOF'
import json, sys
a = json.load(open(f"{sys.argv[1]}/rotating_drum.json"))
m = json.load(open(f"{sys.argv[1]}/rotating_drum_mesh.json"))
da = abs(a["angle_of_repose_deg"] - m["angle_of_repose_deg"])
dr = abs(a["solid_body_ratio"] - m["solid_body_ratio"])
print(f"mesh vs analytic drum: angle differs by {da:.2f} deg, solid-body ratio by {dr:.4f}")
if da > 2 or dr > 0.03:
    sys.exit("rotating_drum: FAILED: the mesh drum does not reproduce the analytic one")
PYEOF
cat > "$work/offset_drum.yaml" <<EOF
name: offset_drum
time: {dt: 2.0e-5, end: 1.5}
species:
  - {name: pp, density: 650}
particles:
  - {species: pp, placement: explicit, radius: 0.002, positions: [[0.1, -0.0375, 0.012]]}
contact:
  - {model: hertz, E: 1.0e7, nu: 0.3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.5}
geometry:
  - {model: mesh, name: drum, file: $src/configs/examples/drum.stl, translation: [0.1, 0, 0],
     motion: {axis: [0, 0, 1], point: [0.1, 0, 0], rpm: 5}}
observers:
  - {model: power_draw, interval: 0.01, average_from: 1.0}
EOF
"$gmix" run "$work/offset_drum.yaml" --out "$work/offset_drum" > "$work/offset_drum.log" 2>&1 ||
    { tail -5 "$work/offset_drum.log"; exit 1; }
"$py" - "$work/offset_drum/results.h5" <<'PYEOF'
import math, sys
import h5py
import numpy as np
g = h5py.File(sys.argv[1], "r")["observers/power_draw"]
t, T = g["t"][:], g["shaft_torque"][:]
mg = 650 * 4 / 3 * math.pi * 0.002**3 * 9.81
worst, mean = np.abs(T[t >= 1.0]).max(), abs(g.attrs["mean_shaft_torque"])
print(f"offset drum: shaft torque {mean:.3g} N m on average, up to {worst:.3g} N m after 1 s "
      f"(the sphere rides over the facets); 0.1 m x weight = {0.1 * mg:.3g} N m")
if not (mean < 0.01 * 0.1 * mg and worst < 0.05 * 0.1 * mg):
    sys.exit("rotating_drum: FAILED: power_draw does not take the torque about the drum's axis")
PYEOF
# the translation term of power_draw: a square plate (x = 0, normal +x) pushed at v = 0.1 m/s
# into a free sphere (no gravity, no friction). The plate's velocity is constant, so its work is
# v times the impulse it gives: W = m v v_after, whatever the contact law does in between.
PYTHONPATH="$src/apps/python" "$py" - "$work/plate.stl" <<'PYEOF'
import sys
from gmix import write_stl
a = 0.02
write_stl(sys.argv[1], [((0, -a, -a), (0, a, -a), (0, a, a)), ((0, -a, -a), (0, a, a), (0, -a, a))],
          name="plate")
PYEOF
cat > "$work/piston.yaml" <<EOF
name: piston
time: {dt: 1.0e-6, end: 0.03, v_check: 0.1}
gravity: [0, 0, 0]
species:
  - {name: pp, density: 650}
particles:
  - {species: pp, placement: explicit, radius: 0.002, positions: [[0.0025, 0.003, -0.001]]}
contact:
  - {model: hertz, E: 1.0e7, nu: 0.3, stiffness_scale: 1.0, restitution: 0.5}
geometry:
  - {model: mesh, name: plate, file: $work/plate.stl, motion: {velocity_schedule: {t: [0], vx: [0.1]}}}
observers:
  - {model: power_draw, geometry: plate, every: 1}
EOF
"$gmix" run "$work/piston.yaml" --out "$work/piston" > "$work/piston.log" 2>&1 ||
    { tail -5 "$work/piston.log"; exit 1; }
"$py" - "$work/piston/results.h5" <<'PYEOF'
import math, sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
g = f["observers/power_draw"]
t, P = g["t"][:], g["power"][:]
W = float(np.sum(0.5 * (P[1:] + P[:-1]) * np.diff(t)))
m = 650 * 4 / 3 * math.pi * 0.002**3
vx = float(f["final/velocity"][:].reshape(-1, 3)[0, 0])
expect = m * 0.1 * vx
print(f"piston: plate work {W:.6g} J, m v v_after = {expect:.6g} J (v_after = {vx:.5f} m/s, "
      f"e = {vx / 0.1 - 1:.4f}); relative difference {abs(W / expect - 1):.2g}")
if not (vx > 0.1 and abs(W / expect - 1) < 1e-9):  # Verlet: the impulse is the trapezoid
    sys.exit("rotating_drum: FAILED: power_draw's translation term does not give the plate's work")
print("5 passed, 0 failed")
PYEOF
