#version 450
// resolve() last step: the pixel filter. One invocation per block of BLOCK_X x BLOCK_Y output
// pixels of a band (runtime/hider/Hider.h kFilterBlockX, kFilterBlockY): the weighted average
// of the samples of the neighbouring pixels within the filter's support
// (|dx| <= xwidth/2, |dy| <= ywidth/2 from the pixel centre), normalised by the sum of the
// weights; premultiplied RGBA. Depth is the nearest sample inside the pixel itself
// (a "min" depth filter: filtering depth across an edge would invent depths).
// A sample's colour (hide/common.glsl, HIDE_KEY_OWN_COLOUR): COLOUR_SOURCE 0, its own
// (sampleColor, zero where nothing was hit: frames without "constant" opaque micropolygons);
// 1, its winner's constant colour by the key's name (mpColour: frames whose opaque
// micropolygons are all "constant", without layered pixels); 2, either, as the key says.
// Defines from the host: FILTER (0 box, 1 triangle, 2 catmull-rom, 3 gaussian, 4 sinc,
// 5 disk, 6 mitchell), XS and YS (PixelSamples), COLOUR_SOURCE, DEPTH (0: no display of the
// frame asks for depth, outDepth is not written), QUANTIZE (1 or 2: the colour is written as
// the frame's display would store it, RGBA 8-bit quantized with its dither, see
// quantizeRgba8; 1 where empty pixels quantize to 0 whatever the noise, so skipped blocks
// leave the zeros the output starts as, 2 where they must be written: a compile-time choice,
// because lavapipe runs the lane loops of stores under a branch that no lane takes),
// FILTER_REGIONS (the footprint's regions, runtime/hider/FilterRegions.h: accumulateRegion).
#ifndef QUANTIZE
#define QUANTIZE 0
#endif
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_control_flow_attributes : require
#include "hide/common.glsl"

layout(local_size_x = 64) in;
// The inputs are texel buffers (texelFetch): lavapipe gathers those for all lanes at once but
// reads storage buffers lane by lane, and the sample colours are most of this pass's loads.
layout(binding = 0) uniform samplerBuffer sampleColor;
// Sample keys as two words, low first: depth is the high word (raster.comp, sample.comp).
layout(binding = 1) uniform usamplerBuffer keys;
#if QUANTIZE
layout(std430, binding = 2) writeonly buffer OutBytes { uint outBytes[]; };  // R | G << 8 ...
#else
layout(std430, binding = 2) writeonly buffer OutColor { vec4 outColor[]; };
#endif
layout(std430, binding = 3) writeonly buffer OutDepth { float outDepth[]; };
layout(binding = 4) uniform usamplerBuffer tileFlags;  // occupancy tiles (setup.comp)
layout(binding = 5) uniform samplerBuffer mpColour;     // RGBA32F (project.comp)

vec4 sampleColourAt(uint at) {
#if COLOUR_SOURCE == 0
  return texelFetch(sampleColor, int(at));
#else
  uint low = texelFetch(keys, int(at)).x;
  uint name = (low & ~HIDE_KEY_OWN_COLOUR) >> 1;
  bool hit = low != HIDE_KEY_EMPTY;
  vec4 byName = texelFetch(mpColour, int(hit ? name : 0u));
#if COLOUR_SOURCE == 2
  if ((low & HIDE_KEY_OWN_COLOUR) != 0u) byName = texelFetch(sampleColor, int(at));
#endif
  return hit ? byName : vec4(0.0);
#endif
}

layout(push_constant) uniform Push {
  int rx0, ry0;       // sampling region origin (pixels, full image)
  uint rw;            // region width
  uint sampleRow0;    // first region row held in the sample buffers
  uint outRow0, outRows, outW;  // band of output rows (crop coordinates)
  uint mx, my;        // filter margin in pixels
  uint xs, ys, seed;
  float xwidth, ywidth;
  uint jitter;
  // QUANTIZE: RiQuantize "rgba" (one, min, max, dither amplitude), the displays' dither seed.
  float qOne, qMin, qMax, qDither;
  uint qSeed;
  // The first half of the workgroups filters blocks [0, splitBlock), the second half the
  // blocks from splitBlock on: where the band's estimated cost halves (Hider.cpp
  // filterSplit), for llvmpipe's threads each take a fixed half of the workgroups.
  uint splitBlock;
} pc;

