// Graphics state: transform order, stacks and scoping, options, camera. Each expectation is
// worked out by hand from the RISpec, not from the code under test.
#include "runtime/state/GraphicsState.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/state/Camera.h"
#include "tessera/rib/Reader.h"

namespace tessera::state {
namespace {

struct Capture : WorldRenderer {
  std::vector<World> worlds;
  void renderWorld(const World& w) override { worlds.push_back(w); }
};

struct Parsed {
  Capture cap;
  std::vector<rib::Diagnostic> diags;
  GraphicsState gs{&cap, [this](const rib::Diagnostic& d) { diags.push_back(d); }};
  explicit Parsed(const std::string& text) {
    rib::Reader reader(gs);
    reader.setDiagnosticHandler([this](const rib::Diagnostic& d) { diags.push_back(d); });
    reader.readString(text, "test.rib");
  }
  const World& world(size_t i = 0) const { return cap.worlds.at(i); }
};

void expectNear(const Vec3& a, const Vec3& b, double eps = 1e-9) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Matrix, TransformTriplesAsPointsVectorsAndNormals) {
  // Translate (1, 2, 3) then scale (2, 1, 4): a point moves, a vector only scales, and a normal
  // scales by the inverse (it stays perpendicular to the scaled tangent plane).
  Matrix m = Matrix::scale(2, 1, 4) * Matrix::translate(1, 2, 3);
  float p[6] = {1, 1, 1, 0, 0, 0}, v[3] = {1, 1, 1}, n[6] = {1, 1, 1, 0, 0, 2};
  m.transformTriples(Matrix::Geometric::Point, p, 2);
  m.transformTriples(Matrix::Geometric::Vector, v, 1);
  m.transformTriples(Matrix::Geometric::Normal, n, 2);
  for (int i = 0; i < 2; ++i) {
    Vec3 want = m.transformPoint(Vec3(i ? 0 : 1, i ? 0 : 1, i ? 0 : 1));
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(p[3 * i + c], float(want[c]));
  }
  Vec3 wv = m.transformVector(Vec3(1, 1, 1)), wn0 = m.transformNormal(Vec3(1, 1, 1)),
       wn1 = m.transformNormal(Vec3(0, 0, 2));
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(v[c], float(wv[c]));
    EXPECT_FLOAT_EQ(n[c], float(wn0[c]));
    EXPECT_FLOAT_EQ(n[3 + c], float(wn1[c]));
  }
  // The normal of the plane x + y + z = 0 stays perpendicular to its transformed tangents.
  Vec3 t1 = m.transformVector(Vec3(1, -1, 0)), t2 = m.transformVector(Vec3(0, 1, -1));
  EXPECT_NEAR(n[0] * t1.x + n[1] * t1.y + n[2] * t1.z, 0.0, 1e-6);
  EXPECT_NEAR(n[0] * t2.x + n[1] * t2.y + n[2] * t2.z, 0.0, 1e-6);
}

TEST(GraphicsState, LaterTransformsApplyFirstInObjectSpace) {
  // Translate then Scale: the object is scaled first, then translated (RISpec: each request
  // premultiplies the current transformation).
  Parsed r("WorldBegin Translate 1 0 0 Scale 2 2 2 Sphere 1 -1 1 360 WorldEnd");
  ASSERT_EQ(r.cap.worlds.size(), 1u);
  const Matrix& m = r.world().geometry.at(0).objectToCamera;
  expectNear(m.transformPoint({1, 0, 0}), {3, 0, 0});
  expectNear(m.transformPoint({0, 0, 0}), {1, 0, 0});
}

TEST(GraphicsState, RotateTakesXToY) {
  Parsed r("WorldBegin Rotate 90 0 0 1 Sphere 1 -1 1 360 WorldEnd");
  const Matrix& m = r.world().geometry.at(0).objectToCamera;
  expectNear(m.transformPoint({1, 0, 0}), {0, 1, 0});
  expectNear(m.transformPoint({0, 1, 0}), {-1, 0, 0});
}

