#version 450
// resolve() step 5, pixels with transparent candidates: one invocation per sample of a band.
// The candidate lists hold only the transparent micropolygons (some corner Oi < OPAQUE); the
// nearest opaque micropolygon of the sample was found by raster.comp and shaded by
// resolve.comp (its depth key and colour are this kernel's starting point). Tests the
// sample against every candidate of its pixel (two triangles each, the shared edge rule of
// common.glsl) and composites what covers it front to back in (depth, id) order:
//   - the nearest opaque hit (Oi >= OPAQUE in every channel, which a "transparent"
//     micropolygon can also give where its opaque corners dominate) hides what is behind it;
//   - the MAX_LAYERS nearest transparent hits in front of it are kept sorted;
//   - when more transparent hits exist, they are found again in depth order by re-scanning
//     the candidates ("peeling") and merged under the farthest kept layer, until the
//     accumulated opacity reaches OPAQUE. So the result is exact and does not depend on the
//     (unordered) candidate lists; the layer array only bounds per-sample memory.
// Writes premultiplied RGBA and the sample's depth (the nearest layer whose own opacity
// reaches zThreshold in every channel) as the high word of its key, HIDE_KEY_OWN_COLOUR as the
// low word. "Constant" micropolygons composite with the mean of their corners (hideShade).
// Defines from the host: MAX_LAYERS.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "hide/common.glsl"

layout(local_size_x = 64) in;
#include "hide/pool.glsl"  // bindings 0-3
layout(std430, binding = 4) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 5) readonly buffer Entries { uint entries[]; };
layout(std430, binding = 6) buffer SampleColor { vec4 sampleColor[]; };
layout(std430, binding = 7) buffer Keys { uint64_t keys[]; };
layout(std430, binding = 8) buffer Stats { uint stats[]; };
// The constant colours of "constant" micropolygons (project.comp), for the raster's winner.
layout(binding = 9) uniform samplerBuffer mpColour;  // RGBA32F

#include "hide/micropolygon.glsl"

layout(push_constant) uniform Push {
  int rx0, ry0;     // sampling region origin (pixels, full image)
  uint rw;          // region width
  uint row0, rows;  // band: region rows [row0, row0 + rows)
  uint entryBase;   // offsets[] value of the band's first entry
  uint xs, ys, seed;
  float nearClip, farClip, zThreshold;
  uint jitter, pad;
} pc;

#define OPAQUE HIDE_OPAQUE
#define INF uintBitsToFloat(0x7F800000u)
const int MAX_PEEL = 1024;  // bounds the exact merge of layers beyond MAX_LAYERS
shared uint sharedHits;

// Layer a is in front of layer b when (z, id) is lexicographically smaller.
bool inFront(float za, uint ida, float zb, uint idb) { return za < zb || (za == zb && ida < idb); }

// Coverage of sample p by micropolygon `id` (its corner vertex): depth and corner weights.
bool hitTest(uint id, vec2 p, out float z, out vec4 w, out Micropolygon m) {
  m = hideLoadMicropolygon(id);
  z = INF;
  Coverage c = hideCoverage(m, p);
  w = hideCoverageWeights(m, c);
  if (!(c.inA || c.inB)) return false;
  vec4 zA, zB;
  hideDepthFactors(m, zA, zB);
  z = hideCoverageDepth(c, zA, zB);
  return z >= pc.nearClip && z <= pc.farClip;
}

float lz[MAX_LAYERS];
uint lid[MAX_LAYERS];
vec3 lc[MAX_LAYERS];
vec3 lo[MAX_LAYERS];

