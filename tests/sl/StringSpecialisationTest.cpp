// Instance specialisation on uniform string values (issue 3: strings never reach the GPU as
// text): string parameters that reach concat/format/match or a comparison are compile-time
// constants of the instance's kernel, string operations fold, and `if` on a folded condition
// keeps only the taken branch. Shaded through tessera_shade on lavapipe (validation on);
// expected strings are built here with snprintf / std::string.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "compiler/shade/Shade.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/sl/Shader.h"

using namespace tessera;
using tessera::vk::testing::GpuTest;

namespace {

shade::ShadeOptions source(const std::string& sl, int w = 4, int h = 3) {
  return shade::sourceOptions(sl, w, h, "strings.sl");
}

shade::ParamValue str(const std::string& name, const std::string& value) {
  shade::ParamValue p;
  p.name = name;
  p.type = sl::BaseType::String;
  p.strings = {value};
  return p;
}

std::unique_ptr<sl::CompiledShader> compile(const std::string& src,
                                            std::vector<sl::Diagnostic>* diagsOut = nullptr) {
  sl::CompileOptions co;
  co.buildSpirv = false;
  std::vector<sl::Diagnostic> diags;
  auto cs = sl::compileSource(src, "strings.sl", co, diags);
  if (diagsOut) *diagsOut = diags;
  return cs;
}

bool hasWarning(const std::vector<sl::Diagnostic>& d) {
  for (const auto& x : d)
    if (x.severity != sl::Diagnostic::Severity::Note) return true;
  return false;
}

// Ci everywhere on the grid must be `c`.
void expectUniformCi(const shade::ShadeResult& r, float c0, float c1, float c2) {
  ASSERT_TRUE(r.ok) << r.error;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      EXPECT_EQ(r.at("Ci", x, y, 0), c0) << x << "," << y;
      EXPECT_EQ(r.at("Ci", x, y, 1), c1) << x << "," << y;
      EXPECT_EQ(r.at("Ci", x, y, 2), c2) << x << "," << y;
    }
}

const char* kBranch = R"(surface s(string a = "x"; string b = "") {
  if (b != "") Ci = 1; else Ci = 0;
})";

}  // namespace

class Strings : public GpuTest {};

TEST_F(Strings, IfOnAStringParameterTakesTheInstancesBranch) {
  auto o = source(kBranch);
  expectUniformCi(shade::shade(ctx(), o), 0, 0, 0);  // b = "" (its default)
  o.shader.params = {str("b", "y")};
  expectUniformCi(shade::shade(ctx(), o), 1, 1, 1);
  o.shader.params = {str("b", "")};
  expectUniformCi(shade::shade(ctx(), o), 0, 0, 0);
}

TEST_F(Strings, FoldedBranchLeavesNoCodeForTheOtherSide) {
  auto cs = compile(R"(surface s(string b = "") {
    if (b != "") printf("taken\n"); else Ci = 0.5;
  })");
  ASSERT_TRUE(cs);
  sl::GroupDesc g;
  g.surface = cs.get();
  std::map<std::string, uint32_t> ids;
  auto intern = [&](const std::string& s) {
    auto [it, added] = ids.emplace(s, uint32_t(ids.size()));
    return it->second;
  };
  g.surfaceValues = sl::InstanceValues{};  // b = its default ""
  std::string notTaken = sl::linkGroup(g, intern);
  g.surfaceValues->strings["b"] = {"y"};
  std::string taken = sl::linkGroup(g, intern);
  g.surfaceValues.reset();  // unspecialised: both sides, decided at run time
  std::string runtime = sl::linkGroup(g, intern);
  ASSERT_FALSE(notTaken.empty());
  EXPECT_EQ(notTaken.find("tsl_printf_0("), std::string::npos);
  EXPECT_NE(taken.find("tsl_printf_0("), std::string::npos);
  EXPECT_EQ(taken.find("vec3(0.5)"), std::string::npos);
  EXPECT_NE(runtime.find("tsl_printf_0("), std::string::npos);
  EXPECT_NE(runtime.find("vec3(0.5)"), std::string::npos);
}

TEST_F(Strings, ConcatFeedsMatchAndComparison) {
  auto o = source(R"(surface s(string a = "x") {
    string c = concat(a, "_suffix");
    Ci = 0;
    if (c == "abc_suffix") Ci += color(1, 0, 0);
    if (match("^ab+c_s", c) != 0) Ci += color(0, 1, 0);
    if (match("^x_", c) != 0) Ci += color(0, 0, 1);
  })");
  expectUniformCi(shade::shade(ctx(), o), 0, 0, 1);  // "x_suffix"
  o.shader.params = {str("a", "abc")};
  expectUniformCi(shade::shade(ctx(), o), 1, 1, 0);  // "abc_suffix"
  o.shader.params = {str("a", "abbbc")};
  expectUniformCi(shade::shade(ctx(), o), 0, 1, 0);
}