// The displays' quantization (runtime/output/Display.cpp ditherNoise and prepare), bit for bit:
// the same hash, the same float operations in the same order (precise: no fused multiply-add),
// std::round's halves away from zero, std::clamp's comparisons. The four channels as one vector
// (channel c's noise hashes c + 1): per channel the same operations, and a quarter of the code,
// which lavapipe builds again every run (the per-channel version, unrolled over the block's
// outputs, was a third of the filter kernel's build).
uint quantizeRgba8(vec4 c, uint pixel) {
  uvec4 x = uvec4(pc.qSeed * 0x9E3779B1u ^ pixel * 0x85EBCA77u) ^ (uvec4(1u, 2u, 3u, 4u) * 0xC2B2AE3Du);
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  precise vec4 dither = vec4(x >> 8) * (2.0 / 16777216.0) - 1.0;
  precise vec4 noise = pc.qDither != 0.0 ? pc.qDither * dither : vec4(0.0);
  precise vec4 v = pc.qOne * c + noise;
  precise vec4 t = trunc(v);
  precise vec4 f = v - t;  // exact
  precise vec4 rounded = t + sign(v);
  t = mix(t, rounded, greaterThanEqual(abs(f), vec4(0.5)));
  vec4 q = mix(mix(t, vec4(pc.qMax), lessThan(vec4(pc.qMax), t)), vec4(pc.qMin),
               lessThan(t, vec4(pc.qMin)));
  uvec4 u = mix(uvec4(q), uvec4(0u), isnan(q));
  return u.x | u.y << 8 | u.z << 16 | u.w << 24;
}

const float PI = 3.14159265358979;

float mitchell1(float x) {  // Mitchell-Netravali, B = C = 1/3, support [-2, 2]
  const float B = 1.0 / 3.0, C = 1.0 / 3.0;
  x = abs(x);
  if (x < 1.0)
    return ((12.0 - 9.0 * B - 6.0 * C) * x * x * x + (-18.0 + 12.0 * B + 6.0 * C) * x * x +
            (6.0 - 2.0 * B)) / 6.0;
  if (x < 2.0)
    return ((-B - 6.0 * C) * x * x * x + (6.0 * B + 30.0 * C) * x * x +
            (-12.0 * B - 48.0 * C) * x + (8.0 * B + 24.0 * C)) / 6.0;
  return 0.0;
}
float sinc1(float x, float width) {  // RISpec sinc with the cosine window of Aqsis/PRMan 3.9
  if (x == 0.0) return 1.0;
  x *= PI;
  return cos(0.5 * x / width) * sin(x) / x;
}

// The RISpec filter functions of (x, y) offsets from the pixel centre; the support test is
// done by the caller.
float filterWeight(float x, float y) {
#if FILTER == 0
  return 1.0;
#elif FILTER == 1
  return (1.0 - abs(x) / (0.5 * pc.xwidth)) * (1.0 - abs(y) / (0.5 * pc.ywidth));
#elif FILTER == 2
  float r2 = x * x + y * y, r = sqrt(r2);
  return r >= 2.0 ? 0.0 : r < 1.0 ? (3.0 * r * r2 - 5.0 * r2 + 2.0) : (-r * r2 + 5.0 * r2 - 8.0 * r + 4.0);
#elif FILTER == 3
  // exp(-2 ((2x / xwidth)^2 + (2y / ywidth)^2)) as one exp2 of a per-frame quadratic form.
  const float k = -8.0 * 1.4426950408889634;  // -2 * 4 * log2(e)
  return exp2((k / (pc.xwidth * pc.xwidth)) * (x * x) + (k / (pc.ywidth * pc.ywidth)) * (y * y));
#elif FILTER == 4
  return sinc1(x, pc.xwidth) * sinc1(y, pc.ywidth);
#elif FILTER == 5
  float dx = x / (0.5 * pc.xwidth), dy = y / (0.5 * pc.ywidth);
  return dx * dx + dy * dy <= 1.0 ? 1.0 : 0.0;
#else
  return mitchell1(x * 4.0 / pc.xwidth) * mitchell1(y * 4.0 / pc.ywidth);
#endif
}

// One invocation filters a block of BLOCK_X x BLOCK_Y output pixels: each sample of the block's
// footprint is loaded and placed (jitter hash) once and weighted for the outputs whose support
// holds it, instead of once per output pixel (loads were half the pass on lavapipe).
#ifndef BLOCK_X
#define BLOCK_X 2u
#define BLOCK_Y 2u
#endif
const uint BX = BLOCK_X, BY = BLOCK_Y, BN = BLOCK_X * BLOCK_Y;

