// The dice kernels on the GPU against the analytic surfaces (formulas written out here, not
// taken from the code under test), with the Vulkan validation layer on.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/geom/Dicer.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/shading_abi.h"

namespace tessera::geom {
namespace {

using vk::testing::GpuTest;

struct Diced {
  std::vector<float> points;
  uint32_t nu, nv;
  float at(uint32_t row, uint32_t k) const { return points[row * TSL_MAX_GRID_POINTS + k]; }
  Vec3 at3(uint32_t row, uint32_t k) const { return {at(row, k), at(row + 1, k), at(row + 2, k)}; }
};

// Dices one grid of `prim` over the full parameter range, writing the optional globals
// `globals`, with the quadrics' kernel built for the types `quadrics`; the point block starts
// filled with `fill`.
Diced dice(vk::Context& ctx, const Primitive& prim, uint32_t nu, uint32_t nv,
           uint32_t numRows = TSL_ROW_BUILTIN_COUNT, GridDesc g = {},
           uint32_t globals = TSL_GLOBALS_ALL, float fill = 0.0f,
           uint32_t quadrics = kAllQuadrics) {
  std::vector<uint32_t> words;
  uint32_t base = packPrimitive(prim, builtinRows(prim), &words);
  g.nu = nu;
  g.nv = nv;
  auto dg = packDiceGrid(g, 0, base, prim.flipNormals);
  std::vector<uint32_t> grids(dg.begin(), dg.end());
  auto gb = vk::testing::upload(grids);
  auto pb = vk::testing::upload(words);
  vk::Buffer points = vk::testing::upload(std::vector<float>(numRows * TSL_MAX_GRID_POINTS, fill));
  DiceKernels kernels(ctx, globals, quadrics);
  auto cl = ctx.begin();
  kernels.record(*cl, prim.family, gb, 0, 1, points, pb);
  ctx.submit(*cl);
  return {vk::testing::download<float>(points), nu, nv};
}

Primitive quadric(QuadricType t, std::array<float, 8> q, const Matrix& m) {
  Primitive p;
  p.family = Family::Quadric;
  p.quadric = t;
  p.quadricParams = q;
  p.objectToCamera = m;
  p.faces = {0, 1, 2, 3, 0};
  auto a = std::make_shared<state::Attributes>();
  a->color = {0.25f, 0.5f, 0.75f};
  p.attributes = a;
  return p;
}

TEST_F(GpuTest, SphereDiceMatchesAnalyticSurface) {
  // Sphere radius 2, z in [-1, 2], thetamax 270, centred at camera (0, 0, 5).
  Primitive p = quadric(QuadricType::Sphere, {2, -1, 2, 270}, Matrix::translate(0, 0, 5));
  Diced d = dice(ctx(), p, 9, 7);
  double phi0 = std::asin(-0.5), phi1 = M_PI / 2;
  for (uint32_t j = 0; j < d.nv; ++j)
    for (uint32_t i = 0; i < d.nu; ++i) {
      uint32_t k = j * d.nu + i;
      double u = i / 8.0, v = j / 6.0, th = u * 1.5 * M_PI, ph = phi0 + v * (phi1 - phi0);
      Vec3 expect(2 * std::cos(th) * std::cos(ph), 2 * std::sin(th) * std::cos(ph),
                  5 + 2 * std::sin(ph));
      Vec3 P = d.at3(TSL_ROW_P, k);
      EXPECT_NEAR(P.x, expect.x, 1e-5) << k;
      EXPECT_NEAR(P.y, expect.y, 1e-5) << k;
      EXPECT_NEAR(P.z, expect.z, 1e-5) << k;
      // Outward normal = direction from the centre (also at the pole, v = 1).
      Vec3 n = normalize(d.at3(TSL_ROW_NG, k)), radial = normalize(expect - Vec3(0, 0, 5));
      EXPECT_GT(dot(n, radial), 0.9999) << "k=" << k;
      EXPECT_NEAR(d.at(TSL_ROW_U, k), u, 1e-6);
      EXPECT_NEAR(d.at(TSL_ROW_V, k), v, 1e-6);
      EXPECT_NEAR(d.at(TSL_ROW_S, k), u, 1e-6);
      EXPECT_NEAR(d.at(TSL_ROW_DU, k), 1 / 8.0, 1e-6);
      EXPECT_NEAR(d.at(TSL_ROW_DV, k), 1 / 6.0, 1e-6);
      EXPECT_FLOAT_EQ(d.at(TSL_ROW_CS + 1, k), 0.5f);
      EXPECT_FLOAT_EQ(d.at(TSL_ROW_OS, k), 1.0f);
      // dP/du = d/du of the formula: thetamax * (-y, x, 0) relative to the centre.
      Vec3 dPdu = d.at3(TSL_ROW_DPDU, k);
      EXPECT_NEAR(dPdu.x, -1.5 * M_PI * (expect.y), 1e-4);
      EXPECT_NEAR(dPdu.y, 1.5 * M_PI * (expect.x), 1e-4);
    }
}

TEST_F(GpuTest, QuadricFamiliesMatchAnalyticSurfaces) {
  Matrix m = Matrix::rotate(30, 1, 0, 0) * Matrix::translate(1, 2, 6);
  struct Case {
    QuadricType t;
    std::array<float, 8> q;
    Vec3 (*f)(double u, double v);
  };
  Case cases[] = {
      {QuadricType::Cylinder,
       {1.5f, -1, 2, 180},
       [](double u, double v) {
         double t = u * M_PI;
         return Vec3(1.5 * cos(t), 1.5 * sin(t), -1 + 3 * v);
       }},
      {QuadricType::Cone,
       {2, 1, 360},
       [](double u, double v) {
         double t = u * 2 * M_PI;
         return Vec3((1 - v) * cos(t), (1 - v) * sin(t), 2 * v);
       }},
      {QuadricType::Disk,
       {0.5f, 2, 360},
       [](double u, double v) {
         double t = u * 2 * M_PI;
         return Vec3(2 * (1 - v) * cos(t), 2 * (1 - v) * sin(t), 0.5);
       }},
      {QuadricType::Paraboloid,
       {1, 0, 2, 360},
       [](double u, double v) {
         double t = u * 2 * M_PI, z = 2 * v, r = sqrt(z / 2);
         return Vec3(r * cos(t), r * sin(t), z);
       }},
      {QuadricType::Hyperboloid,
       {1, 0, -1, 0, 1, 1, 360},
       [](double u, double v) {
         double t = u * 2 * M_PI, x = 1 - v, y = v, z = -1 + 2 * v;
         return Vec3(x * cos(t) - y * sin(t), x * sin(t) + y * cos(t), z);
       }},
      {QuadricType::Torus,
       {2, 0.5f, -90, 180, 360},
       [](double u, double v) {
         double t = u * 2 * M_PI, ph = (-90 + 270 * v) * M_PI / 180, r = 2 + 0.5 * cos(ph);
         return Vec3(r * cos(t), r * sin(t), 0.5 * sin(ph));
       }},
  };
  for (const Case& c : cases) {
    Primitive p = quadric(c.t, c.q, m);
    Diced d = dice(ctx(), p, 11, 9);
    // Kernels built for this type alone, and for it and the sphere, dice it bit for bit alike.
    const uint32_t own = 1u << uint32_t(c.t),
                   withSphere = own | 1u << uint32_t(QuadricType::Sphere);
    for (uint32_t types : {own, withSphere}) {
      Diced s = dice(ctx(), p, 11, 9, TSL_ROW_BUILTIN_COUNT, {}, TSL_GLOBALS_ALL, 0.0f, types);
      EXPECT_EQ(s.points, d.points) << int(c.t) << " built for types " << types;
    }
    for (uint32_t k = 0; k < 99; ++k) {
      double u = (k % 11) / 10.0, v = (k / 11) / 8.0;
      Vec3 e = m.transformPoint(c.f(u, v)), P = d.at3(TSL_ROW_P, k);
      ASSERT_NEAR(P.x, e.x, 2e-5) << int(c.t) << " k=" << k;
      ASSERT_NEAR(P.y, e.y, 2e-5) << int(c.t) << " k=" << k;
      ASSERT_NEAR(P.z, e.z, 2e-5) << int(c.t) << " k=" << k;
      // Ng is perpendicular to the surface: compare with a finite-difference normal.
      double h = 1e-4, ua = std::min(u, 1 - h), va = std::clamp(v, h, 1 - h);
      Vec3 fu = m.transformPoint(c.f(ua + h, va)) - m.transformPoint(c.f(ua, va));
      Vec3 fv = m.transformPoint(c.f(ua, va + h)) - m.transformPoint(c.f(ua, va - h));
      Vec3 nRef = normalize(cross(fu, fv));
      if (length(cross(fu, fv)) < 1e-12 || v == 0 || v == 1) continue;  // degenerate rows
      Vec3 n = normalize(d.at3(TSL_ROW_NG, k));
      EXPECT_GT(dot(n, nRef), 0.999) << int(c.t) << " k=" << k;
    }
  }
}

TEST_F(GpuTest, BilinearAndBicubicPatchesMatchFormulas) {
  // Bilinear patch corners (u,v) = (0,0) (1,0) (0,1) (1,1), with varying Cs.
  Primitive p;
  p.family = Family::Bilinear;
  p.P = {{0, 0, 4}, {2, 0, 5}, {0, 1, 4}, {2, 1.5, 6}};
  p.faces = {0, 1, 2, 3, 0};
  p.attributes = std::make_shared<state::Attributes>();
  PrimVar cs;
  cs.name = "Cs";
  cs.interp = Interp::Varying;
  cs.components = 3;
  cs.values = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  p.primvars.push_back(cs);
  Diced d = dice(ctx(), p, 5, 4);
  for (uint32_t k = 0; k < 20; ++k) {
    double u = (k % 5) / 4.0, v = (k / 5) / 3.0;
    double w[4] = {(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
    Vec3 e = p.P[0] * w[0] + p.P[1] * w[1] + p.P[2] * w[2] + p.P[3] * w[3];
    Vec3 P = d.at3(TSL_ROW_P, k);
    EXPECT_NEAR(P.x, e.x, 1e-5);
    EXPECT_NEAR(P.y, e.y, 1e-5);
    EXPECT_NEAR(P.z, e.z, 1e-5);
    EXPECT_NEAR(d.at(TSL_ROW_CS, k), w[0] + w[3], 1e-5);      // red: corners 0 and 3
    EXPECT_NEAR(d.at(TSL_ROW_CS + 2, k), w[2] + w[3], 1e-5);  // blue: corners 2 and 3
  }

  // Bicubic Bezier: control points on z = x * y over [0,3]^2 reproduce it exactly (bilinear
  // functions have exact Bezier control values), with the normal of z = xy: (-y, -x, 1).
  Primitive b;
  b.family = Family::Bicubic;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) b.P.push_back({double(i), double(j), double(i * j)});
  for (uint32_t i = 0; i < 16; ++i) b.faces.push_back(i);
  b.faces.insert(b.faces.end(), {0, 1, 2, 3, 0});
  state::basisByName("bezier", &b.ubasis);
  state::basisByName("bezier", &b.vbasis);
  b.attributes = std::make_shared<state::Attributes>();
  Diced e = dice(ctx(), b, 7, 7);
  for (uint32_t k = 0; k < 49; ++k) {
    double x = 3 * (k % 7) / 6.0, y = 3 * (k / 7) / 6.0;
    Vec3 P = e.at3(TSL_ROW_P, k);
    EXPECT_NEAR(P.x, x, 1e-5);
    EXPECT_NEAR(P.y, y, 1e-5);
    EXPECT_NEAR(P.z, x * y, 1e-4);
    Vec3 n = normalize(e.at3(TSL_ROW_NG, k));
    EXPECT_GT(dot(n, normalize(Vec3(-y, -x, 1))), 0.9999) << k;
  }
}

TEST_F(GpuTest, OrientationDoesNotChangeDicedNg) {
  // Ng is dPdu x dPdv as diced; the shading kernel applies TSL_GRID_FLIP_NORMALS itself.
  Primitive p = quadric(QuadricType::Sphere, {1, -1, 1, 360}, Matrix::translate(0, 0, 5));
  p.flipNormals = true;
  Diced d = dice(ctx(), p, 5, 5);
  Vec3 P = d.at3(TSL_ROW_P, 12), n = d.at3(TSL_ROW_NG, 12);
  EXPECT_GT(dot(n, P - Vec3(0, 0, 5)), 0);
}

TEST_F(GpuTest, SubrangeGridsShareEdges) {
  // Two grids splitting u at 0.5 produce the same vertices along the shared edge.
  Primitive p = quadric(QuadricType::Torus, {2, 0.5f, 0, 360, 360}, Matrix::translate(0, 0, 8));
  GridDesc left, right;
  left.u1 = 0.5f;
  right.u0 = 0.5f;
  Diced a = dice(ctx(), p, 6, 5, TSL_ROW_BUILTIN_COUNT, left);
  Diced b = dice(ctx(), p, 6, 5, TSL_ROW_BUILTIN_COUNT, right);
  for (uint32_t j = 0; j < 5; ++j) {
    Vec3 pa = a.at3(TSL_ROW_P, j * 6 + 5), pb = b.at3(TSL_ROW_P, j * 6);
    EXPECT_NEAR(length(pa - pb), 0, 1e-6);
  }
}

// A dicer told which optional globals the frame's kernels read writes only their rows; P and
// Ng are the same either way.
TEST_F(GpuTest, DicerWritesOnlyTheGlobalsAsked) {
  Primitive p = quadric(QuadricType::Sphere, {2, -1, 2, 270}, Matrix::translate(0, 0, 5));
  const float kUnwritten = -12345.0f;
  Diced all = dice(ctx(), p, 9, 7, TSL_ROW_BUILTIN_COUNT, {}, TSL_GLOBALS_ALL, kUnwritten);
  Diced some =
      dice(ctx(), p, 9, 7, TSL_ROW_BUILTIN_COUNT, {}, TSL_GLOBAL_DV | TSL_GLOBAL_S, kUnwritten);
  const struct {
    uint32_t row, components, bit;
  } optional[] = {{TSL_ROW_DPDU, 3, TSL_GLOBAL_DPDU}, {TSL_ROW_DPDV, 3, TSL_GLOBAL_DPDV},
                  {TSL_ROW_U, 1, TSL_GLOBAL_U},       {TSL_ROW_V, 1, TSL_GLOBAL_V},
                  {TSL_ROW_DU, 1, TSL_GLOBAL_DU},     {TSL_ROW_DV, 1, TSL_GLOBAL_DV},
                  {TSL_ROW_S, 1, TSL_GLOBAL_S},       {TSL_ROW_T, 1, TSL_GLOBAL_T}};
  for (uint32_t k = 0; k < 9 * 7; ++k) {
    for (uint32_t row : {TSL_ROW_P, TSL_ROW_NG})
      for (uint32_t c = 0; c < 3; ++c) ASSERT_EQ(some.at(row + c, k), all.at(row + c, k));
    for (const auto& o : optional)
      for (uint32_t c = 0; c < o.components; ++c) {
        ASSERT_NE(all.at(o.row + c, k), kUnwritten) << "row " << o.row;
        if (o.bit & (TSL_GLOBAL_DV | TSL_GLOBAL_S))
          ASSERT_EQ(some.at(o.row + c, k), all.at(o.row + c, k)) << "row " << o.row;
        else
          ASSERT_EQ(some.at(o.row + c, k), kUnwritten) << "row " << o.row;
      }
  }
}

}  // namespace
}  // namespace tessera::geom
