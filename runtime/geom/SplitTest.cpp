// Primitives, bounds and split/dice counts on the host (no GPU).
#include "runtime/geom/Split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace tessera::geom {
namespace {

state::GeometryItem item(const std::string& name, std::vector<float> nums) {
  state::GeometryItem g;
  g.request.name = name;
  for (float f : nums) {
    rib::Arg a;
    a.kind = rib::Arg::Kind::Float;
    a.f = f;
    g.request.args.push_back(a);
  }
  g.attributes = std::make_shared<state::Attributes>();
  return g;
}

state::Camera perspectiveCamera(int xres, int yres, float fov) {
  state::Options o;
  o.xres = xres;
  o.yres = yres;
  o.projection = "perspective";
  o.fov = fov;
  return state::Camera::fromOptions(o);
}

TEST(Quadric, SphereMatchesFormula) {
  std::array<float, 8> q{2, -2, 2, 360};
  Vec3 P, du, dv;
  evalQuadric(QuadricType::Sphere, q, 0.25, 0.5, &P, &du, &dv);  // theta 90, phi 0
  EXPECT_NEAR(P.x, 0, 1e-12);
  EXPECT_NEAR(P.y, 2, 1e-12);
  EXPECT_NEAR(P.z, 0, 1e-12);
  // dP/du x dP/dv points outward (RISpec natural normal).
  Vec3 n = cross(du, dv);
  EXPECT_GT(dot(n, P), 0);
}

TEST(Quadric, NaturalNormalsPointOutward) {
  struct Case {
    QuadricType t;
    std::array<float, 8> q;
  };
  Case cases[] = {{QuadricType::Sphere, {1, -1, 1, 360}},
                  {QuadricType::Cylinder, {1, -1, 1, 360}},
                  {QuadricType::Cone, {2, 1, 360}},
                  {QuadricType::Paraboloid, {1, 0.1f, 1, 360}},
                  {QuadricType::Torus, {2, 0.5f, 0, 360, 360}}};
  for (const Case& c : cases) {
    Vec3 P, du, dv;
    evalQuadric(c.t, c.q, 0.3, 0.4, &P, &du, &dv);
    Vec3 axisPoint(0, 0, P.z);
    if (c.t == QuadricType::Torus) axisPoint = normalize(Vec3(P.x, P.y, 0)) * 2.0;
    EXPECT_GT(dot(cross(du, dv), P - axisPoint), 0) << int(c.t);
  }
  // The disk faces +z.
  Vec3 P, du, dv;
  evalQuadric(QuadricType::Disk, {0, 1, 360}, 0.3, 0.4, &P, &du, &dv);
  EXPECT_GT(cross(du, dv).z, 0);
}

TEST(Split, SphereGridsRespectShadingRateAndLimit) {
  // A unit sphere 5 units away, fov 90, 512x512: its projected radius is
  // 256 * tan(asin(1/5)) / tan(45) ~ 52.3 pixels.
  state::Camera cam = perspectiveCamera(512, 512, 90);
  state::GeometryItem g = item("Sphere", {1, -1, 1, 360});
  g.objectToCamera = Matrix::translate(0, 0, 5);
  std::vector<Primitive> prims;
  std::string err;
  ASSERT_TRUE(buildPrimitives(g, &prims, &err)) << err;
  std::vector<GridDesc> grids;
  SplitStats stats;
  splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &stats);
  ASSERT_FALSE(grids.empty());
  uint64_t points = 0;
  for (const GridDesc& d : grids) {
    EXPECT_LE(d.nu * d.nv, 256u);
    EXPECT_GE(d.nu, 2u);
    EXPECT_GE(d.nv, 2u);
    points += d.nu * d.nv;
  }
  // Micropolygons ~ 1 per pixel of the visible hemisphere's projected area at rate 1, and the
  // hidden back half as much again: at least the disc area (8600 px), and not absurdly more.
  double disc = M_PI * 52.3 * 52.3;
  EXPECT_GT(double(points), disc);
  EXPECT_LT(double(points), 12 * disc);
  // Parameter ranges tile [0,1]^2 exactly.
  double area = 0;
  for (const GridDesc& d : grids) area += (d.u1 - d.u0) * (d.v1 - d.v0);
  EXPECT_NEAR(area, 1.0, 1e-6);
}

