// attribute(), option(), rendererinfo() and textureinfo() in SL, through tessera_shade (the
// GPU, validation on): each value a query returns is the one the test gives on the "command
// line" or writes into a texture file, and a failed query leaves its output as it was.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>

#include "compiler/shade/Shade.h"
#include "runtime/vk/testing/GpuTest.h"

using namespace tessera;
using tessera::vk::testing::GpuTest;

namespace {

shade::ShadeOptions source(const std::string& sl, int w = 3, int h = 2) {
  shade::ShadeOptions o = shade::sourceOptions(sl, w, h, "queries.sl");
  o.outputs = {"Ci", "Oi"};
  return o;
}

shade::ParamValue value(const std::string& name, const std::string& type,
                        std::vector<std::string> values) {
  shade::ParamValue p;
  size_t i = 0;
  std::string err;
  EXPECT_TRUE(shade::parseParam(name, type, values, &i, &p, &err)) << err;
  return p;
}

// Every point of a (uniform) result must agree; returns point (0, 0).
std::vector<float> uniformResult(const shade::ShadeResult& r, const std::string& var) {
  std::vector<float> v;
  const shade::Output* o = r.find(var);
  EXPECT_TRUE(o);
  if (!o) return v;
  for (int c = 0; c < o->channels; ++c) v.push_back(r.at(var, 0, 0, c));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      for (int c = 0; c < o->channels; ++c) EXPECT_EQ(r.at(var, x, y, c), v[size_t(c)]);
  return v;
}

class Queries : public GpuTest {};

TEST_F(Queries, UserAttributesOfEachType) {
  auto o = source(R"(
surface q() {
  float f = -1, pair[2] = {-1, -1};
  color c = color(-1, -1, -1);
  string s = "";
  float found = attribute("user:foo", f) + 2 * attribute("user:tint", c) +
                4 * attribute("user:label", s) + 8 * attribute("user:pair", pair);
  Ci = c;
  Oi = color(found + (s == "hello" ? 16 : 0), f, pair[0] * 10 + pair[1]);
})");
  o.attributes = {
      value("user:foo", "float", {"3"}), value("user:tint", "color", {"0.5", "0.25", "0.125"}),
      value("user:label", "string", {"hello"}), value("user:pair", "float[2]", {"4", "5"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{0.5f, 0.25f, 0.125f}));
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{1 + 2 + 4 + 8 + 16, 3, 45}));
}

TEST_F(Queries, MissingOrMismatchedReturnsZeroAndLeavesTheOutput) {
  auto o = source(R"(
surface q() {
  float f = 7, g = 8, h[3] = {1, 2, 3};
  color c = color(0.5, 0.5, 0.5);
  float missing = attribute("user:nothere", f);
  float mismatch = attribute("user:tint", g);  /* a colour into a float */
  float wrongLength = attribute("user:pair", h);  /* float[2] into float[3] */
  float wrongKind = attribute("user:foo", c);  /* a float into a colour */
  Ci = color(missing + mismatch + wrongLength + wrongKind, f, g);
  Oi = color(h[0] + h[1] + h[2], comp(c, 0), option("user:nothere", f));
})");
  o.attributes = {value("user:foo", "float", {"3"}),
                  value("user:tint", "color", {"0.5", "0.25", "0.125"}),
                  value("user:pair", "float[2]", {"4", "5"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{0, 7, 8}));
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{6, 0.5f, 0}));
}

TEST_F(Queries, StandardAttributesAndOptions) {
  auto o = source(R"(
surface q() {
  float fmt[3] = {0, 0, 0}, sides = 0, rate = 0, aspect = 0, crop[4] = {0, 0, 0, 0};
  float ok = option("Format", fmt) + option("FrameAspectRatio", aspect) +
             option("CropWindow", crop) + attribute("Sides", sides) +
             attribute("ShadingRate", rate);
  Ci = color(fmt[0], fmt[1], fmt[2]);
  Oi = color(ok, sides * 10 + rate, aspect);
})",
                  5, 4);
  o.attributes = {value("ShadingRate", "float", {"2"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{5, 4, 1}));  // the 5 x 4 grid
  std::vector<float> oi = uniformResult(r, "Oi");
  EXPECT_EQ(oi[0], 5);
  EXPECT_EQ(oi[1], 2 * 10 + 2);  // Sides 2 by default, ShadingRate as given
  EXPECT_FLOAT_EQ(oi[2], 5.0f / 4.0f);
}