TEST(GraphicsState, CameraTransformThenWorld) {
  // The camera is 5 units back: the world origin is at camera z = 5; a sphere translated by
  // x = 1 in the world is at camera (1, 0, 5).
  Parsed r("Translate 0 0 5 WorldBegin Translate 1 0 0 Sphere 1 -1 1 360 WorldEnd");
  const Matrix& m = r.world().geometry.at(0).objectToCamera;
  expectNear(m.transformPoint({0, 0, 0}), {1, 0, 5});
  expectNear(r.world().coordinateSystems.at("world").transformPoint({0, 0, 0}), {0, 0, 5});
}

TEST(GraphicsState, ConcatTransformPremultiplies) {
  // ConcatTransform with a translation by (0,2,0), then Scale 3: point (1,0,0) -> scale -> (3,0,0)
  // -> translate -> (3,2,0).
  Parsed r(
      "WorldBegin ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 2 0 1] Scale 3 3 3 "
      "Sphere 1 -1 1 360 WorldEnd");
  expectNear(r.world().geometry.at(0).objectToCamera.transformPoint({1, 0, 0}), {3, 2, 0});
}

TEST(GraphicsState, IdentityInWorldIsWorldSpace) {
  Parsed r("Translate 0 0 5 WorldBegin Translate 7 7 7 Identity Sphere 1 -1 1 360 WorldEnd");
  expectNear(r.world().geometry.at(0).objectToCamera.transformPoint({0, 0, 0}), {0, 0, 5});
}

