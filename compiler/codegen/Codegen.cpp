#include "Codegen.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "Prelude.h"
#include "Queries.h"
#include "compiler/frontend/Builtins.h"
#include "compiler/frontend/Sema.h"
#include "compiler/link/Fold.h"
#include "tessera/embedded.h"

namespace tessera::sl {

uint32_t layoutParams(std::vector<ParamInfo>& params) {
  uint32_t off = 1 + uint32_t(params.size());
  for (ParamInfo& p : params) {
    uint32_t per = p.type == BaseType::Matrix                                  ? 16
                   : (p.type == BaseType::Float || p.type == BaseType::String) ? 1
                                                                               : 3;
    p.words = per * uint32_t(p.arraySize > 0 ? p.arraySize : 1);
    p.valueOffset = off;
    off += p.words;
  }
  return off;
}

namespace {

std::string glslType(const Type& t) {
  switch (t.kind) {
    case TypeKind::Float:
      return "float";
    case TypeKind::Point:
    case TypeKind::Vector:
    case TypeKind::Normal:
    case TypeKind::Color:
      return "vec3";
    case TypeKind::Matrix:
      return "mat4";
    case TypeKind::String:
      return "uint";
    case TypeKind::Bool:
      return "bool";
    case TypeKind::Void:
      return "void";
    default:
      return "float";
  }
}
std::string zeroOf(const Type& t) {
  switch (t.kind) {
    case TypeKind::Float:
      return "0.0";
    case TypeKind::Matrix:
      return "mat4(0.0)";
    case TypeKind::String:
      return "0u";
    case TypeKind::Bool:
      return "false";
    default:
      return "vec3(0.0)";
  }
}
std::string flt(double d) {
  if (!std::isfinite(d)) return d > 0 ? "1.0e30" : "-1.0e30";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", d);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}
std::string u32(uint32_t v) {
  return std::to_string(v) + "u";
}

// The shading globals main() loads only where the kernel reads them (TSL_GLOBAL_*,
// shading_abi.h): the dicer leaves the rows no kernel of the frame reads unwritten.
struct OptionalGlobal {
  const char* var;
  const char* load;
  uint32_t bit;
};
constexpr OptionalGlobal kOptionalGlobals[] = {{"g_dPdu", "tsl_rv(TSL_ROW_DPDU)", TSL_GLOBAL_DPDU},
                                               {"g_dPdv", "tsl_rv(TSL_ROW_DPDV)", TSL_GLOBAL_DPDV},
                                               {"g_u", "tsl_rf(TSL_ROW_U)", TSL_GLOBAL_U},
                                               {"g_v", "tsl_rf(TSL_ROW_V)", TSL_GLOBAL_V},
                                               {"g_du", "tsl_rf(TSL_ROW_DU)", TSL_GLOBAL_DU},
                                               {"g_dv", "tsl_rf(TSL_ROW_DV)", TSL_GLOBAL_DV},
                                               {"g_s", "tsl_rf(TSL_ROW_S)", TSL_GLOBAL_S},
                                               {"g_t", "tsl_rf(TSL_ROW_T)", TSL_GLOBAL_T}};
std::string optionalGlobalLoad(const OptionalGlobal& g) {
  return "  " + std::string(g.var) + " = " + g.load + ";\n";
}
std::string optionalGlobalLoads() {
  std::string s;
  for (const OptionalGlobal& g : kOptionalGlobals) s += optionalGlobalLoad(g);
  return s;
}
bool lightGlobal(const std::string& n) {
  return n == "P" || n == "Ps" || n == "L" || n == "Cl" || n == "Ol";
}

class Gen {
 public:
  Gen(const GroupInput& g, Diagnostics& d) : g_(g), groupDiags_(d) {}

  std::string run() {
    std::string code;
    auto emitMember = [&](GroupMember* m, const char* role) {
      if (!m) return;
      cur_ = m;
      kind_ = m->module->shader->kind;
      roleName_ = role;
      code += "// ---- " + std::string(role) + " " + m->module->shader->name + "\n";
      code += moduleCode(m);
    };
    // The shaders that use lights first: a group whose shaders never reach a light (no
    // illuminance, ambient(), diffuse() ...) gets no light code at all.
    emitMember(g_.displacement, "displacement");
    emitMember(g_.surface, "surface");
    emitMember(g_.atmosphere, "atmosphere");
    std::string users = code;
    code.clear();
    bool standaloneLight = !g_.surface && !g_.displacement && !g_.atmosphere && !g_.lights.empty();
    lightsLinked_ = standaloneLight;
    for (const char* f :
         {"tsl_callLight", "tsl_ambient(", "tsl_diffuse(", "tsl_specular(", "tsl_phong("})
      lightsLinked_ |= users.find(f) != std::string::npos;
    if (lightsLinked_) {
      for (size_t i = 0; i < g_.lights.size(); ++i) {
        size_t start = code.size();
        curLight_ = int(i);
        emitMember(g_.lights[i], "light");
        curLight_ = -1;
        lightCacheable_.push_back(lightIsCacheable(code.substr(start)));
      }
      code += lightDispatch();
      code += lightingFunctions(users);
    }
    code = spaceFunctions() + code + users;
    std::string mainFn = mainFunction();
    std::string all = code + mainFn;

    std::string header = "#version 450\n";
    std::string_view abiH, abiG;
    tessera::embedded::find_tessera_kernels("include/tessera/shading_abi.h", &abiH);
    tessera::embedded::find_tessera_kernels("sl/abi.glsl", &abiG);
    // Only the #defines of the C/GLSL header (the rest is comments and C++): less to parse.
    {
      std::string h(abiH);
      size_t p = 0;
      while (p < h.size()) {
        size_t e = h.find('\n', p);
        if (e == std::string::npos) e = h.size();
        if (h.compare(p, 12, "#define TSL_") == 0) {
          std::string line = h.substr(p, e - p);
          size_t c = line.find("/*");
          header += (c == std::string::npos ? line : line.substr(0, c)) + "\n";
        }
        p = e + 1;
      }
    }
    header += std::string(abiG) + "\n";
    if (gridWords_ + lightWords_ > 0) {
      header += "#define TSL_GRID_UNIFORM_WORDS " + u32(gridWords_) + "\n";
      header += "#define TSL_LIGHT_UNIFORM_WORDS " + u32(lightWords_) + "\n";
      header +=
          "layout(std430, set = 0, binding = 8) buffer TslUniforms { uint tsl_uniforms[]; };\n";
    }
    header += "layout(local_size_x = 256, local_size_y = 1, local_size_z = 1) in;\n";
    header += privateGlobals();
    for (auto& s : moduleVars_) header += s;
    std::string helpers = helperFunctions();
    std::string prelude = preludeFor(helpers + all + header);
    std::string body = prelude + helpers + all;
    // An optional global that nothing but its load in main() mentions is not loaded (text, as
    // generated: a mention that only writes it counts as a read, which is safe).
    std::string others = body;
    for (const OptionalGlobal& g : kOptionalGlobals)
      if (size_t at = others.find(optionalGlobalLoad(g)); at != std::string::npos)
        others.erase(at, optionalGlobalLoad(g).size());
    const std::vector<std::string> ids = identifiers(others);
    const std::set<std::string> mentioned(ids.begin(), ids.end());
    uint32_t globalsRead = 0;
    for (const OptionalGlobal& g : kOptionalGlobals) {
      if (mentioned.count(g.var)) {
        globalsRead |= g.bit;
      } else if (size_t at = body.find(optionalGlobalLoad(g)); at != std::string::npos) {
        body.erase(at, optionalGlobalLoad(g).size());
      }
    }
    if (g_.queries) {
      *g_.queries = queries_.queries();
      g_.queries->uniforms.gridWords = gridWords_;
      g_.queries->uniforms.lightWords = lightWords_;
      g_.queries->globalsRead = globalsRead;
    }
    return header + body;
  }

 private:
  const GroupInput& g_;
  Diagnostics& groupDiags_;
  // Messages go to the diagnostics of the shader being generated (its source files).
  struct DiagProxy {
    Gen* g;
    Diagnostics& d() { return g->cur_ && g->cur_->diags ? *g->cur_->diags : g->groupDiags_; }
    void error(SrcLoc l, const std::string& m) { d().error(l, m); }
    void warning(SrcLoc l, const std::string& m) { d().warning(l, m); }
  } d_{this};
  GroupMember* cur_ = nullptr;
  ShaderKind kind_ = ShaderKind::Surface;
  std::string roleName_;
  bool lightsLinked_ = false;
  // Per light type: its result depends only on (Ps, axis) and its grid-uniform parameters, so
  // diffuse()/specular()/phong() at the same point may reuse it (see lightCache()).
  std::vector<bool> lightCacheable_;
  bool lightCache_ = false;  // the kernel has the per-point light cache

  // A light whose code reads state that the surface changes between calls (message passing,
  // the random stream, the surface's globals) is run again each time; one with barriers
  // (derivatives, uniform merges) disables the cache, whose hits make the call per-lane.
  static bool lightIsCacheable(const std::string& code) {
    for (const char* f : {"tsl_rng", "tsl_urng", "s_p_", "d_p_", "a_p_", "g_Ci", "g_Oi", "g_Cs",
                          "g_Os", "g_P", "g_N", "g_I", "g_s", "g_t", "g_u", "g_v", "g_d"})
      if (code.find(f) != std::string::npos) return false;
    return true;
  }
  bool lightsHaveBarriers() const {
    for (const GroupMember* m : g_.lights) {
      const FuncDecl* sh = m->module->shader;
      if (sh->usesDeriv || sh->usesAnyPoint) return true;
      for (const auto& f : m->module->funcs)
        if (f->usesDeriv || f->usesAnyPoint) return true;
    }
    return false;
  }
  FuncDecl* func_ = nullptr;
  std::vector<std::string> moduleVars_;
  int tmp_ = 0;
  int indent_ = 1;
  struct LoopInfo {
    Stmt* s;
    int id;
    bool targetBreak = false, targetContinue = false;
    bool masked = false;  // lanes leave through the lm flag, iterations through cc
    std::string lm, cc;
  };
  // Masked execution (derivatives under varying control flow): every lane runs every
  // statement; masks_ holds the GLSL bools whose conjunction says which lanes are live.
  std::vector<std::string> masks_;
  std::vector<std::string>* hoist_ = nullptr;  // statements evaluated before the current one
  bool funcMasked_ = false;                    // the function body runs with tsl_rt/tsl_rv

  // ---- Uniform prologue (shading_abi.h) ------------------------------------------------
  // SL's uniform expressions are computed once per grid, as PRMan's interpreter runs uniform
  // ops once per grid: a specialised shader's uniform locals and its costly uniform
  // sub-expressions (calls, space transforms) of uniform parameters and constants become
  // values of the prologue, which a dispatch of the same kernel (pc.prologue = 1) computes
  // per grid (lights: per light instance) into uniforms[]; every point then reads them.
  struct UniformValue {
    Type type;
    std::string code;      // GLSL of the value, in the shader's own names
    const VarDecl* local;  // the shader local it initialises, or null
    uint32_t offset;       // word offset from tsl_ub (uniformBase())
  };
  bool hoistOn_ = false;                     // generating a specialised shader's body
  std::vector<UniformValue> uniformValues_;  // of the shader being generated
  std::set<const VarDecl*> hoistedLocals_;   // its locals whose value is in the prologue
  uint32_t memberWords_ = 0;                 // words of the shader being generated
  uint32_t gridWords_ = 0, lightWords_ = 0;  // per grid (all members), per light instance
  std::set<std::string> prologues_;          // shader functions that have a *_uniforms
  // A light's slot (its parameters and prologue values) is copied into the light's globals by
  // its caller, not read by the light's own code: inside control flow lavapipe reads even a
  // constant address lane by lane, while the caller can read the slot of a fixed light list
  // once at the top of the kernel (see lightPreload()).
  struct SlotVar {
    std::string lhs;  // the global it goes to
    Type type;        // float, triple, matrix or string element
    uint32_t offset;  // word in the slot
  };
  int curLight_ = -1;                               // index in g_.lights being generated
  std::map<int, std::vector<SlotVar>> lightSlots_;  // per light type with a slot
  std::string guard() const {
    if (masks_.empty()) return "true";
    std::string g;
    for (auto& m : masks_) g += (g.empty() ? "" : " && ") + m;
    return masks_.size() == 1 ? g : "(" + g + ")";
  }
  std::vector<LoopInfo> loops_;
  std::set<Stmt*> breakTargets_, continueTargets_;

  std::string tmp(const char* base) { return std::string("tsl_") + base + std::to_string(++tmp_); }
  std::string ind() const { return std::string(size_t(indent_) * 2, ' '); }
  uint32_t intern(const std::string& s) { return g_.intern(s); }
  // Compile-time values with the instance's specialised parameters (Fold.h).
  ConstFolder folder(bool assumeParams = false) const {
    return ConstFolder(cur_ ? cur_->values : nullptr, cur_ ? &cur_->params : nullptr, assumeParams);
  }

  // ------------------------------------------------------------------------------------
  std::string privateGlobals() {
    return "TslGrid tsl_grid;\nuint tsl_k, tsl_kc, tsl_n, tsl_shaderMat, tsl_curLightType;\n"
           "uint tsl_gu, tsl_luBase, tsl_curLight;\n"
           "bool tsl_lit;\nvec3 tsl_lightAxis;\nuint tsl_rng, tsl_urng;\n"
           "vec3 g_P, g_N, g_Ng, g_dPdu, g_dPdv, g_Cs, g_Os, g_Ci, g_Oi, g_I, g_E, g_dPdtime;\n"
           "float g_u, g_v, g_du, g_dv, g_s, g_t, g_ncomps, g_time, g_dtime, g_alpha;\n"
           "vec3 l_P, l_Ps, l_L, l_Cl, l_Ol;\n";
  }

  std::string declare(const Type& t, const std::string& name) {
    std::string s = glslType(t) + " " + name;
    if (t.arraySize > 0) s += "[" + std::to_string(t.arraySize) + "]";
    return s;
  }

  void collectTargets(Stmt* s, std::vector<Stmt*>& stack) {
    if (!s) return;
    bool loop =
        s->kind == StmtKind::While || s->kind == StmtKind::For || s->kind == StmtKind::Illuminance;
    if ((s->kind == StmtKind::Break || s->kind == StmtKind::Continue) && s->level > 1 &&
        int(stack.size()) >= s->level) {
      Stmt* target = stack[stack.size() - size_t(s->level)];
      (s->kind == StmtKind::Break ? breakTargets_ : continueTargets_).insert(target);
    }
    if (s->kind == StmtKind::FuncDef) return;
    if (loop) stack.push_back(s);
    for (auto& b : s->body) collectTargets(b.get(), stack);
    if (s->init) collectTargets(s->init.get(), stack);
    if (loop) stack.pop_back();
  }

  std::string moduleCode(GroupMember* m) {
    std::string out;
    Module& mod = *m->module;
    for (auto& v : mod.vars) {
      if (v->moduleScope && v->role != VarRole::Global && !v->glsl.empty())
        moduleVars_.push_back(declare(v->type, v->glsl) + ";\n");
      if (v->anyPointAssign) moduleVars_.push_back("bool " + v->glsl + "_as;\n");
    }
    for (FuncDecl* f : mod.topLevel) out += functionTree(f);
    return out;
  }

  // A function after the local functions defined inside it.
  std::string functionTree(FuncDecl* f) {
    std::string out;
    std::vector<FuncDecl*> nested;
    collectNested(f->body.get(), nested);
    for (FuncDecl* n : nested) out += functionTree(n);
    out += function(f);
    return out;
  }
  void collectNested(Stmt* s, std::vector<FuncDecl*>& out) {
    if (!s) return;
    if (s->kind == StmtKind::FuncDef) {
      out.push_back(s->func);
      return;
    }
    for (auto& b : s->body) collectNested(b.get(), out);
    if (s->init) collectNested(s->init.get(), out);
  }

  std::string function(FuncDecl* f) {
    func_ = f;
    std::vector<Stmt*> stack;
    breakTargets_.clear();
    continueTargets_.clear();
    collectTargets(f->body.get(), stack);
    // A return that is not the last statement skips later barriers for some lanes: then the
    // whole body runs masked, with tsl_rt marking the lanes that have returned.
    bool rootMasked = (f->usesDeriv || f->usesAnyPoint) && hasEarlyReturn(f->body.get());
    std::string out;
    if (f->isShader) {
      std::string sig = kind_ == ShaderKind::Light ? "bool " + f->glsl + "(uint tsl_pb)"
                                                   : "void " + f->glsl + "(uint tsl_pb)";
      indent_ = 1;
      std::string body = ind() + "tsl_lit = false;\n";
      if (kind_ != ShaderKind::Light) body += ind() + "tsl_shaderMat = tsl_pw(tsl_pb);\n";
      uniformValues_.clear();
      hoistedLocals_.clear();
      paramSlotVars_ = 0;
      memberWords_ = 0;
      bool hoist = g_.hoistUniforms && cur_->values != nullptr;
      if (hoist && kind_ == ShaderKind::Light) {
        memberWords_ = 1;  // word 0: the instance's "shader" matrix (tsl_callLight)
        body += lightParamLoads(f);
      } else {
        body += paramLoads(f);
      }
      hoistOn_ = hoist;
      body += functionBody(f, rootMasked, "");
      hoistOn_ = false;
      if (kind_ == ShaderKind::Light) body += ind() + "return tsl_lit;\n";
      if (kind_ != ShaderKind::Light && !uniformValues_.empty())
        body = ind() + "uint tsl_ub = " + uniformBase() + ";\n" + body;
      std::string out = sig + " {\n" + body + "}\n" + uniformPrologue(f);
      if (kind_ == ShaderKind::Light && lightSlots_.count(curLight_)) {
        // The generic caller's copy of the slot into the light's globals.
        out += "void " + f->glsl + "_load(uint tsl_ub) {\n";
        for (const SlotVar& v : lightSlots_[curLight_])
          out += "  " + v.lhs + " = " + slotRead(v.type, uniformWord, v.offset) + ";\n";
        out += "}\n";
      }
      if (kind_ == ShaderKind::Light)
        lightWords_ = std::max(lightWords_, memberWords_);
      else
        gridWords_ += memberWords_;
      return out;
    }
    auto signature = [&](const std::string& name, bool maskParam) {
      std::string sig = glslType(f->ret) + " " + name + "(";
      bool first = true;
      if (maskParam) {
        sig += "bool tsl_m";
        first = false;
      }
      for (VarDecl* p : f->formals) {
        sig += (first ? "" : ", ") + std::string(p->output ? "inout " : "in ") +
               formalDecl(p->type, p->glsl);
        first = false;
      }
      for (VarDecl* c : f->captures) {
        sig += (first ? "" : ", ") + std::string("inout ") + formalDecl(c->type, c->glsl);
        first = false;
      }
      return sig + ")";
    };
    indent_ = 1;
    out += signature(f->glsl, false) + " {\n" + functionBody(f, rootMasked, "") + "}\n";
    if (f->usesDeriv) {
      // Variant for calls from masked code: tsl_m says which lanes really call it.
      indent_ = 1;
      out += signature(f->glsl + "_m", true) + " {\n" + functionBody(f, true, "tsl_m") + "}\n";
    }
    return out;
  }

  std::string functionBody(FuncDecl* f, bool masked, const std::string& maskParam) {
    std::string body;
    masks_.clear();
    hoist_ = nullptr;
    funcMasked_ = masked;
    bool value = !f->isShader && f->ret.kind != TypeKind::Void;
    if (masked) {
      body += ind() + "bool tsl_rt = false;\n";
      if (value) body += ind() + glslType(f->ret) + " tsl_rv = " + zeroOf(f->ret) + ";\n";
      if (!maskParam.empty()) masks_.push_back(maskParam);
      masks_.push_back("!tsl_rt");
    }
    body += blockBody(f->body.get());
    masks_.clear();
    funcMasked_ = false;
    if (value) body += ind() + "return " + std::string(masked ? "tsl_rv" : zeroOf(f->ret)) + ";\n";
    return body;
  }
  static bool hasEarlyReturn(const Stmt* block) {
    for (size_t i = 0; i < block->body.size(); ++i) {
      const Stmt* s = block->body[i].get();
      bool last = i + 1 == block->body.size();
      if (s->kind == StmtKind::Return && last) continue;
      if (containsReturn(s)) return true;
    }
    return false;
  }
  static bool containsReturn(const Stmt* s) {
    if (!s) return false;
    if (s->kind == StmtKind::Return) return true;
    if (s->kind == StmtKind::FuncDef) return false;
    for (auto& b : s->body)
      if (containsReturn(b.get())) return true;
    return containsReturn(s->init.get());
  }
  // break/continue inside s that leave s itself (depth = loops of s around them).
  static bool escapes(const Stmt* s, int depth = 0) {
    if (!s) return false;
    if ((s->kind == StmtKind::Break || s->kind == StmtKind::Continue) && s->level > depth)
      return true;
    if (s->kind == StmtKind::FuncDef) return false;
    bool loop =
        s->kind == StmtKind::While || s->kind == StmtKind::For || s->kind == StmtKind::Illuminance;
    for (auto& b : s->body)
      if (escapes(b.get(), depth + (loop ? 1 : 0))) return true;
    return escapes(s->init.get(), depth);
  }
  // ---- Uniform prologue: what goes in, and how it is read back ----------------------------
  static bool prologueType(const Type& t) {
    return t.arraySize == 0 &&
           (t.kind == TypeKind::Float || t.kind == TypeKind::Matrix || t.isTriple());
  }
  static uint32_t prologueWords(const Type& t) {
    return t.kind == TypeKind::Matrix ? 16 : t.isTriple() ? 3 : 1;
  }
  // Values the same on every lane of the grid (conservatively): literals, uniform shader
  // parameters that are not outputs, E, ncomps, time, dtime, and pure built-ins of those.
  bool gridUniform(const Expr* e) const { return sameOnGrid(e, false); }
  // Those of them the prologue can compute (for a light: the same on every grid): parameters
  // not bound to rows on this instance, locals already in the prologue, and built-ins without
  // outputs or side effects.
  bool prologueValue(const Expr* e) const { return sameOnGrid(e, true); }
  bool sameOnGrid(const Expr* e, bool prologue) const {
    switch (e->kind) {
      case ExprKind::Number:
      case ExprKind::String:
        return true;
      case ExprKind::Ident: {
        const VarDecl* v = e->var;
        if (!v) return false;
        if (v->role == VarRole::ShaderParam)
          return !v->declVarying && !v->output &&
                 (!prologue || (cur_->values && !cur_->values->rows.count(v->name)));
        if (v->role == VarRole::Global && v->moduleScope)
          return v->name == "E" || v->name == "ncomps" || v->name == "time" || v->name == "dtime";
        return prologue && v->role == VarRole::Local && hoistedLocals_.count(v) > 0;
      }
      case ExprKind::Call: {
        if (e->func || e->builtin < 0) return false;
        const BuiltinOverload& o = builtinTable()[e->builtin];
        if (o.flags & (kVaryingResult | kLighting | kDeriv)) return false;
        if (!prologue) break;
        if (e->type.kind == TypeKind::Void ||
            (o.flags & (kInIlluminance | kOutputFirst | kOutputLast)))
          return false;
        static const std::set<std::string> pureSpecial = {"transform",  "vtransform", "ntransform",
                                                          "ctransform", "noise",      "pnoise",
                                                          "cellnoise",  "spline",     "filterstep"};
        if ((o.flags & kSpecial) && !pureSpecial.count(o.name)) return false;
        break;
      }
      case ExprKind::Assign:
      case ExprKind::IncDec:
        return false;
      default:
        break;
    }
    for (auto& a : e->args)
      if (!sameOnGrid(a.get(), prologue)) return false;
    return true;
  }
  // Worth a prologue slot: a call or a space transform somewhere inside (plain arithmetic on
  // parameters costs about what reading the slot back costs).
  static bool costly(const Expr* e) {
    if (e->kind == ExprKind::Call || (e->kind == ExprKind::Cast && e->hasSpace)) return true;
    for (auto& a : e->args)
      if (costly(a.get())) return true;
    return false;
  }
  // A local of the shader itself with one definition (its initialiser) of prologue values.
  bool gridConstantLocal(const VarDecl* v) const {
    return v->role == VarRole::Local && v->owner == func_ && !v->assigned && !v->anyPointAssign &&
           v->init && prologueType(v->type) && prologueValue(v->init.get());
  }
  // The generated code really is per-grid (per-light) state only: the predicates above work
  // on the SL tree; this checks the GLSL it became (helpers that read points, lanes or, for a
  // light, the grid).
  bool prologueSafe(const std::string& code) const {
    bool light = kind_ == ShaderKind::Light;
    for (size_t i = 0; i < code.size();) {
      char c = code[i];
      if (!(std::isalpha(static_cast<unsigned char>(c)) || c == '_')) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < code.size() &&
             (std::isalnum(static_cast<unsigned char>(code[j])) || code[j] == '_'))
        ++j;
      std::string t = code.substr(i, j - i);
      i = j;
      static const std::set<std::string> lane = {
          "tsl_k",   "tsl_kc",        "tsl_n",           "tsl_rng", "tsl_urng",
          "tsl_rf",  "tsl_rv",        "tsl_rm",          "tsl_lit", "tsl_points",
          "barrier", "tsl_lightAxis", "tsl_curLightType"};
      if (lane.count(t) || t.rfind("gl_", 0) == 0 || t.rfind("subgroup", 0) == 0 ||
          t.rfind("l_", 0) == 0 || t.rfind("tsl_anyPoint", 0) == 0)
        return false;
      if (t.rfind("g_", 0) == 0 && t != "g_E" && t != "g_time" && t != "g_dtime" && t != "g_ncomps")
        return false;
      if (light && (t == "tsl_grid" || t == "tsl_toSpaceDyn" || t == "tsl_query" ||
                    t.rfind("tsl_q", 0) == 0))
        return false;
    }
    return true;
  }
  // `e` as a value of the prologue: its slot's read-back (or, when its code is not prologue-
  // safe, the code itself).
  std::string uniformValue(Expr* e, const Type& t, const VarDecl* local) {
    return uniformCode(
        t, [&] { return local ? ex(e, t) : exNatural(e); }, local);
  }
  // The same for code the generator writes itself (gen() runs with the prologue off).
  std::string uniformCode(const Type& t, const std::function<std::string()>& gen,
                          const VarDecl* local = nullptr) {
    hoistOn_ = false;
    std::vector<std::string>* savedHoist = hoist_;
    hoist_ = nullptr;
    std::string code = gen();
    hoist_ = savedHoist;
    hoistOn_ = true;
    if (!prologueSafe(code)) return code;
    bool light = kind_ == ShaderKind::Light;
    uint32_t off = (light ? 0 : gridWords_) + memberWords_;
    memberWords_ += prologueWords(t);
    uniformValues_.push_back({t, code, local, off});
    if (local) hoistedLocals_.insert(local);
    if (light) {
      std::string g = func_->glsl + "_u" + std::to_string(off);
      moduleVars_.push_back(glslType(t) + " " + g + ";\n");
      lightSlots_[curLight_].push_back({g, t, off});
      return g;
    }
    return slotRead(t, uniformWord, off);
  }
  // The GLSL value of type t (float, triple, matrix, string) in the slot words from `off`;
  // word(k) is the uint expression of word k.
  static std::string slotRead(const Type& t, const std::function<std::string(uint32_t)>& word,
                              uint32_t off) {
    if (t.kind == TypeKind::String) return word(off);
    auto w = [&](int i) { return "uintBitsToFloat(" + word(off + uint32_t(i)) + ")"; };
    if (t.kind == TypeKind::Float) return w(0);
    if (t.isTriple()) return "vec3(" + w(0) + ", " + w(1) + ", " + w(2) + ")";
    std::string m = "mat4(";
    for (int i = 0; i < 16; ++i) m += (i ? ", " : "") + w(i);
    return m + ")";
  }
  // tsl_ub, the shader's base in tsl_uniforms[]: its grid's slot, or its light instance's.
  std::string uniformBase() const {
    return kind_ == ShaderKind::Light ? "tsl_luBase + tsl_curLight * TSL_LIGHT_UNIFORM_WORDS"
                                      : "tsl_gu";
  }
  // Word k of the shader's slot (tsl_ub, see uniformBase()).
  static std::string uniformWord(uint32_t k) { return "tsl_uniforms[tsl_ub + " + u32(k) + "]"; }
  static std::string uniformStore(const Type& t, uint32_t off, const std::string& v) {
    std::string s;
    auto w = [&](int i, const std::string& x) {
      s +=
          "  tsl_uniforms[tsl_ub + " + u32(off + uint32_t(i)) + "] = floatBitsToUint(" + x + ");\n";
    };
    if (t.kind == TypeKind::String) {
      s += "  tsl_uniforms[tsl_ub + " + u32(off) + "] = " + v + ";\n";
    } else if (t.kind == TypeKind::Float) {
      w(0, v);
    } else if (t.isTriple()) {
      for (int i = 0; i < 3; ++i) w(i, v + "[" + std::to_string(i) + "]");
    } else {
      for (int i = 0; i < 16; ++i)
        w(i, v + "[" + std::to_string(i / 4) + "][" + std::to_string(i % 4) + "]");
    }
    return s;
  }
  // A light's parameters live in its light instance's slot (the prologue decodes them once per
  // light instance): the first paramSlotVars_ entries of its lightSlots_, before its values.
  size_t paramSlotVars_ = 0;
  std::string lightParamLoads(FuncDecl* f) {
    std::string out;
    for (VarDecl* v : f->formals) {
      Type el = v->type.element();
      int n = v->type.arraySize > 0 ? v->type.arraySize : 1;
      auto lhs = [&](int e) {
        return v->type.arraySize > 0 ? v->glsl + "[" + std::to_string(e) + "]" : v->glsl;
      };
      std::vector<std::string> strs;
      std::vector<float> floats;
      if (folder().paramStrings(v, &strs)) {
        for (int e = 0; e < n; ++e)
          out += ind() + lhs(e) + " = " + u32(intern(strs[size_t(e)])) + ";\n";
        continue;
      }
      if (folder().paramFloats(v, &floats)) {
        for (int e = 0; e < n; ++e) out += ind() + lhs(e) + " = " + flt(floats[size_t(e)]) + ";\n";
        continue;
      }
      for (int e = 0; e < n; ++e) {
        lightSlots_[curLight_].push_back({lhs(e), el, memberWords_});
        memberWords_ += prologueWords(el);
        ++paramSlotVars_;
      }
    }
    return out;
  }

  // `void <shader>_uniforms(uint tsl_pb)`: the shader's parameters, then its prologue values in
  // program order (a value may use the locals before it), each stored in its slot.
  std::string uniformPrologue(FuncDecl* f) {
    if (uniformValues_.empty() && paramSlotVars_ == 0) return "";
    prologues_.insert(f->glsl);
    indent_ = 1;
    std::string s = "void " + f->glsl + "_uniforms(uint tsl_pb) {\n";
    if (kind_ != ShaderKind::Light) s += "  tsl_shaderMat = tsl_pw(tsl_pb);\n";
    s += "  uint tsl_ub = " + uniformBase() + ";\n";
    s += paramLoads(f);
    for (size_t i = 0; i < paramSlotVars_; ++i) {
      const SlotVar& v = lightSlots_[curLight_][i];
      s += uniformStore(v.type, v.offset, v.lhs);
    }
    std::set<const VarDecl*> declared;
    for (const UniformValue& u : uniformValues_) {
      std::string name;
      if (u.local) {
        name = u.local->glsl;
        bool decl = !u.local->moduleScope && declared.insert(u.local).second;
        s += "  " + (decl ? glslType(u.type) + " " : std::string()) + name + " = " + u.code + ";\n";
      } else {
        name = tmp("u");
        s += "  " + glslType(u.type) + " " + name + " = " + u.code + ";\n";
      }
      s += uniformStore(u.type, u.offset, name);
    }
    return s + "}\n";
  }

  std::string formalDecl(const Type& t, const std::string& name) {
    std::string s = glslType(t) + " " + name;
    if (t.arraySize > 0) s += "[" + std::to_string(t.arraySize) + "]";
    if (t.arraySize < 0) s += "[64]";  // indeterminate-length formals: see callArg()
    return s;
  }

  std::string paramLoads(FuncDecl* f) {
    std::string out;
    for (size_t i = 0; i < f->formals.size(); ++i) {
      VarDecl* v = f->formals[i];
      const ParamInfo& p = cur_->params[i];
      Type el = v->type.element();
      int n = v->type.arraySize > 0 ? v->type.arraySize : 1;
      uint32_t per = el.kind == TypeKind::Matrix ? 16 : el.isTriple() ? 3 : 1;
      {
        // A specialised parameter is a constant of this instance's kernel.
        std::vector<std::string> strs;
        std::vector<float> floats;
        auto lhsAt = [&](int e) {
          return v->type.arraySize > 0 ? v->glsl + "[" + std::to_string(e) + "]" : v->glsl;
        };
        if (folder().paramStrings(v, &strs)) {
          for (int e = 0; e < n; ++e)
            out += ind() + lhsAt(e) + " = " + u32(intern(strs[size_t(e)])) + ";\n";
          continue;
        }
        if (folder().paramFloats(v, &floats)) {
          for (int e = 0; e < n; ++e)
            out += ind() + lhsAt(e) + " = " + flt(floats[size_t(e)]) + ";\n";
          continue;
        }
      }
      std::string h = tmp("h");
      out += ind() + "{\n";
      ++indent_;
      out += ind() + "uint " + h + " = tsl_pw(tsl_pb + " + u32(uint32_t(i + 1)) + ");\n";
      auto loadInline = [&](int e) {
        std::string at = "tsl_pb + " + u32(p.valueOffset + uint32_t(e) * per);
        switch (el.kind) {
          case TypeKind::Float:
            return "tsl_pf(" + at + ")";
          case TypeKind::String:
            return "tsl_pw(" + at + ")";
          case TypeKind::Matrix:
            return "tsl_pm(" + at + ")";
          default:
            return "tsl_pv(" + at + ")";
        }
      };
      auto loadRow = [&](int e) {
        std::string at = h + " + " + u32(uint32_t(e) * per);
        switch (el.kind) {
          case TypeKind::Float:
            return "tsl_rf(" + at + ")";
          case TypeKind::String:
            return std::string("0u");
          case TypeKind::Matrix:
            return "tsl_rm(" + at + ")";
          default:
            return "tsl_rv(" + at + ")";
        }
      };
      auto lhs = [&](int e) {
        return v->type.arraySize > 0 ? v->glsl + "[" + std::to_string(e) + "]" : v->glsl;
      };
      // A specialised instance says which parameters are bound to rows (InstanceValues::rows).
      // TESSERA_SL_ROW_DECODE=1 keeps the run-time row test everywhere (A/B).
      bool bindingKnown = cur_->values != nullptr && !std::getenv("TESSERA_SL_ROW_DECODE");
      if (bindingKnown && cur_->values->rows.count(v->name)) {
        for (int e = 0; e < n; ++e) out += ind() + lhs(e) + " = " + loadRow(e) + ";\n";
        --indent_;
        out += ind() + "}\n";
        continue;
      }
      out += ind() + "if (" + h + " == TSL_NONE) {\n";
      for (int e = 0; e < n; ++e) out += ind() + "  " + lhs(e) + " = " + loadInline(e) + ";\n";
      out += ind() + "} else if (" + h + " == " + u32(kParamDefault) + ") {\n";
      ++indent_;
      if (v->hasArrayInit) {
        for (int e = 0; e < n; ++e)
          out +=
              ind() + lhs(e) + " = " +
              (e < int(v->arrayInit.size()) ? ex(v->arrayInit[size_t(e)].get(), el) : zeroOf(el)) +
              ";\n";
      } else if (v->init) {
        std::string pre;
        std::string val = ex(v->init.get(), el);
        out += ind() + lhs(0) + " = " + val + ";\n";
      } else {
        for (int e = 0; e < n; ++e) out += ind() + lhs(e) + " = " + zeroOf(el) + ";\n";
      }
      --indent_;
      if (bindingKnown) {
        // Inline or default on this instance: grid-uniform, no per-point path.
        out += ind() + "}\n";
      } else {
        out += ind() + "} else {\n";
        for (int e = 0; e < n; ++e) out += ind() + "  " + lhs(e) + " = " + loadRow(e) + ";\n";
        out += ind() + "}\n";
      }
      --indent_;
      out += ind() + "}\n";
    }
    return out;
  }

  // ------------------------------------------------------------------------------------
  std::string blockBody(Stmt* block) {
    std::string out;
    for (auto& s : block->body) out += stmt(s.get());
    return out;
  }

  std::string withHoist(const std::vector<std::string>& pre) {
    std::string out;
    for (auto& p : pre) out += ind() + p + "\n";
    return out;
  }

  int nativeVarying_ = 0;  // depth of plain GLSL varying control flow around the code
  bool varyingStmt(Stmt* s) const {
    switch (s->kind) {
      case StmtKind::If:
        return !gridUniform(s->exprs[0].get());
      case StmtKind::While:
        return !gridUniform(s->exprs[0].get());
      case StmtKind::For:
        return true;  // its variable is a local: conservatively varying
      case StmtKind::Illuminance:
      case StmtKind::Illuminate:
      case StmtKind::Solar:
        return true;
      default:
        return false;
    }
  }
  void assignedAnyPoint(const Stmt* s, std::set<VarDecl*>& out) const {
    if (!s) return;
    std::function<void(const Expr*)> ex = [&](const Expr* e) {
      if (!e) return;
      if (e->kind == ExprKind::Assign && e->args[0]->kind == ExprKind::Ident && e->args[0]->var &&
          e->args[0]->var->anyPointAssign)
        out.insert(e->args[0]->var);
      for (auto& a : e->args) ex(a.get());
    };
    for (auto& e : s->exprs) ex(e.get());
    for (VarDecl* v : s->decls) ex(v->init.get());
    for (auto& b : s->body) assignedAnyPoint(b.get(), out);
    assignedAnyPoint(s->init.get(), out);
  }

  std::string stmt(Stmt* s) {
    // An `if` whose condition is known for this instance: only the branch taken.
    if (bool c; s->kind == StmtKind::If && folder().truth(s->exprs[0].get(), &c)) {
      Stmt* taken = c ? s->body[0].get() : s->body.size() > 1 ? s->body[1].get() : nullptr;
      return taken ? stmt(taken) : "";
    }
    bool top = (masks_.empty() || (funcMasked_ && masks_.size() == 1)) && nativeVarying_ == 0 &&
               func_->isShader && func_->usesAnyPoint && varyingStmt(s);
    std::string out = stmtDispatch(s);
    if (top) {
      std::set<VarDecl*> vars;
      assignedAnyPoint(s, vars);
      for (VarDecl* v : vars) {
        std::string f = v->glsl + "_as";
        std::string t = v->type.is(TypeKind::Float)    ? "f"
                        : v->type.is(TypeKind::String) ? "u"
                        : v->type.isTriple()           ? "v"
                                                       : "";
        if (t.empty()) continue;
        out += ind() + v->glsl + " = tsl_anyPoint_" + t + "(" + v->glsl + ", " + f + ");\n";
        out += ind() + f + " = false;\n";
      }
    }
    return out;
  }

  std::string stmtDispatch(Stmt* s) {
    if (!masks_.empty()) return stmtMasked(s);
    if (s->usesDeriv) {
      switch (s->kind) {
        case StmtKind::If:
          if (!gridUniform(s->exprs[0].get()) || escapes(s)) return maskedIf(s);
          break;
        case StmtKind::While:
        case StmtKind::For:
          return maskedLoop(s);
        case StmtKind::Illuminance:
          return illuminance(s, true);
        case StmtKind::Illuminate:
        case StmtKind::Solar:
          return illuminate(s, true);
        case StmtKind::Expr:
        case StmtKind::Decl:
        case StmtKind::Return: {
          // Derivatives are taken before the statement, never inside ?:, && or ||.
          std::vector<std::string> pre;
          hoist_ = &pre;
          std::string body = stmtPlain(s);
          hoist_ = nullptr;
          return withHoist(pre) + body;
        }
        default:
          break;
      }
    }
    return stmtPlain(s);
  }

  std::string stmtPlain(Stmt* s) {
    bool vary = varyingStmt(s);
    if (vary) ++nativeVarying_;
    std::string out = stmtPlainInner(s);
    if (vary) --nativeVarying_;
    return out;
  }
  std::string stmtPlainInner(Stmt* s) {
    std::string out;
    switch (s->kind) {
      case StmtKind::Block:
        out += ind() + "{\n";
        ++indent_;
        out += blockBody(s);
        --indent_;
        out += ind() + "}\n";
        break;
      case StmtKind::Expr: {
        std::string e = ex(s->exprs[0].get(), Type());
        if (!e.empty()) out += ind() + e + ";\n";
        break;
      }
      case StmtKind::Decl:
        for (VarDecl* v : s->decls) out += declStmt(v);
        break;
      case StmtKind::Extern:
      case StmtKind::FuncDef:
        break;
      case StmtKind::If: {
        out += ind() + "if (" + ex(s->exprs[0].get(), Type(TypeKind::Bool)) + ") {\n";
        ++indent_;
        out += stmtInBlock(s->body[0].get());
        --indent_;
        out += ind() + "}";
        if (s->body.size() > 1) {
          out += " else {\n";
          ++indent_;
          out += stmtInBlock(s->body[1].get());
          --indent_;
          out += ind() + "}";
        }
        out += "\n";
        break;
      }
      case StmtKind::While: {
        out += loopPrologue(s);
        out += ind() + "while (" + ex(s->exprs[0].get(), Type(TypeKind::Bool)) + ") {\n";
        out += loopBody(s, s->body[0].get());
        out += ind() + "}\n";
        out += loopEpilogue(s);
        break;
      }
      case StmtKind::For: {
        out += ind() + "{\n";
        ++indent_;
        if (s->init) out += stmt(s->init.get());
        out += loopPrologue(s);
        std::string c = s->exprs[0] ? ex(s->exprs[0].get(), Type(TypeKind::Bool)) : "true";
        std::string st = s->exprs[1] ? ex(s->exprs[1].get(), Type()) : "";
        out += ind() + "for (; " + c + "; " + st + ") {\n";
        out += loopBody(s, s->body[0].get());
        out += ind() + "}\n";
        out += loopEpilogue(s);
        --indent_;
        out += ind() + "}\n";
        break;
      }
      case StmtKind::Break:
      case StmtKind::Continue: {
        bool brk = s->kind == StmtKind::Break;
        if (s->level <= 1 || int(loops_.size()) < s->level) {
          out += ind() + (brk ? "break;\n" : "continue;\n");
        } else {
          LoopInfo& t = loops_[loops_.size() - size_t(s->level)];
          out += ind() + (brk ? "tsl_brk" : "tsl_cnt") + std::to_string(t.id) + " = true; break;\n";
        }
        break;
      }
      case StmtKind::Return: {
        if (func_->isShader) {
          out += ind() + (kind_ == ShaderKind::Light ? "return tsl_lit;\n" : "return;\n");
        } else if (s->exprs.empty()) {
          out += ind() + "return;\n";
        } else {
          out += ind() + "return " + ex(s->exprs[0].get(), func_->ret) + ";\n";
        }
        break;
      }
      case StmtKind::Illuminance:
        out += illuminance(s, false);
        break;
      case StmtKind::Illuminate:
      case StmtKind::Solar:
        out += illuminate(s, false);
        break;
    }
    return out;
  }

  // ---- masked execution ------------------------------------------------------------------
  std::string stmtMasked(Stmt* s) {
    std::string out;
    switch (s->kind) {
      case StmtKind::Block: {
        out += ind() + "{\n";
        ++indent_;
        for (auto& c : s->body) out += stmtMasked(c.get());
        --indent_;
        out += ind() + "}\n";
        return out;
      }
      case StmtKind::Decl: {
        // Fresh variables: initialising them on every lane is harmless.
        std::vector<std::string> pre;
        hoist_ = &pre;
        for (VarDecl* v : s->decls) out += declStmt(v);
        hoist_ = nullptr;
        return withHoist(pre) + out;
      }
      case StmtKind::Extern:
      case StmtKind::FuncDef:
        return "";
      case StmtKind::Expr: {
        std::vector<std::string> pre;
        hoist_ = &pre;
        std::string e = ex(s->exprs[0].get(), Type());
        hoist_ = nullptr;
        out += withHoist(pre);
        if (!e.empty()) out += ind() + "if (" + guard() + ") " + e + ";\n";
        return out;
      }
      case StmtKind::If:
        if (!s->usesDeriv && !escapes(s) && !containsReturn(s)) return guarded(s);
        return maskedIf(s);
      case StmtKind::While:
      case StmtKind::For:
        if (!s->usesDeriv && !escapes(s) && !containsReturn(s)) return guarded(s);
        return maskedLoop(s);
      case StmtKind::Illuminance:
        return illuminance(s, true);
      case StmtKind::Illuminate:
      case StmtKind::Solar:
        return illuminate(s, true);
      case StmtKind::Break:
      case StmtKind::Continue: {
        bool brk = s->kind == StmtKind::Break;
        int level = std::min<int>(s->level, int(loops_.size()));
        std::string body;
        for (int i = 0; i < level; ++i) {
          LoopInfo& L = loops_[loops_.size() - 1 - size_t(i)];
          if (!L.masked) {
            d_.error(s->loc, std::string(brk ? "break" : "continue") +
                                 " out of a loop that the generated code runs unmasked, from "
                                 "code that takes derivatives under varying conditions: not "
                                 "supported");
            break;
          }
          bool target = i == level - 1;
          body += (!brk && target) ? L.cc + " = false; " : L.lm + " = false; ";
        }
        out += ind() + "if (" + guard() + ") { " + body + "}\n";
        return out;
      }
      case StmtKind::Return: {
        std::vector<std::string> pre;
        hoist_ = &pre;
        std::string v;
        if (!s->exprs.empty() && !func_->isShader) v = ex(s->exprs[0].get(), func_->ret);
        hoist_ = nullptr;
        out += withHoist(pre);
        out += ind() + "if (" + guard() + ") { " + (v.empty() ? "" : "tsl_rv = " + v + "; ") +
               "tsl_rt = true; }\n";
        return out;
      }
    }
    return out;
  }
  // A statement without neighbour exchange or early exits inside masked code: plain GLSL
  // under the lane mask.
  std::string guarded(Stmt* s) {
    std::vector<std::string> saved;
    saved.swap(masks_);
    std::string g;
    for (auto& m : saved) g += (g.empty() ? "" : " && ") + m;
    std::string out = ind() + "if (" + (g.empty() ? "true" : g) + ") {\n";
    ++indent_;
    out += stmtPlain(s);
    --indent_;
    out += ind() + "}\n";
    masks_.swap(saved);
    return out;
  }

  std::string maskedIf(Stmt* s) {
    std::string out;
    std::vector<std::string> pre;
    hoist_ = &pre;
    std::string c = ex(s->exprs[0].get(), Type(TypeKind::Bool));
    hoist_ = nullptr;
    out += withHoist(pre);
    std::string cv = tmp("c");
    out += ind() + "bool " + cv + " = " + c + ";\n";
    masks_.push_back(cv);
    out += stmtMasked(s->body[0].get());
    masks_.pop_back();
    if (s->body.size() > 1) {
      masks_.push_back("!" + cv);
      out += stmtMasked(s->body[1].get());
      masks_.pop_back();
    }
    return out;
  }

  std::string maskedLoop(Stmt* s) {
    std::string out = ind() + "{\n";
    ++indent_;
    if (s->kind == StmtKind::For && s->init) out += stmtMasked(s->init.get());
    int id = ++tmp_;
    std::string lm = "tsl_lm" + std::to_string(id), cc = "tsl_cc" + std::to_string(id);
    out += ind() + "bool " + lm + " = " + guard() + ";\n";
    out += ind() + "while (true) {\n";
    ++indent_;
    Expr* cond = s->exprs[0].get();
    if (cond) {
      std::vector<std::string> pre;
      hoist_ = &pre;
      std::string c = ex(cond, Type(TypeKind::Bool));
      hoist_ = nullptr;
      out += withHoist(pre);
      out += ind() + lm + " = " + lm + " && " + c + ";\n";
    }
    out += ind() + "if (!tsl_any(" + lm + ")) break;\n";
    out += ind() + "bool " + cc + " = true;\n";
    LoopInfo li{s, id, false, false, true, {}, {}};
    li.masked = true;
    li.lm = lm;
    li.cc = cc;
    loops_.push_back(li);
    std::vector<std::string> saved = masks_;
    masks_.push_back(lm);
    masks_.push_back(cc);
    out += stmtMasked(s->body[0].get());
    masks_.pop_back();  // the step runs for lanes that continued
    if (s->kind == StmtKind::For && s->exprs[1]) {
      std::vector<std::string> pre;
      hoist_ = &pre;
      std::string st = ex(s->exprs[1].get(), Type());
      hoist_ = nullptr;
      out += withHoist(pre);
      if (!st.empty()) out += ind() + "if (" + guard() + ") " + st + ";\n";
    }
    masks_ = saved;
    loops_.pop_back();
    --indent_;
    out += ind() + "}\n";
    --indent_;
    out += ind() + "}\n";
    return out;
  }
  std::string stmtInBlock(Stmt* s) {
    if (s->kind == StmtKind::Block) return blockBody(s);
    return stmt(s);
  }

  std::string loopPrologue(Stmt* s) {
    int id = ++tmp_;
    loops_.push_back(
        LoopInfo{s, id, breakTargets_.count(s) > 0, continueTargets_.count(s) > 0, false, {}, {}});
    std::string out;
    if (loops_.back().targetBreak)
      out += ind() + "bool tsl_brk" + std::to_string(id) + " = false;\n";
    if (loops_.back().targetContinue)
      out += ind() + "bool tsl_cnt" + std::to_string(id) + " = false;\n";
    return out;
  }
  // Body of a loop, with the checks that carry multi-level break/continue outwards after
  // every inner loop (see innerLoopExit).
  std::string loopBody(Stmt* loop, Stmt* body) {
    (void)loop;
    std::string out;
    ++indent_;
    if (loops_.back().targetContinue)
      out += ind() + "tsl_cnt" + std::to_string(loops_.back().id) + " = false;\n";
    out += stmtInBlock(body);
    --indent_;
    return out;
  }
  std::string loopEpilogue(Stmt* s) {
    (void)s;
    LoopInfo me = loops_.back();
    loops_.pop_back();
    std::string out;
    // After this loop ends, pass multi-level exits on to the enclosing loops.
    for (size_t i = 0; i < loops_.size(); ++i) {
      const LoopInfo& outer = loops_[i];
      bool direct = i + 1 == loops_.size();
      if (outer.targetBreak) out += ind() + "if (tsl_brk" + std::to_string(outer.id) + ") break;\n";
      if (outer.targetContinue)
        out += ind() + "if (tsl_cnt" + std::to_string(outer.id) + ") " +
               (direct ? "continue;\n" : "break;\n");
    }
    (void)me;
    return out;
  }

  std::string declStmt(VarDecl* v) {
    std::string out;
    if (v->anyPointAssign) out += ind() + v->glsl + "_as = false;\n";
    Type el = v->type.element();
    std::string prefix = v->moduleScope ? "" : declare(v->type, v->glsl);
    if (v->hasArrayInit) {
      if (!v->moduleScope) out += ind() + prefix + ";\n";
      int n = v->type.arraySize;
      for (int e = 0; e < n; ++e)
        out += ind() + v->glsl + "[" + std::to_string(e) + "] = " +
               (e < int(v->arrayInit.size()) ? ex(v->arrayInit[size_t(e)].get(), el) : zeroOf(el)) +
               ";\n";
      return out;
    }
    if (v->init) {
      std::string val = hoistOn_ && gridConstantLocal(v) ? uniformValue(v->init.get(), v->type, v)
                                                         : ex(v->init.get(), v->type);
      out += ind() + (v->moduleScope ? v->glsl : prefix) + " = " + val + ";\n";
    } else if (!v->moduleScope) {
      // SL leaves it undefined; zero keeps GLSL deterministic.
      if (v->type.arraySize > 0)
        out += ind() + prefix + ";\n";
      else
        out += ind() + prefix + " = " + zeroOf(v->type) + ";\n";
    } else if (v->type.arraySize == 0) {
      out += ind() + v->glsl + " = " + zeroOf(v->type) + ";\n";
    }
    return out;
  }

  // ------------------------------------------------------------------------------------
  // Spaces. from(): space -> current; to(): current -> space.
  std::string spaceMatrix(Expr* name, bool toSpace) {
    if (name->kind == ExprKind::String) return spaceMatrixLiteral(name->text, toSpace);
    std::string id = ex(name, Type(TypeKind::String));
    return toSpace ? "tsl_toSpaceDyn(" + id + ")" : "inverse(tsl_toSpaceDyn(" + id + "))";
  }
  std::string spaceMatrixLiteral(const std::string& n, bool toSpace) {
    auto pair = [&](const std::string& fwdFromCurrent) {
      return toSpace ? fwdFromCurrent : "inverse(" + fwdFromCurrent + ")";
    };
    if (n == "current" || n == "camera") return "mat4(1.0)";
    if (n == "shader") {
      std::string m = "tsl_matrices[tsl_shaderMat]";  // shader -> current
      return toSpace ? "inverse(" + m + ")" : m;
    }
    if (n == "object") {
      std::string m = "tsl_matrices[tsl_grid.objectToCurrent]";
      return toSpace ? "inverse(" + m + ")" : m;
    }
    if (n == "world")
      return toSpace ? "tsl_matrices[TSL_MATRIX_CURRENT_TO_WORLD]"
                     : "tsl_matrices[TSL_MATRIX_WORLD_TO_CURRENT]";
    if (n == "screen") return pair("tsl_matrices[TSL_MATRIX_CURRENT_TO_SCREEN]");
    if (n == "NDC") return pair("tsl_matrices[TSL_MATRIX_CURRENT_TO_NDC]");
    if (n == "raster") return pair("tsl_matrices[TSL_MATRIX_CURRENT_TO_RASTER]");
    return pair("tsl_toSpace(" + u32(intern(n)) + ")");
  }
  std::string xform(const Type& t, const std::string& m, const std::string& x) {
    if (m == "mat4(1.0)") return x;
    if (t.kind == TypeKind::Vector) return "tsl_transform_vector(" + m + ", " + x + ")";
    if (t.kind == TypeKind::Normal) return "tsl_transform_normal(" + m + ", " + x + ")";
    return "tsl_transform_point(" + m + ", " + x + ")";
  }

  // ------------------------------------------------------------------------------------
  std::string conv(const std::string& s, const Type& from, const Type& to) {
    if (to.kind == TypeKind::Error || from.kind == TypeKind::Error || from.isArray()) return s;
    if (from.kind == to.kind) return s;
    if (from.kind == TypeKind::Bool && to.kind == TypeKind::Float) return "(" + s + " ? 1.0 : 0.0)";
    if (from.kind == TypeKind::Float && to.kind == TypeKind::Bool) return "(" + s + " != 0.0)";
    if (from.kind == TypeKind::Bool && to.isTriple()) return "vec3(" + s + " ? 1.0 : 0.0)";
    if (from.kind == TypeKind::Float && to.isTriple()) return "vec3(" + s + ")";
    if (from.kind == TypeKind::Float && to.kind == TypeKind::Matrix) return "mat4(" + s + ")";
    return s;
  }
  std::string ex(Expr* e, const Type& to) { return conv(exNatural(e), e->type, to); }

  std::string exNatural(Expr* e) {
    // Strings and conditions known for this instance are constants (no per-point work).
    if (e->kind != ExprKind::String && e->kind != ExprKind::Number) {
      std::string fs;
      bool fb;
      if (e->type.is(TypeKind::String) && folder().str(e, &fs)) return u32(intern(fs));
      if (e->type.is(TypeKind::Bool) && folder().truth(e, &fb)) return fb ? "true" : "false";
    }
    if (hoistOn_ && e->kind != ExprKind::Ident && prologueType(e->type) && prologueValue(e) &&
        costly(e))
      return uniformValue(e, e->type, nullptr);
    switch (e->kind) {
      case ExprKind::Number:
        return flt(e->number);
      case ExprKind::String:
        return u32(intern(e->text));
      case ExprKind::Ident:
        return identName(e->var);
      case ExprKind::Unary:
        if (e->text == "!") return "(!" + ex(e->args[0].get(), Type(TypeKind::Bool)) + ")";
        return "(-" + ex(e->args[0].get(), e->type) + ")";
      case ExprKind::Binary:
        return binary(e);
      case ExprKind::Assign:
        return assign(e);
      case ExprKind::IncDec:
        return e->postfix ? "(" + ex(e->args[0].get(), Type()) + e->text + ")"
                          : "(" + e->text + ex(e->args[0].get(), Type()) + ")";
      case ExprKind::Ternary:
        if (bool c; folder().truth(e->args[0].get(), &c))
          return ex(e->args[c ? 1 : 2].get(), e->type);
        return "(" + ex(e->args[0].get(), Type(TypeKind::Bool)) + " ? " +
               ex(e->args[1].get(), e->type) + " : " + ex(e->args[2].get(), e->type) + ")";
      case ExprKind::Index: {
        std::string base = ex(e->args[0].get(), Type());
        return base + "[clamp(int(" + ex(e->args[1].get(), Type(TypeKind::Float)) + "), 0, " +
               base + ".length() - 1)]";
      }
      case ExprKind::Tuple: {
        std::string s = e->args.size() == 16 ? "mat4(" : "vec3(";
        for (size_t i = 0; i < e->args.size(); ++i)
          s += (i ? ", " : "") + ex(e->args[i].get(), Type(TypeKind::Float));
        return s + ")";
      }
      case ExprKind::Cast:
        return cast(e);
      case ExprKind::Call:
        return call(e);
    }
    return "0.0";
  }

  std::string identName(VarDecl* v) {
    if (!v) return "0.0";
    if (v->role == VarRole::Global && v->moduleScope && kind_ == ShaderKind::Light &&
        lightGlobal(v->name))
      return "l_" + v->name;
    return v->glsl;
  }

  std::string cast(Expr* e) {
    Expr* a = e->args[0].get();
    Type to = e->castType;
    if (!e->hasSpace) return ex(a, to);
    if (to.kind == TypeKind::Color) {
      std::string x = ex(a, to);
      if (e->text == "rgb" || e->text == "RGB") return x;
      return "tsl_ctransform(" + colorCodeOf(e->text, e->loc) + ", TSL_CS_RGB, " + x + ")";
    }
    if (to.kind == TypeKind::Matrix) {
      std::string m = spaceMatrixLiteral(e->text, true);
      return "(" + ex(a, to) + " * " + m + ")";
    }
    return xform(to, spaceMatrixLiteral(e->text, false), ex(a, to));
  }

  std::string binary(Expr* e) {
    const std::string& op = e->text;
    Expr* l = e->args[0].get();
    Expr* r = e->args[1].get();
    if (op == "&&" || op == "||")
      return "(" + ex(l, Type(TypeKind::Bool)) + " " + op + " " + ex(r, Type(TypeKind::Bool)) + ")";
    if (op == "<" || op == ">" || op == "<=" || op == ">=")
      return "(" + ex(l, Type(TypeKind::Float)) + " " + op + " " + ex(r, Type(TypeKind::Float)) +
             ")";
    if (op == "==" || op == "!=") {
      Type t = l->type;
      if (l->type.is(TypeKind::Float) && (r->type.isTriple() || r->type.is(TypeKind::Matrix)))
        t = r->type;
      if (l->type.kind == TypeKind::Bool) t = Type(TypeKind::Float);
      return "(" + ex(l, t) + " " + op + " " + ex(r, t) + ")";
    }
    if (op == ".") return "dot(" + ex(l, Type()) + ", " + ex(r, Type()) + ")";
    if (op == "^") return "cross(" + ex(l, Type()) + ", " + ex(r, Type()) + ")";
    bool lm = l->type.is(TypeKind::Matrix), rm = r->type.is(TypeKind::Matrix);
    std::string L = ex(l, Type()), R = ex(r, Type());
    if (lm || rm) {
      if (op == "*") return lm && rm ? "(" + R + " * " + L + ")" : "(" + L + " * " + R + ")";
      if (op == "/") {
        if (lm && rm) return "(inverse(" + R + ") * " + L + ")";
        if (rm) return "(" + L + " * inverse(" + R + "))";
        return "(" + L + " / " + R + ")";
      }
      if (!lm) L = "mat4(" + L + ")";  // SL promotes the float to a matrix (diagonal)
      if (!rm) R = "mat4(" + R + ")";
      return "(" + L + " " + op + " " + R + ")";
    }
    if (l->type.kind == TypeKind::Bool) L = conv(L, l->type, Type(TypeKind::Float));
    if (r->type.kind == TypeKind::Bool) R = conv(R, r->type, Type(TypeKind::Float));
    return "(" + L + " " + op + " " + R + ")";
  }

  std::string assign(Expr* e) {
    std::string a = assignPlain(e);
    VarDecl* v = e->args[0]->kind == ExprKind::Ident ? e->args[0]->var : nullptr;
    if (v && v->anyPointAssign) return "(" + v->glsl + "_as = true, " + a + ")";
    return a;
  }
  std::string assignPlain(Expr* e) {
    Expr* l = e->args[0].get();
    Expr* r = e->args[1].get();
    std::string L = ex(l, Type());
    if (e->text == "=") return "(" + L + " = " + ex(r, l->type) + ")";
    if (l->type.is(TypeKind::Matrix)) {
      if (e->text == "*=" && r->type.is(TypeKind::Matrix))
        return "(" + L + " = " + ex(r, Type()) + " * " + L + ")";
      if (e->text == "/=" && r->type.is(TypeKind::Matrix))
        return "(" + L + " = inverse(" + ex(r, Type()) + ") * " + L + ")";
    }
    std::string R = ex(r, Type());
    if (r->type.kind == TypeKind::Bool) R = conv(R, r->type, Type(TypeKind::Float));
    return "(" + L + " " + e->text + " " + R + ")";
  }

  // ------------------------------------------------------------------------------------
  std::set<std::string> rayWarned_;
  std::string call(Expr* e) {
    if (!e->func && (e->text == "trace" || e->text == "visibility" || e->text == "rayhittest") &&
        rayWarned_.insert(e->text).second)
      d_.warning(e->loc, e->text +
                             "() needs ray tracing, which Tessera does not have yet: it "
                             "returns the no-hit value (" +
                             (e->text == "trace"        ? "black"
                              : e->text == "visibility" ? "visible"
                                                        : "1e30") +
                             ")");
    std::string c;
    bool exchange = false;  // the call takes part in a neighbour exchange (barriers)
    if (e->func) {
      c = userCall(e);
      exchange = e->func->usesDeriv;
    } else if (e->builtin < 0) {
      return "0.0";
    } else {
      const BuiltinOverload& o = builtinTable()[e->builtin];
      exchange = (o.flags & kDeriv) != 0;
      c = (!(o.flags & kSpecial) && !o.glsl.empty()) ? templ(e, o) : special(e, o);
    }
    if (!exchange || !hoist_ || c.empty()) return c;
    // Evaluated by every lane before the statement (see stmt()).
    if (e->type.kind == TypeKind::Void) {
      hoist_->push_back(c + ";");
      return "";
    }
    std::string t = tmp("x");
    hoist_->push_back(glslType(e->type) + " " + t + " = " + c + ";");
    return t;
  }

  std::string userCall(Expr* e) {
    FuncDecl* f = e->func;
    bool maskedCall = f->usesDeriv && !masks_.empty();
    std::string s = f->glsl + (maskedCall ? "_m(" + guard() : "(");
    bool first = !maskedCall;
    for (size_t i = 0; i < f->formals.size(); ++i) {
      VarDecl* p = f->formals[i];
      std::string a = p->output ? ex(e->args[i].get(), Type()) : ex(e->args[i].get(), p->type);
      if (p->type.arraySize < 0) {
        // Indeterminate-length formal: passed as a 64-element array.
        Type at = e->args[i]->type;
        int n = at.arraySize;
        std::string c = glslType(at.element()) + "[64](";
        for (int k = 0; k < 64; ++k)
          c += (k ? ", " : "") + (k < n ? a + "[" + std::to_string(k) + "]" : zeroOf(at.element()));
        a = c + ")";
      }
      s += (first ? "" : ", ") + a;
      first = false;
    }
    for (VarDecl* c : f->captures) {
      s += (first ? "" : ", ") + c->glsl;
      first = false;
    }
    return s + ")";
  }

  std::string templ(Expr* e, const BuiltinOverload& o) {
    std::vector<std::string> a;
    for (size_t i = 0; i < e->args.size(); ++i) {
      Type want = o.args.empty() ? Type() : o.args[std::min(i, o.args.size() - 1)];
      bool out = ((o.flags & kOutputFirst) && i == 0) || (o.flags & kOutputLast);
      a.push_back(out ? ex(e->args[i].get(), Type()) : ex(e->args[i].get(), want));
    }
    if ((o.flags & kVariadic) && a.size() > o.args.size()) {
      // min(a, b, c, ...) = min(min(a, b), c) ...
      std::string acc = a[0];
      for (size_t i = 1; i < a.size(); ++i) {
        std::string t = o.glsl;
        replaceAll(t, "$0", acc);
        replaceAll(t, "$1", a[i]);
        acc = t;
      }
      return acc;
    }
    std::string t = o.glsl;
    if (e->uniformRandom) replaceAll(t, "tsl_rng", "tsl_urng");
    for (int i = int(a.size()) - 1; i >= 0; --i)
      replaceAll(t, "$" + std::to_string(i), a[size_t(i)]);
    if (o.ret.kind == TypeKind::Void) return "(" + t + ")";
    return t;
  }
  static void replaceAll(std::string& s, const std::string& from, const std::string& to) {
    size_t p = 0;
    while ((p = s.find(from, p)) != std::string::npos) {
      s.replace(p, from.size(), to);
      p += to.size();
    }
  }

  const VarDecl* memberParam(GroupMember* m, const std::string& name) {
    if (!m) return nullptr;
    for (VarDecl* v : m->module->shader->formals)
      if (v->name == name) return v;
    return nullptr;
  }
  bool msgCompatible(const Type& a, const Type& b) {
    if (a.isArray() || b.isArray()) return a == b;
    return a.kind == b.kind || (a.isTriple() && b.isTriple());
  }

  std::string special(Expr* e, const BuiltinOverload& o) {
    const std::string& n = e->text;
    auto A = [&](size_t i, const Type& t) { return ex(e->args[i].get(), t); };
    auto isF = [&](size_t i) { return e->args[i]->type.is(TypeKind::Float); };
    if (n == "Du" || n == "Dv") {
      return std::string("tsl_") + n + (isF(0) ? "1(" : "3(") + A(0, Type()) + ")";
    }
    if (n == "Deriv")
      return std::string("tsl_Deriv") + (isF(0) ? "1(" : "3(") + A(0, Type()) + ", " +
             A(1, Type(TypeKind::Float)) + ")";
    if (n == "area") return "tsl_area(" + A(0, Type(TypeKind::Point)) + ")";
    if (n == "calculatenormal") return "tsl_calculatenormal(" + A(0, Type(TypeKind::Point)) + ")";
    if (n == "filterstep") {
      bool three = e->args.size() >= 3 && isF(2);
      size_t p = three ? 3 : 2;
      std::string width = "1.0", filter = "TSL_FILTER_CATMULLROM";
      for (; p + 1 < e->args.size(); p += 2) {
        Expr* name = e->args[p].get();
        std::string pn = name->kind == ExprKind::String ? name->text : "";
        if (pn == "width" || pn == "swidth")
          width = A(p + 1, Type(TypeKind::Float));
        else if (pn == "filter")
          filter = filterCode(e->args[p + 1].get());
        else if (!pn.empty())
          d_.warning(name->loc, "filterstep() ignores parameter \"" + pn + "\"");
      }
      if (three)
        return "tsl_filterstep3W(" + filter + ", " + A(0, Type(TypeKind::Float)) + ", " +
               A(1, Type(TypeKind::Float)) + ", " + A(2, Type(TypeKind::Float)) + ", " + width +
               ")";
      return "tsl_filterstepW(" + filter + ", " + A(0, Type(TypeKind::Float)) + ", " +
             A(1, Type(TypeKind::Float)) + ", " + width + ")";
    }
    if (n == "ambient") return "tsl_ambient()";
    if (n == "diffuse") return "tsl_diffuse(" + A(0, Type(TypeKind::Normal)) + ")";
    if (n == "specular")
      return "tsl_specular(" + A(0, Type(TypeKind::Normal)) + ", " + A(1, Type(TypeKind::Vector)) +
             ", " + A(2, Type(TypeKind::Float)) + ")";
    if (n == "phong")
      return "tsl_phong(" + A(0, Type(TypeKind::Normal)) + ", " + A(1, Type(TypeKind::Vector)) +
             ", " + A(2, Type(TypeKind::Float)) + ")";
    if (n == "transform" || n == "vtransform" || n == "ntransform") {
      size_t k = e->args.size();
      Type t = n == "transform"    ? e->type
               : n == "vtransform" ? Type(TypeKind::Vector)
                                   : Type(TypeKind::Normal);
      std::string x = A(k - 1, Type(TypeKind::Point));
      std::string m;
      if (k == 2) {
        if (e->args[0]->type.is(TypeKind::Matrix))
          m = A(0, Type());
        else
          m = spaceMatrix(e->args[0].get(), true);
      } else if (k == 3) {
        std::string from = spaceMatrix(e->args[0].get(), false);
        std::string to = e->args[1]->type.is(TypeKind::Matrix)
                             ? A(1, Type())
                             : spaceMatrix(e->args[1].get(), true);
        m = to == "mat4(1.0)" ? from : from == "mat4(1.0)" ? to : "(" + to + " * " + from + ")";
      } else {
        return x;
      }
      return xform(t, m, x);
    }
    if (n == "ctransform") {
      if (e->args.size() == 2)
        return "tsl_ctransform(TSL_CS_RGB, " + colorCode(e->args[0].get()) + ", " +
               A(1, Type(TypeKind::Color)) + ")";
      return "tsl_ctransform(" + colorCode(e->args[0].get()) + ", " + colorCode(e->args[1].get()) +
             ", " + A(2, Type(TypeKind::Color)) + ")";
    }
    if (n == "noise" || n == "pnoise" || n == "cellnoise") return noiseCall(e);
    if (n == "spline") return splineCall(e);
    if (n == "texture" || n == "environment" || n == "bump") {
      // Texture sampling is the texture issue's; until then lookups return black.
      return e->type.is(TypeKind::Float) ? "0.0" : "vec3(0.0)";
    }
    if (n == "shadow") return "0.0";
    if (QueryFunction qf; queryFunctionOf(n, &qf)) return hostQuery(e, qf);
    if (n == "printf") {
      // A record in the messages buffer (shading_abi.h); the host formats it.
      std::string sig, args = A(0, Type(TypeKind::String));
      for (size_t i = 1; i < e->args.size(); ++i) {
        const Type& t = e->args[i]->type;
        char c = t.is(TypeKind::String)   ? 's'
                 : t.is(TypeKind::Matrix) ? 'm'
                 : t.isTriple()           ? 'v'
                                          : 'f';
        sig += c;
        args += ", " + A(i, c == 'f' ? Type(TypeKind::Float) : Type());
      }
      printfSigs_.insert(sig);
      return "tsl_printf_" + (sig.empty() ? std::string("0") : sig) + "(" + args + ")";
    }
    if (n == "concat" || n == "format") {
      std::string folded;
      if (foldString(e, &folded)) return u32(intern(folded));
      warnUnresolved(e);
      return u32(intern(""));
    }
    if (n == "match") {
      // A regular expression found anywhere in the subject (both known when linking).
      std::string pattern, subject;
      if (folder().str(e->args[0].get(), &pattern) && folder().str(e->args[1].get(), &subject)) {
        bool found = false;
        if (!matchSL(pattern, subject, &found))
          d_.error(e->args[0]->loc, "match(): invalid regular expression \"" + pattern + "\"");
        return found ? "1.0" : "0.0";
      }
      warnUnresolved(e);
      return "0.0";
    }
    if (n == "shadername") {
      if (e->args.empty()) return u32(intern(cur_->module->shader->name));
      if (e->args[0]->kind == ExprKind::String) {
        const std::string& w = e->args[0]->text;
        GroupMember* m = w == "surface"        ? g_.surface
                         : w == "displacement" ? g_.displacement
                         : w == "atmosphere"   ? g_.atmosphere
                                               : nullptr;
        return u32(intern(m ? m->module->shader->name : ""));
      }
      return u32(intern(""));
    }
    if (n == "arraylength")
      return flt(e->args[0]->type.arraySize > 0 ? e->args[0]->type.arraySize : 0);
    if (n == "surface" || n == "displacement" || n == "atmosphere") {
      GroupMember* m = n == "surface"        ? g_.surface
                       : n == "displacement" ? g_.displacement
                                             : g_.atmosphere;
      const VarDecl* p = memberParam(m, e->args[0]->text);
      Expr* out = e->args[1].get();
      if (!p || !msgCompatible(p->type, out->type)) return "0.0";
      if (!p->varying == false && out->var && !out->var->varying) return "0.0";
      return "(" + messageCopy(out, p->glsl, p->type) + ", 1.0)";
    }
    if (n == "lightsource") {
      Expr* out = e->args[1].get();
      std::string s = "0.0";
      for (size_t i = g_.lights.size(); i-- > 0;) {
        const VarDecl* p = memberParam(g_.lights[i], e->args[0]->text);
        if (!p || !msgCompatible(p->type, out->type)) continue;
        if (p->varying && out->var && !out->var->varying) continue;  // varying into uniform fails
        s = "(tsl_curLightType == " + u32(uint32_t(i)) + " ? (" +
            messageCopy(out, p->glsl, p->type) + ", 1.0) : " + s + ")";
      }
      return s;
    }
    if (n == "incident" || n == "opposite") return "0.0";
    (void)o;
    return "0.0";
  }
  // attribute(), option(), rendererinfo(), textureinfo(): answered by the host per primitive
  // and frame; the name is a literal (or folds to one) or a uniform string parameter.
  QueryCollector queries_;
  std::string hostQuery(Expr* e, QueryFunction f) {
    HostQuery q;
    q.function = f;
    Expr* name = e->args[0].get();
    Expr* out = e->args.back().get();
    if (e->args.size() != (f == QueryFunction::TextureInfo ? 3u : 2u) ||
        !queryType(out->type, &q.type, &q.arraySize))
      return "0.0";
    if (f == QueryFunction::TextureInfo) {
      if (e->args[1]->kind != ExprKind::String) {
        d_.warning(e->args[1]->loc, "textureinfo() needs a literal field name: it returns 0");
        return "0.0";
      }
      q.dataName = e->args[1]->text;
    }
    VarDecl* v = name->kind == ExprKind::Ident ? name->var : nullptr;
    if (folder().str(name, &q.name)) {
      // Known when linking: a literal, a constant local, concat/format of those, or a
      // parameter the group is specialised on.
    } else if (v && v->role == VarRole::ShaderParam && !v->varying && v->paramIndex >= 0 &&
               v->type.is(TypeKind::String) && kind_ != ShaderKind::Light) {
      q.nameShader = kind_;
      q.nameParam = v->paramIndex;
    } else {
      d_.warning(name->loc, std::string(toString(f)) +
                                "() of a name that is neither known when linking nor a uniform "
                                "string parameter of the shader: it returns 0");
      return "0.0";
    }
    return queryReadCode(queries_.add(q), out->type, ex(out, Type()));
  }
  std::string messageCopy(Expr* out, const std::string& src, const Type& t) {
    if (t.isArray()) {
      std::string s;
      for (int i = 0; i < t.arraySize; ++i)
        s += (i ? ", " : "") + ex(out, Type()) + "[" + std::to_string(i) + "] = " + src + "[" +
             std::to_string(i) + "]";
      return s;
    }
    return ex(out, Type()) + " = " + src;
  }

  std::string colorCodeOf(const std::string& s, SrcLoc loc) {
    if (s == "rgb" || s == "RGB") return "TSL_CS_RGB";
    if (s == "hsv") return "TSL_CS_HSV";
    if (s == "hsl") return "TSL_CS_HSL";
    if (s == "xyz" || s == "XYZ") return "TSL_CS_XYZ";
    if (s == "xyY") return "TSL_CS_XYY";
    if (s == "YIQ") return "TSL_CS_YIQ";
    d_.warning(loc, "unknown colour space \"" + s + "\": treated as rgb");
    return "TSL_CS_RGB";
  }
  std::string colorCode(Expr* e) {
    if (e->kind == ExprKind::String) return colorCodeOf(e->text, e->loc);
    needColorDyn_ = true;
    return "tsl_colorSpaceCode(" + ex(e, Type(TypeKind::String)) + ")";
  }
  std::string filterCode(Expr* e) {
    if (e->kind == ExprKind::String) {
      const std::string& s = e->text;
      if (s == "box") return "TSL_FILTER_BOX";
      if (s == "triangle") return "TSL_FILTER_TRIANGLE";
      if (s == "gaussian") return "TSL_FILTER_GAUSSIAN";
      if (s != "catmull-rom") d_.warning(e->loc, "unknown filter \"" + s + "\": using catmull-rom");
      return "TSL_FILTER_CATMULLROM";
    }
    needFilterDyn_ = true;
    return "tsl_filterCode(" + ex(e, Type(TypeKind::String)) + ")";
  }
  bool needColorDyn_ = false, needFilterDyn_ = false, needSplineBasis_ = false;
  std::set<std::string> printfSigs_;
  std::set<std::pair<int, bool>> splineHelpers_;

  bool foldString(Expr* e, std::string* out) { return folder().str(e, out); }
  // A string operation that cannot be resolved on the host. Varying operands are the
  // checker's error; here the operands are uniform but not known when linking: a function
  // parameter or a variable assigned after its declaration (the instance's parameters fold
  // when the group is specialised, so the standalone kernel says nothing about them).
  void warnUnresolved(Expr* e) {
    std::string dummy;
    bool fb;
    bool wouldFold =
        e->type.is(TypeKind::String) ? folder(true).str(e, &dummy) : folder(true).truth(e, &fb);
    if (wouldFold && !(cur_ && cur_->values)) return;
    d_.warning(e->loc, e->text +
                           "() of a value that is not known when the shading group is "
                           "linked (a function parameter, or a variable assigned after its "
                           "declaration): it gives " +
                           (e->type.is(TypeKind::String) ? "\"\"" : "0") +
                           "; strings are resolved on the host per shader instance");
  }

  std::string noiseCall(Expr* e) {
    // Run-time library (kernels/sl/README.md): tsl_<fn><dims>_<result>(args).
    const std::string& n = e->text;
    std::vector<std::string> a;
    for (auto& x : e->args) {
      bool f = x->type.is(TypeKind::Float);
      a.push_back(ex(x.get(), f ? Type(TypeKind::Float) : Type(TypeKind::Point)));
    }
    std::string res = e->type.is(TypeKind::Float) ? "f" : "v";
    std::string s = "tsl_" + n + "_" + res + "(";
    for (size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + a[i];
    return s + ")";
  }

  std::string splineCall(Expr* e) {
    size_t i = 0;
    std::string basis = "TSL_SPLINE_CATMULLROM";
    if (e->args[0]->type.is(TypeKind::String)) {
      i = 1;
      Expr* b = e->args[0].get();
      if (b->kind == ExprKind::String) {
        const std::string& s = b->text;
        basis = s == "catmull-rom"                    ? "TSL_SPLINE_CATMULLROM"
                : (s == "b-spline" || s == "bspline") ? "TSL_SPLINE_BSPLINE"
                : s == "bezier"                       ? "TSL_SPLINE_BEZIER"
                : s == "hermite"                      ? "TSL_SPLINE_HERMITE"
                : s == "linear"                       ? "TSL_SPLINE_LINEAR"
                : s == "power"                        ? "TSL_SPLINE_POWER"
                                                      : "";
        if (basis.empty()) {
          d_.warning(b->loc, "unknown spline basis \"" + s + "\": using catmull-rom");
          basis = "TSL_SPLINE_CATMULLROM";
        }
      } else {
        basis = "tsl_splineBasis(" + ex(b, Type()) + ")";
        needSplineBasis_ = true;
      }
    }
    std::string x = ex(e->args[i].get(), Type(TypeKind::Float));
    bool tri = e->type.isTriple();
    Type el = tri ? Type(TypeKind::Color) : Type(TypeKind::Float);
    std::string arr;
    int nk = 0;
    if (e->args[i + 1]->type.isArray()) {
      arr = ex(e->args[i + 1].get(), Type());
      nk = e->args[i + 1]->type.arraySize;
      if (nk < 0) {
        d_.error(e->loc, "spline() of an indeterminate-length array is not supported");
        nk = 4;
      }
    } else {
      nk = int(e->args.size() - i - 1);
      arr = std::string(tri ? "vec3" : "float") + "[" + std::to_string(nk) + "](";
      for (size_t j = i + 1; j < e->args.size(); ++j)
        arr += (j > i + 1 ? ", " : "") + ex(e->args[j].get(), el);
      arr += ")";
    }
    splineHelpers_.insert({nk, tri});
    return "tsl_spline" + std::to_string(nk) + (tri ? "_v(" : "_f(") + basis + ", " + x + ", " +
           arr + ")";
  }

  std::string helperFunctions() {
    std::string s;
    for (auto [n, tri] : splineHelpers_) {
      std::string T = tri ? "vec3" : "float", N = std::to_string(n);
      s += T + " tsl_spline" + N + (tri ? "_v" : "_f") + "(int basis, float x, " + T + " k[" + N +
           "]) {\n  float t;\n  int i = tsl_spline_locate(basis, " + N +
           ", x, t);\n"
           "  i = clamp(i, 0, " +
           std::to_string(std::max(n - 4, 0)) +
           ");\n"
           "  return tsl_spline_segment" +
           (tri ? "_v" : "_f") + "(basis, t, k[i], k[i + 1], k[i + 2], k[i + 3]);\n}\n";
    }
    for (const std::string& sig : printfSigs_) {
      std::string name = "tsl_printf_" + (sig.empty() ? std::string("0") : sig);
      std::string params = "uint fmt";
      uint32_t words = 4;
      std::string stores;
      for (size_t i = 0; i < sig.size(); ++i) {
        std::string a = "a" + std::to_string(i);
        auto put = [&](const std::string& v) {
          stores += "  tsl_messages[at + " + u32(words++) + "] = " + v + ";\n";
        };
        switch (sig[i]) {
          case 's':
            params += ", uint " + a;
            put(a);
            break;
          case 'f':
            params += ", float " + a;
            put("floatBitsToUint(" + a + ")");
            break;
          case 'v':
            params += ", vec3 " + a;
            for (const char* c : {".x", ".y", ".z"}) put("floatBitsToUint(" + a + c + ")");
            break;
          case 'm':
            params += ", mat4 " + a;
            for (int col = 0; col < 4; ++col)
              for (int row = 0; row < 4; ++row)
                put("floatBitsToUint(" + a + "[" + std::to_string(col) + "][" +
                    std::to_string(row) + "])");
            break;
        }
      }
      s += "void " + name + "(" + params +
           ") {\n"
           "  if (tsl_k >= tsl_n || tsl_messages.length() < 2) return;\n"
           "  uint at = atomicAdd(tsl_messages[0], " +
           u32(words) +
           ") + 2u;\n"
           "  if (at + " +
           u32(words) + " > tsl_messages[1] || at + " + u32(words) +
           " > uint(tsl_messages.length())) return;\n"
           "  tsl_messages[at] = " +
           u32(words) +
           ";\n"
           "  tsl_messages[at + 1u] = fmt;\n"
           "  tsl_messages[at + 2u] = tsl_grid.primitive;\n"
           "  tsl_messages[at + 3u] = ((tsl_pc.firstGrid + gl_WorkGroupID.x) << 8u) | tsl_k;\n" +
           stores + "}\n";
    }
    if (needSplineBasis_) {
      s += "int tsl_splineBasis(uint id) {\n"
           "  if (id == " +
           u32(intern("b-spline")) + " || id == " + u32(intern("bspline")) +
           ") return TSL_SPLINE_BSPLINE;\n"
           "  if (id == " +
           u32(intern("bezier")) +
           ") return TSL_SPLINE_BEZIER;\n"
           "  if (id == " +
           u32(intern("hermite")) +
           ") return TSL_SPLINE_HERMITE;\n"
           "  if (id == " +
           u32(intern("linear")) +
           ") return TSL_SPLINE_LINEAR;\n"
           "  if (id == " +
           u32(intern("power")) +
           ") return TSL_SPLINE_POWER;\n  return TSL_SPLINE_CATMULLROM;\n}\n";
    }
    if (needColorDyn_) {
      s += "int tsl_colorSpaceCode(uint id) {\n"
           "  if (id == " +
           u32(intern("hsv")) +
           ") return TSL_CS_HSV;\n"
           "  if (id == " +
           u32(intern("hsl")) +
           ") return TSL_CS_HSL;\n"
           "  if (id == " +
           u32(intern("xyz")) + " || id == " + u32(intern("XYZ")) +
           ") return TSL_CS_XYZ;\n"
           "  if (id == " +
           u32(intern("xyY")) +
           ") return TSL_CS_XYY;\n"
           "  if (id == " +
           u32(intern("YIQ")) + ") return TSL_CS_YIQ;\n  return TSL_CS_RGB;\n}\n";
    }
    if (needFilterDyn_) {
      s += "int tsl_filterCode(uint id) {\n"
           "  if (id == " +
           u32(intern("box")) +
           ") return TSL_FILTER_BOX;\n"
           "  if (id == " +
           u32(intern("triangle")) +
           ") return TSL_FILTER_TRIANGLE;\n"
           "  if (id == " +
           u32(intern("gaussian")) +
           ") return TSL_FILTER_GAUSSIAN;\n"
           "  return TSL_FILTER_CATMULLROM;\n}\n";
    }
    return s;
  }

  // ------------------------------------------------------------------------------------
  // The light loop itself is uniform (the grid's light list); whether a light reaches a point
  // is not. masked: the body runs on every lane under the mask (it takes derivatives).
  std::string illuminance(Stmt* s, bool masked) {
    std::string out;
    int id = s->loopId;
    std::string sid = std::to_string(id);
    size_t i = s->hasCategory ? 1 : 0;
    std::string pos = "tsl_ipos" + sid, axis = "tsl_iaxis" + sid, cosA = "tsl_icos" + sid;
    std::string pre = cur_->prefix + "il" + sid + "_";
    out += ind() + "{\n";
    ++indent_;
    std::vector<std::string> hoisted;
    hoist_ = &hoisted;
    std::string posX = ex(s->exprs[i].get(), Type(TypeKind::Point));
    bool cone = s->exprs.size() >= i + 3;
    std::string axisX, angX;
    if (cone) {
      axisX = ex(s->exprs[i + 1].get(), Type(TypeKind::Vector));
      angX = ex(s->exprs[i + 2].get(), Type(TypeKind::Float));
    }
    std::string cat;
    bool exclude = false;
    if (s->hasCategory) {
      Expr* c = s->exprs[0].get();
      if (c->kind == ExprKind::String) {
        std::string name = c->text;
        if (!name.empty() && name[0] == '-') {
          exclude = true;
          name = name.substr(1);
        }
        cat = name.empty() ? "" : u32(intern(name));
      } else {
        cat = ex(c, Type(TypeKind::String));
      }
    }
    hoist_ = nullptr;
    out += withHoist(hoisted);
    out += ind() + "vec3 " + pos + " = " + posX + ";\n";
    if (cone) {
      out += ind() + "vec3 " + axis + " = tsl_normalize(" + axisX + ");\n";
      out += ind() + "float " + cosA + " = cos(" + angX + ");\n";
    }
    std::string lm = "tsl_lm" + sid, cc = "tsl_cc" + sid, ok = "tsl_ok" + sid;
    if (masked) {
      out += ind() + "bool " + lm + " = " + guard() + ";\n";
      LoopInfo li{s, ++tmp_, false, false, true, {}, {}};
      li.masked = true;
      li.lm = lm;
      li.cc = cc;
      loops_.push_back(li);
    } else {
      out += loopPrologue(s);
    }
    out += ind() + "for (uint tsl_li = 0u; tsl_li < tsl_lightCount(); ++tsl_li) {\n";
    ++indent_;
    if (!masked && loops_.back().targetContinue)
      out += ind() + "tsl_cnt" + std::to_string(loops_.back().id) + " = false;\n";
    out += ind() + "uint tsl_lidx = tsl_lightIndex(tsl_li);\n";
    out += ind() + "if (!tsl_lightUsable(tsl_lidx)) continue;\n";
    if (!cat.empty())
      out += ind() + "if (" + std::string(exclude ? "" : "!") + "tsl_lightInCategory(tsl_lidx, " +
             cat + ")) continue;\n";
    out += ind() + "bool " + ok + " = tsl_callLight(tsl_lidx, " + pos + ", " +
           (cone ? axis : "g_N") + ");\n";
    out += ind() + "vec3 " + pre + "L = -l_L;\n";
    out += ind() + "vec3 " + pre + "Cl = l_Cl;\n";
    out += ind() + "vec3 " + pre + "Ol = l_Ol;\n";
    if (cone)
      out += ind() + ok + " = " + ok + " && dot(tsl_normalize(" + pre + "L), " + axis +
             ") >= " + cosA + ";\n";
    if (masked) {
      out += ind() + "bool " + cc + " = true;\n";
      std::vector<std::string> saved = masks_;
      masks_.push_back(lm);
      masks_.push_back(ok);
      masks_.push_back(cc);
      out += stmtMasked(s->body[0].get());
      masks_ = saved;
      loops_.pop_back();
      --indent_;
      out += ind() + "}\n";
    } else {
      out += ind() + "if (" + ok + ") {\n";
      ++indent_;
      out += stmtInBlock(s->body[0].get());
      --indent_;
      out += ind() + "}\n";
      --indent_;
      out += ind() + "}\n";
      out += loopEpilogue(s);
    }
    --indent_;
    out += ind() + "}\n";
    return out;
  }

  std::string illuminate(Stmt* s, bool masked) {
    std::string out;
    out += ind() + "{\n";
    ++indent_;
    bool solar = s->kind == StmtKind::Solar;
    std::string test = "true";
    std::vector<std::string> hoisted;
    hoist_ = &hoisted;
    std::string setL;
    if (solar) {
      if (s->exprs.empty())
        setL = "l_L = -tsl_lightAxis;";
      else
        setL = "l_L = tsl_normalize(" + ex(s->exprs[0].get(), Type(TypeKind::Vector)) + ");";
    } else {
      setL = "l_L = l_Ps - " + ex(s->exprs[0].get(), Type(TypeKind::Point)) + ";";
    }
    std::string axisX, angX;
    if (!solar && s->exprs.size() == 3) {
      axisX = ex(s->exprs[1].get(), Type(TypeKind::Vector));
      angX = ex(s->exprs[2].get(), Type(TypeKind::Float));
    }
    hoist_ = nullptr;
    out += withHoist(hoisted);
    out += ind() + (masked ? "if (" + guard() + ") " : "") + setL + "\n";
    if (!axisX.empty()) {
      std::string axis = "tsl_normalize(" + axisX + ")", cosAngle = "cos(" + angX + ")";
      if (hoistOn_ && prologueValue(s->exprs[1].get()) && prologueValue(s->exprs[2].get())) {
        // The cone of a light instance: its axis and cosine once per light, not per point.
        axis = uniformCode(Type(TypeKind::Vector), [&] {
          return "tsl_normalize(" + ex(s->exprs[1].get(), Type(TypeKind::Vector)) + ")";
        });
        cosAngle = uniformCode(Type(TypeKind::Float), [&] {
          return "cos(" + ex(s->exprs[2].get(), Type(TypeKind::Float)) + ")";
        });
      }
      std::string ax = tmp("axis"), cosAng = tmp("cosangle");
      out += ind() + "vec3 " + ax + " = " + axis + ";\n";
      out += ind() + "float " + cosAng + " = " + cosAngle + ";\n";
      test = "dot(tsl_normalize(l_L), " + ax + ") >= " + cosAng;
    }
    if (masked) {
      std::string ok = tmp("lit");
      out += ind() + "bool " + ok + " = " + test + ";\n";
      out += ind() + "if (" + guard() + " && " + ok + ") tsl_lit = true;\n";
      masks_.push_back(ok);
      out += stmtMasked(s->body[0].get());
      masks_.pop_back();
    } else {
      out += ind() + "if (" + test + ") {\n";
      ++indent_;
      out += ind() + "tsl_lit = true;\n";
      out += stmtInBlock(s->body[0].get());
      --indent_;
      out += ind() + "}\n";
    }
    --indent_;
    out += ind() + "}\n";
    return out;
  }

  // ------------------------------------------------------------------------------------
  // Group-level functions: light dispatch and the lighting built-ins.
  // The fixed light list's records and slots, read once at the top of the kernel, where
  // lavapipe loads a push-constant address as one scalar (inside any control flow it loads
  // lane by lane): private copies the light calls use instead of the buffers.
  static std::string preloadWord(size_t j, uint32_t k) {
    return "tsl_fw" + std::to_string(j) + "_" + std::to_string(k);
  }
  uint32_t slotWordsOf(int type) {
    uint32_t n = 1;
    for (const SlotVar& v : lightSlots_[type]) n = std::max(n, v.offset + prologueWords(v.type));
    return n;
  }
  std::string lightRecords() {
    std::string s = "TslLight tsl_lightRecord(uint li) {\n";
    if (g_.fixedLights)
      for (size_t j = 0; j < g_.fixedLights->size(); ++j)
        s += "  if (li == " + u32((*g_.fixedLights)[j].instance) + ") return tsl_flr" +
             std::to_string(j) + ";\n";
    return s + "  return tsl_lights[li];\n}\n";
  }
  std::string lightPreload() {
    if (!lightsLinked_ || !g_.fixedLights || g_.fixedLights->empty()) return "";
    std::string s;
    for (size_t j = 0; j < g_.fixedLights->size(); ++j) {
      const GroupDesc::FixedLight& fl = (*g_.fixedLights)[j];
      moduleVars_.push_back("TslLight tsl_flr" + std::to_string(j) + ";\n");
      s += "  tsl_flr" + std::to_string(j) + " = tsl_lights[" + u32(fl.instance) + "];\n";
      if (lightWords_ == 0 || fl.type >= g_.lights.size()) continue;
      uint32_t words = slotWordsOf(int(fl.type));
      for (uint32_t k = 0; k < words; ++k) {
        moduleVars_.push_back("uint " + preloadWord(j, k) + ";\n");
        s += "  " + preloadWord(j, k) + " = tsl_uniforms[tsl_luBase + " + u32(fl.instance) +
             " * TSL_LIGHT_UNIFORM_WORDS + " + u32(k) + "];\n";
      }
    }
    return s;
  }

  std::string lightDispatch() {
    std::string s;
    if (g_.fixedLights) {
      // Every grid of the group has this light list: a constant loop the driver can unroll,
      // with constant light indices (and so constant slot addresses) in each copy.
      const std::vector<GroupDesc::FixedLight>& l = *g_.fixedLights;
      std::string n = u32(uint32_t(l.size()));
      if (!l.empty()) {
        s += "const uint tsl_fixedLights[" + n + "] = uint[" + n + "](";
        for (size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + u32(l[i].instance);
        s += ");\n";
      }
      s += "uint tsl_lightCount() { return " + n + "; }\n";
      s += std::string("uint tsl_lightIndex(uint i) { return ") +
           (l.empty() ? "0u" : "tsl_fixedLights[i]") + "; }\n";
    } else {
      s += "uint tsl_lightCount() { return tsl_grid.lightList == TSL_NONE ? 0u : "
           "tsl_lightLists[tsl_grid.lightList]; }\n";
      s += "uint tsl_lightIndex(uint i) { return tsl_lightLists[tsl_grid.lightList + 1u + i]; }\n";
    }
    s += lightRecords();
    s += "bool tsl_lightIsAmbient(uint type) {\n";
    std::string amb;
    for (size_t i = 0; i < g_.lights.size(); ++i)
      if (!g_.lights[i]->module->shader->hasIlluminateOrSolar)
        amb += (amb.empty() ? "" : " || ") + std::string("type == ") + u32(uint32_t(i));
    s += "  return " + (amb.empty() ? std::string("false") : amb) + ";\n}\n";
    s += "bool tsl_lightUsable(uint li) {\n  TslLight lt = tsl_lightRecord(li);\n"
         "  return (lt.flags & TSL_LIGHT_ON) != 0u && lt.shaderType < " +
         u32(uint32_t(g_.lights.size())) + " && !tsl_lightIsAmbient(lt.shaderType);\n}\n";
    s += "bool tsl_lightInCategory(uint li, uint cat) {\n"
         "  uint off = tsl_lightRecord(li).categories;\n"
         "  if (off == TSL_NONE) return false;\n"
         "  uint n = tsl_lightLists[off];\n"
         "  for (uint i = 0u; i < n; ++i) if (tsl_lightLists[off + 1u + i] == cat) return true;\n"
         "  return false;\n}\n";
    s += "bool tsl_callLight(uint li, vec3 ps, vec3 axis) {\n"
         "  TslLight lt = tsl_lightRecord(li);\n"
         "  tsl_curLightType = lt.shaderType;\n"
         "  tsl_curLight = li;\n"
         "  l_Ps = ps; l_P = ps; l_L = vec3(0.0); l_Cl = vec3(0.0); l_Ol = vec3(0.0);\n"
         "  tsl_lightAxis = axis;\n"
         "  uint savedMat = tsl_shaderMat;\n"
         "  bool savedLit = tsl_lit;\n"
         "  bool lit = false;\n";
    // A light of the fixed list: its slot was read at the top of the kernel (lightPreload()).
    // One call per light type (the light's code once per loop), its words chosen among the
    // list's instances of that type. The conditions test li, not the type: where the driver
    // unrolls a light loop, li is a constant in each copy and only that light's code remains.
    if (g_.fixedLights && lightWords_ > 0) {
      bool first = true;
      for (size_t t = 0; t < g_.lights.size(); ++t) {
        std::vector<size_t> entries;
        for (size_t j = 0; j < g_.fixedLights->size(); ++j)
          if ((*g_.fixedLights)[j].type == t) entries.push_back(j);
        if (entries.empty()) continue;
        std::string cond;
        for (size_t e : entries)
          cond += (cond.empty() ? "" : " || ") + std::string("li == ") +
                  u32((*g_.fixedLights)[e].instance);
        s += std::string(first ? "  " : "  else ") + "if (" + cond + ") {\n";
        first = false;
        auto word = [&](uint32_t k) {
          std::string w = preloadWord(entries.back(), k);
          for (size_t e = entries.size() - 1; e-- > 0;)
            w = "(li == " + u32((*g_.fixedLights)[entries[e]].instance) + " ? " +
                preloadWord(entries[e], k) + " : " + w + ")";
          return w;
        };
        s += "    tsl_shaderMat = " + word(0) + ";\n";
        for (const SlotVar& v : lightSlots_[int(t)])
          s += "    " + v.lhs + " = " + slotRead(v.type, word, v.offset) + ";\n";
        s += "    lit = " + g_.lights[t]->module->shader->glsl + "(lt.params);\n  }\n";
      }
    }
    bool anyFixed = g_.fixedLights && lightWords_ > 0 && !g_.fixedLights->empty();
    // A fixed list's grids call no other light: the general dispatch is only for other groups.
    if (anyFixed) {
      s += "\n";
    } else {
      s += std::string("  {\n") + "    tsl_shaderMat = " +
           (lightWords_ > 0 ? "tsl_uniforms[tsl_luBase + li * TSL_LIGHT_UNIFORM_WORDS]"
                            : "tsl_pw(lt.params)") +
           ";\n";
      for (size_t i = 0; i < g_.lights.size(); ++i) {
        const std::string& fn = g_.lights[i]->module->shader->glsl;
        s += std::string("    ") + (i ? "else " : "") + "if (lt.shaderType == " + u32(uint32_t(i)) +
             ") {\n";
        if (lightSlots_.count(int(i)))
          s += "      " + fn + "_load(tsl_luBase + li * TSL_LIGHT_UNIFORM_WORDS);\n";
        s += "      lit = " + fn + "(lt.params);\n    }\n";
      }
      s += "  }\n";
    }
    s += "  tsl_shaderMat = savedMat;\n  tsl_lit = savedLit;\n  return lit;\n}\n";
    // __nondiffuse / __nonspecular of the light that ran last.
    for (const char* which : {"__nondiffuse", "__nonspecular"}) {
      s += std::string("float tsl_light") + (which[5] == 'd' ? "NonDiffuse" : "NonSpecular") +
           "() {\n";
      for (size_t i = 0; i < g_.lights.size(); ++i) {
        const VarDecl* p = memberParam(g_.lights[i], which);
        if (p && p->type.is(TypeKind::Float))
          s += "  if (tsl_curLightType == " + u32(uint32_t(i)) + ") return " + p->glsl + ";\n";
      }
      s += "  return 0.0;\n}\n";
    }
    return s;
  }

  std::string spaceFunctions() {
    std::string s;
    s += "mat4 tsl_toSpace(uint id) {\n"
         "  uint m = id < uint(tsl_spaceOfString.length()) ? tsl_spaceOfString[id] : TSL_NONE;\n"
         "  return m == TSL_NONE ? mat4(1.0) : tsl_matrices[m];\n}\n";
    s += "mat4 tsl_toSpaceDyn(uint id) {\n"
         "  if (id == " +
         u32(intern("current")) + " || id == " + u32(intern("camera")) +
         ") return mat4(1.0);\n"
         "  if (id == " +
         u32(intern("shader")) +
         ") return inverse(tsl_matrices[tsl_shaderMat]);\n"
         "  if (id == " +
         u32(intern("object")) +
         ") return inverse(tsl_matrices[tsl_grid.objectToCurrent]);\n"
         "  if (id == " +
         u32(intern("world")) +
         ") return tsl_matrices[TSL_MATRIX_CURRENT_TO_WORLD];\n"
         "  if (id == " +
         u32(intern("screen")) +
         ") return tsl_matrices[TSL_MATRIX_CURRENT_TO_SCREEN];\n"
         "  if (id == " +
         u32(intern("NDC")) +
         ") return tsl_matrices[TSL_MATRIX_CURRENT_TO_NDC];\n"
         "  if (id == " +
         u32(intern("raster")) +
         ") return tsl_matrices[TSL_MATRIX_CURRENT_TO_RASTER];\n"
         "  return tsl_toSpace(id);\n}\n";
    return s;
  }

  // Off by default: the cache lives in dynamically indexed private arrays, which lavapipe puts
  // in scratch memory, and re-running the lights measured cheaper (640x480 bench sphere, shade
  // pass, interleaved: 82-92 ms without, 89-112 ms with; with uberlight as the third light
  // 145-148 vs 168-177 ms). TESSERA_SL_LIGHT_CACHE=1 turns it on (A/B, drivers where private
  // arrays stay in registers).
  static bool lightCacheRequested() {
    const char* e = std::getenv("TESSERA_SL_LIGHT_CACHE");
    return e && *e && *e != '0';
  }

  // The per-point light cache (PRMan runs the lights once per illuminance context): the
  // first diffuse()/specular()/phong() at a point runs entry i of the grid's light list and
  // keeps L, Cl, Ol, the lit flag and __nondiffuse/__nonspecular; a later call with the same
  // Ps and axis reuses them. Entries past kLightCache are run every time.
  std::string lightCache() {
    const std::string n = "8";
    std::string s = "uint tsl_lcValid;\n";
    s += "vec3 tsl_lcPs[" + n + "], tsl_lcAxis[" + n + "], tsl_lcL[" + n + "], tsl_lcCl[" + n +
         "], tsl_lcOl[" + n + "];\n";
    s += "float tsl_lcNonDiff[" + n + "], tsl_lcNonSpec[" + n + "];\nbool tsl_lcLit[" + n +
         "];\nuint tsl_lcType[" + n + "];\n";
    std::string cacheable;
    for (size_t i = 0; i < g_.lights.size(); ++i)
      if (lightCacheable_[i])
        cacheable += (cacheable.empty() ? "" : " || ") + std::string("type == ") + u32(uint32_t(i));
    s += "bool tsl_lightCacheable(uint type) { return " +
         (cacheable.empty() ? std::string("false") : cacheable) + "; }\n";
    s += "bool tsl_callLightCached(uint i, uint li, vec3 ps, vec3 axis, out float nonDiff, "
         "out float nonSpec) {\n"
         "  if (i < " +
         n +
         "u && (tsl_lcValid & (1u << i)) != 0u && tsl_lcPs[i] == ps && "
         "tsl_lcAxis[i] == axis) {\n"
         "    l_Ps = ps; l_P = ps; tsl_lightAxis = axis; tsl_curLightType = tsl_lcType[i];\n"
         "    l_L = tsl_lcL[i]; l_Cl = tsl_lcCl[i]; l_Ol = tsl_lcOl[i];\n"
         "    nonDiff = tsl_lcNonDiff[i]; nonSpec = tsl_lcNonSpec[i];\n"
         "    return tsl_lcLit[i];\n  }\n"
         "  bool lit = tsl_callLight(li, ps, axis);\n"
         "  nonDiff = tsl_lightNonDiffuse(); nonSpec = tsl_lightNonSpecular();\n"
         "  if (i < " +
         n +
         "u && tsl_lightCacheable(tsl_curLightType)) {\n"
         "    tsl_lcValid |= 1u << i; tsl_lcPs[i] = ps; tsl_lcAxis[i] = axis;\n"
         "    tsl_lcType[i] = tsl_curLightType; tsl_lcLit[i] = lit;\n"
         "    tsl_lcL[i] = l_L; tsl_lcCl[i] = l_Cl; tsl_lcOl[i] = l_Ol;\n"
         "    tsl_lcNonDiff[i] = nonDiff; tsl_lcNonSpec[i] = nonSpec;\n  }\n"
         "  return lit;\n}\n";
    return s;
  }

  std::string lightingFunctions(const std::string& code) {
    std::string s;
    auto uses = [&](const char* f) { return code.find(f) != std::string::npos; };
    lightCache_ = (uses("tsl_diffuse") || uses("tsl_specular(") || uses("tsl_phong")) &&
                  !lightsHaveBarriers() && lightCacheRequested();
    // (lightCacheable_ is filled while the lights are emitted, before this runs)
    if (lightCache_) s += lightCache();
    const std::string diffCall =
        lightCache_
            ? "    float nd, ns;\n    if (!tsl_callLightCached(i, li, g_P, nn, nd, ns) || nd != "
              "0.0) continue;\n"
            : "    if (!tsl_callLight(li, g_P, nn) || tsl_lightNonDiffuse() != 0.0) continue;\n";
    const std::string specCall =
        lightCache_
            ? "    float nd, ns;\n    if (!tsl_callLightCached(i, li, g_P, nn, nd, ns) || ns != "
              "0.0) continue;\n"
            : "    if (!tsl_callLight(li, g_P, nn) || tsl_lightNonSpecular() != 0.0) continue;\n";
    if (uses("tsl_ambient")) {
      s += "vec3 tsl_ambient() {\n  vec3 c = vec3(0.0);\n"
           "  for (uint i = 0u; i < tsl_lightCount(); ++i) {\n"
           "    uint li = tsl_lightIndex(i);\n"
           "    TslLight lt = tsl_lightRecord(li);\n"
           "    if ((lt.flags & TSL_LIGHT_ON) == 0u || !tsl_lightIsAmbient(lt.shaderType)) "
           "continue;\n"
           "    tsl_callLight(li, g_P, g_N);\n    c += l_Cl;\n  }\n  return c;\n}\n";
    }
    if (uses("tsl_diffuse")) {
      s += "vec3 tsl_diffuse(vec3 n) {\n  vec3 nn = tsl_normalize(n);\n  vec3 c = vec3(0.0);\n"
           "  for (uint i = 0u; i < tsl_lightCount(); ++i) {\n"
           "    uint li = tsl_lightIndex(i);\n"
           "    if (!tsl_lightUsable(li)) continue;\n" +
           diffCall +
           "    float d = dot(nn, tsl_normalize(-l_L));\n"
           "    if (d > 0.0) c += l_Cl * d;\n  }\n  return c;\n}\n";
    }
    if (uses("tsl_specular(")) {
      s += "vec3 tsl_specular(vec3 n, vec3 v, float roughness) {\n  vec3 nn = tsl_normalize(n);\n"
           "  vec3 c = vec3(0.0);\n"
           "  for (uint i = 0u; i < tsl_lightCount(); ++i) {\n"
           "    uint li = tsl_lightIndex(i);\n"
           "    if (!tsl_lightUsable(li)) continue;\n" +
           specCall +
           "    vec3 L = tsl_normalize(-l_L);\n"
           "    if (dot(nn, L) > 0.0) c += l_Cl * tsl_specularbrdf_f(L, nn, v, roughness);\n"
           "  }\n  return c;\n}\n";
    }
    if (uses("tsl_phong")) {
      s += "vec3 tsl_phong(vec3 n, vec3 v, float size) {\n  vec3 nn = tsl_normalize(n);\n"
           "  vec3 c = vec3(0.0);\n"
           "  for (uint i = 0u; i < tsl_lightCount(); ++i) {\n"
           "    uint li = tsl_lightIndex(i);\n"
           "    if (!tsl_lightUsable(li)) continue;\n" +
           specCall +
           "    vec3 L = tsl_normalize(-l_L);\n"
           "    if (dot(nn, L) > 0.0) c += l_Cl * tsl_phongbrdf_f(L, nn, v, size);\n"
           "  }\n  return c;\n}\n";
    }
    return s;
  }

  // The prologue dispatch (pc.prologue = 1): invocation i < numGrids computes grid i's
  // values, invocation numGrids + l light instance l's (shading_abi.h).
  std::string prologueMain() {
    std::string s =
        "  if (tsl_pc.prologue != 0u) {\n"
        "    uint id = gl_GlobalInvocationID.x;\n"
        "    tsl_k = 0u;\n    tsl_kc = 0u;\n    tsl_n = 1u;\n"
        "    tsl_shaderMat = TSL_MATRIX_IDENTITY;\n    tsl_curLightType = 0u;\n"
        "    g_E = vec3(0.0);\n    g_ncomps = 3.0;\n"
        "    g_time = tsl_pc.time;\n    g_dtime = tsl_pc.dtime;\n"
        "    if (tsl_pc.numGrids == 0u) return;\n"
        "    if (id < tsl_pc.numGrids) {\n"
        "      tsl_grid = tsl_grids[tsl_pc.firstGrid + id];\n"
        "      tsl_gu = tsl_pc.uniformBase + id * TSL_GRID_UNIFORM_WORDS;\n";
    for (auto [m, pb] :
         {std::pair{g_.displacement, "displacementParams"}, std::pair{g_.surface, "surfaceParams"},
          std::pair{g_.atmosphere, "atmosphereParams"}})
      if (m && prologues_.count(m->module->shader->glsl))
        s += std::string("      if (tsl_grid.") + pb + " != TSL_NONE) " + m->module->shader->glsl +
             "_uniforms(tsl_grid." + pb + ");\n";
    s += "    } else if (id < tsl_pc.numGrids + tsl_pc.numLights) {\n"
         "      tsl_grid = tsl_grids[tsl_pc.firstGrid];\n"
         "      uint li = id - tsl_pc.numGrids;\n"
         "      TslLight lt = tsl_lights[li];\n"
         "      tsl_curLight = li;\n"
         "      tsl_curLightType = lt.shaderType;\n"
         "      tsl_shaderMat = tsl_pw(lt.params);\n"
         "      tsl_uniforms[tsl_luBase + li * TSL_LIGHT_UNIFORM_WORDS] = tsl_shaderMat;\n";
    bool first = true;
    for (size_t i = 0; i < g_.lights.size() && lightsLinked_; ++i) {
      const std::string& fn = g_.lights[i]->module->shader->glsl;
      if (!prologues_.count(fn)) continue;
      s += std::string(first ? "      " : "      else ") +
           "if (lt.shaderType == " + u32(uint32_t(i)) + ") " + fn + "_uniforms(lt.params);\n";
      first = false;
    }
    s += "    }\n    return;\n  }\n";
    return s;
  }

  std::string mainFunction() {
    std::string s = "void main() {\n";
    // The lights' slots follow this dispatch's grid slots (shading_abi.h); from push constants
    // only, so the preload below reads them as scalars.
    if (gridWords_ + lightWords_ > 0)
      s += "  tsl_luBase = tsl_pc.uniformBase + tsl_pc.numGrids * TSL_GRID_UNIFORM_WORDS;\n";
    // Split kernels (linkGroupSpirv with a prologue module): TSL_NO_PROLOGUE leaves the
    // prologue out of the shading kernel, TSL_PROLOGUE_ONLY makes the prologue kernel. On
    // lavapipe an untaken branch still runs its memory operations lane by lane with an empty
    // mask, so a shading kernel that carries the prologue pays for it at every point.
    s += "#ifndef TSL_PROLOGUE_ONLY\n" + lightPreload() + "#endif\n";
    if (gridWords_ + lightWords_ > 0)
      s += "#ifndef TSL_NO_PROLOGUE\n" + prologueMain() + "#endif\n";
    s += "#ifdef TSL_PROLOGUE_ONLY\n}\n#else\n";
    s +=
        // The grid's record is read before the first branch, where its address is the same
        // for all lanes: scalar loads on lavapipe (lane by lane after a branch).
        "  tsl_grid = tsl_grids[tsl_pc.firstGrid +\n"
        "                       min(gl_WorkGroupID.x, max(tsl_pc.numGrids, 1u) - 1u)];\n"
        "  if (gl_WorkGroupID.x >= tsl_pc.numGrids) return;\n"
        "  tsl_k = gl_LocalInvocationID.x;\n"
        "  tsl_n = tsl_grid.nu * tsl_grid.nv;\n"
        "  tsl_kc = min(tsl_k, max(tsl_n, 1u) - 1u);\n"
        // random(): a stream per point of each grid; uniform random() (a uniform context in
        // the shader's uniform control flow), one per grid, the same in every lane.
        "  tsl_rng = tsl_random_seed(tsl_grid.primitive, tsl_grid.serial * TSL_MAX_GRID_POINTS + "
        "tsl_k, tsl_pc.frame);\n"
        "  tsl_urng = tsl_random_seed(tsl_grid.primitive, tsl_grid.serial, ~tsl_pc.frame);\n"
        "  tsl_shaderMat = TSL_MATRIX_IDENTITY;\n"
        "  tsl_curLightType = 0u;\n" +
        std::string(
            gridWords_ + lightWords_ > 0
                ? "  tsl_gu = tsl_pc.uniformBase + gl_WorkGroupID.x * TSL_GRID_UNIFORM_WORDS;\n"
                : "") +
        std::string(lightCache_ ? "  tsl_lcValid = 0u;\n" : "") +
        "  g_P = tsl_rv(TSL_ROW_P);\n"
        "  g_Ng = tsl_rv(TSL_ROW_NG);\n"
        "  if ((tsl_grid.flags & TSL_GRID_FLIP_NORMALS) != 0u) g_Ng = -g_Ng;\n"
        "  g_N = (tsl_grid.flags & TSL_GRID_HAS_N) != 0u ? tsl_rv(TSL_ROW_N) : g_Ng;\n" +
        optionalGlobalLoads() +
        // Constant Cs / Os come with the grid (the dicer writes no row for them); dPdtime is
        // zero until grids move (shading_abi.h).
        "  g_Cs = (tsl_grid.flags & TSL_GRID_CS_CONSTANT) != 0u ? tsl_pv(tsl_grid.constants)\n"
        "                                                      : tsl_rv(TSL_ROW_CS);\n"
        "  g_Os = (tsl_grid.flags & TSL_GRID_OS_CONSTANT) != 0u ? tsl_pv(tsl_grid.constants + 3u)\n"
        "                                                      : tsl_rv(TSL_ROW_OS);\n"
        "  g_dPdtime = vec3(0.0);\n"
        "  g_E = vec3(0.0);\n  g_I = g_P - g_E;\n"
        "  g_Ci = g_Cs;\n  g_Oi = g_Os;\n"
        "  g_ncomps = 3.0;\n  g_time = tsl_pc.time;\n  g_dtime = tsl_pc.dtime;\n  g_alpha = 1.0;\n";
    if (g_.displacement)
      s += "  if (tsl_grid.displacementParams != TSL_NONE) {\n    " +
           g_.displacement->module->shader->glsl +
           "(tsl_grid.displacementParams);\n"
           "    g_I = g_P - g_E;\n  }\n";
    if (g_.surface)
      s += "  if (tsl_grid.surfaceParams != TSL_NONE) " + g_.surface->module->shader->glsl +
           "(tsl_grid.surfaceParams);\n";
    if (g_.atmosphere)
      s += "  if (tsl_grid.atmosphereParams != TSL_NONE) " + g_.atmosphere->module->shader->glsl +
           "(tsl_grid.atmosphereParams);\n";
    if (!g_.surface && !g_.displacement && !g_.atmosphere && !g_.lights.empty()) {
      // A light alone (tslc's standalone kernel, tests): Ci = sum of the lights' Cl at P.
      s += "  g_Ci = vec3(0.0);\n"
           "  for (uint i = 0u; i < tsl_lightCount(); ++i) {\n"
           "    uint li = tsl_lightIndex(i);\n"
           "    if ((tsl_lightRecord(li).flags & TSL_LIGHT_ON) == 0u) continue;\n"
           "    tsl_callLight(li, g_P, g_N);\n    g_Ci += l_Cl;\n  }\n";
    }
    // Each row written back is a store per point (on lavapipe a loop over the lanes): P only
    // where a member assigns it (the row holds it otherwise), N where the caller reads it.
    s += "  if (tsl_k < tsl_n) {\n";
    if (assignsGlobal("P")) s += "    tsl_wv(TSL_ROW_P, g_P);\n";
    if (g_.writeNormals) s += "    tsl_wv(TSL_ROW_N, g_N);\n";
    s += "    tsl_wv(TSL_ROW_CI, g_Ci);\n    tsl_wv(TSL_ROW_OI, g_Oi);\n";
    s += outputRows(g_.displacement, "tsl_grid.displacementParams");
    s += outputRows(g_.surface, "tsl_grid.surfaceParams");
    s += outputRows(g_.atmosphere, "tsl_grid.atmosphereParams");
    s += "  }\n}\n#endif\n";
    return s;
  }
  // Whether the displacement, surface or atmosphere shader assigns global `name` (Sema marks
  // the global on an assignment or an output argument).
  bool assignsGlobal(const std::string& name) const {
    for (const GroupMember* m : {g_.displacement, g_.surface, g_.atmosphere}) {
      if (!m) continue;
      if (!m->module) return true;
      for (const auto& v : m->module->vars)
        if (v->role == VarRole::Global && v->name == name && v->assigned) return true;
    }
    return false;
  }
  // Output parameters bound to a point-block row (header word = row) are written back
  // there: arbitrary output variables (AOVs) and what a later pass may read.
  std::string outputRows(GroupMember* m, const std::string& pb) {
    if (!m) return "";
    std::string s;
    FuncDecl* f = m->module->shader;
    for (size_t i = 0; i < f->formals.size(); ++i) {
      VarDecl* v = f->formals[i];
      if (!v->output || v->type.kind == TypeKind::String) continue;
      Type el = v->type.element();
      uint32_t per = el.kind == TypeKind::Matrix ? 16 : el.isTriple() ? 3 : 1;
      int n = v->type.arraySize > 0 ? v->type.arraySize : 1;
      std::string h = "tsl_pw(" + pb + " + " + u32(uint32_t(i + 1)) + ")";
      s += "    if (" + pb + " != TSL_NONE && " + h + " < " + u32(kParamDefault) + ") {\n";
      for (int e = 0; e < n; ++e) {
        std::string val = v->type.arraySize > 0 ? v->glsl + "[" + std::to_string(e) + "]" : v->glsl;
        std::string row = h + " + " + u32(uint32_t(e) * per);
        if (per == 1)
          s += "      tsl_wf(" + row + ", " + val + ");\n";
        else if (per == 3)
          s += "      tsl_wv(" + row + ", " + val + ");\n";
        else
          for (int c = 0; c < 16; ++c)
            s += "      tsl_wf(" + row + " + " + u32(uint32_t(c)) + ", " + val + "[" +
                 std::to_string(c / 4) + "][" + std::to_string(c % 4) + "]);\n";
      }
      s += "    }\n";
    }
    return s;
  }
};

}  // namespace

std::string generateKernel(const GroupInput& group, Diagnostics& diags) {
  Gen g(group, diags);
  return g.run();
}

}  // namespace tessera::sl
