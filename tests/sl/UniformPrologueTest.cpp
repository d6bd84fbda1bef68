// Uniform expressions computed once per grid (issue 3, code generation): a specialised
// shader's uniform locals and costly uniform sub-expressions move to the kernel's uniform
// prologue (shading_abi.h), computed per grid (a light's: per light instance), and every point
// reads them back. Checked two ways: the linked GLSL (what moved, what must stay per point) and
// shading on lavapipe through tessera_shade (values against C++ arithmetic here, and equal to
// the kernel that computes everything per point).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "compiler/shade/Shade.h"
#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/sl/Shader.h"

using namespace tessera;
using tessera::vk::testing::GpuTest;

namespace {

std::unique_ptr<sl::CompiledShader> compile(const std::string& src) {
  sl::CompileOptions co;
  co.buildSpirv = false;
  std::vector<sl::Diagnostic> diags;
  auto cs = sl::compileSource(src, "uniforms.sl", co, diags);
  EXPECT_TRUE(cs) << sl::formatDiagnostics(diags);
  return cs;
}

struct Linked {
  std::string glsl;
  sl::GroupUniforms uniforms;
  // The text of GLSL function `name` (from its signature to the closing brace at column 0).
  std::string function(const std::string& name) const {
    size_t at = glsl.find(" " + name + "(uint tsl_pb) {");
    if (at == std::string::npos) return "";
    size_t end = glsl.find("\n}\n", at);
    return glsl.substr(at, end == std::string::npos ? std::string::npos : end - at);
  }
};

uint32_t internId(const std::string& s) {
  return uint32_t(std::hash<std::string>()(s) & 0xffff);
}

Linked link(const sl::CompiledShader* surface, const std::vector<const sl::CompiledShader*>& lights,
            bool specialised, bool hoist = true) {
  sl::GroupDesc g;
  g.surface = surface;
  g.lights = lights;
  g.hoistUniforms = hoist;
  if (specialised) {
    g.surfaceValues = sl::InstanceValues{};
    for (size_t i = 0; i < lights.size(); ++i) g.lightValues.push_back(sl::InstanceValues{});
  }
  sl::GroupQueries q;
  Linked out;
  out.glsl = sl::linkGroup(g, internId, &q);
  EXPECT_FALSE(out.glsl.empty());
  out.uniforms = q.uniforms;
  return out;
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// Uniform locals of parameters (a float, a vector through normalize, a matrix-free space
// transform) and a costly uniform sub-expression inside a varying one.
const char* kSurface = R"(surface uni(float a = 0.3; float b = 2) {
  uniform float ca = cos(a) * pow(b, 1.5);
  uniform vector ax = normalize(vector(1, b, a));
  uniform point q = transform("shader", point(a, b, 1));
  Ci = color(ca * s, ycomp(ax) * t + sin(b + 1), comp(q, 1) * 0.1 + exp(-a) * s);
})";

}  // namespace

TEST(UniformPrologue, UniformLocalsAndCallsMoveToThePrologue) {
  auto s = compile(kSurface);
  ASSERT_TRUE(s);
  Linked l = link(s.get(), {}, true);
  std::string body = l.function("s_main"), prologue = l.function("s_main_uniforms");
  ASSERT_FALSE(body.empty()) << l.glsl;
  ASSERT_FALSE(prologue.empty()) << l.glsl;
  // The locals ca (1 word), ax (3), q (3); the sub-expressions ycomp(ax), sin(b + 1),
  // comp(q, 1) * 0.1 and exp(-a) (1 each).
  EXPECT_EQ(l.uniforms.gridWords, 11u) << l.glsl;
  EXPECT_EQ(l.uniforms.lightWords, 0u);
  for (const char* f : {"cos(", "pow(", "normalize(", "sin(", "exp("}) {
    EXPECT_EQ(count(body, f), 0u) << f << " is still computed per point:\n" << body;
    EXPECT_GE(count(prologue, f), 1u) << f << " missing from the prologue:\n" << prologue;
  }
  EXPECT_NE(l.glsl.find("if (tsl_pc.prologue != 0u)"), std::string::npos);
}

// The renderer's split kernels (linkGroupSpirv with a prologue module): the prologue is a
// kernel of its own and the shading kernel goes without it; a group without uniform values
// gets one kernel, the same as the four-argument form's. (tessera_shade dispatches the split
// kernels, so the GPU tests below check their values.)
TEST(UniformPrologue, TheRenderersPrologueIsAKernelOfItsOwn) {
  auto s = compile(kSurface);
  ASSERT_TRUE(s);
  for (bool specialised : {true, false}) {
    sl::GroupDesc g;
    g.surface = s.get();
    if (specialised) g.surfaceValues = sl::InstanceValues{};
    sl::GroupQueries q;
    std::string error;
    std::vector<uint32_t> prologue;
    std::vector<uint32_t> shading = sl::linkGroupSpirv(g, internId, &error, &q, &prologue);
    std::vector<uint32_t> combined = sl::linkGroupSpirv(g, internId, &error, &q);
    ASSERT_FALSE(shading.empty()) << error;
    EXPECT_EQ(tessera::spirv::validate(shading), "");
    if (!specialised) {
      EXPECT_TRUE(prologue.empty());
      EXPECT_EQ(shading, combined);
      continue;
    }
    ASSERT_FALSE(prologue.empty());
    EXPECT_EQ(tessera::spirv::validate(prologue), "");
    // Each is smaller than the kernel that carries both.
    EXPECT_LT(shading.size(), combined.size());
    EXPECT_LT(prologue.size(), combined.size());
  }
}

