// Builds shaded batches by hand: grids of camera-space points with known Ci and Oi, laid out
// exactly as the shading ABI says (kernels/include/tessera/shading_abi.h), then hides them.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "runtime/hider/Hider.h"

namespace tessera::hider::testing {

using Vec3 = std::array<float, 3>;

struct SyntheticGrid {
  int nu = 2, nv = 2;
  std::vector<Vec3> P;   // nu * nv, vertex k = j*nu + i
  std::vector<Vec3> Ci;  // premultiplied
  std::vector<Vec3> Oi;
  uint32_t flags = 0;
};

// A grid whose vertex (i, j) is at position(u, v) with u = i/(nu-1), v = j/(nv-1), flat colour.
SyntheticGrid makeGrid(int nu, int nv, const std::function<Vec3(float u, float v)>& position,
                       Vec3 colour, Vec3 opacity, uint32_t flags);

// Vertex (i, j) of an irregular sheared lattice: arbitrary float positions (hashed jitter),
// edges in every direction, ~0.5 px micropolygons from raster (5, 5) on, z = 4.
Vec3 irregularVertex(int i, int j);

// Orthographic camera: raster = (x * scale + cx, -y * scale + cy); z passes through.
CameraProjection orthoCamera(float scale, float cx, float cy);
// Perspective camera: raster = (f x / z + cx, -f y / z + cy).
CameraProjection perspectiveCamera(float f, float cx, float cy);

// Uploads the grids as one batch (or `batches` batches in order), hides and resolves.
// `expectGrids` >= 0 is passed to Hider::expectGrids before the first batch.
Image hideGrids(vk::Context& ctx, const HiderOptions& options,
                const std::vector<SyntheticGrid>& grids, int batches = 1,
                HiderStats* stats = nullptr, int64_t expectGrids = -1);

}  // namespace tessera::hider::testing
