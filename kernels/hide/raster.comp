#version 450
// resolve() step 3, opaque micropolygons: one invocation per micropolygon (one workgroup per
// pooled grid, invocation k = the micropolygon whose corner is vertex k, as setup.comp). It
// walks the rows of strata of its pixel rectangle that lie in the band, in each only the
// strata between its edges (slabExtent), tests each with the same inside test, shared-edge
// rule and depth interpolation as the layered compositor (micropolygon.glsl: hideCoverage,
// hideCoverageDepth), and keeps the
// nearest hit per sample with a 64-bit atomicMin of (depth key << 32 | micropolygon name << 1
// | triangle) (common.glsl).
// The first micropolygon to hit a sample (atomicMin returned "empty") writes its colour
// (Gouraud over the covering triangle); a later hit that
// wins (replaces a nearer key) marks the sample contested (a bit per sample, words of 32),
// contest_list.comp lists the words with bits set, and resolve.comp recomputes the contested
// samples' colours from the final keys. A later hit that loses changes nothing. So with no overdraw
// (closed opaque surfaces after culling) no sample is visited twice. No per-pixel candidate lists: the
// cost is one set-up per micropolygon plus a few edge tests per covered stratum.
// SMOOTH_RASTER 0 (no smooth-shaded opaque micropolygon in the frame): the loop only keeps
// the nearest key; colours come by the key's name (mpColour, project.comp),
// so nothing is contested. SMOOTH_RASTER 1: as above for "constant" micropolygons, and smooth
// ones set HIDE_KEY_OWN_COLOUR in their keys and store their colour on a first hit.
// Defines from the host: XS, YS (PixelSamples), SPP = XS * YS, SMOOTH_RASTER.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "hide/common.glsl"

layout(local_size_x = 256) in;
#include "hide/pool.glsl"  // bindings 0-3
layout(binding = 4) uniform usamplerBuffer rects;  // RG32UI (setup.comp)
layout(std430, binding = 5) buffer Keys { uint64_t keys[]; };
layout(std430, binding = 6) buffer Stats { uint stats[]; };
layout(std430, binding = 7) writeonly buffer SampleColor { vec4 sampleColor[]; };
// Contested sample bits: word pixInBand * MASK_WORDS + s / 32, bit s % 32.
layout(std430, binding = 8) buffer Contested { uint contested[]; };
// band_bin.comp: the slots touching each band, and per band (texels 2 band, 2 band + 1) their
// count, where band_args.comp split the list, and the dispatch arguments.
layout(binding = 9) uniform usamplerBuffer bandSlots;  // R32UI
layout(binding = 10) uniform usamplerBuffer bandInfo;  // RGBA32UI

#include "hide/micropolygon.glsl"

layout(push_constant) uniform Push {
  int rx0, ry0;     // sampling region origin (pixels, full image)
  uint rw;          // region width
  uint row0, row1;  // band: region rows [row0, row1)
  uint numSlots, seed, jitter;
  float nearClip, farClip;
  uint band, binned;  // binned = 0: workgroup g runs slot g (no band lists)
} pc;

// Strata [s0, s1] of one axis (region-relative, n per pixel) that the bound [lo, hi] can
// reach, clamped to the pixels [q0, q1]. Widened by a margin that covers the rounding of the
// sample positions, so no sample inside the bound is skipped (skipping is only an
// optimisation: the inside test decides).
ivec2 strataRange(float lo, float hi, int origin, uint q0, uint q1, uint n) {
  float margin = 0.05 + float(n) * (max(abs(lo), abs(hi)) + 1.0) * 4.0e-7;
  int s0 = int(floor((lo - float(origin)) * float(n) - margin));
  int s1 = int(floor((hi - float(origin)) * float(n) + margin));
  return ivec2(max(s0, int(q0 * n)), min(s1, int(q1 * n + n - 1u)));
}

