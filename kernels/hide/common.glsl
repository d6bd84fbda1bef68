// Shared definitions of the hider kernels (kernels/hide/*.comp, kernels/filter/*.comp).
// The host prepends "#define" lines for the options compiled into a pipeline.
//
// Micropolygon pool: one slot of 256 vertices per hidden grid (TSL_MAX_GRID_POINTS); a
// micropolygon is named by its corner vertex v00 = slot * 256 + j * nu + i (slot = v00 >> 8).
// A vertex is 36 bytes in three buffers, so the coverage test reads only the first:
//   verts0[v] = (raster x, raster y, camera z, Ci.r), verts1[v] = (Ci.g, Ci.b, Oi.r, Oi.g),
//   verts2[v] = Oi.b, all float bits; verts1 and verts2 are written only for grids that are
//   smooth-shaded or not known to be opaque (project.comp, TSL_GRID_OPAQUE). mpColour[v00] (a
//   fourth buffer, RGBA32F): the constant colour of micropolygon v00.
// gridInfo[slot] = (nu, nv, flags (TSL_GRID_* | HIDE_GRID_TRANSPARENT), micropolygon count).

#include "include/tessera/shading_abi.h"

#define HIDE_POOL_VERTS 256u
// Occupancy tiles (setup.comp marks the tiles of the sampling region that some kept
// micropolygon's pixel rectangle reaches; the filter skips blocks whose footprint reaches none):
// HIDE_TILE x HIDE_TILE pixels, row-major over the region, ceil(width / HIDE_TILE) a row.
#define HIDE_TILE 4u
#define HIDE_INVALID 0xFFFFFFFFu
// A layer with opacity at least this in every channel is opaque (hides what is behind).
#define HIDE_OPAQUE 0.9999
// Candidate-list entries are a micropolygon's corner vertex v00 (its name) with this bit set
// when it is transparent somewhere (any corner Oi < HIDE_OPAQUE); the same bit marks rects.
#define HIDE_ENTRY_TRANSPARENT 0x80000000u
#define HIDE_RECT_TRANSPARENT 0x00008000u
// gridInfo flag set by project.comp when some vertex of the grid has Oi < HIDE_OPAQUE: the
// set-up pass reads the vertices' opacities only in such grids.
#define HIDE_GRID_TRANSPARENT 0x80000000u

