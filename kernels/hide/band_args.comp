#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// resolve() step 2c: per band, where raster.comp splits band_bin.comp's list, and its
// indirect dispatch. llvmpipe (Mesa 22.3) hands each of its threads a fixed, contiguous share
// of a dispatch's workgroups (with two threads, the first and the second half), so with one
// workgroup per listed slot the thread whose half held the costlier grids worked up to 10 ms
// longer per band at 1080p while the other waited. The list is split where its estimated
// cost halves, and the dispatch holds 2 x max(split, count - split) workgroups: workgroup
// g < that half runs entry g (if g < split), the others entry split + (g - half); the few
// left over return at once. The entries keep their order, so each thread still walks its
// own part of the list (handing the threads alternate runs of 32 entries balanced them too,
// but made their summed raster time 7% larger). On GPUs, which schedule workgroups as they
// free up, the same mapping simply covers the list.
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer BandInfo { uvec4 bandInfo[]; };  // band_bin.comp
layout(std430, binding = 1) readonly buffer BandCosts { uint bandCosts[]; };
layout(push_constant) uniform Push { uint numBands, numSlots, pad1, pad2; } pc;
void main() {
  uint b = gl_GlobalInvocationID.x;
  if (b >= pc.numBands) return;
  uint n = bandInfo[2u * b].x, base = b * pc.numSlots;
  uint64_t total = 0u;
  uint largest = 0u;
  for (uint i = 0u; i < n; ++i) {
    uint c = bandCosts[base + i];
    total += c;
    largest = max(largest, c);
  }
  uint split = 0u;
  uint64_t before = 0u;
  while (split < n && 2u * before < total) before += bandCosts[base + split++];
  // `before` just reached half the total: the entry that crossed the middle goes to the half
  // it leaves more even.
  if (split > 0u) {
    uint64_t last = bandCosts[base + split - 1u];
    if (total - 2u * (before - last) < 2u * before - total) {
      --split;
      before -= last;
    }
  }
  uint groups = 2u * max(split, n - split);
  const uint64_t most = 0xFFFFFFFFu;
  bandInfo[2u * b].yzw = uvec3(split, uint(min(before, most)), uint(min(total - before, most)));
  bandInfo[2u * b + 1u] = uvec4(
      groups == 0u ? uvec3(0u, 1u, 1u) : uvec3(min(groups, 65535u), (groups + 65534u) / 65535u, 1u),
      largest);
}
