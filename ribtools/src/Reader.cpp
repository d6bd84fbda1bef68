// The RIB reader: collects the values of one request at a time from the lexer, types them
// by the request table and the declarations, and hands the Request to the handler.
#include "tessera/rib/Reader.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <istream>

#include "ByteSource.h"
#include "Lexer.h"
#include "tessera/rib/PrimVars.h"
#include "tessera/rib/RequestTable.h"
#include "tessera/rib/SearchPath.h"

namespace tessera::rib {

namespace {
const char* severityName(Severity s) {
  switch (s) {
    case Severity::Info:
      return "info";
    case Severity::Warning:
      return "warning";
    case Severity::Error:
      return "error";
    case Severity::Severe:
      return "severe error";
  }
  return "error";
}

bool fileExists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string dirName(const std::string& p) {
  size_t k = p.rfind('/');
  return k == std::string::npos ? std::string() : p.substr(0, k);
}

constexpr int kMaxArchiveDepth = 64;
}  // namespace

std::string formatDiagnostic(const Diagnostic& d) {
  std::string s;
  if (!d.loc.file.empty()) {
    s += d.loc.file;
    if (d.loc.line > 0) s += ":" + std::to_string(d.loc.line);
    s += ": ";
  }
  s += severityName(d.severity);
  s += ": ";
  s += d.message;
  return s;
}

// ---------------------------------------------------------------------------------------
// Values of one request as read, before typing.

namespace {
struct NumArray {
  std::vector<int> ints;
  std::vector<float> floats;
  bool isFloat = false;
  size_t size() const { return isFloat ? floats.size() : ints.size(); }
  void clear() {
    ints.clear();
    floats.clear();
    isFloat = false;
  }
  void toFloat() {
    if (isFloat) return;
    floats.resize(ints.size());
    for (size_t k = 0; k < ints.size(); ++k) floats[k] = float(ints[k]);
    ints.clear();
    isFloat = true;
  }
};

struct Value {
  enum class Kind { Int, Float, String, Nums, Strings } kind = Kind::Int;
  int i = 0;
  float f = 0;
  std::string s;
  NumArray nums;
  std::vector<std::string> strs;
  int line = 0;
  bool isNumber() const { return kind == Kind::Int || kind == Kind::Float; }
  float asFloat() const { return kind == Kind::Int ? float(i) : f; }
};

std::string describe(const Value& v) {
  switch (v.kind) {
    case Value::Kind::Int:
      return "integer " + std::to_string(v.i);
    case Value::Kind::Float:
      return "number";
    case Value::Kind::String:
      return "string \"" + v.s + "\"";
    case Value::Kind::Nums:
      return "numeric array of " + std::to_string(v.nums.size());
    case Value::Kind::Strings:
      return "string array";
  }
  return "value";
}

bool floatToInt(float f, int* out) {
  if (!(f >= -2147483648.0f && f < 2147483648.0f) || std::floor(f) != f) return false;
  *out = int(f);
  return true;
}
}  // namespace

class Reader::Parser {
 public:
  Parser(Reader& r, std::unique_ptr<ByteSource> src, const std::string& file)
      : reader_(r), lex_(std::move(src)), file_(file) {}
  void run();

 private:
  void error(int line, std::string msg) { reader_.report(Severity::Error, {file_, line}, msg); }
  Value& newValue() {
    if (nvals_ == values_.size()) values_.emplace_back();
    Value& v = values_[nvals_++];
    v.line = lex_.tokenLine();
    return v;
  }
  // Collects values until the next request name; returns false if the request is bad
  // (already reported). t receives the token that ended the request.
  bool collect(Lexer::Tok& t);
  bool build(const RequestSpec& spec, Request& req);
  bool buildParams(Request& req, size_t vi);
  void flushRecords();

