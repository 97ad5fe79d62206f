#!/bin/bash
# A study whose cases run on 2 MPI processes each (tasks: 2): the case is launched as
# mpirun -np 2 gmix run, runs distributed, and its results equal the same case run serially.
# usage: study_tasks.sh GMIX CONFIG COMPARE_H5
set -euo pipefail
gmix=$1 config=$2 compare=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/s.yaml" <<YAML
study: mpi_tasks
base: $config
axes:
  seed: [5]
threads: 1
tasks: 2
reports: false
YAML
export GMIX_MPIEXEC="${GMIX_MPIEXEC:-mpirun --oversubscribe}"
"$gmix" study "$work/s.yaml" --out "$work/out" --cores 2 > "$work/study.log" 2>&1 ||
    { tail -20 "$work/study.log"; cat "$work"/out/cases/*/run.log; exit 1; }
log="$work/out/cases/seed5/run.log"
grep -q -- "-np 2 $gmix run" "$log" || { echo "the case was not launched on 2 processes"; exit 1; }
grep -q "processes            2" "$log" || { echo "the case did not run distributed"; exit 1; }
[ -f "$work/out/cases/seed5/summary.json" ] || { echo "no summary"; exit 1; }
(cd "$work" && "$gmix" run "$work/out/cases/seed5/config.yaml" --out serial --threads 1 > serial.log 2>&1)
/usr/bin/python3 "$compare" "$work/serial/results.h5" "$work/out/cases/seed5/results.h5" \
    --only /observers --only /final
echo "study_tasks: the case ran on 2 processes and equals the serial run; 1 passed, 0 failed"
