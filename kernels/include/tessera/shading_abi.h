/* The shading ABI: how grids, parameters, lights and coordinate systems are laid out in GPU
 * buffers for a shading-group kernel. Included by C++ (runtime: fills the buffers) and by
 * GLSL (kernels and generated shader code: reads them), so only #defines live in the shared
 * part; the structs are mirrored below for C++ and in kernels/sl/abi.glsl for GLSL.
 *
 * OWNER: the compiler (code generation). The runtime fills buffers exactly as described.
 * Any change here must keep both sides in step; extend, do not renumber.
 *
 * Buffers of a shading-group dispatch (set 0, std430):
 *   binding 0  TslGrid grids[]          one per grid of the batch; workgroup w shades grid
 *                                       (pc.firstGrid + gl_WorkGroupID.x)
 *   binding 1  float points[]           grid point blocks (below)
 *   binding 2  uint params[]            per-grid parameter blocks (floats as bit patterns)
 *   binding 3  TslLight lights[]        light instances of the frame
 *   binding 4  uint lightLists[]        per grid: count, then indices into lights[]
 *   binding 5  mat4 matrices[]          coordinate systems (column-major, GLSL convention)
 *   binding 6  uint spaceOfString[]     string id -> matrix index of the "current -> named
 *                                       space" transform, or TSL_NONE
 *   binding 7  uint messages[]          printf records (see compiler docs), may be tiny
 *   binding 8  uint uniforms[]          the uniform prologue's values (below), may be tiny
 *   binding 9  usamplerBuffer (R32UI)   the buffer of binding 2 again, as a uniform texel
 *                                       buffer: the kernel reads params through it
 *   (TSL_SHADE_BINDINGS in all; lavapipe gathers texel fetches for all lanes at once and
 *   loads storage buffers lane by lane; GPUs read them through the texture cache. Points
 *   stay a storage buffer for reads too: a texel view of the buffer the kernel also writes
 *   is an intra-dispatch hazard to synchronization validation.)
 * Push constants: TslShadePush.
 *
 * Uniform prologue (GroupUniforms in tessera/sl/Shader.h: gridWords, lightWords > 0): the
 * group's uniform expressions (uniform locals and sub-expressions of uniform parameters and
 * constants) are computed once per grid, and a light's once per light instance, by a dispatch
 * of the same kernel with pc.prologue = 1 and ceil((pc.numGrids + pc.numLights) / 256)
 * workgroups: invocation i < numGrids writes grid (firstGrid + i)'s values at
 * uniforms[pc.uniformBase + i * gridWords], invocation numGrids + l writes light instance l's
 * at uniforms[pc.uniformBase + numGrids * gridWords + l * lightWords]. After a barrier the
 * shading dispatch (pc.prologue = 0, same firstGrid, numGrids, uniformBase, numLights) reads
 * them. pc.numLights: the light instances of lights[] (all of them, used or not).
 *
 * Point block of a grid (floats, at grids[g].dataBase): row r, point k (k = j*nu + i, i along
 * u) is points[dataBase + r*TSL_MAX_GRID_POINTS + k]. A triple occupies 3 consecutive rows.
 * Rows 0..TSL_ROW_BUILTIN_COUNT-1 are the globals below, in "current" (= camera) space;
 * primitive variables bound to varying shader parameters follow (numRows in total).
 *
 * Parameter block of one shader instance on one grid (uints, at grids[g].surfaceParams etc):
 *   word 0           matrix index of the instance's "shader" space (shader -> current)
 *   word 1 + p       for parameter p (metadata order): TSL_NONE = value is uniform and stored
 *                    inline at valueOffset(p); else the point-block row of its varying value
 *   then the inline values at the offsets the compiler's metadata gives (float = 1 word,
 *   triple = 3, matrix = 16, string = 1 interned string id, arrays: elements in order)
 *
 * Strings never reach the GPU as text: every string value of the frame is interned by the
 * runtime to a uint id; string literals of a shader are bound to ids when a group is linked.
 *
 * What the generated kernel (compiler/link linkGroup) reads and writes, in detail:
 *   - Workgroup w shades grids[pc.firstGrid + w] (w < pc.numGrids); invocation k < nu*nv is
 *     point k; invocations k >= nu*nv compute on a copy of point nu*nv-1 and write nothing.
 *   - Reads rows P, NG, CS, OS, N when TSL_GRID_HAS_N is set (else N = Ng), and of DPDU,
 *     DPDV, U, V, DU, DV, S, T those its code uses (TSL_GLOBAL_*); Cs and Os from
 *     params[grid.constants] instead where TSL_GRID_CS_CONSTANT / TSL_GRID_OS_CONSTANT is set.
 *     dPdtime is zero (no grid moves yet: motion blur renders at shutter open), so its row is
 *     not read. Ng as stored is dPdu x dPdv; the kernel negates it (and the N derived from
 *     it, and calculatenormal()) when TSL_GRID_FLIP_NORMALS is set.
 *     E = (0,0,0), I = P - E, Ci = Cs and Oi = Os on entry to the surface.
 *   - Order: displacement, surface (its illuminance loops, diffuse(), specular() ... call
 *     the grid's lights), atmosphere; a shader whose parameter-block offset is TSL_NONE is
 *     skipped.
 *   - Writes rows CI, OI of points k < nu*nv (P too where a member assigns it, else the row
 *     already holds it; N unless GroupDesc::writeNormals is off), and the value of every
 *     output parameter of the displacement, surface and atmosphere whose header word is a row
 *     (not TSL_NONE nor kParamDefault): give an output a row of its own and it comes back
 *     (AOVs).
 *   - Parameter block word 0 ("shader" space) is the matrix index of shader -> current;
 *     grid.objectToCurrent is object -> current; the compiler inverts where it needs the
 *     other direction. spaceOfString[id] (id < its length) is the index of current -> the
 *     named space ("world" may also rely on the fixed indices 1/2, "screen", "NDC" and
 *     "raster" on 3/4/5; "current", "camera", "shader", "object" are handled by the kernel).
 *   - Light list (lightLists[grid.lightList]): count, then indices into lights[]; a light is
 *     used when TSL_LIGHT_ON is set; TslLight.shaderType is the light's index in the
 *     GroupDesc::lights the group was linked with. TslLight.categories: word offset in
 *     lightLists[] of count + interned ids of the light's __category names (split at ','),
 *     or TSL_NONE; illuminance("name", ...) / ("-name", ...) test those ids.
 *   - Random numbers are seeded from (grid.primitive, k, pc.frame).
 *   - Host queries (attribute(), option(), rendererinfo(), textureinfo()): grid.queries is the
 *     word offset in params[] of the grid's query block, or TSL_NONE (every query returns 0).
 *     The linker's GroupQueries gives each query's slot: params[queries + offset] is 1 when
 *     the host found a value of the asked type (its words follow, laid out like an inline
 *     parameter value), else 0. The host evaluates the queries per primitive (attributes) and
 *     frame (options), so the block belongs to the primitive, not the shader instance.
 *   - messages[] (printf): word 0 = words used (the runtime zeroes it before the dispatch),
 *     word 1 = capacity in words of the whole buffer; records from word 2 on, each
 *     [words in the record, format string id, grid.primitive, (grid index << 8) | point k,
 *     argument words...] (grid index: pc.firstGrid + workgroup, so a primitive's grids keep
 *     their order)
 *     (float: 1 word, triple 3, matrix 16, string 1 id). A record that does not fit is
 *     dropped (word 0 still counts it). tessera::sl::formatPrintfMessages() decodes it.
 */
