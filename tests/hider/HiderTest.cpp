// Hider tests: every expectation is computed here from geometry (areas, filter integrals,
// compositing formulas), never from the hider's own code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <sys/mman.h>

#include "SyntheticGrids.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/shading_abi.h"

namespace tessera::hider::testing {
namespace {

using vk::testing::GpuTest;
constexpr double kPi = 3.14159265358979323846;

double alphaSum(const Image& im) {
  double s = 0;
  for (size_t i = 3; i < im.rgba.size(); i += 4) s += im.rgba[i];
  return s;
}
float alphaAt(const Image& im, int x, int y) {
  return im.rgba[(size_t(y) * im.width + x) * 4 + 3];
}
std::array<float, 4> rgbaAt(const Image& im, int x, int y) {
  size_t o = (size_t(y) * im.width + x) * 4;
  return {im.rgba[o], im.rgba[o + 1], im.rgba[o + 2], im.rgba[o + 3]};
}

// A disc of radius R (raster pixels) centred at (cx, cy), as `sectors` polar grids of
// (nu x nv) vertices: u runs along the angle, v along the radius (the centre row is
// degenerate, as a dicer makes it). In camera space at depth z under orthoCamera(1, 0, 0).
std::vector<SyntheticGrid> discGrids(double cx, double cy, double R, int sectors, int nu, int nv,
                                     float z, Vec3 colour, uint32_t flags) {
  std::vector<SyntheticGrid> out;
  const int segments = sectors * (nu - 1);
  for (int s = 0; s < sectors; ++s) {
    out.push_back(makeGrid(
        nu, nv,
        [&](float u, float v) {
          // Exact integer angle index so neighbouring sectors share vertices bit for bit.
          int a = s * (nu - 1) + int(std::lround(u * (nu - 1)));
          double th = 2 * kPi * (a % segments) / segments;
          double r = R * v;
          return Vec3{float(cx + r * std::cos(th)), float(-(cy + r * std::sin(th))), z};
        },
        colour, {1, 1, 1}, flags));
  }
  return out;
}

double polygonArea(double R, int segments) {
  return 0.5 * segments * R * R * std::sin(2 * kPi / segments);
}

HiderOptions baseOptions(int w, int h) {
  HiderOptions o;
  o.xres = w;
  o.yres = h;
  o.xsamples = o.ysamples = 4;
  o.filter = "box";
  o.xwidth = o.ywidth = 1;
  o.camera = orthoCamera(1, 0, 0);
  return o;
}

TEST_F(GpuTest, HiderSingleQuadCoversItsPixels) {
  HiderOptions o = baseOptions(32, 32);
  // The quad [8, 24) x [4, 12) in raster space, two-sided.
  auto g = makeGrid(
      5, 3,
      [](float u, float v) {
        return Vec3{8 + 16 * u, -(4 + 8 * v), 3};
      },
      {0.25f, 0.5f, 0.75f}, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  HiderStats stats;
  Image im = hideGrids(ctx(), o, {g}, 1, &stats);
  ASSERT_EQ(im.width, 32);
  ASSERT_EQ(im.height, 32);
  EXPECT_EQ(stats.micropolygons, 8u);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      bool inside = x >= 8 && x < 24 && y >= 4 && y < 12;
      auto c = rgbaAt(im, x, y);
      ASSERT_NEAR(c[3], inside ? 1.0f : 0.0f, 1e-6) << x << "," << y;
      ASSERT_NEAR(c[0], inside ? 0.25f : 0.0f, 1e-6) << x << "," << y;
      ASSERT_NEAR(c[2], inside ? 0.75f : 0.0f, 1e-6) << x << "," << y;
      float z = im.z[size_t(y) * 32 + x];
      if (inside)
        ASSERT_NEAR(z, 3.0f, 1e-6);
      else
        ASSERT_TRUE(std::isinf(z));
    }
}

// resolve()'s kernels are built on other threads while batches are hidden: hiders destroyed
// before their builds end (no frame, or a frame given up) wait for them, and one resolved
// right after creation waits for them and renders.
TEST_F(GpuTest, HiderKernelBuildsFinishBeforeTheHiderGoes) {
  for (int i = 0; i < 3; ++i) {
    HiderOptions o = baseOptions(16 + i, 16);  // (other options: other kernel variants)
    o.filter = i == 1 ? "gaussian" : "box";
    o.xwidth = o.ywidth = i == 1 ? 2 : 1;
    std::unique_ptr<Hider> h = Hider::create(ctx(), o);
  }
  HiderOptions o = baseOptions(16, 16);
  std::unique_ptr<Hider> h = Hider::create(ctx(), o);
  Image im = h->resolve();
  ASSERT_EQ(im.width, 16);
  EXPECT_EQ(alphaSum(im), 0.0);
}

class DiscCoverage : public GpuTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(DiscCoverage, EqualsAnalyticArea) {
  HiderOptions o = baseOptions(160, 120);
  o.filter = GetParam();
  o.xwidth = o.ywidth = o.filter == "box" ? 1.0f : 2.0f;
  const double R = 45.3;
  auto grids = discGrids(80.2, 59.7, R, 16, 16, 16, 4.0f, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, grids);
  double area = polygonArea(R, 16 * 15);
  EXPECT_NEAR(area, kPi * R * R, 0.001 * kPi * R * R);  // the mesh is a good disc
  EXPECT_NEAR(alphaSum(im), area, 0.005 * area);
  EXPECT_NEAR(alphaSum(im), kPi * R * R, 0.005 * kPi * R * R);
  // Interior pixels fully covered, far pixels empty.
  EXPECT_FLOAT_EQ(alphaAt(im, 80, 60), 1.0f);
  EXPECT_FLOAT_EQ(alphaAt(im, 2, 2), 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Filters, DiscCoverage, ::testing::Values("box", "gaussian"));

// ---- pinholes ----

// A lattice of (n x m) vertices cut into grids of at most 16 x 16 vertices that share their
// border vertices bit for bit (each vertex comes from the same integer lattice index).
std::vector<SyntheticGrid> latticeGrids(int n, int m, const std::function<Vec3(int, int)>& at,
                                        Vec3 colour, Vec3 opacity, uint32_t flags) {
  std::vector<SyntheticGrid> out;
  for (int j0 = 0; j0 < m - 1; j0 += 15)
    for (int i0 = 0; i0 < n - 1; i0 += 15) {
      int nu = std::min(16, n - i0), nv = std::min(16, m - j0);
      SyntheticGrid g;
      g.nu = nu;
      g.nv = nv;
      g.flags = flags;
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
          g.P.push_back(at(i0 + i, j0 + j));
          g.Ci.push_back(colour);
          g.Oi.push_back(opacity);
        }
      out.push_back(g);
    }
  return out;
}

struct Pt {
  double x, y;
};
// Inside a convex polygon (either winding), with a safety margin in pixels.
bool insideConvex(const std::vector<Pt>& poly, Pt p, double margin) {
  double sign = 0;
  for (size_t k = 0; k < poly.size(); ++k) {
    Pt a = poly[k], b = poly[(k + 1) % poly.size()];
    double len = std::hypot(b.x - a.x, b.y - a.y);
    double e = ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / len;
    if (sign == 0) sign = e > 0 ? 1 : -1;
    if (e * sign < margin) return false;
  }
  return true;
}

TEST_F(GpuTest, HiderEdgeOnDenseGridHasNoPinholes) {
  // A 1 x 1 square, 121 x 121 vertices, tilted 87 degrees away from the viewer and turned
  // 20 degrees about the view axis, under perspective: micropolygons are ~2.5 x 0.1 pixels,
  // thin and sheared, across 81 grids.
  HiderOptions o = baseOptions(200, 120);
  o.camera = perspectiveCamera(240, 100, 60);
  const double tilt = 87 * kPi / 180, roll = 20 * kPi / 180;
  auto world = [&](double u, double v) {
    double x = u - 0.5, y = (v - 0.5) * std::cos(tilt), z = 3 + (v - 0.5) * std::sin(tilt);
    return Vec3{float(x * std::cos(roll) - y * std::sin(roll)),
                float(x * std::sin(roll) + y * std::cos(roll)), float(z)};
  };
  const int n = 121;
  auto grids = latticeGrids(
      n, n, [&](int i, int j) { return world(double(i) / (n - 1), double(j) / (n - 1)); },
      {1, 1, 1}, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, grids, 3);
  std::vector<Pt> sil;
  for (auto [u, v] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
    Vec3 p = world(u, v);
    sil.push_back({240.0 * p[0] / p[2] + 100, -240.0 * p[1] / p[2] + 60});
  }
  int inside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      bool full = true;
      for (Pt c : {Pt{double(x), double(y)}, Pt{x + 1.0, double(y)}, Pt{double(x), y + 1.0},
                   Pt{x + 1.0, y + 1.0}})
        full = full && insideConvex(sil, c, 1e-3);
      if (!full) continue;
      ++inside;
      ASSERT_EQ(alphaAt(im, x, y), 1.0f) << "pinhole at pixel " << x << "," << y;
    }
  EXPECT_GT(inside, 150);  // the strip is about 4 pixels tall
}

TEST_F(GpuTest, HiderFoldedGridHasNoPinholes) {
  // A sheet folded back over itself along a line oblique to the grid lines (so the
  // micropolygons on the fold are bow-ties), seen at a grazing angle in depth, with
  // non-planar jitter; two-sided. Orthographic: raster x = fold(t) with t = 0.8 u + 0.25 v.
  HiderOptions o = baseOptions(160, 100);
  o.camera = orthoCamera(1, 0, 0);
  const int n = 91, m = 61;
  const double c = 0.62;  // fold position in t
  auto fold = [&](double t) { return t < c ? t : 2 * c - t; };
  auto rasterX = [&](double u, double v) { return 10 + 140 * fold(0.8 * u + 0.25 * v); };
  auto rasterY = [&](double v) { return 15 + 70 * v; };
  auto grids = latticeGrids(
      n, m,
      [&](int i, int j) {
        double u = double(i) / (n - 1), v = double(j) / (m - 1);
        double t = 0.8 * u + 0.25 * v;
        double jitter = 0.01 * std::sin(37.0 * i + 11.0 * j);  // depth only: non-planar quads
        return Vec3{float(rasterX(u, v)), float(-rasterY(v)),
                    float(5 + (t < c ? t : 2 * c - t + 0.05) + jitter)};
      },
      {0.2f, 0.6f, 0.9f}, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, grids);
  // Silhouette of row v: x from min(fold(t0), fold(t1)) to the fold at c.
  auto rowSpan = [&](double v) {
    double t0 = 0.25 * v, t1 = 0.8 + 0.25 * v;
    double lo = std::min(fold(t0), fold(t1)), hi = std::max({fold(t0), fold(t1), t1 > c ? c : t1});
    return std::pair{10 + 140 * lo, 10 + 140 * hi};
  };
  int inside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      double v0 = (y - 15) / 70.0, v1 = (y + 1 - 15) / 70.0;
      if (v0 < 0.001 || v1 > 0.999) continue;
      bool full = true;
      for (int k = 0; k <= 8; ++k) {
        auto [lo, hi] = rowSpan(v0 + (v1 - v0) * k / 8.0);
        full = full && x >= lo + 0.01 && x + 1 <= hi - 0.01;
      }
      if (!full) continue;
      ++inside;
      ASSERT_EQ(alphaAt(im, x, y), 1.0f) << "pinhole at pixel " << x << "," << y;
    }
  EXPECT_GT(inside, 4000);
}

