#!/bin/bash
# The agitator as an STL mesh reproduces the analytic hsbr_agitator (sharp blades): the stirred
# bed of configs/examples/agitator_analytic.yaml, placed once, written as a data file, then run
# from that same state with each agitator for 0.03 s (40 rpm from the start). While no particle
# touches the shaft (a 96-gon in the mesh, a circle in the analytic agitator) the contacts are
# the same and the shaft torque agrees to rounding, grown by the bed's own chaos (measured: 4e-13
# of the largest torque over the first 7.5 ms, 4e-9 at 30 ms): every sample within 1e-7, and the
# contact counts at the end equal. (Taking the wall velocity at another point than the analytic
# agitator does gave differences of 1e-4.)
# usage: agitator_mesh.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 work=$3
py=${GMIX_PYTHON:-/usr/bin/python3}
ex="$src/configs/examples"
rm -rf "$work" && mkdir -p "$work"
"$gmix" run "$ex/agitator_analytic.yaml" --out "$work/placed" --stop-at 1 > "$work/placed.log" 2>&1 ||
    { tail -5 "$work/placed.log"; exit 1; }
"$py" - "$work/placed/checkpoint.h5" "$work/bed.data" <<'PYEOF'
import sys
import h5py
import numpy as np
p = h5py.File(sys.argv[1], "r")["state/particles"]
o = np.argsort(p["id"][:])
x, r = p["x"][:].reshape(-1, 3)[o], p["radius"][:][o]
with open(sys.argv[2], "w") as f:
    f.write(f"the bed of agitator_analytic.yaml after one step\n\n{len(r)} atoms\n1 atom types\n\n"
            "-0.031 0.031 xlo xhi\n-0.031 0.031 ylo yhi\n-0.001 0.041 zlo zhi\n\nAtoms\n\n")
    for k in range(len(r)):
        f.write(f"{k + 1} 1 {2 * r[k]:.17g} 650 {x[k, 0]:.17g} {x[k, 1]:.17g} {x[k, 2]:.17g} 0 0 0\n")
PYEOF
for c in analytic mesh; do
    "$gmix" run "$ex/agitator_$c.yaml" --out "$work/$c" --set time.end=0.03 \
        --set "particles=[{species: pp, placement: file, file: $work/bed.data}]" \
        > "$work/$c.log" 2>&1 || { tail -5 "$work/$c.log"; exit 1; }
done
ca=$(grep 'contacts at end' "$work/analytic.log"); cm=$(grep 'contacts at end' "$work/mesh.log")
echo "analytic: $ca"; echo "mesh:     $cm"
[ "$ca" = "$cm" ] || { echo "agitator_mesh: FAILED: the contact counts differ"; exit 1; }
"$py" - "$work" <<'PYEOF'
import sys
import h5py
import numpy as np
a = h5py.File(f"{sys.argv[1]}/analytic/results.h5", "r")["observers/power_draw"]
m = h5py.File(f"{sys.argv[1]}/mesh/results.h5", "r")["observers/power_draw"]
Ta, Tm = a["shaft_torque"][:], m["shaft_torque"][:]
scale = np.abs(Ta).max()
rel = np.abs(Tm - Ta) / scale
print(f"shaft torque: {len(Ta)} samples, up to {scale:.4g} N m, largest difference "
      f"{rel.max():.3g} of it; mean {Ta.mean():.8g} vs {Tm.mean():.8g} N m")
if not (len(Ta) == len(Tm) > 100 and rel.max() < 1e-7 and scale > 0):
    sys.exit("agitator_mesh: FAILED: the mesh agitator's torque differs from the analytic one")
print("3 passed, 0 failed")
PYEOF
