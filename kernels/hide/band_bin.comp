#version 450
// resolve() step 2b: lists, per band of sample rows, the pool slots (grids) whose opaque
// micropolygons reach it (setup.comp's slotRows), so raster.comp runs per band only on the
// grids that touch it (a dispatch over every grid per band cost 13 x 4070 workgroups at
// 1080p). One invocation per slot; bands ascend and do not overlap in output rows.
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer SlotRows { uvec2 slotRows[]; };
layout(std430, binding = 1) readonly buffer BandRows { uvec2 bandRows[]; };  // [row0, row1)
// Per band: count, then resolve-free indirect dispatch arguments (band_args.comp).
layout(std430, binding = 2) buffer BandInfo { uvec4 bandInfo[]; };
layout(std430, binding = 3) writeonly buffer BandSlots { uint bandSlots[]; };
layout(push_constant) uniform Push { uint numSlots, numBands, pad0, pad1; } pc;

void main() {
  uint slot = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u +
              gl_LocalInvocationID.x;
  if (slot >= pc.numSlots) return;
  uvec2 rows = slotRows[slot];
  if (rows.x > rows.y) return;
  for (uint b = 0u; b < pc.numBands; ++b) {
    uvec2 band = bandRows[b];
    if (band.x > rows.y) break;
    if (band.y <= rows.x) continue;
    bandSlots[b * pc.numSlots + atomicAdd(bandInfo[b].x, 1u)] = slot;
  }
}