// The block being filtered (main sets them; accumulateRegion reads them once inlined): its
// first pixel (region column and row), the last footprint column and row it may read (the
// region's and the band's sample rows cut the footprint of blocks at their edges), and the
// weighted sums of its outputs.
int blockCol0, blockRow0, lastCol, lastRow;
vec4 sum[BN];
float wsum[BN];

// Output k's share of a sample at d (from the block's first output centre) of colour c, testing
// the support along x and y where asked.
void weigh(uint k, vec2 d, vec4 c, bool testX, bool testY, float hx, float hy) {
  uint i = k % BX, j = k / BX;
  bool inside = (!testX || abs(d.x - float(i)) <= hx) && (!testY || abs(d.y - float(j)) <= hy);
  vec2 dk = d - vec2(i, j);
  float w = filterWeight(dk.x, dk.y);
  if (inside) {
    sum[k] += w * c;
    wsum[k] += w;
  }
}

// The samples of strata columns [tx0, tx1) and rows [ty0, ty1) of the footprint (counted from
// its first pixel, mx columns and my rows before the block's), weighted for output (i, j) where
// bit i of maskX and bit j of maskY are set, testing the support along x where bit i of testX
// is set (y likewise) and taking it as holding the samples elsewhere: FILTER_REGIONS, from the
// host (runtime/hider/FilterRegions.h), calls this with constants, so each call compiles to
// a loop that computes only the weights its strata can take.
void accumulateRegion(int tx0, int tx1, uint maskX, uint testX, int ty0, int ty1, uint maskY,
                      uint testY) {
  const float hx = 0.5 * pc.xwidth, hy = 0.5 * pc.ywidth;
  const bool jitter = pc.jitter != 0u;
  const int firstCol = blockCol0 - int(pc.mx), firstRow = blockRow0 - int(pc.my);
  // The footprint's strata cut to the columns and rows held.
  const int tyEnd = min(ty1, (lastRow - firstRow + 1) * int(YS));
  const int txEnd = min(tx1, (lastCol - firstCol + 1) * int(XS));
  for (int ty = ty0; ty < tyEnd; ++ty) {
    int qy = firstRow + ty / int(YS);
    uint sy = uint(ty) % YS;
    for (int tx = tx0; tx < txEnd; ++tx) {
      int qx = firstCol + tx / int(XS);
      uint sx = uint(tx) % XS;
      uint s = sy * XS + sx;
      uint ph = hidePixelKey(pc.rx0 + qx, pc.ry0 + qy, pc.seed);
      // Pixel corner relative to the centre of the block's first output pixel.
      vec2 rel = vec2(float(qx - blockCol0), float(qy - blockRow0)) - 0.5;
      vec2 d = rel + hideSampleOffset(ph, s, sx, sy, XS, YS, jitter);
      vec4 c = sampleColourAt(((uint(qy) - pc.sampleRow0) * pc.rw + uint(qx)) * (XS * YS) + s);
      // Written out per output (a loop over them was left rolled, its masks tested at run
      // time): each call folds to nothing or to one weight.
#define OUTPUT(k)                                                                \
  if (k < BN && (((maskX >> (k % BX)) & (maskY >> (k / BX))) & 1u) != 0u)        \
    weigh(k, d, c, ((testX >> (k % BX)) & 1u) != 0u, ((testY >> (k / BX)) & 1u) != 0u, hx, hy);
      OUTPUT(0u) OUTPUT(1u) OUTPUT(2u) OUTPUT(3u) OUTPUT(4u) OUTPUT(5u) OUTPUT(6u) OUTPUT(7u)
#undef OUTPUT
    }
  }
}

// Whether output k of the block at (ox0, oy0) lies in the band (blocks at its right and
// bottom edges reach past it).
bool outputInBand(uint ox0, uint oy0, uint k) {
  return ox0 + k % BX < pc.outW && oy0 + k / BX < pc.outRow0 + pc.outRows;
}