void main() {
  if (gl_LocalInvocationID.x == 0u) {
    sharedHits = 0u;
  }
  barrier();
  uint spp = pc.xs * pc.ys;
  uint gid = hideGroupIndex() * 64u + gl_LocalInvocationID.x;
  uint pixInBand = gid / spp, s = gid % spp;
  uint hits = 0u;
  bool valid = pixInBand < pc.rows * pc.rw;
  if (valid) {
    uint pix = (pc.row0 + pixInBand / pc.rw) * pc.rw + pixInBand % pc.rw;
    valid = offsets[pix + 1u] != offsets[pix];
  }
  if (valid) {
    uint row = pc.row0 + pixInBand / pc.rw, col = pixInBand % pc.rw;
    vec2 p = hideSamplePosition(pc.rx0 + int(col), pc.ry0 + int(row), s, pc.xs, pc.ys, pc.seed, pc.jitter != 0u);
    uint pix = row * pc.rw + col;
    uint e0 = offsets[pix] - pc.entryBase, e1 = offsets[pix + 1u] - pc.entryBase;

    // Nearest opaque hit: raster.comp's winner, or a candidate opaque at this sample.
    uint64_t key = keys[gid];
    uint zKeyO = uint(key >> 32);
    float zO = hideDepthFromKey(zKeyO);
    uint idO = zKeyO == HIDE_KEY_EMPTY ? HIDE_INVALID : (uint(key) & ~HIDE_KEY_OWN_COLOUR) >> 1;
    vec3 cO = (uint(key) & HIDE_KEY_OWN_COLOUR) != 0u
                  ? sampleColor[gid].rgb
                  : texelFetch(mpColour, int(idO == HIDE_INVALID ? 0u : idO)).rgb;
    int nl = 0;
    bool overflow = false;  // transparent hits beyond the kept layers exist
    for (uint e = e0; e < e1; ++e) {
      uint id = entries[e] & ~HIDE_ENTRY_TRANSPARENT;
      float z;
      vec4 w;
      Micropolygon m;
      if (!hitTest(id, p, z, w, m)) continue;
      ++hits;
      if (!inFront(z, id, zO, idO)) continue;
      if (nl == MAX_LAYERS && !inFront(z, id, lz[nl - 1], lid[nl - 1])) {
        // Behind every kept layer: only an opaque hit matters now, else peel it later.
        vec3 c, op;
        hideShade(m, w, c, op);
        if (all(greaterThanEqual(op, vec3(OPAQUE)))) {
          zO = z;
          idO = id;
          cO = c;
        } else {
          overflow = true;
        }
        continue;
      }
      vec3 c, op;
      hideShade(m, w, c, op);
      if (all(greaterThanEqual(op, vec3(OPAQUE)))) {
        zO = z;
        idO = id;
        cO = c;
        while (nl > 0 && !inFront(lz[nl - 1], lid[nl - 1], zO, idO)) --nl;
        continue;
      }
      // Insert in (z, id) order; when full the farthest kept layer drops out (peeled later).
      if (nl == MAX_LAYERS) {
        overflow = true;
        --nl;
      }
      int k = nl;
      while (k > 0 && inFront(z, id, lz[k - 1], lid[k - 1])) {
        lz[k] = lz[k - 1];
        lid[k] = lid[k - 1];
        lc[k] = lc[k - 1];
        lo[k] = lo[k - 1];
        --k;
      }
      lz[k] = z;
      lid[k] = id;
      lc[k] = c;
      lo[k] = op;
      ++nl;
    }
    if (overflow) {
      // Drop layers now behind the opaque hit, then merge what lies beyond the kept layers,
      // nearest first, under the farthest kept one.
      while (nl > 0 && !inFront(lz[nl - 1], lid[nl - 1], zO, idO)) --nl;
      if (nl == MAX_LAYERS) {
        float lastZ = lz[nl - 1];
        uint lastId = lid[nl - 1];
        for (int pass = 0; pass < MAX_PEEL; ++pass) {
          vec3 T = vec3(1.0);
          for (int l = 0; l < nl; ++l) T *= 1.0 - lo[l];
          if (all(lessThanEqual(T, vec3(1.0 - OPAQUE)))) break;
          float bz = zO;
          uint bid = idO;
          vec4 bw = vec4(0.0);
          Micropolygon bm;
          for (uint e = e0; e < e1; ++e) {
            uint id = entries[e] & ~HIDE_ENTRY_TRANSPARENT;
            float z;
            vec4 w;
            Micropolygon m;
            if (!hitTest(id, p, z, w, m)) continue;
            if (inFront(lastZ, lastId, z, id) && inFront(z, id, bz, bid)) {
              bz = z;
              bid = id;
              bm = m;
              bw = w;
            }
          }
          if (bid == idO) break;  // nothing left in front of the opaque hit
          vec3 c, op;
          hideShade(bm, bw, c, op);
          lc[nl - 1] += (1.0 - lo[nl - 1]) * c;
          lo[nl - 1] += (1.0 - lo[nl - 1]) * op;
          lastZ = bz;
          lastId = bid;
        }
      }
    }

    vec3 C = vec3(0.0), O = vec3(0.0);
    float zOut = INF;
    bool done = false;
    for (int l = 0; l < nl; ++l) {
      C += (1.0 - O) * lc[l];
      O += (1.0 - O) * lo[l];
      if (zOut == INF && all(greaterThanEqual(lo[l], vec3(pc.zThreshold)))) zOut = lz[l];
      if (all(greaterThanEqual(O, vec3(OPAQUE)))) {
        done = true;
        break;
      }
    }
    if (!done && idO != HIDE_INVALID) {
      C += (1.0 - O) * cO;
      O = vec3(1.0);
      if (zOut == INF) zOut = zO;
    }
    sampleColor[gid] = vec4(C, (O.r + O.g + O.b) * (1.0 / 3.0));
    // The colour is the sample's own now (HIDE_KEY_OWN_COLOUR), whatever its depth.
    keys[gid] = uint64_t(zOut == INF ? HIDE_KEY_EMPTY : hideDepthKey(zOut)) << 32 |
                uint64_t(HIDE_KEY_OWN_COLOUR);
  }
  if (hits != 0u) atomicAdd(sharedHits, hits);
  barrier();
  if (gl_LocalInvocationID.x == 0u) {
    if (sharedHits != 0u) atomicAdd(stats[2], sharedHits);
  }
}
