// A micropolygon loaded for sampling (kernels/hide/sample*.comp). Needs the pool's accessors
// (pool.glsl) included by the including kernel.
//
// Its five edges are set up once with the canonical orientation of common.glsl, so testing a
// sample costs a few multiplies per edge and neighbours still get bitwise-opposite values:
//   edge 0: v00 -> v10, 1: v10 -> v11, 2: v00 -> v11 (diagonal), 3: v11 -> v01, 4: v01 -> v00.
// Triangle A = (v00, v10, v11) uses edges 0, 1 and -2; triangle B = (v00, v11, v01) uses 2, 3, 4.

struct Micropolygon {
  uint v00, nu;
  vec4 z;  // camera depth of v00, v10, v01, v11
  // Edge k: canonical origin o and direction d (its raw value, hideEdgeRawAt, is bitwise
  // opposite for the two micropolygons sharing the edge).
  vec2 o0, o1, o2, o3, o4, d0, d1, d2, d3, d4;
  // Per triangle edge: +-1, the edge's own direction (sg) times the triangle's orientation, so
  // that a sample is inside where every signed value is positive (or zero with the tie rule),
  // without a per-sample choice on the orientation.
  float sA0, sA1, sA2, sB0, sB1, sB2;
  bool keepA, keepB;
  float orientA, orientB;
  // orientation / (sum of the triangle's three edge values): the edge values of a point sum to
  // the triangle's doubled area, so it is a per-triangle constant and the sample test needs no
  // division (llvmpipe runs both triangles' code on every lane; divisions dominated it).
  float invA, invB;
  bool tieA0, tieA1, tieA2, tieB0, tieB1, tieB2;
  bool constantShading;  // TSL_GRID_CONSTANT_SHADING: hideShade gives the corners' mean
};

void hideSetupEdge(vec2 a, vec2 b, out vec2 o, out vec2 d, out float sg) {
  bool swapped = b.x < a.x || (b.x == a.x && b.y < a.y);
  o = swapped ? b : a;
  d = swapped ? a - b : b - a;
  sg = swapped ? -1.0 : 1.0;
}

// Value at p of an edge set up by hideSetupEdge, in its canonical direction (times sg: in the
// edge's own direction, hideEdgeRaw of common.glsl).
float hideEdgeRawAt(vec2 o, vec2 d, vec2 p) {
  precise float r = d.x * (p.y - o.y) - d.y * (p.x - o.x);
  return r;
}

// e: an edge value times the triangle's orientation (Micropolygon.sA0 ...).
bool hideInside(float e, bool tie) { return e > 0.0 || (e == 0.0 && tie); }
bool hideTie(vec2 a, vec2 b, float orient) {
  return orient > 0.0 ? hideTieInside(b - a) : hideTieInside(a - b);
}

Micropolygon hideLoadMicropolygon(uint v00) {
  Micropolygon m;
  uvec4 info = hideGridInfo(v00 >> 8);
  uint nu = info.x;
  m.v00 = v00;
  m.nu = nu;
  vec4 a00 = hideVerts0(v00), a10 = hideVerts0(v00 + 1u), a01 = hideVerts0(v00 + nu),
       a11 = hideVerts0(v00 + nu + 1u);
  vec2 p00 = a00.xy, p10 = a10.xy, p01 = a01.xy, p11 = a11.xy;
  m.z = vec4(a00.z, a10.z, a01.z, a11.z);
  float sg0, sg1, sg2, sg3, sg4;
  hideSetupEdge(p00, p10, m.o0, m.d0, sg0);
  hideSetupEdge(p10, p11, m.o1, m.d1, sg1);
  hideSetupEdge(p00, p11, m.o2, m.d2, sg2);
  hideSetupEdge(p11, p01, m.o3, m.d3, sg3);
  hideSetupEdge(p01, p00, m.o4, m.d4, sg4);
  float areaA = hideArea(p00, p10, p11), areaB = hideArea(p00, p11, p01);
  m.keepA = hideKeepTriangle(areaA, info.z);
  m.keepB = hideKeepTriangle(areaB, info.z);
  m.orientA = sign(areaA);
  m.orientB = sign(areaB);
  // Triangle A uses edges 0, 1 and the diagonal reversed; B the diagonal, 3 and 4. Products of
  // +-1 and the weights' orientation factors below are exact: weights as without them.
  m.sA0 = sg0 * m.orientA;
  m.sA1 = sg1 * m.orientA;
  m.sA2 = -sg2 * m.orientA;
  m.sB0 = sg2 * m.orientB;
  m.sB1 = sg3 * m.orientB;
  m.sB2 = sg4 * m.orientB;
  m.invA = (1.0 / areaA) * m.orientA;
  m.invB = (1.0 / areaB) * m.orientB;
  m.tieA0 = hideTie(p00, p10, m.orientA);
  m.tieA1 = hideTie(p10, p11, m.orientA);
  m.tieA2 = hideTie(p11, p00, m.orientA);
  m.tieB0 = hideTie(p00, p11, m.orientB);
  m.tieB1 = hideTie(p11, p01, m.orientB);
  m.tieB2 = hideTie(p01, p00, m.orientB);
  m.constantShading = (info.z & TSL_GRID_CONSTANT_SHADING) != 0u;
  return m;
}

