// Procedural "DelayedReadArchive", "RunProgram" and "DynamicLoad", RiProcedural through the C
// API, view culling of procedural bounds, RiTransformPoints, and objects scoped by their world.
//
// The camera of every scene: Format 64 64, orthographic, screen [-1,1]^2, Translate 0 0 5, so
// 32 raster pixels per unit and a bound of side 0.5 in x and y covers 16 x 16 = 256 pixels
// (the detail a procedural is given). State tests capture the world; render tests
// (StateRender-like, lavapipe with validation) check pixel coverage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "ri.h"
#include "runtime/render/Renderer.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/rib/Reader.h"
#include "tessera/rib/RiApi.h"

namespace tessera {
namespace {

const std::string kData = TESSERA_PROCEDURAL_TEST_DATA;  // tests/procedural/data
const std::string kBin = TESSERA_PROCEDURAL_TEST_BIN;    // the program and the module
const std::string kCamera =
    "Format 64 64 1 PixelSamples 2 2 PixelFilter \"box\" 1 1 Projection \"orthographic\" "
    "Translate 0 0 5 ";
const std::string kSearch = "Option \"searchpath\" \"procedural\" [\"" + kBin + ":&\"] ";

struct Capture : state::WorldRenderer {
  std::vector<state::World> worlds;
  void renderWorld(const state::World& w) override { worlds.push_back(w); }
};

// A scene read as if from tests/procedural/data/scene.rib (archives are found beside it).
struct Scene {
  Capture cap;
  std::vector<rib::Diagnostic> errors, warnings;
  state::GraphicsState gs{&cap, [this](const rib::Diagnostic& d) { note(d); }};
  void note(const rib::Diagnostic& d) {
    (d.severity == rib::Severity::Warning ? warnings : errors).push_back(d);
  }
  explicit Scene(const std::string& world, const std::string& options = kSearch) {
    rib::Reader reader(gs);
    reader.setDiagnosticHandler([this](const rib::Diagnostic& d) { note(d); });
    reader.readString(kCamera + options + "WorldBegin\n" + world + "\nWorldEnd\n",
                      kData + "/scene.rib");
  }
  const std::vector<state::GeometryItem>& geometry() const {
    static const std::vector<state::GeometryItem> none;
    return cap.worlds.empty() ? none : cap.worlds.back().geometry;
  }
  std::string errorText() const {
    std::string s;
    for (const rib::Diagnostic& d : errors) s += rib::formatDiagnostic(d) + "\n";
    return s;
  }
};

// A procedural that cannot run: exactly one error, at its line, containing `message`, and the
// Sphere after it still reaches the world (the render goes on).
void expectReportedAndRenderGoesOn(const std::string& procedural, const std::string& message) {
  Scene s(procedural + "\nSphere 0.1 -0.1 0.1 360\n");
  ASSERT_EQ(s.errors.size(), 1u) << s.errorText();
  EXPECT_NE(s.errorText().find("scene.rib:2: error: " + message), std::string::npos)
      << s.errorText();
  EXPECT_EQ(s.geometry().size(), 1u);
}

// The camera-space position of a primitive's object-space origin.
state::Vec3 origin(const state::GeometryItem& g) {
  return g.objectToCamera.transformPoint(state::Vec3(0, 0, 0));
}

const rib::Param* userParam(const state::GeometryItem& g, const std::string& name) {
  auto it = g.attributes->user.find("user");
  if (it == g.attributes->user.end()) return nullptr;
  for (const rib::Param& p : it->second)
    if (p.name == name) return &p;
  return nullptr;
}

float detailOf(const state::GeometryItem& g) {
  const rib::Param* p = userParam(g, "detail");
  return p && !p->floats.empty() ? p->floats[0] : -1.f;
}

// ---------------------------------------------------------------- DelayedReadArchive

TEST(DelayedReadArchive, ExpandsInTheStateOfTheCall) {
  Scene s(
      "Translate 0.5 -0.25 0 Color [0 0 1]\n"
      "Procedural \"DelayedReadArchive\" [\"ball.rib\"] [-0.25 0.25 -0.25 0.25 -0.25 0.25]\n"
      "Sphere 0.1 -0.1 0.1 360\n");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 2u);
  const state::GeometryItem& ball = s.geometry()[0];
  EXPECT_EQ(ball.request.name, "Sphere");
  EXPECT_FLOAT_EQ(ball.request.f(0), 0.25f);
  EXPECT_NEAR(origin(ball).x, 0.5, 1e-9);  // the transform at the Procedural
  EXPECT_NEAR(origin(ball).y, -0.25, 1e-9);
  EXPECT_NEAR(origin(ball).z, 5, 1e-9);
  EXPECT_EQ(ball.attributes->color, (std::array<float, 3>{1, 0, 0}));  // the archive's Color
  // The archive's Color stays inside the expansion: the next primitive is blue again.
  EXPECT_EQ(s.geometry()[1].attributes->color, (std::array<float, 3>{0, 0, 1}));
}

TEST(DelayedReadArchive, ArchiveSearchPath) {
  // Not beside scene.rib's directory, but on Option "searchpath" "archive".
  Scene s("Procedural \"DelayedReadArchive\" [\"ball.rib\"] [-1 1 -1 1 -1 1]",
          "Option \"searchpath\" \"archive\" [\"/nonexistent:" + kData + "\"] ");
  EXPECT_EQ(s.errorText(), "");
  EXPECT_EQ(s.geometry().size(), 1u);
}

TEST(DelayedReadArchive, MissingArchiveIsReportedAndTheRenderGoesOn) {
  expectReportedAndRenderGoesOn(
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [-1 1 -1 1 -1 1]",
      "Procedural \"DelayedReadArchive\": cannot find archive \"nothere.rib\"");
}

TEST(DelayedReadArchive, NestedProceduralsExpand) {
  // nested.rib translates by 0.5 and emits a DelayedReadArchive of ball.rib.
  Scene s("Translate 0 0.25 0 Procedural \"DelayedReadArchive\" [\"nested.rib\"] [-2 2 -2 2 -2 2]");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 1u);
  EXPECT_NEAR(origin(s.geometry()[0]).x, 0.5, 1e-9);
  EXPECT_NEAR(origin(s.geometry()[0]).y, 0.25, 1e-9);
}

