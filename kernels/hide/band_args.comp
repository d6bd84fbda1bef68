#version 450
// resolve() step 2c: raster.comp's indirect dispatch per band from band_bin.comp's counts
// (one workgroup per listed slot, rows of at most 65535 workgroups).
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer BandInfo { uvec4 bandInfo[]; };
layout(push_constant) uniform Push { uint numBands, pad0, pad1, pad2; } pc;
void main() {
  uint b = gl_GlobalInvocationID.x;
  if (b >= pc.numBands) return;
  uint n = bandInfo[b].x;
  bandInfo[b].yzw = n == 0u ? uvec3(0u, 1u, 1u) : uvec3(min(n, 65535u), (n + 65534u) / 65535u, 1u);
}
