// attribute() through the renderer: two spheres share one Surface call but have different
// attributes, so one shading group, one shader instance, and different pixels. The colours
// expected are the ones the RIB gives (the shader returns them unlit, opaque).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "runtime/render/Renderer.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/rib/Reader.h"

namespace tessera {
namespace {

using vk::testing::GpuTest;

struct Rendered {
  hider::Image image;
  std::vector<std::string> messages;
  float at(int x, int y, int c) const { return image.rgba[size_t(y * image.width + x) * 4 + c]; }
};

Rendered render(const std::string& rib, const std::string& shaderDir, size_t frames = 1) {
  Rendered out;
  render::RenderOptions ro;
  ro.writeDisplays = false;
  ro.standardShaderDirs = {TESSERA_TEST_SHADER_DIR};
  ro.shaderDirs = {shaderDir};
  auto sink = [&](const rib::Diagnostic& d) { out.messages.push_back(rib::formatDiagnostic(d)); };
  render::Renderer renderer(vk::testing::gpuContext(), ro, sink);
  state::GraphicsState gs(&renderer, sink);
  rib::Reader reader(gs);
  reader.setDiagnosticHandler(sink);
  reader.readString(rib, "test.rib");
  EXPECT_EQ(renderer.frames(), frames);
  out.image = renderer.lastImage();
  return out;
}

class QueriesRender : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    char tmpl[] = "/tmp/tessera_queries_render_XXXXXX";
    dir_ = mkdtemp(tmpl);
    // Magenta where the attribute is missing; the identifier halves the right sphere.
    std::ofstream(dir_ + "/querytint.sl") << R"(
surface querytint() {
  color tint = color(1, 0, 1);
  string id = "";
  attribute("user:tint", tint);
  attribute("identifier:name", id);
  Oi = Os;
  Ci = tint * (id == "right" ? 0.5 : 1);
}
)";
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    GpuTest::TearDown();
  }
  std::string dir_;
};

// 64 x 32 pixels over screen x in [-2, 2], y in [-1, 1]: a sphere of radius 0.8 at x = -1
// covers pixels around (16, 16), at x = +1 around (48, 16); the corners are empty.
const char* kScene = R"(Format 64 32 1
Projection "orthographic"
ScreenWindow -2 2 -1 1
PixelSamples 2 2
PixelFilter "box" 1 1
WorldBegin
Surface "querytint"
AttributeBegin
  Attribute "user" "color tint" [0.75 0.5 0.25]
  Attribute "identifier" "name" "left"
  Translate -1 0 5
  Sphere 0.8 -0.8 0.8 360
AttributeEnd
AttributeBegin
  Attribute "user" "color tint" [0.25 0.5 1]
  Attribute "identifier" "name" "right"
  Translate 1 0 5
  Sphere 0.8 -0.8 0.8 360
AttributeEnd
%s
WorldEnd
)";

TEST_F(QueriesRender, SpheresSharingASurfaceSeeTheirOwnAttributes) {
  std::string rib = kScene;
  rib.replace(rib.find("%s"), 2, "");
  Rendered r = render(rib, dir_);
  for (const std::string& m : r.messages) ADD_FAILURE() << m;
  ASSERT_EQ(r.image.width, 64);
  const float left[3] = {0.75f, 0.5f, 0.25f}, right[3] = {0.125f, 0.25f, 0.5f};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(r.at(16, 16, c), left[c], 2e-3) << c;
    EXPECT_NEAR(r.at(48, 16, c), right[c], 2e-3) << c;
    EXPECT_EQ(r.at(0, 0, c), 0.0f);
  }
  EXPECT_NEAR(r.at(16, 16, 3), 1.0f, 1e-6);
}