TEST(DelayedReadArchive, RecursionStopsWithAnError) {
  Scene s("Procedural \"DelayedReadArchive\" [\"recursive.rib\"] [-1 1 -1 1 -1 1]");
  ASSERT_EQ(s.errors.size(), 1u) << s.errorText();
  EXPECT_NE(s.errorText().find("recursive.rib:3: error: Procedural \"DelayedReadArchive\": "
                               "procedurals nested more than 32 deep"),
            std::string::npos)
      << s.errorText();
  // Each level made its sphere before the next level: exactly the depth limit of them.
  EXPECT_EQ(s.geometry().size(), size_t(state::GraphicsState::kMaxProceduralDepth));
}

TEST(DelayedReadArchive, CannotUnbalanceTheSceneAroundIt) {
  Scene s(
      "AttributeBegin Color [0 0 1]\n"
      "Procedural \"DelayedReadArchive\" [\"unbalanced.rib\"] [-1 1 -1 1 -1 1]\n"
      "Sphere 0.1 -0.1 0.1 360\n"
      "AttributeEnd\n");
  // The archive's stray AttributeEnd is refused; the block it left open is closed for it.
  ASSERT_EQ(s.errors.size(), 1u) << s.errorText();
  EXPECT_NE(s.errorText().find("unbalanced.rib:2: error: AttributeEnd without a matching begin "
                               "inside the procedural"),
            std::string::npos)
      << s.errorText();
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].message.find("left open"), std::string::npos);
  ASSERT_EQ(s.geometry().size(), 2u);
  EXPECT_EQ(s.geometry()[0].attributes->color, (std::array<float, 3>{0, 1, 0}));
  EXPECT_EQ(s.geometry()[1].attributes->color, (std::array<float, 3>{0, 0, 1}));
}

