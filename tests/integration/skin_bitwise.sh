#!/bin/bash
# Results do not depend on when the neighbour lists are rebuilt: the same run with two neighbour
# skins (so other rebuild steps) writes results.h5 equal but for the rebuild count, the config
# text and the composition report. A continued distributed run relies on it (its checkpoint
# holds no lists, so it rebuilds at its first step). usage: skin_bitwise.sh GMIX CONFIG COMPARE_H5
set -uo pipefail
gmix=$1 config=$2 compare=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in 0.0006 0.0011; do
    "$gmix" run "$config" --out "$work/$s" --threads 2 --set neighbor.skin=$s > "$work/$s.log" 2>&1 ||
        { tail -5 "$work/$s.log"; echo "skin_bitwise: 0 passed, 1 failed"; exit 1; }
done
r1=$(grep -oP 'neighbour rebuilds +\K[0-9]+' "$work/0.0006.log"); r2=$(grep -oP 'neighbour rebuilds +\K[0-9]+' "$work/0.0011.log")
pass=0 fail=0
if [ "$r1" = "$r2" ]; then echo "FAILED: the two skins rebuilt at the same count ($r1)"; fail=$((fail + 1)); fi
if /usr/bin/python3 "$compare" "$work/0.0006/results.h5" "$work/0.0011/results.h5" \
    --skip /run@wall_seconds --skip /run@particle_steps_per_second --skip /run/phase_seconds \
    --skip /run@neighbor_rebuilds --skip /run@spatial_sorts --skip /composition \
    --skip /provenance/resolved_config > "$work/cmp" 2>&1; then
    echo "ok: skins 0.6 and 1.1 mm ($r1 and $r2 rebuilds) give the same results.h5"; pass=$((pass + 1))
else echo "FAILED: the results depend on the skin"; tail -8 "$work/cmp"; fail=$((fail + 1)); fi
echo "skin_bitwise: $pass passed, $fail failed"
