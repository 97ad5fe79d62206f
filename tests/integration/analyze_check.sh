#!/usr/bin/env bash
# Offline analysis end to end (ctest analyze_offline): gmix analyze on the trajectory of
# tests/integration/restart.yaml gives the in-situ Lacey (axial and cross-sectional) and
# coarse-grained results bit for bit; bad analysis inputs give one-line errors with exit 2.
# Usage: analyze_check.sh GMIX SOURCE_DIR WORK_DIR
set -uo pipefail
gmix=$1 src=$2 d=$3
py=/usr/bin/python3
cfg="$src/tests/integration/analyze_restart.yaml"
rm -rf "$d" && mkdir -p "$d"
pass=0 fail=0
ok() { echo "ok: $1"; pass=$((pass + 1)); }
bad() { echo "FAILED: $1"; fail=$((fail + 1)); }
"$gmix" run "$src/tests/integration/restart.yaml" --out "$d/run" --threads 2 >"$d/run.log" 2>&1 ||
  { echo "the run failed"; tail -3 "$d/run.log"; exit 1; }
if "$gmix" analyze "$d/run/trajectory.h5" --config "$cfg" --out "$d/off" >"$d/off.log" 2>&1; then
  ok "gmix analyze ran ($(grep -o 'frames .*' "$d/off.log"))"
else bad "gmix analyze"; tail -3 "$d/off.log"; fi
if $py "$src/tests/integration/compare_h5.py" "$d/run/results.h5" "$d/off/results.h5" \
  --only /observers/lacey_axial --only /observers/lacey_radial --only /observers/cg; then
  ok "offline lacey_axial, lacey_radial and cg == in situ (bitwise)"
else bad "offline results differ from the in-situ ones"; fi
n=$($py -c "import h5py,sys; print(len(h5py.File(sys.argv[1],'r')['observers/lacey_axial/M']))" "$d/off/results.h5")
[ "$n" -ge 10 ] && ok "offline Lacey has $n samples" || bad "offline Lacey has $n samples"
# --until: the same analysis on the frames up to a time is the prefix of the full one
"$gmix" analyze "$d/run/trajectory.h5" --config "$cfg" --out "$d/until" --until 0.2 >"$d/until.log" 2>&1
if $py - "$d/off/results.h5" "$d/until/results.h5" 0.2 <<'EOF2'; then ok "--until 0.2: the frames up to 0.2 s, Lacey samples a prefix of the full analysis"; else bad "--until"; tail -3 "$d/until.log"; fi
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
ta, tb = a["observers/lacey_axial/t"][()], b["observers/lacey_axial/t"][()]
Ma, Mb = a["observers/lacey_axial/M"][()], b["observers/lacey_axial/M"][()]
until = float(sys.argv[3])
assert 0 < len(tb) < len(ta), (len(ta), len(tb))
assert b["run"].attrs["t_end"] <= until < a["run"].attrs["t_end"]
n = len(tb)
assert np.array_equal(ta[:n], tb) and np.array_equal(Ma[:n], Mb)
EOF2
# errors
expect() { # expect WHAT PATTERN ARGS...
  local what=$1 pat=$2
  shift 2
  "$gmix" "$@" >"$d/e.log" 2>&1
  local rc=$?
  if [ $rc -eq 2 ] && grep -q "$pat" "$d/e.log" && [ "$(grep -c 'gmix: error' "$d/e.log")" -eq 1 ]; then
    ok "$what: $(grep 'gmix: error' "$d/e.log" | cut -c1-150)"
  else bad "$what (exit $rc)"; cat "$d/e.log"; fi
}
expect "finer sampling than the frames" "frames every 200 steps" analyze "$d/run/trajectory.h5" \
  --config "$cfg" --out "$d/e1" --set 'observers=[{model: lacey, label_source: axial_split, interval: 0.005}]'
expect "particles: in an analysis" "particles from the trajectory" analyze "$d/run/trajectory.h5" \
  --config "$cfg" --out "$d/e2" --set 'particles=[{species: pp, count: 3, radius: 0.001}]'
expect "missing trajectory" "does not exist" analyze "$d/none.h5" --config "$cfg" --out "$d/e3"
expect "not a trajectory" "not an H5MD trajectory" analyze "$d/run/results.h5" --config "$cfg" \
  --out "$d/e4"
expect "--until not a number" "expects a time in s" analyze "$d/run/trajectory.h5" --config "$cfg" \
  --out "$d/e6" --until soon
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
