// tessera_shade end to end: SL source -> compiled group -> GPU (lavapipe, validation on) ->
// float rows, checked against values computed here from the documented point layout.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>

#include "compiler/shade/Shade.h"
#include "runtime/vk/testing/GpuTest.h"

using namespace tessera;
using tessera::vk::testing::GpuTest;

namespace {

shade::ShadeOptions source(const std::string& sl, int w = 20, int h = 19) {
  return shade::sourceOptions(sl, w, h, "test.sl");
}

shade::ParamValue param(const std::string& name, const std::string& type,
                        std::vector<std::string> values) {
  shade::ParamValue p;
  size_t i = 0;
  std::string err;
  EXPECT_TRUE(shade::parseParam(name, type, values, &i, &p, &err)) << err;
  return p;
}

}  // namespace

class Shade : public GpuTest {};

TEST_F(Shade, GlobalsFollowTheDocumentedLayout) {
  // 20 x 19 points: two grids across, two down (16 + 4, 16 + 3)
  auto o = source("surface g() { Ci = color(s, t, 0.25); Oi = color(u * 2, v * 3, du + dv); }");
  o.outputs = {"Ci", "Oi", "P", "N", "s", "du"};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  for (int y = 0; y < 19; ++y)
    for (int x = 0; x < 20; ++x) {
      float u = x / 19.0f, v = y / 18.0f;
      EXPECT_NEAR(r.at("Ci", x, y, 0), u, 1e-6) << x << " " << y;
      EXPECT_NEAR(r.at("Ci", x, y, 1), v, 1e-6);
      EXPECT_NEAR(r.at("Ci", x, y, 2), 0.25f, 1e-6);
      EXPECT_NEAR(r.at("Oi", x, y, 0), 2 * u, 1e-6);
      EXPECT_NEAR(r.at("Oi", x, y, 1), 3 * v, 1e-6);
      EXPECT_NEAR(r.at("Oi", x, y, 2), 1 / 19.0f + 1 / 18.0f, 1e-6);
      EXPECT_NEAR(r.at("P", x, y, 0), u, 1e-6);
      EXPECT_NEAR(r.at("P", x, y, 1), v, 1e-6);
      EXPECT_EQ(r.at("P", x, y, 2), 1.0f);
      EXPECT_EQ(r.at("N", x, y, 2), -1.0f);
      EXPECT_NEAR(r.at("s", x, y), u, 1e-6);
      EXPECT_NEAR(r.at("du", x, y), 1 / 19.0f, 1e-7);
    }
}

