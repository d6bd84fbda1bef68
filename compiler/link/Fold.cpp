#include "compiler/link/Fold.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <regex>
#include <set>

namespace tessera::sl {

namespace {

// Counts the folder's recursion (it gives up beyond 64 levels) for the scope of one call.
struct RecursionDepth {
  int& depth;
  explicit RecursionDepth(int& d) : depth(d) { ++depth; }
  ~RecursionDepth() { --depth; }
};

bool isBuiltinCall(const Expr* e, const char* name) {
  return e->kind == ExprKind::Call && !e->func && e->builtin >= 0 && e->text == name;
}

// Built-ins of floats the folder evaluates.
bool foldableNumeric(const std::string& n) {
  static const std::set<std::string> s = {"clamp", "min",   "max", "abs", "floor",
                                          "ceil",  "round", "mod", "pow", "sqrt"};
  return s.count(n) > 0;
}

bool specialisable(const VarDecl* v) {
  return v && v->role == VarRole::ShaderParam && !v->output && !v->declVarying &&
         (v->type.kind == TypeKind::String || v->type.kind == TypeKind::Float);
}

// A shader local whose value is its initialiser wherever it is read.
bool singleDefinition(const VarDecl* v) {
  return v && v->role == VarRole::Local && !v->assigned &&
         (v->type.isArray() ? v->hasArrayInit : v->init != nullptr);
}

float f32(double d) {
  return float(d);
}

}  // namespace

void markSpecialisedParams(const Module& m, std::vector<ParamInfo>& params) {
  const FuncDecl* sh = m.shader;
  if (!sh) return;
  std::set<const VarDecl*> found, seenLocals;
  // Every parameter the value of `e` depends on, through what the folder can fold.
  std::function<void(const Expr*)> deps = [&](const Expr* e) {
    if (!e) return;
    switch (e->kind) {
      case ExprKind::Ident: {
        const VarDecl* v = e->var;
        if (specialisable(v)) {
          found.insert(v);
          // A default may be built from other parameters.
          if (v->init) deps(v->init.get());
          for (auto& a : v->arrayInit) deps(a.get());
        } else if (singleDefinition(v) && seenLocals.insert(v).second) {
          deps(v->init.get());
          for (auto& a : v->arrayInit) deps(a.get());
        }
        return;
      }
      case ExprKind::Call:
        if (e->func || e->builtin < 0) return;
        if (e->text != "concat" && e->text != "format" && e->text != "match" &&
            !foldableNumeric(e->text))
          return;
        break;
      case ExprKind::Assign:
      case ExprKind::IncDec:
        return;
      case ExprKind::Cast:
        if (e->hasSpace) return;
        break;
      default:
        break;
    }
    for (auto& a : e->args) deps(a.get());
  };
  // A light's host queries have no per-grid name lookup (the host answers a surface's
  // parameter names per primitive): their names must fold, so the light types are keyed on them.
  const bool light = sh->kind == ShaderKind::Light;
  std::function<void(const Expr*)> sinks = [&](const Expr* e) {
    if (!e) return;
    if (isBuiltinCall(e, "concat") || isBuiltinCall(e, "format") || isBuiltinCall(e, "match")) {
      for (auto& a : e->args) deps(a.get());
    } else if (light && !e->args.empty() &&
               (isBuiltinCall(e, "attribute") || isBuiltinCall(e, "option") ||
                isBuiltinCall(e, "textureinfo") || isBuiltinCall(e, "rendererinfo"))) {
      deps(e->args[0].get());
    } else if (e->kind == ExprKind::Binary && (e->text == "==" || e->text == "!=") &&
               (e->args[0]->type.kind == TypeKind::String ||
                e->args[1]->type.kind == TypeKind::String)) {
      deps(e->args[0].get());
      deps(e->args[1].get());
    } else if (e->kind == ExprKind::Ternary && e->type.kind == TypeKind::String) {
      deps(e->args[0].get());
    }
    for (auto& a : e->args) sinks(a.get());
  };
  std::function<void(const Stmt*)> walk = [&](const Stmt* s) {
    if (!s || s->kind == StmtKind::FuncDef) return;  // functions: their formals are unknown
    for (auto& e : s->exprs) sinks(e.get());
    for (const VarDecl* v : s->decls) {
      sinks(v->init.get());
      for (auto& a : v->arrayInit) sinks(a.get());
    }
    for (auto& b : s->body) walk(b.get());
    walk(s->init.get());
  };
  for (const VarDecl* v : sh->formals) {
    sinks(v->init.get());
    for (auto& a : v->arrayInit) sinks(a.get());
  }
  walk(sh->body.get());
  for (const VarDecl* v : found)
    if (v->paramIndex >= 0 && size_t(v->paramIndex) < params.size())
      params[size_t(v->paramIndex)].specialised = true;
}

const ParamInfo* ConstFolder::info(const VarDecl* v) const {
  if (!specialisable(v) || !params_ || v->paramIndex < 0 ||
      size_t(v->paramIndex) >= params_->size())
    return nullptr;
  return &(*params_)[size_t(v->paramIndex)];
}

bool ConstFolder::paramStrings(const VarDecl* v, std::vector<std::string>* out) const {
  const ParamInfo* p = info(v);
  if (!p || v->type.kind != TypeKind::String) return false;
  size_t n = size_t(v->type.arraySize > 0 ? v->type.arraySize : 1);
  out->clear();
  if (values_ && values_->rows.count(v->name)) return false;  // per point on this instance
  if (values_) {
    auto it = values_->strings.find(v->name);
    if (it != values_->strings.end() && !it->second.empty()) {
      *out = it->second;
      out->resize(n);
      return true;
    }
  }
  if (assume_) {
    out->assign(n, "");
    return true;
  }
  if (!values_ || !p->specialised) return false;
  // The default (the instance does not set the parameter).
  for (size_t i = 0; i < n; ++i) {
    const Expr* d = v->type.isArray() ? (i < v->arrayInit.size() ? v->arrayInit[i].get() : nullptr)
                                      : v->init.get();
    std::string s;
    if (d && !str(d, &s)) return false;
    out->push_back(s);
  }
  return true;
}

bool ConstFolder::paramFloats(const VarDecl* v, std::vector<float>* out) const {
  const ParamInfo* p = info(v);
  if (!p || v->type.kind != TypeKind::Float) return false;
  size_t n = size_t(v->type.arraySize > 0 ? v->type.arraySize : 1);
  out->clear();
  if (values_ && values_->rows.count(v->name)) return false;
  if (values_) {
    auto it = values_->floats.find(v->name);
    if (it != values_->floats.end() && it->second.size() >= n) {
      out->assign(it->second.begin(), it->second.begin() + long(n));
      return true;
    }
  }
  if (assume_) {
    out->assign(n, 0.0f);
    return true;
  }
  if (!values_ || !p->specialised) return false;
  for (size_t i = 0; i < n; ++i) {
    const Expr* d = v->type.isArray() ? (i < v->arrayInit.size() ? v->arrayInit[i].get() : nullptr)
                                      : v->init.get();
    double f = 0;
    if (d && !num(d, &f)) return false;
    out->push_back(float(f));
  }
  return true;
}

// a[i] of a parameter or single-definition local array, with a constant index.
bool ConstFolder::element(const Expr* e, std::string* s, double* f) const {
  const Expr* base = e->args[0].get();
  if (base->kind != ExprKind::Ident || !base->var) return false;
  double idx;
  if (!num(e->args[1].get(), &idx)) return false;
  const VarDecl* v = base->var;
  int n = v->type.arraySize;
  if (n <= 0) return false;
  int i = std::clamp(int(idx), 0, n - 1);  // as the generated code clamps
  if (info(v)) {
    if (s) {
      std::vector<std::string> all;
      if (!paramStrings(v, &all)) return false;
      *s = all[size_t(i)];
      return true;
    }
    std::vector<float> all;
    if (!paramFloats(v, &all)) return false;
    *f = all[size_t(i)];
    return true;
  }
  if (!singleDefinition(v) || size_t(i) >= v->arrayInit.size()) return false;
  return s ? str(v->arrayInit[size_t(i)].get(), s) : num(v->arrayInit[size_t(i)].get(), f);
}

bool ConstFolder::str(const Expr* e, std::string* out) const {
  if (!e || !e->type.is(TypeKind::String)) return false;
  if (depth_ > 64) return false;
  RecursionDepth guard(depth_);
  switch (e->kind) {
    case ExprKind::String:
      *out = e->text;
      return true;
    case ExprKind::Ident: {
      const VarDecl* v = e->var;
      if (info(v)) {
        std::vector<std::string> all;
        if (!paramStrings(v, &all)) return false;
        *out = all[0];
        return true;
      }
      if (singleDefinition(v) && !v->type.isArray()) return str(v->init.get(), out);
      return false;
    }
    case ExprKind::Index:
      return element(e, out, nullptr);
    case ExprKind::Ternary: {
      bool c;
      if (!truth(e->args[0].get(), &c)) return false;
      return str(e->args[c ? 1 : 2].get(), out);
    }
    case ExprKind::Call: {
      if (isBuiltinCall(e, "concat")) {
        std::string r;
        for (auto& a : e->args) {
          std::string p;
          if (!str(a.get(), &p)) return false;
          r += p;
        }
        *out = r;
        return true;
      }
      if (isBuiltinCall(e, "format") && !e->args.empty()) {
        std::string fmt;
        if (!str(e->args[0].get(), &fmt)) return false;
        std::vector<FormatArg> args;
        for (size_t i = 1; i < e->args.size(); ++i) {
          FormatArg a;
          if (e->args[i]->type.is(TypeKind::String)) {
            a.isString = true;
            if (!str(e->args[i].get(), &a.s)) return false;
          } else if (!num(e->args[i].get(), &a.f)) {
            return false;
          }
          args.push_back(a);
        }
        *out = formatSL(fmt, args);
        return true;
      }
      return false;
    }
    default:
      return false;
  }
}

bool ConstFolder::num(const Expr* e, double* out) const {
  if (!e) return false;
  if (e->type.is(TypeKind::Bool)) {
    bool b;
    if (!truth(e, &b)) return false;
    *out = b ? 1 : 0;
    return true;
  }
  if (!e->type.is(TypeKind::Float) || depth_ > 64) return false;
  RecursionDepth guard(depth_);
  switch (e->kind) {
    case ExprKind::Number:
      *out = f32(e->number);
      return true;
    case ExprKind::Ident: {
      const VarDecl* v = e->var;
      if (info(v)) {
        std::vector<float> all;
        if (!paramFloats(v, &all)) return false;
        *out = all[0];
        return true;
      }
      if (singleDefinition(v) && !v->type.isArray()) return num(v->init.get(), out);
      return false;
    }
    case ExprKind::Index:
      return element(e, nullptr, out);
    case ExprKind::Unary: {
      double a;
      if (e->text == "!") {
        bool b;
        if (!truth(e->args[0].get(), &b)) return false;
        *out = b ? 0 : 1;
        return true;
      }
      if (!num(e->args[0].get(), &a)) return false;
      *out = e->text == "-" ? -a : a;
      return true;
    }
    case ExprKind::Binary: {
      double a, b;
      if (!num(e->args[0].get(), &a) || !num(e->args[1].get(), &b)) return false;
      float x = f32(a), y = f32(b);
      if (e->text == "+")
        *out = x + y;
      else if (e->text == "-")
        *out = x - y;
      else if (e->text == "*")
        *out = x * y;
      else if (e->text == "/")
        *out = x / y;
      else
        return false;
      return true;
    }
    case ExprKind::Ternary: {
      bool c;
      if (!truth(e->args[0].get(), &c)) return false;
      return num(e->args[c ? 1 : 2].get(), out);
    }
    case ExprKind::Cast:
      if (e->hasSpace) return false;
      return num(e->args[0].get(), out);
    case ExprKind::Call: {
      if (isBuiltinCall(e, "match")) {
        bool b;
        if (!truth(e, &b)) return false;
        *out = b ? 1 : 0;
        return true;
      }
      if (e->func || e->builtin < 0 || !foldableNumeric(e->text)) return false;
      std::vector<float> a;
      for (auto& x : e->args) {
        double v;
        if (!x->type.is(TypeKind::Float) || !num(x.get(), &v)) return false;
        a.push_back(f32(v));
      }
      const std::string& n = e->text;
      if (n == "clamp" && a.size() == 3)
        *out = std::min(std::max(a[0], a[1]), a[2]);
      else if ((n == "min" || n == "max") && !a.empty()) {
        float r = a[0];
        for (float x : a) r = n == "min" ? std::min(r, x) : std::max(r, x);
        *out = r;
      } else if (n == "abs" && a.size() == 1)
        *out = std::fabs(a[0]);
      else if (n == "floor" && a.size() == 1)
        *out = std::floor(a[0]);
      else if (n == "ceil" && a.size() == 1)
        *out = std::ceil(a[0]);
      else if (n == "round" && a.size() == 1)
        *out = std::round(a[0]);
      else if (n == "mod" && a.size() == 2)
        *out = a[0] - a[1] * std::floor(a[0] / a[1]);
      else if (n == "pow" && a.size() == 2)
        *out = std::pow(a[0], a[1]);
      else if (n == "sqrt" && a.size() == 1)
        *out = std::sqrt(a[0]);
      else
        return false;
      return true;
    }
    default:
      return false;
  }
}

bool ConstFolder::truth(const Expr* e, bool* out) const {
  if (!e || depth_ > 64) return false;
  RecursionDepth guard(depth_);
  if (e->kind == ExprKind::Binary) {
    const std::string& op = e->text;
    const Expr* l = e->args[0].get();
    const Expr* r = e->args[1].get();
    if (op == "&&" || op == "||") {
      bool a, b;
      if (!truth(l, &a)) return false;
      // Short-circuit as the generated GLSL does: the right side is not evaluated.
      if (op == "&&" && !a) return *out = false, true;
      if (op == "||" && a) return *out = true, true;
      if (!truth(r, &b)) return false;
      *out = b;
      return true;
    }
    if ((op == "==" || op == "!=") &&
        (l->type.is(TypeKind::String) || r->type.is(TypeKind::String))) {
      std::string a, b;
      if (!str(l, &a) || !str(r, &b)) return false;
      *out = (a == b) == (op == "==");
      return true;
    }
    if (op == "==" || op == "!=" || op == "<" || op == ">" || op == "<=" || op == ">=") {
      double a, b;
      if (!num(l, &a) || !num(r, &b)) return false;
      float x = f32(a), y = f32(b);
      *out = op == "=="   ? x == y
             : op == "!=" ? x != y
             : op == "<"  ? x < y
             : op == ">"  ? x > y
             : op == "<=" ? x <= y
                          : x >= y;
      return true;
    }
    if (e->type.is(TypeKind::Float)) {
      double v;
      if (!num(e, &v)) return false;
      *out = v != 0;
      return true;
    }
    return false;
  }
  if (e->kind == ExprKind::Unary && e->text == "!") {
    bool a;
    if (!truth(e->args[0].get(), &a)) return false;
    *out = !a;
    return true;
  }
  if (isBuiltinCall(e, "match") && e->args.size() == 2) {
    std::string p, s;
    if (!str(e->args[0].get(), &p) || !str(e->args[1].get(), &s)) return false;
    return matchSL(p, s, out);
  }
  if (e->kind == ExprKind::Ternary && e->type.is(TypeKind::Bool)) {
    bool c;
    if (!truth(e->args[0].get(), &c)) return false;
    return truth(e->args[c ? 1 : 2].get(), out);
  }
  if (e->type.is(TypeKind::Float)) {
    double v;
    if (!num(e, &v)) return false;
    *out = v != 0;
    return true;
  }
  return false;
}

std::string formatSL(const std::string& f, const std::vector<FormatArg>& args) {
  std::string out;
  size_t ai = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i] != '%') {
      out += f[i];
      continue;
    }
    size_t j = i + 1;
    while (j < f.size() && std::string("0123456789.-+ #").find(f[j]) != std::string::npos) ++j;
    if (j >= f.size()) break;
    char c = f[j];
    std::string spec = f.substr(i, j - i);
    i = j;
    if (c == '%') {
      out += '%';
      continue;
    }
    if (ai >= args.size()) continue;
    const FormatArg& a = args[ai++];
    char buf[512];
    if (c == 's')
      std::snprintf(buf, sizeof buf, (spec + "s").c_str(),
                    a.isString ? a.s.c_str() : std::to_string(a.f).c_str());
    else if (a.isString)
      std::snprintf(buf, sizeof buf, "%s", a.s.c_str());
    else if (c == 'd' || c == 'i')
      std::snprintf(buf, sizeof buf, (spec + "d").c_str(), int(a.f));
    else if (c == 'f' || c == 'e' || c == 'g' || c == 'E' || c == 'G')
      std::snprintf(buf, sizeof buf, (spec + c).c_str(), a.f);
    else
      std::snprintf(buf, sizeof buf, (spec + "g").c_str(), a.f);
    out += buf;
  }
  return out;
}

bool matchSL(const std::string& pattern, const std::string& subject, bool* found) {
  try {
    std::regex re(pattern, std::regex::extended);
    *found = std::regex_search(subject, re);
    return true;
  } catch (std::regex_error&) {
    return false;
  }
}

}  // namespace tessera::sl
