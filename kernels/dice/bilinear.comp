// Dice kernel of bilinear faces: Patch "bilinear", Polygon and PointsPolygons faces (convex
// polygons arrive as quads and triangles; a triangle repeats its last vertex). Control
// vertices are already in camera space. Face record: corner vertex indices at (u,v) =
// (0,0), (1,0), (0,1), (1,1), then the uniform index.
void main() {
  if (gl_WorkGroupID.x >= pc.numGrids) return;
  Grid g = loadGrid();
  uint k = gl_LocalInvocationID.x;
  if (k >= g.nu * g.nv) return;
  uint i = k % g.nu, j = k / g.nu;
  float u = mix(g.u0, g.u1, float(i) / float(g.nu - 1u));
  float v = mix(g.v0, g.v1, float(j) / float(g.nv - 1u));
  uvec4 vi = uvec4(prw(g.faceBase), prw(g.faceBase + 1u), prw(g.faceBase + 2u), prw(g.faceBase + 3u));
  uint Pd = prw(g.prim + 19u);
  vec3 a = prv3(Pd + vi[0] * 3u), b = prv3(Pd + vi[1] * 3u);
  vec3 c = prv3(Pd + vi[2] * 3u), d = prv3(Pd + vi[3] * 3u);
  vec3 P = (1.0 - u) * (1.0 - v) * a + u * (1.0 - v) * b + (1.0 - u) * v * c + u * v * d;
  vec3 dPdu = (1.0 - v) * (b - a) + v * (d - c);
  vec3 dPdv = (1.0 - u) * (c - a) + u * (d - b);
  // The diagonals' cross product: the normal of a planar face (and of a triangle's collapsed
  // edge, where dPdu vanishes).
  vec3 fallback = cross(d - a, c - b);
  writeGlobals(g, k, u, v, P, dPdu, dPdv, fallback);
  writePrimvars(g, k, u, v, vi, prw(g.faceBase + 4u));
}