#ifndef TESSERA_SHADING_ABI_H
#define TESSERA_SHADING_ABI_H

#define TSL_MAX_GRID_POINTS 256u    /* one workgroup of 256 invocations shades one grid */
#define TSL_SHADE_BINDINGS 10u      /* bindings of a shading-group dispatch (above) */
#define TSL_BINDING_PARAMS_TEXEL 9u /* params again, as a uniform texel buffer (R32UI) */
#define TSL_NONE 0xFFFFFFFFu

/* Point-block rows of the globals. */
#define TSL_ROW_P 0u
#define TSL_ROW_N 3u
#define TSL_ROW_NG 6u
#define TSL_ROW_DPDU 9u
#define TSL_ROW_DPDV 12u
#define TSL_ROW_U 15u
#define TSL_ROW_V 16u
#define TSL_ROW_DU 17u
#define TSL_ROW_DV 18u
#define TSL_ROW_S 19u
#define TSL_ROW_T 20u
#define TSL_ROW_CS 21u
#define TSL_ROW_OS 24u
#define TSL_ROW_CI 27u
#define TSL_ROW_OI 30u
#define TSL_ROW_DPDTIME 33u
#define TSL_ROW_BUILTIN_COUNT 36u

/* The shading globals whose rows a dicer may leave unwritten: the frame's kernels load only
 * those their code reads (GroupQueries::globalsRead), and the dicer writes the union of those
 * (kernels/dice/common.glsl DICE_GLOBALS). P, Ng, Cs, Os and N are always read. No `u`
 * suffixes: the dice kernel tests them in #if, where GLSL takes none. */
#define TSL_GLOBAL_DPDU 1
#define TSL_GLOBAL_DPDV 2
#define TSL_GLOBAL_U 4
#define TSL_GLOBAL_V 8
#define TSL_GLOBAL_DU 16
#define TSL_GLOBAL_DV 32
#define TSL_GLOBAL_S 64
#define TSL_GLOBAL_T 128
#define TSL_GLOBALS_ALL 255