TEST(Split, CoarserShadingRateGivesFewerPoints) {
  state::Camera cam = perspectiveCamera(512, 512, 90);
  auto count = [&](float rate) {
    state::GeometryItem g = item("Sphere", {1, -1, 1, 360});
    g.objectToCamera = Matrix::translate(0, 0, 3);
    auto a = std::make_shared<state::Attributes>();
    a->shadingRate = rate;
    g.attributes = a;
    std::vector<Primitive> prims;
    std::string err;
    EXPECT_TRUE(buildPrimitives(g, &prims, &err));
    std::vector<GridDesc> grids;
    SplitStats stats;
    splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &stats);
    return stats.gridPoints;
  };
  uint64_t fine = count(1), coarse = count(4);
  // Rate 4 = micropolygons twice as long on each side: about a quarter of the points.
  EXPECT_LT(double(coarse), 0.45 * double(fine));
  EXPECT_GT(double(coarse), 0.15 * double(fine));
}

TEST(Split, OffscreenIsCulledAndBehindEyeDiscarded) {
  state::Camera cam = perspectiveCamera(256, 256, 60);
  state::GeometryItem g = item("Sphere", {1, -1, 1, 360});
  g.objectToCamera = Matrix::translate(100, 0, 5);  // far to the right
  std::vector<Primitive> prims;
  std::string err;
  ASSERT_TRUE(buildPrimitives(g, &prims, &err));
  std::vector<GridDesc> grids;
  SplitStats stats;
  splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &stats);
  EXPECT_TRUE(grids.empty());
  EXPECT_GE(stats.culled, 1u);

  g.objectToCamera = Matrix::translate(0, 0, -5);  // behind the camera
  prims.clear();
  ASSERT_TRUE(buildPrimitives(g, &prims, &err));
  splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &stats);
  EXPECT_TRUE(grids.empty());

  // Around the eye: a sphere containing the camera is eye-split; the pieces in front of the
  // eye are diced, nothing crossing the eye plane survives.
  g.objectToCamera = Matrix::identity();
  prims.clear();
  ASSERT_TRUE(buildPrimitives(g, &prims, &err));
  SplitStats s2;
  splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &s2);
  EXPECT_FALSE(grids.empty());
  EXPECT_GT(s2.eyeSplitDiscarded, 0u);
  for (const GridDesc& d : grids) {
    Bound b = boundPatch(prims[0], d.face, d.u0, d.u1, d.v0, d.v1);
    EXPECT_GE(b.lo.z, cam.nearClip);
  }
}

// Natural normal of the dice kernel (camera space) at (u, v) of a quadric primitive.
Vec3 cameraNg(const Primitive& prim, double u, double v, Vec3* Pc) {
  Vec3 P, du, dv;
  evalQuadric(prim.quadric, prim.quadricParams, u, v, &P, &du, &dv);
  *Pc = prim.objectToCamera.transformPoint(P);
  return cross(prim.objectToCamera.transformVector(du), prim.objectToCamera.transformVector(dv));
}

struct SphereSplit {
  std::vector<GridDesc> grids;
  SplitStats stats;
  Primitive prim;
};

// The bench sphere (bench/sphere_1920x1080.rib): radius 1, 5 units away, fov 30.
SphereSplit splitBenchSphere(int sides, bool reverse, bool opaque = false, double distance = 5,
                             float zmax = 1, bool displaced = false) {
  state::Camera cam = perspectiveCamera(1920, 1080, 30);
  state::GeometryItem g = item("Sphere", {1, -1, zmax, 360});
  auto attrs = std::make_shared<state::Attributes>();
  attrs->sides = sides;
  attrs->orientationRH = reverse;
  if (displaced) attrs->displacement = std::make_shared<state::ShaderInstance>();
  g.attributes = attrs;
  g.objectToCamera = Matrix::translate(0, 0, distance);
  std::vector<Primitive> prims;
  std::string err;
  EXPECT_TRUE(buildPrimitives(g, &prims, &err)) << err;
  SphereSplit r;
  r.prim = prims.at(0);
  r.prim.opaque = opaque;  // what the frame loop sets when the shaders leave Oi = Os = 1
  splitPrimitive(r.prim, 0, cam, SplitOptions{}, &r.grids, &r.stats);
  return r;
}

