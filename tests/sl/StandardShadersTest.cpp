// The standard shaders of RISpec 3.2 appendix A compile, link into groups and pass spirv-val.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "compiler/spirv/GlslToSpirv.h"
#include "tessera/sl/Shader.h"

using namespace tessera::sl;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<CompiledShader> compileStandard(const std::string& name) {
  std::vector<Diagnostic> diags;
  CompileOptions o;
  auto s = compileFile(std::string(TESSERA_SOURCE_DIR) + "/shaders/" + name + ".sl", o, diags);
  EXPECT_TRUE(s) << name << ":\n" << formatDiagnostics(diags);
  return s;
}

// A shader given as source, checked without SPIR-V of its own (the tests link it into groups).
std::unique_ptr<CompiledShader> compileInline(const std::string& source, const std::string& file) {
  std::vector<Diagnostic> diags;
  CompileOptions o;
  o.buildSpirv = false;
  auto s = compileSource(source, file, o, diags);
  EXPECT_TRUE(s) << file << ":\n" << formatDiagnostics(diags);
  return s;
}

struct Interner {
  std::map<std::string, uint32_t> ids;
  uint32_t operator()(const std::string& s) {
    auto it = ids.find(s);
    if (it != ids.end()) return it->second;
    uint32_t id = uint32_t(ids.size()) + 7;  // not the standalone compile's numbering
    ids[s] = id;
    return id;
  }
};

void expectValidGroup(const GroupDesc& g) {
  Interner in;
  std::string glsl = linkGroup(g, std::ref(in));
  ASSERT_FALSE(glsl.empty());
  tessera::spirv::GlslOptions go;
  go.useCache = false;
  auto r = tessera::spirv::compileCompute(glsl, go);
  ASSERT_TRUE(r.ok) << r.log;
  EXPECT_EQ(tessera::spirv::validate(r.spirv), "");
}

}  // namespace

TEST(StandardShaders, EachCompilesToValidSpirv) {
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(std::string(TESSERA_SOURCE_DIR) + "/shaders"))
    if (e.path().extension() == ".sl") names.push_back(e.path().stem().string());
  ASSERT_GE(names.size(), 11u);
  for (auto& n : names) {
    auto s = compileStandard(n);
    if (!s) continue;
    EXPECT_EQ(s->name, n);
    ASSERT_FALSE(s->spirv.empty()) << n;
    EXPECT_EQ(tessera::spirv::validate(s->spirv), "") << n;
  }
}

TEST(StandardShaders, KindsAndParameters) {
  auto plastic = compileStandard("plastic");
  ASSERT_TRUE(plastic);
  EXPECT_EQ(plastic->kind, ShaderKind::Surface);
  ASSERT_EQ(plastic->params.size(), 5u);
  const ParamInfo* ks = plastic->param("Ks");
  ASSERT_TRUE(ks);
  EXPECT_EQ(ks->type, BaseType::Float);
  EXPECT_FALSE(ks->varying);
  EXPECT_TRUE(ks->defaultIsConstant);
  ASSERT_EQ(ks->defaultFloats.size(), 1u);
  EXPECT_FLOAT_EQ(ks->defaultFloats[0], 0.5f);
  const ParamInfo* sc = plastic->param("specularcolor");
  ASSERT_TRUE(sc);
  EXPECT_EQ(sc->type, BaseType::Color);
  EXPECT_EQ(sc->words, 3u);
  EXPECT_EQ(sc->defaultFloats, (std::vector<float>{1, 1, 1}));
  // Header word 0 + one header word per parameter, then the inline values in order.
  EXPECT_EQ(ks->valueOffset, 1u + 5u);
  EXPECT_EQ(sc->valueOffset, 1u + 5u + 4u);
  EXPECT_EQ(plastic->paramBlockWords, 1u + 5u + 4u + 3u);

  auto spot = compileStandard("spotlight");
  ASSERT_TRUE(spot);
  EXPECT_EQ(spot->kind, ShaderKind::Light);
  EXPECT_TRUE(spot->isNonAmbientLight);
  const ParamInfo* from = spot->param("from");
  ASSERT_TRUE(from);
  EXPECT_FALSE(from->defaultIsConstant);  // point "shader" (0,0,0): evaluated on the GPU
  EXPECT_EQ(from->defaultText, "point \"shader\" (0, 0, 0)");
  auto amb = compileStandard("ambientlight");
  ASSERT_TRUE(amb);
  EXPECT_FALSE(amb->isNonAmbientLight);
  auto bumpy = compileStandard("bumpy");
  ASSERT_TRUE(bumpy);
  EXPECT_EQ(bumpy->kind, ShaderKind::Displacement);
  EXPECT_TRUE(bumpy->usesDerivatives);
  const ParamInfo* tn = bumpy->param("texturename");
  ASSERT_TRUE(tn);
  EXPECT_EQ(tn->type, BaseType::String);
  EXPECT_EQ(tn->defaultStrings, (std::vector<std::string>{""}));
}

