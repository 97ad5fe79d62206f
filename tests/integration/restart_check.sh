#!/usr/bin/env bash
# Checkpoint/restart end to end on tests/integration/restart.yaml (an HSBR bed being filled and
# stirred, friction + rolling history, every observer, the trajectory writer):
#  1. exactness: N steps in one go == stop at N/2 (--stop-at) + restart, and == SIGTERM at a
#     random moment + restart: final checkpoints (particles, contacts, engine, RNG, insertion,
#     geometry, observers), observer results and trajectories bitwise identical;
#  2. refusal: a checkpoint of another config or another gmix version is refused (exit 2) unless
#     --restart-force;
#  3. crash safety: kill -9 leaves the last checkpoint usable and the trajectory readable up to its
#     last flush; a size-limited file system (ulimit -f) stops the run with a clear error and
#     leaves the previous checkpoint intact (restarting from it still reproduces the reference).
# Usage: restart_check.sh GMIX SOURCE_DIR WORK_DIR
set -uo pipefail
gmix=$1 src=$2 d=$3
py=/usr/bin/python3
cfg="$src/tests/integration/restart.yaml"
cmp="$py $src/tests/integration/compare_h5.py"
rm -rf "$d" && mkdir -p "$d"
pass=0 fail=0
ok() { echo "ok: $1"; pass=$((pass + 1)); }
bad() { echo "FAILED: $1"; fail=$((fail + 1)); }
run() { "$gmix" run "$cfg" --threads 2 "$@"; }
# results and trajectories of two output folders are identical (bitwise)
same_run() {
  # notraj: the trajectory was restarted in a new file, so the writer's frame list differs
  $cmp "$1/checkpoint.h5" "$2/checkpoint.h5" --skip /state/meta \
    ${3:+--skip /state/observers/8_h5md_writer} &&
    $cmp "$1/results.h5" "$2/results.h5" --only /observers --only /final &&
    { [ "${3:-}" = notraj ] || $cmp "$1/trajectory.h5" "$2/trajectory.h5"; }
}

run --out "$d/A" >"$d/A.log" 2>&1 || { echo "reference run failed"; cat "$d/A.log"; exit 1; }
steps=$(grep -oP 'steps +\K[0-9]+' "$d/A.log" | head -1)
half=$((steps / 2 + 37))

# the comparison itself can fail: another seed must differ
run --out "$d/seed" --set seed=8 >/dev/null 2>&1
if $cmp "$d/A/results.h5" "$d/seed/results.h5" --only /final >/dev/null; then
  bad "compare_h5 finds no difference between seeds 7 and 8"
else ok "compare_h5 tells two seeds apart"; fi

# 1a. stop + restart
run --out "$d/B" --stop-at $half >"$d/B1.log" 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q "stopped by --stop-at $half" "$d/B1.log" && [ -f "$d/B/checkpoint.h5" ] &&
  [ ! -f "$d/B/results.h5" ]; then ok "--stop-at $half wrote a checkpoint and stopped"
else bad "--stop-at (rc $rc)"; cat "$d/B1.log"; fi
run --out "$d/B" --restart "$d/B/checkpoint.h5" >"$d/B2.log" 2>&1 || { bad "restart"; tail -3 "$d/B2.log"; }
if same_run "$d/A" "$d/B"; then ok "stop at step $half + restart == one run of $steps steps (bitwise)"
else bad "restart is not bitwise exact"; fi

# 1b. SIGTERM at a random moment + restart
"$gmix" run "$cfg" --threads 2 --out "$d/C" >"$d/C1.log" 2>&1 &
pid=$!
for _ in $(seq 200); do [ -f "$d/C/trajectory.h5.part" ] && break; sleep 0.05; done
sleep "0.$((RANDOM % 6 + 2))"
# a second and third SIGTERM right after the first must not interrupt the checkpoint
kill -TERM $pid; sleep 0.01; kill -TERM $pid 2>/dev/null; kill -INT $pid 2>/dev/null
wait $pid
rc=$?
if [ $rc -eq 143 ] && [ -f "$d/C/checkpoint.h5" ]; then
  at=$(grep -oP 'after step \K[0-9]+' "$d/C1.log")
  ok "SIGTERM: exit 143, checkpoint at step $at"
  run --out "$d/C" --restart "$d/C/checkpoint.h5" >"$d/C2.log" 2>&1 || bad "restart after SIGTERM"
  if same_run "$d/A" "$d/C"; then ok "SIGTERM at step $at + restart == one run (bitwise)"
  else bad "restart after SIGTERM is not bitwise exact"; fi
  $py "$src/apps/tools/check_trajectory.py" "$d/C/trajectory.h5" "$d/C/trajectory.xdmf" \
    "$d/C/results.h5" >/dev/null && ok "the continued trajectory and its XDMF (labels, agitator surfaces) check out" ||
    bad "check_trajectory on the continued trajectory"
