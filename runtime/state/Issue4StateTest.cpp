// The issue-4 graphics state: motion blocks, objects, level of detail, ErrorHandler, search
// paths, coordinate systems, archives. Expectations are worked out by hand from the RISpec.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/geom/Primitive.h"
#include "runtime/state/Camera.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/state/SearchPath.h"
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
  bool ok = false;
  explicit Parsed(const std::string& text, const std::string& name = "test.rib") {
    rib::Reader reader(gs);
    reader.setDiagnosticHandler([this](const rib::Diagnostic& d) { diags.push_back(d); });
    ok = reader.readString(text, name);
  }
  const World& world(size_t i = 0) const { return cap.worlds.at(i); }
  bool said(const std::string& part) const {
    for (const rib::Diagnostic& d : diags)
      if (d.message.find(part) != std::string::npos) return true;
    return false;
  }
  size_t errors() const {
    size_t n = 0;
    for (const rib::Diagnostic& d : diags) n += d.severity == rib::Severity::Error;
    return n;
  }
};

void expectNear(const Vec3& a, const Vec3& b, double eps = 1e-6) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

// ---- Motion ----

TEST(Motion, TransformSamplesAreStoredAndShutterOpenIsRendered) {
  Parsed r(
      "Shutter 0 1 WorldBegin MotionBegin [0 1] Translate 0 0 0 Translate 2 0 0 MotionEnd "
      "Sphere 1 -1 1 360 WorldEnd");
  const GeometryItem& g = r.world().geometry.at(0);
  ASSERT_EQ(g.times, (std::vector<float>{0, 1}));
  ASSERT_EQ(g.objectToCameraSamples.size(), 2u);
  expectNear(g.objectToCameraSamples[0].transformPoint({0, 0, 0}), {0, 0, 0});
  expectNear(g.objectToCameraSamples[1].transformPoint({0, 0, 0}), {2, 0, 0});
  expectNear(g.objectToCamera.transformPoint({0, 0, 0}), {0, 0, 0});
  EXPECT_TRUE(r.said("motion blur is not rendered yet"));
}

TEST(Motion, ThreeSamplesComposeWithLaterTransforms) {
  // Scale 2 after the moving translate acts first in object space: (1,0,0) -> (2,0,0) + t_k.
  Parsed r(
      "WorldBegin MotionBegin [0 0.5 1] Translate 0 0 0 Translate 0 1 0 Translate 0 2 0 "
      "MotionEnd Scale 2 2 2 Sphere 1 -1 1 360 WorldEnd");
  const GeometryItem& g = r.world().geometry.at(0);
  ASSERT_EQ(g.objectToCameraSamples.size(), 3u);
  for (int k = 0; k < 3; ++k)
    expectNear(g.objectToCameraSamples[k].transformPoint({1, 0, 0}), {2, double(k), 0});
}

TEST(Motion, ShutterOpenSampleIsTheOneRendered) {
  Parsed r(
      "Shutter 1 2 WorldBegin MotionBegin [0 1] Translate 5 0 0 Translate 7 0 0 MotionEnd "
      "Sphere 1 -1 1 360 WorldEnd");
  expectNear(r.world().geometry.at(0).objectToCamera.transformPoint({0, 0, 0}), {7, 0, 0});
}

TEST(Motion, AttributeEndRestoresAStaticTransform) {
  Parsed r(
      "WorldBegin AttributeBegin MotionBegin [0 1] Translate 0 0 0 Translate 1 0 0 MotionEnd "
      "AttributeEnd Sphere 1 -1 1 360 WorldEnd");
  EXPECT_TRUE(r.world().geometry.at(0).objectToCameraSamples.empty());
}

TEST(Motion, DeformationSamplesValidated) {
  Parsed r(
      "WorldBegin MotionBegin [0 1] Polygon \"P\" [0 0 0 1 0 0 1 1 0] "
      "Polygon \"P\" [0 0 1 1 0 1 1 1 1] MotionEnd WorldEnd");
  ASSERT_EQ(r.world().geometry.size(), 1u);
  const GeometryItem& g = r.world().geometry[0];
  ASSERT_EQ(g.deformation.size(), 2u);
  EXPECT_EQ(g.deformation[1].param("P")->floats[2], 1.f);
  EXPECT_EQ(g.request.param("P")->floats[2], 0.f);
}

