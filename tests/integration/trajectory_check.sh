#!/usr/bin/env bash
# Trajectory output end to end: the H5MD layout and the XDMF sidecar checked against the HDF5
# datasets (ParaView is not in CI; see docs/output.md for the manual check), the last frame equal
# to the final state, a subset writer; a run that stops mid-way leaves the previous trajectory
# untouched and its own partial file readable. Usage: trajectory_check.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 d=$3
py=/usr/bin/python3
rm -rf "$d"
"$gmix" run "$src/configs/examples/trajectory_box.yaml" --out "$d" >/dev/null 2>&1
$py "$src/apps/tools/check_trajectory.py" "$d/trajectory.h5" "$d/trajectory.xdmf" "$d/results.h5"
$py "$src/apps/tools/check_trajectory.py" "$d/large.h5" "$d/large.xdmf"
sum=$(md5sum < "$d/trajectory.h5")
if "$gmix" run "$src/configs/examples/trajectory_box.yaml" --out "$d" --set checks.abort_overlap=0.001 \
    --set checks.warn_overlap=0.0005 >/dev/null 2>&1; then
  echo "FAILED: the run should have stopped on the overlap check"; exit 1
fi
[ "$(md5sum < "$d/trajectory.h5")" = "$sum" ] || { echo "FAILED: existing trajectory changed"; exit 1; }
$py - "$d/trajectory.h5.part" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    n = f["particles/all/position/value"].shape[0]
    assert n >= 2 and f["particles/all/position/time"].shape[0] == n, n
    print(f"partial trajectory readable: {n} frames")
PY
echo "4 passed, 0 failed"