// ---------------------------------------------------------------- culling and detail

TEST(ProceduralCulling, BoundOutsideTheViewIsNotExpanded) {
  // The archive does not exist: only an expanded procedural would report it. The screen is
  // [-1, 1]; the box filter (width 1) widens it by half a pixel (1/64).
  Scene s(
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [1.1 2 -0.5 0.5 -1 1]\n"    // right
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [-0.5 0.5 -3 -1.1 -1 1]\n"  // below
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [-1 1 -1 1 -9 -6]\n"  // behind the eye
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [1.01 2 -0.5 0.5 -1 1]\n");  // filter
  ASSERT_EQ(s.errors.size(), 1u) << s.errorText();
  EXPECT_EQ(s.errors[0].loc.line, 5);  // only the one within the filter's reach
}

TEST(ProceduralCulling, PerspectiveFrustum) {
  // fov 90: visible where |x|, |y| <= z. A bound at x in [6, 7], z = 5 is outside; at x in
  // [4, 7] it reaches inside.
  Scene s(
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [6 7 -0.5 0.5 -0.5 0.5]\n"
      "Procedural \"DelayedReadArchive\" [\"nothere.rib\"] [4 7 -0.5 0.5 -0.5 0.5]\n",
      "Projection \"perspective\" \"fov\" [90] Translate 0 0 5 ");
  ASSERT_EQ(s.errors.size(), 1u) << s.errorText();
  EXPECT_EQ(s.errors[0].loc.line, 3);
}

TEST(ProceduralDetail, RunProgramAndDynamicLoadGetTheRasterArea) {
  Scene s(
      "Procedural \"DynamicLoad\" [\"tessera_test_sphere_module\" \"0.25 0 0\"] "
      "[-0.25 0.25 -0.25 0.25 -0.25 0.25]\n"
      "Scale 2 1 1 Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.25 0 0\"] "
      "[-0.25 0.25 -0.25 0.25 -0.25 0.25]\n");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 2u);
  EXPECT_FLOAT_EQ(detailOf(s.geometry()[0]), 256.f);  // 16 x 16 pixels
  EXPECT_FLOAT_EQ(detailOf(s.geometry()[1]), 512.f);  // 32 x 16 pixels
}

TEST(ProceduralDetail, PerspectiveAreaAndRelativeDetail) {
  // Bound x, y in [0, 1], z in [-1, 1] at camera z 5: corners project to x/z, y/z in screen
  // units (fov 90), 32 pixels per unit; the nearest corners (z = 4) reach 1/4, the farthest
  // start at 0. Area = (32/4)^2 = 64, times RelativeDetail 0.5.
  Scene s(
      "Procedural \"DynamicLoad\" [\"tessera_test_sphere_module\" \"0.25 0 0\"] "
      "[0 1 0 1 -1 1]\n",
      kSearch + "Projection \"perspective\" \"fov\" [90] Translate 0 0 5 RelativeDetail 0.5 ");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 1u);
  const double side = 32.0 * (1.0 / 4.0);
  EXPECT_NEAR(detailOf(s.geometry()[0]), 0.5 * side * side, 1e-3);
}

// ---------------------------------------------------------------- RunProgram

