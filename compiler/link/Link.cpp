// The compiler's public API (tessera/sl/Shader.h): compile, link a group, .tso files.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "compiler/codegen/Codegen.h"
#include "compiler/frontend/Lexer.h"
#include "compiler/frontend/Parser.h"
#include "compiler/frontend/Sema.h"
#include "compiler/link/Fold.h"
#include "compiler/link/Opacity.h"
#include "compiler/preprocess/Preprocessor.h"
#include "compiler/spirv/GlslToSpirv.h"
#include "tessera/sl/Shader.h"

namespace tessera::sl {

const char* toString(ShaderKind k) {
  switch (k) {
    case ShaderKind::Surface:
      return "surface";
    case ShaderKind::Displacement:
      return "displacement";
    case ShaderKind::Light:
      return "light";
    case ShaderKind::Volume:
      return "volume";
    case ShaderKind::Imager:
      return "imager";
  }
  return "?";
}

const char* toString(BaseType t) {
  switch (t) {
    case BaseType::Float:
      return "float";
    case BaseType::Point:
      return "point";
    case BaseType::Vector:
      return "vector";
    case BaseType::Normal:
      return "normal";
    case BaseType::Color:
      return "color";
    case BaseType::Matrix:
      return "matrix";
    case BaseType::String:
      return "string";
    case BaseType::Void:
      return "void";
  }
  return "?";
}

const ParamInfo* CompiledShader::param(const std::string& n) const {
  for (const ParamInfo& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

namespace {

// Parses and checks preprocessed text. The module owns the AST.
struct Analysed {
  SourceFiles files;
  std::unique_ptr<Diagnostics> diags;
  Module module;
  std::vector<ParamInfo> params;
  bool ok = false;
  Analysed() : diags(std::make_unique<Diagnostics>(files)) {}
};

std::unique_ptr<Analysed> analyse(const std::string& text, const std::string& name,
                                  const std::string& prefix, bool requireShader) {
  auto a = std::make_unique<Analysed>();
  std::vector<Token> toks = lex(text, name, a->files, *a->diags);
  parse(toks, a->module, *a->diags);
  SemaOptions so;
  so.prefix = prefix;
  so.requireShader = requireShader;
  // Checked even after syntax errors, so semantic errors of the file are reported too.
  check(a->module, *a->diags, so, &a->params);
  if (a->module.shader) markSpecialisedParams(a->module, a->params);
  a->ok = !a->diags->hasErrors() && (a->module.shader || !requireShader);
  // Syntax errors are found before semantic ones; report them all in source order.
  std::stable_sort(a->diags->list().begin(), a->diags->list().end(),
                   [&](const Diagnostic& x, const Diagnostic& y) {
                     int fx = a->files.fileIndexIfKnown(x.file),
                         fy = a->files.fileIndexIfKnown(y.file);
                     if (fx != fy) return fx < fy;
                     if (x.line != y.line) return x.line < y.line;
                     return x.column < y.column;
                   });
  layoutParams(a->params);
  return a;
}

void collectStrings(const Expr* e, std::set<std::string>& out) {
  if (!e) return;
  if (e->kind == ExprKind::String) out.insert(e->text);
  for (auto& c : e->args) collectStrings(c.get(), out);
}
void collectStrings(const Stmt* s, std::set<std::string>& out) {
  if (!s) return;
  for (auto& e : s->exprs) collectStrings(e.get(), out);
  for (auto& b : s->body) collectStrings(b.get(), out);
  collectStrings(s->init.get(), out);
  for (VarDecl* v : s->decls) {
    collectStrings(v->init.get(), out);
    for (auto& e : v->arrayInit) collectStrings(e.get(), out);
  }
  if (s->func) collectStrings(s->func->body.get(), out);
}

Diagnostic fromSlpp(const slpp::Diagnostic& d) {
  Diagnostic r;
  r.severity = d.severity == slpp::Diagnostic::Severity::Error ? Diagnostic::Severity::Error
                                                               : Diagnostic::Severity::Warning;
  r.file = d.file;
  r.line = d.line;
  r.column = d.column;
  r.message = d.message;
  r.sourceLine = d.sourceLine;
  return r;
}

struct Role {
  const CompiledShader* shader;
  std::string prefix;
};

std::string link(const GroupDesc& group, const std::function<uint32_t(const std::string&)>& intern,
                 std::vector<Diagnostic>* diagsOut, GroupQueries* queries = nullptr) {
  if (queries) *queries = {};
  std::vector<std::unique_ptr<Analysed>> keep;
  std::vector<std::unique_ptr<GroupMember>> members;
  GroupInput in;
  in.intern = intern;
  in.queries = queries;
  {
    const char* env = std::getenv("TESSERA_SL_HOIST");
    in.hoistUniforms = group.hoistUniforms && !(env && std::string(env) == "0");
  }
  if (group.fixedLights) in.fixedLights = &*group.fixedLights;
  in.writeNormals = group.writeNormals;
  bool ok = true;
  auto make = [&](const CompiledShader* s, const std::string& prefix,
                  const std::optional<InstanceValues>* values) -> GroupMember* {
    if (!s) return nullptr;
    auto a = analyse(s->preprocessedSource, s->sourcePath.empty() ? s->name : s->sourcePath, prefix,
                     true);
    if (!a->ok) {
      ok = false;
      if (diagsOut)
        diagsOut->insert(diagsOut->end(), a->diags->list().begin(), a->diags->list().end());
      return nullptr;
    }
    auto m = std::make_unique<GroupMember>();
    m->prefix = prefix;
    m->module = &a->module;
    m->params = a->params;
    m->diags = a->diags.get();
    if (values && values->has_value()) m->values = &**values;
    keep.push_back(std::move(a));
    members.push_back(std::move(m));
    return members.back().get();
  };
  in.displacement = make(group.displacement, "d_", &group.displacementValues);
  in.surface = make(group.surface, "s_", &group.surfaceValues);
  in.atmosphere = make(group.atmosphere, "a_", &group.atmosphereValues);
  for (size_t i = 0; i < group.lights.size(); ++i) {
    GroupMember* m = make(group.lights[i], "l" + std::to_string(i) + "_",
                          i < group.lightValues.size() ? &group.lightValues[i] : nullptr);
    if (m) in.lights.push_back(m);
  }
  if (!ok) return "";
  SourceFiles files;
  Diagnostics d(files);
  std::string glsl = generateKernel(in, d);
  bool failed = d.hasErrors();
  for (auto& a : keep) {
    failed |= a->diags->hasErrors();
    if (diagsOut)
      diagsOut->insert(diagsOut->end(), a->diags->list().begin(), a->diags->list().end());
  }
  if (diagsOut) diagsOut->insert(diagsOut->end(), d.list().begin(), d.list().end());
  if (failed) return "";
  return glsl;
}

void put32(std::string& o, uint32_t v) {
  o.append(reinterpret_cast<const char*>(&v), 4);
}
void put64(std::string& o, uint64_t v) {
  o.append(reinterpret_cast<const char*>(&v), 8);
}
void putStr(std::string& o, const std::string& s) {
  put32(o, uint32_t(s.size()));
  o += s;
}

struct Reader {
  const std::string& d;
  size_t p = 0;
  bool bad = false;
  uint32_t u32() {
    if (p + 4 > d.size()) {
      bad = true;
      return 0;
    }
    uint32_t v;
    std::memcpy(&v, d.data() + p, 4);
    p += 4;
    return v;
  }
  uint64_t u64() {
    uint64_t lo = u32(), hi = u32();
    return lo | (hi << 32);
  }
  std::string str() {
    uint32_t n = u32();
    if (bad || p + n > d.size()) {
      bad = true;
      return "";
    }
    std::string s = d.substr(p, n);
    p += n;
    return s;
  }
  float f32() {
    uint32_t u = u32();
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
};

// Keeps generated GLSL that failed to compile, for the bug report.
std::string dumpGlsl(const std::string& name, const std::string& glsl) {
  const char* t = std::getenv("TMPDIR");
  std::string path = std::string(t && *t ? t : "/tmp") + "/tessera-slc-" + name + ".glsl";
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << glsl;
  return path;
}

const char kMagic[] = "TSO1";
// 2: ParamInfo::specialised (flag 8). Version 1 files are read and the flag recomputed from
// their preprocessed source.
const uint32_t kVersion = 2;

}  // namespace

std::unique_ptr<CompiledShader> compileSource(const std::string& source, const std::string& name,
                                              const CompileOptions& opts,
                                              std::vector<Diagnostic>& diags) {
  slpp::PreprocessOptions po;
  po.includeDirs = opts.includeDirs;
  po.defines = opts.defines;
  slpp::PreprocessResult pp = slpp::preprocessSource(source, name, po);
  for (auto& d : pp.diagnostics) diags.push_back(fromSlpp(d));
  if (!pp.ok) return nullptr;

  auto a = analyse(pp.text, name, "s_", true);
  diags.insert(diags.end(), a->diags->list().begin(), a->diags->list().end());
  if (!a->ok) return nullptr;

  auto cs = std::make_unique<CompiledShader>();
  FuncDecl* sh = a->module.shader;
  cs->kind = sh->kind;
  cs->name = sh->name;
  cs->sourcePath = name;
  cs->params = a->params;
  cs->paramBlockWords = layoutParams(cs->params);
  cs->preprocessedSource = pp.text;
  cs->sourceHash = spirv::hash64(pp.text.data(), pp.text.size());
  cs->usesDerivatives = false;
  for (auto& f : a->module.funcs) cs->usesDerivatives |= f->usesDeriv;
  cs->isNonAmbientLight = sh->hasIlluminateOrSolar;
  cs->opacityIsOs = opacityIsOs(a->module);
  std::set<std::string> strs;
  for (FuncDecl* f : a->module.topLevel) {
    collectStrings(f->body.get(), strs);
    for (VarDecl* v : f->formals) {
      collectStrings(v->init.get(), strs);
      for (auto& e : v->arrayInit) collectStrings(e.get(), strs);
    }
  }
  cs->stringLiterals.assign(strs.begin(), strs.end());

  // The standalone kernel of this shader alone (validation; tslc).
  GroupDesc g;
  switch (cs->kind) {
    case ShaderKind::Surface:
    case ShaderKind::Imager:
      g.surface = cs.get();
      break;
    case ShaderKind::Displacement:
      g.displacement = cs.get();
      break;
    case ShaderKind::Volume:
      g.atmosphere = cs.get();
      break;
    case ShaderKind::Light:
      g.lights.push_back(cs.get());
      break;
  }
  std::map<std::string, uint32_t> ids;
  auto intern = [&](const std::string& s) {
    auto it = ids.find(s);
    if (it != ids.end()) return it->second;
    uint32_t id = uint32_t(ids.size());
    ids[s] = id;
    return id;
  };
  std::vector<Diagnostic> linkDiags;
  cs->glslModule = link(g, intern, &linkDiags);
  // The link re-analyses the same text: keep only what the front end did not say already.
  for (auto& d : linkDiags) {
    bool seen = false;
    for (auto& e : diags)
      seen |=
          e.file == d.file && e.line == d.line && e.column == d.column && e.message == d.message;
    if (!seen) diags.push_back(d);
  }
  if (cs->glslModule.empty()) return nullptr;
  if (opts.buildSpirv) {
    spirv::GlslOptions go;
    go.name = cs->name + ".glsl";
    go.useCache = opts.useCache;
    go.optimize = opts.optimizeSpirv;
    spirv::GlslResult r = spirv::compileCompute(cs->glslModule, go);
    if (!r.ok) {
      Diagnostic d;
      d.file = name;
      std::string dump = dumpGlsl(cs->name, cs->glslModule);
      d.message = "internal compiler error: the generated GLSL of shader '" + cs->name +
                  "' does not compile (kept in " + dump + "):\n" + r.log;
      diags.push_back(d);
      return nullptr;
    }
    if (opts.validateSpirv) {
      std::string v = spirv::validate(r.spirv);
      if (!v.empty()) {
        Diagnostic d;
        d.file = name;
        d.message =
            "internal compiler error: SPIR-V of shader '" + cs->name + "' fails validation: " + v;
        diags.push_back(d);
        return nullptr;
      }
    }
    cs->spirv = std::move(r.spirv);
  }
  return cs;
}

std::unique_ptr<CompiledShader> compileFile(const std::string& path, const CompileOptions& opts,
                                            std::vector<Diagnostic>& diags) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot read the file";
    diags.push_back(d);
    return nullptr;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return compileSource(ss.str(), path, opts, diags);
}

bool checkSource(const std::string& source, const std::string& name, const CompileOptions& opts,
                 std::vector<Diagnostic>& diags, bool requireShader) {
  slpp::PreprocessOptions po;
  po.includeDirs = opts.includeDirs;
  po.defines = opts.defines;
  slpp::PreprocessResult pp = slpp::preprocessSource(source, name, po);
  for (auto& d : pp.diagnostics) diags.push_back(fromSlpp(d));
  if (!pp.ok) return false;
  auto a = analyse(pp.text, name, "s_", requireShader);
  diags.insert(diags.end(), a->diags->list().begin(), a->diags->list().end());
  return a->ok;
}

std::string linkGroup(const GroupDesc& group,
                      const std::function<uint32_t(const std::string&)>& intern) {
  return link(group, intern, nullptr);
}

std::string linkGroup(const GroupDesc& group,
                      const std::function<uint32_t(const std::string&)>& intern,
                      GroupQueries* queries) {
  return link(group, intern, nullptr, queries);
}

std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error) {
  return linkGroupSpirv(group, intern, error, nullptr);
}

std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error, GroupQueries* queries) {
  return linkGroupSpirv(group, intern, error, queries, nullptr);
}

std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error, GroupQueries* queries,
                                     std::vector<uint32_t>* prologue) {
  if (prologue) prologue->clear();
  std::vector<Diagnostic> diags;
  GroupQueries own;
  if (!queries) queries = &own;
  std::string glsl = link(group, intern, &diags, queries);
  if (glsl.empty()) {
    if (error) *error = "shading group link failed:\n" + formatDiagnostics(diags);
    return {};
  }
  // A group with uniform values has a prologue, which the generated main() guards with
  // TSL_NO_PROLOGUE / TSL_PROLOGUE_ONLY (Codegen mainFunction()).
  const bool split = prologue && queries->uniforms.any();
  auto compile = [&](const char* define) -> std::vector<uint32_t> {
    std::string source = glsl;
    if (*define) source.insert(source.find('\n') + 1, define);  // after #version
    spirv::GlslOptions go;
    go.name = "group";
    go.optimize = false;
    // The short list: lavapipe builds the kernel 2-3x faster, the result is cached with the
    // SPIR-V, and the full list would cost several times glslang's compile on a cold cache.
    // TESSERA_SL_OPT=0 hands the driver glslang's output as it is (for A/B).
    const char* env = std::getenv("TESSERA_SL_OPT");
    go.quickOptimize = !(env && std::strcmp(env, "0") == 0);
    spirv::GlslResult r = spirv::compileCompute(source, go);
    if (!r.ok && error)
      *error = "internal compiler error: shading group GLSL does not compile:\n" + r.log;
    return r.ok ? std::move(r.spirv) : std::vector<uint32_t>{};
  };
  std::vector<uint32_t> shading = compile(split ? "#define TSL_NO_PROLOGUE 1\n" : "");
  if (split && !shading.empty()) {
    *prologue = compile("#define TSL_PROLOGUE_ONLY 1\n");
    if (prologue->empty()) return {};
  }
  return shading;
}

