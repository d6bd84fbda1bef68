// The GPU dicer: packs primitive records and grid descriptors in the layout the dice kernels
// (kernels/dice/*.comp) read, and records their dispatches.
//
// Buffers of a dice dispatch (set 0): binding 0 the grids (16 words each, as RGBA32UI
// texels), binding 1 float points[] (the shading batch's point blocks), binding 2 uint prims[]
// (primitive records, each on a 4-word boundary, as R32UI texels), binding 3 the primitive
// records again as RGBA32UI texels. Push constants: {firstGrid, numGrids}; one workgroup per
// grid.
//
// Dice grid (16 words): nu, nv, dataBase (float offset of the point block), prim (word offset
// of the primitive record), face, flags (bit 0: flip Ng), u0, u1, v0, v1 (float bits), pad.
// Primitive record (words): 0-15 object -> camera (row-vector row-major = GLSL column-major),
// 16 quadric type, 17 primvar records: end of the constant ones (low 16 bits) and of the
// uniform ones (high 16 bits), 18 primvar table offset, 19 P data offset (quadric parameters,
// or camera-space control vertices xyz), 20 faces offset, 21 words per face, 22 basis offset
// (bicubic: u then v matrix, 16 floats each), 23 end of the varying records (low 16 bits) and
// of all records, the vertex ones last (high 16 bits). The table is sorted by interpolation
// class, so the kernel runs one loop per class: lavapipe executes every branch of a loop body
// whether a lane takes it or not, and the loads of the three classes' branches made a single
// loop over the records most of the dicing time.
// Primvar record: destination row, components, interpolation (Interp), data offset.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "runtime/geom/Primitive.h"
#include "runtime/geom/Split.h"
#include "runtime/vk/Context.h"
#include "tessera/shading_abi.h"

namespace tessera::geom {

inline constexpr uint32_t kDiceGridWords = 16;
inline constexpr uint32_t kDiceFlipNormals = 1;

// A primitive variable written to a point-block row.
struct RowBinding {
  const PrimVar* var = nullptr;
  uint32_t row = 0;
  // Constant values written instead of var (e.g. the attribute's Cs when no primvar gives it).
  std::vector<float> constant;
};

// The point-block rows of the primitive variables named like shading globals (Cs, Os, N, s,
// t, st), with the attribute colour and opacity as constants when the primitive has no Cs/Os;
// attributeRows false leaves those two out (the caller passes them with the grid record,
// TSL_GRID_CS_CONSTANT: constant rows were a quarter of dicing).
std::vector<RowBinding> builtinRows(const Primitive& prim, bool attributeRows = true);

// Appends the record of `prim` to `words` and returns its offset.
uint32_t packPrimitive(const Primitive& prim, const std::vector<RowBinding>& rows,
                       std::vector<uint32_t>* words);

std::array<uint32_t, kDiceGridWords> packDiceGrid(const GridDesc& g, uint32_t dataBase,
                                                  uint32_t primBase, bool flipNormals);

// Every quadric type (bit 1 << QuadricType): DiceKernels' default.
inline constexpr uint32_t kAllQuadrics = 0x7F;

// The GLSL source of a family's dice kernel (shading_abi.h + common.glsl + <family>.comp),
// writing the optional globals `globals` (TSL_GLOBAL_* bits); the quadrics' kernel evaluates
// only the types in `quadrics` (bits 1 << QuadricType).
std::string diceKernelSource(Family f, uint32_t globals = TSL_GLOBALS_ALL,
                             uint32_t quadrics = kAllQuadrics);

class DiceKernels {
 public:
  // `globals` (TSL_GLOBAL_* bits): the optional shading globals the grids' kernels read
  // (sl::GroupQueries::globalsRead, united over the frame's groups); the others' rows are left
  // unwritten. P, Ng and the primitive variables are always written.
  // `quadrics`: the quadric types (bits 1 << QuadricType) of the grids the quadrics' kernel
  // will dice (it computes every type it is built for at every point, see quadric.comp).
  explicit DiceKernels(vk::Context& ctx, uint32_t globals = TSL_GLOBALS_ALL,
                       uint32_t quadrics = kAllQuadrics)
      : ctx_(ctx), globals_(globals & TSL_GLOBALS_ALL), quadrics_(quadrics & kAllQuadrics) {}
  // Compiled (SPIR-V cache on disk) and memoised; throws vk::Error on a build failure.
  const vk::Pipeline& pipeline(Family f);
  // Dices grids [first, first + count) of `grids`, all of family f, into `points`.
  void record(vk::CommandList& cl, Family f, const vk::Buffer& grids, uint32_t first,
              uint32_t count, const vk::Buffer& points, const vk::Buffer& prims);

 private:
  vk::Context& ctx_;
  uint32_t globals_, quadrics_;
  std::shared_ptr<vk::Pipeline> pipelines_[kNumFamilies];
};

}  // namespace tessera::geom