// An edge of a micropolygon as the row walk clips it (slabExtent).
struct SlabEdge {
  vec2 a;
  float ylo, yhi, xlo, xhi, slope;
  bool steep;  // |dx| <= 16 |dy|: x is interpolated along y; else the edge's whole x range
  float widen;  // bound on the rounding of an interpolated x (a few ulps times the slope)
};
SlabEdge slabEdge(vec2 a, vec2 b) {
  SlabEdge e;
  e.a = a;
  e.ylo = min(a.y, b.y);
  e.yhi = max(a.y, b.y);
  e.xlo = min(a.x, b.x);
  e.xhi = max(a.x, b.x);
  float dx = b.x - a.x, dy = b.y - a.y;
  // A flat edge's interpolated x would amplify the rounding of y by its slope: it counts
  // with its whole x range instead (it spans little more than one row anyway), and so does a
  // collapsed one (a pole's: 0 / 0 would make the row's extent NaN).
  e.steep = abs(dy) > 0.0 && abs(dx) <= 16.0 * abs(dy);
  e.slope = e.steep ? dx / dy : 0.0;
  vec2 m = max(abs(a), abs(b));
  e.widen = (abs(e.slope) + 1.0) * (max(m.x, m.y) + 1.0) * 5.0e-7;
  return e;
}
// xr widened by the x range of edge e within the rows [ya, yb] (unchanged when e misses
// them). The union over the five edges bounds both triangles within the rows: a polygon's
// extreme x in a horizontal slab lies on its boundary. The interpolated ends are widened by
// their rounding and clamped to the edge's own x range, which holds the exact ones.
vec2 slabExtent(vec2 xr, SlabEdge e, float ya, float yb) {
  float lo = max(ya, e.ylo), hi = min(yb, e.yhi);
  float xa = e.a.x + (lo - e.a.y) * e.slope, xb = e.a.x + (hi - e.a.y) * e.slope;
  float l = e.steep ? max(min(xa, xb) - e.widen, e.xlo) : e.xlo;
  float h = e.steep ? min(max(xa, xb) + e.widen, e.xhi) : e.xhi;
  return lo <= hi ? vec2(min(xr.x, l), max(xr.y, h)) : xr;
}