TEST_F(GpuTest, HiderDiscFanCentreHasNoPinholes) {
  // Every sample of the disc interior is covered, including around the centre where 16
  // grids meet in degenerate triangles.
  HiderOptions o = baseOptions(64, 64);
  o.xsamples = o.ysamples = 8;
  auto grids = discGrids(32.0, 32.0, 20.0, 16, 16, 16, 2.0f, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, grids);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      double far = 0;
      for (auto [dx, dy] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}})
        far = std::max(far, std::hypot(x + dx - 32.0, y + dy - 32.0));
      if (far < 19.9) {
        ASSERT_EQ(alphaAt(im, x, y), 1.0f) << x << "," << y;
      }
    }
}

TEST_F(GpuTest, HiderSamplesOnSharedEdgesAndVerticesCountExactlyOnce) {
  // Samples without jitter sit at quarter-pixel centres; the mesh's vertices are on the
  // quarter-pixel lattice too, so many samples lie exactly on shared edges (in many
  // directions: vertices are displaced irregularly) and on shared vertices. With Oi = 0.5 a
  // sample counted twice would composite to 0.75 and a missed one to 0: every interior pixel
  // must be exactly 0.5.
  for (uint32_t flags : {uint32_t(TSL_GRID_TWO_SIDED), 0u}) {
    HiderOptions o = baseOptions(48, 40);
    o.xsamples = o.ysamples = 2;
    o.jitter = false;
    const int n = 45, m = 37;
    auto at = [](int i, int j) {
      unsigned h = unsigned(i * 73856093) ^ unsigned(j * 19349663);
      h = (h ^ (h >> 13)) * 0x5bd1e995u;
      float dx = 0.25f * float(int(h % 3) - 1), dy = 0.25f * float(int((h >> 8) % 3) - 1);
      float x = 1.5f + float(i) + dx, y = 1.5f + float(j) + dy;
      return Vec3{x, -y, 4.0f};  // u right, v down in raster: front-facing
    };
    auto grids = latticeGrids(n, m, at, {0.25f, 0.25f, 0.25f}, {0.5f, 0.5f, 0.5f}, flags);
    Image im = hideGrids(ctx(), o, grids, 2);
    for (int y = 3; y < 1 + m - 3; ++y)
      for (int x = 3; x < 1 + n - 3; ++x)
        ASSERT_NEAR(alphaAt(im, x, y), 0.5f, 1e-6) << x << "," << y << " flags " << flags;
  }
  // A fan of 16 grids whose common centre vertex is a sample position.
  HiderOptions o = baseOptions(40, 40);
  o.xsamples = o.ysamples = 2;
  o.jitter = false;
  std::vector<SyntheticGrid> fan;
  const int sectors = 16;
  for (int s = 0; s < sectors; ++s)
    fan.push_back(makeGrid(
        2, 5,
        [&](float u, float v) {
          int a = (s + int(std::lround(u))) % sectors;
          double th = 2 * kPi * a / sectors;
          // Radii on the quarter-pixel lattice along the axes and diagonals.
          double r = 16.0 * v;
          return Vec3{float(20.25 + std::round(4 * r * std::cos(th)) / 4),
                      float(-(20.25 + std::round(4 * r * std::sin(th)) / 4)), 3.0f};
        },
        {0.25f, 0.25f, 0.25f}, {0.5f, 0.5f, 0.5f}, TSL_GRID_TWO_SIDED));
  Image im = hideGrids(ctx(), o, fan);
  for (int y = 12; y < 28; ++y)
    for (int x = 12; x < 28; ++x) ASSERT_NEAR(alphaAt(im, x, y), 0.5f, 1e-6) << x << "," << y;
}