/* TslGrid.flags */
#define TSL_GRID_FLIP_NORMALS 1u /* Orientation opposite to the coordinate system's handedness */
#define TSL_GRID_TWO_SIDED 2u
#define TSL_GRID_HAS_N 4u /* N row holds user normals; else N = Ng on entry */
/* ShadingInterpolation "constant": the hider gives each micropolygon the mean of its four
   corners' Ci and Oi (kernels/hide/project.comp's mpColour, micropolygon.glsl's hideShade);
   without it, "smooth" (Gouraud). */
#define TSL_GRID_CONSTANT_SHADING 8u
/* Cs (Os) is the same at every point: the kernel reads it from params[grid.constants]
   (params[grid.constants + 3]) instead of row CS (OS), which the dicer then does not write. */
#define TSL_GRID_CS_CONSTANT 16u
#define TSL_GRID_OS_CONSTANT 32u
/* Oi is 1 at every point, known before shading (the shaders leave Oi = Os, and Os is 1): the
   hider keeps no per-vertex colour or opacity of a grid that is also "constant". */
#define TSL_GRID_OPAQUE 64u
/* The grid belongs to a closed opaque surface seen from outside, diced without cracks: where
   its outward side faces away the front of the same surface hides it, and the hider drops
   those triangles even when the surface is two-sided. Outward is the side dPdu x dPdv points
   to, or the other one with TSL_GRID_OUTWARD_FLIP (a mirroring transform). */
#define TSL_GRID_HIDDEN_BACK 128u
#define TSL_GRID_OUTWARD_FLIP 256u

/* TslLight.flags */
#define TSL_LIGHT_ON 1u

/* Fixed matrix indices every frame provides. */
#define TSL_MATRIX_IDENTITY 0u
#define TSL_MATRIX_CURRENT_TO_WORLD 1u
#define TSL_MATRIX_WORLD_TO_CURRENT 2u
#define TSL_MATRIX_CURRENT_TO_SCREEN 3u
#define TSL_MATRIX_CURRENT_TO_NDC 4u
#define TSL_MATRIX_CURRENT_TO_RASTER 5u
#define TSL_MATRIX_FIXED_COUNT 6u

#ifdef __cplusplus
#include <cstdint>
namespace tessera::abi {

struct TslGrid {
  uint32_t nu, nv;         // vertices along u and v; nu * nv <= TSL_MAX_GRID_POINTS
  uint32_t dataBase;       // float offset of the point block in points[]
  uint32_t numRows;        // rows of the point block
  uint32_t surfaceParams;  // word offset of the surface parameter block, or TSL_NONE
  uint32_t displacementParams;
  uint32_t atmosphereParams;
  uint32_t lightList;        // word offset in lightLists[]: count, then light indices
  uint32_t objectToCurrent;  // matrix index: object space of the primitive -> current
  uint32_t flags;            // TSL_GRID_*
  uint32_t primitive;        // primitive id (random seeds, messages)
  // Word offset in params[] of the grid's query block (attribute(), option(), rendererinfo(),
  // textureinfo() answers; layout: tessera::sl::GroupQueries), or TSL_NONE. Was pad[0]; the
  // default keeps zero-initialised grids ("TslGrid g{}") meaning "no queries".
  uint32_t queries = TSL_NONE;
  // Word offset in params[] of the grid's constant Cs and Os (three floats each), read instead
  // of their rows where TSL_GRID_CS_CONSTANT / TSL_GRID_OS_CONSTANT is set, or TSL_NONE.
  uint32_t constants = TSL_NONE;
  // The grid's number in its frame: with the primitive id and the frame, the seed of random()
  // (every grid draws its own numbers, and a uniform random() one per grid).
  uint32_t serial = 0;
  uint32_t pad[2];
};
static_assert(sizeof(TslGrid) == 64);

struct TslLight {
  uint32_t shaderType;  // case label of the light function in the linked group
  uint32_t params;      // word offset of the light's parameter block in params[]
  uint32_t flags;       // TSL_LIGHT_*
  uint32_t categories;  // word offset in lightLists[] of: count, then the interned ids of the
                        // names in the light's __category (split at ','), or TSL_NONE
};
static_assert(sizeof(TslLight) == 16);

struct TslShadePush {
  uint32_t firstGrid;
  uint32_t numGrids;
  float time;
  float dtime;
  uint32_t frame;
  uint32_t prologue;     // 1: run the uniform prologue (see above), 0: shade
  uint32_t uniformBase;  // word offset of this dispatch's region of uniforms[]
  uint32_t numLights;    // light instances in lights[] (the prologue computes each one's)
};

}  // namespace tessera::abi
#endif

#endif /* TESSERA_SHADING_ABI_H */
