#!/usr/bin/env bash
# The result does not depend on where the particles are stored: the same run with spatial
# sorting after every rebuild, every 5 rebuilds and never gives bitwise identical positions,
# velocities and angular velocities (compared by particle id), agitator loads, energies and
# packing fractions, on the fused pair pass and on hertz + mindlin + rolling composed as three
# slot models. Each particle's contacts are summed in the id order of its partners, the loads on
# a geometry and the sums over particles exactly, so that a split of the particles over
# processes cannot change a bit either.
# Usage: order_bitwise.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 d=$3
scene=$src/tests/integration/simd_bitwise.yaml
rm -rf "$d"
mkdir -p "$d"
composed='contact=[{model: hertz, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3, restitution: 0.5}, {model: mindlin, mu_s: 0.8}, {model: rolling, mu_r: 0.4}]'
power='observers=[{model: power_draw, name: power, geometry: agitator, every: 20}, {model: energy, name: energy, every: 20}, {model: packing_fraction, name: packing, cylinder_radius: 0.067, every: 20}]'
run() { # NAME ARGS...
  local name=$1
  shift
  OMP_NUM_THREADS=1 "$gmix" run "$scene" --threads 1 --out "$d/$name" --set time.steps=600 \
    --set "$power" "$@" >"$d/$name.log" 2>&1 || { tail -3 "$d/$name.log"; exit 1; }
}
for s in 0 1 5; do
  run "fused_s$s" --set "neighbor.sort_every=$s"
  run "composed_s$s" --set "neighbor.sort_every=$s" --set "$composed"
done
/usr/bin/python3 - "$d" <<'PY'
import sys, h5py, numpy as np
d = sys.argv[1]
def load(name):
    f = h5py.File(f"{d}/{name}/results.h5", "r")
    ids = np.asarray(f["final/id"])
    sorts = f["run"].attrs["spatial_sorts"]
    o = np.argsort(ids)
    fin = {k: np.asarray(f["final"][k])[o] for k in f["final"] if len(f["final"][k]) == len(ids)}
    pw = {}
    for o in ("power", "energy", "packing"):
        f[f"observers/{o}"].visititems(lambda k, v: pw.__setitem__(f"{o}/{k}", np.asarray(v)) if isinstance(v, h5py.Dataset) else None)
    return sorts, fin, pw
checks = 0
for fam in ("fused", "composed"):
    sorts0, ref, pref = load(f"{fam}_s0")
    assert sorts0 == 0, "sort_every 0 sorted the particles"
    for s in (1, 5):
        sorts, fin, pw = load(f"{fam}_s{s}")
        assert sorts > 0, f"sort_every {s}: no sort happened"
        for key in ("position", "velocity", "angular_velocity"):
            a, b = ref[key], fin[key]
            assert np.array_equal(a, b), f"{fam} sort_every {s}: final/{key} differs (max {np.abs(a - b).max():.3g})"
            checks += 1
        assert pref.keys() == pw.keys() and pref
        for k in pref:
            assert np.array_equal(pref[k], pw[k]), f"{fam} sort_every {s}: power/{k} differs"
            checks += 1
print(f"order_bitwise: {checks} comparisons bitwise equal across storage orders; {checks} passed, 0 failed")
PY
