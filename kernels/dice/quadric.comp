// Dice kernel of the quadrics (RISpec 5.3): sphere, cylinder, cone, disk, paraboloid,
// hyperboloid, torus, each with its sweep and z/phi ranges. P, dPdu, dPdv are evaluated in
// object space from the parametric formulas and carried to camera space by objectToCamera.
const float kDegToRad = 0.017453292519943295;

// DICE_QUADRICS: bit t set for each quadric type t (record word 16) the frame holds, from the
// host. lavapipe runs every branch of the type switch below for every point, whatever the type
// (and twice where a point's normal needs the fallback): built for the types present, the
// others' code is gone, and with one type its test too.
#ifndef DICE_QUADRICS
#define DICE_QUADRICS 127u
#endif
bool isType(uint type, uint t) {
  return (DICE_QUADRICS & (1u << t)) != 0u && (DICE_QUADRICS == (1u << t) || type == t);
}

void quadric(uint type, uint q, float u, float v, out vec3 P, out vec3 dPdu, out vec3 dPdv) {
  P = dPdu = dPdv = vec3(0.0);  // (a type the kernel was not built for: every point at 0)
  // The parameters follow the 24-word record head: on a 4-word boundary (Dicer.cpp).
  vec4 qa = uintBitsToFloat(texelFetch(prims4, int(q / 4u))),
       qb = uintBitsToFloat(texelFetch(prims4, int(q / 4u) + 1));
  float p0 = qa.x, p1 = qa.y, p2 = qa.z, p3 = qa.w, p4 = qb.x, p5 = qb.y, p6 = qb.z;
  float tmax = (isType(type, 2u) || isType(type, 3u))
                   ? p2
                   : (isType(type, 5u) ? p6 : (isType(type, 6u) ? p4 : p3));
  tmax *= kDegToRad;
  float th = u * tmax, c = cos(th), s = sin(th);
  if (isType(type, 0u)) {  // Sphere radius zmin zmax thetamax (p4, p5: asin(zmin/r), asin(zmax/r))
    float r = p0;
    float phi0 = p4, phi1 = p5;  // latitude range, computed on the host
    float dphi = phi1 - phi0, ph = phi0 + v * dphi, cp = cos(ph), sp = sin(ph);
    P = vec3(r * c * cp, r * s * cp, r * sp);
    dPdu = vec3(-tmax * r * s * cp, tmax * r * c * cp, 0.0);
    dPdv = dphi * vec3(-r * c * sp, -r * s * sp, r * cp);
  } else if (isType(type, 1u)) {  // Cylinder radius zmin zmax thetamax
    P = vec3(p0 * c, p0 * s, p1 + v * (p2 - p1));
    dPdu = vec3(-tmax * p0 * s, tmax * p0 * c, 0.0);
    dPdv = vec3(0.0, 0.0, p2 - p1);
  } else if (isType(type, 2u)) {  // Cone height radius thetamax
    float rr = p1 * (1.0 - v);
    P = vec3(rr * c, rr * s, v * p0);
    dPdu = vec3(-tmax * rr * s, tmax * rr * c, 0.0);
    dPdv = vec3(-p1 * c, -p1 * s, p0);
  } else if (isType(type, 3u)) {  // Disk height radius thetamax
    float rr = p1 * (1.0 - v);
    P = vec3(rr * c, rr * s, p0);
    dPdu = vec3(-tmax * rr * s, tmax * rr * c, 0.0);
    dPdv = vec3(-p1 * c, -p1 * s, 0.0);
  } else if (isType(type, 4u)) {  // Paraboloid rmax zmin zmax thetamax
    float z = p1 + v * (p2 - p1);
    float zr = p2 != 0.0 ? max(z / p2, 0.0) : 0.0;
    float rr = p0 * sqrt(zr);
    float dr = (p2 != 0.0 && zr > 1e-12) ? p0 * 0.5 / sqrt(zr) * (p2 - p1) / p2 : 0.0;
    P = vec3(rr * c, rr * s, z);
    dPdu = vec3(-tmax * rr * s, tmax * rr * c, 0.0);
    dPdv = vec3(dr * c, dr * s, p2 - p1);
  } else if (isType(type, 5u)) {  // Hyperboloid point1 point2 thetamax
    vec3 a = vec3(p0, p1, p2), d = vec3(p3, p4, p5) - a, pv = a + v * d;
    P = vec3(pv.x * c - pv.y * s, pv.x * s + pv.y * c, pv.z);
    dPdu = vec3(-tmax * P.y, tmax * P.x, 0.0);
    dPdv = vec3(d.x * c - d.y * s, d.x * s + d.y * c, d.z);
  } else if (isType(type, 6u)) {  // Torus rmajor rminor phimin phimax thetamax
    float ph0 = p2 * kDegToRad, dphi = (p3 - p2) * kDegToRad, ph = ph0 + v * dphi;
    float cp = cos(ph), sp = sin(ph), rr = p0 + p1 * cp;
    P = vec3(rr * c, rr * s, p1 * sp);
    dPdu = vec3(-tmax * rr * s, tmax * rr * c, 0.0);
    dPdv = dphi * vec3(-p1 * sp * c, -p1 * sp * s, p1 * cp);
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
  uvec4 h4 = texelFetch(prims4, int(g.prim / 4u) + 4);  // record words 16-19
  uint type = h4.x, q = h4.w;
  vec3 P, du, dv;
  quadric(type, q, u, v, P, du, dv);
  mat4 m = objectToCamera(g.prim);
  mat3 l = mat3(m);
  vec3 Pc = (m * vec4(P, 1.0)).xyz;
  vec3 duc = l * du, dvc = l * dv;
  vec3 fallback = vec3(0.0);
  if (degenerate(duc, dvc)) {
    // Where dP/du or dP/dv vanishes (poles, apex, centre) take the normal a little inside.
    vec3 Pn, dun, dvn;
    quadric(type, q, u, v + (v < 0.5 ? 1e-3 : -1e-3), Pn, dun, dvn);
    fallback = cross(l * dun, l * dvn);
  }
  writeGlobals(g, k, u, v, Pc, duc, dvc, fallback);
  writePrimvars(g, k, u, v, uvec4(0u, 1u, 2u, 3u), 0u);
}