TEST(UniformPrologue, WhatVariesOrIsWrittenStaysPerPoint) {
  auto s = compile(R"(surface keep(float a = 0.3; varying float v = 0) {
  uniform float twice = cos(a);     /* cos(a) moves, the local stays: */
  twice += 1;                       /* assigned again, not a single definition */
  float lanes = sin(s);             /* varying */
  float r = sqrt(random());         /* random() differs per point */
  float fromRow = tan(v);           /* varying parameter */
  Ci = color(twice, lanes + r, fromRow);
})");
  ASSERT_TRUE(s);
  Linked l = link(s.get(), {}, true);
  std::string body = l.function("s_main");
  for (const char* f : {"sin(", "sqrt(", "tan("})
    EXPECT_GE(count(body, f), 1u) << f << " left the per-point body:\n" << body;
  EXPECT_EQ(l.uniforms.gridWords, 1u) << l.function("s_main_uniforms");  // cos(a) only
  EXPECT_EQ(count(body, "cos("), 0u) << body;
  EXPECT_NE(body.find("s_v1_twice += 1.0"), std::string::npos) << body;
}

TEST(UniformPrologue, OnlySpecialisedGroupsAndOnlyWhenAsked) {
  auto s = compile(kSurface);
  ASSERT_TRUE(s);
  for (auto [specialised, hoist] : {std::pair{false, true}, std::pair{true, false}}) {
    Linked l = link(s.get(), {}, specialised, hoist);
    EXPECT_FALSE(l.uniforms.any());
    EXPECT_EQ(l.glsl.find("tsl_uniforms"), std::string::npos);
    EXPECT_GE(count(l.function("s_main"), "cos("), 1u);
  }
}

TEST(UniformPrologue, ALightsUniformsArePerLightInstance) {
  auto surface = compile(R"(surface lit() {
  color c = 0;
  illuminance(P) { c += Cl; }
  Ci = c;
})");
  auto light = compile(R"(light ul(float intensity = 1; float angle = 0) {
  uniform float k = intensity * cos(angle);
  uniform color tint = color(k, sqrt(k), 0.25);
  illuminate(point "shader" (0, 0, 0)) { Cl = tint; }
})");
  ASSERT_TRUE(surface && light);
  Linked l = link(surface.get(), {light.get()}, true);
  EXPECT_EQ(l.uniforms.gridWords, 0u);
  // The "shader" matrix (1 word), the parameters intensity and angle (1 each), k (1), tint (3),
  // the illuminate() position point "shader" (0, 0, 0) (3).
  EXPECT_EQ(l.uniforms.lightWords, 10u) << l.glsl;
  std::string body = l.function("l0_main");
  EXPECT_EQ(count(body, "cos("), 0u) << body;
  EXPECT_EQ(count(body, "sqrt("), 0u) << body;
  // The light's code reads neither its parameter block nor its slot: its caller copies the
  // slot into its globals (l0_main_load for a list read per grid).
  EXPECT_EQ(body.find("tsl_params"), std::string::npos) << body;
  EXPECT_EQ(body.find("tsl_uniforms"), std::string::npos) << body;
  EXPECT_NE(l.glsl.find("void l0_main_load(uint tsl_ub)"), std::string::npos);
}

class UniformPrologueGpu : public GpuTest {};

TEST_F(UniformPrologueGpu, AReassignedLocalKeepsItsPerPointUpdates) {
  auto o = shade::sourceOptions(R"(surface keep(float a = 0.3) {
  uniform float twice = cos(a);
  twice += 1;
  uniform float n = 0;
  for (n = 0; n < 3; n += 1) twice *= 1.5;   /* a uniform loop over a reassigned local */
  Ci = color(twice, sin(a) * s, 0);
})",
                                20, 17, "keep.sl");
  o.shader.params = {{"a", sl::BaseType::Float, 0, {0.9f}, {}}};
  shade::ShadeResult r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  const double want = (std::cos(0.9) + 1) * 1.5 * 1.5 * 1.5;
  for (int y = 0; y < r.height; y += 4)
    for (int x = 0; x < r.width; x += 3) {
      EXPECT_NEAR(r.at("Ci", x, y, 0), want, 1e-5) << x << "," << y;
      EXPECT_NEAR(r.at("Ci", x, y, 1), std::sin(0.9) * x / 19.0, 1e-5) << x << "," << y;
    }
}

