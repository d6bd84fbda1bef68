#!/usr/bin/env bash
# Side-by-side wall times of two tessera builds on the issue-2 bench scenes: runs alternate
# A, B, A, B ... so both see the same machine (the CI machines' speed moves by up to 2x over
# minutes, which makes times taken at different moments incomparable), and the script prints
# per scene the median and minimum of each and the ratio of the medians.
#
#   bench/compare.sh BUILD_A BUILD_B [runs]     (build directories; default 7 runs)
#
# Example: the previous commit against the working tree
#   git worktree add /tmp/prev HEAD~1 && cmake -S /tmp/prev -B /tmp/prev/build &&
#   cmake --build /tmp/prev/build -j2 --target tessera tessera_shaders &&
#   bench/compare.sh /tmp/prev/build build
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ $# -lt 2 ]; then
  echo "usage: bench/compare.sh BUILD_A BUILD_B [runs]" >&2
  exit 2
fi
a="$(cd "$1" && pwd)/bin/tessera"
b="$(cd "$2" && pwd)/bin/tessera"
runs="${3:-7}"
source "$here/common.sh"
require_executables "$a" "$b"
enter_scratch

stat_of() {  # stat_of FILE: "median min" of the numbers in FILE
  sort -n "$1" | awk '{v[NR] = $1} END {printf "%.3f %.3f", v[int((NR + 1) / 2)], v[1]}'
}

printf "%-18s %10s %10s %10s %10s %8s\n" scene "A median" "A min" "B median" "B min" "A/B"
for scene in "${bench_scenes[@]}"; do
  rib="$here/$scene.rib"
  "$a" "$rib" > /dev/null && "$b" "$rib" > /dev/null  # warm both caches
  : > a.txt
  : > b.txt
  for ((i = 0; i < runs; ++i)); do
    t0=$(now); "$a" "$rib" > /dev/null; t1=$(now)
    echo "$t1 - $t0" | bc -l >> a.txt
    t0=$(now); "$b" "$rib" > /dev/null; t1=$(now)
    echo "$t1 - $t0" | bc -l >> b.txt
  done
  read -r am amin <<< "$(stat_of a.txt)"
  read -r bm bmin <<< "$(stat_of b.txt)"
  printf "%-18s %10s %10s %10s %10s %8.2f\n" "$scene" "$am" "$amin" "$bm" "$bmin" \
    "$(echo "$am / $bm" | bc -l)"
done
echo "(wall seconds of whole tessera runs, warm caches; A/B > 1: B is faster)"