elif [ $rc -eq 0 ]; then
  bad "the run ended before SIGTERM arrived (machine too fast for the test?)"
else bad "SIGTERM: exit $rc"; cat "$d/C1.log"; fi

# 1b'. SIGTERM during start-up (as 'timeout -s TERM 1 gmix run' sends it): still exit 143
# with a complete checkpoint, written after the first step; every one of 4 tries. The signal
# goes as soon as gmix catches SIGTERM (SigCgt in /proc), then 0-30 ms later: while plugins
# load and particles are placed (before main() no program can catch a signal)
early=0
for k in 1 2 3 4; do
  "$gmix" run "$cfg" --threads 1 --out "$d/E$k" >"$d/E$k.log" 2>&1 &
  pid=$!
  for _ in $(seq 2000); do
    mask=$(awk '/^SigCgt/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    [ -n "$mask" ] && (( 0x$mask & 0x4000 )) && break
    sleep 0.005
  done
  sleep "0.0$(( (k - 1) * 1 ))"
  kill -TERM $pid; kill -TERM $pid 2>/dev/null
  wait $pid
  rc=$?
  if [ $rc -eq 143 ] && [ -f "$d/E$k/checkpoint.h5" ]; then early=$((early + 1))
  else echo "  early SIGTERM try $k: exit $rc, checkpoint: $(ls "$d/E$k" 2>/dev/null | tr '\n' ' ')"; fi
done
[ $early -eq 4 ] && ok "SIGTERM during start-up: exit 143 with a checkpoint, 4 of 4 tries" ||
  bad "SIGTERM during start-up: only $early of 4 tries ended with exit 143 and a checkpoint"

# 1c. wall-clock checkpoints: every 0.1 s of wall time (no checkpoint at the end)
run --out "$d/W" --set checkpoint.at_end=false --set checkpoint.wall_minutes=0.0017 >"$d/W.log" 2>&1
wstep=$($py -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['state/scene/step'][0])" "$d/W/checkpoint.h5" 2>/dev/null)
if [ -n "$wstep" ] && [ "$wstep" -gt 0 ] && [ "$wstep" -lt "$steps" ]; then
  ok "checkpoint.wall_minutes wrote checkpoints during the run (last at step $wstep)"
else bad "wall-clock checkpoint (step '$wstep')"; fi

# 2. refusal of another config / another version
run --out "$d/R" --stop-at 500 >/dev/null 2>&1
run --out "$d/R" --set seed=8 --restart "$d/R/checkpoint.h5" >"$d/R1.log" 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q "another configuration (line .*seed" "$d/R1.log"; then
  ok "another config refused: $(grep -o 'another configuration ([^;]*' "$d/R1.log")"
else bad "another config: exit $rc"; cat "$d/R1.log"; fi
run --out "$d/R" --set seed=8 --restart "$d/R/checkpoint.h5" --restart-force >/dev/null 2>&1 &&
  ok "--restart-force continues with another config" || bad "--restart-force"
run --out "$d/V" --stop-at 500 >/dev/null 2>&1
$py -c "
import h5py, sys
with h5py.File(sys.argv[1], 'r+') as f:
    del f['state/meta/gmix_version']
    f['state/meta/gmix_version'] = b'0.0.1'
" "$d/V/checkpoint.h5"
run --out "$d/V" --restart "$d/V/checkpoint.h5" >"$d/V1.log" 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q "written by gmix 0.0.1" "$d/V1.log"; then ok "another version refused"
else bad "another version: exit $rc"; cat "$d/V1.log"; fi
head -c 5000 "$d/V/checkpoint.h5" >"$d/V/cut.h5"
run --out "$d/V" --restart "$d/V/cut.h5" >"$d/V2.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "cut.h5" "$d/V2.log" && ok "a truncated checkpoint is refused: $(grep error "$d/V2.log")" ||
  bad "truncated checkpoint: exit $rc"

# 3a. kill -9 with checkpoints every 1000 steps
"$gmix" run "$cfg" --threads 2 --out "$d/K" --set checkpoint.every=1000 >"$d/K1.log" 2>&1 &
pid=$!
for _ in $(seq 400); do [ -f "$d/K/checkpoint.h5" ] && break; sleep 0.02; done
sleep "0.$((RANDOM % 3 + 1))"
kill -9 $pid
wait $pid 2>/dev/null
if [ -f "$d/K/checkpoint.h5" ] && [ -f "$d/K/trajectory.h5.part" ] && [ ! -f "$d/K/results.h5" ]; then
  frames=$($py -c "
import h5py, sys, numpy as np
with h5py.File(sys.argv[1], 'r') as f:
    g = f['particles/all']
    n = g['position/value'].shape[0]
    assert all(g[k + '/value'].shape[0] == n and g[k + '/time'].shape[0] == n for k in g if k not in ('box', 'mass'))
    assert np.isfinite(g['position/value'][n - 1][g['id/value'][n - 1] >= 0]).all()
    print(n)
" "$d/K/trajectory.h5.part") && ok "after kill -9 the trajectory reads: $frames frames" ||
    bad "trajectory unreadable after kill -9"
  run --out "$d/K" --set checkpoint.every=1000 --restart "$d/K/checkpoint.h5" >"$d/K2.log" 2>&1 ||
    bad "restart after kill -9"
  if same_run "$d/A" "$d/K"; then ok "kill -9 + restart from the last checkpoint == one run (bitwise)"
  else bad "restart after kill -9 is not bitwise exact"; fi
else bad "kill -9: no checkpoint, or the run had finished"; fi

# 3b. full disk: files limited to 350 KiB (checkpoint 1000 fits, a later write does not)
(ulimit -f 350; run --out "$d/F" --set checkpoint.every=1000 >"$d/F1.log" 2>&1)
rc=$?
err=$(grep "gmix: error" "$d/F1.log")
if [ $rc -ne 0 ] && [ $rc -lt 128 ] && echo "$err" | grep -qi "too large\|disk full\|no space"; then
  ok "size limit: exit $rc, '$err'"
else bad "size limit: exit $rc"; tail -3 "$d/F1.log"; fi
[ -f "$d/F/checkpoint.h5" ] && [ ! -f "$d/F/checkpoint.h5.tmp" ] && ok "no temporary checkpoint left" ||
  bad "checkpoint missing or temporary file left"
# intact: equal to the checkpoint a clean run writes at the same step
fstep=$($py -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['state/scene/step'][0])" "$d/F/checkpoint.h5")
run --out "$d/S" --set checkpoint.every=1000 --stop-at "$fstep" >/dev/null 2>&1
$cmp "$d/S/checkpoint.h5" "$d/F/checkpoint.h5" --skip /state/meta >/dev/null &&
  ok "the checkpoint left by the disk-full stop (step $fstep) equals a clean one" ||
  bad "the checkpoint left by the disk-full stop differs from a clean one"
run --out "$d/F" --set checkpoint.every=1000 --restart "$d/F/checkpoint.h5" >"$d/F2.log" 2>&1 ||
  { bad "restart after the disk-full stop"; tail -3 "$d/F2.log"; }
if same_run "$d/A" "$d/F" notraj &&
  $py - "$d/A/trajectory.h5" "$d/F/trajectory.h5" <<'PY'; then
import sys, h5py, numpy as np
a, b = (h5py.File(f, "r")["particles/all"] for f in sys.argv[1:])
n = b["position/value"].shape[0]  # the damaged file was set aside: frames after the restart
for k in ("position", "velocity", "angular_velocity", "id"):
    assert np.array_equal(a[k + "/value"][-n:], b[k + "/value"][()], equal_nan=True), k
    assert np.array_equal(a[k + "/step"][-n:], b[k + "/step"][()]), k
print(f"the new trajectory's {n} frames equal the reference's last {n}")
PY
  ok "restart after the disk-full stop == one run (bitwise; damaged trajectory set aside)"
else bad "restart after the disk-full stop is not exact"; fi
# the same with the checkpoint write itself failing (no trajectory writer; checkpoints grow)
(ulimit -f 300; run --out "$d/G" --set checkpoint.every=1000 --set 'observers=[{model: energy, interval: 0.01}]' >"$d/G1.log" 2>&1)
rc=$?
if [ $rc -ne 0 ] && grep -q "cannot write checkpoint.*previous checkpoint" "$d/G1.log" &&
  "$gmix" run "$cfg" --out "$d/G" --set checkpoint.every=1000 \
    --set 'observers=[{model: energy, interval: 0.01}]' --restart "$d/G/checkpoint.h5" >/dev/null 2>&1; then
  ok "a failed checkpoint write: '$(grep -o 'cannot write checkpoint.*' "$d/G1.log" | cut -c1-90)...'; the previous one restarts"
else bad "failed checkpoint write: exit $rc"; tail -3 "$d/G1.log"; fi

# --restart-force with another time step: time goes on from the checkpoint's t to time.end
run --out "$d/H" --set time.end=0.2 >"$d/H1.log" 2>&1
run --out "$d/H" --set time.end=0.25 --set time.dt=2.5e-5 --restart "$d/H/checkpoint.h5" \
  --restart-force >"$d/H2.log" 2>&1
if $py - "$d/H/results.h5" <<'PY'; then ok "--restart-force with dt / 2: t goes on from 0.2 s to 0.25 s (2000 steps of 2.5e-5 s)"; else bad "--restart-force with another dt"; tail -3 "$d/H2.log"; fi
import sys, h5py
a = h5py.File(sys.argv[1], "r")["run"].attrs
assert abs(a["t_end"] - 0.25) < 1e-9, a["t_end"]
assert a["steps"] == 2000 and a["first_step"] == 4000, (a["steps"], a["first_step"])
PY

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
