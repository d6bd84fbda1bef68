#version 450
// resolve() step 2: writes each transparent micropolygon into the candidate list of every
// pixel of its rectangle, for the pixel rows of the current band (opaque ones are
// rasterised by raster.comp and need no lists). Lists are unordered: the sample pass
// sorts what it finds by (depth, micropolygon id), so the result does not depend on it.
#include "hide/common.glsl"

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Rects { uvec2 rects[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) buffer Fill { uint fill[]; };
layout(std430, binding = 3) writeonly buffer Entries { uint entries[]; };

layout(push_constant) uniform Push {
  uint rw, row0, row1, entryBase;  // band = region pixel rows [row0, row1)
  uint numIds, pad0, pad1, pad2;
} pc;

void main() {
  uint id = hideGroupIndex() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.numIds) return;
  uvec2 r = rects[id];
  if (r.x == HIDE_INVALID || (r.y & HIDE_RECT_TRANSPARENT) == 0u) return;
  uint entry = id | ((r.y & HIDE_RECT_TRANSPARENT) != 0u ? HIDE_ENTRY_TRANSPARENT : 0u);
  uint x0 = r.x & 0xFFFFu, y0 = r.x >> 16, x1 = r.y & 0x7FFFu, y1 = r.y >> 16;
  y0 = max(y0, pc.row0);
  y1 = min(y1, pc.row1 - 1u);
  for (uint y = y0; y <= y1 && y < pc.row1; ++y)
    for (uint x = x0; x <= x1; ++x) {
      uint pix = y * pc.rw + x;
      uint at = offsets[pix] - pc.entryBase + atomicAdd(fill[pix], 1u);
      entries[at] = entry;
    }
}