TEST_F(UniformPrologueGpu, ValuesMatchTheArithmeticAndThePerPointKernel) {
  // 40 x 20 points: three 16 x 16 grids across, two down (six grids, each its own slot).
  const int W = 40, H = 20;
  auto o = shade::sourceOptions(kSurface, W, H, "uniforms.sl");
  const float a = 0.7f, b = 3.0f;
  shade::ParamValue pa{"a", sl::BaseType::Float, 0, {a}, {}};
  shade::ParamValue pb{"b", sl::BaseType::Float, 0, {b}, {}};
  o.shader.params = {pa, pb};
  shade::ShadeResult hoisted = shade::shade(ctx(), o);
  ASSERT_TRUE(hoisted.ok) << hoisted.error;
  o.hoistUniforms = false;
  shade::ShadeResult perPoint = shade::shade(ctx(), o);
  ASSERT_TRUE(perPoint.ok) << perPoint.error;

  const double ca = std::cos(double(a)) * std::pow(double(b), 1.5);
  const double len = std::sqrt(1.0 + b * b + a * a), ay = b / len;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double s = double(x) / (W - 1), t = double(y) / (H - 1);
      // "shader" space is "current" in tessera-shade: q = (a, b, 1).
      double want[3] = {ca * s, ay * t + std::sin(b + 1.0), b * 0.1 + std::exp(-double(a)) * s};
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(hoisted.at("Ci", x, y, c), want[c], 2e-5 * (1 + std::fabs(want[c])))
            << x << "," << y << " channel " << c;
        EXPECT_EQ(hoisted.at("Ci", x, y, c), perPoint.at("Ci", x, y, c))
            << x << "," << y << " channel " << c;
      }
    }
}

TEST(UniformPrologue, AFixedLightListIsReadOnceAtTheTopOfTheKernel) {
  auto surface = compile("surface d() { Ci = diffuse(N); }");
  auto light = compile(R"(light pl(float intensity = 1; point from = point "shader" (0, 0, 0)) {
  illuminate(from) { Cl = intensity / (L . L); }
})");
  ASSERT_TRUE(surface && light);
  sl::GroupDesc g;
  g.surface = surface.get();
  g.lights = {light.get()};
  g.surfaceValues = sl::InstanceValues{};
  g.lightValues = {sl::InstanceValues{}};
  g.fixedLights = std::vector<sl::GroupDesc::FixedLight>{{3, 0}, {1, 0}};
  sl::GroupQueries q;
  std::string glsl = sl::linkGroup(g, internId, &q);
  ASSERT_FALSE(glsl.empty());
  // Constant loop over the list; each light's record and slot words read before any control
  // flow of main(); the per-grid list is not read.
  EXPECT_NE(glsl.find("const uint tsl_fixedLights[2u] = uint[2u](3u, 1u);"), std::string::npos);
  EXPECT_NE(glsl.find("uint tsl_lightCount() { return 2u; }"), std::string::npos);
  EXPECT_EQ(glsl.find("tsl_grid.lightList"), std::string::npos);
  size_t main = glsl.find("void main() {");
  size_t firstIf = glsl.find("  if (", main);
  for (const char* w : {"tsl_flr0 = tsl_lights[3u];", "tsl_flr1 = tsl_lights[1u];",
                        "tsl_fw0_0 = tsl_uniforms[", "tsl_fw1_4 = tsl_uniforms["}) {
    size_t at = glsl.find(w, main);
    EXPECT_NE(at, std::string::npos) << w;
    EXPECT_LT(at, firstIf) << w;
  }
  EXPECT_EQ(q.uniforms.lightWords, 5u);  // matrix, intensity, from
}

TEST_F(UniformPrologueGpu, EachLightInstanceGetsItsOwnValues) {
  const char* surface = R"(surface lit() {
  color c = 0;
  illuminance(P) { c += Cl; }
  Ci = c;
})";
  const char* light = R"(light ul(float intensity = 1; float angle = 0) {
  uniform float k = intensity * cos(angle);
  illuminate(point "shader" (0, 0, 0)) { Cl = color(k, sqrt(k), 0.25); }
})";
  auto o = shade::sourceOptions(surface, 20, 18, "lit.sl");
  const float in[3] = {0.5f, 0.8f, 0.3f}, an[3] = {0.2f, 1.1f, 0.0f};
  double want[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    shade::ShaderRef l;
    l.source = light;
    l.name = "ul.sl";
    l.params = {{"intensity", sl::BaseType::Float, 0, {in[i]}, {}},
                {"angle", sl::BaseType::Float, 0, {an[i]}, {}}};
    o.lights.push_back(l);
    double k = double(in[i]) * std::cos(double(an[i]));
    want[0] += k;
    want[1] += std::sqrt(k);
    want[2] += 0.25;
  }
  for (bool fixed : {true, false}) {
    // The list fixed at link time (slots read at the top of the kernel), and read per grid
    // (slots read by each call).
    o.fixedLightList = fixed;
    shade::ShadeResult r = shade::shade(ctx(), o);
    ASSERT_TRUE(r.ok) << r.error;
    for (int y = 0; y < r.height; y += 5)
      for (int x = 0; x < r.width; x += 3)
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(r.at("Ci", x, y, c), want[c], 1e-5)
              << x << "," << y << " channel " << c << (fixed ? " fixed" : " per grid");
  }
}