std::string formatPrintfMessages(const uint32_t* words, size_t count,
                                 const std::function<std::string(uint32_t)>& stringOf,
                                 size_t* lost) {
  if (lost) *lost = 0;
  if (count < 2) return "";
  size_t used = words[0], cap = std::min<size_t>(words[1], count);
  if (lost && used + 2 > cap) *lost = used + 2 - cap;
  struct Rec {
    uint32_t prim, point;  // point: (grid index << 8) | point within the grid
    size_t at, order;
  };
  std::vector<Rec> recs;
  for (size_t at = 2; at + 4 <= std::min(cap, used + 2);) {
    uint32_t n = words[at];
    if (n < 4 || at + n > cap) break;
    recs.push_back({words[at + 2], words[at + 3], at, recs.size()});
    at += n;
  }
  std::stable_sort(recs.begin(), recs.end(), [](const Rec& a, const Rec& b) {
    return a.prim != b.prim ? a.prim < b.prim : a.point < b.point;
  });
  auto f32 = [&](size_t i) {
    float f;
    std::memcpy(&f, &words[i], 4);
    return double(f);
  };
  std::string out;
  for (const Rec& r : recs) {
    uint32_t n = words[r.at];
    size_t arg = r.at + 4, end = r.at + n;
    std::string fmt = stringOf(words[r.at + 1]);
    for (size_t i = 0; i < fmt.size(); ++i) {
      char c = fmt[i];
      if (c != '%') {
        out += c;
        continue;
      }
      size_t j = i + 1;
      while (j < fmt.size() && std::string("0123456789.-+ #lh").find(fmt[j]) != std::string::npos)
        ++j;
      if (j >= fmt.size()) break;
      std::string spec = fmt.substr(i, j - i);
      char conv = fmt[j];
      i = j;
      char buf[128];
      auto one = [&](const char* type) {
        if (arg >= end) return std::string("<missing>");
        std::snprintf(buf, sizeof buf, (spec + type).c_str(), f32(arg++));
        return std::string(buf);
      };
      switch (conv) {
        case '%':
          out += '%';
          break;
        case 's':
          out += arg < end ? stringOf(words[arg++]) : "<missing>";
          break;
        case 'd':
        case 'i':
          if (arg < end) {
            std::snprintf(buf, sizeof buf, (spec + "d").c_str(), int(f32(arg++)));
            out += buf;
          }
          break;
        case 'p':
        case 'c':
        case 'v':
        case 'n':
          for (int k = 0; k < 3; ++k) out += (k ? " " : "") + one("g");
          break;
        case 'm':
          for (int k = 0; k < 16; ++k) out += (k ? " " : "") + one("g");
          break;
        case 'e':
        case 'g':
        case 'f':
          out += one(std::string(1, conv).c_str());
          break;
        default:
          out += spec + conv;
          break;
      }
    }
  }
  return out;
}