TEST(RunProgram, OneSpherePerRequestFromARunningProgram) {
  Scene s(
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.25 -0.5 0\"] "
      "[-0.75 -0.25 -0.25 0.25 -0.25 0.25]\n"
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.125 0.5 0.5\"] "
      "[0.375 0.625 0.375 0.625 -0.125 0.125]\n");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 2u);
  EXPECT_NEAR(origin(s.geometry()[0]).x, -0.5, 1e-6);
  EXPECT_FLOAT_EQ(s.geometry()[1].request.f(0), 0.125f);
  EXPECT_NEAR(origin(s.geometry()[1]).y, 0.5, 1e-6);
  // The second answer came from the same process (its request counter reached 2).
  const rib::Param* calls = userParam(s.geometry()[1], "calls");
  ASSERT_TRUE(calls);
  ASSERT_EQ(calls->ints.size(), 1u);
  EXPECT_EQ(calls->ints[0], 2);
  EXPECT_FLOAT_EQ(detailOf(s.geometry()[1]), 64.f);  // 8 x 8 pixels
}

TEST(RunProgram, MissingProgramIsReportedAndTheRenderGoesOn) {
  expectReportedAndRenderGoesOn(
      "Procedural \"RunProgram\" [\"no_such_program_tessera\" \"\"] [-1 1 -1 1 -1 1]",
      "Procedural \"RunProgram\": cannot find the program \"no_such_program_tessera\"");
}

TEST(RunProgram, FailingProgramIsReportedAndRestartedForTheNextRequest) {
  Scene s(
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"fail\"] [-1 1 -1 1 -1 1]\n"
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"junk\"] [-1 1 -1 1 -1 1]\n"
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.25 0 0\"] "
      "[-1 1 -1 1 -1 1]\n");
  ASSERT_GE(s.errors.size(), 2u) << s.errorText();
  EXPECT_NE(s.errorText().find("scene.rib:2: error: Procedural \"RunProgram\" "
                               "\"tessera_test_sphere_program\": the program ended without "
                               "answering"),
            std::string::npos)
      << s.errorText();
  EXPECT_NE(s.errorText().find("status 3"), std::string::npos) << s.errorText();
  // The malformed answer is reported in the program's own stream, naming the Procedural.
  EXPECT_NE(s.errorText().find("tessera_test_sphere_program (RunProgram at " + kData +
                               "/scene.rib:3):1: error:"),
            std::string::npos)
      << s.errorText();
  ASSERT_EQ(s.geometry().size(), 1u);
  const rib::Param* calls = userParam(s.geometry()[0], "calls");
  ASSERT_TRUE(calls);
  EXPECT_EQ(calls->ints[0], 2);  // the restarted process answered "junk" and then this one
}

TEST(RunProgram, ProgramThatNeverAnswersIsStoppedAfterTheTimeout) {
  ::setenv("TESSERA_PROCEDURAL_TIMEOUT", "0.2", 1);
  Scene s(
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"hang\"] [-1 1 -1 1 -1 1]\n"
      "Sphere 0.1 -0.1 0.1 360\n");
  ::unsetenv("TESSERA_PROCEDURAL_TIMEOUT");
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errorText().find("scene.rib:2: error: Procedural \"RunProgram\" "
                               "\"tessera_test_sphere_program\": no answer"),
            std::string::npos)
      << s.errorText();
  EXPECT_EQ(s.geometry().size(), 1u);  // and the render goes on
}

// ---------------------------------------------------------------- DynamicLoad

TEST(DynamicLoad, SubdivideReachesTheGraphicsState) {
  Scene s(
      "Translate 0 0.5 0 Color [0 1 0]\n"
      "Procedural \"DynamicLoad\" [\"tessera_test_sphere_module.so\" \"0.25 -0.5 0\"] "
      "[-1 0 0 1 -1 1]\n"
      "Sphere 0.1 -0.1 0.1 360\n");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 2u);
  const state::GeometryItem& g = s.geometry()[0];
  EXPECT_FLOAT_EQ(g.request.f(0), 0.25f);
  EXPECT_NEAR(origin(g).x, -0.5, 1e-6);
  EXPECT_NEAR(origin(g).y, 0.5, 1e-6);
  EXPECT_EQ(g.attributes->color, (std::array<float, 3>{0, 1, 0}));
  // Requests of the module carry the Procedural's location.
  EXPECT_EQ(g.request.loc.line, 3);
  EXPECT_EQ(s.geometry()[1].attributes->user.count("user"), 0u);  // its Attribute stayed inside
}

