// Bound -> cull -> split until diceable, on the host, per primitive. The result is grid
// descriptors (a parameter sub-range of a face and its dice rate); the GPU dices them.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/geom/Primitive.h"
#include "runtime/state/Camera.h"

namespace tessera::geom {

struct GridDesc {
  uint32_t primitive = 0;  // index into the frame's primitive list
  uint32_t face = 0;
  float u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  uint32_t nu = 2, nv = 2;  // vertices; nu * nv <= kMaxGridPoints
  // Nonzero on a grid of a two-sided closed opaque surface seen from outside, diced without
  // cracks (its face's grids share their edges' vertices): the sign of dPdu x dPdv (camera
  // space) against the outward normal. The front of the surface hides its back there, so the
  // hider may drop back-facing micropolygons (TSL_GRID_HIDDEN_BACK) as it does on one-sided
  // surfaces.
  int8_t outward = 0;
};

struct SplitOptions {
  uint32_t maxGridPoints = 256;  // TSL_MAX_GRID_POINTS
  int maxEyeSplits = 10;         // then a primitive still crossing the eye plane is discarded
  int maxSplitDepth = 48;
  double cullMargin = 2;  // raster pixels beyond the crop window kept (filter support)
  // Curved faces are diced crack-free (one rate per face, equal tiles) unless that costs more
  // than this factor in grid points over adaptive splitting (e.g. a plane in deep perspective).
  bool crackFree = true;
  double crackFreeCostLimit = 2.5;
};

struct SplitStats {
  uint64_t culled = 0;      // (sub)patches outside the viewing frustum or back-facing
  uint64_t backFacing = 0;  // of those, one-sided quadric patches facing away from the eye
  uint64_t eyeSplitDiscarded = 0;
  uint64_t splits = 0;
  uint64_t grids = 0;
  uint64_t gridPoints = 0;
};

// Camera-space axis-aligned bound.
struct Bound {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  void add(const Vec3& p) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  void pad(double d) {
    for (int i = 0; i < 3; ++i) lo[i] -= d, hi[i] += d;
  }
};

// Bound of a face's parameter sub-range from a coarse net of P evaluations, padded for the
// curvature between net points and for the displacement bound.
Bound boundPatch(const Primitive& prim, uint32_t face, double u0, double u1, double v0, double v1);

// Splits every face of `prim` until diceable and appends the grids to `out`.
void splitPrimitive(const Primitive& prim, uint32_t primIndex, const state::Camera& camera,
                    const SplitOptions& options, std::vector<GridDesc>* out, SplitStats* stats);

}  // namespace tessera::geom