TEST(StandardShaders, GroupsLinkAndValidate) {
  auto plastic = compileStandard("plastic"), matte = compileStandard("matte");
  auto amb = compileStandard("ambientlight"), dist = compileStandard("distantlight");
  auto point = compileStandard("pointlight"), spot = compileStandard("spotlight");
  auto bumpy = compileStandard("bumpy"), fog = compileStandard("fog");
  auto shiny = compileStandard("shinymetal");
  ASSERT_TRUE(plastic && matte && amb && dist && point && spot && bumpy && fog && shiny);
  GroupDesc g;
  g.surface = plastic.get();
  g.lights = {amb.get(), dist.get(), point.get(), spot.get()};
  expectValidGroup(g);
  GroupDesc g2;
  g2.displacement = bumpy.get();
  g2.surface = shiny.get();
  g2.atmosphere = fog.get();
  g2.lights = {dist.get()};
  expectValidGroup(g2);
  GroupDesc g3;
  g3.surface = matte.get();
  expectValidGroup(g3);  // no lights at all
}

// A group's kernel loads from the point block only the optional globals its code reads
// (GroupQueries::globalsRead): the dicer leaves the other rows unwritten.
TEST(StandardShaders, GroupsReadOnlyTheOptionalGlobalsTheirCodeUses) {
  auto plastic = compileStandard("plastic"), dist = compileStandard("distantlight");
  ASSERT_TRUE(plastic && dist);
  auto uvs = compileInline("surface uvs() { Ci = color(u, t, length(dPdu)); }", "uvs.sl");
  // A derivative divides by du: the library function that does reads g_du, not the shader.
  auto deriv = compileInline("surface deriv() { Ci = Du(s); }", "deriv.sl");
  ASSERT_TRUE(uvs && deriv);
  auto read = [&](const CompiledShader* surface, std::string* glsl) {
    GroupDesc g;
    g.surface = surface;
    g.lights = {dist.get()};
    Interner in;
    GroupQueries q;
    *glsl = linkGroup(g, std::ref(in), &q);
    EXPECT_FALSE(glsl->empty());
    return q.globalsRead;
  };
  std::string glsl;
  EXPECT_EQ(read(plastic.get(), &glsl), 0u);
  for (const char* row : {"TSL_ROW_DPDU", "TSL_ROW_DPDV", "TSL_ROW_U", "TSL_ROW_V", "TSL_ROW_DU",
                          "TSL_ROW_DV", "TSL_ROW_S", "TSL_ROW_T"})
    EXPECT_EQ(glsl.find(std::string("(") + row + ")"), std::string::npos) << row;
  EXPECT_NE(glsl.find("tsl_rv(TSL_ROW_P)"), std::string::npos);
  expectValidGroup([&] {
    GroupDesc g;
    g.surface = plastic.get();
    return g;
  }());
  const uint32_t derivative = read(deriv.get(), &glsl);
  EXPECT_EQ(derivative & (TSL_GLOBAL_S | TSL_GLOBAL_DU), uint32_t(TSL_GLOBAL_S | TSL_GLOBAL_DU));
  EXPECT_EQ(derivative & TSL_GLOBAL_T, 0u);
  EXPECT_EQ(read(uvs.get(), &glsl), uint32_t(TSL_GLOBAL_U | TSL_GLOBAL_T | TSL_GLOBAL_DPDU));
  EXPECT_NE(glsl.find("g_t = tsl_rf(TSL_ROW_T);"), std::string::npos);
  EXPECT_EQ(glsl.find("g_s = tsl_rf(TSL_ROW_S);"), std::string::npos);
}

