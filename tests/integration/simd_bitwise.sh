#!/usr/bin/env bash
# The fused, vectorised particle-pair pass gives the same bits on every instruction set this
# machine runs (AVX-512, AVX2, SSE4, the portable EMU128 or SCALAR), as the fused model's batch path
# (kernel.fused_pairs: false) and as hertz + mindlin + rolling composed as three slot models,
# on 1 and on 2 threads: every final dataset of results.h5 compared bitwise.
# Usage: simd_bitwise.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 d=$3
scene=$src/tests/integration/simd_bitwise.yaml
rm -rf "$d"
mkdir -p "$d"
run() { # NAME THREADS ARGS...
  local name=$1 t=$2
  shift 2
  OMP_NUM_THREADS=$t "$gmix" run "$scene" --threads "$t" --out "$d/$name" "$@" >"$d/$name.log" 2>&1 \
    || { tail -3 "$d/$name.log"; exit 1; }
}
run batch 1 --set kernel.fused_pairs=false
run composed 1 --set 'contact=[{model: hertz, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3, restitution: 0.5}, {model: mindlin, mu_s: 0.8}, {model: rolling, mu_r: 0.4}]'
targets=()
for s in avx3 avx2 sse4 emu128 scalar; do
  if OMP_NUM_THREADS=1 "$gmix" check "$scene" --set "contact.0.simd=$s" >"$d/check_$s.log" 2>&1; then
    targets+=("$s")
    run "$s" 1 --set "contact.0.simd=$s"
  else
    grep -q "does not run '$s'" "$d/check_$s.log" || { cat "$d/check_$s.log"; exit 1; }
    echo "simd_bitwise: this machine does not run $s"
  fi
done
run auto2 2
grep -q "fused particle-pair pass: simd" "$d/auto2.log" || { echo "no fused pass in the report"; exit 1; }
/usr/bin/python3 - "$d" batch composed auto2 "${targets[@]}" <<'PY'
import sys, h5py, numpy as np
d, ref, *others = sys.argv[1:]
assert "emu128" in others or "scalar" in others, "no portable target ran"
a = h5py.File(f"{d}/{ref}/results.h5", "r")
for o in others:
    b = h5py.File(f"{d}/{o}/results.h5", "r")
    for k in a["final"]:
        x, y = np.asarray(a["final"][k]), np.asarray(b["final"][k])
        assert x.shape == y.shape and np.array_equal(x, y), f"{o}: final/{k} differs from {ref}: max {np.abs(x - y).max()}"
    if o != "composed":
        simd = b["/run"].attrs["pairs_simd"]
        simd = simd.decode() if isinstance(simd, bytes) else str(simd)
        assert simd != "batch" and (o == "auto2" or simd == o), f"{o}: results.h5 says pairs_simd {simd}"
print(f"final state bitwise equal: {ref} = " + " = ".join(others) + f"; {len(others)} passed, 0 failed")
PY