void main() {
  uint blocksX = (pc.outW + BX - 1u) / BX, blocks = blocksX * ((pc.outRows + BY - 1u) / BY);
  // Workgroups in each half: as many as the larger side needs (the host dispatches twice that).
  uint firstGroups = max((pc.splitBlock + 63u) / 64u, (blocks - pc.splitBlock + 63u) / 64u);
  uint group = hideGroupIndex(), lane = gl_LocalInvocationID.x;
  bool first = group < firstGroups;
  uint gid = first ? group * 64u + lane : pc.splitBlock + (group - firstGroups) * 64u + lane;
  if (gid >= (first ? pc.splitBlock : blocks)) return;
  uint ox0 = (gid % blocksX) * BX, oy0 = pc.outRow0 + (gid / blocksX) * BY;
  // Region column/row of the block's first pixel: the region starts mx/my pixels before the
  // crop window. Samples held: region rows [sampleRow0, sampleRow1).
  int col0 = int(ox0 + pc.mx), row0 = int(oy0 + pc.my);
  uint sampleRow1 = pc.sampleRow0 + pc.outRows + 2u * pc.my;
  const uint spp = XS * YS;
  // Footprint of the block: region columns [col0 - mx, col0 + 1 + mx], rows likewise, cut to
  // the region and to the band's sample rows (only an output outside the image reaches out).
  int qx0 = col0 - int(pc.mx), qx1 = min(col0 + int(BX) - 1 + int(pc.mx), int(pc.rw) - 1);
  int qy0 = row0 - int(pc.my), qy1 = min(row0 + int(BY) - 1 + int(pc.my), int(sampleRow1) - 1);
  // No micropolygon reaches the footprint's occupancy tiles: the pixels are empty without
  // reading their samples, nor writing their colour (the host hands outColor over as zeros).
  // The host clears only the samples of occupied tiles and of those within this footprint's
  // reach of one (Hider.cpp dilateTiles): a block that reads at all reads cleared samples.
  uint candidates = 0u;
  const uint tilesX = (pc.rw + HIDE_TILE - 1u) / HIDE_TILE;
  for (uint ty = uint(qy0) / HIDE_TILE; ty <= uint(qy1) / HIDE_TILE; ++ty)
    for (uint tx = uint(qx0) / HIDE_TILE; tx <= uint(qx1) / HIDE_TILE; ++tx)
      candidates |= texelFetch(tileFlags, int(ty * tilesX + tx)).x;
  if (candidates == 0u) {
#if QUANTIZE == 2
    for (uint k = 0u; k < BN; ++k)
      if (outputInBand(ox0, oy0, k)) {
        uint o = (oy0 + k / BX) * pc.outW + ox0 + k % BX;
        outBytes[o] = quantizeRgba8(vec4(0.0), o);
      }
#endif
#if DEPTH
    for (uint k = 0u; k < BN; ++k)
      if (outputInBand(ox0, oy0, k)) outDepth[(oy0 + k / BX) * pc.outW + ox0 + k % BX] = uintBitsToFloat(0x7F800000u);
#endif
    return;
  }
  for (uint k = 0u; k < BN; ++k) {
    sum[k] = vec4(0.0);
    wsum[k] = 0.0;
  }
  blockCol0 = col0;
  blockRow0 = row0;
  lastCol = qx1;
  lastRow = qy1;
#ifndef FILTER_REGIONS
#error "FILTER_REGIONS: the host defines the footprint's regions (runtime/hider/FilterRegions.h)"
#endif
#define R(tx0, tx1, maskX, testX, ty0, ty1, maskY, testY) \
  accumulateRegion(tx0, tx1, maskX, testX, ty0, ty1, maskY, testY);
  FILTER_REGIONS
#undef R
  vec4 colours[BN];
  for (uint k = 0u; k < BN; ++k) colours[k] = wsum[k] != 0.0 ? sum[k] / wsum[k] : vec4(0.0);
  // The outputs written in a loop that is not unrolled: one copy of the quantization instead
  // of one per output (lavapipe builds the kernel every run). Its colour is picked by
  // selects: an array indexed by the loop's counter would live in scratch memory.
  [[dont_unroll]] for (uint k = 0u; k < BN; ++k) {
    uint ox = ox0 + k % BX, oy = oy0 + k / BX;
    if (!outputInBand(ox0, oy0, k)) continue;
    uint o = oy * pc.outW + ox;
    vec4 colour = colours[0];
    [[unroll]] for (uint j = 1u; j < BN; ++j) colour = j == k ? colours[j] : colour;
#if QUANTIZE
    outBytes[o] = quantizeRgba8(colour, o);
#else
    outColor[o] = colour;
#endif
#if DEPTH
    // Depth: the nearest sample of the pixel itself.
    float depth = uintBitsToFloat(0x7F800000u);
    if (candidates != 0u) {
      uint own = ((uint(row0) + k / BX - pc.sampleRow0) * pc.rw + uint(col0) + k % BX) * spp;
      for (uint s = 0u; s < spp; ++s)
        depth = min(depth, hideDepthFromKey(texelFetch(keys, int(own + s)).y));
    }
    outDepth[o] = depth;
#endif
  }
}
