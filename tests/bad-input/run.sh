#!/usr/bin/env bash
# The bad-input catalogue (ctest bad_input): every case gives gmix bad input and expects one
# clear line: the right exit code, a fragment of the message, exactly one "gmix: error" line
# ("gmix plot: error", "gmix study: error" for the Python tools),
# no crash (signal) and no hang (20 s per case). Cases are in cases.sh, one per line:
#   bad NAME EXIT 'MESSAGE FRAGMENT' GMIX-ARGUMENTS...
# with {base} = a small valid stirred-bed scene, {files} = tests/bad-input/files, {tmp} = a
# fresh folder of the case, {abi} = the deliberately broken plugins of tests/plugin-abi,
# {src} = the source tree.
# Usage: run.sh GMIX SOURCE_DIR WORK_DIR ABI_DIR
set -uo pipefail
gmix=$(realpath "$1") src=$(realpath "$2") work=$3 abi=$(realpath "$4")
files="$src/tests/bad-input/files"
base="$src/configs/examples/study_tiny_scene.yaml"
rm -rf "$work" && mkdir -p "$work"
pass=0 fail=0 n=0
bad() {
  local name=$1 code=$2 frag=$3
  shift 3
  n=$((n + 1))
  local tmp="$work/$n"
  mkdir -p "$tmp"
  local args=()
  for a in "$@"; do
    a=${a//\{base\}/$base}
    a=${a//\{files\}/$files}
    a=${a//\{tmp\}/$tmp}
    a=${a//\{abi\}/$abi}
    a=${a//\{src\}/$src}
    args+=("$a")
  done
  (cd "$tmp" && timeout -s KILL 20 "$gmix" "${args[@]}" >"$tmp/out" 2>"$tmp/err" </dev/null)
  local rc=$?
  local lines
  lines=$(grep -cE "^gmix( [a-z]+)?: error" "$tmp/err")
  local why=""
  [ $rc -eq 137 ] && why="hung (killed after 20 s)"
  [ -z "$why" ] && [ $rc -ge 128 ] && why="crashed (signal $((rc - 128)))"
  [ -z "$why" ] && [ $rc -ne "$code" ] && why="exit $rc, expected $code"
  [ -z "$why" ] && [ "$lines" -ne 1 ] && why="$lines error lines, expected 1"
  [ -z "$why" ] && ! grep -qF -- "$frag" "$tmp/err" && why="message lacks '$frag'"
  if [ -z "$why" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAILED $name: $why"
    sed 's/^/    /' "$tmp/err" | tail -3
  fi
}
# no case may leave a file next to its inputs (a temporary of a failed write, a stray output)
inputs() { find "$src/tests/bad-input" "$src/configs" -type f | sort; }
inputs >"$work/inputs.before"
# shellcheck source=cases.sh
source "$src/tests/bad-input/cases.sh"
inputs >"$work/inputs.after"
if ! diff "$work/inputs.before" "$work/inputs.after" >"$work/inputs.diff"; then
  fail=$((fail + 1))
  echo "FAILED: files appeared or vanished among the inputs:"
  sed 's/^/    /' "$work/inputs.diff"
fi
echo "$pass passed, $fail failed ($n cases)"
[ $fail -eq 0 ]
