// Shared part of the dice kernels (one per primitive family): buffers, grid descriptors and
// the writing of the shading globals and primitive variables into a grid's point block
// (layout of kernels/include/tessera/shading_abi.h). One 256-wide workgroup dices one grid;
// invocation k is grid vertex k = j * nu + i. Layout of the buffers: runtime/geom/Dicer.h.
layout(local_size_x = 256) in;
#ifndef DICE_GLOBALS
#define DICE_GLOBALS TSL_GLOBALS_ALL
#endif

// The grid descriptors and primitive records are read as texel buffers: lavapipe gathers a
// texel fetch for all lanes at once but loads storage buffers lane by lane, and every load
// after the kernel's first branch is such a load, taken or not. A texel fetch costs it about
// the same for four words as for one, so the fixed records are read as RGBA32UI texels: grid
// records (16 words) and the head of a primitive record, which Dicer.cpp starts on a 4-word
// boundary, with a quadric's parameters after it (the 37 record words a quadric's grid read
// one by one were 8% of its dicing); the rest of a primitive's data word by word (R32UI).
layout(set = 0, binding = 0) uniform usamplerBuffer diceGrids;  // RGBA32UI
layout(std430, set = 0, binding = 1) buffer Points { float points[]; };
layout(set = 0, binding = 2) uniform usamplerBuffer prims;   // R32UI
layout(set = 0, binding = 3) uniform usamplerBuffer prims4;  // RGBA32UI, the same buffer
layout(push_constant) uniform DicePush { uint firstGrid, numGrids; } pc;

uint prw(uint i) { return texelFetch(prims, int(i)).x; }
float prf(uint i) { return uintBitsToFloat(prw(i)); }
vec3 prv3(uint i) { return vec3(prf(i), prf(i + 1u), prf(i + 2u)); }

struct Grid {
  uint nu, nv, base, prim, face, flags;
  float u0, u1, v0, v1;
  uint faceBase;  // word offset of this grid's face record
};

Grid loadGrid() {
  int g = int(pc.firstGrid + gl_WorkGroupID.x) * 4;
  uvec4 w0 = texelFetch(diceGrids, g), w1 = texelFetch(diceGrids, g + 1),
        w2 = texelFetch(diceGrids, g + 2);
  Grid r;
  r.nu = w0.x;
  r.nv = w0.y;
  r.base = w0.z;
  r.prim = w0.w;
  r.face = w1.x;
  r.flags = w1.y;
  r.u0 = uintBitsToFloat(w1.z);
  r.u1 = uintBitsToFloat(w1.w);
  r.v0 = uintBitsToFloat(w2.x);
  r.v1 = uintBitsToFloat(w2.y);
  uvec4 h5 = texelFetch(prims4, int(r.prim / 4u) + 5);  // record words 20-23
  r.faceBase = h5.x + r.face * h5.y;
  return r;
}

mat4 objectToCamera(uint prim) {
  mat4 m;
  for (uint c = 0u; c < 4u; ++c) m[c] = uintBitsToFloat(texelFetch(prims4, int(prim / 4u + c)));
  return m;
}

void put(Grid g, uint row, uint k, float x) { points[g.base + row * TSL_MAX_GRID_POINTS + k] = x; }
void put3(Grid g, uint row, uint k, vec3 x) {
  put(g, row, k, x.x);
  put(g, row + 1u, k, x.y);
  put(g, row + 2u, k, x.z);
}

// Writes the shading globals of vertex k. Ng = dPdu x dPdv (or `fallbackNg` where that
// vanishes), as is: the shading kernel negates it for TSL_GRID_FLIP_NORMALS, and the hider
// decides facing from the vertex order.
// A vanishing derivative (pole, apex, collapsed edge; in float it may keep a wrong sign)
// makes the cross product meaningless there: the family kernel then supplies another normal.
bool degenerate(vec3 dPdu, vec3 dPdv) {
  vec3 Ng = cross(dPdu, dPdv);
  float lu = dot(dPdu, dPdu), lv = dot(dPdv, dPdv);
  return dot(Ng, Ng) <= 1e-10 * lu * lv || lu <= 1e-8 * lv || lv <= 1e-8 * lu;
}