uint64_t micropolygons(const std::vector<GridDesc>& grids) {
  uint64_t n = 0;
  for (const GridDesc& d : grids) n += uint64_t(d.nu - 1) * (d.nv - 1);
  return n;
}

TEST(Split, OneSidedBackFacingGridsAreCulledOnlyWhenWhollyAway) {
  for (bool reverse : {false, true}) {
    SphereSplit two = splitBenchSphere(2, reverse), one = splitBenchSphere(1, reverse);
    EXPECT_EQ(two.stats.backFacing, 0u);
    EXPECT_GT(one.stats.backFacing, 0u);
    // The one-sided grids are a subset of the two-sided ones (same rates, same tiles) ...
    auto same = [](const GridDesc& a, const GridDesc& b) {
      return a.u0 == b.u0 && a.u1 == b.u1 && a.v0 == b.v0 && a.v1 == b.v1 && a.nu == b.nu &&
             a.nv == b.nv;
    };
    size_t dropped = 0;
    for (const GridDesc& d : two.grids) {
      bool kept = false;
      for (const GridDesc& e : one.grids) kept = kept || same(d, e);
      if (kept) continue;
      ++dropped;
      // ... and every dropped grid faces away at each of its vertices (and in between): the
      // hider would have culled all its micropolygons (front = Ng towards the eye, reversed by
      // ReverseOrientation).
      for (int j = 0; j <= 16; ++j)
        for (int i = 0; i <= 16; ++i) {
          Vec3 P;
          Vec3 n = cameraNg(two.prim, d.u0 + (d.u1 - d.u0) * i / 16.0,
                            d.v0 + (d.v1 - d.v0) * j / 16.0, &P);
          double facing = dot(n, P) * (reverse ? -1 : 1);
          EXPECT_GT(facing, 0) << "grid u " << d.u0 << ".." << d.u1 << " v " << d.v0 << ".."
                               << d.v1;
        }
    }
    EXPECT_EQ(dropped + one.grids.size(), two.grids.size());
    EXPECT_EQ(dropped, one.stats.backFacing);
    // Most of the hidden half goes (all but the tiles at the poles and along the silhouette).
    EXPECT_LT(double(micropolygons(one.grids)), 0.65 * double(micropolygons(two.grids)));
  }
}

TEST(Split, OpaqueClosedSphereLosesItsHiddenHalfWhateverItsOrientation) {
  for (bool reverse : {false, true}) {
    SphereSplit all = splitBenchSphere(2, reverse), opaque = splitBenchSphere(2, reverse, true);
    EXPECT_EQ(all.stats.backFacing, 0u);
    EXPECT_GT(opaque.stats.backFacing, 0u);
    // The kept grids of the opaque one say which way is out (dPdu x dPdv, no mirror here), for
    // the hider to drop their back-facing micropolygons; the others' backs are visible.
    for (const GridDesc& d : opaque.grids) EXPECT_EQ(d.outward, 1);
    for (const GridDesc& d : all.grids) EXPECT_EQ(d.outward, 0);
    auto same = [](const GridDesc& a, const GridDesc& b) {
      return a.u0 == b.u0 && a.u1 == b.u1 && a.v0 == b.v0 && a.v1 == b.v1 && a.nu == b.nu &&
             a.nv == b.nv;
    };
    size_t dropped = 0;
    for (const GridDesc& d : all.grids) {
      bool kept = false;
      for (const GridDesc& e : opaque.grids) kept = kept || same(d, e);
      if (kept) continue;
      ++dropped;
      // Every dropped grid lies where the outward normal (the object-space dPdu x dPdv, whatever
      // the Orientation) faces away from the eye: behind the sphere's own front.
      for (int j = 0; j <= 16; ++j)
        for (int i = 0; i <= 16; ++i) {
          Vec3 P;
          Vec3 n = cameraNg(all.prim, d.u0 + (d.u1 - d.u0) * i / 16.0,
                            d.v0 + (d.v1 - d.v0) * j / 16.0, &P);
          EXPECT_GT(dot(n, P), 0) << "grid u " << d.u0 << ".." << d.u1 << " v " << d.v0 << ".."
                                  << d.v1;
        }
    }
    EXPECT_EQ(dropped + opaque.grids.size(), all.grids.size());
    EXPECT_LT(double(micropolygons(opaque.grids)), 0.65 * double(micropolygons(all.grids)));
  }
  // One-sided, the inside shows where the normals are turned inward: only the one-sided proof
  // applies (with both, the two halves were culled), and no grid is flagged.
  for (bool reverse : {false, true}) {
    SphereSplit one = splitBenchSphere(1, reverse), oneOpaque = splitBenchSphere(1, reverse, true);
    EXPECT_EQ(oneOpaque.grids.size(), one.grids.size()) << reverse;
    EXPECT_EQ(oneOpaque.stats.backFacing, one.stats.backFacing) << reverse;
    for (const GridDesc& d : oneOpaque.grids) EXPECT_EQ(d.outward, 0);
  }
  // Nothing is proven hidden when the eye is inside, the sphere is open, or it is displaced.
  EXPECT_EQ(splitBenchSphere(2, false, true, 0.5).stats.backFacing, 0u);
  EXPECT_EQ(splitBenchSphere(2, false, true, 5, 0.9f).stats.backFacing, 0u);
  EXPECT_EQ(splitBenchSphere(2, false, true, 5, 1, true).stats.backFacing, 0u);
}

