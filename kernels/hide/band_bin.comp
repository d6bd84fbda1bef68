#version 450
// resolve() step 2b: lists, per band of sample rows, the pool slots (grids) whose opaque
// micropolygons reach it (setup.comp's slotRows), so raster.comp runs per band only on the
// grids that touch it (a dispatch over every grid per band cost 13 x 4070 workgroups at
// 1080p), each with its share of the slot's estimated raster cost (band_args.comp splits
// the list by it). One invocation per slot; bands ascend and do not overlap in output rows.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 64) in;
// Per slot: region rows [~x, y] of its opaque micropolygons (~x > y: none) and their raster
// cost (setup.comp).
layout(std430, binding = 0) readonly buffer SlotRows { uvec4 slotRows[]; };
layout(std430, binding = 1) readonly buffer BandRows { uvec2 bandRows[]; };  // [row0, row1)
// Per band: (count, split, cost before the split, cost after it), then raster.comp's
// indirect dispatch arguments and the largest entry's cost (band_args.comp).
layout(std430, binding = 2) buffer BandInfo { uvec4 bandInfo[]; };
layout(std430, binding = 3) writeonly buffer BandSlots { uint bandSlots[]; };
layout(std430, binding = 4) writeonly buffer BandCosts { uint bandCosts[]; };
layout(push_constant) uniform Push { uint numSlots, numBands, pad0, pad1; } pc;

void main() {
  uint slot = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u +
              gl_LocalInvocationID.x;
  if (slot >= pc.numSlots) return;
  uvec4 rows = slotRows[slot];
  rows.x = ~rows.x;
  if (rows.x > rows.y) return;
  // The slot's cost in a band: its share of the slot's rows (a grid's micropolygons spread
  // about evenly over them), from 1 to 65536.
  uint span = rows.y - rows.x + 1u;
  for (uint b = 0u; b < pc.numBands; ++b) {
    uvec2 band = bandRows[b];
    if (band.x > rows.y) break;
    if (band.y <= rows.x) continue;
    uint overlap = min(rows.y + 1u, band.y) - max(rows.x, band.x);
    uint i = b * pc.numSlots + atomicAdd(bandInfo[2u * b].x, 1u);
    bandSlots[i] = slot;
    bandCosts[i] = uint(min((uint64_t(rows.z) * overlap + span - 1u) / span, 0xFFFFu)) + 1u;
  }
}