TEST_F(GpuTest, HiderIrregularDenseMeshCountsEverySampleOnce) {
  // Jittered samples against a dense irregular mesh (vertices at arbitrary float positions,
  // micropolygons ~0.5 px, many of them non-convex or bow-ties... all two-sided), Oi = 0.5:
  // a sample missed by both neighbours or counted by both breaks alpha == 0.5.
  HiderOptions o = baseOptions(160, 120);
  o.xsamples = o.ysamples = 8;
  const int n = 301, m = 221;
  auto grids = latticeGrids(n, m, irregularVertex, {0.25f, 0.25f, 0.25f}, {0.5f, 0.5f, 0.5f},
                            TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, grids, 4);
  int checked = 0;
  for (int y = 8; y < 110; ++y)
    for (int x = 0; x < 160; ++x) {
      // inside the sheared lattice: x - 0.37 y within [8, 150] away from the ragged border
      double x0 = x - 0.37 * (y + 1), x1 = x + 1 - 0.37 * y;
      if (x0 < 8 || x1 > 150) continue;
      ++checked;
      ASSERT_NEAR(alphaAt(im, x, y), 0.5f, 1e-6) << x << "," << y;
    }
  EXPECT_GT(checked, 10000);
}

// ---- compositing ----

SyntheticGrid rect(double x0, double y0, double x1, double y1, float z, Vec3 ci, Vec3 oi,
                   uint32_t flags = TSL_GRID_TWO_SIDED) {
  return makeGrid(
      4, 4,
      [=](float u, float v) {
        return Vec3{float(x0 + (x1 - x0) * u), float(-(y0 + (y1 - y0) * v)), z};
      },
      ci, oi, flags);
}

TEST_F(GpuTest, HiderHalfOpaqueQuadsCompositeInDepthOrderWhateverTheSubmissionOrder) {
  HiderOptions o = baseOptions(48, 32);
  // Red (premultiplied: Ci = Oi * Cs) in front at z = 2, blue behind at z = 4, Oi = 0.5.
  SyntheticGrid red = rect(4, 4, 28, 28, 2.0f, {0.5f, 0, 0}, {0.5f, 0.5f, 0.5f});
  SyntheticGrid blue = rect(16, 8, 44, 24, 4.0f, {0, 0, 0.5f}, {0.5f, 0.5f, 0.5f});
  for (int order = 0; order < 2; ++order) {
    std::vector<SyntheticGrid> grids = order == 0 ? std::vector{red, blue} : std::vector{blue, red};
    for (int batches : {1, 2}) {
      Image im = hideGrids(ctx(), o, grids, batches);
      // Overlap: C = Cr + (1 - 0.5) Cb, alpha = 0.5 + 0.5 * 0.5.
      auto both = rgbaAt(im, 20, 16);
      EXPECT_NEAR(both[0], 0.5f, 1e-5);
      EXPECT_NEAR(both[1], 0.0f, 1e-5);
      EXPECT_NEAR(both[2], 0.25f, 1e-5);
      EXPECT_NEAR(both[3], 0.75f, 1e-5);
      auto onlyRed = rgbaAt(im, 8, 20);
      EXPECT_NEAR(onlyRed[0], 0.5f, 1e-5);
      EXPECT_NEAR(onlyRed[3], 0.5f, 1e-5);
      auto onlyBlue = rgbaAt(im, 40, 16);
      EXPECT_NEAR(onlyBlue[2], 0.5f, 1e-5);
      EXPECT_NEAR(onlyBlue[3], 0.5f, 1e-5);
      EXPECT_TRUE(std::isinf(im.z[16 * 48 + 20]));  // nothing reaches the z threshold
    }
  }
}

TEST_F(GpuTest, HiderLayersWithColouredOpacityAndAnOpaqueBackground) {
  HiderOptions o = baseOptions(16, 16);
  // Front to back: A (Oi = 0.2,0.4,0.6), B (Oi = 0.5), opaque C; plus D behind C (hidden).
  Vec3 oa{0.2f, 0.4f, 0.6f}, ob{0.5f, 0.5f, 0.5f};
  Vec3 ca{0.2f * 0.9f, 0.4f * 0.1f, 0.6f * 0.5f}, cb{0.5f * 0.3f, 0.5f * 0.7f, 0.5f * 0.2f};
  Vec3 cc{0.1f, 0.8f, 0.3f};
  std::vector<SyntheticGrid> grids = {
      rect(0, 0, 16, 16, 7.0f, {1, 1, 1}, {1, 1, 1}), rect(0, 0, 16, 16, 3.0f, cb, ob),
      rect(0, 0, 16, 16, 5.0f, cc, {1, 1, 1}), rect(0, 0, 16, 16, 1.0f, ca, oa)};
  for (int maxLayers : {8, 2}) {
    o.maxLayers = maxLayers;
    Image im = hideGrids(ctx(), o, grids);
    auto px = rgbaAt(im, 8, 8);
    float alpha = 0;
    for (int ch = 0; ch < 3; ++ch) {
      double c = ca[ch], a = oa[ch];
      c += (1 - a) * cb[ch];
      a += (1 - a) * ob[ch];
      c += (1 - a) * cc[ch];
      EXPECT_NEAR(px[ch], c, 1e-5) << "channel " << ch << " maxLayers " << maxLayers;
      alpha += 1.0f / 3.0f;
    }
    EXPECT_NEAR(px[3], 1.0f, 1e-5);
    EXPECT_NEAR(im.z[8 * 16 + 8], 5.0f, 1e-5);  // the opaque layer
  }
}

