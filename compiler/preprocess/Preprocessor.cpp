// The SL preprocessor. Macro expansion follows Dave Prosser's hide-set algorithm (the one the
// C standard's rules were written from), so nested and recursive macros expand exactly as a
// C compiler expands them.
#include "compiler/preprocess/Preprocessor.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>

namespace tessera::slpp {

// ---------------------------------------------------------------------------------------------
// Diagnostics

std::string Diagnostic::str() const {
  std::string s = file.empty() ? std::string("<unknown>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  s += severity == Severity::Error ? ": error: " : ": warning: ";
  s += message;
  return s;
}

std::string Diagnostic::formatted() const {
  std::string s = str() + "\n";
  if (!sourceLine.empty() && column > 0) {
    s += "  " + sourceLine + "\n  ";
    for (int i = 1; i < column && i <= int(sourceLine.size()); ++i)
      s += sourceLine[i - 1] == '\t' ? '\t' : ' ';
    s += "^\n";
  }
  return s;
}

std::string PreprocessResult::messages() const {
  std::string s;
  for (const auto& d : diagnostics) s += d.formatted();
  return s;
}

std::vector<std::string> splitSearchPath(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == ':' || c == ';') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::pair<std::string, std::string> parseDefine(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos) return {arg, "1"};
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

namespace {

// ---------------------------------------------------------------------------------------------
// Source text normalisation: BOM, encoding, line ends.

bool isValidUtf8(const std::string& s) {
  size_t i = 0, n = s.size();
  while (i < n) {
    unsigned char c = s[i];
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > n) return false;
    if (len == 2 && c < 0xC2) return false;  // overlong
    for (int k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    i += len;
  }
  return true;
}

std::string normalizeSource(const std::string& raw) {
  std::string s = raw;
  if (s.size() >= 3 && s.compare(0, 3, "\xEF\xBB\xBF") == 0) s.erase(0, 3);
  if (!isValidUtf8(s)) {  // Latin-1 (ISO 8859-1) -> UTF-8
    std::string u;
    u.reserve(s.size() + s.size() / 8);
    for (unsigned char c : s) {
      if (c < 0x80) {
        u += char(c);
      } else {
        u += char(0xC0 | (c >> 6));
        u += char(0x80 | (c & 0x3F));
      }
    }
    s.swap(u);
  }
  if (s.find('\r') == std::string::npos) return s;
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\r') {
      out += '\n';
      if (i + 1 < s.size() && s[i + 1] == '\n') ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : s) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  lines.push_back(cur);
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Tokens

enum class TK { Ident, Number, String, Char, Punct, Other, Placemarker, End };

using HideSet = std::shared_ptr<const std::vector<std::string>>;  // sorted, null = empty

bool hsContains(const HideSet& hs, const std::string& name) {
  return hs && std::binary_search(hs->begin(), hs->end(), name);
}
HideSet hsUnion(const HideSet& a, const HideSet& b) {
  if (!a || a->empty()) return b;
  if (!b || b->empty()) return a;
  auto v = std::make_shared<std::vector<std::string>>();
  std::set_union(a->begin(), a->end(), b->begin(), b->end(), std::back_inserter(*v));
  return v;
}
HideSet hsIntersect(const HideSet& a, const HideSet& b) {
  if (!a || !b) return nullptr;
  auto v = std::make_shared<std::vector<std::string>>();
  std::set_intersection(a->begin(), a->end(), b->begin(), b->end(), std::back_inserter(*v));
  return v;
}
HideSet hsAdd(const HideSet& a, const std::string& name) {
  if (hsContains(a, name)) return a;
  auto v = a ? std::make_shared<std::vector<std::string>>(*a)
             : std::make_shared<std::vector<std::string>>();
  v->insert(std::lower_bound(v->begin(), v->end(), name), name);
  return v;
}

struct Token {
  TK kind = TK::End;
  std::string text;
  int file = 0;            // index of the presumed file name
  int line = 0;            // presumed line (after #line)
  int col = 0;             // 1-based byte column
  int phys = 0;            // physical line in the source (for caret display)
  int endPhys = 0;         // physical line of the token's last character
  int source = -1;         // index of the Source it was read from (-1: synthesized)
  bool bol = false;        // first token of a line
  bool space = false;      // whitespace before it
  bool fromMacro = false;  // produced by a macro expansion
  bool pasteOp = false;    // a `##` of a macro body (not one from an argument)
  bool bad = false;        // unterminated string literal
  HideSet hs;
  bool is(const char* p) const { return (kind == TK::Punct || kind == TK::Other) && text == p; }
};

bool isIdentStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool isIdentChar(char c) {
  return isIdentStart(c) || (c >= '0' && c <= '9');
}
bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

const char* const kPuncts3[] = {"...", "<<=", ">>="};
const char* const kPuncts2[] = {"##", "->", "++", "--", "<<", ">>", "<=", ">=", "==", "!=",
                                "&&", "||", "+=", "-=", "*=", "/=", "%=", "&=", "^=", "|="};

// Splits a (spliced, normalised) text into preprocessing tokens, lazily.
class Lexer {
 public:
  struct Error {
    int phys, col;
    std::string message;
  };

  explicit Lexer(const std::string& text) {
    // Phase 2: splice backslash-newline (also backslash, blanks, newline), keeping the physical
    // position of every remaining character.
    text_.reserve(text.size());
    lineOf_.reserve(text.size() + 1);
    colOf_.reserve(text.size() + 1);
    int line = 1, col = 1;
    for (size_t i = 0; i < text.size(); ++i) {
      char c = text[i];
      if (c == '\\') {
        size_t j = i + 1;
        while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
        if (j < text.size() && text[j] == '\n') {
          i = j;
          ++line;
          col = 1;
          continue;
        }
      }
      text_ += c;
      lineOf_.push_back(line);
      colOf_.push_back(col);
      if (c == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    lineOf_.push_back(line);
    colOf_.push_back(col);
  }

  const Token& peek() {
    if (!havePeek_) {
      peek_ = lex();
      havePeek_ = true;
    }
    return peek_;
  }
  Token next() {
    peek();
    havePeek_ = false;
    return std::move(peek_);
  }
  std::vector<Error>& errors() { return errors_; }

  // Re-lexes `s` (for ## pasting): returns true when it is exactly one token.
  static bool singleToken(const std::string& s, Token* out) {
    Lexer lx(s);
    Token t = lx.next();
    if (t.kind == TK::End || t.bad || !lx.errors_.empty()) return false;
    if (lx.next().kind != TK::End) return false;
    *out = t;
    return true;
  }

 private:
  Token lex() {
    Token t;
    bool space = false;
    for (;;) {
      if (pos_ >= text_.size()) {
        t.kind = TK::End;
        t.bol = true;
        t.phys = t.endPhys = lineOf_[pos_];
        t.col = colOf_[pos_];
        return t;
      }
      char c = text_[pos_];
      if (c == '\n') {
        atBol_ = true;
        space = true;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
        space = true;
        ++pos_;
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        size_t end = text_.find("*/", pos_ + 2);
        if (end == std::string::npos) {
          errors_.push_back({lineOf_[pos_], colOf_[pos_], "unterminated comment"});
          pos_ = text_.size();
        } else {
          pos_ = end + 2;
        }
        space = true;
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        space = true;
      } else {
        break;
      }
    }
    size_t start = pos_;
    t.phys = lineOf_[start];
    t.col = colOf_[start];
    t.bol = atBol_;
    t.space = space;
    atBol_ = false;
    char c = text_[pos_];
    auto at = [&](size_t i) { return i < text_.size() ? text_[i] : '\0'; };
    if (isIdentStart(c)) {
      while (isIdentChar(at(pos_))) ++pos_;
      t.kind = TK::Ident;
    } else if (isDigit(c) || (c == '.' && isDigit(at(pos_ + 1)))) {
      ++pos_;
      for (;;) {
        char d = at(pos_);
        if ((d == '+' || d == '-') && pos_ > start) {
          char e = text_[pos_ - 1];
          if (e == 'e' || e == 'E' || e == 'p' || e == 'P') {
            ++pos_;
            continue;
          }
          break;
        }
        if (isIdentChar(d) || d == '.') {
          ++pos_;
          continue;
        }
        break;
      }
      t.kind = TK::Number;
    } else if (c == '"' || c == '\'') {
      size_t i = pos_ + 1;
      bool closed = false;
      while (i < text_.size() && text_[i] != '\n') {
        if (text_[i] == '\\' && i + 1 < text_.size() && text_[i + 1] != '\n') {
          i += 2;
          continue;
        }
        if (text_[i] == c) {
          closed = true;
          ++i;
          break;
        }
        ++i;
      }
      if (c == '\'' && !closed) {  // a lone apostrophe (SL has no character literals)
        pos_ = start + 1;
        t.kind = TK::Other;
      } else {
        pos_ = i;
        t.kind = c == '"' ? TK::String : TK::Char;
        t.bad = !closed;
      }
    } else {
      t.kind = TK::Punct;
      size_t len = 1;
      for (const char* p : kPuncts3)
        if (text_.compare(pos_, 3, p) == 0) len = 3;
      if (len == 1)
        for (const char* p : kPuncts2)
          if (text_.compare(pos_, 2, p) == 0) len = 2;
      if (len == 1) {
        static const char singles[] = "#()[]{},;:?.+-*/%<>=!~^&|@$`\\";
        if (!std::strchr(singles, c)) t.kind = TK::Other;
        if (static_cast<unsigned char>(c) >= 0x80) {  // one whole UTF-8 sequence
          while (pos_ + len < text_.size() &&
                 (static_cast<unsigned char>(text_[pos_ + len]) >> 6) == 2)
            ++len;
        }
      }
      pos_ += len;
    }
    t.text = text_.substr(start, pos_ - start);
    t.endPhys = lineOf_[pos_ > start ? pos_ - 1 : start];
    return t;
  }

  std::string text_;
  std::vector<int> lineOf_, colOf_;
  size_t pos_ = 0;
  bool atBol_ = true;
  Token peek_;
  bool havePeek_ = false;
  std::vector<Error> errors_;
};

// ---------------------------------------------------------------------------------------------
// The preprocessor proper

struct Macro {
  std::string name;
  bool functionLike = false;
  bool variadic = false;
  std::vector<std::string> params;
  std::vector<Token> body;
  std::string where;  // file:line of the definition
};

struct Conditional {
  bool parentActive = true;
  bool active = false;
  bool taken = false;  // some branch was taken
  bool seenElse = false;
  Token at;  // the #if/#ifdef/#ifndef, for "unterminated"
};

struct Source {
  std::string path;  // as opened (for messages when no #line renames it)
  std::string dir;   // for "..." includes; empty for none
  std::string canonical;
  std::unique_ptr<Lexer> lexer;
  std::vector<std::string> lines;  // physical lines, for caret display
  int index = 0;                   // in Preprocessor::allSources_
  int fileId = 0;
  int lineDelta = 0;
  size_t condBase = 0;  // conditional stack depth when the file was entered
};

std::string quoteString(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

bool pasteHazard(const Token& a, const Token& b) {
  if (a.text.empty() || b.text.empty()) return false;
  char x = a.text.back(), y = b.text.front();
  if (isIdentChar(x) && isIdentChar(y)) return true;
  if (a.kind == TK::Number && (y == '.' || ((y == '+' || y == '-') && std::strchr("eEpP", x))))
    return true;
  if (x == '.' && isDigit(y)) return true;
  const char pair[3] = {x, y, 0};
  for (const char* p : kPuncts2)
    if (std::strcmp(p, pair) == 0) return true;
  return std::strcmp(pair, "//") == 0 || std::strcmp(pair, "/*") == 0 ||
         std::strcmp(pair, "..") == 0;
}

class Preprocessor {
 public:
  Preprocessor(const PreprocessOptions& options, PreprocessResult& result)
      : opt_(options), res_(result) {
    fileNames_.push_back("<command line>");
  }

  void run(const std::string& text, const std::string& name, const std::string& dir) {
    std::string prelude = "#define __TESSERA__ 1\n#define __SL__ 1\n";
    for (const auto& [n, v] : opt_.defines) {
      std::string value = v;
      std::replace(value.begin(), value.end(), '\n', ' ');
      prelude += "#define " + n + " " + value + "\n";
    }
    for (const auto& u : opt_.undefines) prelude += "#undef " + u + "\n";
    std::error_code ec;
    std::string canonical;
    if (std::filesystem::is_regular_file(name, ec))
      canonical = std::filesystem::weakly_canonical(name, ec).string();
    pushSource(text, name, dir, ec ? "" : canonical);
    if (opt_.lineMarkers) out_ = "#line 1 " + quoteString(name) + "\n";
    started_ = true;
    curFile_ = cur().fileId;
    curLine_ = 1;
    pushSource(prelude, "<command line>", "", "");
    loop();
    out_ += '\n';
    res_.text = std::move(out_);
    res_.ok = std::none_of(res_.diagnostics.begin(), res_.diagnostics.end(),
                           [](const auto& d) { return d.severity == Diagnostic::Severity::Error; });
  }

 private:
  // ----- sources and diagnostics -----

  int fileId(const std::string& name) {
    auto it = fileIds_.find(name);
    if (it != fileIds_.end()) return it->second;
    fileNames_.push_back(name);
    return fileIds_[name] = int(fileNames_.size()) - 1;
  }

  void pushSource(const std::string& rawText, const std::string& path, const std::string& dir,
                  const std::string& canonical) {
    auto src = std::make_unique<Source>();
    std::string text = normalizeSource(rawText);
    src->path = path;
    src->dir = dir;
    src->canonical = canonical;
    src->lines = splitLines(text);
    src->lexer = std::make_unique<Lexer>(text);
    src->fileId = path == "<command line>" ? 0 : fileId(path);
    src->condBase = conds_.size();
    src->index = int(allSources_.size());
    allSources_.push_back(std::make_shared<std::vector<std::string>>(src->lines));
    sources_.push_back(std::move(src));
  }

  void diag(Diagnostic::Severity sev, const Token& at, const std::string& msg) {
    Diagnostic d;
    d.severity = sev;
    d.file = fileNames_[at.file];
    d.line = at.line;
    d.column = at.col;
    d.message = msg;
    int si = at.source;
    if (si >= 0 && si < int(allSources_.size()) && allSources_[si] && at.phys >= 1 &&
        at.phys <= int(allSources_[si]->size()))
      d.sourceLine = (*allSources_[si])[at.phys - 1];
    res_.diagnostics.push_back(std::move(d));
  }
  void error(const Token& at, const std::string& msg) {
    diag(Diagnostic::Severity::Error, at, msg);
  }
  void warning(const Token& at, const std::string& msg) {
    diag(Diagnostic::Severity::Warning, at, msg);
  }

  Source& cur() { return *sources_.back(); }

  // Next raw token of the current source, located in presumed coordinates.
  Token rawNext() {
    Source& s = cur();
    Token t = s.lexer->next();
    locate(t, s);
    for (const auto& e : s.lexer->errors()) {
      Token at;
      at.phys = e.phys;
      at.col = e.col;
      locate(at, s);
      error(at, e.message);
    }
    s.lexer->errors().clear();
    return t;
  }
  void locate(Token& t, Source& s) {
    t.file = s.fileId;
    t.line = t.phys + s.lineDelta;
    t.source = s.index;
  }

  // Tokens of the rest of the current directive line.
  std::vector<Token> restOfLine() {
    std::vector<Token> v;
    while (!cur().lexer->peek().bol) v.push_back(rawNext());
    return v;
  }

  bool active() const { return conds_.empty() || conds_.back().active; }

  // ----- main loop -----

  void loop() {
    while (!sources_.empty()) {
      Token t = rawNext();
      if (t.kind == TK::End) {
        endOfSource(t);
        continue;
      }
      if (t.bol && t.is("#")) {
        directive(t);
        continue;
      }
      if (!active()) continue;
      pending_.push_front(std::move(t));
      std::vector<Token> out;
      expand(pending_, out, true);
      for (const auto& o : out) emit(o);
    }
  }

  void endOfSource(const Token& end) {
    Source& s = cur();
    while (conds_.size() > s.condBase) {
      const Token& at = conds_.back().at;
      error(at, "unterminated #" + std::string(at.text) +
                    " (no matching #endif before the end of " + fileNames_[end.file] + ")");
      conds_.pop_back();
    }
    sources_.pop_back();
  }

  // ----- output -----

  void emit(const Token& t) {
    if (t.kind == TK::Placemarker) return;
    if (t.bad && !t.fromMacro) error(t, "missing terminating \" character");
    if (!started_ || t.file != curFile_ || t.line < curLine_ || t.line > curLine_ + 8) {
      if (started_) out_ += '\n';
      if (opt_.lineMarkers)
        out_ += "#line " + std::to_string(t.line) + " " + quoteString(fileNames_[t.file]) + "\n";
      started_ = true;
      curFile_ = t.file;
      curLine_ = t.line;
      curCol_ = 1;
    } else {
      while (curLine_ < t.line) {
        out_ += '\n';
        ++curLine_;
        curCol_ = 1;
      }
    }
    if (t.col > curCol_) {
      out_.append(size_t(t.col - curCol_), ' ');
      curCol_ = t.col;
    } else if (curCol_ > 1 && (t.space || pasteHazard(last_, t))) {
      out_ += ' ';
      ++curCol_;
    }
    out_ += t.text;
    curCol_ += int(t.text.size());
    last_ = t;
  }

  // ----- macro expansion -----

  // Peeks the next token of running text: from `in`, then (when fromLexer) from the current
  // source as long as it is not a directive line or its end.
  const Token* peekText(std::deque<Token>& in, bool fromLexer) {
    if (!in.empty()) return &in.front();
    if (!fromLexer || sources_.empty()) return nullptr;
    while (true) {
      const Token& p = cur().lexer->peek();
      if (p.kind == TK::End || (p.bol && p.is("#"))) return nullptr;
      if (!active()) return nullptr;
      Token t = rawNext();
      in.push_back(std::move(t));
      return &in.front();
    }
  }

  void expand(std::deque<Token>& in, std::vector<Token>& out, bool fromLexer) {
    while (!in.empty()) {
      Token t = std::move(in.front());
      in.pop_front();
      if (t.kind != TK::Ident) {
        out.push_back(std::move(t));
        continue;
      }
      if (t.text == "__LINE__" || t.text == "__FILE__") {
        Token r = t;
        if (t.text == "__LINE__") {
          r.kind = TK::Number;
          r.text = std::to_string(t.line);
        } else {
          r.kind = TK::String;
          r.text = quoteString(fileNames_[t.file]);
        }
        out.push_back(std::move(r));
        continue;
      }
      auto it = macros_.find(t.text);
      if (it == macros_.end() || hsContains(t.hs, t.text)) {
        out.push_back(std::move(t));
        continue;
      }
      const Macro& m = it->second;
      if (!m.functionLike) {
        auto body = substitute(m, {}, hsAdd(t.hs, m.name), t);
        in.insert(in.begin(), body.begin(), body.end());
        continue;
      }
      const Token* p = peekText(in, fromLexer);
      if (!p || !p->is("(")) {
        out.push_back(std::move(t));
        continue;
      }
      std::vector<std::vector<Token>> args;
      Token rparen;
      if (!collectArgs(m, t, in, fromLexer, args, rparen)) continue;
      auto body = substitute(m, args, hsAdd(hsIntersect(t.hs, rparen.hs), m.name), t);
      in.insert(in.begin(), body.begin(), body.end());
    }
  }

  bool collectArgs(const Macro& m, const Token& name, std::deque<Token>& in, bool fromLexer,
                   std::vector<std::vector<Token>>& args, Token& rparen) {
    in.pop_front();  // '('
    args.emplace_back();
    int depth = 0;
    for (;;) {
      const Token* p = peekText(in, fromLexer);
      if (!p) {
        error(name, "unterminated argument list invoking macro '" + m.name + "'");
        return false;
      }
      Token t = std::move(in.front());
      in.pop_front();
      if (t.is("(")) {
        ++depth;
      } else if (t.is(")")) {
        if (depth == 0) {
          rparen = t;
          break;
        }
        --depth;
      } else if (t.is(",") && depth == 0 && !(m.variadic && args.size() == m.params.size())) {
        args.emplace_back();
        continue;
      }
      if (args.back().empty()) t.space = false;
      args.back().push_back(std::move(t));
    }
    size_t want = m.params.size();
    if (want == 0 && args.size() == 1 && args[0].empty()) args.clear();
    if (m.variadic && args.size() == want - 1) args.emplace_back();  // F(a) for F(x, ...)
    if (args.size() != want) {
      error(name, "macro '" + m.name + "' requires " + std::to_string(want) + " argument" +
                      (want == 1 ? "" : "s") + ", but " + std::to_string(args.size()) + " given");
      return false;
    }
    return true;
  }

  Token stringize(const std::vector<Token>& arg, const Token& at) {
    std::string s;
    for (size_t i = 0; i < arg.size(); ++i) {
      if (i > 0 && arg[i].space) s += ' ';
      if (arg[i].kind == TK::String || arg[i].kind == TK::Char) {
        for (char c : arg[i].text) {
          if (c == '"' || c == '\\') s += '\\';
          s += c;
        }
      } else {
        s += arg[i].text;
      }
    }
    Token t = at;
    t.kind = TK::String;
    t.text = "\"" + s + "\"";
    t.hs = nullptr;
    return t;
  }

  std::vector<Token> substitute(const Macro& m, const std::vector<std::vector<Token>>& args,
                                const HideSet& hs, const Token& at) {
    auto paramIndex = [&](const Token& t) -> int {
      if (!m.functionLike || t.kind != TK::Ident) return -1;
      for (size_t i = 0; i < m.params.size(); ++i)
        if (m.params[i] == t.text) return int(i);
      return -1;
    };
    std::map<int, std::vector<Token>> expandedArgs;
    std::vector<Token> r;
    const auto& body = m.body;
    for (size_t i = 0; i < body.size(); ++i) {
      const Token& b = body[i];
      if (m.functionLike && b.is("#") && i + 1 < body.size() && paramIndex(body[i + 1]) >= 0) {
        Token s = stringize(args[paramIndex(body[i + 1])], b);
        s.space = b.space;
        r.push_back(std::move(s));
        ++i;
        continue;
      }
      int pi = paramIndex(b);
      if (pi >= 0) {
        bool nextToPaste =
            (i > 0 && body[i - 1].pasteOp) || (i + 1 < body.size() && body[i + 1].pasteOp);
        const std::vector<Token>* src = &args[pi];
        if (!nextToPaste) {
          auto e = expandedArgs.find(pi);
          if (e == expandedArgs.end()) {
            std::deque<Token> q(args[pi].begin(), args[pi].end());
            std::vector<Token> out;
            expand(q, out, false);
            e = expandedArgs.emplace(pi, std::move(out)).first;
          }
          src = &e->second;
        }
        if (src->empty()) {
          Token pm = b;
          pm.kind = TK::Placemarker;
          pm.text.clear();
          r.push_back(pm);
        } else {
          for (size_t k = 0; k < src->size(); ++k) {
            Token t = (*src)[k];
            t.pasteOp = false;
            if (k == 0) t.space = b.space;
            r.push_back(std::move(t));
          }
        }
        continue;
      }
      r.push_back(b);
    }
    // ## operators, left to right.
    std::vector<Token> pasted;
    for (size_t i = 0; i < r.size(); ++i) {
      if (r[i].pasteOp && !pasted.empty() && i + 1 < r.size()) {
        Token& left = pasted.back();
        const Token& right = r[i + 1];
        ++i;
        if (right.kind == TK::Placemarker) continue;
        if (left.kind == TK::Placemarker) {
          bool sp = left.space;
          left = right;
          left.space = sp;
          continue;
        }
        Token glued;
        if (!Lexer::singleToken(left.text + right.text, &glued)) {
          error(at, "pasting \"" + left.text + "\" and \"" + right.text +
                        "\" does not give a valid preprocessing token");
          pasted.push_back(right);
          continue;
        }
        left.kind = glued.kind;
        left.text = glued.text;
        left.hs = hsUnion(left.hs, right.hs);
        continue;
      }
      pasted.push_back(r[i]);
    }
    std::vector<Token> result;
    for (auto& t : pasted) {
      if (t.kind == TK::Placemarker) continue;
      t.hs = hsUnion(t.hs, hs);
      t.file = at.file;
      t.line = at.line;
      t.col = at.col;
      t.phys = at.phys;
      t.source = at.source;
      t.fromMacro = true;
      t.pasteOp = false;
      t.bol = false;
      result.push_back(std::move(t));
    }
    if (!result.empty()) result[0].space = at.space;
    return result;
  }

  // ----- directives -----

  void directive(const Token& hash) {
    const Token& p = cur().lexer->peek();
    if (p.bol) return;  // null directive
    Token name = rawNext();
    std::string d = name.kind == TK::Ident ? name.text : "";
    if (d == "if" || d == "ifdef" || d == "ifndef") {
      Conditional c;
      c.parentActive = active();
      c.at = name;
      auto rest = restOfLine();
      if (c.parentActive) {
        bool v = false;
        if (d == "if") {
          v = evalCondition(rest, name);
        } else {
          if (rest.empty() || rest[0].kind != TK::Ident) {
            error(name, "#" + d + " needs a macro name");
          } else {
            if (rest.size() > 1) warning(rest[1], "extra tokens at end of #" + d + " directive");
            v = macros_.count(rest[0].text) || rest[0].text == "__FILE__" ||
                rest[0].text == "__LINE__";
            if (d == "ifndef") v = !v;
          }
        }
        c.active = v;
        c.taken = v;
      }
      conds_.push_back(c);
      return;
    }
    if (d == "elif" || d == "else" || d == "endif") {
      auto rest = restOfLine();
      if (conds_.size() <= cur().condBase) {
        error(name, "#" + d + " without #if");
        return;
      }
      Conditional& c = conds_.back();
      if (d == "endif") {
        if (!rest.empty() && c.parentActive) warning(rest[0], "extra tokens at end of #endif");
        conds_.pop_back();
        return;
      }
      if (c.seenElse) {
        error(name, "#" + d + " after #else");
        c.active = false;
        return;
      }
      if (d == "else") {
        if (!rest.empty() && c.parentActive) warning(rest[0], "extra tokens at end of #else");
        c.seenElse = true;
        c.active = c.parentActive && !c.taken;
        c.taken = true;
        return;
      }
      if (!c.parentActive || c.taken) {
        c.active = false;
        return;
      }
      c.active = evalCondition(rest, name);
      c.taken = c.active;
      return;
    }
    if (!active()) {
      restOfLine();
      return;
    }
    if (d == "define") {
      define(name);
    } else if (d == "undef") {
      auto rest = restOfLine();
      if (rest.empty() || rest[0].kind != TK::Ident) {
        error(name, "#undef needs a macro name");
        return;
      }
      if (rest.size() > 1) warning(rest[1], "extra tokens at end of #undef directive");
      macros_.erase(rest[0].text);
    } else if (d == "include") {
      include(name);
    } else if (d == "line") {
      lineDirective(name, nullptr);
    } else if (name.kind == TK::Number) {  // GNU line marker: # 12 "file"
      lineDirective(name, &name);
    } else if (d == "pragma") {
      auto rest = restOfLine();
      if (!rest.empty() && rest[0].text == "once") {
        if (!cur().canonical.empty()) once_.insert(cur().canonical);
      } else if (rest.empty() || rest[0].text == "nolint") {
        // PRMan's shader compiler knows #pragma nolint (no lint warnings for the next line);
        // Tessera has no lint, so it is accepted silently, like an empty #pragma.
      } else {
        std::string text;
        for (const auto& t : rest) text += (text.empty() ? "" : " ") + t.text;
        warning(name, "unknown pragma ignored: #pragma " + text);
      }
    } else if (d == "error" || d == "warning") {
      auto rest = restOfLine();
      std::string text;
      for (const auto& t : rest) text += (text.empty() || !t.space ? "" : " ") + t.text;
      diag(d == "error" ? Diagnostic::Severity::Error : Diagnostic::Severity::Warning, hash,
           "#" + d + (text.empty() ? "" : " " + text));
    } else {
      restOfLine();
      error(name, "invalid preprocessing directive #" + name.text);
    }
  }

  void define(const Token& directiveName) {
    auto rest = restOfLine();
    if (rest.empty() || rest[0].kind != TK::Ident) {
      error(rest.empty() ? directiveName : rest[0], "macro name must be an identifier");
      return;
    }
    Macro m;
    m.name = rest[0].text;
    m.where = fileNames_[rest[0].file] + ":" + std::to_string(rest[0].line);
    if (m.name == "defined") {
      error(rest[0], "\"defined\" cannot be used as a macro name");
      return;
    }
    size_t i = 1;
    if (i < rest.size() && rest[i].is("(") && !rest[i].space) {
      m.functionLike = true;
      ++i;
      bool closed = false;
      bool expectParam = true;
      while (i < rest.size()) {
        const Token& t = rest[i++];
        if (t.is(")") && (!expectParam || m.params.empty())) {
          closed = true;
          break;
        }
        if (expectParam && t.kind == TK::Ident) {
          if (std::find(m.params.begin(), m.params.end(), t.text) != m.params.end()) {
            error(t, "duplicate macro parameter '" + t.text + "'");
            return;
          }
          m.params.push_back(t.text);
          expectParam = false;
        } else if (expectParam && t.is("...")) {
          m.params.push_back("__VA_ARGS__");
          m.variadic = true;
          if (i < rest.size() && rest[i].is(")")) {
            ++i;
            closed = true;
          }
          break;
        } else if (!expectParam && t.is(",")) {
          expectParam = true;
        } else {
          error(t, "expected a parameter name, ',' or ')' in the parameter list of macro '" +
                       m.name + "', found '" + t.text + "'");
          return;
        }
      }
      if (!closed) {
        error(rest[0], "missing ')' in the parameter list of macro '" + m.name + "'");
        return;
      }
    } else if (i < rest.size() && !rest[i].space) {
      warning(rest[i], "missing whitespace after the macro name");
    }
    for (; i < rest.size(); ++i) {
      Token t = rest[i];
      if (t.bad) error(t, "missing terminating \" character");
      t.bol = false;
      t.hs = nullptr;
      if (t.is("##")) t.pasteOp = true;
      m.body.push_back(std::move(t));
    }
    if (!m.body.empty()) m.body[0].space = false;
    if (!m.body.empty() && (m.body.front().pasteOp || m.body.back().pasteOp)) {
      error(m.body.front().pasteOp ? m.body.front() : m.body.back(),
            "'##' cannot appear at either end of a macro expansion");
      return;
    }
    if (m.functionLike) {
      for (size_t k = 0; k < m.body.size(); ++k) {
        if (!m.body[k].is("#")) continue;
        bool ok = k + 1 < m.body.size() && m.body[k + 1].kind == TK::Ident &&
                  std::find(m.params.begin(), m.params.end(), m.body[k + 1].text) != m.params.end();
        if (!ok) {
          error(m.body[k], "'#' is not followed by a macro parameter");
          return;
        }
      }
    }
    auto old = macros_.find(m.name);
    if (old != macros_.end() && !sameDefinition(old->second, m))
      warning(rest[0],
              "'" + m.name + "' redefined (previous definition at " + old->second.where + ")");
    macros_[m.name] = std::move(m);
  }

  static bool sameDefinition(const Macro& a, const Macro& b) {
    if (a.functionLike != b.functionLike || a.variadic != b.variadic || a.params != b.params ||
        a.body.size() != b.body.size())
      return false;
    for (size_t i = 0; i < a.body.size(); ++i)
      if (a.body[i].text != b.body[i].text || (i > 0 && a.body[i].space != b.body[i].space))
        return false;
    return true;
  }

  void lineDirective(const Token& name, const Token* first) {
    auto rest = restOfLine();
    if (first) rest.insert(rest.begin(), *first);
    int endPhys = name.endPhys;
    for (const auto& t : rest) endPhys = std::max(endPhys, t.endPhys);
    std::deque<Token> q(rest.begin(), rest.end());
    std::vector<Token> v;
    expand(q, v, false);
    if (v.empty() || v[0].kind != TK::Number ||
        !std::all_of(v[0].text.begin(), v[0].text.end(), isDigit)) {
      error(name, "#line needs a positive line number");
      return;
    }
    long n = std::strtol(v[0].text.c_str(), nullptr, 10);
    if (n <= 0 || n > 2147483647L) {
      error(v[0], "#line number out of range");
      return;
    }
    if (v.size() > 1) {
      if (v[1].kind != TK::String) {
        error(v[1], "invalid file name in #line directive");
        return;
      }
      cur().fileId = fileId(unquote(v[1].text));
    }
    cur().lineDelta = int(n) - (endPhys + 1);
  }

  static std::string unquote(const std::string& lit) {
    std::string s;
    for (size_t i = 1; i + 1 < lit.size(); ++i) {
      if (lit[i] == '\\' && i + 2 < lit.size()) ++i;
      s += lit[i];
    }
    return s;
  }

  void include(const Token& name) {
    auto rest = restOfLine();
    if (!rest.empty() && rest[0].kind == TK::Ident) {  // #include MACRO
      std::deque<Token> q(rest.begin(), rest.end());
      std::vector<Token> v;
      expand(q, v, false);
      rest = v;
    }
    std::string file;
    bool angled = false;
    size_t used = 1;
    if (!rest.empty() && rest[0].kind == TK::String && !rest[0].bad) {
      file = unquote(rest[0].text);
    } else if (!rest.empty() && rest[0].is("<")) {
      angled = true;
      size_t k = 1;
      for (; k < rest.size() && !rest[k].is(">"); ++k)
        file += (rest[k].space && !file.empty() ? " " : "") + rest[k].text;
      if (k == rest.size()) {
        error(name, "missing '>' in #include");
        return;
      }
      used = k + 1;
    } else {
      error(name, "#include expects \"FILENAME\" or <FILENAME>");
      return;
    }
    if (used < rest.size()) warning(rest[used], "extra tokens at end of #include directive");
    if (file.empty()) {
      error(name, "empty file name in #include");
      return;
    }
    if (sources_.size() > 200) {
      error(name, "#include nested too deeply (200 levels): is there an include cycle?");
      return;
    }

    namespace fs = std::filesystem;
    // A built-in header's "directory" is the set of built-in headers: its "..." includes
    // find their siblings first, never a file of the current directory.
    const bool fromBuiltin = cur().canonical.rfind("<builtin>/", 0) == 0;
    if (fromBuiltin && !angled && tryBuiltin(name, file)) return;
    std::vector<std::string> searched;
    auto tryPath = [&](const fs::path& p) -> bool {
      std::error_code ec;
      searched.push_back(p.parent_path().empty() ? "." : p.parent_path().string());
      return fs::is_regular_file(p, ec);
    };
    std::string found;
    if (fs::path(file).is_absolute()) {
      if (tryPath(file)) found = file;
    } else {
      if (!angled && !fromBuiltin) {
        std::string dir = cur().dir;
        fs::path p = dir.empty() ? fs::path(file) : fs::path(dir) / file;
        if (tryPath(p)) found = p.string();
      }
      for (const auto* list : {&opt_.includeDirs, &opt_.shaderPath}) {
        for (const auto& d : *list) {
          if (!found.empty()) break;
          fs::path p = fs::path(d) / file;
          if (tryPath(p)) found = p.string();
        }
      }
    }
    if (!found.empty()) {
      std::error_code ec;
      std::string canonical = fs::weakly_canonical(found, ec).string();
      if (ec) canonical = found;
      if (once_.count(canonical)) return;
      for (const auto& s : sources_) {
        if (s->canonical != canonical) continue;
        std::string text;
        readFile(found, &text);
        if (guardedAndDefined(text)) return;  // an include-guarded file would produce nothing
        std::string chain;
        for (const auto& t : sources_)
          if (!t->canonical.empty()) chain += t->path + " -> ";
        error(name, "include cycle: " + chain + found);
        return;
      }
      std::string text;
      if (!readFile(found, &text)) {
        error(name, "cannot read include file \"" + found + "\"");
        return;
      }
      res_.dependencies.push_back(found);
      pushSource(text, found, fs::path(found).parent_path().string(), canonical);
      return;
    }
    if (tryBuiltin(name, file)) return;
    std::string list;
    for (const auto& s : searched) list += (list.empty() ? "" : ", ") + s;
    if (opt_.builtinResolver)
      list += (list.empty() ? "" : ", ") + std::string("<built-in headers>");
    error(name, "cannot find include file " + std::string(angled ? "<" : "\"") + file +
                    (angled ? ">" : "\"") + " (searched: " + (list.empty() ? "nothing" : list) +
                    ")");
  }

  // Includes the built-in header `file` when the resolver knows it.
  bool tryBuiltin(const Token& name, const std::string& file) {
    std::string text;
    if (!opt_.builtinResolver || !opt_.builtinResolver(file, &text)) return false;
    std::string key = "<builtin>/" + file;
    if (once_.count(key)) return true;
    for (const auto& s : sources_)
      if (s->canonical == key) {
        if (!guardedAndDefined(text)) error(name, "include cycle through built-in header " + file);
        return true;
      }
    res_.dependencies.push_back(key);
    pushSource(text, key, "", key);
    return true;
  }

  // True when `text` starts with an include guard (#ifndef G / #if !defined(G)) whose macro is
  // defined now.
  bool guardedAndDefined(const std::string& text) {
    Lexer lx(normalizeSource(text));
    Token t = lx.next();
    if (!t.is("#")) return false;
    Token d = lx.next();
    if (d.text == "ifndef") {
      Token g = lx.next();
      return g.kind == TK::Ident && macros_.count(g.text);
    }
    if (d.text == "if") {
      if (!lx.next().is("!")) return false;
      if (lx.next().text != "defined") return false;
      Token g = lx.next();
      if (g.is("(")) g = lx.next();
      return g.kind == TK::Ident && macros_.count(g.text);
    }
    return false;
  }

  static bool readFile(const std::string& path, std::string* text) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    std::ostringstream ss;
    ss << f.rdbuf();
    *text = ss.str();
    return true;
  }

  // ----- #if expressions -----

  bool evalCondition(const std::vector<Token>& tokens, const Token& at) {
    // defined X / defined(X) first, then macro expansion; remaining identifiers are 0.
    std::deque<Token> q;
    for (size_t i = 0; i < tokens.size(); ++i) {
      if (tokens[i].kind == TK::Ident && tokens[i].text == "defined") {
        size_t k = i + 1;
        bool paren = k < tokens.size() && tokens[k].is("(");
        if (paren) ++k;
        if (k >= tokens.size() || tokens[k].kind != TK::Ident) {
          error(tokens[i], "'defined' needs a macro name");
          return false;
        }
        bool v = macros_.count(tokens[k].text) || tokens[k].text == "__FILE__" ||
                 tokens[k].text == "__LINE__";
        if (paren) {
          if (k + 1 >= tokens.size() || !tokens[k + 1].is(")")) {
            error(tokens[k], "missing ')' after 'defined'");
            return false;
          }
          ++k;
        }
        Token n = tokens[i];
        n.kind = TK::Number;
        n.text = v ? "1" : "0";
        q.push_back(n);
        i = k;
        continue;
      }
      q.push_back(tokens[i]);
    }
    std::vector<Token> v;
    expand(q, v, false);
    if (v.empty()) {
      error(at, "#" + at.text + " with no expression");
      return false;
    }
    ExprParser p{*this, v, 0, false, at};
    long long r = p.conditional(true);
    if (!p.failed && p.pos < v.size())
      p.fail(v[p.pos], "unexpected '" + v[p.pos].text + "' in #" + at.text + " expression");
    return !p.failed && r != 0;
  }

  struct ExprParser {
    Preprocessor& pp;
    const std::vector<Token>& t;
    size_t pos;
    bool failed;
    const Token& at;

    void fail(const Token& where, const std::string& msg) {
      if (!failed) pp.error(where, msg);
      failed = true;
    }
    const Token* peek() const { return pos < t.size() ? &t[pos] : nullptr; }
    bool accept(const char* op) {
      if (pos < t.size() && t[pos].kind == TK::Punct && t[pos].text == op) {
        ++pos;
        return true;
      }
      return false;
    }
    const Token& lastOr() const { return pos < t.size() ? t[pos] : (t.empty() ? at : t.back()); }

    long long conditional(bool eval) {
      long long c = binary(0, eval);
      if (accept("?")) {
        long long a = conditional(eval && c != 0);
        if (!accept(":")) {
          fail(lastOr(), "expected ':' in #" + at.text + " expression");
          return 0;
        }
        long long b = conditional(eval && c == 0);
        return c ? a : b;
      }
      return c;
    }
    // Precedence climbing; levels from loosest to tightest.
    static int precedence(const std::string& op) {
      static const std::unordered_map<std::string, int> p = {
          {"||", 1}, {"&&", 2}, {"|", 3}, {"^", 4},  {"&", 5},  {"==", 6},
          {"!=", 6}, {"<", 7},  {">", 7}, {"<=", 7}, {">=", 7}, {"<<", 8},
          {">>", 8}, {"+", 9},  {"-", 9}, {"*", 10}, {"/", 10}, {"%", 10}};
      auto it = p.find(op);
      return it == p.end() ? -1 : it->second;
    }
    long long binary(int minPrec, bool eval) {
      long long lhs = unary(eval);
      for (;;) {
        const Token* o = peek();
        if (!o || o->kind != TK::Punct) return lhs;
        int prec = precedence(o->text);
        if (prec < 0 || prec < minPrec) return lhs;
        std::string op = o->text;
        const Token& opTok = *o;
        ++pos;
        bool evalRhs = eval && !(op == "&&" && lhs == 0) && !(op == "||" && lhs != 0);
        long long rhs = binary(prec + 1, evalRhs);
        if (failed) return 0;
        lhs = apply(op, lhs, rhs, eval, evalRhs, opTok);
      }
    }
    long long apply(const std::string& op, long long a, long long b, bool eval, bool evalRhs,
                    const Token& where) {
      if (op == "||") return (a != 0 || b != 0) ? 1 : 0;
      if (op == "&&") return (a != 0 && b != 0) ? 1 : 0;
      if (op == "|") return a | b;
      if (op == "^") return a ^ b;
      if (op == "&") return a & b;
      if (op == "==") return a == b;
      if (op == "!=") return a != b;
      if (op == "<") return a < b;
      if (op == ">") return a > b;
      if (op == "<=") return a <= b;
      if (op == ">=") return a >= b;
      if (op == "<<") return (b < 0 || b > 63) ? 0 : (long long)((unsigned long long)a << b);
      if (op == ">>") return (b < 0 || b > 63) ? (a < 0 ? -1 : 0) : a >> b;
      if (op == "+") return (long long)((unsigned long long)a + (unsigned long long)b);
      if (op == "-") return (long long)((unsigned long long)a - (unsigned long long)b);
      if (op == "*") return (long long)((unsigned long long)a * (unsigned long long)b);
      if (b == 0) {
        if (eval && evalRhs) fail(where, "division by zero in #" + at.text + " expression");
        return 0;
      }
      if (a == LLONG_MIN && b == -1) return op == "/" ? a : 0;
      return op == "/" ? a / b : a % b;
    }
    long long unary(bool eval) {
      const Token* p = peek();
      if (!p) {
        fail(lastOr(), "missing operand in #" + at.text + " expression");
        return 0;
      }
      if (p->kind == TK::Punct) {
        if (accept("(")) {
          long long v = conditional(eval);
          if (!accept(")")) fail(lastOr(), "missing ')' in #" + at.text + " expression");
          return v;
        }
        if (accept("!")) return unary(eval) == 0;
        if (accept("~")) return ~unary(eval);
        if (accept("-")) return (long long)(0ull - (unsigned long long)unary(eval));
        if (accept("+")) return unary(eval);
      }
      const Token& tok = t[pos++];
      if (tok.kind == TK::Ident) return 0;  // an undefined macro name (true/false are too)
      if (tok.kind == TK::Number) return number(tok);
      if (tok.kind == TK::Char) return charValue(tok);
      fail(tok, "unexpected '" + tok.text + "' in #" + at.text + " expression");
      return 0;
    }
    long long number(const Token& tok) {
      std::string s = tok.text;
      while (!s.empty() &&
             (s.back() == 'u' || s.back() == 'U' || s.back() == 'l' || s.back() == 'L'))
        s.pop_back();
      int base = 10;
      size_t i = 0;
      if (s.size() > 1 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        base = 16;
        i = 2;
      } else if (s.size() > 1 && s[0] == '0') {
        base = 8;
        i = 1;
      }
      unsigned long long v = 0;
      if (i == s.size() && base == 16) {
        fail(tok, "invalid integer '" + tok.text + "' in #" + at.text + " expression");
        return 0;
      }
      for (; i < s.size(); ++i) {
        char c = s[i];
        int d = isDigit(c)               ? c - '0'
                : (c >= 'a' && c <= 'f') ? c - 'a' + 10
                : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                                         : 99;
        if (d >= base) {
          bool floating = base != 16 && (c == '.' || c == 'e' || c == 'E' || c == 'f' || c == 'F');
          fail(tok, floating ? "floating-point number '" + tok.text + "' in #" + at.text +
                                   " expression (integers only)"
                             : "invalid integer '" + tok.text + "' in #" + at.text + " expression");
          return 0;
        }
        v = v * base + d;
      }
      return (long long)v;
    }
    static long long charValue(const Token& tok) {
      const std::string& s = tok.text;
      if (s.size() >= 4 && s[1] == '\\') {
        switch (s[2]) {
          case 'n':
            return '\n';
          case 't':
            return '\t';
          case '0':
            return 0;
          case 'r':
            return '\r';
          default:
            return s[2];
        }
      }
      return s.size() >= 3 ? (unsigned char)s[1] : 0;
    }
  };

  // ----- state -----

  const PreprocessOptions& opt_;
  PreprocessResult& res_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::vector<std::shared_ptr<std::vector<std::string>>> allSources_;
  std::vector<std::string> fileNames_;
  std::unordered_map<std::string, int> fileIds_;
  std::unordered_map<std::string, Macro> macros_;
  std::vector<Conditional> conds_;
  std::set<std::string> once_;
  std::deque<Token> pending_;
  // output
  std::string out_;
  bool started_ = false;
  int curFile_ = -1, curLine_ = 0, curCol_ = 1;
  Token last_;
};

}  // namespace

PreprocessResult preprocessSource(const std::string& text, const std::string& name,
                                  const PreprocessOptions& options) {
  PreprocessResult res;
  res.dependencies.push_back(name);
  std::string dir = std::filesystem::path(name).parent_path().string();
  Preprocessor pp(options, res);
  pp.run(text, name, dir);
  return res;
}

PreprocessResult preprocess(const std::string& path, const PreprocessOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    PreprocessResult res;
    Diagnostic d;
    d.file = path;
    d.message = "cannot open shader source: " + std::string(std::strerror(errno));
    res.diagnostics.push_back(d);
    return res;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return preprocessSource(ss.str(), path, options);
}

}  // namespace tessera::slpp
