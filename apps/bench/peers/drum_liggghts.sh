#!/usr/bin/env bash
# The rotating drum against LIGGGHTS, from one and the same bed: gmix pours and settles the bed
# of configs/examples/rotating_drum_mesh.yaml with the drum at rest (0.8 s), writes it as a data
# file, and both codes turn the same STL drum (drum.stl) at 5 rpm from rest for T_RUN s with the
# same law (Hertz, history friction, epsd2 rolling friction; gmix: hertz_mindlin_rolling with
# moduli_mode material_E_nu, E 1.325e9 x 1e-3, nu 0.25, e 0.5, mu_s 0.5, mu_r 0.05) and the same
# step. apps/tools/drum_check.py measures the solid-body ratio and the dynamic angle of repose of
# both from 2 s on, frames every 0.1 s.
# usage: drum_liggghts.sh GMIX WORK_DIR [T_RUN (s), default 8]
# Installs Debian's liggghts when missing (apt-get; root or sudo).
set -euo pipefail
gmix=$(realpath "$1") work=$2 trun=${3:-8}
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../../.." && pwd)
py=${GMIX_PYTHON:-/usr/bin/python3}
if ! command -v liggghts >/dev/null 2>&1; then
  sudo=$([ "$(id -u)" = 0 ] && echo "" || echo sudo)
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends liggghts >/dev/null
fi
mkdir -p "$work" && work=$(realpath "$work")
cfg="$src/configs/examples/rotating_drum_mesh.yaml"
law="[{model: hertz_mindlin_rolling, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.5, mu_r: 0.05}]"
# 1. the bed, poured and settled at rest
"$gmix" run "$cfg" --out "$work/settle" --set "contact=$law" --set time.end=0.8 \
  --set "observers=[]" > "$work/settle.log" 2>&1 || { tail -5 "$work/settle.log"; exit 1; }
dt=$("$py" - "$work/settle/results.h5" "$work/bed.data" <<'PYEOF'
import sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
fin = f["final"]
x = fin["position"][:].reshape(-1, 3)
v = fin["velocity"][:].reshape(-1, 3)
w = fin["angular_velocity"][:].reshape(-1, 3)
r = fin["radius"][:]
o = np.argsort(fin["id"][:])
with open(sys.argv[2], "w") as out:
    out.write(f"rotating drum bed settled by gmix\n\n{len(r)} atoms\n2 atom types\n\n"
              "-0.045 0.045 xlo xhi\n-0.045 0.045 ylo yhi\n-0.005 0.029 zlo zhi\n\nAtoms\n\n")
    for n, k in enumerate(o):
        out.write(f"{n + 1} 1 {2 * r[k]:.17g} 650 {x[k, 0]:.17g} {x[k, 1]:.17g} {x[k, 2]:.17g}\n")
    out.write("\nVelocities\n\n")
    for n, k in enumerate(o):
        out.write(f"{n + 1} {v[k, 0]:.17g} {v[k, 1]:.17g} {v[k, 2]:.17g} "
                  f"{w[k, 0]:.17g} {w[k, 1]:.17g} {w[k, 2]:.17g}\n")
print(repr(float(f["run"].attrs["dt"])))
PYEOF
)
steps=$("$py" -c "print(round($trun / $dt))")
every=$("$py" -c "print(round(0.1 / $dt))")
echo "bed: $(grep -c '^[0-9]* 1 ' "$work/bed.data") spheres; dt $dt s, $steps steps, frames every $every steps"
# 2. gmix turns it
"$gmix" run "$cfg" --out "$work/gmix" --set "contact=$law" --set "time.dt=$dt" \
  --set "time.end=$("$py" -c "print($steps * $dt)")" \
  --set "particles=[{species: pp, placement: file, file: $work/bed.data}]" \
  --set "geometry.0.motion={axis: [0, 0, 1], point: [0, 0, 0], rpm: 5}" \
  --set "observers=[{model: h5md_writer, every: $every, fields: [position, velocity, radius, species, id]}]" \
  --set "checks.phases=[]" > "$work/gmix.log" 2>&1 || { tail -5 "$work/gmix.log"; exit 1; }
# 3. LIGGGHTS turns it
mkdir -p "$work/liggghts" && rm -f "$work/liggghts"/dump.drum*
(cd "$work/liggghts" && liggghts -nocite -log log.drum -in "$here/drum/in.drum" \
   -var datafile "$work/bed.data" -var stl "$src/configs/examples/drum.stl" -var dt "$dt" \
   -var steps "$steps" -var every "$every" -var E 1.325e6 -var nu 0.25 -var cor 0.5 \
   -var mus 0.5 -var mur 0.05 -var skin 0.0008 > screen.txt 2>&1) ||
  { tail -5 "$work/liggghts/screen.txt"; exit 1; }
# 4. the same measurement on both
for c in gmix liggghts; do
  if [ $c = gmix ]; then tr="$work/gmix/trajectory.h5"; extra=(); else
    tr="$work/liggghts/dump.drum"; extra=(--liggghts-dt "$dt"); fi
  "$py" "$src/apps/tools/drum_check.py" "$tr" "${extra[@]}" --radius 0.04 --rpm 5 --from 2.0 \
    --json "$work/$c.json" | sed "s|^drum_check [^:]*|$c|"
done
grep -E 'wall time|particle-steps/s' "$work/gmix.log" | sed 's/^/gmix /'
grep -E '^Loop time' "$work/liggghts/log.drum" | sed 's/^/liggghts /'