TEST_F(GpuTest, HiderManyTransparentLayersCompositeExactlyBeyondMaxLayers) {
  // 12 layers of Oi = 0.25, submitted out of depth order, with maxLayers 4 and 16: layers
  // beyond the kept ones are merged in depth order, so both give exact "over" compositing.
  HiderOptions o = baseOptions(8, 8);
  std::vector<SyntheticGrid> grids;
  auto depthOf = [](int k) { return 1.0f + float((k * 7) % 12); };
  for (int k = 0; k < 12; ++k) {
    float g = float(k) / 11.0f;
    grids.push_back(
        rect(0, 0, 8, 8, depthOf(k), {0.25f * g, 0.25f * (1 - g), 0.0f}, {0.25f, 0.25f, 0.25f}));
  }
  std::vector<std::pair<float, int>> byDepth;
  for (int k = 0; k < 12; ++k) byDepth.push_back({depthOf(k), k});
  std::sort(byDepth.begin(), byDepth.end());
  double c0 = 0, c1 = 0, a = 0;
  for (auto [z, k] : byDepth) {
    double g = k / 11.0;
    c0 += (1 - a) * 0.25 * g;
    c1 += (1 - a) * 0.25 * (1 - g);
    a += (1 - a) * 0.25;
  }
  for (int maxLayers : {16, 4, 1}) {
    o.maxLayers = maxLayers;
    Image im = hideGrids(ctx(), o, grids, 3);
    auto px = rgbaAt(im, 4, 4);
    EXPECT_NEAR(px[0], c0, 2e-6) << "maxLayers " << maxLayers;
    EXPECT_NEAR(px[1], c1, 2e-6) << "maxLayers " << maxLayers;
    EXPECT_NEAR(px[3], a, 2e-6) << "maxLayers " << maxLayers;
  }
}

// ---- pixel filters ----

// The RISpec filter functions (and the disk / Mitchell extras), written from the spec here.
double filterValue(const std::string& name, double x, double y, double xw, double yw) {
  if (name == "box") return 1;
  if (name == "triangle") return (1 - std::abs(x) / (xw / 2)) * (1 - std::abs(y) / (yw / 2));
  if (name == "catmull-rom") {
    double r = std::hypot(x, y);
    if (r >= 2) return 0;
    return r < 1 ? 3 * r * r * r - 5 * r * r + 2 : -r * r * r + 5 * r * r - 8 * r + 4;
  }
  if (name == "gaussian") {
    x *= 2 / xw;
    y *= 2 / yw;
    return std::exp(-2 * (x * x + y * y));
  }
  if (name == "sinc") {
    auto s = [](double v, double w) {
      if (v == 0) return 1.0;
      double t = kPi * v;
      return std::cos(0.5 * t / w) * std::sin(t) / t;
    };
    return s(x, xw) * s(y, yw);
  }
  if (name == "disk") {
    double u = x / (xw / 2), v = y / (yw / 2);
    return u * u + v * v <= 1 ? 1 : 0;
  }
  if (name == "mitchell") {
    auto m = [](double t) {
      const double B = 1.0 / 3, C = 1.0 / 3;
      t = std::abs(t);
      if (t < 1)
        return ((12 - 9 * B - 6 * C) * t * t * t + (-18 + 12 * B + 6 * C) * t * t + (6 - 2 * B)) /
               6;
      if (t < 2)
        return ((-B - 6 * C) * t * t * t + (6 * B + 30 * C) * t * t + (-12 * B - 48 * C) * t +
                (8 * B + 24 * C)) /
               6;
      return 0.0;
    };
    return m(x * 4 / xw) * m(y * 4 / yw);
  }
  ADD_FAILURE() << "unknown filter " << name;
  return 0;
}

// Fraction of the filter's weight (over its support box) on the side x > d of a vertical edge.
double edgeProfile(const std::string& name, double xw, double yw, double d) {
  const int N = 600;
  double num = 0, den = 0;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      double x = (-0.5 + (i + 0.5) / N) * xw, y = (-0.5 + (j + 0.5) / N) * yw;
      double f = filterValue(name, x, y, xw, yw);
      den += f;
      if (x > d) num += f;
    }
  return num / den;
}

struct FilterCase {
  const char* name;
  float width;
};
void PrintTo(const FilterCase& c, std::ostream* os) {
  *os << c.name << " " << c.width;
}
class FilterProfile : public GpuTest, public ::testing::WithParamInterface<FilterCase> {};

TEST_P(FilterProfile, VerticalEdgeFollowsTheFilterIntegral) {
  const FilterCase fc = GetParam();
  // The profile of a vertical edge is the same on every row: the test compares the mean over
  // 20 rows with the filter's integral (within 2%, as the spec asks); single pixels also
  // carry the stratified sampling noise of the one partly covered sample column (~1%).
  HiderOptions o = baseOptions(64, 24);
  o.xsamples = o.ysamples = 16;
  o.filter = fc.name;
  o.xwidth = o.ywidth = fc.width;
  const double edge = 30.3;  // raster x of the edge; covered to its right
  auto g = makeGrid(
      6, 6,
      [&](float u, float v) {
        return Vec3{float(edge + 60 * u), float(-(-10 + 44 * v)), 2};
      },
      {1, 1, 1}, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, {g});
  int reach = int(std::ceil(fc.width / 2)) + 1;
  double worst = 0;
  for (int x = int(edge) - reach; x <= int(edge) + reach; ++x) {
    double expected = edgeProfile(fc.name, fc.width, fc.width, edge - (x + 0.5));
    double mean = 0;
    for (int y = 2; y < 22; ++y) {
      EXPECT_NEAR(alphaAt(im, x, y), expected, 0.05) << fc.name << " pixel " << x << "," << y;
      mean += alphaAt(im, x, y) / 20.0;
    }
    EXPECT_NEAR(mean, expected, 0.005) << fc.name << " column " << x;
    worst = std::max(worst, std::abs(mean - expected));
  }
  RecordProperty("worst_column_error", std::to_string(worst));
  EXPECT_LT(worst, 0.02);  // the spec's bound; the mean is held to 0.5% above
}

INSTANTIATE_TEST_SUITE_P(Filters, FilterProfile,
                         ::testing::Values(FilterCase{"box", 1}, FilterCase{"box", 2},
                                           FilterCase{"triangle", 2}, FilterCase{"catmull-rom", 4},
                                           FilterCase{"gaussian", 2}, FilterCase{"gaussian", 3},
                                           FilterCase{"sinc", 4}, FilterCase{"disk", 3},
                                           FilterCase{"mitchell", 4}),
                         [](const ::testing::TestParamInfo<FilterCase>& info) {
                           std::string n = info.param.name;
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n + std::to_string(int(info.param.width));
                         });

// ---- depth ----

