#!/usr/bin/env bash
# The REYES bench of issue 2: renders each scene with a warm shader cache and prints, per scene,
# the wall time of the whole tessera run (median of 3), GPU time per pass, micropolygons/s,
# shaded points/s, and the throughput of a bare compute kernel with the plastic shader's
# arithmetic over the same number of points (the shading ceiling), with their ratio.
#
#   bench/run.sh [build-dir]        (default: build)
# Targets on the 2-core CI machine with lavapipe: 0.3 s / 0.5 s / 0.8 s wall, shading >= 30% of
# the bare kernel.
# Compile times of the seed shaders (SL -> SPIR-V, pipeline creation): bench/compile_times.sh.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
tessera="$build/bin/tessera"
bare="$build/bin/tessera_bench_bare"
source "$here/common.sh"
require_executables "$tessera" "$bare"
enter_scratch

field() {  # field NAME FILE: the number after "NAME " on the gpu/host lines or the counters
  grep -oE "(^| )$1:? [0-9.]+" "$2" | head -1 | grep -oE "[0-9.]+$" || echo 0
}

printf "%-22s %8s %8s %8s %8s %8s %10s %10s %10s %6s\n" scene "wall s" "dice ms" "shade ms" \
  "hide ms" "filt ms" "Mmpoly/s" "Mshade/s" "bare M/s" ratio
for scene in "${bench_scenes[@]}"; do
  rib="$here/$scene.rib"
  "$tessera" "$rib" > /dev/null  # warm the SPIR-V and pipeline caches
  walls=()
  for run in 1 2 3; do
    t0=$(now)
    "$tessera" --stats "$rib" > stats.txt
    t1=$(now)
    walls+=("$(echo "$t1 - $t0" | bc -l)")
  done
  wall=$(printf "%s\n" "${walls[@]}" | sort -n | sed -n 2p)
  dice=$(field dice stats.txt)
  shade=$(field shade stats.txt)
  filt=$(field filter stats.txt)
  # hide = every hide.* pass
  hide=$(grep -oE "hide(\.[a-z]+)? [0-9.]+" stats.txt | awk '$1 != "hide" {s += $2} END {print s + 0}')
  mpolys=$(field micropolygons stats.txt)
  points=$(field "shaded points" stats.txt)
  gpu_total=$(grep -oE "total [0-9.]+" stats.txt | grep -oE "[0-9.]+")
  bare_line=$("$bare" "$points")
  bare_rate=$(echo "$bare_line" | grep -oE "[0-9.]+ Mpoints/s" | grep -oE "^[0-9.]+")
  shade_rate=$(echo "$points / ($shade * 1000)" | bc -l)
  mp_rate=$(echo "$mpolys / ($gpu_total * 1000)" | bc -l)
  ratio=$(echo "$shade_rate / $bare_rate" | bc -l)
  printf "%-22s %8.3f %8.1f %8.1f %8.1f %8.1f %10.2f %10.2f %10.2f %5.1f%%\n" "$scene" "$wall" \
    "$dice" "$shade" "$hide" "$filt" "$mp_rate" "$shade_rate" "$bare_rate" "$(echo "$ratio * 100" | bc -l)"
done
echo "(Mmpoly/s: micropolygons per second of total GPU time; Mshade/s: shaded points per second"
echo " of the shade pass; bare: the plastic-arithmetic kernel over as many points; device:"
echo " $("$bare" 256 | sed 's/.*device //'))"