void writeGlobals(Grid g, uint k, float u, float v, vec3 P, vec3 dPdu, vec3 dPdv, vec3 fallbackNg) {
  vec3 Ng = degenerate(dPdu, dPdv) ? fallbackNg : cross(dPdu, dPdv);
  // N, Ci and Oi are not written: the shading kernel takes N = Ng unless TSL_GRID_HAS_N (then
  // the "N" primvar fills the row) and writes Ci and Oi (N where asked) itself; Cs and Os
  // come from primitive-variable records (geom::builtinRows) or, constant, with the grid
  // record (TSL_GRID_CS_CONSTANT). Stores dominate dicing.
  put3(g, TSL_ROW_P, k, P);
  put3(g, TSL_ROW_NG, k, Ng);
  // The other globals only where a kernel of the frame reads them (DICE_GLOBALS, the union
  // of the shading groups' GroupQueries::globalsRead): plastic reads none of them, and their
  // ten stores were a quarter of dicing a sphere.
#if (DICE_GLOBALS & TSL_GLOBAL_DPDU) != 0
  put3(g, TSL_ROW_DPDU, k, dPdu);
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_DPDV) != 0
  put3(g, TSL_ROW_DPDV, k, dPdv);
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_U) != 0
  put(g, TSL_ROW_U, k, u);
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_V) != 0
  put(g, TSL_ROW_V, k, v);
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_DU) != 0
  put(g, TSL_ROW_DU, k, (g.u1 - g.u0) / float(max(g.nu, 2u) - 1u));
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_DV) != 0
  put(g, TSL_ROW_DV, k, (g.v1 - g.v0) / float(max(g.nv, 2u) - 1u));
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_S) != 0
  put(g, TSL_ROW_S, k, u);
#endif
#if (DICE_GLOBALS & TSL_GLOBAL_T) != 0
  put(g, TSL_ROW_T, k, v);
#endif
  // dPdtime: the shading kernel takes zero (no grid moves yet), so its row is not written.
}

// Primitive variables: records of 4 words {destRow, components, interp, data} at pr[prim+18],
// sorted by interp: 0 constant, 1 uniform (per face), 2 varying (bilinear over the 4 corner
// values at indices `vi`), 3 vertex (bilinear too, except for the bicubic family, whose kernel
// defines DICE_BICUBIC and fills dice_ci/dice_cw with its 16 control indices and basis
// weights). One loop per class (class ends in pr[prim+17] and pr[prim+23], Dicer.h): lavapipe
// runs every branch of a loop body, so one loop with a branch per class paid every class's
// loads for every record (more than half of dicing a sphere's Cs and Os).
// No local arrays on the common path: dynamically indexed arrays become scratch memory on
// lavapipe, which made dicing several times slower than shading.
#ifdef DICE_BICUBIC
uint dice_ci[16];
float dice_cw[16];
#endif
void writePrimvars(Grid g, uint k, float u, float v, uvec4 vi, uint uniformIndex) {
  uint ends0 = prw(g.prim + 17u), ends1 = prw(g.prim + 23u), table = prw(g.prim + 18u);
  uint endConstant = ends0 & 0xFFFFu, endUniform = ends0 >> 16;
  uint endVarying = ends1 & 0xFFFFu, endAll = ends1 >> 16;
#ifndef DICE_BICUBIC
  endVarying = endAll;  // vertex primvars are bilinear like varying ones
#endif
  uint r = 0u;
  for (; r < endConstant; ++r) {
    uint rec = table + r * 4u;
    uint row = prw(rec), comps = prw(rec + 1u), data = prw(rec + 3u);
    for (uint c = 0u; c < comps; ++c) put(g, row + c, k, prf(data + c));
  }
  for (; r < endUniform; ++r) {
    uint rec = table + r * 4u;
    uint row = prw(rec), comps = prw(rec + 1u), data = prw(rec + 3u) + uniformIndex * comps;
    for (uint c = 0u; c < comps; ++c) put(g, row + c, k, prf(data + c));
  }
  vec4 bw = vec4((1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v);
  for (; r < endVarying; ++r) {
    uint rec = table + r * 4u;
    uint row = prw(rec), comps = prw(rec + 1u), data = prw(rec + 3u);
    for (uint c = 0u; c < comps; ++c)
      put(g, row + c, k,
          bw.x * prf(data + vi.x * comps + c) + bw.y * prf(data + vi.y * comps + c) +
              bw.z * prf(data + vi.z * comps + c) + bw.w * prf(data + vi.w * comps + c));
  }
#ifdef DICE_BICUBIC
  for (; r < endAll; ++r) {
    uint rec = table + r * 4u;
    uint row = prw(rec), comps = prw(rec + 1u), data = prw(rec + 3u);
    for (uint c = 0u; c < comps; ++c) {
      float x = 0.0;
      for (uint q = 0u; q < 16u; ++q) x += dice_cw[q] * prf(data + dice_ci[q] * comps + c);
      put(g, row + c, k, x);
    }
  }
#endif
}