bool writeCompiledShader(const CompiledShader& s, const std::string& path, std::string* error) {
  std::string o(kMagic, 4);
  put32(o, kVersion);
  put32(o, uint32_t(s.kind));
  putStr(o, s.name);
  putStr(o, s.sourcePath);
  put32(o, uint32_t(s.params.size()));
  for (const ParamInfo& p : s.params) {
    putStr(o, p.name);
    put32(o, uint32_t(p.type));
    put32(o, (p.varying ? 1u : 0u) | (p.output ? 2u : 0u) | (p.defaultIsConstant ? 4u : 0u) |
                 (p.specialised ? 8u : 0u));
    put32(o, uint32_t(p.arraySize));
    put32(o, p.valueOffset);
    put32(o, p.words);
    put32(o, uint32_t(p.defaultFloats.size()));
    for (float f : p.defaultFloats) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      put32(o, u);
    }
    put32(o, uint32_t(p.defaultStrings.size()));
    for (auto& str : p.defaultStrings) putStr(o, str);
    putStr(o, p.defaultText);
  }
  put32(o, s.paramBlockWords);
  putStr(o, s.glslModule);
  put32(o, uint32_t(s.spirv.size()));
  o.append(reinterpret_cast<const char*>(s.spirv.data()), s.spirv.size() * 4);
  put32(o, uint32_t(s.stringLiterals.size()));
  for (auto& str : s.stringLiterals) putStr(o, str);
  put32(o, (s.usesDerivatives ? 1u : 0u) | (s.isNonAmbientLight ? 2u : 0u) |
               (s.opacityIsOs ? 4u : 0u));
  putStr(o, s.preprocessedSource);
  put64(o, s.sourceHash);
  // Written to a temporary and renamed, so a reader never sees half a file.
  std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      if (error) *error = "cannot write " + tmp;
      return false;
    }
    f.write(o.data(), std::streamsize(o.size()));
    if (!f) {
      if (error) *error = "cannot write " + tmp;
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = "cannot rename " + tmp + " to " + path;
    return false;
  }
  return true;
}