// Grids shaded "constant" and opaque before shading (TSL_GRID_OPAQUE) are hidden from their
// positions and their micropolygons' constant colours alone: the pool rows of their vertices'
// Ci.gb and Oi (verts1, verts2) are neither written nor read, so on lavapipe, where device
// memory is process memory, those pages stay non-resident (19 MB of a 1080p frame's). The
// set-up pass used to read them.
TEST_F(GpuTest, HiderLeavesThePerVertexShadingRowsOfConstantOpaqueGridsUntouched) {
  if (!ctx().isSoftware()) GTEST_SKIP() << "residency of device memory: lavapipe only";
  // A context of its own: the shared one's blocks may hold pages earlier tests of this process
  // touched (ctest runs each test alone; a run of the whole binary does not).
  vk::ContextOptions co;
  co.validation = true;
  co.pipelineCacheDir = vk::testing::testCacheDirectory();
  std::unique_ptr<vk::Context> own = vk::Context::create(co);
  vk::Context& cx = *own;
  HiderOptions o = baseOptions(64, 64);
  // 2048 grids, all the same 16 x 16 vertices over [8, 56) x [8, 56): verts1 is 8 MiB, whole
  // huge pages of it shared with no other buffer.
  const uint32_t n = 2048, side = 16;
  SyntheticGrid g = makeGrid(
      side, side,
      [](float u, float v) {
        return Vec3{8 + 48 * u, -(8 + 48 * v), 2};
      },
      {0.5f, 0.25f, 0.125f}, {1, 1, 1}, TSL_GRID_CONSTANT_SHADING | TSL_GRID_OPAQUE);
  const uint32_t rows = TSL_ROW_BUILTIN_COUNT;
  std::vector<float> points(size_t(rows) * TSL_MAX_GRID_POINTS, 0.0f);
  for (size_t k = 0; k < g.P.size(); ++k)
    for (uint32_t c = 0; c < 3; ++c) {
      points[(TSL_ROW_P + c) * TSL_MAX_GRID_POINTS + k] = g.P[k][c];
      points[(TSL_ROW_CI + c) * TSL_MAX_GRID_POINTS + k] = g.Ci[k][c];
      points[(TSL_ROW_OI + c) * TSL_MAX_GRID_POINTS + k] = g.Oi[k][c];
    }
  abi::TslGrid d{};
  d.nu = d.nv = side;
  d.numRows = rows;
  d.surfaceParams = d.displacementParams = d.atmosphereParams = TSL_NONE;
  d.flags = g.flags;
  std::vector<abi::TslGrid> descs(n, d);  // every record points at the same point block
  vk::Buffer gridBuf = cx.createBuffer(descs.size() * sizeof(abi::TslGrid), "test.grids");
  vk::Buffer pointBuf = cx.createBuffer(points.size() * 4, "test.points");
  cx.upload(gridBuf, descs.data(), descs.size() * sizeof(abi::TslGrid));
  cx.upload(pointBuf, points.data(), points.size() * 4);
  auto hider = Hider::create(cx, o);
  hider->expectGrids(n);
  {
    auto cmd = cx.begin();
    ShadedBatch batch;
    batch.grids = &gridBuf;
    batch.points = &pointBuf;
    batch.firstGrid = 0;
    batch.numGrids = n;
    hider->hide(*cmd, batch);
    cx.submit(*cmd);
  }
  Image im = hider->resolve();
  EXPECT_NEAR(alphaSum(im), 48.0 * 48.0, 1e-3);
  auto c = rgbaAt(im, 30, 30);
  EXPECT_NEAR(c[0], 0.5f, 1e-6);
  EXPECT_NEAR(c[2], 0.125f, 1e-6);
  // Resident 4 KiB pages of a buffer's interior (its first and last 2 MiB left out: they may
  // share a huge page with a neighbour).
  auto resident = [&](const vk::Buffer& b, size_t* pages) {
    const uintptr_t huge = uintptr_t(2) << 20;
    auto* base = static_cast<char*>(cx.map(b));
    EXPECT_NE(base, nullptr);
    uintptr_t lo = (reinterpret_cast<uintptr_t>(base) + 2 * huge - 1) & ~(huge - 1);
    uintptr_t hi = (reinterpret_cast<uintptr_t>(base) + b.size() - huge) & ~(huge - 1);
    *pages = hi > lo ? (hi - lo) / 4096 : 0;
    std::vector<unsigned char> r(*pages + 1);
    if (*pages == 0 || mincore(reinterpret_cast<void*>(lo), hi - lo, r.data()) != 0)
      return size_t(0);
    size_t n = 0;
    for (size_t i = 0; i < *pages; ++i) n += r[i] & 1u;
    return n;
  };
  // (verts2, a quarter of verts1's size, has no whole huge page of its own here.)
  size_t pages0 = 0, pages1 = 0;
  const size_t r0 = resident(hider->poolBuffer(0), &pages0);
  const size_t r1 = resident(hider->poolBuffer(1), &pages1);
  ASSERT_GT(pages0, 0u);
  ASSERT_GT(pages1, 0u);
  EXPECT_EQ(r0, pages0) << "verts0 (positions) is written for every grid";
  EXPECT_EQ(r1, 0u) << "verts1 (Ci.gb, Oi.rg) of " << pages1 << " pages";
}

TEST_F(GpuTest, HiderInterpenetratingGridsZTest) {
  HiderOptions o = baseOptions(64, 32);
  // Two planes crossing at x = 32.5: red z = 3 + 0.05 (x - 32.5), blue z = 3 - 0.05 (x - 32.5).
  auto plane = [](float slope, Vec3 ci) {
    return makeGrid(
        9, 5,
        [=](float u, float v) {
          float x = 64 * u, y = 32 * v;
          return Vec3{x, -y, 3 + slope * (x - 32.5f)};
        },
        ci, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  };
  Image im = hideGrids(ctx(), o, {plane(0.05f, {1, 0, 0}), plane(-0.05f, {0, 0, 1})});
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      auto c = rgbaAt(im, x, y);
      float z = im.z[size_t(y) * 64 + x];
      if (x < 32) {  // red in front
        ASSERT_NEAR(c[0], 1.0f, 1e-6);
        ASSERT_NEAR(c[2], 0.0f, 1e-6);
        // nearest sample of the pixel: z = 3 + 0.05 (xs - 32.5) with xs in [x, x+1)
        ASSERT_GE(z, 3 + 0.05f * (x - 32.5f) - 1e-5f);
        ASSERT_LE(z, 3 + 0.05f * (x + 1 - 32.5f) + 1e-5f);
      } else if (x > 32) {
        ASSERT_NEAR(c[2], 1.0f, 1e-6);
        ASSERT_NEAR(c[0], 0.0f, 1e-6);
        ASSERT_LE(z, 3 - 0.05f * (x - 32.5f) + 1e-5f);
        ASSERT_GE(z, 3 - 0.05f * (x + 1 - 32.5f) - 1e-5f);
      } else {  // the crossing pixel: half and half
        ASSERT_NEAR(c[0], 0.5f, 0.13f);
        ASSERT_NEAR(c[0] + c[2], 1.0f, 1e-6);
      }
    }
}