  Reader& reader_;
  Lexer lex_;
  std::string file_;
  std::vector<Value> values_;
  size_t nvals_ = 0;
  std::vector<std::pair<std::string, int>> records_;
  Request req_;
  // Array storage is recycled from delivered requests, so big arrays do not regrow (and
  // fault in fresh pages) request after request.
  std::vector<std::vector<float>> floatPool_;
  std::vector<std::vector<int>> intPool_;
  template <class T>
  static void take(std::vector<std::vector<T>>& pool, std::vector<T>& v) {
    if (v.capacity() == 0 && !pool.empty()) {
      v.swap(pool.back());
      pool.pop_back();
    }
    v.clear();
  }
  template <class T>
  static void give(std::vector<std::vector<T>>& pool, std::vector<T>& v) {
    if (v.capacity() >= 64 && pool.size() < 32) pool.push_back(std::move(v));
  }
  void recycle(Request& r) {
    for (Arg& a : r.args) {
      give(floatPool_, a.fa);
      give(intPool_, a.ia);
    }
    for (Param& p : r.params) {
      give(floatPool_, p.floats);
      give(intPool_, p.ints);
    }
  }
};

bool Reader::Parser::collect(Lexer::Tok& t) {
  using Tok = Lexer::Tok;
  nvals_ = 0;
  bool ok = true;
  for (;;) {
    t = lex_.next();
    switch (t) {
      case Tok::End:
      case Tok::Name:
        return ok;
      case Tok::Structure:
        records_.emplace_back(lex_.text, lex_.tokenLine());
        break;
      case Tok::Error:
        if (ok) error(lex_.tokenLine(), lex_.text);
        ok = false;
        break;
      case Tok::Int: {
        Value& v = newValue();
        v.kind = Value::Kind::Int;
        v.i = lex_.intValue;
        break;
      }
      case Tok::Float: {
        Value& v = newValue();
        v.kind = Value::Kind::Float;
        v.f = lex_.floatValue;
        break;
      }
      case Tok::String: {
        Value& v = newValue();
        v.kind = Value::Kind::String;
        v.s.swap(lex_.text);
        break;
      }
      case Tok::FloatArray: {
        Value& v = newValue();
        v.kind = Value::Kind::Nums;
        v.nums.clear();
        take(floatPool_, v.nums.floats);
        v.nums.isFloat = true;
        v.nums.floats.swap(lex_.floats);
        break;
      }
      case Tok::RBracket:
        if (ok) error(lex_.tokenLine(), "unexpected ']'");
        ok = false;
        break;
      case Tok::LBracket: {
        Value& v = newValue();
        v.kind = Value::Kind::Nums;
        v.nums.clear();
        take(intPool_, v.nums.ints);
        take(floatPool_, v.nums.floats);
        v.strs.clear();
        bool strings = false, numbers = false;
        const int openLine = lex_.tokenLine();
        for (;;) {
          t = lex_.next();
          if (t == Tok::Int) {
            numbers = true;
            if (v.nums.isFloat)
              v.nums.floats.push_back(float(lex_.intValue));
            else
              v.nums.ints.push_back(lex_.intValue);
          } else if (t == Tok::Float) {
            numbers = true;
            if (!v.nums.isFloat) v.nums.toFloat();
            v.nums.floats.push_back(lex_.floatValue);
          } else if (t == Tok::RBracket) {
            break;
          } else if (t == Tok::String) {
            strings = true;
            v.strs.push_back(lex_.text);
          } else if (t == Tok::FloatArray) {
            numbers = true;
            v.nums.toFloat();
            v.nums.floats.insert(v.nums.floats.end(), lex_.floats.begin(), lex_.floats.end());
          } else if (t == Tok::Structure) {
            records_.emplace_back(lex_.text, lex_.tokenLine());
          } else if (t == Tok::Error) {
            if (ok) error(lex_.tokenLine(), lex_.text);
            ok = false;
          } else if (t == Tok::LBracket) {
            if (ok) error(lex_.tokenLine(), "nested '[' in an array");
            ok = false;
          } else {  // Name or End: the array was never closed
            if (ok)
              error(openLine,
                    "unterminated array (opened on line " + std::to_string(openLine) + ")");
            return false;
          }
        }
        if (strings && numbers) {
          if (ok) error(openLine, "array mixes numbers and strings");
          ok = false;
        }
        if (strings) v.kind = Value::Kind::Strings;
        break;
      }
      case Tok::Defined:
        break;
    }
  }
}

void Reader::Parser::flushRecords() {
  for (auto& [text, line] : records_)
    reader_.handler_.archiveRecord("structure", text, SourceLoc{file_, line});
  records_.clear();
}

void Reader::Parser::run() {
  using Tok = Lexer::Tok;
  Tok t = lex_.next();
  for (;;) {
    if (t == Tok::End || reader_.stopped_) break;
    if (t == Tok::Structure) {
      records_.emplace_back(lex_.text, lex_.tokenLine());
      flushRecords();
      t = lex_.next();
      continue;
    }
    if (t != Tok::Name) {
      // Garbage between requests: report once, skip to the next request name.
      if (t == Tok::Error)
        error(lex_.tokenLine(), lex_.text);
      else
        error(lex_.tokenLine(), "expected a request name");
      while (t != Tok::Name && t != Tok::End) {
        t = lex_.next();
        if (t == Tok::Structure) records_.emplace_back(lex_.text, lex_.tokenLine());
      }
      flushRecords();
      continue;
    }
    std::string name = lex_.text;
    const int line = lex_.tokenLine();
    const RequestSpec* spec = findRequest(name);
    bool ok = collect(t);
    if (!spec) {
      error(line, "unknown request '" + name + "' (skipped)");
    } else if (ok) {
      req_.name = std::move(name);
      req_.loc = SourceLoc{file_, line};
      recycle(req_);
      req_.args.clear();
      req_.params.clear();
      if (build(*spec, req_)) reader_.handleRequest(req_);
    }
    flushRecords();
  }
  if (!lex_.sourceError().empty()) error(lex_.line(), "read error: " + lex_.sourceError());
}

bool Reader::Parser::build(const RequestSpec& spec, Request& req) {
  const int line = req.loc.line;
  auto fail = [&](const std::string& msg) {
    error(line, req.name + ": " + msg);
    return false;
  };
  size_t vi = 0, elem = 0;  // value index, element index when spreading an array
  int argNo = 0;
  const char* sig = spec.signature;
  // Takes one scalar number (from a scalar value or the next element of an array).
  auto takeScalar = [&](float* f, bool* isInt, int* i) -> bool {
    if (vi >= nvals_) return false;
    Value& v = values_[vi];
    if (v.kind == Value::Kind::Nums) {
      if (v.nums.size() == 0) return false;
      if (v.nums.isFloat) {
        *f = v.nums.floats[elem];
        *isInt = false;
      } else {
        *i = v.nums.ints[elem];
        *isInt = true;
      }
      if (++elem == v.nums.size()) {
        ++vi;
        elem = 0;
      }
      return true;
    }
    if (!v.isNumber()) return false;
    *isInt = v.kind == Value::Kind::Int;
    *f = v.f;
    *i = v.i;
    ++vi;
    return true;
  };
  for (const char* p = sig; *p; ++p) {
    char k = *p;
    if (k == '?') {
      if (vi >= nvals_) break;
      continue;
    }
    size_t fixed = 0;
    while (p[1] >= '0' && p[1] <= '9') fixed = fixed * 10 + size_t(*++p - '0');
    ++argNo;
    // Built only on the error paths (hot loop otherwise).
#define argName ("argument " + std::to_string(argNo))
    if (vi >= nvals_) return fail("missing " + argName);
    if (elem != 0 && k != 'f' && k != 'i')
      return fail("too many numbers in the array before " + argName);
    Arg a;
    Value& v = values_[vi];
    switch (k) {
      case 'f':
      case 'i': {
        float f = 0;
        int iv = 0;
        bool isInt = false;
        if (!takeScalar(&f, &isInt, &iv))
          return fail(argName + " must be a number, found " + describe(v));
        if (k == 'f') {
          a.kind = Arg::Kind::Float;
          a.f = isInt ? float(iv) : f;
        } else {
          a.kind = Arg::Kind::Int;
          if (isInt)
            a.i = iv;
          else if (!floatToInt(f, &a.i))
            return fail(argName + " must be an integer");
        }
        break;
      }
      case 's':
        if (v.kind == Value::Kind::String)
          a.s = std::move(v.s);
        else if (v.kind == Value::Kind::Strings && v.strs.size() == 1)
          a.s = std::move(v.strs[0]);
        else
          return fail(argName + " must be a string, found " + describe(v));
        a.kind = Arg::Kind::String;
        ++vi;
        break;
      case 'S':
        a.kind = Arg::Kind::StringArray;
        if (v.kind == Value::Kind::Strings)
          a.sa = std::move(v.strs);
        else if (v.kind == Value::Kind::String)
          a.sa.push_back(std::move(v.s));
        else if (v.kind == Value::Kind::Nums && v.nums.size() == 0) {
        } else
          return fail(argName + " must be a string array, found " + describe(v));
        ++vi;
        break;
      case 'h':
        if (v.kind == Value::Kind::String) {
          a.kind = Arg::Kind::String;
          a.s = std::move(v.s);
        } else if (v.kind == Value::Kind::Int) {
          a.kind = Arg::Kind::Int;
          a.i = v.i;
        } else if (v.kind == Value::Kind::Float && floatToInt(v.f, &a.i)) {
          a.kind = Arg::Kind::Int;
        } else {
          return fail(argName + " must be an integer or string handle, found " + describe(v));
        }
        ++vi;
        break;
      case 'v':
        if (v.kind == Value::Kind::String) {
          a.kind = Arg::Kind::String;
          a.s = std::move(v.s);
          ++vi;
        } else {
          float f = 0;
          int iv = 0;
          bool isInt = false;
          if (!takeScalar(&f, &isInt, &iv))
            return fail(argName + " must be a number or string, found " + describe(v));
          a.kind = Arg::Kind::Float;
          a.f = isInt ? float(iv) : f;
        }
        break;
      case 'b':
        if (v.kind == Value::Kind::String) {
          a.kind = Arg::Kind::String;
          a.s = std::move(v.s);
          ++vi;
          break;
        }
        fixed = 16;
        [[fallthrough]];
      case 'F':
      case 'c':
      case 'I': {
        const bool wantInt = k == 'I';
        NumArray nums;
        if (v.kind == Value::Kind::Nums) {
          nums = std::move(v.nums);
          ++vi;
        } else if (v.isNumber()) {
          // A run of bare numbers: exactly `fixed` of them, or all that follow.
          while (vi < nvals_ && values_[vi].isNumber() && (fixed == 0 || nums.size() < fixed)) {
            Value& x = values_[vi++];
            if (x.kind == Value::Kind::Int && !nums.isFloat)
              nums.ints.push_back(x.i);
            else {
              nums.toFloat();
              nums.floats.push_back(x.asFloat());
            }
          }
        } else if (v.kind == Value::Kind::Strings && v.strs.empty()) {
          ++vi;
        } else {
          return fail(argName + " must be a numeric array, found " + describe(v));
        }
        if (fixed && nums.size() != fixed)
          return fail(argName + " must have " + std::to_string(fixed) + " values, found " +
                      std::to_string(nums.size()));
        if (wantInt) {
          a.kind = Arg::Kind::IntArray;
          if (!nums.isFloat)
            a.ia = std::move(nums.ints);
          else {
            a.ia.resize(nums.floats.size());
            for (size_t j = 0; j < nums.floats.size(); ++j)
              if (!floatToInt(nums.floats[j], &a.ia[j]))
                return fail(argName + " must hold integers");
          }
        } else {
          a.kind = Arg::Kind::FloatArray;
          nums.toFloat();
          a.fa = std::move(nums.floats);
        }
        if (k == 'c' && int(a.fa.size()) != reader_.decls_.colorComponents())
          return fail("expected " + std::to_string(reader_.decls_.colorComponents()) +
                      " color components, found " + std::to_string(a.fa.size()));
        break;
      }
      default:
        return fail("internal error: bad signature");
    }
    req.args.push_back(std::move(a));
  }
#undef argName
  if (elem != 0) return fail("too many numbers in an array argument");
  if (!spec.hasParams) {
    if (vi < nvals_) return fail("unexpected " + describe(values_[vi]) + " after the arguments");
    return true;
  }
  return buildParams(req, vi);
}

namespace {
// Requests whose parameter lists are a shader's parameters (RISpec: the shader declares them).
bool isShaderRequest(const std::string& name) {
  return name == "Surface" || name == "Displacement" || name == "Atmosphere" ||
         name == "Interior" || name == "Exterior" || name == "LightSource" ||
         name == "AreaLightSource" || name == "Imager" || name == "Deformation" || name == "Shader";
}
}  // namespace

bool Reader::Parser::buildParams(Request& req, size_t vi) {
  const DeclarationTable& decls = reader_.decls_;
  while (vi < nvals_) {
    Value& tok = values_[vi];
    if (tok.kind != Value::Kind::String) {
      error(tok.line, req.name + ": expected a parameter name, found " + describe(tok) +
                          " (rest of the parameter list skipped)");
      return true;  // keep the request with the parameters read so far
    }
    if (vi + 1 >= nvals_) {
      error(tok.line, req.name + ": parameter \"" + tok.s + "\" has no value");
      return true;
    }
    Value& val = values_[vi + 1];
    vi += 2;
    Param p;
    std::string err;
    if (!decls.resolve(tok.s, &p.name, &p.decl, &err)) {
      if (!isShaderRequest(req.name) || tok.s.find_first_of(" \t\n") != std::string::npos) {
        error(tok.line, req.name + ": " + err + " (parameter skipped)");
        continue;
      }
      // A shader's own parameter: typed later from the shader's parameter list.
      p.name = tok.s;
      p.decl = Declaration{};
      p.decl.declared = false;
      p.decl.type = (val.kind == Value::Kind::String || val.kind == Value::Kind::Strings)
                        ? ParamType::String
                        : ParamType::Float;
    }
    const std::string what = req.name + ": parameter \"" + p.name + "\" (" + toString(p.decl) + ")";
    bool ok = true;
    switch (p.decl.type) {
      case ParamType::String:
        if (val.kind == Value::Kind::String)
          p.strings.push_back(std::move(val.s));
        else if (val.kind == Value::Kind::Strings)
          p.strings = std::move(val.strs);
        else
          ok = false;
        break;
      case ParamType::Integer:
        if (val.kind == Value::Kind::Int)
          p.ints.push_back(val.i);
        else if (val.kind == Value::Kind::Float) {
          int iv;
          if (floatToInt(val.f, &iv))
            p.ints.push_back(iv);
          else
            ok = false;
        } else if (val.kind == Value::Kind::Nums) {
          if (!val.nums.isFloat)
            p.ints = std::move(val.nums.ints);
          else {
            p.ints.resize(val.nums.floats.size());
            for (size_t j = 0; j < p.ints.size() && ok; ++j)
              ok = floatToInt(val.nums.floats[j], &p.ints[j]);
          }
        } else
          ok = false;
        break;
      default:
        if (val.isNumber())
          p.floats.push_back(val.asFloat());
        else if (val.kind == Value::Kind::Nums) {
          val.nums.toFloat();
          p.floats = std::move(val.nums.floats);
        } else
          ok = false;
    }
    if (!ok) {
      error(val.line, what + ": expected " +
                          (p.decl.type == ParamType::String    ? std::string("strings")
                           : p.decl.type == ParamType::Integer ? std::string("integers")
                                                               : std::string("numbers")) +
                          ", found " + describe(val) + " (parameter skipped)");
      continue;
    }
    const size_t per = size_t(p.decl.componentsPerElement()) * size_t(p.decl.arraySize);
    const size_t n = p.valueCount();
    if (n == 0 || n % per != 0) {
      error(val.line, what + ": " + std::to_string(n) + " values is not a multiple of " +
                          std::to_string(per) + " (parameter skipped)");
      continue;
    }
    req.params.push_back(std::move(p));
  }
  return true;
}

// ---------------------------------------------------------------------------------------

Reader::Reader(RequestHandler& handler) : handler_(handler) {}
Reader::~Reader() = default;

void Reader::report(Severity s, const SourceLoc& loc, std::string message) {
  if (s == Severity::Error || s == Severity::Severe) ++errors_;
  if (s == Severity::Warning) ++warnings_;
  Diagnostic d{s, loc, std::move(message)};
  const bool isError = s == Severity::Error || s == Severity::Severe;
  if (errorMode_ == ErrorMode::Ignore && s != Severity::Severe) return;
  if (diag_)
    diag_(d);
  else
    std::fprintf(stderr, "%s\n", formatDiagnostic(d).c_str());
  if (isError && errorMode_ == ErrorMode::Abort) stopped_ = true;
}

void Reader::setArchiveSearchPath(std::vector<std::string> dirs) {
  archivePath_ = dirs;
  callerArchivePath_ = std::move(dirs);
}

std::string Reader::findArchive(const std::string& name, const std::string& including) const {
  if (name.empty()) return {};
  if (name[0] == '/') return fileExists(name) ? name : std::string();
  if (fileExists(name)) return name;
  std::string dir = dirName(including);
  if (!dir.empty() && fileExists(dir + "/" + name)) return dir + "/" + name;
  for (const std::string& d : archivePath_) {
    std::string p = d.empty() ? name : d + "/" + name;
    if (fileExists(p)) return p;
  }
  return {};
}

bool Reader::readSource(std::unique_ptr<ByteSource> src, const std::string& name) {
  if (int(fileStack_.size()) >= kMaxArchiveDepth) {
    report(Severity::Error, {name, 0}, "archives nested too deeply (recursive ReadArchive?)");
    return false;
  }
  const int before = errors_;
  if (fileStack_.empty()) stopped_ = false;
  fileStack_.push_back(name);
  {
    Parser parser(*this, detectCompression(std::move(src)), name);
    parser.run();
  }
  fileStack_.pop_back();
  return errors_ == before && !stopped_;
}

bool Reader::readFile(const std::string& path) {
  std::string err;
  auto src = openFileSource(path, &err);
  if (!src) {
    report(Severity::Error, {path, 0}, "cannot open: " + err);
    return false;
  }
  return readSource(std::move(src), path);
}

bool Reader::readStream(std::istream& in, const std::string& name) {
  return readSource(makeStreamSource(in), name);
}

bool Reader::readString(std::string_view text, const std::string& name) {
  return readSource(makeMemorySource(text), name);
}

void Reader::handleRequest(Request& r) {
  // A view: its == compares lengths first, so the chain below costs no memcmp per request.
  const std::string_view n = r.name;
  if (!recording_.empty()) {
    if (n == "ArchiveBegin") ++recordDepth_;
    if (n == "ArchiveEnd" && --recordDepth_ == 0) {
      recording_.clear();
      return;
    }
    inlineArchives_.back().second.push_back(r);
    return;
  }
  if (n == "ArchiveBegin" && expandArchives_) {
    recording_ = r.args[0].s;
    recordDepth_ = 1;
    for (size_t k = 0; k < inlineArchives_.size(); ++k)
      if (inlineArchives_[k].first == recording_)
        inlineArchives_.erase(inlineArchives_.begin() + long(k));
    inlineArchives_.push_back({recording_, {}});
    return;
  }
  if (n == "ReadArchive" && expandArchives_ && !archiveResolver_) {
    for (auto& [name, reqs] : inlineArchives_) {
      if (name != r.args[0].s) continue;
      if (replayDepth_ >= kMaxArchiveDepth) {
        report(Severity::Error, r.loc, "ReadArchive \"" + name + "\": archives nested too deeply");
        return;
      }
      ++replayDepth_;
      const std::vector<Request> copy = reqs;  // a replay may redefine the archive
      for (Request q : copy) handleRequest(q);
      --replayDepth_;
      return;
    }
  }
  if (n == "Declare") {
    std::string err;
    auto d = parseDeclaration(r.args[1].s, false, nullptr, &err, decls_.colorComponents());
    if (!d) {
      report(Severity::Error, r.loc, "Declare \"" + r.args[0].s + "\": " + err);
      return;
    }
    if (r.args[0].s.empty() || r.args[0].s.find(' ') != std::string::npos) {
      report(Severity::Error, r.loc, "Declare: bad parameter name \"" + r.args[0].s + "\"");
      return;
    }
    decls_.declare(r.args[0].s, *d);
  } else if (n == "ColorSamples") {
    const auto& a = r.args[0].fa;
    const auto& b = r.args[1].fa;
    if (a.empty() || a.size() % 3 != 0 || a.size() != b.size()) {
      report(Severity::Error, r.loc,
             "ColorSamples: both matrices must hold 3*n values (n color samples)");
      return;
    }
    decls_.setColorComponents(int(a.size() / 3));
  } else if (n == "ErrorHandler") {
    const std::string& mode = r.args[0].s;
    errorMode_ = mode == "ignore"  ? ErrorMode::Ignore
                 : mode == "abort" ? ErrorMode::Abort
                                   : ErrorMode::Print;
  } else if (n == "FrameBegin") {
    savedColorComponents_ = decls_.colorComponents();
  } else if (n == "Basis") {
    basisSteps_.back() = {r.args[1].i, r.args[3].i};
  } else if (n == "FrameEnd") {
    if (savedColorComponents_ > 0) decls_.setColorComponents(savedColorComponents_);
    savedColorComponents_ = -1;
  } else if (n == "Option" && r.args[0].s == "searchpath") {
    if (const Param* p = r.param("archive"); p && !p->strings.empty())
      archivePath_ = applySearchPath(archivePath_, callerArchivePath_, p->strings[0]);
  } else if (n == "ReadArchive" && expandArchives_) {
    const std::string& name = r.args[0].s;
    if (archiveResolver_) {
      if (!archiveResolver_(name, r.loc))
        report(Severity::Error, r.loc, "ReadArchive: cannot find archive \"" + name + "\"");
      return;
    }
    const std::string including = fileStack_.empty() ? std::string() : fileStack_.back();
    std::string path = findArchive(name, including);
    if (path.empty()) {
      // Name every place looked in, in search order, so a user can fix the search path.
      std::string searched = ".";
      if (!dirName(including).empty()) searched += ":" + dirName(including);
      for (const std::string& d : archivePath_) searched += ":" + d;
      report(Severity::Error, r.loc,
             "ReadArchive: cannot find archive \"" + name + "\" (searched " + searched + ")");
      return;
    }
    readFile(path);
    return;
  }
  if (n == "AttributeBegin" || n == "WorldBegin" || n == "FrameBegin" || n == "SolidBegin" ||
      n == "ObjectBegin") {
    basisSteps_.push_back(basisSteps_.back());
  } else if ((n == "AttributeEnd" || n == "WorldEnd" || n == "FrameEnd" || n == "SolidEnd" ||
              n == "ObjectEnd") &&
             basisSteps_.size() > 1) {
    basisSteps_.pop_back();
  } else if (checkPrimVars_ && !r.params.empty()) {
    std::vector<Diagnostic> problems;
    if (!checkPrimitiveVariableCounts(r, problems, basisSteps_.back().first,
                                      basisSteps_.back().second)) {
      for (Diagnostic& d : problems) report(d.severity, d.loc, d.message + " (skipped)");
      return;
    }
  }
  handler_.request(r);
}

}  // namespace tessera::rib