TEST_F(Queries, RendererInfo) {
  auto o = source(R"(
surface q() {
  string name = "", vs = "";
  float v[4] = {-1, -1, -1, -1};
  float a = rendererinfo("renderer", name), b = rendererinfo("version", v);
  float c = rendererinfo("versionstring", vs), d = rendererinfo("nonsense", name);
  Ci = color(a + 2 * b + 4 * c + 8 * d, name == "Tessera" ? 1 : 0, vs != "" ? 1 : 0);
  Oi = color(v[0], v[1], v[2] + v[3]);
})");
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{7, 1, 1}));
  // The project's version (CMake project(... VERSION 0.1.0)).
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{0, 1, 0}));
}

TEST_F(Queries, NameFromAUniformStringParameter) {
  auto o = source(R"(
surface q(string which = "user:a") {
  float x = -1;
  float found = attribute(which, x);
  Ci = color(found, x, 0);
})");
  o.attributes = {value("user:a", "float", {"1.5"}), value("user:b", "float", {"2.5"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{1, 1.5f, 0}));  // the default
  o.shader.params = {value("which", "string", {"user:b"})};
  r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{1, 2.5f, 0}));
}

TEST_F(Queries, NameFromAConstantLocalOrConcat) {
  auto o = source(R"(
surface q() {
  string n = "user:foo";
  float x = -1, y = -1;
  float a = attribute(n, x), b = attribute(concat("user:", "bar"), y);
  Ci = color(a + b, x, y);
})");
  o.attributes = {value("user:foo", "float", {"3"}), value("user:bar", "float", {"4"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{2, 3, 4}));
}

TEST_F(Queries, QueryInsideVaryingControlFlow) {
  // Only the points with s > 0.5 run the query: the others keep their value.
  auto o = source(R"(
surface q() {
  float x = -1;
  if (s > 0.5) attribute("user:foo", x);
  Ci = color(x, 0, 0);
})",
                  4, 1);
  o.attributes = {value("user:foo", "float", {"3"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  for (int x = 0; x < 4; ++x) EXPECT_EQ(r.at("Ci", x, 0, 0), x / 3.0f > 0.5f ? 3 : -1) << x;
}

TEST_F(Queries, LightsQueryTheShadedPrimitivesAttributes) {
  // A light's attribute() sees the state of the grid being shaded (the primitive), like the
  // surface's: Cl = intensity * user:lightscale.
  auto o = source(R"(
surface q() {
  Ci = 0;
  illuminance(P) { Ci += Cl; }
})");
  shade::ShaderRef light;
  light.source = R"(
light scaled(float intensity = 2) {
  float k = -1;
  attribute("user:lightscale", k);
  solar() { Cl = intensity * k; }
})";
  light.name = "scaled.sl";
  o.lights = {light};
  o.attributes = {value("user:lightscale", "float", {"0.25"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{0.5f, 0.5f, 0.5f}));
}

TEST_F(Queries, NameParameterThatIsAlsoCompared) {
  // `which` also reaches a string comparison (so the group may be specialised on it): the
  // query still follows the instance's value.
  auto o = source(R"(
surface q(string which = "user:a") {
  float x = -1;
  float found = attribute(which, x);
  Ci = color(found, x, which == "user:b" ? 1 : 0);
})");
  o.attributes = {value("user:a", "float", {"1.5"}), value("user:b", "float", {"2.5"})};
  o.shader.params = {value("which", "string", {"user:b"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{1, 2.5f, 1}));
}

TEST_F(Queries, OptionsGivenOnTheCommandLine) {
  auto o = source(R"(
surface q() {
  float clip[2] = {0, 0}, shutter[2] = {-1, -1}, quality = 0;
  string pass = "";
  float n = option("Clipping", clip) + option("Shutter", shutter) +
            option("user:quality", quality) + option("user:pass", pass);
  Ci = color(n, clip[0] + clip[1], quality);
  Oi = color(shutter[0], shutter[1], pass == "beauty" ? 1 : 0);
})");
  o.options = {value("Clipping", "float[2]", {"0.5", "100"}), value("user:quality", "float", {"3"}),
               value("user:pass", "string", {"beauty"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{4, 100.5f, 3}));
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{0, 0, 1}));  // Shutter 0 0 by default
}

std::string tempDir() {
  char tmpl[] = "/tmp/tessera_queries_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

TEST_F(Queries, TextureInfoOfFilesMadeWithMaketx) {
  std::string dir = tempDir();
  std::string cmd = "oiiotool --pattern constant:color=0.5,0.25,0.125 40x24 3 -d float -o " + dir +
                    "/base.exr && maketx " + dir + "/base.exr -o " + dir +
                    "/grid.tx && oiiotool --pattern constant:color=0.5 32x16 1 -d float -o " + dir +
                    "/z.exr && maketx --shadow " + dir + "/z.exr -o " + dir + "/shad.tx >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto o = source(R"(
surface q(string tex = "grid.tx") {
  float res[2] = {0, 0}, ch = 0, sres[2] = {0, 0}, sch = 0, m[2] = {-1, -1};
  string type = "", stype = "";
  float ok = textureinfo(tex, "resolution", res) + textureinfo(tex, "channels", ch) +
             textureinfo(tex, "type", type);
  float sok = textureinfo("shad.tx", "resolution", sres) + textureinfo("shad.tx", "type", stype);
  float missing = textureinfo("nothere.tx", "resolution", m);
  Ci = color(res[0], res[1], ch);
  Oi = color(ok * 10 + sok + missing, sres[0] * 100 + sres[1],
             (type == "texture" ? 1 : 0) + (stype == "shadow" ? 2 : 0));
})");
  o.textureDirs = {dir};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{40, 24, 3}));
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{32, 3216, 3}));
  EXPECT_NE(r.warnings.find("\"nothere.tx\" not found"), std::string::npos) << r.warnings;
  std::filesystem::remove_all(dir);
}

