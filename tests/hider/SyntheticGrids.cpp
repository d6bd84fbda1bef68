#include "SyntheticGrids.h"

#include <stdexcept>

#include "tessera/shading_abi.h"

namespace tessera::hider::testing {

SyntheticGrid makeGrid(int nu, int nv, const std::function<Vec3(float, float)>& position,
                       Vec3 colour, Vec3 opacity, uint32_t flags) {
  SyntheticGrid g;
  g.nu = nu;
  g.nv = nv;
  g.flags = flags;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      g.P.push_back(position(float(i) / float(nu - 1), float(j) / float(nv - 1)));
      g.Ci.push_back(colour);
      g.Oi.push_back(opacity);
    }
  return g;
}

Vec3 irregularVertex(int i, int j) {
  unsigned h = unsigned(i * 73856093) ^ unsigned(j * 19349663);
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  float dx = float(h & 0xFFFF) / 65536.0f - 0.5f, dy = float(h >> 16) / 65536.0f - 0.5f;
  float x = 5.0f + 0.5f * float(i) + 0.3f * dx, y = 5.0f + 0.5f * float(j) + 0.3f * dy;
  return Vec3{x + 0.37f * y, -y, 4.0f};  // sheared
}

CameraProjection orthoCamera(float scale, float cx, float cy) {
  CameraProjection c;
  c.cameraToRaster = {scale, 0, 0, cx, 0, -scale, 0, cy, 0, 0, 1, 0, 0, 0, 0, 1};
  c.orthographic = true;
  return c;
}

CameraProjection perspectiveCamera(float f, float cx, float cy) {
  CameraProjection c;
  c.cameraToRaster = {f, 0, cx, 0, 0, -f, cy, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  return c;
}

Image hideGrids(vk::Context& ctx, const HiderOptions& options,
                const std::vector<SyntheticGrid>& grids, int batches, HiderStats* stats,
                int64_t expectGrids) {
  const uint32_t rows = TSL_ROW_BUILTIN_COUNT;
  std::vector<abi::TslGrid> descs(grids.size());
  std::vector<float> points(grids.size() * rows * TSL_MAX_GRID_POINTS, 0.0f);
  for (size_t g = 0; g < grids.size(); ++g) {
    const SyntheticGrid& s = grids[g];
    if (size_t(s.nu * s.nv) > TSL_MAX_GRID_POINTS || s.P.size() != size_t(s.nu * s.nv))
      throw std::invalid_argument("synthetic grid too large or inconsistent");
    abi::TslGrid d{};
    d.nu = uint32_t(s.nu);
    d.nv = uint32_t(s.nv);
    d.dataBase = uint32_t(g * rows * TSL_MAX_GRID_POINTS);
    d.numRows = rows;
    d.surfaceParams = d.displacementParams = d.atmosphereParams = TSL_NONE;
    d.flags = s.flags;
    d.primitive = uint32_t(g);
    descs[g] = d;
    for (size_t k = 0; k < s.P.size(); ++k)
      for (uint32_t c = 0; c < 3; ++c) {
        points[d.dataBase + (TSL_ROW_P + c) * TSL_MAX_GRID_POINTS + k] = s.P[k][c];
        points[d.dataBase + (TSL_ROW_CI + c) * TSL_MAX_GRID_POINTS + k] = s.Ci[k][c];
        points[d.dataBase + (TSL_ROW_OI + c) * TSL_MAX_GRID_POINTS + k] = s.Oi[k][c];
      }
  }
  auto hider = Hider::create(ctx, options);
  if (expectGrids >= 0) hider->expectGrids(uint64_t(expectGrids));
  if (!grids.empty()) {
    vk::Buffer gridBuf = ctx.createBuffer(descs.size() * sizeof(abi::TslGrid), "test.grids");
    vk::Buffer pointBuf = ctx.createBuffer(points.size() * 4, "test.points");
    ctx.upload(gridBuf, descs.data(), descs.size() * sizeof(abi::TslGrid));
    ctx.upload(pointBuf, points.data(), points.size() * 4);
    uint32_t n = uint32_t(grids.size());
    uint32_t per = (n + uint32_t(batches) - 1) / uint32_t(batches);
    for (uint32_t first = 0; first < n; first += per) {
      auto cmd = ctx.begin();
      ShadedBatch batch;
      batch.grids = &gridBuf;
      batch.points = &pointBuf;
      batch.firstGrid = first;
      batch.numGrids = std::min(per, n - first);
      hider->hide(*cmd, batch);
      ctx.submit(*cmd);
    }
  }
  Image image = hider->resolve();
  if (stats) *stats = hider->stats();
  return image;
}

}  // namespace tessera::hider::testing