TEST_F(QueriesRender, MissingAttributeKeepsTheShadersDefault) {
  // A third sphere, at the top centre, without the attribute: magenta.
  std::string rib = kScene;
  rib.replace(rib.find("%s"), 2,
              "AttributeBegin Translate 0 0.6 5 Sphere 0.3 -0.3 0.3 360 AttributeEnd");
  Rendered r = render(rib, dir_);
  for (const std::string& m : r.messages) ADD_FAILURE() << m;
  // Screen (0, 0.6) is raster (32, 6.4): pixel (31, 6) / (32, 6) centres are inside.
  EXPECT_NEAR(r.at(32, 6, 0), 1.0f, 2e-3);
  EXPECT_NEAR(r.at(32, 6, 1), 0.0f, 2e-3);
  EXPECT_NEAR(r.at(32, 6, 2), 1.0f, 2e-3);
  EXPECT_NEAR(r.at(16, 16, 0), 0.75f, 2e-3);
}

TEST_F(QueriesRender, NamesFromInstanceParametersAndTexturesOnTheSearchPath) {
  // Each sphere's own Surface call names the attribute to read; the texture is found through
  // Option "searchpath" "texture"; Format reaches option().
  std::ofstream(dir_ + "/queryparam.sl") << R"(
surface queryparam(string which = ""; string tex = "grid.tx") {
  float x = 0, res[2] = {0, 0}, fmt[3] = {0, 0, 0};
  attribute(which, x);
  textureinfo(tex, "resolution", res);
  option("Format", fmt);
  Oi = Os;
  Ci = color(x, res[0] / 100, fmt[0] / 100);
}
)";
  std::string texDir = dir_ + "/tex";
  std::string cmd = "mkdir -p " + texDir + " && oiiotool --pattern constant:color=1,1,1 40x24 3 " +
                    "-d float -o " + texDir + "/base.exr && maketx " + texDir + "/base.exr -o " +
                    texDir + "/grid.tx >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto scene = [&](const std::string& leftTex) {
    return R"(Format 64 32 1
Projection "orthographic"
ScreenWindow -2 2 -1 1
PixelSamples 2 2
PixelFilter "box" 1 1
Option "searchpath" "texture" [")" +
           texDir + R"("]
WorldBegin
Attribute "user" "float a" 0.25 "float b" 0.75
AttributeBegin
  Surface "queryparam" "string which" "user:a" "string tex" ")" +
           leftTex + R"("
  Translate -1 0 5
  Sphere 0.8 -0.8 0.8 360
AttributeEnd
AttributeBegin
  Surface "queryparam" "string which" "user:b"
  Translate 1 0 5
  Sphere 0.8 -0.8 0.8 360
AttributeEnd
WorldEnd
)";
  };
  Rendered r = render(scene("grid.tx"), dir_);
  for (const std::string& m : r.messages) ADD_FAILURE() << m;
  const float left[3] = {0.25f, 0.40f, 0.64f}, right[3] = {0.75f, 0.40f, 0.64f};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(r.at(16, 16, c), left[c], 2e-3) << c;
    EXPECT_NEAR(r.at(48, 16, c), right[c], 2e-3) << c;
  }
  // A missing texture: textureinfo() fails (res stays 0) and one warning names it.
  Rendered m = render(scene("nothere.tx"), dir_);
  EXPECT_NEAR(m.at(16, 16, 1), 0.0f, 2e-3);
  EXPECT_NEAR(m.at(48, 16, 1), 0.40f, 2e-3);
  int named = 0;
  for (const std::string& msg : m.messages) {
    if (msg.find("\"nothere.tx\" not found") != std::string::npos)
      ++named;
    else
      ADD_FAILURE() << msg;
  }
  EXPECT_EQ(named, 1);
  // Two frames of the same scene: still one warning (once per renderer, not per frame).
  Rendered twice = render("FrameBegin 1\n" + scene("nothere.tx") + "FrameEnd\nFrameBegin 2\n" +
                              scene("nothere.tx") + "FrameEnd\n",
                          dir_, 2);
  named = 0;
  for (const std::string& msg : twice.messages)
    named += msg.find("\"nothere.tx\" not found") != std::string::npos;
  EXPECT_EQ(named, 1);
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

