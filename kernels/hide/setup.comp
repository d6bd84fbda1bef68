#version 450
// resolve() step 1: per micropolygon of the pool: drop it (eye/near plane, beyond far, both
// triangles culled, outside the sampling region), else record its pixel rectangle. Opaque
// micropolygons are rasterised straight from their rectangles (raster.comp); transparent
// ones (some corner Oi < OPAQUE, or every one with pc.allLayered) are counted in every pixel
// of their rectangle, for the per-pixel candidate lists of the layered compositor (prefix
// sum, then scatter.comp). Counts the kept, transparent and smooth opaque ones per slot
// (slotRows: the host then picks the raster and filter variants), the slot's micropolygons
// in stats[0], and marks the occupancy tiles (common.glsl) its rectangle reaches. One
// invocation per micropolygon slot.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "include/tessera/shading_abi.h"
#include "hide/common.glsl"

layout(local_size_x = 256) in;
#include "hide/pool.glsl"  // bindings 0-3
layout(std430, binding = 4) writeonly buffer Rects { uvec2 rects[]; };
layout(std430, binding = 5) buffer Counts { uint counts[]; };
layout(std430, binding = 6) buffer Stats { uint stats[]; };
// Per slot, four words the host zeroed: ~(first region row) and last region row its opaque
// micropolygons reach (first > last: none), the raster's estimated cost of them, and the
// slot's kept micropolygons: visible | transparent << 8 | smooth opaque << 16 (at most 225
// each). band_bin.comp reads the rows and the cost, the host the counts. Each subgroup adds
// its share with atomics: no workgroup barrier (llvmpipe runs one as a coroutine switch of
// every lane group: the pass's two were a sixth of it).
layout(std430, binding = 7) buffer SlotRows { uint slotRows[]; };
layout(std430, binding = 8) writeonly buffer TileFlags { uint tileFlags[]; };

#include "hide/micropolygon.glsl"

layout(push_constant) uniform Push {
  int rx0, ry0, rw, rh;  // sampling region in pixels (crop window plus the filter margin)
  float nearClip, farClip;
  uint numSlots, allLayered;
} pc;

bool opaque(uint v) {
  return all(greaterThanEqual(vec3(hideVerts1(v).zw, hideVerts2(v)), vec3(HIDE_OPAQUE)));
}