TEST_F(Strings, FormatComparedToTheExpectedString) {
  auto o = source(R"(surface s(string a = "base"; float frame = 7) {
    Ci = 0;
    if (format("%s.%d", a, 3) == "EXPECT3") Ci += color(1, 0, 0);
    if (format("%s.%04d.tx", a, frame) == "EXPECTF") Ci += color(0, 1, 0);
  })");
  for (auto [a, frame] : {std::pair<std::string, int>{"base", 7}, {"tex/dust", 123}}) {
    char e3[64], ef[64];
    std::snprintf(e3, sizeof e3, "%s.%d", a.c_str(), 3);
    std::snprintf(ef, sizeof ef, "%s.%04d.tx", a.c_str(), frame);
    auto oo = o;
    std::string& src = oo.shader.source;
    src.replace(src.find("EXPECT3"), 7, e3);
    src.replace(src.find("EXPECTF"), 7, ef);
    shade::ParamValue f;
    f.name = "frame";
    f.floats = {float(frame)};
    oo.shader.params = {str("a", a), f};
    expectUniformCi(shade::shade(ctx(), oo), 1, 1, 0);
    oo.shader.params = {str("a", a + "z"), f};  // another instance: no match
    expectUniformCi(shade::shade(ctx(), oo), 0, 0, 0);
  }
}

TEST_F(Strings, PrintfOfAConcatResultPrintsItsText) {
  auto o = source(R"(surface s(string a = "x"; string texname = "t.tx") {
    string full = concat("maps/", a, "_", texname);
    printf("[%s]\n", full);
  })",
                  2, 1);
  o.shader.params = {str("a", "wood"), str("texname", "grain.tx")};
  auto r = shade::shade(ctx(), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.printed, "[maps/wood_grain.tx]\n[maps/wood_grain.tx]\n");
}

TEST(StringSpecialisation, OnlyParametersReachingStringOperationsAreSpecialised) {
  auto cs = compile(R"(surface s(string slidename = ""; string tex = "a.tx";
                                 string base = "b"; float frame = 1; float Kd = 1;
                                 string space = "world"; string shown = "x") {
    if (slidename != "") Ci = texture(slidename, s, t);
    Ci += Kd * texture(tex, s, t);
    string name = format("%s.%04d", base, frame);
    Ci += texture(name, s, t);
    point p = transform(space, P);
    printf("%s\n", shown);
  })");
  ASSERT_TRUE(cs);
  std::map<std::string, bool> want = {{"slidename", true}, {"tex", false}, {"base", true},
                                      {"frame", true},     {"Kd", false},  {"space", false},
                                      {"shown", false}};
  for (const auto& p : cs->params) EXPECT_EQ(p.specialised, want.at(p.name)) << p.name;

  // .tso keeps the flag; a version-1 file (before the flag) is read with it recomputed.
  auto dir = std::filesystem::temp_directory_path() / "tessera_strings_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / "s.tso").string(), err;
  ASSERT_TRUE(sl::writeCompiledShader(*cs, path, &err)) << err;
  auto back = sl::readCompiledShader(path, &err);
  ASSERT_TRUE(back) << err;
  for (const auto& p : back->params) EXPECT_EQ(p.specialised, want.at(p.name)) << p.name;
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  uint32_t v1 = 1;
  bytes.replace(4, 4, reinterpret_cast<const char*>(&v1), 4);
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  back = sl::readCompiledShader(path, &err);
  ASSERT_TRUE(back) << err;
  for (const auto& p : back->params) EXPECT_EQ(p.specialised, want.at(p.name)) << p.name;
  uint32_t v9 = 9;
  bytes.replace(4, 4, reinterpret_cast<const char*>(&v9), 4);
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  EXPECT_FALSE(sl::readCompiledShader(path, &err));
  EXPECT_NE(err.find("another version of tslc"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

TEST(StringSpecialisation, StringOperationsOnParametersCompileWithoutWarnings) {
  std::vector<sl::Diagnostic> d;
  auto cs = compile(R"(surface s(string a = "x"; float n = 2) {
    string c = concat(a, "_y");
    string f = format("%s%g", c, n);
    if (match("x", f) != 0 && c != "q") Ci = 1;
  })",
                    &d);
  ASSERT_TRUE(cs) << sl::formatDiagnostics(d);
  EXPECT_FALSE(hasWarning(d)) << sl::formatDiagnostics(d);
}

TEST(StringSpecialisation, StringOperationThatVariesPerPointIsAnError) {
  std::vector<sl::Diagnostic> d;
  auto cs = compile(R"(surface s() {
    string x = "a";
    if (u > 0.5) x = "b";
    string y = concat(x, "c");
  })",
                    &d);
  EXPECT_FALSE(cs);
  std::string all = sl::formatDiagnostics(d);
  EXPECT_NE(all.find("strings.sl:4:"), std::string::npos) << all;
  EXPECT_NE(all.find("concat() of values that vary per point"), std::string::npos) << all;
}

TEST(StringSpecialisation, FunctionParametersCannotBeResolvedAndSaySo) {
  std::vector<sl::Diagnostic> d;
  auto cs = compile(R"(
    string suffixed(string a) { return concat(a, "_s"); }
    surface s(string p = "x") { printf("%s\n", suffixed(p)); })",
                    &d);
  ASSERT_TRUE(cs) << sl::formatDiagnostics(d);
  std::string all = sl::formatDiagnostics(d);
  EXPECT_NE(all.find("strings.sl:2:"), std::string::npos) << all;
  EXPECT_NE(all.find("not known when the shading group is linked"), std::string::npos) << all;
}