TEST(Split, SmallClosedSphereTilesAreSmallEnoughToCullItsBack) {
  // A sphere of the 400-sphere bench (radius 0.45, 30 units away, fov 40 on 1280 x 720, pole
  // towards the eye): its fewest tiles ran pole to equator, which the normal-cone test cannot
  // prove hidden, so its whole back was diced (1 tile in 14 culled). Tiles of at most 90
  // degrees of sweep and 45 of latitude lose the far polar band.
  state::Camera cam = perspectiveCamera(1280, 720, 40);
  for (bool opaque : {false, true}) {
    state::GeometryItem g = item("Sphere", {0.45f, -0.45f, 0.45f, 360});
    g.attributes = std::make_shared<state::Attributes>();
    g.objectToCamera = Matrix::translate(2.55, -9.02, 30);
    std::vector<Primitive> prims;
    std::string err;
    ASSERT_TRUE(buildPrimitives(g, &prims, &err)) << err;
    prims[0].opaque = opaque;
    std::vector<GridDesc> grids;
    SplitStats st;
    splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &st);
    if (!opaque) {
      EXPECT_EQ(st.backFacing, 0u);
      continue;
    }
    EXPECT_GE(st.backFacing, 4u);
    EXPECT_GE(double(st.backFacing), 0.2 * double(grids.size() + st.backFacing));
    for (const GridDesc& d : grids) EXPECT_LE(d.nu * d.nv, SplitOptions{}.maxGridPoints);
  }
}

TEST(Split, OneSidedSphereMicropolygonsTrackProjectedArea) {
  // Projected disc of the bench sphere: raster radius (yres / 2) / tan(15 deg) * 1 / sqrt(24).
  double radius = 540.0 / std::tan(15.0 * M_PI / 180.0) / std::sqrt(24.0);
  double area = M_PI * radius * radius;
  SphereSplit one = splitBenchSphere(1, false);
  double ratio = double(micropolygons(one.grids)) / area;
  // Columns and rows of their own rates (crack-free tiles) still over-dice parts of the rim
  // and the poles (a row's rate is its densest column's; 1.6 measured, the even rate per face
  // gave 1.72); the culled back half no longer doubles that.
  EXPECT_GT(ratio, 1.3);
  EXPECT_LT(ratio, 1.8);
}