TEST_F(GpuTest, HiderClippingPlanes) {
  HiderOptions o = baseOptions(40, 20);
  o.camera.nearClip = 2.0f;
  o.camera.farClip = 10.0f;
  // z ramps from 0 to 14 across x; micropolygons touching z < 2 are dropped (eye split),
  // samples beyond z = 10 are ignored.
  auto g = makeGrid(
      41, 3,
      [](float u, float v) {
        return Vec3{40 * u, -20 * v, 14 * u};
      },
      {1, 1, 1}, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  Image im = hideGrids(ctx(), o, {g});
  for (int x = 0; x < 40; ++x) {
    float a = alphaAt(im, x, 10);
    double z0 = 14.0 * x / 40, z1 = 14.0 * (x + 1) / 40;
    if (z0 < 2.0) {
      EXPECT_EQ(a, 0.0f) << x;  // its micropolygon has a vertex in front of the near plane
    } else if (z1 <= 10.0) {
      EXPECT_EQ(a, 1.0f) << x;
    } else if (z0 >= 10.0) {
      EXPECT_EQ(a, 0.0f) << x;
    }
  }
}

// ---- culling ----

TEST_F(GpuTest, HiderBackFaceCulling) {
  HiderOptions o = baseOptions(16, 16);
  // u along +x, v along -y (camera): dPdu x dPdv = -z points at the eye: front-facing.
  auto front = [](uint32_t flags) {
    return makeGrid(
        3, 3,
        [](float u, float v) {
          return Vec3{2 + 12 * u, -(2 + 12 * v), 3};
        },
        {1, 1, 1}, {1, 1, 1}, flags);
  };
  auto back = [](uint32_t flags) {  // v along +y: faces away
    return makeGrid(
        3, 3,
        [](float u, float v) {
          return Vec3{2 + 12 * u, -(14 - 12 * v), 3};
        },
        {1, 1, 1}, {1, 1, 1}, flags);
  };
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {front(0)}), 8, 8), 1.0f);
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {back(0)}), 8, 8), 0.0f);
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {front(TSL_GRID_FLIP_NORMALS)}), 8, 8), 0.0f);
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {back(TSL_GRID_FLIP_NORMALS)}), 8, 8), 1.0f);
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {back(TSL_GRID_TWO_SIDED)}), 8, 8), 1.0f);
  // Perspective does not change the rule.
  o.camera = perspectiveCamera(20, 8, 8);
  auto persp = [](bool flip) {
    return makeGrid(
        3, 3,
        [=](float u, float v) {
          return Vec3{-0.5f + u, flip ? -0.5f + v : 0.5f - v, 2.0f + u};
        },
        {1, 1, 1}, {1, 1, 1}, 0);
  };
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {persp(false)}), 8, 8), 1.0f);
  EXPECT_EQ(alphaAt(hideGrids(ctx(), o, {persp(true)}), 8, 8), 0.0f);
}

// ---- image window, bands, batches ----

TEST_F(GpuTest, HiderCropWindowMatchesTheFullImage) {
  HiderOptions o = baseOptions(96, 64);
  o.filter = "gaussian";
  o.xwidth = o.ywidth = 2.5f;
  auto grids = discGrids(40.3, 30.1, 25.0, 8, 16, 16, 3.0f, {0.3f, 0.6f, 0.9f}, TSL_GRID_TWO_SIDED);
  Image full = hideGrids(ctx(), o, grids);
  o.cropX0 = 17;
  o.cropX1 = 61;
  o.cropY0 = 9;
  o.cropY1 = 40;
  Image crop = hideGrids(ctx(), o, grids);
  ASSERT_EQ(crop.width, 44);
  ASSERT_EQ(crop.height, 31);
  EXPECT_EQ(crop.originX, 17);
  EXPECT_EQ(crop.originY, 9);
  for (int y = 0; y < crop.height; ++y)
    for (int x = 0; x < crop.width; ++x) {
      auto a = rgbaAt(crop, x, y), b = rgbaAt(full, x + 17, y + 9);
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(a[c], b[c], 1e-6) << x << "," << y;
    }
}

// A frame large enough that the filter writes the image's colour and depth arrays in place
// (Context::importHostMemory, arrays of 1 MiB and more) against a crop of it small enough to
// be downloaded: the same pixels, and the empty ones are written too (+inf depth, no colour).
TEST_F(GpuTest, HiderFrameWrittenInPlaceMatchesADownloadedCropOfIt) {
  HiderOptions o = baseOptions(640, 480);
  o.filter = "gaussian";
  auto grids =
      discGrids(300.2, 230.7, 190.0, 24, 16, 16, 3.0f, {0.3f, 0.6f, 0.9f}, TSL_GRID_TWO_SIDED);
  Image full = hideGrids(ctx(), o, grids);
  ASSERT_GE(full.z.size() * 4, size_t(1) << 20) << "both arrays are large enough to import";
  EXPECT_EQ(full.z[0], std::numeric_limits<float>::infinity());
  for (int c = 0; c < 4; ++c) EXPECT_EQ(full.rgba[c], 0.0f);
  EXPECT_NEAR(rgbaAt(full, 300, 230)[3], 1.0, 1e-6);
  o.cropX0 = 250;
  o.cropX1 = 350;
  o.cropY0 = 20;  // across the disc's edge: covered, partly covered and empty pixels
  o.cropY1 = 100;
  Image crop = hideGrids(ctx(), o, grids);
  ASSERT_LT(crop.rgba.size() * 4, size_t(1) << 20) << "the crop is downloaded";
  for (int y = 0; y < crop.height; ++y)
    for (int x = 0; x < crop.width; ++x) {
      auto a = rgbaAt(crop, x, y), b = rgbaAt(full, x + 250, y + 20);
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(a[c], b[c], 1e-6) << x << "," << y;
      ASSERT_EQ(crop.z[size_t(y) * crop.width + x], full.z[size_t(y + 20) * full.width + x + 250])
          << x << "," << y;
    }
}