TEST_F(Shade, ParametersAndDerivatives) {
  auto o = source(
      "surface p(float Kd = 0.5; color tint = color(1, 0, 0); float a[2] = {1, 2}) {\n"
      "  float f = s * s * 3;\n"
      "  Ci = Kd * tint + color(Du(f), a[1], 0);\n"
      "}\n",
      16, 16);
  o.shader.params = {param("Kd", "float", {"2"}), param("tint", "color", {"0.25", "0.5", "1"}),
                     param("a", "float[2]", {"7", "9"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  for (int x = 0; x < 15; ++x) {  // forward differences of 3 s^2 along u
    float s0 = x / 15.0f, s1 = (x + 1) / 15.0f;
    float expected = 2 * 0.25f + (3 * s1 * s1 - 3 * s0 * s0) * 15.0f;
    EXPECT_NEAR(r.at("Ci", x, 4, 0), expected, 2e-4) << x;
    EXPECT_NEAR(r.at("Ci", x, 4, 1), 2 * 0.5f + 9, 1e-5);
    EXPECT_NEAR(r.at("Ci", x, 4, 2), 2 * 1.0f, 1e-6);
  }
  // defaults when nothing is given
  o.shader.params.clear();
  r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.at("Ci", 3, 3, 1), 2.0f, 1e-6);
  EXPECT_NEAR(r.at("Ci", 3, 3, 2), 0.0f, 1e-6);
}

TEST_F(Shade, LightsThroughIlluminance) {
  auto o = source(
      "surface d() { Ci = 0; illuminance(P, N, PI) { Ci += Cl * (normalize(L) . normalize(N)); } }",
      8, 8);
  o.lights.resize(1);
  o.lights[0].source =
      "light pl(float intensity = 1; color lightcolor = 1; point from = point(0, 0, 0)) {\n"
      "  illuminate(from) { Cl = intensity * lightcolor / (L . L); }\n"
      "}\n";
  o.lights[0].name = "pl.sl";
  o.lights[0].params = {param("intensity", "float", {"2"}),
                        param("from", "point", {"0.5", "0.5", "0"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  for (int y = 0; y < 8; y += 3)
    for (int x = 0; x < 8; x += 3) {
      float px = x / 7.0f - 0.5f, py = y / 7.0f - 0.5f, pz = 1;
      float d2 = px * px + py * py + pz * pz;
      float cosine = pz / std::sqrt(d2);  // L (from P towards the light) . N, N = (0, 0, -1)
      float expected = 2 / d2 * cosine;
      EXPECT_NEAR(r.at("Ci", x, y, 0), expected, 1e-4) << x << " " << y;
    }
}

TEST_F(Shade, OutputParametersAndPrintf) {
  auto o = source(
      "displacement w(float height = 0.5; output varying point oldP = 0;\n"
      "               output varying float bump = 0) {\n"
      "  oldP = P;\n  bump = height * sin(2 * PI * s);\n  P += bump * N;\n"
      "  if (u == 0 && v == 0) printf(\"corner %f %p\\n\", height, P);\n"
      "}\n",
      5, 3);
  o.outputs = {"P", "oldP", "bump"};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  for (int x = 0; x < 5; ++x) {
    float u = x / 4.0f, b = 0.5f * std::sin(2 * float(M_PI) * u);
    EXPECT_NEAR(r.at("oldP", x, 1, 0), u, 1e-6) << x;
    EXPECT_NEAR(r.at("oldP", x, 1, 2), 1.0f, 1e-6);
    EXPECT_NEAR(r.at("bump", x, 1), b, 1e-5);
    EXPECT_NEAR(r.at("P", x, 1, 2), 1.0f - b, 1e-5);  // N = (0, 0, -1)
  }
  EXPECT_NE(r.printed.find("corner 0.5"), std::string::npos) << r.printed;
  EXPECT_EQ(r.printLost, 0u);
}

TEST_F(Shade, ErrorsAreReported) {
  auto o = source("surface bad() { Ci = undefined_thing; }");
  auto r = shade::shade(ctx(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("test.sl:1:"), std::string::npos) << r.error;
  o = source("surface ok(float Kd = 1) { Ci = Kd; }");
  o.shader.params = {param("Ks", "float", {"1"})};
  r = shade::shade(ctx(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no parameter \"Ks\""), std::string::npos) << r.error;
  o.shader.params = {param("Kd", "color", {"1", "2", "3"})};
  r = shade::shade(ctx(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("given color"), std::string::npos) << r.error;
  o.shader.params.clear();
  o.outputs = {"nonsense"};
  r = shade::shade(ctx(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("neither a global"), std::string::npos) << r.error;
}

TEST_F(Shade, WritesImages) {
  auto o = source("surface g() { Ci = color(s, t, 0.5); }", 9, 5);
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  std::string path = (std::filesystem::temp_directory_path() / "tessera_shade_test.exr").string();
  std::string err;
  ASSERT_TRUE(shade::writeImage(*r.find("Ci"), r.width, r.height, path, &err)) << err;
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 9);
  EXPECT_EQ(in->spec().height, 5);
  std::vector<float> px(9 * 5 * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_NEAR(px[(2 * 9 + 4) * 3 + 0], 4 / 8.0f, 1e-6);
  EXPECT_NEAR(px[(2 * 9 + 4) * 3 + 1], 2 / 4.0f, 1e-6);
  in->close();
  std::filesystem::remove(path);
}

TEST(ShadeParams, Parsing) {
  std::vector<std::string> a = {"1", "2", "3", "x"};
  size_t i = 0;
  shade::ParamValue p;
  std::string err;
  ASSERT_TRUE(shade::parseParam("c", "color", a, &i, &p, &err)) << err;
  EXPECT_EQ(i, 3u);
  EXPECT_EQ(p.floats, (std::vector<float>{1, 2, 3}));
  i = 0;
  EXPECT_FALSE(shade::parseParam("m", "matrix", a, &i, &p, &err));
  EXPECT_NE(err.find("needs 16 values"), std::string::npos);
  i = 3;
  EXPECT_FALSE(shade::parseParam("f", "float", a, &i, &p, &err));
  EXPECT_NE(err.find("not a number"), std::string::npos);
  i = 0;
  EXPECT_FALSE(shade::parseParam("f", "colour", a, &i, &p, &err));
  i = 3;
  shade::ParamValue s;
  ASSERT_TRUE(shade::parseParam("name", "string", a, &i, &s, &err));
  EXPECT_EQ(s.strings, (std::vector<std::string>{"x"}));
}

#ifdef TESSERA_SEED_SHADERS
// Every listing of the course notes (fixed/) compiles, links with a light and runs; its
// results are finite numbers.
TEST_F(Shade, SeedShadersRun) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(TESSERA_SEED_SHADERS) / "fixed";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no seed shaders at " << dir;
  int count = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".sl") continue;
    shade::ShadeOptions o;
    o.width = 12;
    o.height = 10;
    o.shader.path = e.path().string();
    o.includeDirs = {dir.string()};
    o.outputs = {"Ci", "Oi", "P"};
    shade::ShaderRef light;
    light.name = "seedlight.sl";
    light.source =
        "light seedlight(float intensity = 1; point from = point(0.5, 0.5, -1)) {\n"
        "  illuminate(from) { Cl = intensity; }\n}\n";
    o.lights.push_back(light);
    auto r = shade::shade(ctx(), o);
    ASSERT_TRUE(r.ok) << e.path() << ":\n" << r.error;
    for (const auto& out : r.outputs)
      for (float f : out.pixels) ASSERT_TRUE(std::isfinite(f)) << e.path() << " " << out.name;
    ++count;
  }
  EXPECT_GE(count, 19);
}
#endif