TEST(Primitive, PolygonsBecomeQuadsAndTriangles) {
  state::GeometryItem g;
  g.request.name = "Polygon";
  rib::Param P;
  P.name = "P";
  P.decl.type = rib::ParamType::Point;
  P.decl.storage = rib::StorageClass::Vertex;
  // A convex pentagon: one quad (0,1,2,3) and one triangle (0,3,4).
  P.floats = {0, 0, 1, 1, 0, 1, 1.5f, 1, 1, 0.5f, 2, 1, -0.5f, 1, 1};
  g.request.params.push_back(P);
  g.attributes = std::make_shared<state::Attributes>();
  std::vector<Primitive> prims;
  std::string err;
  ASSERT_TRUE(buildPrimitives(g, &prims, &err)) << err;
  ASSERT_EQ(prims.size(), 1u);
  EXPECT_EQ(prims[0].numFaces, 2u);
  // Face 0 corners (0,0)=v0 (1,0)=v1 (0,1)=v3 (1,1)=v2.
  Vec3 c = prims[0].evalP(0, 1, 1);
  EXPECT_NEAR(c.x, 1.5, 1e-6);
  // Face 1 is the triangle 0 3 4: at v = 1 both corners are vertex 4.
  Vec3 t0 = prims[0].evalP(1, 0, 1), t1 = prims[0].evalP(1, 1, 1);
  EXPECT_NEAR(t0.x, -0.5, 1e-6);
  EXPECT_NEAR(t1.x, -0.5, 1e-6);

  // Wrong primvar count is an error that names the parameter.
  rib::Param Cs;
  Cs.name = "Cs";
  Cs.decl.type = rib::ParamType::Color;
  Cs.decl.storage = rib::StorageClass::Varying;
  Cs.floats = {1, 0, 0};
  g.request.params.push_back(Cs);
  prims.clear();
  EXPECT_FALSE(buildPrimitives(g, &prims, &err));
  EXPECT_NE(err.find("\"Cs\""), std::string::npos) << err;
  EXPECT_NE(err.find("15"), std::string::npos) << err;
}

TEST(Primitive, BicubicBezierInterpolatesCorners) {
  state::GeometryItem g;
  g.request.name = "Patch";
  rib::Arg a;
  a.kind = rib::Arg::Kind::String;
  a.s = "bicubic";
  g.request.args.push_back(a);
  rib::Param P;
  P.name = "P";
  P.decl.type = rib::ParamType::Point;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) P.floats.insert(P.floats.end(), {float(i), float(j), float(i * j)});
  g.request.params.push_back(P);
  g.attributes = std::make_shared<state::Attributes>();
  std::vector<Primitive> prims;
  std::string err;
  ASSERT_TRUE(buildPrimitives(g, &prims, &err)) << err;
  Vec3 c = prims[0].evalP(0, 1, 1);
  EXPECT_NEAR(c.x, 3, 1e-9);
  EXPECT_NEAR(c.y, 3, 1e-9);
  EXPECT_NEAR(c.z, 9, 1e-9);
  // Bezier with evenly spaced control points is linear in x: x(u) = 3u.
  EXPECT_NEAR(prims[0].evalP(0, 0.3, 0.6).x, 0.9, 1e-9);
}

}  // namespace
}  // namespace tessera::geom