TEST(DynamicLoad, ModuleEmitsANestedProcedural) {
  Scene s("Procedural \"DynamicLoad\" [\"tessera_test_sphere_module\" \"0.1 0.5 0 " + kData +
          "/ball.rib\"] [-1 1 -1 1 -1 1]");
  EXPECT_EQ(s.errorText(), "");
  ASSERT_EQ(s.geometry().size(), 2u);  // its sphere, then the archive's
  EXPECT_FLOAT_EQ(s.geometry()[1].request.f(0), 0.25f);
  EXPECT_NEAR(origin(s.geometry()[1]).x, 0.5, 1e-6);
}

TEST(DynamicLoad, RiErrorsOfTheModuleNameTheProcedural) {
  Scene s(
      "Procedural \"DynamicLoad\" [\"tessera_test_sphere_module\" \"0.25 0 0 bad-token\"] "
      "[-1 1 -1 1 -1 1]");
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errorText().find("scene.rib:2: error: Procedural \"DynamicLoad\" "
                               "\"tessera_test_sphere_module\": Attribute: "),
            std::string::npos)
      << s.errorText();
  EXPECT_NE(s.errorText().find("undeclared_token"), std::string::npos) << s.errorText();
  EXPECT_EQ(s.geometry().size(), 1u);  // the rest of Subdivide still ran
}

TEST(DynamicLoad, MissingModuleIsReportedAndTheRenderGoesOn) {
  expectReportedAndRenderGoesOn(
      "Procedural \"DynamicLoad\" [\"no_such_module\" \"\"] [-1 1 -1 1 -1 1]",
      "Procedural \"DynamicLoad\": cannot find \"no_such_module\" or \"no_such_module.so\"");
}

TEST(DynamicLoad, ModuleWithoutEntryPointsIsReported) {
  // The program is no shared library: dlopen fails with its reason.
  Scene s("Procedural \"DynamicLoad\" [\"tessera_test_sphere_program\" \"\"] [-1 1 -1 1 -1 1]");
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errorText().find("scene.rib:2: error: Procedural \"DynamicLoad\": cannot load"),
            std::string::npos)
      << s.errorText();
}

// ---------------------------------------------------------------- the C API

struct UserProc {
  int calls = 0, frees = 0;
  float detail = 0;
};
RtVoid userSubdivide(RtPointer data, RtFloat detail) {
  auto* u = static_cast<UserProc*>(data);
  ++u->calls;
  u->detail = detail;
  RiSphere(0.25f, -0.25f, 0.25f, 360, RI_NULL);
}
RtVoid userFree(RtPointer data) {
  ++static_cast<UserProc*>(data)->frees;
}