// Sparse specks of one or two pixels a side (squares on pixel boundaries: all of their pixels'
// samples, none of their neighbours'), under a 5 x 5 box filter: every pixel's alpha is the
// number of covered pixels in its 5 x 5 neighbourhood over 25, and colour follows. The filter
// skips blocks whose footprint reaches no micropolygon (setup.comp's occupancy tiles): specks
// on and across tile boundaries and at the image's edges, in a frame written in place and in a
// crop (downloaded, another tiling of the region) of it.
TEST_F(GpuTest, HiderSparseSpecksUnderAWideBoxFilterExactly) {
  const int w = 640, h = 480;
  struct Speck {
    int x, y, size;
  };
  std::vector<Speck> specks = {{0, 0, 1},     {w - 1, 0, 1}, {0, h - 1, 1}, {w - 2, h - 2, 2},
                               {3, 3, 2},     {4, 12, 1},    {7, 8, 2},     {8, 7, 1},
                               {101, 203, 2}, {102, 207, 1}, {300, 299, 2}, {303, 300, 1},
                               {35, 60, 2},   {200, 100, 2}};
  uint32_t r = 12345;
  while (specks.size() < 160) {
    r = r * 1664525u + 1013904223u;
    specks.push_back({int((r >> 8) % uint32_t(w - 1)), int((r >> 20) % uint32_t(h - 1)),
                      1 + int((r >> 4) & 1u)});
  }
  const Vec3 colour = {0.3f, 0.6f, 0.9f};
  std::vector<SyntheticGrid> grids;
  std::vector<int> at(size_t(w) * h, 0);  // covered pixels
  for (const Speck& k : specks) {
    grids.push_back(makeGrid(
        2, 2,
        [&](float u, float v) {
          return Vec3{float(k.x) + float(k.size) * u, -(float(k.y) + float(k.size) * v), 3.0f};
        },
        colour, {1, 1, 1}, TSL_GRID_TWO_SIDED));
    for (int y = k.y; y < k.y + k.size; ++y)
      for (int x = k.x; x < k.x + k.size; ++x) at[size_t(y) * w + x] = 1;
  }
  auto expectPixels = [&](const Image& im) {
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const int fx = x + im.originX, fy = y + im.originY;
        int n = 0;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            int qx = fx + dx, qy = fy + dy;
            if (qx >= 0 && qy >= 0 && qx < w && qy < h) n += at[size_t(qy) * w + qx];
          }
        const float alpha = float(n) / 25.0f;
        auto got = rgbaAt(im, x, y);
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(got[c], colour[size_t(c)] * alpha, 1e-5) << fx << "," << fy;
        ASSERT_NEAR(got[3], alpha, 1e-5) << fx << "," << fy;
        const float z = im.z[size_t(y) * im.width + x];
        if (at[size_t(fy) * w + fx])
          ASSERT_EQ(z, 3.0f) << fx << "," << fy;
        else
          ASSERT_TRUE(std::isinf(z)) << fx << "," << fy;
      }
  };
  HiderOptions o = baseOptions(w, h);
  o.xwidth = o.ywidth = 5;
  // Samples at their strata's centres: a jittered sample within half a unit in the last place
  // of a pixel's edge lies on it in float raster coordinates (and goes to the neighbour).
  o.jitter = false;
  Image full = hideGrids(ctx(), o, grids);
  ASSERT_GE(full.rgba.size() * 4, size_t(1) << 20) << "written in place";
  expectPixels(full);
  o.cropX0 = 1;
  o.cropX1 = 167;
  o.cropY0 = 198;
  o.cropY1 = 307;
  Image crop = hideGrids(ctx(), o, grids);
  ASSERT_LT(crop.rgba.size() * 4, size_t(1) << 20) << "downloaded";
  expectPixels(crop);
}

TEST_F(GpuTest, HiderBandsAndBatchesDoNotChangeTheImage) {
  // Smooth grids (own sample colours, contest passes) and "constant" ones (colours by name, no
  // per-sample colours: bands of 8 bytes a sample); a uniformly coloured disc looks the same
  // either way.
  Image smooth;
  for (uint32_t shading : {0u, uint32_t(TSL_GRID_CONSTANT_SHADING)}) {
    SCOPED_TRACE(shading ? "constant" : "smooth");
    HiderOptions o = baseOptions(120, 90);
    o.filter = "catmull-rom";
    o.xwidth = o.ywidth = 4;
    auto grids = discGrids(60.0, 45.0, 38.0, 40, 11, 16, 3.0f, {0.7f, 0.2f, 0.4f},
                           TSL_GRID_TWO_SIDED | shading);
    HiderStats one, many;
    Image a = hideGrids(ctx(), o, grids, 1, &one);
    o.sampleMemoryBytes = 1 << 20;  // forces bands of a few rows
    Image b = hideGrids(ctx(), o, grids, 7, &many);
    EXPECT_EQ(one.bands, 1);
    EXPECT_GT(many.bands, shading ? 1 : 3);  // (a third of the bytes per sample: taller bands)
    EXPECT_EQ(one.micropolygons, 40u * 10 * 15);
    EXPECT_EQ(many.micropolygons, one.micropolygons);
    EXPECT_EQ(many.visibleMicropolygons, one.visibleMicropolygons);
    for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_NEAR(a.rgba[i], b.rgba[i], 1e-6) << i;
    for (size_t i = 0; i < a.z.size(); ++i) ASSERT_EQ(a.z[i], b.z[i]) << i;
    // Candidate lists built per band (frames whose lists do not fit at once) give the same
    // image.
    o.scatterOnce = false;
    HiderStats perBand;
    Image c = hideGrids(ctx(), o, grids, 7, &perBand);
    EXPECT_EQ(perBand.bands, many.bands);
    for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_NEAR(a.rgba[i], c.rgba[i], 1e-6) << i;
    for (size_t i = 0; i < a.z.size(); ++i) ASSERT_EQ(a.z[i], c.z[i]) << i;
    if (!shading) {
      smooth = std::move(a);
    } else {
      for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_NEAR(a.rgba[i], smooth.rgba[i], 1e-6) << i;
      for (size_t i = 0; i < a.z.size(); ++i) ASSERT_EQ(a.z[i], smooth.z[i]) << i;
    }
  }
}

// Each band's raster runs on the list of grids reaching it, split between the two halves of the
// dispatch where the estimated cost halves (llvmpipe gives each of its two threads one half):
// with grids of very different cost in the list (a disc of few large micropolygons over one
// of many small ones), the halves' costs differ by at most one entry's, the split is not the
// list's middle everywhere, and the image is the one-band image.
TEST_F(GpuTest, HiderSplitsEachBandsRasterWhereItsCostHalves) {
  HiderOptions o = baseOptions(240, 180);
  auto grids = discGrids(120.0, 90.0, 85.0, 12, 3, 4, 3.0f, {0.7f, 0.2f, 0.4f},
                         TSL_GRID_TWO_SIDED | TSL_GRID_CONSTANT_SHADING);
  auto fine = discGrids(105.0, 80.0, 60.0, 60, 9, 16, 2.0f, {0.2f, 0.6f, 0.3f},
                        TSL_GRID_TWO_SIDED | TSL_GRID_CONSTANT_SHADING);
  grids.insert(grids.end(), fine.begin(), fine.end());
  HiderStats one, many;
  Image a = hideGrids(ctx(), o, grids, 1, &one);
  EXPECT_TRUE(one.rasterSplits.empty());  // one band: no lists
  o.sampleMemoryBytes = 1 << 20;          // bands of a few rows
  Image b = hideGrids(ctx(), o, grids, 5, &many);
  ASSERT_GT(many.bands, 3);
  ASSERT_EQ(many.rasterSplits.size(), size_t(many.bands));
  int offMiddle = 0;
  for (size_t i = 0; i < many.rasterSplits.size(); ++i) {
    const HiderStats::DispatchSplit& r = many.rasterSplits[i];
    SCOPED_TRACE("band " + std::to_string(i));
    ASSERT_LE(r.split, r.items);
    if (r.items == 0) continue;
    EXPECT_GE(r.largest, 1u);
    EXPECT_LE(r.before > r.after ? r.before - r.after : r.after - r.before, r.largest);
    if (2 * r.split != r.items && 2 * r.split != r.items + 1 && 2 * r.split + 1 != r.items)
      ++offMiddle;
  }
  EXPECT_GT(offMiddle, 0) << "every split at the list's middle: the costs were not used";
  for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_NEAR(a.rgba[i], b.rgba[i], 1e-6) << i;
  for (size_t i = 0; i < a.z.size(); ++i) ASSERT_EQ(a.z[i], b.z[i]) << i;
}

