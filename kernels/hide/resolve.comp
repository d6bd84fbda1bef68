#version 450
// resolve() step 4: one invocation per sample of a band (consecutive lanes, consecutive
// samples: per-pixel invocations made lavapipe scatter the writes and ran 2x slower).
// Decodes the opaque winner of the sample (raster.comp's depth key: micropolygon and triangle) and interpolates Ci over that
// triangle at the sample (Gouraud): premultiplied RGBA with alpha 1, or 0 where nothing
// opaque was hit. Also flags the pixels the filter must read: an opaque hit, or transparent
// candidates (sample.comp composites those next).
// Defines from the host: XS, YS (PixelSamples), SPP = XS * YS.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "hide/common.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Verts0 { vec4 verts0[]; };
layout(std430, binding = 1) readonly buffer Verts1 { vec4 verts1[]; };
layout(std430, binding = 2) readonly buffer Verts2 { float verts2[]; };
layout(std430, binding = 3) readonly buffer GridInfo { uvec4 gridInfo[]; };
layout(std430, binding = 4) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 5) readonly buffer Keys { uint64_t keys[]; };
layout(std430, binding = 6) writeonly buffer SampleColor { vec4 sampleColor[]; };
layout(std430, binding = 7) writeonly buffer PixelFlags { uint pixelFlags[]; };


layout(push_constant) uniform Push {
  int rx0, ry0;
  uint rw;
  uint row0, rows;
  uint seed, jitter, pad;
} pc;

void main() {
  uint gid = hideGroupIndex() * 64u + gl_LocalInvocationID.x;
  if (gid >= pc.rows * pc.rw * SPP) return;
  uint pixInBand = gid / SPP, s = gid % SPP;
  uint row = pc.row0 + pixInBand / pc.rw, col = pixInBand % pc.rw;
  uint pix = row * pc.rw + col;
  uint64_t key = keys[gid];
  vec4 colour = vec4(0.0);
  bool hit = uint(key >> 32) != HIDE_KEY_EMPTY;
  if (hit) {
    // The winner's triangle (a, b, c) is known: barycentric weights of its corners.
    uint id = uint(key) >> 1;
    bool triangleB = (uint(key) & 1u) != 0u;
    uint nu = gridInfo[id >> 8].x;
    uint va = id, vb = triangleB ? id + nu + 1u : id + 1u, vc = triangleB ? id + nu : id + nu + 1u;
    vec4 a0 = verts0[va], b0 = verts0[vb], c0 = verts0[vc];
    ivec2 px = ivec2(pc.rx0 + int(col), pc.ry0 + int(row));
    vec2 p = hideSamplePositionFromHash(px.x, px.y, hidePixelHash(px.x, px.y, pc.seed), s,
                                        s % XS, s / XS, XS, YS, pc.jitter != 0u);
    float la = hideEdgeRaw(b0.xy, c0.xy, p), lb = hideEdgeRaw(c0.xy, a0.xy, p);
    float lc = hideEdgeRaw(a0.xy, b0.xy, p);
    vec3 l = vec3(la, lb, lc) / (la + lb + lc);
    vec3 ca = vec3(a0.w, verts1[va].xy), cb = vec3(b0.w, verts1[vb].xy);
    vec3 cc = vec3(c0.w, verts1[vc].xy);
    colour = vec4(l.x * ca + l.y * cb + l.z * cc, 1.0);
  }
  sampleColor[gid] = colour;
  // Flags are cleared before this pass; every write stores 1, so the order does not matter.
  if (hit || (s == 0u && offsets[pix + 1u] != offsets[pix])) pixelFlags[pix] = 1u;
}