// The kernel writes P back only where a member assigns it (directly or through an output
// argument): otherwise its row already holds it. N is written unless the caller turns it off
// (the renderer reads nothing but P, Ci and Oi after shading).
TEST(StandardShaders, GroupsWriteBackOnlyTheGlobalsThatChange) {
  auto plastic = compileStandard("plastic"), dist = compileStandard("distantlight");
  ASSERT_TRUE(plastic && dist);
  auto moves = compileInline("surface moves() { P += 0.1 * normalize(N); Ci = Cs; }", "moves.sl");
  auto viaOutput = compileInline(
      "void nudge(output point q) { q += vector(0, 0, 1); }\n"
      "surface viaoutput() { nudge(P); Ci = Cs; }",
      "viaoutput.sl");
  auto bumps = compileInline(
      "displacement bumps() { P += 0.1 * normalize(N); N = calculatenormal(P); }", "bumps.sl");
  ASSERT_TRUE(moves && viaOutput && bumps);
  auto link = [&](const CompiledShader* displacement, const CompiledShader* surface,
                  bool writeNormals) {
    GroupDesc g;
    g.displacement = displacement;
    g.surface = surface;
    g.lights = {dist.get()};
    g.writeNormals = writeNormals;
    Interner in;
    std::string glsl = linkGroup(g, std::ref(in));
    EXPECT_FALSE(glsl.empty());
    return glsl;
  };
  const std::string writesP = "tsl_wv(TSL_ROW_P, g_P);", writesN = "tsl_wv(TSL_ROW_N, g_N);";
  std::string glsl = link(nullptr, plastic.get(), true);
  EXPECT_EQ(glsl.find(writesP), std::string::npos);
  EXPECT_NE(glsl.find(writesN), std::string::npos);
  EXPECT_NE(glsl.find("tsl_wv(TSL_ROW_CI, g_Ci);"), std::string::npos);
  EXPECT_NE(glsl.find("tsl_wv(TSL_ROW_OI, g_Oi);"), std::string::npos);
  glsl = link(nullptr, plastic.get(), false);
  EXPECT_EQ(glsl.find(writesN), std::string::npos);
  EXPECT_NE(link(nullptr, moves.get(), false).find(writesP), std::string::npos);
  EXPECT_NE(link(nullptr, viaOutput.get(), false).find(writesP), std::string::npos);
  EXPECT_NE(link(bumps.get(), plastic.get(), false).find(writesP), std::string::npos);
  expectValidGroup([&] {
    GroupDesc g;
    g.surface = plastic.get();
    g.writeNormals = false;
    return g;
  }());
}

TEST(StandardShaders, TsoRoundTrip) {
  auto spot = compileStandard("spotlight");
  ASSERT_TRUE(spot);
  std::string path = (fs::temp_directory_path() / "tessera_sl_test_spot.tso").string();
  std::string err;
  ASSERT_TRUE(writeCompiledShader(*spot, path, &err)) << err;
  auto back = readCompiledShader(path, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->name, "spotlight");
  EXPECT_EQ(back->kind, ShaderKind::Light);
  EXPECT_EQ(back->spirv, spot->spirv);
  EXPECT_EQ(back->preprocessedSource, spot->preprocessedSource);
  EXPECT_EQ(back->paramBlockWords, spot->paramBlockWords);
  ASSERT_EQ(back->params.size(), spot->params.size());
  for (size_t i = 0; i < back->params.size(); ++i) {
    EXPECT_EQ(back->params[i].name, spot->params[i].name);
    EXPECT_EQ(back->params[i].valueOffset, spot->params[i].valueOffset);
    EXPECT_EQ(back->params[i].defaultFloats, spot->params[i].defaultFloats);
    EXPECT_EQ(back->params[i].defaultText, spot->params[i].defaultText);
  }
  EXPECT_TRUE(back->isNonAmbientLight);
  // A damaged file is refused with a message, not a crash.
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_TRUE(f);
    std::fseek(f, 0, SEEK_END);
    long n = std::ftell(f);
    std::fclose(f);
    fs::resize_file(path, size_t(n / 2));
  }
  EXPECT_FALSE(readCompiledShader(path, &err));
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  fs::remove(path);
}
