// Dice kernel of bicubic patches: P(u,v) = sum_ij Bu_i(u) Bv_j(v) P_ij with the basis
// matrices of the Basis in force (default Bezier), in the RISpec row-vector form
// B(t) = [t^3 t^2 t 1] M. Face record: 16 control-vertex indices (u fastest), the 4 corner
// indices of varying data, the uniform index.
void weights(uint m, float t, out float w[4], out float dw[4]) {
  vec4 T = vec4(t * t * t, t * t, t, 1.0), dT = vec4(3.0 * t * t, 2.0 * t, 1.0, 0.0);
  for (uint c = 0u; c < 4u; ++c) {
    vec4 col = vec4(prf(m + c), prf(m + 4u + c), prf(m + 8u + c), prf(m + 12u + c));
    w[c] = dot(T, col);
    dw[c] = dot(dT, col);
  }
}

void main() {
  if (gl_WorkGroupID.x >= pc.numGrids) return;
  Grid g = loadGrid();
  uint k = gl_LocalInvocationID.x;
  if (k >= g.nu * g.nv) return;
  uint i = k % g.nu, j = k / g.nu;
  float u = mix(g.u0, g.u1, float(i) / float(g.nu - 1u));
  float v = mix(g.v0, g.v1, float(j) / float(g.nv - 1u));
  uint basis = prw(g.prim + 22u), Pd = prw(g.prim + 19u);
  float wu[4], dwu[4], wv[4], dwv[4];
  weights(basis, u, wu, dwu);
  weights(basis + 16u, v, wv, dwv);
  vec3 P = vec3(0.0), dPdu = vec3(0.0), dPdv = vec3(0.0);
  for (uint b = 0u; b < 4u; ++b)
    for (uint a = 0u; a < 4u; ++a) {
      uint q = b * 4u + a;
      dice_ci[q] = prw(g.faceBase + q);
      dice_cw[q] = wu[a] * wv[b];
      vec3 x = prv3(Pd + dice_ci[q] * 3u);
      P += dice_cw[q] * x;
      dPdu += dwu[a] * wv[b] * x;
      dPdv += wu[a] * dwv[b] * x;
    }
  vec3 fallback = vec3(0.0);
  if (degenerate(dPdu, dPdv)) {
    // Where a derivative vanishes (collapsed edge) take the normal a little inside the patch.
    float eu = u < 0.5 ? 1e-3 : -1e-3, ev = v < 0.5 ? 1e-3 : -1e-3;
    float wu2[4], dwu2[4], wv2[4], dwv2[4];
    weights(basis, u + eu, wu2, dwu2);
    weights(basis + 16u, v + ev, wv2, dwv2);
    vec3 du2 = vec3(0.0), dv2 = vec3(0.0);
    for (uint b = 0u; b < 4u; ++b)
      for (uint a = 0u; a < 4u; ++a) {
        vec3 x = prv3(Pd + dice_ci[b * 4u + a] * 3u);
        du2 += dwu2[a] * wv2[b] * x;
        dv2 += wu2[a] * dwv2[b] * x;
      }
    fallback = cross(du2, dv2);
  }
  writeGlobals(g, k, u, v, P, dPdu, dPdv, fallback);
  uvec4 vi = uvec4(prw(g.faceBase + 16u), prw(g.faceBase + 17u), prw(g.faceBase + 18u),
                   prw(g.faceBase + 19u));
  writePrimvars(g, k, u, v, vi, prw(g.faceBase + 20u));
}
