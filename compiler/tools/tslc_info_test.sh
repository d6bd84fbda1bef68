#!/bin/sh
# tslc end to end: compile a shader to a .tso and print its metadata with --info, like sloinfo.
# usage: tslc_info_test.sh TSLC
set -u
tslc="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/spec.sl" <<'SL'
surface spec(string mode = "a"; float Kd = 0.5; output varying color aov = 0;
             point origin = point "shader" (0, 0, 0)) {
  if (mode == "b") Ci = Kd; else Ci = 0;
  aov = Ci;
}
SL
"$tslc" -o "$dir/spec.tso" "$dir/spec.sl" || { echo "FAIL: tslc did not compile"; exit 1; }
"$tslc" --info "$dir/spec.tso" >"$dir/info.txt" || { echo "FAIL: --info failed"; exit 1; }
cat "$dir/info.txt"
expect() {
  grep -qF -- "$1" "$dir/info.txt" || { echo "FAIL: missing line: $1"; exit 1; }
}
expect 'surface "spec"'
expect '"mode" "parameter uniform string"'
expect 'Default value: "a"'
expect 'Specialised: one shading group per value'
expect '"Kd" "parameter uniform float"'
expect 'Default value: 0.5'
expect '"aov" "output parameter varying color"'
expect '"origin" "parameter uniform point"'
expect 'Default value: <computed>'
# Only the string that reaches a comparison is specialised.
[ "$(grep -c 'Specialised' "$dir/info.txt")" -eq 1 ] || { echo "FAIL: specialised count"; exit 1; }
# A missing file is an error with a non-zero exit.
if "$tslc" --info "$dir/none.tso" 2>/dev/null; then echo "FAIL: missing file accepted"; exit 1; fi
echo ok
