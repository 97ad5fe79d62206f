#!/bin/bash
# mpirun -np N gmix run gives results.h5 and trajectory.h5 equal to the serial run's (every
# dataset and attribute but the timings). usage: run_bitwise.sh GMIX MPIEXEC N CONFIG COMPARE_H5
# [gmix run options for both runs, e.g. --set time.end=0.1]
set -euo pipefail
gmix=$1 mpiexec=$2 n=$3 config=$4 compare=$5
shift 5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/serial" "$work/dist"
(cd "$work/serial" && "$gmix" run "$config" --out out --threads 1 "$@" > log 2>&1) || {
    cat "$work/serial/log"; exit 1; }
(cd "$work/dist" && "$mpiexec" --oversubscribe -np "$n" "$gmix" run "$config" --out out \
    --threads 1 "$@" > log 2>&1) || { cat "$work/dist/log"; exit 1; }
[ "$n" = 1 ] || grep -q "processes            $n" "$work/dist/log" || { echo "not a distributed run"; exit 1; }
skip=(--skip /run@wall_seconds --skip /run@particle_steps_per_second --skip /run/phase_seconds
      --skip /run@spatial_sorts)
/usr/bin/python3 "$compare" "$work/serial/out/results.h5" "$work/dist/out/results.h5" "${skip[@]}"
what=results.h5
if [ -f "$work/serial/out/trajectory.h5" ]; then
    /usr/bin/python3 "$compare" "$work/serial/out/trajectory.h5" "$work/dist/out/trajectory.h5"
    what="results.h5 and trajectory.h5"
fi
echo "run_bitwise on $n processes: $what equal to the serial run's; 1 passed, 0 failed"
