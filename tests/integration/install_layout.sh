#!/usr/bin/env bash
# cmake --install gives bin/, lib/gmix/plugins/, include/gmix/, lib/cmake/gmix/; the installed
# gmix finds its plugins; deleting one plugin file makes only the configs that use it fail.
set -euo pipefail
build=$1; src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for p in bin/gmix bin/gmix-bench share/gmix/python/gmix/__init__.py share/gmix/bench/configs/hsbr.yaml share/gmix/bench/peers/run_peer.sh share/gmix/study/Snakefile share/gmix/calibrate/gmix_calibrate.py share/gmix/calibrate/calib_math.py lib/gmix/plugins/libgmix_energy.so lib/gmix/plugins/libgmix_repose.so include/gmix/plugin/abi.h include/gmix/analysis/labels.hpp include/gmix/io/trajectory.hpp include/gmix/core/version.hpp lib/cmake/gmix/gmixConfig.cmake; do
  [ -e "$tmp/prefix/$p" ] || { echo "FAIL: missing $p in the install"; exit 1; }
done
cat > "$tmp/a.yaml" <<'YAML'
time: {dt: 1.0e-5, steps: 20}
species: [{name: s, density: 1000}]
particles: [{species: s, count: 5, radius: 0.001, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.02]}}]
contact: {model: linear_spring_dashpot, kn: 1000}
observers: [{model: energy}]
YAML
sed 's/observers: \[{model: energy}\]/observers: []/' "$tmp/a.yaml" > "$tmp/b.yaml"
env -u GMIX_PLUGIN_PATH "$tmp/prefix/bin/gmix" run "$tmp/a.yaml" --out "$tmp/oa" >/dev/null
rm "$tmp/prefix/lib/gmix/plugins/libgmix_energy.so"
set +e
msg=$(env -u GMIX_PLUGIN_PATH "$tmp/prefix/bin/gmix" check "$tmp/a.yaml" 2>&1); code=$?
set -e
[ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 without the energy plugin, got $code: $msg"; exit 1; }
echo "$msg" | grep -q "libgmix_energy.so" || { echo "FAIL: error does not name the file: $msg"; exit 1; }
env -u GMIX_PLUGIN_PATH "$tmp/prefix/bin/gmix" run "$tmp/b.yaml" --out "$tmp/ob" >/dev/null || { echo "FAIL: a config without energy should still run"; exit 1; }
# the benchmarks run from the install alone (their scenes from share/gmix/bench)
env -u GMIX_PLUGIN_PATH "$tmp/prefix/bin/gmix" bench scenes --quick --scene static_bed --out "$tmp/bench" >/dev/null 2>&1 \
  || { echo "FAIL: gmix bench scenes --quick from the install"; exit 1; }
# an out-of-tree plugin against the installed CMake package
gen=(); command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
cmake -S "$src/plugins/template-observer" -B "$tmp/tpl" "${gen[@]}" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" >/dev/null
cmake --build "$tmp/tpl" >/dev/null
sed 's/observers: \[{model: energy}\]/observers: [{model: mean_height, every: 5}]/' "$tmp/a.yaml" > "$tmp/c.yaml"
GMIX_PLUGIN_PATH="$tmp/tpl" "$tmp/prefix/bin/gmix" run "$tmp/c.yaml" --out "$tmp/oc" >/dev/null || { echo "FAIL: out-of-tree plugin run"; exit 1; }
n=$(h5dump -d /observers/mean_height/t -H "$tmp/oc/results.h5" 2>/dev/null | grep -c "DATASPACE  SIMPLE { ( 5 )" || true)
[ "$n" -eq 1 ] || { echo "FAIL: the out-of-tree observer wrote no 5-sample series"; h5ls -r "$tmp/oc/results.h5"; exit 1; }
# an out-of-tree contact law (the law template): a head-on collision of two equal spheres under
# a linear spring k and dashpot gamma loses kinetic energy by e^2 with the analytic
# e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(k m*)); 455 steps per contact
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null # the energy plugin again
cmake -S "$src/plugins/template-contact" -B "$tmp/tplc" "${gen[@]}" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" >/dev/null
cmake --build "$tmp/tplc" >/dev/null
cat > "$tmp/kv.yaml" <<'YAML'
time: {dt: 1.0e-6, end: 0.008}
gravity: [0, 0, 0]
species: [{name: s, density: 1000}]
particles:
  - {species: s, radius: 0.001, placement: explicit, positions: [[-0.0015, 0, 0], [0.0015, 0, 0]],
     velocities: [[0.1, 0, 0], [-0.1, 0, 0]]}
contact: {model: kelvin_voigt, k: 100, gamma: 5.789e-3}
observers: [{model: energy, every: 100}]
YAML
GMIX_PLUGIN_PATH="$tmp/tplc" "$tmp/prefix/bin/gmix" run "$tmp/kv.yaml" --out "$tmp/okv" >/dev/null || { echo "FAIL: out-of-tree contact law run"; exit 1; }
python=/usr/bin/python3
"$python" - "$tmp/okv/results.h5" <<'PY' || exit 1
import math, sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    ke = f["/observers/energy/kinetic_translational"][:]
m = 0.5 * 4 / 3 * math.pi * 1000 * 1e-9
zeta = 5.789e-3 / (2 * math.sqrt(100 * m))
e = math.exp(-math.pi * zeta / math.sqrt(1 - zeta * zeta))
got = math.sqrt(ke[-1] / ke[0])
print(f"kelvin_voigt: restitution {got:.5f}, analytic {e:.5f} (zeta {zeta:.4f})")
if abs(got / e - 1) > 0.01:
    print("FAIL: the out-of-tree law's restitution is off by more than 1 %")
    sys.exit(1)
PY
echo "install layout: 8 checks passed"
echo "8 passed, 0 failed"