TEST(RiApiRender, ProceduralsThroughTheCApi) {
  Capture cap;
  std::vector<std::string> errors;
  state::GraphicsState gs(&cap, [&](const rib::Diagnostic& d) {
    if (d.severity != rib::Severity::Warning) errors.push_back(rib::formatDiagnostic(d));
  });
  rib::setRenderHandler(&gs);
  RiBegin(RI_NULL);
  RiFormat(64, 64, 1);
  RiTranslate(0, 0, 5);
  RiWorldBegin();
  UserProc seen, culled;
  RtBound inside = {-0.25f, 0.25f, -0.25f, 0.25f, -0.25f, 0.25f};
  RtBound outside = {3, 4, -0.25f, 0.25f, -0.25f, 0.25f};
  RiProcedural(&seen, inside, userSubdivide, userFree);
  RiProcedural(&culled, outside, userSubdivide, userFree);
  // The built-in procedurals become Procedural requests the state expands.
  char** args = static_cast<char**>(std::malloc(sizeof(char*)));
  std::string archive = kData + "/ball.rib";
  args[0] = archive.data();
  RiTranslate(0.5f, 0, 0);
  RiProcedural(args, inside, RiProcDelayedReadArchive, RiProcFree);
  RiWorldEnd();
  RiEnd();
  rib::setRenderHandler(nullptr);
  EXPECT_TRUE(errors.empty()) << errors[0];
  EXPECT_EQ(seen.calls, 1);
  EXPECT_FLOAT_EQ(seen.detail, 256.f);  // 16 x 16 pixels, not RI_INFINITY
  EXPECT_EQ(culled.calls, 0);           // outside the view: not subdivided ...
  EXPECT_EQ(culled.frees, 1);           // ... but freed
  ASSERT_EQ(cap.worlds.size(), 1u);
  ASSERT_EQ(cap.worlds[0].geometry.size(), 2u);
  EXPECT_EQ(cap.worlds[0].geometry[1].attributes->color, (std::array<float, 3>{1, 0, 0}));
  EXPECT_NEAR(origin(cap.worlds[0].geometry[1]).x, 0.5, 1e-6);
}

TEST(RiApiRender, TransformPointsKnowsEverySpace) {
  Capture cap;
  state::GraphicsState gs(&cap, nullptr);
  rib::setRenderHandler(&gs);
  RiBegin(RI_NULL);
  RiFormat(64, 64, 1);
  RiTranslate(0, 0, 5);
  RiWorldBegin();
  RiTranslate(1, 2, 3);
  RiCoordinateSystem(const_cast<char*>("mine"));
  RiScale(2, 2, 2);
  // object -> world: scale by 2, then translate by (1, 2, 3).
  RtPoint p[2] = {{1, 1, 1}, {0, 0, 0}};
  ASSERT_EQ(RiTransformPoints(RI_OBJECT, RI_WORLD, 2, p), p);
  EXPECT_FLOAT_EQ(p[0][0], 3);
  EXPECT_FLOAT_EQ(p[0][1], 4);
  EXPECT_FLOAT_EQ(p[0][2], 5);
  EXPECT_FLOAT_EQ(p[1][2], 3);
  // world -> camera: + (0, 0, 5); world -> "mine": - (1, 2, 3).
  RtPoint q[1] = {{3, 4, 5}};
  ASSERT_TRUE(RiTransformPoints(RI_WORLD, RI_CAMERA, 1, q));
  EXPECT_FLOAT_EQ(q[0][2], 10);
  RtPoint m[1] = {{3, 4, 5}};
  ASSERT_TRUE(RiTransformPoints(RI_WORLD, const_cast<char*>("mine"), 1, m));
  EXPECT_FLOAT_EQ(m[0][0], 2);
  EXPECT_FLOAT_EQ(m[0][1], 2);
  EXPECT_FLOAT_EQ(m[0][2], 2);
  // camera -> raster: x right, y down, 32 pixels per unit from the top-left corner.
  RtPoint r[1] = {{0.5f, 0.5f, 7}};
  ASSERT_TRUE(RiTransformPoints(RI_CAMERA, RI_RASTER, 1, r));
  EXPECT_FLOAT_EQ(r[0][0], 48);
  EXPECT_FLOAT_EQ(r[0][1], 16);
  // raster -> object inverts object -> raster.
  RtPoint back[1] = {{48, 16, 7}};
  ASSERT_TRUE(RiTransformPoints(RI_RASTER, RI_OBJECT, 1, back));
  RtPoint again[1] = {{back[0][0], back[0][1], back[0][2]}};
  ASSERT_TRUE(RiTransformPoints(RI_OBJECT, RI_RASTER, 1, again));
  EXPECT_NEAR(again[0][0], 48, 1e-4);
  EXPECT_NEAR(again[0][1], 16, 1e-4);
  // Unknown spaces give NULL and leave the points alone.
  RtPoint u[1] = {{1, 2, 3}};
  EXPECT_EQ(RiTransformPoints(const_cast<char*>("nowhere"), RI_WORLD, 1, u), nullptr);
  EXPECT_FLOAT_EQ(u[0][0], 1);
  RiWorldEnd();
  RiEnd();
  rib::setRenderHandler(nullptr);
}