namespace tessera::geom {
namespace {

TEST(Split, CurvedFacesAreDicedCrackFree) {
  // A sphere seen pole-on: crack-free dicing cuts the face into columns (u intervals) and rows
  // (v intervals); every grid of a column has its u range and vertex count along u, every grid
  // of a row its v range and count along v, so grids that meet share their edge vertices.
  state::Camera cam = perspectiveCamera(256, 256, 30);
  state::GeometryItem g = item("Sphere", {1, -1, 1, 360});
  g.objectToCamera = Matrix::translate(0, 0, 5);
  std::vector<Primitive> prims;
  std::string err;
  ASSERT_TRUE(buildPrimitives(g, &prims, &err));
  std::vector<GridDesc> grids;
  SplitStats stats;
  splitPrimitive(prims[0], 0, cam, SplitOptions{}, &grids, &stats);
  ASSERT_GT(grids.size(), 4u);
  std::map<float, uint32_t> nuOfColumn, nvOfRow;
  std::map<float, float> columnEnd, rowEnd;
  for (const GridDesc& d : grids) {
    auto [c, newColumn] = nuOfColumn.emplace(d.u0, d.nu);
    EXPECT_EQ(c->second, d.nu) << "column at u " << d.u0;
    auto [ce, newColumnEnd] = columnEnd.emplace(d.u0, d.u1);
    EXPECT_EQ(ce->second, d.u1) << "column at u " << d.u0;
    auto [r, newRow] = nvOfRow.emplace(d.v0, d.nv);
    EXPECT_EQ(r->second, d.nv) << "row at v " << d.v0;
    auto [re, newRowEnd] = rowEnd.emplace(d.v0, d.v1);
    EXPECT_EQ(re->second, d.v1) << "row at v " << d.v0;
  }
  // Columns and rows tile the parameter range: each ends where the next begins.
  for (auto it = columnEnd.begin(); std::next(it) != columnEnd.end(); ++it)
    EXPECT_EQ(it->second, std::next(it)->first);
  for (auto it = rowEnd.begin(); std::next(it) != rowEnd.end(); ++it)
    EXPECT_EQ(it->second, std::next(it)->first);
  // The price over adaptive splitting is bounded.
  SplitOptions off;
  off.crackFree = false;
  std::vector<GridDesc> adaptive;
  splitPrimitive(prims[0], 0, cam, off, &adaptive, &stats);
  uint64_t pa = 0, pu = 0;
  for (const GridDesc& d : adaptive) pa += d.nu * d.nv;
  for (const GridDesc& d : grids) pu += d.nu * d.nv;
  EXPECT_LE(double(pu), 2.5 * double(pa));
}

}  // namespace
}  // namespace tessera::geom

namespace tessera::geom {
namespace {

// ShadingRate 1 (an area): no micropolygon of the bench sphere covers more than a pixel (up to
// the split's measuring lattice), where the sphere faces the camera and along its rim alike;
// edges along one direction stay within a pixel, along the other within 1.5 (longer thin
// micropolygons where the first is foreshortened). The vertices are evaluated at the grids'
// parameters as the dicer spaces them and projected here. (One dice rate for the whole face made
// the middle's micropolygons 1.6 to 1.95 pixels a side, 2.5 to 3.8 pixels of area.)
TEST(Split, SphereMicropolygonsStayWithinTheShadingRate) {
  for (double distance : {5.0, 40.0}) {  // the 1080p bench sphere, and a small one
    SCOPED_TRACE(distance);
    SphereSplit s = splitBenchSphere(1, false, true, distance);
    state::Camera cam = perspectiveCamera(1920, 1080, 30);
    ASSERT_FALSE(s.grids.empty());
    auto raster = [&](const GridDesc& d, uint32_t i, uint32_t j) {
      double u = d.u0 + (d.u1 - d.u0) * double(i) / (d.nu - 1);
      double v = d.v0 + (d.v1 - d.v0) * double(j) / (d.nv - 1);
      return cam.toRaster(s.prim.evalP(0, u, v));
    };
    auto tri = [](Vec3 a, Vec3 b, Vec3 c) {
      return 0.5 * std::fabs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    };
    double largest = 0, longestU = 0, longestV = 0, total = 0;
    uint64_t mps = 0;
    for (const GridDesc& d : s.grids)
      for (uint32_t j = 0; j + 1 < d.nv; ++j)
        for (uint32_t i = 0; i + 1 < d.nu; ++i) {
          Vec3 p00 = raster(d, i, j), p10 = raster(d, i + 1, j), p01 = raster(d, i, j + 1),
               p11 = raster(d, i + 1, j + 1);
          double area = tri(p00, p10, p11) + tri(p00, p11, p01);
          largest = std::max(largest, area);
          total += area;
          longestU = std::max(longestU, std::hypot(p10.x - p00.x, p10.y - p00.y));
          longestV = std::max(longestV, std::hypot(p01.x - p00.x, p01.y - p00.y));
          ++mps;
        }
    EXPECT_GT(mps, distance < 10 ? 500000u : 5000u);
    EXPECT_LE(largest, 1.03);
    // One direction by edge length, the other by area (which one: the split's cheaper plan).
    EXPECT_LE(std::min(longestU, longestV), 1.03);
    EXPECT_LE(std::max(longestU, longestV), 1.55);
    // And not needlessly fine: 0.65 and 0.55 pixels on average measured.
    EXPECT_GT(total / double(mps), 0.5);
  }
}

}  // namespace
}  // namespace tessera::geom
