#!/usr/bin/env bash
# Compile times of the seed shaders (issue 3): for every .sl in ../shared/seed/shaders/fixed/
# (skipped cleanly when absent), SL -> SPIR-V (SL -> GLSL in the compiler, then glslang, without
# spirv-opt as tslc and the renderer compile by default, and without
# the SPIR-V cache) and, separately, the creation of a Vulkan compute pipeline from the
# standalone SPIR-V on a cold VkPipelineCache (lavapipe here). Median of 3 runs each.
# Target: uberlight.sl from source to SPIR-V in under 200 ms (printed on its line).
#
#   bench/compile_times.sh [build-dir] [shader-dir]   (defaults: build, ../shared/seed/shaders/fixed)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:-$here/../build}" && pwd)"
shaders="${2:-$here/../../shared/seed/shaders/fixed}"
tool="$build/bin/tessera_bench_compile_times"
[ -x "$tool" ] || { echo "bench: $tool is missing (build target tessera_bench_compile_times)" >&2; exit 1; }
if [ ! -d "$shaders" ]; then
  echo "compile times: $shaders is absent, skipped"
  exit 0
fi
exec "$tool" -n 3 "$shaders"