// ---------------------------------------------------------------- objects and worlds

TEST(WorldObjects, ObjectsDefinedInAWorldEndWithIt) {
  Capture cap;
  std::vector<rib::Diagnostic> errors;
  state::GraphicsState gs(&cap, [&](const rib::Diagnostic& d) { errors.push_back(d); });
  rib::Reader reader(gs);
  reader.setDiagnosticHandler([&](const rib::Diagnostic& d) { errors.push_back(d); });
  reader.readString(
      "ObjectBegin \"outer\" Sphere 1 -1 1 360 ObjectEnd\n"
      "FrameBegin 1 WorldBegin\n"
      "ObjectBegin \"inner\" Sphere 1 -1 1 360 ObjectEnd\n"
      "ObjectInstance \"inner\" ObjectInstance \"outer\"\n"
      "WorldEnd FrameEnd\n"
      "FrameBegin 2 WorldBegin\n"
      "ObjectInstance \"inner\"\n"
      "ObjectInstance \"outer\"\n"
      "WorldEnd FrameEnd\n",
      "objects.rib");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(rib::formatDiagnostic(errors[0]),
            "objects.rib:7: error: ObjectInstance: object \"inner\" was defined inside an earlier "
            "world block (objects.rib:3) and ended with its WorldEnd; define it before "
            "WorldBegin to reuse it");
  ASSERT_EQ(cap.worlds.size(), 2u);
  EXPECT_EQ(cap.worlds[0].geometry.size(), 2u);
  EXPECT_EQ(cap.worlds[1].geometry.size(), 1u);  // "outer" still instances; the render goes on
}

TEST(WorldObjects, ObjectsDefinedInAFrameEndWithIt) {
  Capture cap;
  std::vector<rib::Diagnostic> errors;
  state::GraphicsState gs(&cap, [&](const rib::Diagnostic& d) { errors.push_back(d); });
  rib::Reader reader(gs);
  reader.setDiagnosticHandler([&](const rib::Diagnostic& d) { errors.push_back(d); });
  reader.readString(
      "FrameBegin 1\n"
      "ObjectBegin \"framed\" Sphere 1 -1 1 360 ObjectEnd\n"
      "WorldBegin ObjectInstance \"framed\" WorldEnd\n"
      "WorldBegin ObjectInstance \"framed\" WorldEnd\n"
      "FrameEnd\n"
      "FrameBegin 2 WorldBegin ObjectInstance \"framed\" WorldEnd FrameEnd\n",
      "frames.rib");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(rib::formatDiagnostic(errors[0]),
            "frames.rib:6: error: ObjectInstance: object \"framed\" was defined inside an "
            "earlier frame block (frames.rib:2) and ended with its FrameEnd; define it outside "
            "the frame to reuse it");
  ASSERT_EQ(cap.worlds.size(), 3u);
  EXPECT_EQ(cap.worlds[0].geometry.size(), 1u);  // valid in every world of its frame
  EXPECT_EQ(cap.worlds[1].geometry.size(), 1u);
  EXPECT_EQ(cap.worlds[2].geometry.size(), 0u);
}

// ---------------------------------------------------------------- rendered

struct Rendered {
  hider::Image image;
  std::vector<std::string> errors;
  float alpha(int x, int y) const { return image.rgba[size_t(y * image.width + x) * 4 + 3]; }
};