// The filter's blocks are split between the dispatch's halves where their estimated cost halves
// (a block reaching an occupied tile costs kFilterTouchedBlockCost times an empty one): with a
// disc in the top quarter of the frame the split lies there, not at the middle, the two sides'
// costs differ by at most one row of blocks, and every pixel is still filtered once (the
// disc's coverage).
TEST_F(GpuTest, HiderSplitsTheFilterWhereItsCostHalves) {
  HiderOptions o = baseOptions(96, 96);
  const double R = 10.3;
  auto grids = discGrids(30.2, 14.7, R, 16, 16, 16, 4.0f, {1, 1, 1}, TSL_GRID_TWO_SIDED);
  HiderStats stats;
  Image im = hideGrids(ctx(), o, grids, 1, &stats);
  ASSERT_EQ(stats.filterSplits.size(), 1u);
  const HiderStats::DispatchSplit& f = stats.filterSplits[0];
  static_assert(96 % kFilterBlockX == 0 && 96 % kFilterBlockY == 0);
  const uint32_t blocksX = 96 / kFilterBlockX, cost = kFilterTouchedBlockCost;
  EXPECT_EQ(f.items, blocksX * (96 / kFilterBlockY));
  EXPECT_EQ(f.split % blocksX, 0u);  // at a row of blocks
  EXPECT_LT(f.split, f.items / 3) << "the disc lies in the top quarter";
  EXPECT_GT(f.split, 0u);
  // A row of blocks costs blocksX (all empty) to cost x blocksX (all reaching the disc's tiles).
  EXPECT_GT(f.largest, uint64_t(blocksX));
  EXPECT_LE(f.largest, uint64_t(cost) * blocksX);
  EXPECT_LE(f.before > f.after ? f.before - f.after : f.after - f.before, f.largest);
  // Every block costs 1 or `cost`, and the disc's blocks (its area over a block's pixels, at
  // least) cost `cost`.
  const uint64_t total = f.before + f.after;
  EXPECT_EQ((total - f.items) % (cost - 1), 0u);
  EXPECT_GE((total - f.items) / (cost - 1),
            uint64_t(kPi * R * R / (kFilterBlockX * kFilterBlockY)));
  EXPECT_NEAR(alphaSum(im), polygonArea(R, 16 * 15), 0.005 * kPi * R * R);
  EXPECT_FLOAT_EQ(alphaAt(im, 30, 15), 1.0f);
  EXPECT_FLOAT_EQ(alphaAt(im, 90, 90), 0.0f);
}

// The pool size hint (Hider::expectGrids) only changes how the pool is allocated: exact,
// too small (the pool still grows) or too large, the image is the same.
// A grid flagged TSL_GRID_HIDDEN_BACK (a closed opaque surface's) keeps only the triangles
// whose outward side faces the camera, even two-sided: outward is dPdu x dPdv's side, the other
// one with TSL_GRID_OUTWARD_FLIP. The quad of HiderSingleQuadCoversItsPixels has positive
// raster area: kept whole with the first, dropped whole with the second; the set-up's counts
// say so (8 micropolygons in both, 8 or none visible).
TEST_F(GpuTest, HiderDropsTheHiddenBackOfAClosedSurface) {
  HiderOptions o = baseOptions(32, 32);
  for (uint32_t flip : {0u, TSL_GRID_OUTWARD_FLIP}) {
    SCOPED_TRACE(flip);
    auto g = makeGrid(
        5, 3,
        [](float u, float v) {
          return Vec3{8 + 16 * u, -(4 + 8 * v), 3};
        },
        {0.25f, 0.5f, 0.75f}, {1, 1, 1},
        TSL_GRID_TWO_SIDED | TSL_GRID_OPAQUE | TSL_GRID_HIDDEN_BACK | flip);
    HiderStats stats;
    Image im = hideGrids(ctx(), o, {g}, 1, &stats);
    EXPECT_EQ(stats.micropolygons, 8u);
    EXPECT_EQ(stats.visibleMicropolygons, flip ? 0u : 8u);
    EXPECT_NEAR(alphaSum(im), flip ? 0.0 : 16.0 * 8.0, 1e-3);
  }
}

TEST_F(GpuTest, HiderPoolSizeHintDoesNotChangeTheImage) {
  HiderOptions o = baseOptions(80, 60);
  auto grids = discGrids(40.0, 30.0, 26.0, 24, 9, 12, 3.0f, {0.4f, 0.5f, 0.6f}, TSL_GRID_TWO_SIDED);
  HiderStats none;
  Image a = hideGrids(ctx(), o, grids, 3, &none);
  EXPECT_EQ(none.grids, 24u);
  EXPECT_GT(none.visibleMicropolygons, 1000u);
  for (int64_t hint : {int64_t(24), int64_t(5), int64_t(1000)}) {
    HiderStats s;
    Image b = hideGrids(ctx(), o, grids, 3, &s, hint);
    EXPECT_EQ(s.grids, none.grids) << hint;
    EXPECT_EQ(s.visibleMicropolygons, none.visibleMicropolygons) << hint;
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_EQ(a.rgba[i], b.rgba[i]) << hint << " " << i;
    for (size_t i = 0; i < a.z.size(); ++i) ASSERT_EQ(a.z[i], b.z[i]) << hint << " " << i;
  }
}

TEST_F(GpuTest, HiderReportsProgressPerBand) {
  HiderOptions o = baseOptions(64, 64);
  o.sampleMemoryBytes = 1 << 20;
  std::vector<float> seen;
  o.progress = [&](float f) { seen.push_back(f); };
  HiderStats stats;
  hideGrids(ctx(), o, discGrids(32, 32, 20, 8, 16, 16, 3.0f, {1, 1, 1}, TSL_GRID_TWO_SIDED), 1,
            &stats);
  ASSERT_EQ(seen.size(), size_t(stats.bands));
  EXPECT_GT(stats.bands, 1);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_FLOAT_EQ(seen.back(), 1.0f);
}

TEST_F(GpuTest, HiderEmptyFrameIsTransparent) {
  HiderOptions o = baseOptions(10, 7);
  HiderStats stats;
  Image im = hideGrids(ctx(), o, {}, 1, &stats);
  ASSERT_EQ(im.rgba.size(), 10u * 7 * 4);
  for (float v : im.rgba) ASSERT_EQ(v, 0.0f);
  for (float z : im.z) ASSERT_TRUE(std::isinf(z));
  EXPECT_EQ(stats.micropolygons, 0u);
}

TEST_F(GpuTest, HiderRejectsBadOptionsClearly) {
  HiderOptions o = baseOptions(10, 10);
  o.filter = "lanczos";
  EXPECT_THROW(Hider::create(ctx(), o), vk::Error);
  o = baseOptions(10, 10);
  o.xsamples = 0;
  EXPECT_THROW(Hider::create(ctx(), o), vk::Error);
  o = baseOptions(0, 10);
  EXPECT_THROW(Hider::create(ctx(), o), vk::Error);
}

}  // namespace
}  // namespace tessera::hider::testing