TEST_F(QueriesRender, ALightsStringParameterNamesTheAttributeItReads) {
  // The query name is a parameter of the light: the light types are keyed on it (the host has
  // no per-grid name lookup for lights), so each instance reads its own attribute.
  std::ofstream(dir_ + "/attrlight.sl") << R"(
light attrlight(string which = "user:none") {
  float g = 0.125;
  attribute(which, g);
  Cl = color(g, g, g);
}
)";
  std::ofstream(dir_ + "/ambientonly.sl") << "surface ambientonly() { Ci = ambient(); Oi = 1; }\n";
  Rendered r = render(R"(Format 16 16 1
Projection "orthographic"
ScreenWindow -1 1 -1 1
PixelSamples 2 2
PixelFilter "box" 1 1
WorldBegin
LightSource "attrlight" 1 "string which" ["user:gain"]
LightSource "attrlight" 2 "string which" ["user:boost"]
LightSource "attrlight" 3
Attribute "user" "float gain" [0.5] "float boost" [0.25]
Surface "ambientonly"
Translate 0 0 5
Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
WorldEnd
)",
                      dir_);
  for (const std::string& m : r.messages) ADD_FAILURE() << m;
  ASSERT_EQ(r.image.width, 16);
  // 0.5 + 0.25 + 0.125 (the third light's attribute is missing: its default).
  for (int y = 0; y < 16; y += 3)
    for (int x = 0; x < 16; x += 3)
      for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(r.at(x, y, c), 0.875f) << x << "," << y;
}

TEST_F(QueriesRender, GeometricUserAttributesComeBackInCurrentSpace) {
  // Given where the Attribute call's current transform is Translate 1 2 5, Scale 2 2 2 (the
  // camera is the identity): point (0, 0, 1) -> (1, 2, 7), vector (0, 0, 1) -> (0, 0, 2),
  // normal (0, 0, 1) -> (0, 0, 0.5). The shader outputs them scaled into [0, 1].
  std::ofstream(dir_ + "/geomattr.sl") << R"(
surface geomattr(float which = 0) {
  point p = 0; vector v = 0; normal n = 0;
  attribute("user:p", p);
  attribute("user:v", v);
  attribute("user:n", n);
  Oi = 1;
  if (which == 0) Ci = color(xcomp(p), ycomp(p), zcomp(p)) / 10;
  else if (which == 1) Ci = color(xcomp(v), ycomp(v), zcomp(v)) / 10;
  else Ci = color(xcomp(n), ycomp(n), zcomp(n)) / 10;
}
)";
  std::string rib = R"(Format 48 16 1
Projection "orthographic"
ScreenWindow -3 3 -1 1
PixelSamples 1 1
PixelFilter "box" 1 1
WorldBegin
AttributeBegin
  Translate 1 2 5
  Scale 2 2 2
  Attribute "user" "point p" [0 0 1] "vector v" [0 0 1] "normal n" [0 0 1]
AttributeBegin
  Identity
  Translate 0 0 5
  Surface "geomattr" "which" [0]
  Polygon "P" [-3 -1 0  -1 -1 0  -1 1 0  -3 1 0]
  Surface "geomattr" "which" [1]
  Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
  Surface "geomattr" "which" [2]
  Polygon "P" [1 -1 0  3 -1 0  3 1 0  1 1 0]
AttributeEnd
AttributeEnd
WorldEnd
)";
  Rendered r = render(rib, dir_);
  for (const std::string& m : r.messages) ADD_FAILURE() << m;
  ASSERT_EQ(r.image.width, 48);
  const float want[3][3] = {{0.1f, 0.2f, 0.7f}, {0, 0, 0.2f}, {0, 0, 0.05f}};
  for (int q = 0; q < 3; ++q)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(r.at(8 + 16 * q, 8, c), want[q][c], 1e-6) << q << "," << c;
}

}  // namespace
}  // namespace tessera