Rendered render(const std::string& world) {
  Rendered out;
  render::RenderOptions ro;
  ro.writeDisplays = false;
  ro.standardShaderDirs = {TESSERA_TEST_SHADER_DIR};
  auto sink = [&](const rib::Diagnostic& d) {
    if (d.severity == rib::Severity::Error) out.errors.push_back(rib::formatDiagnostic(d));
  };
  render::Renderer renderer(vk::testing::gpuContext(), ro, sink);
  state::GraphicsState gs(&renderer, sink);
  rib::Reader reader(gs);
  reader.setDiagnosticHandler(sink);
  reader.readString(kCamera + kSearch + "WorldBegin " + world + " WorldEnd", kData + "/scene.rib");
  EXPECT_EQ(renderer.frames(), 1u);
  out.image = renderer.lastImage();
  return out;
}

// Pixel of camera-space (x, y): raster = (32 (x + 1), 32 (1 - y)).
int px(double x) {
  return int(32 * (x + 1));
}
int py(double y) {
  return int(32 * (1 - y));
}

TEST(ProceduralRender, DelayedReadArchiveSphereCoversItsPixels) {
  Rendered r = render(
      "Translate -0.5 0.5 0 "
      "Procedural \"DelayedReadArchive\" [\"ball.rib\"] [-0.25 0.25 -0.25 0.25 -0.25 0.25]");
  EXPECT_TRUE(r.errors.empty()) << r.errors[0];
  ASSERT_EQ(r.image.width, 64);
  EXPECT_GT(r.alpha(px(-0.5), py(0.5)), 0.99f);
  EXPECT_GT(r.alpha(px(-0.5 + 0.2), py(0.5)), 0.99f);  // inside the radius 0.25
  EXPECT_EQ(r.alpha(px(-0.5 + 0.3), py(0.5)), 0.f);    // outside it
  EXPECT_EQ(r.alpha(px(0.5), py(-0.5)), 0.f);
}

TEST(ProceduralRender, RunProgramSpheresCoverTheirPixels) {
  Rendered r = render(
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.25 0.5 0.5\"] "
      "[0.25 0.75 0.25 0.75 -0.25 0.25] "
      "Procedural \"RunProgram\" [\"tessera_test_sphere_program\" \"0.25 -0.5 -0.5\"] "
      "[-0.75 -0.25 -0.75 -0.25 -0.25 0.25]");
  EXPECT_TRUE(r.errors.empty()) << r.errors[0];
  ASSERT_EQ(r.image.width, 64);
  EXPECT_GT(r.alpha(px(0.5), py(0.5)), 0.99f);
  EXPECT_GT(r.alpha(px(-0.5), py(-0.5)), 0.99f);
  EXPECT_EQ(r.alpha(px(-0.5), py(0.5)), 0.f);
  EXPECT_EQ(r.alpha(px(0), py(0)), 0.f);
}

TEST(ProceduralRender, DynamicLoadSphereCoversItsPixels) {
  Rendered r = render(
      "Procedural \"DynamicLoad\" [\"tessera_test_sphere_module\" \"0.25 0.5 -0.5\"] "
      "[0.25 0.75 -0.75 -0.25 -0.25 0.25] "
      "Procedural \"DynamicLoad\" [\"no_such_module\" \"\"] [-1 1 -1 1 -1 1] "
      "Sphere 0.2 -0.2 0.2 360");
  ASSERT_EQ(r.errors.size(), 1u);  // the missing module, and the render went on
  EXPECT_NE(r.errors[0].find("scene.rib:1: error: Procedural \"DynamicLoad\": cannot find"),
            std::string::npos)
      << r.errors[0];
  ASSERT_EQ(r.image.width, 64);
  EXPECT_GT(r.alpha(px(0.5), py(-0.5)), 0.99f);
  EXPECT_GT(r.alpha(px(0), py(0)), 0.99f);  // the sphere after the missing module
  EXPECT_EQ(r.alpha(px(-0.5), py(0.5)), 0.f);
}

}  // namespace
}  // namespace tessera
