#version 450
// resolve() step 4: the pixel filter. One invocation per output pixel of a band: the
// weighted average of the samples of the neighbouring pixels within the filter's support
// (|dx| <= xwidth/2, |dy| <= ywidth/2 from the pixel centre), normalised by the sum of the
// weights; premultiplied RGBA. Depth is the nearest sample inside the pixel itself
// (a "min" depth filter: filtering depth across an edge would invent depths).
// Defines from the host: FILTER (0 box, 1 triangle, 2 catmull-rom, 3 gaussian, 4 sinc,
// 5 disk, 6 mitchell), XS and YS (PixelSamples, optional), and the sample-position code of hide/common.glsl.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "hide/common.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer SampleColor { vec4 sampleColor[]; };
// Sample depth: the high word of the sample's key (raster.comp, sample.comp).
layout(std430, binding = 1) readonly buffer Keys { uint64_t keys[]; };
layout(std430, binding = 2) writeonly buffer OutColor { vec4 outColor[]; };
layout(std430, binding = 3) writeonly buffer OutDepth { float outDepth[]; };
layout(std430, binding = 4) readonly buffer PixelFlags { uint pixelFlags[]; };  // resolve.comp

layout(push_constant) uniform Push {
  int rx0, ry0;       // sampling region origin (pixels, full image)
  uint rw;            // region width
  uint sampleRow0;    // first region row held in the sample buffers
  uint outRow0, outRows, outW;  // band of output rows (crop coordinates)
  uint mx, my;        // filter margin in pixels
  uint xs, ys, seed;
  float xwidth, ywidth;
  uint jitter;
} pc;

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
  x *= 2.0 / pc.xwidth;
  y *= 2.0 / pc.ywidth;
  return exp(-2.0 * (x * x + y * y));
#elif FILTER == 4
  return sinc1(x, pc.xwidth) * sinc1(y, pc.ywidth);
#elif FILTER == 5
  float dx = x / (0.5 * pc.xwidth), dy = y / (0.5 * pc.ywidth);
  return dx * dx + dy * dy <= 1.0 ? 1.0 : 0.0;
#else
  return mitchell1(x * 4.0 / pc.xwidth) * mitchell1(y * 4.0 / pc.ywidth);
#endif
}

void main() {
  uint gid = hideGroupIndex() * 64u + gl_LocalInvocationID.x;
  if (gid >= pc.outRows * pc.outW) return;
  uint ox = gid % pc.outW, oy = pc.outRow0 + gid / pc.outW;
  // Region column/row of this pixel: the region starts mx/my pixels before the crop window.
  int col = int(ox + pc.mx), row = int(oy + pc.my);
#ifdef XS
  // PixelSamples compiled in: the strata divisions of the sample positions become constant
  // (bit-identical to the sample pass) and the strata loops have constant bounds.
  const uint xs = XS, ys = YS, spp = XS * YS;
#else
  uint xs = pc.xs, ys = pc.ys, spp = xs * ys;
#endif
  bool jitter = pc.jitter != 0u;
  uint o = oy * pc.outW + ox;
  // No hit and no transparent candidate in the footprint: the pixel is empty without
  // reading its samples.
  uint candidates = 0u;
  for (int dy = -int(pc.my); dy <= int(pc.my); ++dy) {
    uint first = uint(row + dy) * pc.rw + uint(col) - pc.mx;
    for (uint dx = 0u; dx <= 2u * pc.mx; ++dx) candidates |= pixelFlags[first + dx];
  }
  if (candidates == 0u) {
    outColor[o] = vec4(0.0);
    outDepth[o] = uintBitsToFloat(0x7F800000u);
    return;
  }
  vec4 sum = vec4(0.0);
  float wsum = 0.0;
  float hx = 0.5 * pc.xwidth, hy = 0.5 * pc.ywidth;
  for (int dy = -int(pc.my); dy <= int(pc.my); ++dy) {
    // Strata rows of pixel row + dy that reach the support (same for every pixel: uniform).
    float lo = (0.5 - float(dy) - hy) * float(ys), hi = (0.5 - float(dy) + hy) * float(ys);
    int sy0 = max(0, int(floor(lo))), sy1 = min(int(ys) - 1, int(floor(hi)));
    for (int dx = -int(pc.mx); dx <= int(pc.mx); ++dx) {
      float lox = (0.5 - float(dx) - hx) * float(xs), hix = (0.5 - float(dx) + hx) * float(xs);
      int sx0 = max(0, int(floor(lox))), sx1 = min(int(xs) - 1, int(floor(hix)));
      int qx = col + dx, qy = row + dy;
      uint ph = hidePixelHash(pc.rx0 + qx, pc.ry0 + qy, pc.seed);
      uint base = ((uint(qy) - pc.sampleRow0) * pc.rw + uint(qx)) * spp;
      vec2 rel = vec2(dx, dy) - 0.5;  // pixel corner relative to the output pixel's centre
      for (int sy = sy0; sy <= sy1; ++sy)
        for (int sx = sx0; sx <= sx1; ++sx) {
          uint s = uint(sy) * xs + uint(sx);
          vec2 d = rel + hideSampleOffset(ph, s, uint(sx), uint(sy), xs, ys, jitter);
          if (abs(d.x) > hx || abs(d.y) > hy) continue;
          float w = filterWeight(d.x, d.y);
          sum += w * sampleColor[base + s];
          wsum += w;
        }
    }
  }
  // Depth: the nearest sample of the pixel itself.
  float depth = uintBitsToFloat(0x7F800000u);
  uint own = ((uint(row) - pc.sampleRow0) * pc.rw + uint(col)) * spp;
  for (uint s = 0u; s < spp; ++s) depth = min(depth, hideDepthFromKey(uint(keys[own + s] >> 32)));
  outColor[o] = wsum != 0.0 ? sum / wsum : vec4(0.0);
  outDepth[o] = depth;
}
