#version 450
// hide() step 1: copies the shaded grids of a batch into the hider's own pool, with P
// projected to raster space, and records the constant colour of each micropolygon (the mean
// of its corners' Ci, alpha 1, in mpColour[v00]), which the filter and the compositor fetch by
// a sample key's name. One workgroup per grid, one invocation per grid vertex.
// A vertex's Ci.gb and Oi (verts1, verts2) are only read for smooth-shaded or transparent
// micropolygons: a grid that is "constant" and opaque before shading (TSL_GRID_OPAQUE) leaves
// them unwritten (20 of the pool's 52 bytes a vertex, memory that a 1080p frame would touch
// for the first time), unless pc.allVertexData (every micropolygon goes through the layered
// compositor). The host's promise, not a reduction over the grid's vertices: the two
// barriers a workgroup of that made the pass 15% slower on the 400 spheres (lavapipe switches
// coroutines at each).
#include "include/tessera/shading_abi.h"
#include "hide/common.glsl"

layout(local_size_x = 256) in;

// The grid record of shading_abi.h, as kernels/sl/abi.glsl declares it for the shading
// kernels (whose buffer bindings this pass does not share).
struct TslGrid {
  uint nu, nv, dataBase, numRows;
  uint surfaceParams, displacementParams, atmosphereParams, lightList;
  uint objectToCurrent, flags, primitive, queries;
  uint constants, serial, pad3, pad4;
};
layout(std430, binding = 0) readonly buffer Grids { TslGrid grids[]; };
// The batch's point blocks, read as a texel buffer (R32F; gathered for all lanes at once).
layout(binding = 1) uniform samplerBuffer points;
layout(std430, binding = 2) writeonly buffer Verts0 { vec4 verts0[]; };
layout(std430, binding = 3) writeonly buffer Verts1 { vec4 verts1[]; };
layout(std430, binding = 4) writeonly buffer Verts2 { float verts2[]; };
// gridInfo[slot] as words (the host zeroed this batch's slots): x, y, w stored, the flags
// (z) or-ed, with HIDE_GRID_TRANSPARENT from any vertex that is not opaque.
layout(std430, binding = 5) buffer GridInfo { uint gridInfo[]; };
layout(std430, binding = 6) writeonly buffer MpColour { vec4 mpColour[]; };

layout(push_constant) uniform Push {
  vec4 row0, row1, row2, row3;  // cameraToRaster rows
  uint firstGrid, numGrids, poolBase, allVertexData;
} pc;

vec3 pointCi(uint base) {
  return vec3(texelFetch(points, int(base + TSL_ROW_CI * TSL_MAX_GRID_POINTS)).x,
              texelFetch(points, int(base + (TSL_ROW_CI + 1u) * TSL_MAX_GRID_POINTS)).x,
              texelFetch(points, int(base + (TSL_ROW_CI + 2u) * TSL_MAX_GRID_POINTS)).x);
}

void main() {
  uint g = gl_WorkGroupID.x;
  uint k = gl_LocalInvocationID.x;
  TslGrid grid = grids[pc.firstGrid + g];
  uint slot = pc.poolBase + g;
  uint n = grid.nu * grid.nv;
  if (k == 0u) {
    bool ok = grid.nu >= 2u && grid.nv >= 2u && n <= TSL_MAX_GRID_POINTS;
    uint mps = ok ? (grid.nu - 1u) * (grid.nv - 1u) : 0u;
    gridInfo[slot * 4u] = grid.nu;
    gridInfo[slot * 4u + 1u] = grid.nv;
    gridInfo[slot * 4u + 3u] = mps;
    atomicOr(gridInfo[slot * 4u + 2u], grid.flags);
  }
  if (k >= n || n > TSL_MAX_GRID_POINTS) return;
  uint base = grid.dataBase + k;
  vec4 P = vec4(texelFetch(points, int(base + TSL_ROW_P * TSL_MAX_GRID_POINTS)).x,
                texelFetch(points, int(base + (TSL_ROW_P + 1u) * TSL_MAX_GRID_POINTS)).x,
                texelFetch(points, int(base + (TSL_ROW_P + 2u) * TSL_MAX_GRID_POINTS)).x, 1.0);
  vec3 Ci = pointCi(base);
  vec3 Oi = vec3(texelFetch(points, int(base + TSL_ROW_OI * TSL_MAX_GRID_POINTS)).x,
                 texelFetch(points, int(base + (TSL_ROW_OI + 1u) * TSL_MAX_GRID_POINTS)).x,
                 texelFetch(points, int(base + (TSL_ROW_OI + 2u) * TSL_MAX_GRID_POINTS)).x);
  float w = dot(pc.row3, P);
  vec2 r = vec2(dot(pc.row0, P), dot(pc.row1, P)) / w;
  // A vertex that does not project (behind the eye) gets a NaN position; the setup pass
  // drops every micropolygon touching a vertex in front of the near plane anyway.
  if (!(w > 0.0)) r = vec2(uintBitsToFloat(0x7FC00000u));
  Oi = clamp(Oi, vec3(0.0), vec3(1.0));
  if (any(lessThan(Oi, vec3(HIDE_OPAQUE)))) atomicOr(gridInfo[slot * 4u + 2u], HIDE_GRID_TRANSPARENT);
  uint v = slot * HIDE_POOL_VERTS + k;
  verts0[v] = vec4(r, P.z, Ci.r);
  const uint constantOpaque = TSL_GRID_CONSTANT_SHADING | TSL_GRID_OPAQUE;
  if (pc.allVertexData != 0u || (grid.flags & constantOpaque) != constantOpaque) {
    verts1[v] = vec4(Ci.gb, Oi.rg);
    verts2[v] = Oi.b;
  }
  // The micropolygon whose corner (i, j) is this vertex (micropolygon.glsl hideCornerColour's
  // weights and order).
  uint i = k % grid.nu, j = k / grid.nu;
  if (i + 1u < grid.nu && j + 1u < grid.nv) {
    const vec4 q = vec4(0.25);
    vec3 c = q.x * Ci + q.y * pointCi(base + 1u) + q.z * pointCi(base + grid.nu) +
             q.w * pointCi(base + grid.nu + 1u);
    mpColour[v] = vec4(c, 1.0);
  }
}
