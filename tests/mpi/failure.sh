#!/bin/bash
# A process that fails takes every process down with its exit code and its one line, none is
# left waiting: the insertion scene on 3 processes with checks.abort_overlap below what the
# pouring reaches (the process holding the deepest contact stops; exit code 3, unstable).
# usage: failure.sh GMIX MPIEXEC CONFIG
set -uo pipefail
gmix=$1 mpiexec=$2 config=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
timeout 120 "$mpiexec" --oversubscribe -np 3 "$gmix" run "$config" --out out --threads 1 \
    --set checks.abort_overlap=0.12 > log 2>&1
rc=$?
pass=0 fail=0
if [ $rc -eq 124 ]; then echo "FAILED: the processes hung (killed after 120 s)"; fail=1
elif [ $rc -ne 3 ]; then echo "FAILED: exit code $rc, expected 3"; tail -20 log; fail=1
elif ! grep -q "exceeds checks.abort_overlap = 0.12" log; then
    echo "FAILED: no line naming the check"; tail -20 log; fail=1
else echo "ok: one process's overlap stop took all 3 down with exit code 3 and its line"; pass=1; fi
echo "failure: $pass passed, $fail failed"
