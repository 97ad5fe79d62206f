#!/bin/bash
# The accuracy-map workflow on a tiny study (configs/examples/accuracy_tiny.yaml): gmix study runs
# it, apps/tools/accuracy_map.py makes the table, figure and map, and gmix check quotes the map
# for a config's settings (measured value, between two, outside the range), through
# GMIX_ACCURACY_MAP; a missing map file is one clear error.
# usage: accuracy_check.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 work=$3
py=${GMIX_PYTHON:-/usr/bin/python3}
rm -rf "$work" && mkdir -p "$work"
pass=0
fail() { echo "accuracy_check: FAILED: $*"; exit 1; }
"$gmix" study "$src/configs/examples/accuracy_tiny.yaml" --cores 2 --out "$work/study" \
    > "$work/study.log" 2>&1 || { tail -20 "$work/study.log"; fail "gmix study"; }
"$py" "$src/apps/tools/accuracy_map.py" "$work/study" "$work/map" || fail "accuracy_map.py"
for f in map.csv map.md cases.csv accuracy_map.png accuracy_map.yaml; do
    [ -s "$work/map/$f" ] || fail "no $f"
done
pass=$((pass + 1))
# the table: 2 reference seeds, 2 settings; dt 0.1 x Rayleigh takes twice the steps
"$py" - "$work/map" <<'PYEOF' || fail "map.csv"
import csv, math, sys
rows = list(csv.DictReader(open(f"{sys.argv[1]}/map.csv")))
cases = list(csv.DictReader(open(f"{sys.argv[1]}/cases.csv")))
settings = sorted({r["setting"] for r in rows})
print("settings:", settings)
assert settings == ["dt 0.1 x Rayleigh", "reference", "rolling mu_r 0.0"], settings
ref = [r for r in rows if r["setting"] == "reference" and r["answer"] == "tm_xy"][0]
assert ref["seeds"] == "2" and float(ref["noise"]) >= 0
steps = {(c["axis:dt"], c["axis:mu_r"]): float(c["steps"]) for c in cases}
assert abs(steps[("0.1", "0.4")] / steps[("0.2", "0.4")] - 2) < 1e-3, steps
for r in rows:
    if r["setting"] != "reference" and r["answer"] == "power":
        ch = float(r["change"])
        assert math.isfinite(ch) and float(r["relative_cost"]) > 0, r
print("map.csv: 2 reference seeds, 2 settings, steps ratio 2")
PYEOF
pass=$((pass + 1))
scene="$src/configs/examples/study_tiny_scene.yaml"
export GMIX_ACCURACY_MAP="$work/map/accuracy_map.yaml"
expect() { # description, pattern, gmix check arguments...
    local what=$1 pat=$2
    shift 2
    out=$("$gmix" check "$scene" "$@" 2>&1) || fail "$what: gmix check failed: $out"
    grep -qF -- "$pat" <<< "$out" || { grep -A4 'accuracy map' <<< "$out"; fail "$what: no '$pat'"; }
    pass=$((pass + 1))
}
expect "reference" "dt 0.2 x Rayleigh: the map's reference" --set geometry.agitator.rpm=60
expect "measured" "rolling mu_r 0.0: " --set contact.2.mu_r=0
expect "between" "time.dt.rayleigh_fraction = 0.15: between dt 0.1 x Rayleigh" \
    --set time.dt.rayleigh_fraction=0.15
expect "outside" "time.dt.rayleigh_fraction = 0.25: outside the measured range" \
    --set time.dt.rayleigh_fraction=0.25 --set time.dt_check=warn
# the map's entry for model 'rolling' applies to a block of the fused model, which the registry
# says is made of hertz, mindlin and rolling
fused="$work/fused_scene.yaml"
"$py" - "$scene" "$fused" <<'PYEOF' || fail "fused scene"
import sys
lines = open(sys.argv[1]).read().splitlines()
at = lines.index("contact:")
lines[at + 1:at + 4] = ["  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, "
                        "stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.8, mu_r: 0.4}"]
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
PYEOF
scene_plain=$scene
scene=$fused
expect "measured, fused model" "rolling mu_r 0.0: " --set contact.0.mu_r=0
scene=$scene_plain
if out=$(GMIX_ACCURACY_MAP="$work/none.yaml" "$gmix" check "$scene" 2>&1); then
    fail "a missing map file was accepted"
fi
rc=$(GMIX_ACCURACY_MAP="$work/none.yaml" "$gmix" check "$scene" > /dev/null 2>&1; echo $?) || true
[ "$rc" = 2 ] && grep -q "GMIX_ACCURACY_MAP=.*no such file" <<< "$out" ||
    fail "missing map: rc $rc, '$out'"
pass=$((pass + 1))
echo "$pass passed, 0 failed"