TEST(Motion, MismatchedSamplesAreAnError) {
  Parsed a(
      "WorldBegin MotionBegin [0 1] Polygon \"P\" [0 0 0 1 0 0 1 1 0] "
      "Polygon \"P\" [0 0 1 1 0 1 1 1 1 0 1 1] MotionEnd WorldEnd");
  EXPECT_TRUE(a.world().geometry.empty());
  EXPECT_TRUE(a.said("\"P\" has 12 values, the first sample's 9"));
  Parsed b("WorldBegin MotionBegin [0 1] Sphere 1 -1 1 360 Cylinder 1 -1 1 360 MotionEnd WorldEnd");
  EXPECT_TRUE(b.said("mixes Sphere and Cylinder"));
  EXPECT_TRUE(b.world().geometry.empty());
  Parsed c("WorldBegin MotionBegin [0 0.5 1] Translate 1 0 0 Translate 2 0 0 MotionEnd WorldEnd");
  EXPECT_TRUE(c.said("gives 3 times but the block holds 2 requests"));
  Parsed d("WorldBegin MotionEnd WorldEnd");
  EXPECT_TRUE(d.said("MotionEnd without a matching MotionBegin"));
  Parsed e(
      "WorldBegin MotionBegin [0 1] PointsPolygons [3] [0 1 2] \"P\" [0 0 0 1 0 0 1 1 0] "
      "PointsPolygons [3] [0 2 1] \"P\" [0 0 0 1 0 0 1 1 0] MotionEnd WorldEnd");
  EXPECT_TRUE(e.said("(topology) differs"));
}

// ---- Objects ----