// Invocation k of workgroup `slot` handles the micropolygon whose corner (i, j) is vertex k
// (k = j*nu + i); rects[] is indexed like the vertices, so a micropolygon's name is its
// corner vertex v00 and the sample pass needs no division to find its corners.
void main() {
  uint slot = hideGroupIndex();
  uint k = gl_LocalInvocationID.x;
  uvec4 info = slot < pc.numSlots ? hideGridInfo(slot) : uvec4(0u);
  uint nu = max(info.x, 1u);
  uint i = k % nu, j = k / nu;
  bool live = info.w != 0u && i + 1u < info.x && j + 1u < info.y;
  uint v00 = slot * HIDE_POOL_VERTS + k;
  uvec2 rect = uvec2(HIDE_INVALID);
  // This micropolygon's counts and opaque rows, reduced per subgroup below: on lavapipe a
  // shared-memory atomic is a loop over the lanes, taken or not (five of them were most of
  // this pass).
  uint visible = 0u, transparentCount = 0u, smoothCount = 0u, row0 = HIDE_INVALID, row1 = 0u;
  uint cost = 0u;
  uvec2 tileLo = uvec2(0xFFFFu), tileHi = uvec2(0u);  // occupancy tiles of the rectangle
  if (live) {
    vec3 p00 = hideVerts0(v00).xyz, p10 = hideVerts0(v00 + 1u).xyz;
    vec3 p01 = hideVerts0(v00 + nu).xyz, p11 = hideVerts0(v00 + nu + 1u).xyz;
    float zmin = min(min(p00.z, p10.z), min(p01.z, p11.z));
    bool keep = zmin >= pc.nearClip && zmin <= pc.farClip;
    keep = keep && (hideKeepTriangle(hideArea(p00.xy, p10.xy, p11.xy), info.z) ||
                    hideKeepTriangle(hideArea(p00.xy, p11.xy, p01.xy), info.z));
    vec2 lo = min(min(p00.xy, p10.xy), min(p01.xy, p11.xy));
    vec2 hi = max(max(p00.xy, p10.xy), max(p01.xy, p11.xy));
    // Pixel q holds samples in [q, q+1): the rectangle is floor(lo) .. floor(hi), clamped.
    vec2 rlo = max(floor(lo) - vec2(pc.rx0, pc.ry0), vec2(0.0));
    vec2 rhi = min(floor(hi) - vec2(pc.rx0, pc.ry0), vec2(pc.rw - 1, pc.rh - 1));
    keep = keep && all(lessThanEqual(rlo, rhi));
    if (keep) {
      // Opacities matter only in a grid with a transparent vertex; elsewhere the corners are
      // read at vertex 0. lavapipe performs the reads whatever the condition (NIR flattens it,
      // gallivm runs masked-off code), and they would touch the verts1/verts2 rows that
      // project.comp leaves unwritten (19 MB of the 1080p frame's memory). The index is masked
      // with the flag (the sign bit): a select on the condition itself is folded away where
      // the condition holds.
      const uint mask = uint(int(info.z) >> 31);
      const uint c00 = v00 & mask, cnu = nu & mask;
      bool transparent = pc.allLayered != 0u ||
                         (mask != 0u &&
                          !(opaque(c00) && opaque(c00 + 1u) && opaque(c00 + cnu) &&
                            opaque(c00 + cnu + 1u)));
      uvec2 l = uvec2(rlo), h = uvec2(rhi);
      rect = uvec2(l.x | (l.y << 16), h.x | (h.y << 16) | (transparent ? HIDE_RECT_TRANSPARENT : 0u));
      if (transparent)
        for (uint y = l.y; y <= h.y; ++y)
          for (uint x = l.x; x <= h.x; ++x) atomicAdd(counts[y * uint(pc.rw) + x], 1u);
      tileLo = l / HIDE_TILE;
      tileHi = h / HIDE_TILE;
      visible = 1u;
      transparentCount = transparent ? 1u : 0u;
      if (!transparent) {
        row0 = l.y;
        row1 = h.y;
        // The strata raster.comp will test: about 16 a pixel of area and 4 a pixel of
        // perimeter with 4 x 4 samples (22 a micropolygon at 1080p: 18.8M strata for 853k);
        // the micropolygons' rectangles overrated the slivers along silhouettes by half.
        float a = 0.5 * (abs(hideArea(p00.xy, p10.xy, p11.xy)) + abs(hideArea(p00.xy, p11.xy, p01.xy)));
        float perimeter = distance(p00.xy, p10.xy) + distance(p10.xy, p11.xy) +
                          distance(p11.xy, p01.xy) + distance(p01.xy, p00.xy);
        cost = uint(min(16.0 * a + 4.0 * perimeter, 1023.0)) + 1u;
        smoothCount = (info.z & TSL_GRID_CONSTANT_SHADING) == 0u ? 1u : 0u;
      }
    }
  }
  if (slot < pc.numSlots) rects[v00] = rect;
  visible = subgroupAdd(visible);
  transparentCount = subgroupAdd(transparentCount);
  smoothCount = subgroupAdd(smoothCount);
  row0 = subgroupMin(row0);
  row1 = subgroupMax(row1);
  cost = subgroupAdd(cost);
  // Occupancy: each kept micropolygon marks the tiles of its own rectangle (1-4 stores, lane
  // by lane on lavapipe; a subgroup's union marked one tile a lane cost as much in reductions
  // and marks more).
  const uint tilesX = (uint(pc.rw) + HIDE_TILE - 1u) / HIDE_TILE;
  for (uint ty = tileLo.y; ty <= tileHi.y; ++ty)
    for (uint tx = tileLo.x; tx <= tileHi.x; ++tx) tileFlags[ty * tilesX + tx] = 1u;
  if (subgroupElect() && visible != 0u) {
    atomicMax(slotRows[4u * slot], ~row0);
    atomicMax(slotRows[4u * slot + 1u], row1);
    atomicAdd(slotRows[4u * slot + 2u], cost);
    atomicAdd(slotRows[4u * slot + 3u], visible | transparentCount << 8 | smoothCount << 16);
  }
  if (k == 0u && slot < pc.numSlots) atomicAdd(stats[0], info.w);
}
