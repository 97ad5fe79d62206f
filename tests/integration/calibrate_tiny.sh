#!/bin/bash
# gmix calibrate end to end on seconds-long tests (configs/calibration/tiny.yaml): the design and
# the target runs as studies, the fit, the outputs; then --fit-only must give the same answer,
# the snippet must hold the fitted values and apply to the test config, and bad calibration
# files must be refused with the key named.
# usage: calibrate_tiny.sh GMIX SOURCE_DIR OUT
set -u
gmix=$1 src=$2 out=$3
pass=0 fail=0
ok() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: $1"; fi; }
rm -rf "$out"
mkdir -p "$out"
"$gmix" calibrate "$src/configs/calibration/tiny.yaml" --cores 2 --out "$out/run" > "$out/log" 2>&1
rc=$?
ok "the calibration finishes (exit $rc; $out/log)" "[ $rc -eq 0 ]"
for f in calibrated.yaml result.json surfaces.json calibration.csv surface_heap.png surface_drum.png; do
  ok "$f written" "[ -s '$out/run/$f' ]"
done
ok "16 design runs, every answer finite" \
  "[ \$(/usr/bin/python3 -c \"import csv,math; r=list(csv.DictReader(open('$out/run/calibration.csv'))); print(sum(math.isfinite(float(x['value'])) for x in r))\") = 16 ]"
cp "$out/run/result.json" "$out/first.json"
"$gmix" calibrate "$src/configs/calibration/tiny.yaml" --out "$out/run" --fit-only > "$out/refit.log" 2>&1
ok "--fit-only reproduces result.json" "cmp -s '$out/first.json' '$out/run/result.json'"
ok "the snippet holds the fitted values" "/usr/bin/python3 - '$out/run' <<'PY'
import json, sys, yaml
d = sys.argv[1]
res = json.load(open(d + '/result.json'))
snip = yaml.safe_load(open(d + '/calibrated.yaml'))
want = {'contact.hertz_mindlin_rolling.mu_s': res['parameters']['mu_s']['value'],
        'contact.hertz_mindlin_rolling.mu_r': res['parameters']['mu_r']['value']}
sys.exit(0 if set(snip) == set(want) and all(abs(snip[k] - v) <= 1e-3 * abs(v) for k, v in want.items()) else 1)
PY"
sets=$(/usr/bin/python3 -c "import yaml; print(' '.join(f'--set {k}={v}' for k, v in yaml.safe_load(open('$out/run/calibrated.yaml')).items()))")
ok "the snippet applies to the test config" "'$gmix' check '$src/configs/calibration/tiny_heap.yaml' $sets > /dev/null 2>&1"
ok "the recovery check ran on 3 seeds" \
  "/usr/bin/python3 -c \"import json,sys; r=json.load(open('$out/run/result.json'))['recovery']; sys.exit(0 if r['single_seed']['runs'] == 3 else 1)\""
# bad input: one line naming the file and the key, exit code 2
bad() {
  printf '%s\n' "$2" > "$out/bad.yaml"
  cp "$src/configs/calibration/tiny_heap.yaml" "$out/tiny_heap.yaml"
  "$gmix" calibrate "$out/bad.yaml" --out "$out/bad" > "$out/bad.log" 2>&1
  local rc=$?
  ok "$1: exit 2 (got $rc)" "[ $rc -eq 2 ]"
  ok "$1: names '$3'" "grep -q -- '$3' '$out/bad.log'"
}
base='calibration: bad
parameters: {mu_s: {key: contact.hertz_mindlin_rolling.mu_s, range: [0.2, 0.8]}}
tests: {heap: {config: tiny_heap.yaml, answer: heap_angle}}
design: {grid: [3]}'
bad "an inverted range" "${base/0.2, 0.8/0.8, 0.2}
targets: {heap: {value: 20, sigma: 1}}" "parameters.mu_s.range: low 0.8 must be below high 0.2"
bad "a missing target" "$base
targets: {}" "targets.heap: missing"
bad "an unknown answer" "${base/answer: heap_angle/answer: angle}
targets: {heap: {value: 20, sigma: 1}}" "is not a test answer (known: heap_angle"
bad "a grid of the wrong length" "${base/grid: \[3\]/grid: [3, 3]}
targets: {heap: {value: 20, sigma: 1}}" "design.grid: give one number of levels"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
