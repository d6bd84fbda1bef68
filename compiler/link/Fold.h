// Instance specialisation on uniform string values (issue 3: strings never reach the GPU as
// text). Which shader parameters a shader specialises on, and the compile-time values of
// uniform expressions once a shader instance's values of those parameters are known.
#pragma once

#include <string>
#include <vector>

#include "compiler/frontend/Ast.h"
#include "tessera/sl/Shader.h"

namespace tessera::sl {

// Sets ParamInfo::specialised (see Shader.h) for the checked shader of `m`: the uniform,
// non-output string and float parameters that reach concat/format/match, a comparison of
// strings or the condition of a string-valued ?: in the shader body, directly or through
// shader locals initialised once and never assigned (what ConstFolder can fold).
void markSpecialisedParams(const Module& m, std::vector<ParamInfo>& params);

// Compile-time values of expressions of one group member. Folds literals, specialised
// parameters (their instance values, else their default), locals with an initialiser that are
// never assigned, concat, format, match, string and number comparisons, !, &&, ||, ?:, float
// arithmetic and a few pure built-ins (clamp, min, max, abs, floor, ceil, round, mod, pow,
// sqrt), in 32-bit float arithmetic like the GPU.
class ConstFolder {
 public:
  // `values` null: no parameter is known, unless `assumeParams`, which takes every uniform
  // non-output parameter as known (with placeholder values): "would fold for any instance".
  ConstFolder(const InstanceValues* values, const std::vector<ParamInfo>* params,
              bool assumeParams = false)
      : values_(values), params_(params), assume_(assumeParams) {}
  bool str(const Expr* e, std::string* out) const;
  bool num(const Expr* e, double* out) const;
  bool truth(const Expr* e, bool* out) const;
  // The value of specialised parameter `v` as known to this folder (all elements).
  bool paramStrings(const VarDecl* v, std::vector<std::string>* out) const;
  bool paramFloats(const VarDecl* v, std::vector<float>* out) const;

 private:
  const InstanceValues* values_;
  const std::vector<ParamInfo>* params_;
  bool assume_;
  mutable int depth_ = 0;
  const ParamInfo* info(const VarDecl* v) const;
  bool element(const Expr* e, std::string* s, double* f) const;  // Index
};

// SL's format(): %s, %d/%i, %f/%g/%e (flags, width, precision) and %% of strings and floats.
struct FormatArg {
  bool isString = false;
  std::string s;
  double f = 0;
};
std::string formatSL(const std::string& fmt, const std::vector<FormatArg>& args);

// match(pattern, subject): the POSIX extended regular expression found anywhere in subject.
// Returns false when the pattern is not a valid regular expression.
bool matchSL(const std::string& pattern, const std::string& subject, bool* found);

}  // namespace tessera::sl