TEST(Objects, InstancedUnderTheCurrentTransformAndAttributes) {
  Parsed r(
      "WorldBegin ObjectBegin 1 Translate 1 0 0 Sphere 1 -1 1 360 ObjectEnd "
      "AttributeBegin Translate 0 5 0 Color [1 0 0] ObjectInstance 1 AttributeEnd "
      "AttributeBegin Translate 0 -5 0 Color [0 0 1] ObjectInstance 1 AttributeEnd WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.geometry.size(), 2u);
  expectNear(w.geometry[0].objectToCamera.transformPoint({0, 0, 0}), {1, 5, 0});
  expectNear(w.geometry[1].objectToCamera.transformPoint({0, 0, 0}), {1, -5, 0});
  EXPECT_EQ(w.geometry[0].attributes->color[0], 1.f);
  EXPECT_EQ(w.geometry[1].attributes->color[2], 1.f);
  EXPECT_EQ(w.geometry[0].objectHandle, "1");
}

TEST(Objects, DefinitionIsNotRenderedAndTransformIsRestored) {
  Parsed r(
      "WorldBegin Translate 0 0 3 ObjectBegin \"tree\" Translate 9 9 9 Sphere 1 -1 1 360 "
      "ObjectEnd Sphere 1 -1 1 360 WorldEnd");
  ASSERT_EQ(r.world().geometry.size(), 1u);
  expectNear(r.world().geometry[0].objectToCamera.transformPoint({0, 0, 0}), {0, 0, 3});
  // Defined inside the world: gone with its WorldEnd (RISpec object scoping).
  EXPECT_EQ(r.gs.objects().count("tree"), 0u);
}

TEST(Objects, BasisInsideTheObjectTravelsWithIt) {
  std::string patch = "Patch \"bicubic\" \"P\" [";
  for (int i = 0; i < 16; ++i) patch += std::to_string(i % 4) + " " + std::to_string(i / 4) + " 0 ";
  patch += "]";
  Parsed r("WorldBegin ObjectBegin 2 Basis \"b-spline\" 1 \"b-spline\" 1 " + patch +
           " ObjectEnd ObjectInstance 2 WorldEnd");
  ASSERT_EQ(r.world().geometry.size(), 1u);
  std::array<float, 16> bs;
  ASSERT_TRUE(basisByName("b-spline", &bs));
  EXPECT_EQ(r.world().geometry[0].attributes->ubasis, bs);
  EXPECT_EQ(r.world().geometry[0].attributes->ustep, 1);
}

TEST(Objects, InstancedIntoAMovingCoordinateSystem) {
  Parsed r(
      "WorldBegin ObjectBegin 1 Translate 1 0 0 Sphere 1 -1 1 360 ObjectEnd "
      "MotionBegin [0 1] Translate 0 0 0 Translate 0 3 0 MotionEnd ObjectInstance 1 WorldEnd");
  const GeometryItem& g = r.world().geometry.at(0);
  ASSERT_EQ(g.objectToCameraSamples.size(), 2u);
  expectNear(g.objectToCameraSamples[1].transformPoint({0, 0, 0}), {1, 3, 0});
}

TEST(Objects, Errors) {
  Parsed r("WorldBegin ObjectInstance 7 ObjectEnd ObjectBegin 1 ObjectBegin 2 WorldEnd");
  EXPECT_TRUE(r.said("unknown object \"7\""));
  EXPECT_TRUE(r.said("ObjectEnd without a matching ObjectBegin"));
  EXPECT_TRUE(r.said("ObjectBegin inside the definition"));
}

// ---- ShadingInterpolation ----

TEST(ShadingInterpolation, UnknownTypeIsAnErrorAndLeavesTheAttribute) {
  Parsed r(
      "WorldBegin ShadingInterpolation \"smooth\" ShadingInterpolation \"phong\" "
      "Sphere 1 -1 1 360 WorldEnd");
  EXPECT_EQ(r.errors(), 1u);
  EXPECT_TRUE(r.said("unknown shading interpolation \"phong\" (constant, smooth)"));
  ASSERT_EQ(r.world().geometry.size(), 1u);
  EXPECT_TRUE(r.world().geometry[0].attributes->smoothShading);
}

// ---- Detail ----

// Orthographic 100x100 image over screen [-1,1]^2: a bound of side s covers (50 s)^2 pixels.
TEST(Detail, RangesSelectByRasterArea) {
  std::string scene =
      "Format 100 100 1 Projection \"orthographic\" WorldBegin "
      "AttributeBegin Detail [-0.5 0.5 -0.5 0.5 0 1] "        // 50 x 50 = 2500 pixels
      "DetailRange 0 0 1000 2000 Sphere 1 -1 1 360 "          // low: hidden
      "DetailRange 1000 2000 1e30 1e30 Cylinder 1 -1 1 360 "  // high: shown
      "DetailRange 2000 2400 2600 3000 Cone 1 1 360 "         // fully shown
      "DetailRange 2400 2600 3000 4000 Disk 0 1 360 "         // fading in, half: shown
      "AttributeEnd WorldEnd";
  Parsed r(scene);
  std::vector<std::string> names;
  for (const GeometryItem& g : r.world().geometry) names.push_back(g.request.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Cylinder", "Cone", "Disk"}));
  EXPECT_NEAR(r.world().geometry[2].detailWeight, 0.5f, 1e-6);
}

TEST(Detail, RelativeDetailScalesTheArea) {
  // 2500 * 0.1 = 250 pixels: the low-detail range shows.
  Parsed r(
      "Format 100 100 1 RelativeDetail 0.1 WorldBegin Detail [-0.5 0.5 -0.5 0.5 0 1] "
      "DetailRange 0 0 1000 2000 Sphere 1 -1 1 360 "
      "DetailRange 1000 2000 1e30 1e30 Cylinder 1 -1 1 360 WorldEnd");
  ASSERT_EQ(r.world().geometry.size(), 1u);
  EXPECT_EQ(r.world().geometry[0].request.name, "Sphere");
}

TEST(Detail, BadRangeIsAnError) {
  Parsed r("WorldBegin DetailRange 3 2 1 0 WorldEnd");
  EXPECT_TRUE(r.said("minvisible <= lowertransition"));
}

// ---- ErrorHandler ----

TEST(ErrorHandler, IgnoreCountsButDoesNotReport) {
  Parsed r("ErrorHandler \"ignore\" WorldBegin ObjectInstance 9 WorldEnd");
  EXPECT_FALSE(r.said("unknown object"));
  EXPECT_EQ(r.gs.errorCount(), 1u);
}

TEST(ErrorHandler, AbortStopsAtTheFirstError) {
  Capture cap;
  std::vector<rib::Diagnostic> diags;
  GraphicsState gs(&cap, [&](const rib::Diagnostic& d) { diags.push_back(d); });
  int aborts = 0;
  gs.setAbortHandler([&] { ++aborts; });
  rib::Reader reader(gs);
  reader.setDiagnosticHandler([&](const rib::Diagnostic& d) { diags.push_back(d); });
  reader.readString(
      "ErrorHandler \"abort\" WorldBegin ObjectInstance 9 ObjectInstance 10 Sphere 1 -1 1 360 "
      "WorldEnd");
  EXPECT_EQ(aborts, 1);
  EXPECT_TRUE(gs.aborted());
  EXPECT_TRUE(cap.worlds.empty());  // nothing after the error is interpreted
  ASSERT_EQ(diags.size(), 1u);
  EXPECT_NE(diags[0].message.find("\"9\""), std::string::npos);
}

// ---- Search paths ----

TEST(SearchPath, AmpersandAndAtExpansion) {
  EXPECT_EQ(expandSearchPath("/a:&", "@"), "/a:@");
  EXPECT_EQ(expandSearchPath("&:/b", "/a:@"), "/a:@:/b");
  EXPECT_EQ(searchDirectories("/a:@:/b", {"/std", "."}),
            (std::vector<std::string>{"/a", "/std", ".", "/b"}));
  Parsed r(
      "Option \"searchpath\" \"texture\" \"/tex:&\" Option \"searchpath\" \"texture\" \"&:/more\" "
      "Option \"searchpath\" \"shader\" \"/sh\" Option \"searchpath\" \"procedural\" \"/p\" "
      "Option \"searchpath\" \"display\" \"/d:@\" WorldBegin WorldEnd");
  const Options& o = r.world().options;
  EXPECT_EQ(o.searchPath("texture"), "/tex:@:/more");
  EXPECT_EQ(o.searchPath("shader"), "/sh");
  EXPECT_EQ(o.shaderPath, "/sh");
  EXPECT_EQ(o.searchPath("procedural"), "/p");
  EXPECT_EQ(o.searchPath("display"), "/d:@");
  EXPECT_EQ(o.searchPath("archive"), "@");
}

TEST(SearchPath, OptionsAreScopedByFrames) {
  Parsed r(
      "FrameBegin 1 Option \"searchpath\" \"texture\" \"/f1\" WorldBegin WorldEnd FrameEnd "
      "FrameBegin 2 WorldBegin WorldEnd FrameEnd");
  EXPECT_EQ(r.world(0).options.searchPath("texture"), "/f1");
  EXPECT_EQ(r.world(1).options.searchPath("texture"), "@");
}

// ---- Coordinate systems ----

TEST(CoordSys, NamedAndCameraSpaces) {
  Parsed r(
      "Format 100 100 1 Translate 0 0 5 WorldBegin AttributeBegin Translate 1 2 3 "
      "CoordinateSystem \"mine\" AttributeEnd "
      "AttributeBegin CoordSysTransform \"mine\" Sphere 1 -1 1 360 AttributeEnd "
      "AttributeBegin CoordSysTransform \"raster\" Sphere 1 -1 1 360 AttributeEnd "
      "AttributeBegin Translate 4 4 4 CoordSysTransform \"object\" Sphere 1 -1 1 360 "
      "AttributeEnd WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.geometry.size(), 3u);
  expectNear(w.geometry[0].objectToCamera.transformPoint({0, 0, 0}), {1, 2, 8});
  // Raster (0,0) is the top-left corner of screen [-1,1]^2 (orthographic): camera (-1, 1).
  expectNear(w.geometry[1].objectToCamera.transformPoint({0, 0, 0}), {-1, 1, 0});
  expectNear(w.geometry[1].objectToCamera.transformPoint({100, 100, 0}), {1, -1, 0});
  expectNear(w.geometry[2].objectToCamera.transformPoint({0, 0, 0}), {4, 4, 9});
  Parsed bad("WorldBegin CoordSysTransform \"nowhere\" WorldEnd");
  EXPECT_TRUE(bad.said("unknown coordinate system \"nowhere\""));
}

TEST(CoordSys, ScopingRules) {
  // CoordinateSystem names last to the end of the world (not scoped by attribute blocks);
  // ScopedCoordinateSystem ends with its block; names given in a world end with it, those given
  // before WorldBegin persist.
  Parsed r(
      "Translate 0 0 1 CoordinateSystem \"cam1\" "
      "FrameBegin 1 WorldBegin AttributeBegin Translate 1 0 0 CoordinateSystem \"g\" "
      "ScopedCoordinateSystem \"s\" AttributeEnd "
      "AttributeBegin Translate 0 1 0 ScopedCoordinateSystem \"g\" "
      "CoordSysTransform \"g\" Sphere 1 -1 1 360 AttributeEnd "
      "CoordSysTransform \"g\" Sphere 1 -1 1 360 "
      "CoordSysTransform \"s\" Sphere 1 -1 1 360 WorldEnd FrameEnd "
      "FrameBegin 2 WorldBegin CoordSysTransform \"g\" CoordSysTransform \"cam1\" "
      "Sphere 1 -1 1 360 WorldEnd FrameEnd");
  ASSERT_EQ(r.cap.worlds.size(), 2u);
  const World& w = r.world(0);
  // "s" was gone after its AttributeEnd: the failed CoordSysTransform leaves the third
  // sphere in the space it was in (the global "g").
  ASSERT_EQ(w.geometry.size(), 3u);
  expectNear(w.geometry[2].objectToCamera.transformPoint({0, 0, 0}), {1, 0, 1});
  expectNear(w.geometry[0].objectToCamera.transformPoint({0, 0, 0}), {0, 1, 1});  // scoped g
  expectNear(w.geometry[1].objectToCamera.transformPoint({0, 0, 0}), {1, 0, 1});  // global g
  EXPECT_TRUE(r.said("unknown coordinate system \"s\""));
  EXPECT_TRUE(r.said("unknown coordinate system \"g\""));  // second world: g ended
  ASSERT_EQ(r.world(1).geometry.size(), 1u);
  expectNear(r.world(1).geometry[0].objectToCamera.transformPoint({0, 0, 0}), {0, 0, 1});
}

TEST(Scoping, AttributeEndRestoresEveryAttribute) {
  Parsed r(
      "WorldBegin Attribute \"identifier\" \"name\" [\"outer\"] "
      "AttributeBegin Color [1 0 0] Opacity [0.5 0.5 0.5] Surface \"matte\" Sides 1 "
      "ShadingRate 4 ShadingInterpolation \"smooth\" Basis \"catmull-rom\" 1 \"catmull-rom\" 1 "
      "Attribute \"identifier\" \"name\" [\"inner\"] Attribute \"user\" \"float k\" [3] "
      "Detail [0 1 0 1 0 1] DetailRange 0 0 1e30 1e30 "
      "MotionBegin [0 1] Translate 0 0 0 Translate 1 0 0 MotionEnd "
      "Sphere 1 -1 1 360 AttributeEnd Sphere 1 -1 1 360 WorldEnd");
  const World& w = r.world();
  ASSERT_EQ(w.geometry.size(), 2u);
  const Attributes& in = *w.geometry[0].attributes;
  const Attributes& out = *w.geometry[1].attributes;
  EXPECT_EQ(in.identifier, "inner");
  EXPECT_EQ(out.identifier, "outer");
  EXPECT_EQ(in.color[1], 0.f);
  EXPECT_EQ(out.color, (std::array<float, 3>{1, 1, 1}));
  EXPECT_EQ(out.opacity, (std::array<float, 3>{1, 1, 1}));
  EXPECT_TRUE(in.surface && !out.surface);
  EXPECT_EQ(out.sides, 2);
  EXPECT_EQ(out.shadingRate, 1.f);
  EXPECT_TRUE(in.smoothShading);
  EXPECT_FALSE(out.smoothShading);  // the RISpec default is "constant"
  EXPECT_EQ(out.ustep, 3);
  EXPECT_TRUE(in.user.count("user") && !out.user.count("user"));
  EXPECT_TRUE(in.hasDetail && !out.hasDetail);
  EXPECT_EQ(w.geometry[0].objectToCameraSamples.size(), 2u);
  EXPECT_TRUE(w.geometry[1].objectToCameraSamples.empty());
}

// ---- Archives (the reader resolves them; the state sees their requests) ----

TEST(Archives, SearchPathRelativeInlineAndMissing) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("tessera_state4_" + std::to_string(::getpid()));
  fs::create_directories(dir / "lib");
  fs::create_directories(dir / "scene");
  std::ofstream(dir / "lib" / "ball.rib") << "Sphere 1 -1 1 360\nReadArchive \"sub.rib\"\n";
  std::ofstream(dir / "lib" / "sub.rib") << "Cylinder 1 -1 1 360\n";  // next to ball.rib
  std::ofstream(dir / "scene" / "main.rib")
      << "Option \"searchpath\" \"archive\" \"" << (dir / "lib").string() << ":&\"\n"
      << "ArchiveBegin \"inl\" Disk 0 1 360 ArchiveEnd\n"
      << "WorldBegin\nReadArchive \"ball.rib\"\nReadArchive \"inl\"\nReadArchive \"gone.rib\"\n"
      << "WorldEnd\n";
  std::ofstream(dir / "loop.rib") << "ReadArchive \"loop.rib\"\n";
  Capture cap;
  std::vector<rib::Diagnostic> diags;
  GraphicsState gs(&cap, [&](const rib::Diagnostic& d) { diags.push_back(d); });
  rib::Reader reader(gs);
  reader.setDiagnosticHandler([&](const rib::Diagnostic& d) { diags.push_back(d); });
  EXPECT_FALSE(reader.readFile((dir / "scene" / "main.rib").string()));
  ASSERT_EQ(cap.worlds.size(), 1u);
  std::vector<std::string> names;
  for (const GeometryItem& g : cap.worlds[0].geometry) names.push_back(g.request.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Sphere", "Cylinder", "Disk"}));
  ASSERT_FALSE(diags.empty());
  EXPECT_NE(rib::formatDiagnostic(diags.back()).find("main.rib:6: error:"), std::string::npos);
  EXPECT_NE(diags.back().message.find("gone.rib"), std::string::npos);
  diags.clear();
  rib::Reader loop(gs);
  loop.setDiagnosticHandler([&](const rib::Diagnostic& d) { diags.push_back(d); });
  EXPECT_FALSE(loop.readFile((dir / "loop.rib").string()));  // terminates
  bool deep = false;
  for (const rib::Diagnostic& d : diags)
    deep |= d.message.find("nested too deeply") != std::string::npos;
  EXPECT_TRUE(deep);
  fs::remove_all(dir);
}

// ---- Primitive variables transform by their type ----

TEST(PrimVars, VectorNormalAndHPointUseTheirMatrices) {
  // Object -> camera: scale x by 2, then translate by (0, 0, 5).
  Parsed r(
      "WorldBegin Translate 0 0 5 Scale 2 1 1 Polygon \"P\" [0 0 0 1 0 0 1 1 0] "
      "\"constant vector dir\" [1 1 0] \"constant normal nn\" [1 1 0] "
      "\"constant hpoint hp\" [2 0 0 2] \"constant point pp\" [1 0 0] WorldEnd");
  std::vector<geom::Primitive> prims;
  std::string err;
  ASSERT_TRUE(geom::buildPrimitives(r.world().geometry.at(0), &prims, &err)) << err;
  auto values = [&](const char* name) {
    const geom::PrimVar* v = prims.at(0).primvar(name);
    return v ? v->values : std::vector<float>{};
  };
  // Vectors: upper 3x3 only (no translation): (1,1,0) -> (2,1,0).
  EXPECT_EQ(values("dir"), (std::vector<float>{2, 1, 0}));
  // Normals: inverse transpose: (1,1,0) -> (0.5,1,0), still perpendicular to the scaled
  // tangent (1,-1,0) -> (2,-1,0): 0.5*2 - 1 = 0.
  EXPECT_EQ(values("nn"), (std::vector<float>{0.5f, 1, 0}));
  // hpoint (2,0,0,2) is the point (1,0,0): -> (2, 0, 5), divided by w, 3 components.
  EXPECT_EQ(values("hp"), (std::vector<float>{2, 0, 5}));
  EXPECT_EQ(prims[0].primvar("hp")->components, 3);
  EXPECT_EQ(values("pp"), (std::vector<float>{2, 0, 5}));
}

}  // namespace
}  // namespace tessera::state