TEST(GraphicsState, AttributeBlocksScopeAttributesAndTransforms) {
  Parsed r(
      "WorldBegin Color [1 0 0] AttributeBegin Color [0 1 0] Translate 1 0 0 "
      "Sphere 1 -1 1 360 AttributeEnd Sphere 1 -1 1 360 WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.geometry.size(), 2u);
  EXPECT_EQ(w.geometry[0].attributes->color, (std::array<float, 3>{0, 1, 0}));
  EXPECT_EQ(w.geometry[1].attributes->color, (std::array<float, 3>{1, 0, 0}));
  expectNear(w.geometry[0].objectToCamera.transformPoint({0, 0, 0}), {1, 0, 0});
  expectNear(w.geometry[1].objectToCamera.transformPoint({0, 0, 0}), {0, 0, 0});
}

TEST(GraphicsState, TransformBlocksScopeOnlyTheTransform) {
  Parsed r(
      "WorldBegin TransformBegin Translate 0 1 0 Color [0 0 1] TransformEnd "
      "Sphere 1 -1 1 360 WorldEnd");
  const GeometryItem& g = r.world().geometry.at(0);
  expectNear(g.objectToCamera.transformPoint({0, 0, 0}), {0, 0, 0});
  EXPECT_EQ(g.attributes->color, (std::array<float, 3>{0, 0, 1}));
}

TEST(GraphicsState, UnbalancedEndIsAnError) {
  Parsed r("WorldBegin AttributeEnd WorldEnd");
  EXPECT_EQ(r.gs.errorCount(), 1u);
  ASSERT_FALSE(r.diags.empty());
  EXPECT_EQ(r.diags[0].loc.file, "test.rib");
}

TEST(GraphicsState, LightsAndIlluminate) {
  Parsed r(
      "WorldBegin LightSource \"pointlight\" 1 LightSource \"distantlight\" \"key\" "
      "AttributeBegin Illuminate 1 0 Sphere 1 -1 1 360 AttributeEnd "
      "Sphere 1 -1 1 360 WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.lights.size(), 2u);
  EXPECT_EQ(w.lights[1].handle, "key");
  auto on = [](const GeometryItem& g, size_t i) {
    return i < g.attributes->lightsOn.size() && g.attributes->lightsOn[i];
  };
  EXPECT_FALSE(on(w.geometry[0], 0));
  EXPECT_TRUE(on(w.geometry[0], 1));
  EXPECT_TRUE(on(w.geometry[1], 0));
  EXPECT_TRUE(on(w.geometry[1], 1));
}

TEST(GraphicsState, ShaderSpaceIsTheTransformAtTheCall) {
  Parsed r(
      "Translate 0 0 5 WorldBegin AttributeBegin Translate 0 2 0 "
      "LightSource \"pointlight\" 1 AttributeEnd Surface \"plastic\" \"Kd\" [0.25] "
      "Sphere 1 -1 1 360 WorldEnd");
  const World& w = r.world();
  expectNear(w.lights.at(0).shader->shaderToCamera.transformPoint({0, 0, 0}), {0, 2, 5});
  const auto& s = w.geometry.at(0).attributes->surface;
  ASSERT_TRUE(s);
  EXPECT_EQ(s->name, "plastic");
  ASSERT_EQ(s->params.size(), 1u);
  EXPECT_EQ(s->params[0].name, "Kd");
  expectNear(s->shaderToCamera.transformPoint({0, 0, 0}), {0, 0, 5});
}

TEST(GraphicsState, DefaultScreenWindowFollowsAspect) {
  Parsed wide("Format 640 480 1 WorldBegin WorldEnd");
  auto s = wide.world().options.effectiveScreenWindow();
  EXPECT_FLOAT_EQ(s[0], -4.f / 3);
  EXPECT_FLOAT_EQ(s[1], 4.f / 3);
  EXPECT_FLOAT_EQ(s[2], -1);
  EXPECT_FLOAT_EQ(s[3], 1);
  Parsed tall("Format 480 640 1 WorldBegin WorldEnd");
  s = tall.world().options.effectiveScreenWindow();
  EXPECT_FLOAT_EQ(s[0], -1);
  EXPECT_FLOAT_EQ(s[3], 4.f / 3);
  // Pixel aspect 2 doubles the frame aspect ratio.
  Parsed px("Format 400 400 2 WorldBegin WorldEnd");
  EXPECT_FLOAT_EQ(px.world().options.effectiveScreenWindow()[1], 2);
}

TEST(GraphicsState, OptionsAreScopedByFrames) {
  Parsed r(
      "Format 100 100 1 FrameBegin 1 Format 200 50 1 PixelSamples 4 4 WorldBegin WorldEnd "
      "FrameEnd WorldBegin WorldEnd");
  ASSERT_EQ(r.cap.worlds.size(), 2u);
  EXPECT_EQ(r.world(0).options.xres, 200);
  EXPECT_EQ(r.world(0).options.xsamples, 4);
  EXPECT_EQ(r.world(1).options.xres, 100);
  EXPECT_EQ(r.world(1).options.xsamples, 2);
}

TEST(GraphicsState, OrientationIsAbsoluteHandedness) {
  Parsed r(
      "WorldBegin Sphere 1 -1 1 360 "
      "AttributeBegin ReverseOrientation Sphere 1 -1 1 360 AttributeEnd "
      "AttributeBegin Scale 1 1 -1 Orientation \"outside\" Sphere 1 -1 1 360 AttributeEnd "
      "AttributeBegin Scale 1 1 -1 Orientation \"inside\" Sphere 1 -1 1 360 AttributeEnd "
      "WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.geometry.size(), 4u);
  EXPECT_FALSE(w.geometry[0].attributes->orientationRH);
  EXPECT_TRUE(w.geometry[1].attributes->orientationRH);
  EXPECT_TRUE(w.geometry[2].attributes->orientationRH);  // mirrored space is right-handed
  EXPECT_FALSE(w.geometry[3].attributes->orientationRH);
}

TEST(GraphicsState, PixelFiltersTheHiderHasAreKept) {
  Parsed r(
      "FrameBegin 1 PixelFilter \"mitchell\" 4 3 WorldBegin WorldEnd FrameEnd "
      "FrameBegin 2 PixelFilter \"disk\" 3 3 WorldBegin WorldEnd FrameEnd "
      "FrameBegin 3 PixelFilter \"bessel\" 6 6 WorldBegin WorldEnd FrameEnd");
  ASSERT_EQ(r.cap.worlds.size(), 3u);
  EXPECT_EQ(r.world(0).options.filter, "mitchell");
  EXPECT_EQ(r.world(0).options.filterWidth[0], 4);
  EXPECT_EQ(r.world(0).options.filterWidth[1], 3);
  EXPECT_EQ(r.world(1).options.filter, "disk");
  EXPECT_EQ(r.world(2).options.filter, "gaussian");  // unknown: warned, the default filter
  ASSERT_EQ(r.diags.size(), 1u);
  EXPECT_NE(r.diags[0].message.find("unknown pixel filter \"bessel\""), std::string::npos);
}

TEST(GraphicsState, DisplayAndSearchPath) {
  Parsed r(
      "Display \"a.tif\" \"file\" \"rgba\" Display \"+b.exr\" \"openexr\" \"z\" "
      "Option \"searchpath\" \"shader\" [\"/x:&\"] WorldBegin WorldEnd");
  const Options& o = r.world().options;
  ASSERT_EQ(o.displays.size(), 2u);
  EXPECT_EQ(o.displays[1].name, "b.exr");
  EXPECT_EQ(o.displays[1].mode, "z");
  EXPECT_EQ(o.shaderPath, "/x:@");
}

TEST(GraphicsState, PerspectiveRequestDividesByZ) {
  // Perspective 90: x' = x / (z tan 45) = x / z.
  Parsed r("WorldBegin Perspective 90 Sphere 1 -1 1 360 WorldEnd");
  expectNear(r.world().geometry.at(0).objectToCamera.transformPoint({2, 4, 2}), {1, 2, 0.5});
}

TEST(Camera, PerspectiveRaster) {
  Options o;
  o.xres = 640;
  o.yres = 480;
  o.projection = "perspective";
  o.fov = 90;
  Camera c = Camera::fromOptions(o);
  // Screen window [-4/3, 4/3] x [-1, 1]; tan 45 = 1, so camera (x, y, 1) is screen (x, y).
  Vec3 a = c.toRaster({0, 0, 1});
  EXPECT_NEAR(a.x, 320, 1e-9);
  EXPECT_NEAR(a.y, 240, 1e-9);
  Vec3 b = c.toRaster({2, 2, 2});  // screen (1, 1): right of centre, top edge
  EXPECT_NEAR(b.x, (1 + 4.0 / 3) / (8.0 / 3) * 640, 1e-4);
  EXPECT_NEAR(b.y, 0, 1e-9);
  // The hider's column form agrees.
  auto m = c.rasterMatrixColumnForm();
  double p[4] = {2, 2, 2, 1}, q[4];
  for (int i = 0; i < 4; ++i)
    q[i] = m[i * 4] * p[0] + m[i * 4 + 1] * p[1] + m[i * 4 + 2] * p[2] + m[i * 4 + 3];
  EXPECT_NEAR(q[0] / q[3], b.x, 1e-4);
  EXPECT_NEAR(q[1] / q[3], b.y, 1e-4);
  // The row-vector matrix agrees too.
  Vec3 viaMatrix = c.cameraToRaster.transformPoint({2, 2, 2});
  EXPECT_NEAR(viaMatrix.x, b.x, 1e-6);
  EXPECT_NEAR(viaMatrix.y, b.y, 1e-9);
}

TEST(Camera, CropWindowPixels) {
  Options o;
  o.xres = 100;
  o.yres = 50;
  o.cropWindow = {0.25f, 0.5f, 0.1f, 1.0f};
  Camera c = Camera::fromOptions(o);
  EXPECT_EQ(c.cropX0, 25);
  EXPECT_EQ(c.cropX1, 50);
  EXPECT_EQ(c.cropY0, 5);
  EXPECT_EQ(c.cropY1, 50);
}

}  // namespace
}  // namespace tessera::state
