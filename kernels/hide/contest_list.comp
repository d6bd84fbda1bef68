#version 450
// resolve() step 3a: lists the band's contested sample words (raster.comp sets their bits) for
// resolve.comp: one invocation per word. The raster only or-s the bit: on lavapipe every
// memory operation in its per-stratum loop costs its lane-by-lane loop on every iteration,
// taken or not, so the list append (an atomic add and a store) moved here, where it runs once
// per word.
#include "hide/common.glsl"

layout(local_size_x = 64) in;
layout(binding = 0) uniform usamplerBuffer contested;  // R32UI
layout(std430, binding = 1) buffer ContestList { uint contestList[]; };
layout(push_constant) uniform Push { uint words, pad0, pad1, pad2; } pc;

void main() {
  uint w = hideGroupIndex() * 64u + gl_LocalInvocationID.x;
  if (w < pc.words && texelFetch(contested, int(w)).x != 0u)
    contestList[4u + atomicAdd(contestList[0], 1u)] = w;
}
