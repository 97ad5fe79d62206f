#!/usr/bin/env bash
# The same run on 1 and on 2 threads gives bitwise identical positions, velocities, angular
# velocities and particle order (every threaded phase is active: 20 000 particles, ~12 000
# contacts, a turning blade pair, spatial sorting every 5 rebuilds).
# Usage: threads_bitwise.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 d=$3
rm -rf "$d"
for t in 1 2; do
  OMP_NUM_THREADS=$t "$gmix" run "$src/tests/integration/threads_bitwise.yaml" --threads $t --out "$d/t$t" >"$d.t$t.log" 2>&1 \
    || { tail -3 "$d.t$t.log"; exit 1; }
done
/usr/bin/python3 - "$d/t1/results.h5" "$d/t2/results.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
n = 0
for k in a["final"]:
    x, y = np.asarray(a["final"][k]), np.asarray(b["final"][k])
    assert x.shape == y.shape and np.array_equal(x, y), f"final/{k} differs: max {np.abs(x - y).max()}"
    n += 1
assert a["run"].attrs["spatial_sorts"] > 0, "no spatial sort happened"
assert a["/run"].attrs["neighbor_rebuilds"] >= 20
print(f"{n} final datasets bitwise equal on 1 and 2 threads; {n} passed, 0 failed")
PY
