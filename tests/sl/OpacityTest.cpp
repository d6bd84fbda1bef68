// CompiledShader::opacityIsOs: the frame loop treats a surface as opaque before shading it
// (and skips what a closed surface's front hides) only when no code path can change Oi from Os.
#include <gtest/gtest.h>

#include <filesystem>

#include "tessera/sl/Shader.h"

using namespace tessera::sl;
namespace fs = std::filesystem;

namespace {

bool opacityIsOs(const std::string& src) {
  CompileOptions o;
  o.buildSpirv = false;
  std::vector<Diagnostic> diags;
  auto s = compileSource(src, "opacity.sl", o, diags);
  EXPECT_TRUE(s) << formatDiagnostics(diags);
  return s && s->opacityIsOs;
}

TEST(Opacity, OsCopiedOrUntouchedIsProven) {
  EXPECT_TRUE(opacityIsOs("surface s() { Oi = Os; Ci = Os * Cs; }"));
  EXPECT_TRUE(opacityIsOs("surface s() { Ci = Cs * (color 1 - Oi); }"));
  EXPECT_TRUE(opacityIsOs("volume v(float d = 1) { Ci = mix(Ci, color 0, d); }"));
}

TEST(Opacity, AnyOtherWriteIsNot) {
  EXPECT_FALSE(opacityIsOs("surface s() { Oi = Os * 0.5; }"));
  EXPECT_FALSE(opacityIsOs("surface s() { Oi = Os; Oi *= 0.5; }"));
  EXPECT_FALSE(opacityIsOs("surface s() { if (s > 0.5) Oi = 0; }"));
  EXPECT_FALSE(opacityIsOs("surface s() { setcomp(Oi, 0, 0.5); }"));
  EXPECT_FALSE(opacityIsOs("void f(output color c) { c = 0; }\nsurface s() { f(Oi); }"));
  EXPECT_FALSE(
      opacityIsOs("surface s() { void g() { extern color Oi; Oi = color 0.5; } Oi = Os; g(); }"));
  EXPECT_FALSE(opacityIsOs("volume v() { Oi = mix(Oi, color 1, 0.5); }"));
}

TEST(Opacity, StandardOpaqueShadersAndTsoRoundTrip) {
  CompileOptions o;
  o.buildSpirv = false;
  for (const char* name : {"plastic", "matte", "metal", "constant"}) {
    std::vector<Diagnostic> diags;
    auto s = compileFile(std::string(TESSERA_SOURCE_DIR) + "/shaders/" + name + ".sl", o, diags);
    ASSERT_TRUE(s) << formatDiagnostics(diags);
    EXPECT_TRUE(s->opacityIsOs) << name;
    fs::path tso = fs::temp_directory_path() / (std::string("opacity_") + name + ".tso");
    std::string err;
    ASSERT_TRUE(writeCompiledShader(*s, tso.string(), &err)) << err;
    auto back = readCompiledShader(tso.string(), &err);
    ASSERT_TRUE(back) << err;
    EXPECT_TRUE(back->opacityIsOs) << name;
    fs::remove(tso);
  }
}

}  // namespace
