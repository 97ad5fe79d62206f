#!/usr/bin/env bash
# cmake --install gives bin/, lib/gmix/plugins/, include/gmix/, lib/cmake/gmix/; the installed
# gmix finds its plugins; deleting one plugin file makes only the configs that use it fail.
set -euo pipefail
build=$1; src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for p in bin/gmix lib/gmix/plugins/libgmix_energy.so include/gmix/plugin/abi.h include/gmix/core/version.hpp lib/cmake/gmix/gmixConfig.cmake; do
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
# an out-of-tree plugin against the installed CMake package
gen=(); command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
cmake -S "$src/plugins/template-observer" -B "$tmp/tpl" "${gen[@]}" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" >/dev/null
cmake --build "$tmp/tpl" >/dev/null
sed 's/observers: \[{model: energy}\]/observers: [{model: mean_height, every: 5}]/' "$tmp/a.yaml" > "$tmp/c.yaml"
GMIX_PLUGIN_PATH="$tmp/tpl" "$tmp/prefix/bin/gmix" run "$tmp/c.yaml" --out "$tmp/oc" >/dev/null || { echo "FAIL: out-of-tree plugin run"; exit 1; }
n=$(h5dump -d /observers/mean_height/t -H "$tmp/oc/results.h5" 2>/dev/null | grep -c "DATASPACE  SIMPLE { ( 5 )" || true)
[ "$n" -eq 1 ] || { echo "FAIL: the out-of-tree observer wrote no 5-sample series"; h5ls -r "$tmp/oc/results.h5"; exit 1; }
echo "install layout: 6 checks passed"
echo "6 passed, 0 failed"