// Coverage of sample p: each triangle's signed edge values (A: edges 0, 1 and the diagonal
// reversed; B: the diagonal, 3 and 4), positive inside, and which triangles hold p. Both
// triangles are evaluated without branches.
struct Coverage {
  float a0, a1, a2, b0, b1, b2;
  bool inA, inB;
};
Coverage hideCoverage(Micropolygon m, vec2 p) {
  Coverage c;
  float rDiag = hideEdgeRawAt(m.o2, m.d2, p);
  c.a0 = m.sA0 * hideEdgeRawAt(m.o0, m.d0, p);
  c.a1 = m.sA1 * hideEdgeRawAt(m.o1, m.d1, p);
  c.a2 = m.sA2 * rDiag;
  c.inA = m.keepA && hideInside(c.a0, m.tieA0) && hideInside(c.a1, m.tieA1) &&
          hideInside(c.a2, m.tieA2);
  c.b0 = m.sB0 * rDiag;
  c.b1 = m.sB1 * hideEdgeRawAt(m.o3, m.d3, p);
  c.b2 = m.sB2 * hideEdgeRawAt(m.o4, m.d4, p);
  c.inB = m.keepB && hideInside(c.b0, m.tieB0) && hideInside(c.b1, m.tieB1) &&
          hideInside(c.b2, m.tieB2);
  return c;
}

// The corner weights (v00, v10, v01, v11) at the sample of coverage c (zero where neither
// triangle holds it).
vec4 hideCoverageWeights(Micropolygon m, Coverage c) {
  return c.inA   ? vec4(c.a1, c.a2, 0.0, c.a0) * m.invA
         : c.inB ? vec4(c.b1, 0.0, c.b0, c.b2) * m.invB
                 : vec4(0.0);
}
// Camera depth at the sample of coverage c, interpolated over the covering triangle: the
// corners' depths scaled once per micropolygon by the triangles' weight factors
// (hideDepthFactors), then three products a sample (the weights' four and a dot product's
// four took the opaque raster 5% longer). Every kernel computes depth this way, so the
// opaque raster and the layered compositor agree bit for bit.
void hideDepthFactors(Micropolygon m, out vec4 zA, out vec4 zB) {
  zA = m.z * m.invA;
  zB = m.z * m.invB;
}
float hideCoverageDepth(Coverage c, vec4 zA, vec4 zB) {
  return c.inA ? c.a1 * zA.x + c.a2 * zA.y + c.a0 * zA.w : c.b1 * zB.x + c.b0 * zB.z + c.b2 * zB.w;
}
// Ci of the micropolygon with corner v00 (grid width nu) at corner weights w (v00, v10, v01,
// v11); project.comp's mpColour is this at the constant weights 1/4.
vec3 hideCornerColour(uint v00, uint nu, vec4 w) {
  uint v10 = v00 + 1u, v01 = v00 + nu, v11 = v01 + 1u;
  vec4 b00 = hideVerts1(v00), b10 = hideVerts1(v10), b01 = hideVerts1(v01), b11 = hideVerts1(v11);
  return w.x * vec3(hideVerts0(v00).w, b00.xy) + w.y * vec3(hideVerts0(v10).w, b10.xy) +
         w.z * vec3(hideVerts0(v01).w, b01.xy) + w.w * vec3(hideVerts0(v11).w, b11.xy);
}

// Ci and Oi of micropolygon m at corner weights w: interpolated ("smooth"), or the mean of the
// four corners for a "constant" one.
void hideShade(Micropolygon m, vec4 w, out vec3 c, out vec3 op) {
  if (m.constantShading) w = vec4(0.25);
  uint v00 = m.v00, v10 = v00 + 1u, v01 = v00 + m.nu, v11 = v01 + 1u;
  vec4 b00 = hideVerts1(v00), b10 = hideVerts1(v10), b01 = hideVerts1(v01), b11 = hideVerts1(v11);
  c = hideCornerColour(v00, m.nu, w);
  op = w.x * vec3(b00.zw, hideVerts2(v00)) + w.y * vec3(b10.zw, hideVerts2(v10)) +
       w.z * vec3(b01.zw, hideVerts2(v01)) + w.w * vec3(b11.zw, hideVerts2(v11));
}