uint hideHash(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Jittered stratified sample s (stratum s % xs, s / xs) of pixel (px, py), deterministic from
// the seed, the pixel and s: pixel (px, py) + hideSampleOffset(hidePixelKey(px, py, seed), s).
// Offsets lie strictly inside the pixel; without jitter samples sit at the stratum centres.
// One round of the hash per sample, on a key unique per (pixel, sample) (|px|, |py| < 32768)
// mixed with the seed: the raster and filter passes evaluate it for every stratum they test,
// and a second round per pixel (a hash of the pixel, then one of it and s) cost the raster
// a tenth of its time on lavapipe.
uint hideSeedKey(uint seed) { return seed * 0x9E3779B1u + 0x632BE5ABu; }
uint hidePixelKeyOfSeedKey(int px, int py, uint seedKey) {
  return (uint(px) + (uint(py) << 16)) ^ seedKey;
}
uint hidePixelKey(int px, int py, uint seed) {
  return hidePixelKeyOfSeedKey(px, py, hideSeedKey(seed));
}
// Sample s = sy * xs + sx: the callers pass the stratum (sx, sy) so that no lane divides.
// `precise` everywhere: every kernel (opaque raster, resolve, layered compositor, filter)
// must compute bit-identical positions, or a sample on an edge shared by an opaque and a
// transparent micropolygon could be counted by both or neither.
vec2 hideSampleOffset(uint pixelKey, uint s, uint sx, uint sy, uint xs, uint ys, bool jitter) {
  precise vec2 j = vec2(0.5);
  if (jitter) {
    uint h = hideHash(pixelKey ^ (s * 0x85EBCA77u));
    j = (vec2(float(h & 0xFFFFu), float(h >> 16)) + 0.5) * (1.0 / 65536.0);
  }
  precise vec2 r = (vec2(sx, sy) + j) / vec2(xs, ys);
  return r;
}
vec2 hideSamplePositionFromKey(int px, int py, uint pixelKey, uint s, uint sx, uint sy, uint xs,
                               uint ys, bool jitter) {
  precise vec2 r = vec2(px, py) + hideSampleOffset(pixelKey, s, sx, sy, xs, ys, jitter);
  return r;
}
vec2 hideSamplePosition(int px, int py, uint s, uint xs, uint ys, uint seed, bool jitter) {
  return hideSamplePositionFromKey(px, py, hidePixelKey(px, py, seed), s, s % xs, s / xs, xs,
                                   ys, jitter);
}

// Opaque depth buffer (kernels/hide/raster.comp): one 64-bit key per sample, (depth key << 32)
// | (micropolygon name (its corner vertex v00) << 1 | triangle), so a 64-bit atomicMin keeps
// the nearest hit in (depth, id) order, the order the layered compositor uses (the two
// triangles of a micropolygon never cover the same sample). HIDE_KEY_EMPTY: no hit.
// The depth key orders like the float (negative depths included: orthographic cameras may
// clip behind z = 0); -0 becomes +0 so that equal depths compare equal.
#define HIDE_KEY_EMPTY 0xFFFFFFFFu
// The key's low word also says where the sample's colour is: with HIDE_KEY_OWN_COLOUR set, in
// the band's sampleColor array (a smooth-shaded winner: raster.comp's first hit or
// resolve.comp; a layered result of sample.comp, whose low word is just this bit); without it,
// the winner is shaded "constant" and its colour is mpColour[name] (project.comp). Names stay
// below 2^30 (the pool's size is bounded by the binding range), so the bit is free. A low word
// of all ones: no hit.
#define HIDE_KEY_OWN_COLOUR 0x80000000u
uint hideDepthKey(float z) {
  uint b = floatBitsToUint(z);
  if ((b & 0x7FFFFFFFu) == 0u) b = 0u;
  return (b & 0x80000000u) != 0u ? ~b : b | 0x80000000u;
}
float hideDepthFromKey(uint k) {
  if (k == HIDE_KEY_EMPTY) return uintBitsToFloat(0x7F800000u);
  return uintBitsToFloat((k & 0x80000000u) != 0u ? k & 0x7FFFFFFFu : ~k);
}

// Linear workgroup index of a 2-D dispatch (the host splits big dispatches into rows of at
// most 65535 workgroups, the guaranteed minimum of maxComputeWorkGroupCount).
uint hideGroupIndex() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

// Raster-space edge function of the directed edge a -> b at p: positive when p lies on the
// side where cross2d(b - a, p - a) > 0 (x right, y down). The coverage test evaluates it with
// the edge's endpoints in a canonical (lexicographic) order and negates where needed
// (micropolygon.glsl, hideSetupEdge), so the two micropolygons that share an edge compute
// bitwise opposite values: a sample on a shared edge is never missed by both (no pinholes)
// nor counted by both. `precise` stops the compiler from contracting the two products
// differently in different places.
float hideEdgeRaw(vec2 a, vec2 b, vec2 p) {
  precise float r = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
  return r;
}
float hideArea(vec2 a, vec2 b, vec2 c) {
  precise float r = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return r;
}
// Tie rule for a sample exactly on an edge (value 0): the sample belongs to the triangle
// lying in the direction (-1, -eps) from it, i.e. as if it were nudged left (and a hair up).
// `d` is the edge direction with the triangle's interior on its positive side.
bool hideTieInside(vec2 d) { return d.y > 0.0 || (d.y == 0.0 && d.x < 0.0); }

// Which of the two triangles of a micropolygon are kept: triangle A = (v00, v10, v11),
// triangle B = (v00, v11, v01). A triangle faces the camera when its raster-space area (in
// that vertex order, x right, y down) is positive; TSL_GRID_FLIP_NORMALS reverses the rule,
// TSL_GRID_TWO_SIDED keeps both, unless TSL_GRID_HIDDEN_BACK says the back (by the outward
// normal: dPdu x dPdv, reversed by TSL_GRID_OUTWARD_FLIP) is hidden by the front anyway.
// Zero-area triangles cover nothing.
bool hideKeepTriangle(float area, uint flags) {
  if (area == 0.0 || isnan(area)) return false;
  if ((flags & TSL_GRID_HIDDEN_BACK) != 0u)
    return (area > 0.0) != ((flags & TSL_GRID_OUTWARD_FLIP) != 0u);
  if ((flags & TSL_GRID_TWO_SIDED) != 0u) return true;
  bool front = area > 0.0;
  if ((flags & TSL_GRID_FLIP_NORMALS) != 0u) front = !front;
  return front;
}
