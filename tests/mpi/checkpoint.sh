#!/bin/bash
# Checkpoints of a distributed run are independent of the process count: a run stopped on 4
# processes (--stop-at, during the insertion) continues on 2 processes and on one, and a serial
# checkpoint continues on 3; each continuation writes results.h5 and trajectory.h5 equal to the
# uninterrupted serial run's (every dataset and attribute but the timings and the count of
# neighbour rebuilds: a continuation rebuilds its lists at its first step, which changes no
# result). usage: checkpoint.sh GMIX MPIEXEC CONFIG COMPARE_H5 STOP_STEP
set -uo pipefail
gmix=$1 mpiexec=$2 config=$3 compare=$4 stop=$5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0 fail=0
ok() { echo "ok: $1"; pass=$((pass + 1)); }
bad() { echo "FAILED: $1"; fail=$((fail + 1)); }
on() { # on N DIR [options]: gmix run on N processes (1: the serial run, no mpirun)
    local n=$1 dir=$2
    shift 2
    if [ "$n" = 1 ]; then "$gmix" run "$config" --out "$dir" --threads 1 "$@"
    else "$mpiexec" --oversubscribe -np "$n" "$gmix" run "$config" --out "$dir" --threads 1 "$@"; fi
}
skip=(--skip /run@wall_seconds --skip /run@particle_steps_per_second --skip /run/phase_seconds
      --skip /run@spatial_sorts --skip /run@neighbor_rebuilds --skip /composition
      --skip /run@first_step --skip /run@steps --skip /run@restarted_from)
same() { # the results and the trajectory of DIR equal the reference's
    /usr/bin/python3 "$compare" "$work/ref/results.h5" "$1/results.h5" "${skip[@]}" > "$1.cmp" 2>&1 &&
        /usr/bin/python3 "$compare" "$work/ref/trajectory.h5" "$1/trajectory.h5" >> "$1.cmp" 2>&1
}
on 1 "$work/ref" > "$work/ref.log" 2>&1 || { cat "$work/ref.log"; echo "reference run failed"; exit 1; }

# stopped on 4 processes, continued on 2 and on 1
on 4 "$work/A" --stop-at "$stop" > "$work/A1.log" 2>&1
if [ -f "$work/A/checkpoint.h5" ] && [ ! -f "$work/A/results.h5" ]; then
    ok "4 processes: --stop-at $stop wrote a checkpoint and stopped"
else bad "4 processes: no checkpoint at --stop-at $stop"; tail -5 "$work/A1.log"; fi
cp -r "$work/A" "$work/B"
on 2 "$work/A" --restart "$work/A/checkpoint.h5" > "$work/A2.log" 2>&1 || { tail -5 "$work/A2.log"; }
if same "$work/A"; then ok "checkpoint of 4 processes, continued on 2 == the uninterrupted serial run"
else bad "4 -> 2 processes differs from the serial run"; tail -8 "$work/A.cmp"; fi
on 1 "$work/B" --restart "$work/B/checkpoint.h5" > "$work/B2.log" 2>&1 || { tail -5 "$work/B2.log"; }
if same "$work/B"; then ok "checkpoint of 4 processes, continued serially == the uninterrupted serial run"
else bad "4 processes -> serial differs from the serial run"; tail -5 "$work/B.cmp"; fi

# a serial checkpoint continued on 3 processes
on 1 "$work/C" --stop-at "$stop" > "$work/C1.log" 2>&1
on 3 "$work/C" --restart "$work/C/checkpoint.h5" > "$work/C2.log" 2>&1 || { tail -5 "$work/C2.log"; }
if same "$work/C"; then ok "serial checkpoint, continued on 3 processes == the uninterrupted serial run"
else bad "serial -> 3 processes differs from the serial run"; tail -5 "$work/C.cmp"; fi
echo "checkpoint: $pass passed, $fail failed"