TEST_F(Queries, MatricesFromTheTextureHeaderAndFromAttributes) {
  // maketx --Mcamera / --Mscreen store world -> camera / screen; tessera-shade's current space
  // is world, so viewingmatrix is the matrix given: it moves (1, 1, 1) by (2, 3, 4).
  std::string dir = tempDir();
  std::string cmd = "oiiotool --pattern constant:color=0.5 32x16 1 -d float -o " + dir +
                    "/z.exr && maketx --shadow " + dir +
                    "/z.exr --Mcamera 1 0 0 0 0 1 0 0 0 0 1 0 2 3 4 1 "
                    "--Mscreen 2 0 0 0 0 2 0 0 0 0 1 0 0 0 0 1 -o " +
                    dir + "/shadm.tx >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto o = source(R"(
surface q() {
  matrix v = 0, p = 0, u = 0;
  float a = textureinfo("shadm.tx", "viewingmatrix", v);
  float b = textureinfo("shadm.tx", "projectionmatrix", p);
  float c = attribute("user:m", u);
  Ci = transform(v, point(1, 1, 1));
  Oi = color(transform(p, point(1, 1, 1))) + color(transform(u, point(0, 0, 0))) +
       (a + 2 * b + 4 * c) * 100;
})");
  o.textureDirs = {dir};
  o.attributes = {
      value("user:m", "matrix",
            {"1", "0", "0", "0", "0", "1", "0", "0", "0", "0", "1", "0", "5", "6", "7", "1"})};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(uniformResult(r, "Ci"), (std::vector<float>{3, 4, 5}));
  // (2, 2, 1) from the projection, (5, 6, 7) from the attribute, 700 for three found.
  EXPECT_EQ(uniformResult(r, "Oi"), (std::vector<float>{707, 708, 708}));
  std::filesystem::remove_all(dir);
}

}  // namespace