std::unique_ptr<CompiledShader> readCompiledShader(const std::string& path, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = path + ": cannot read the file";
    return nullptr;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  std::string d = ss.str();
  if (d.size() < 8 || d.compare(0, 4, kMagic) != 0) {
    if (error) *error = path + ": not a compiled Tessera shader (.tso)";
    return nullptr;
  }
  Reader r{d};
  r.p = 4;
  uint32_t version = r.u32();
  if (version != kVersion && version != 1) {
    if (error) *error = path + ": compiled by another version of tslc; recompile the shader";
    return nullptr;
  }
  auto s = std::make_unique<CompiledShader>();
  s->kind = ShaderKind(r.u32());
  s->name = r.str();
  s->sourcePath = r.str();
  uint32_t np = r.u32();
  for (uint32_t i = 0; i < np && !r.bad; ++i) {
    ParamInfo p;
    p.name = r.str();
    p.type = BaseType(r.u32());
    uint32_t fl = r.u32();
    p.varying = fl & 1;
    p.output = fl & 2;
    p.defaultIsConstant = fl & 4;
    p.specialised = fl & 8;
    p.arraySize = int(r.u32());
    p.valueOffset = r.u32();
    p.words = r.u32();
    uint32_t nf = r.u32();
    for (uint32_t k = 0; k < nf && !r.bad; ++k) p.defaultFloats.push_back(r.f32());
    uint32_t ns = r.u32();
    for (uint32_t k = 0; k < ns && !r.bad; ++k) p.defaultStrings.push_back(r.str());
    p.defaultText = r.str();
    s->params.push_back(std::move(p));
  }
  s->paramBlockWords = r.u32();
  s->glslModule = r.str();
  uint32_t nw = r.u32();
  if (!r.bad && r.p + size_t(nw) * 4 <= d.size()) {
    s->spirv.resize(nw);
    std::memcpy(s->spirv.data(), d.data() + r.p, size_t(nw) * 4);
    r.p += size_t(nw) * 4;
  } else {
    r.bad = true;
  }
  uint32_t nl = r.u32();
  for (uint32_t k = 0; k < nl && !r.bad; ++k) s->stringLiterals.push_back(r.str());
  uint32_t fl = r.u32();
  s->usesDerivatives = fl & 1;
  s->isNonAmbientLight = fl & 2;
  s->opacityIsOs = fl & 4;  // files written before the flag: not proven, false
  s->preprocessedSource = r.str();
  s->sourceHash = r.u64();
  if (r.bad) {
    if (error) *error = path + ": truncated or damaged .tso file";
    return nullptr;
  }
  if (version == 1) {
    // Written before ParamInfo::specialised existed: recomputed from the source it keeps.
    auto a =
        analyse(s->preprocessedSource, s->sourcePath.empty() ? s->name : s->sourcePath, "s_", true);
    if (!a->ok || a->params.size() != s->params.size()) {
      if (error) *error = path + ": compiled by an older tslc and not readable now; recompile it";
      return nullptr;
    }
    for (size_t i = 0; i < s->params.size(); ++i)
      s->params[i].specialised = a->params[i].specialised;
  }
  return s;
}

}  // namespace tessera::sl
