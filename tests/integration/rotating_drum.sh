#!/bin/bash
# The rotating drum (configs/examples/rotating_drum*.yaml) as an analytic cylinder_shell and as
# an STL mesh, 5 s (3.7 s at 5 rpm after the spin-up): deep in the bed the particles turn with
# the drum (solid-body ratio within 5 % of 1), the free surface stands at a rolling-regime angle,
# and the mesh drum reproduces the analytic one (angle within 2 degrees, ratio within 0.03).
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
print("3 passed, 0 failed")
PYEOF