void main() {
  uint group = hideGroupIndex(), slot = group;
  if (pc.binned != 0u) {
    // The band's list, split where its cost halves (band_args.comp): the first half of the
    // workgroups runs the entries before the split, the second half those after it.
    uvec2 listed = texelFetch(bandInfo, int(2u * pc.band)).xy;  // count, split
    uint count = listed.x, split = listed.y, half0 = max(split, count - split);
    uint entry = group < half0 ? (group < split ? group : HIDE_INVALID)
                               : (group - half0 < count - split ? split + group - half0 : HIDE_INVALID);
    // (The fetch runs whatever the condition on lavapipe: its index stays in the list.)
    uint at = pc.band * pc.numSlots + (entry != HIDE_INVALID ? entry : 0u);
    slot = entry != HIDE_INVALID ? texelFetch(bandSlots, int(at)).x : HIDE_INVALID;
  }
  uint k = gl_LocalInvocationID.x;
  uint hits = 0u;
  uint v00 = slot * HIDE_POOL_VERTS + k;
  uvec2 r = slot < pc.numSlots ? texelFetch(rects, int(v00)).xy : uvec2(HIDE_INVALID);
  bool live = r.x != HIDE_INVALID && (r.y & HIDE_RECT_TRANSPARENT) == 0u;
  uint x0 = r.x & 0xFFFFu, y0 = max(r.x >> 16, pc.row0);
  uint x1 = r.y & 0x7FFFu, y1 = min(r.y >> 16, pc.row1 - 1u);
  if (live && y0 <= y1) {
    Micropolygon m = hideLoadMicropolygon(v00);
    uint nu = m.nu;
    vec4 a00 = hideVerts0(v00), a10 = hideVerts0(v00 + 1u), a01 = hideVerts0(v00 + nu),
         a11 = hideVerts0(v00 + nu + 1u);
    vec2 p00 = a00.xy, p10 = a10.xy, p01 = a01.xy, p11 = a11.xy;
    vec2 lo = min(min(p00, p10), min(p01, p11)), hi = max(max(p00, p10), max(p01, p11));
    bool jitter = pc.jitter != 0u;
    // The push constants the loops use, read once: on lavapipe each read is a load that LLVM
    // may not reuse across the loop's atomics (they might alias it), and its passes move no
    // invariant out of a loop, so the seed's hash term was recomputed at every stratum
    // (raster 174 -> 155 ms at 1080p).
    const int rx0 = pc.rx0, ry0 = pc.ry0;
    const uint rw = pc.rw, row0 = pc.row0;
    const float nearClip = pc.nearClip, farClip = pc.farClip;
    const uint seedKey = hideSeedKey(pc.seed);
    vec4 zA, zB;
    hideDepthFactors(m, zA, zB);
#if SMOOTH_RASTER
    uint own = m.constantShading ? 0u : HIDE_KEY_OWN_COLOUR;
    // Corner colours, for a smooth micropolygon's first hits (read once, not per sample).
    vec4 b00 = hideVerts1(v00), b10 = hideVerts1(v00 + 1u), b01 = hideVerts1(v00 + nu),
         b11 = hideVerts1(v00 + nu + 1u);
    vec3 c00 = vec3(a00.w, b00.xy), c10 = vec3(a10.w, b10.xy);
    vec3 c01 = vec3(a01.w, b01.xy), c11 = vec3(a11.w, b11.xy);
#else
    const uint own = 0u;  // (the host picks this variant when no opaque grid is smooth)
#endif
    ivec2 gx = strataRange(lo.x, hi.x, rx0, x0, x1, XS);
    ivec2 gy = strataRange(lo.y, hi.y, ry0, y0, y1, YS);
    // Row by row of strata, only the strata between the micropolygon's leftmost and
    // rightmost edge points within the row (its bound held three times as many strata as it
    // covers samples at 1080p: slivers along silhouettes, diagonal grids).
    SlabEdge e0 = slabEdge(p00, p10), e1 = slabEdge(p10, p11), e2 = slabEdge(p00, p11),
             e3 = slabEdge(p11, p01), e4 = slabEdge(p01, p00);
    // Sample rows are placed with rounding: the slab is widened by a few units in the last
    // place of the coordinates.
    float epsY = (max(abs(lo.y), abs(hi.y)) + 1.0) * 1.0e-6;
    for (int j = gy.x; j <= gy.y; ++j) {
      float ya = float(ry0) + float(j) / float(YS) - epsY;
      float yb = float(ry0) + float(j + 1) / float(YS) + epsY;
      vec2 xr = vec2(3.0e38, -3.0e38);
      xr = slabExtent(xr, e0, ya, yb);
      xr = slabExtent(xr, e1, ya, yb);
      xr = slabExtent(xr, e2, ya, yb);
      xr = slabExtent(xr, e3, ya, yb);
      xr = slabExtent(xr, e4, ya, yb);
      ivec2 rx = xr.x <= xr.y ? strataRange(xr.x, xr.y, rx0, x0, x1, XS) : ivec2(0, -1);
      int i0 = max(rx.x, gx.x), i1 = min(rx.y, gx.y);
      uint y = uint(j) / YS, sy = uint(j) % YS;
      int py = ry0 + int(y);
      uint rowPixels = (y - row0) * rw;  // the band's pixels before row y
      for (int i = i0; i <= i1; ++i) {
        uint x = uint(i) / XS, sx = uint(i) % XS;
        int px = rx0 + int(x);
        uint s = sy * XS + sx;
        vec2 p = hideSamplePositionFromKey(px, py, hidePixelKeyOfSeedKey(px, py, seedKey), s, sx,
                                           sy, XS, YS, jitter);
        Coverage c = hideCoverage(m, p);
        if (!(c.inA || c.inB)) continue;
        uint triangle = c.inA ? 0u : 1u;
        float z = hideCoverageDepth(c, zA, zB);
        if (!(z >= nearClip && z <= farClip)) continue;
        ++hits;
        uint pixInBand = rowPixels + x;
        uint64_t mine = (uint64_t(hideDepthKey(z)) << 32) | uint64_t(v00 << 1 | triangle | own);
#if SMOOTH_RASTER
        uint64_t previous = atomicMin(keys[pixInBand * SPP + s], mine);
        if (previous == ~uint64_t(0)) {
          if (own != 0u) {
            vec4 wts = hideCoverageWeights(m, c);
            sampleColor[pixInBand * SPP + s] =
                vec4(wts.x * c00 + wts.y * c10 + wts.z * c01 + wts.w * c11, 1.0);
          }
        } else if (mine < previous) {
          atomicOr(contested[pixInBand * MASK_WORDS + s / 32u], 1u << (s % 32u));
        }
#else
        atomicMin(keys[pixInBand * SPP + s], mine);
#endif
      }
    }
  }
  // No barrier (llvmpipe runs a workgroup's barriers as coroutine switches): one atomic per
  // subgroup.
  uint total = subgroupAdd(hits);
  if (subgroupElect() && total != 0u) atomicAdd(stats[2], total);
}
