#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "compiler/preprocess/Preprocessor.h"

namespace fs = std::filesystem;
using tessera::slpp::Diagnostic;
using tessera::slpp::preprocess;
using tessera::slpp::PreprocessOptions;
using tessera::slpp::PreprocessResult;
using tessera::slpp::preprocessSource;

namespace {

// A token of the output with the origin the #line markers give it.
struct Located {
  std::string text;
  std::string file;
  int line;
  int col;
};

// Reads the preprocessor's output the way the SL lexer does: `#line N "file"` sets the origin
// of the next line; every other line is tokens separated by blanks (enough for the tests).
std::vector<Located> locate(const std::string& out) {
  std::vector<Located> v;
  std::istringstream in(out);
  std::string line, file = "?";
  int ln = 0;
  std::regex marker(R"re(^#line (\d+) "((?:[^"\\]|\\.)*)"$)re");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, marker)) {
      ln = std::stoi(m[1]);
      file = m[2];
      continue;
    }
    EXPECT_TRUE(line.empty() || line[0] != '#') << "directive left in output: " << line;
    size_t i = 0;
    while (i < line.size()) {
      if (line[i] == ' ') {
        ++i;
        continue;
      }
      size_t j = i;
      if (line[i] == '"') {
        ++j;
        while (j < line.size() && line[j] != '"') j += line[j] == '\\' ? 2 : 1;
        ++j;
      } else if (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_' ||
                 line[i] == '.') {
        while (j < line.size() && (std::isalnum(static_cast<unsigned char>(line[j])) ||
                                   line[j] == '_' || line[j] == '.'))
          ++j;
      } else {
        ++j;
      }
      v.push_back({line.substr(i, j - i), file, ln, int(i) + 1});
      i = j;
    }
    ++ln;
  }
  return v;
}

// The output text without markers, blanks collapsed to one space.
std::string tokens(const PreprocessResult& r) {
  std::string s;
  std::istringstream in(r.text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("#line ", 0) == 0) continue;
    for (char c : line) {
      if (c == ' ') {
        if (!s.empty() && s.back() != ' ') s += ' ';
      } else {
        s += c;
      }
    }
    if (!s.empty() && s.back() != ' ') s += ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

PreprocessResult pp(const std::string& src, PreprocessOptions opt = {}) {
  return preprocessSource(src, "test.sl", opt);
}

std::string run(const std::string& src, PreprocessOptions opt = {}) {
  auto r = pp(src, opt);
  EXPECT_TRUE(r.ok) << r.messages();
  return tokens(r);
}

bool hasMessage(const PreprocessResult& r, const std::string& part, int line = -1,
                Diagnostic::Severity sev = Diagnostic::Severity::Error) {
  for (const auto& d : r.diagnostics)
    if (d.severity == sev && d.message.find(part) != std::string::npos &&
        (line < 0 || d.line == line))
      return true;
  return false;
}

// A temporary directory with files, removed at the end of the test.
class TempTree {
 public:
  TempTree() {
    dir_ = fs::temp_directory_path() /
           ("slpp_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempTree() { fs::remove_all(dir_); }
  std::string write(const std::string& rel, const std::string& text) {
    fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path(const std::string& rel) const { return (dir_ / rel).string(); }

 private:
  fs::path dir_;
};

}  // namespace

TEST(Preprocessor, PlainTextKeepsLinesAndColumns) {
  auto r = pp("surface foo()\n{\n    Ci = Cs;\n}\n");
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(r.text.rfind("#line 1 \"test.sl\"\n", 0), 0u) << r.text;
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 10u);
  EXPECT_EQ(t[0].text, "surface");
  EXPECT_EQ(t[0].line, 1);
  EXPECT_EQ(t[4].text, "{");
  EXPECT_EQ(t[4].line, 2);
  EXPECT_EQ(t[5].text, "Ci");
  EXPECT_EQ(t[5].line, 3);
  EXPECT_EQ(t[5].col, 5);
  EXPECT_EQ(t[9].text, "}");
  EXPECT_EQ(t[9].line, 4);
}

TEST(Preprocessor, CommentsBecomeWhitespace) {
  auto r = pp("a /* one\n two */ b // tail\nc/**/d\n");
  ASSERT_TRUE(r.ok) << r.messages();
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 4u) << r.text;
  EXPECT_EQ(t[0].text, "a");
  EXPECT_EQ(t[1].text, "b");
  EXPECT_EQ(t[1].line, 2);
  EXPECT_EQ(t[1].col, 9);
  EXPECT_EQ(t[2].text, "c");
  EXPECT_EQ(t[3].text, "d");
  EXPECT_EQ(t[3].line, 3);
  // "c/**/d" must not paste into one identifier
  EXPECT_EQ(tokens(r), "a b c d");
}

TEST(Preprocessor, UnterminatedCommentIsAnError) {
  auto r = pp("a\n /* never closed\n");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "unterminated comment", 2));
  EXPECT_EQ(r.diagnostics[0].column, 2);
}

TEST(Preprocessor, ObjectLikeMacros) {
  EXPECT_EQ(run("#define N 4\n#define TWON (2*N)\nfloat a[N]; x = TWON;\n"),
            "float a[4]; x = (2*4);");
  EXPECT_EQ(run("#define E\na E b\n"), "a b");
  // the replacement's own tokens are kept apart when they would paste
  EXPECT_EQ(run("#define M -\nx = -M 1;\n"), "x = - - 1;");
}

TEST(Preprocessor, FunctionLikeMacros) {
  EXPECT_EQ(run("#define SQR(x) ((x)*(x))\ny = SQR(a+1);\n"), "y = ((a+1)*(a+1));");
  EXPECT_EQ(run("#define MAX(a,b) ((a)>(b)?(a):(b))\nMAX( f(1,2) , (3,4) )\n"),
            "((f(1,2))>((3,4))?(f(1,2)):((3,4)))");
  // a function-like macro name without '(' is not expanded
  EXPECT_EQ(run("#define F(x) x\nF + F\n"), "F + F");
  EXPECT_EQ(run("#define F() 7\nF()\n"), "7");
  EXPECT_EQ(run("#define F(x) [x]\nF()\n"), "[]");
  // arguments on following lines
  EXPECT_EQ(run("#define ADD(a,b) (a+b)\nADD(1,\n   2) z\n"), "(1+2) z");
  EXPECT_EQ(run("#define ADD(a,b) (a+b)\nADD\n(1,2)\n"), "(1+2)");
}

TEST(Preprocessor, MultiLineDefinition) {
  EXPECT_EQ(run("#define snoise(p) \\\n   (2 * (float noise(p)) \\\n   - 1)\nsnoise(P)\n"),
            "(2 * (float noise(P)) - 1)");
}

TEST(Preprocessor, StringizeAndPaste) {
  EXPECT_EQ(run("#define STR(x) #x\nSTR(a + \"b\\n\")\n"), "\"a + \\\"b\\\\n\\\"\"");
  EXPECT_EQ(run("#define CAT(a,b) a##b\nCAT(foo,bar) CAT(x, 1) CAT(,y) CAT(z,)\n"),
            "foobar x1 y z");
  EXPECT_TRUE(hasMessage(pp("#define OP(a,b) a ## = ## b\nOP(x,y)\n"),
                         "pasting \"x\" and \"=\" does not give a valid", 2));
  EXPECT_EQ(run("#define GLUE(a,b) a##b\nGLUE(+,=) GLUE(<,<)\n"), "+= <<");
  // arguments of # and ## are not macro-expanded; other uses are
  EXPECT_EQ(run("#define N 3\n#define S(x) #x x\nS(N)\n"), "\"N\" 3");
  EXPECT_EQ(run("#define N 3\n#define P(x) x##1 x\nP(N)\n"), "N1 3");
  auto r = pp("#define BAD(a) a ## (\nBAD(x)\n");
  EXPECT_TRUE(hasMessage(r, "does not give a valid preprocessing token", 2));
  EXPECT_TRUE(hasMessage(pp("#define S(x) #y\n"), "not followed by a macro parameter", 1));
  EXPECT_TRUE(hasMessage(pp("#define S(x) ## x\n"), "either end", 1));
}

TEST(Preprocessor, RecursionGuardAndNestedExpansion) {
  // C standard 6.10.3.5 examples
  EXPECT_EQ(run("#define foo foo\nfoo\n"), "foo");
  EXPECT_EQ(run("#define a b\n#define b a\na b\n"), "a b");
  EXPECT_EQ(run("#define f(a) a*g\n#define g(a) f(a)\nf(2)(9)\n"), "2*9*g");
  EXPECT_EQ(run("#define x 3\n#define f(a) f(x * (a))\n#undef x\n#define x 2\n"
                "#define g f\n#define z z[0]\n#define h g(~\n#define m(a) a(w)\n#define w 0,1\n"
                "#define t(a) a\n"
                "f(y+1) + f(f(z)) % t(t(g)(0) + t)(1);\n"),
            "f(2 * (y+1)) + f(2 * (f(2 * (z[0])))) % f(2 * (0)) + t(1);");
  EXPECT_EQ(run("#define hash_hash # ## #\n#define mkstr(a) # a\n#define in_between(a) mkstr(a)\n"
                "#define join(c, d) in_between(c hash_hash d)\nchar p[] = join(x, y);\n"),
            "char p[] = \"x ## y\" ;");  // ';' keeps its column
}

TEST(Preprocessor, VariadicMacros) {
  EXPECT_EQ(run("#define P(fmt, ...) printf(fmt, __VA_ARGS__)\nP(\"%f %f\", a, b)\n"),
            "printf(\"%f %f\", a, b)");
  EXPECT_EQ(run("#define Q(...) [__VA_ARGS__]\nQ() Q(1,2)\n"), "[] [1,2]");
}

TEST(Preprocessor, MacroTokensCarryTheInvocationLine) {
  auto r = pp("#define TWO \\\n  a \\\n  b\n\n\nx TWO y\n");
  ASSERT_TRUE(r.ok) << r.messages();
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 4u);
  for (const auto& k : t) EXPECT_EQ(k.line, 6) << k.text;
  EXPECT_EQ(t[1].col, 3);  // where TWO was written
  // a multi-line invocation: the tokens after it are on their own line again
  r = pp("#define F(a,b) a+b\nF(1,\n2) tail\nnext\n");
  ASSERT_TRUE(r.ok) << r.messages();
  t = locate(r.text);
  ASSERT_EQ(t.size(), 5u) << r.text;
  EXPECT_EQ(t[0].line, 2);
  EXPECT_EQ(t[3].text, "tail");
  EXPECT_EQ(t[3].line, 3);
  EXPECT_EQ(t[3].col, 4);
  EXPECT_EQ(t[4].line, 4);
}

TEST(Preprocessor, PredefinedMacros) {
  EXPECT_EQ(run("a\n__LINE__ __FILE__\n"), "a 2 \"test.sl\"");
  EXPECT_EQ(run("#define L __LINE__\n\nL\n"), "3");
  EXPECT_EQ(run("#if __TESSERA__ && defined(__SL__)\nyes\n#endif\n"), "yes");
}

TEST(Preprocessor, CommandLineDefines) {
  PreprocessOptions o;
  o.defines = {{"BMRT", "1"}, {"SCALE", "2.5"}, {"F(x)", "(x+1)"}, {"GONE", "1"}};
  o.undefines = {"GONE"};
  EXPECT_EQ(run("#ifdef BMRT\nbmrt\n#endif\nSCALE F(3)\n#ifdef GONE\ngone\n#endif\n", o),
            "bmrt 2.5 (3+1)");
  EXPECT_EQ(tessera::slpp::parseDefine("A=B=C"),
            std::make_pair(std::string("A"), std::string("B=C")));
  EXPECT_EQ(tessera::slpp::parseDefine("A"), std::make_pair(std::string("A"), std::string("1")));
}

TEST(Preprocessor, Conditionals) {
  EXPECT_EQ(run("#define A\n#ifdef A\na\n#else\nnot\n#endif\n#ifndef A\nno\n#endif\n"), "a");
  EXPECT_EQ(run("#if 0\nx\n#elif 1\ny\n#elif 1\nz\n#else\nw\n#endif\n"), "y");
  EXPECT_EQ(run("#if 0\n#if 1\nx\n#else\nx2\n#endif\n#else\ny\n#endif\n"), "y");
  EXPECT_EQ(run("#if 1\n#if 0\nx\n#endif\nk\n#endif\n"), "k");
  // directives and odd text inside skipped groups are ignored
  EXPECT_EQ(run("#if 0\n#bogus\n#error no\ndon't \"open\n#endif\nok\n"), "ok");
}

TEST(Preprocessor, IfExpressions) {
  auto truth = [](const std::string& e, const std::string& defs = "") {
    return run(defs + "#if " + e + "\n1\n#else\n0\n#endif\n");
  };
  EXPECT_EQ(truth("1 + 2 * 3 == 7"), "1");
  EXPECT_EQ(truth("(1 + 2) * 3 == 9"), "1");
  EXPECT_EQ(truth("10 / 3 == 3 && 10 % 3 == 1"), "1");
  EXPECT_EQ(truth("-1 < 0 && ~0 == -1 && !0"), "1");
  EXPECT_EQ(truth("(1 << 4) == 16 && (256 >> 4) == 16"), "1");
  EXPECT_EQ(truth("0x10 == 16 && 010 == 8 && 16u == 16L"), "1");
  EXPECT_EQ(truth("(5 & 3) == 1 && (5 | 3) == 7 && (5 ^ 3) == 6"), "1");
  EXPECT_EQ(truth("1 ? 2 : 0"), "1");
  EXPECT_EQ(truth("0 ? 1 : 0"), "0");
  EXPECT_EQ(truth("UNDEFINED_NAME"), "0");
  EXPECT_EQ(truth("defined X && !defined(Y)", "#define X\n"), "1");
  EXPECT_EQ(truth("V >= 3", "#define V 3\n"), "1");
  EXPECT_EQ(truth("F(2) == 4", "#define F(x) (x*2)\n"), "1");
  EXPECT_EQ(truth("3 > 2 > 1"), "0");     // (3>2)>1 = 1>1
  EXPECT_EQ(truth("0 && (1 / 0)"), "0");  // not evaluated: no error
  EXPECT_EQ(truth("1 || (1 / 0)"), "1");
  EXPECT_EQ(truth("'a' == 97"), "1");
}

TEST(Preprocessor, IfExpressionErrors) {
  EXPECT_TRUE(hasMessage(pp("\n#if 1 / 0\n#endif\n"), "division by zero", 2));
  EXPECT_TRUE(hasMessage(pp("#if (1 + 2\n#endif\n"), "missing ')'", 1));
  EXPECT_TRUE(hasMessage(pp("#if\n#endif\n"), "no expression", 1));
  EXPECT_TRUE(hasMessage(pp("#if 1.5\n#endif\n"), "floating-point", 1));
  EXPECT_TRUE(hasMessage(pp("#if 1 +\n#endif\n"), "missing operand", 1));
  EXPECT_TRUE(hasMessage(pp("#if 1 2\n#endif\n"), "unexpected '2'", 1));
  EXPECT_TRUE(hasMessage(pp("#if defined\n#endif\n"), "needs a macro name", 1));
}

TEST(Preprocessor, ConditionalStructureErrors) {
  auto r = pp("a\n#if 1\nb\n");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "unterminated #if", 2));
  EXPECT_TRUE(hasMessage(pp("#endif\n"), "#endif without #if", 1));
  EXPECT_TRUE(hasMessage(pp("#else\n"), "#else without #if", 1));
  EXPECT_TRUE(hasMessage(pp("#if 1\n#else\n#else\n#endif\n"), "#else after #else", 3));
  EXPECT_TRUE(hasMessage(pp("#if 1\n#else\n#elif 1\n#endif\n"), "#elif after #else", 3));
  EXPECT_TRUE(hasMessage(pp("#ifdef\n#endif\n"), "needs a macro name", 1));
  EXPECT_TRUE(hasMessage(pp("#ifndef A\n"), "unterminated #ifndef", 1));
}

TEST(Preprocessor, BadDirectives) {
  auto r = pp("x\n  #frobnicate 1\n");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "invalid preprocessing directive #frobnicate", 2));
  EXPECT_EQ(r.diagnostics[0].column, 4);
  EXPECT_NE(r.diagnostics[0].str().find("test.sl:2:4: error: invalid"), std::string::npos);
  EXPECT_NE(r.diagnostics[0].formatted().find("  #frobnicate 1\n     ^"), std::string::npos)
      << r.diagnostics[0].formatted();
  EXPECT_TRUE(hasMessage(pp("#define\n"), "macro name must be an identifier", 1));
  EXPECT_TRUE(hasMessage(pp("#define 3 x\n"), "macro name must be an identifier", 1));
  EXPECT_TRUE(hasMessage(pp("#define defined 1\n"), "cannot be used as a macro name", 1));
  EXPECT_TRUE(hasMessage(pp("#define F(a,a) a\n"), "duplicate macro parameter", 1));
  EXPECT_TRUE(hasMessage(pp("#define F(a b\n"), "parameter list", 1));
  EXPECT_TRUE(hasMessage(pp("#undef\n"), "#undef needs a macro name", 1));
  EXPECT_TRUE(hasMessage(pp("#define F(a,b) a\nF(1)\n"), "requires 2 arguments, but 1 given", 2));
  EXPECT_TRUE(hasMessage(pp("#define F(a) a\nF(1,\n"), "unterminated argument list", 2));
  EXPECT_TRUE(hasMessage(pp("x = \"abc\n"), "missing terminating", 1));
  // the null directive is fine
  EXPECT_EQ(run("#\nx\n"), "x");
}

TEST(Preprocessor, AllErrorsAreReported) {
  auto r = pp("#bad1\n#bad2\n#if\n#endif\n#error stop here\n");
  EXPECT_TRUE(hasMessage(r, "#bad1", 1));
  EXPECT_TRUE(hasMessage(r, "#bad2", 2));
  EXPECT_TRUE(hasMessage(r, "no expression", 3));
  EXPECT_TRUE(hasMessage(r, "#error stop here", 5));
}

TEST(Preprocessor, RedefinitionWarns) {
  auto r = pp("#define A 1\n#define A 1\n#define A 2\nA\n");
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(hasMessage(r, "'A' redefined", 3, Diagnostic::Severity::Warning));
  EXPECT_FALSE(hasMessage(r, "'A' redefined", 2, Diagnostic::Severity::Warning));
  EXPECT_EQ(tokens(r), "2");
}

TEST(Preprocessor, PragmaErrorWarning) {
  auto r = pp("#pragma nolint\n#warning careful\nx\n#pragma\n#pragma frobnicate 3\n");
  EXPECT_TRUE(r.ok);
  // PRMan's #pragma nolint (and an empty #pragma) are silent; unknown pragmas still warn.
  EXPECT_FALSE(hasMessage(r, "pragma", 1, Diagnostic::Severity::Warning));
  EXPECT_FALSE(hasMessage(r, "pragma", 4, Diagnostic::Severity::Warning));
  EXPECT_TRUE(hasMessage(r, "unknown pragma ignored: #pragma frobnicate 3", 5,
                         Diagnostic::Severity::Warning));
  EXPECT_TRUE(hasMessage(r, "#warning careful", 2, Diagnostic::Severity::Warning));
  EXPECT_EQ(tokens(r), "x");
  r = pp("\n#error \"need\" BMRT\n");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "#error \"need\" BMRT", 2));
}

TEST(Preprocessor, LineDirective) {
  auto r = pp("a\n#line 100 \"other.sl\"\nb\nc\n#line 7\nd\n# 20 \"gnu.sl\"\ne\n");
  ASSERT_TRUE(r.ok) << r.messages();
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].file, "test.sl");
  EXPECT_EQ(t[1].file, "other.sl");
  EXPECT_EQ(t[1].line, 100);
  EXPECT_EQ(t[2].line, 101);
  EXPECT_EQ(t[3].file, "other.sl");
  EXPECT_EQ(t[3].line, 7);
  EXPECT_EQ(t[4].file, "gnu.sl");
  EXPECT_EQ(t[4].line, 20);
  // messages follow #line too
  auto e = pp("#line 50 \"x.sl\"\n#bogus\n");
  ASSERT_FALSE(e.diagnostics.empty());
  EXPECT_EQ(e.diagnostics[0].file, "x.sl");
  EXPECT_EQ(e.diagnostics[0].line, 50);
  EXPECT_TRUE(hasMessage(pp("#line x\n"), "positive line number", 1));
}

TEST(Preprocessor, CrlfAndLatin1) {
  auto r = pp("#define A \\\r\n  1\r\n/* caf\xe9 */ x = A;\r\n\"\xe9t\xe9\"\r\n");
  ASSERT_TRUE(r.ok) << r.messages();
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 5u) << r.text;
  EXPECT_EQ(t[0].text, "x");
  EXPECT_EQ(t[0].line, 3);
  EXPECT_EQ(t[2].text, "1");
  EXPECT_EQ(t[4].text, "\"\xc3\xa9t\xc3\xa9\"");  // Latin-1 became UTF-8
  EXPECT_EQ(t[4].line, 4);
  EXPECT_EQ(r.text.find('\r'), std::string::npos);
  // old Mac line ends, and UTF-8 passes through unchanged
  EXPECT_EQ(run("a\rb\r"), "a b");
  EXPECT_EQ(run("\xEF\xBB\xBFs = \"\xc3\xa9\";\n"), "s = \"\xc3\xa9\";");
}

TEST(Preprocessor, IncludesRelativeAndSearchPath) {
  TempTree tree;
  std::string main = tree.write("src/main.sl", "#include \"local.h\"\n#include <lib.h>\nend\n");
  tree.write("src/local.h", "local\n#include \"sub/deep.h\"\n");
  tree.write("src/sub/deep.h", "deep\n#include \"sibling.h\"\n");
  tree.write("src/sub/sibling.h", "sibling\n");
  tree.write("inc/lib.h", "\n\nlib __FILE__\n");
  PreprocessOptions o;
  o.includeDirs = {tree.path("inc")};
  auto r = preprocess(main, o);
  ASSERT_TRUE(r.ok) << r.messages();
  auto t = locate(r.text);
  ASSERT_EQ(t.size(), 6u) << r.text;
  EXPECT_EQ(t[0].text, "local");
  EXPECT_EQ(fs::path(t[0].file).filename(), "local.h");
  EXPECT_EQ(t[1].text, "deep");
  EXPECT_EQ(t[2].text, "sibling");  // relative to deep.h, not to main.sl
  EXPECT_EQ(t[3].text, "lib");
  EXPECT_EQ(t[3].line, 3);
  EXPECT_EQ(fs::path(t[3].file).filename(), "lib.h");
  EXPECT_EQ(t[5].text, "end");
  EXPECT_EQ(t[5].line, 3);
  EXPECT_EQ(fs::path(t[5].file).filename(), "main.sl");
  EXPECT_EQ(r.dependencies.size(), 5u);

  // the shader search path comes after -I
  tree.write("shaders/lib2.h", "from_shaderpath\n");
  tree.write("inc2/lib2.h", "from_include\n");
  PreprocessOptions o2;
  o2.shaderPath = {tree.path("shaders")};
  EXPECT_EQ(tokens(preprocessSource("#include <lib2.h>\n", tree.path("x.sl"), o2)),
            "from_shaderpath");
  o2.includeDirs = {tree.path("inc2")};
  EXPECT_EQ(tokens(preprocessSource("#include <lib2.h>\n", tree.path("x.sl"), o2)), "from_include");
  // <...> does not look beside the including file
  tree.write("only_here.h", "x\n");
  auto r2 = preprocessSource("#include <only_here.h>\n", tree.path("y.sl"), {});
  EXPECT_FALSE(r2.ok);
  EXPECT_EQ(tokens(preprocessSource("#include \"only_here.h\"\n", tree.path("y.sl"), {})), "x");
  // #include MACRO
  EXPECT_EQ(
      tokens(preprocessSource("#define H \"only_here.h\"\n#include H\n", tree.path("y.sl"), {})),
      "x");
}

TEST(Preprocessor, MissingIncludeListsTheSearch) {
  TempTree tree;
  PreprocessOptions o;
  o.includeDirs = {tree.path("incdir")};
  o.shaderPath = {tree.path("shaderdir")};
  auto r = preprocessSource("\n#include \"nothere.h\"\n", tree.path("m.sl"), o);
  ASSERT_FALSE(r.ok);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  const auto& d = r.diagnostics[0];
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("cannot find include file \"nothere.h\""), std::string::npos);
  EXPECT_NE(d.message.find("incdir"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("shaderdir"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("<built-in headers>"), std::string::npos) << d.message;
}

TEST(Preprocessor, MainFileIncludedAgainIsACycle) {
  TempTree tree;
  tree.write("h.h", "#include \"m.sl\"\n");
  auto r = preprocess(tree.write("m.sl", "x\n#include \"h.h\"\n"), {});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "include cycle", 1)) << r.messages();
}

TEST(Preprocessor, IncludeCycleAndGuards) {
  TempTree tree;
  tree.write("a.h", "a\n#include \"b.h\"\n");
  tree.write("b.h", "b\n#include \"a.h\"\n");
  auto r = preprocess(tree.write("m.sl", "#include \"a.h\"\n"), {});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(hasMessage(r, "include cycle", 2)) << r.messages();
  // guarded mutual includes are fine, and a guarded file included twice appears once
  tree.write("ga.h", "#ifndef GA\n#define GA\nga\n#include \"gb.h\"\n#endif\n");
  tree.write("gb.h", "#if !defined(GB)\n#define GB\ngb\n#include \"ga.h\"\n#endif\n");
  r = preprocess(tree.write("g.sl", "#include \"ga.h\"\n#include \"ga.h\"\n#include \"gb.h\"\n"),
                 {});
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(tokens(r), "ga gb");
  tree.write("once.h", "#pragma once\nonce\n");
  r = preprocess(tree.write("o.sl", "#include \"once.h\"\n#include \"once.h\"\n"), {});
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(tokens(r), "once");
}

TEST(Preprocessor, UnterminatedIfInIncludedFile) {
  TempTree tree;
  tree.write("open.h", "#ifdef X\n");
  auto r = preprocess(tree.write("m.sl", "#include \"open.h\"\n#endif\n"), {});
  EXPECT_FALSE(r.ok);
  ASSERT_GE(r.diagnostics.size(), 2u);
  EXPECT_TRUE(hasMessage(r, "unterminated #ifdef", 1));
  EXPECT_EQ(fs::path(r.diagnostics[0].file).filename(), "open.h");
  EXPECT_TRUE(hasMessage(r, "#endif without #if", 2));
}

TEST(Preprocessor, BuiltinResolver) {
  PreprocessOptions o;
  o.builtinResolver = [](const std::string& name, std::string* text) {
    if (name != "virtual.h") return false;
    *text = "#define V 42\nvirt\n";
    return true;
  };
  auto r = preprocessSource("#include <virtual.h>\nV\n", "t.sl", o);
  ASSERT_TRUE(r.ok) << r.messages();
  EXPECT_EQ(tokens(r), "virt 42");
  auto t = locate(r.text);
  EXPECT_EQ(t[0].file, "<builtin>/virtual.h");
  EXPECT_EQ(t[1].file, "t.sl");
  EXPECT_EQ(t[1].line, 2);
  o.builtinResolver = nullptr;
  EXPECT_FALSE(preprocessSource("#include <virtual.h>\n", "t.sl", o).ok);
}

TEST(Preprocessor, MissingFile) {
  auto r = preprocess("/nonexistent/dir/shader.sl", {});
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_NE(r.diagnostics[0].str().find("/nonexistent/dir/shader.sl: error: cannot open"),
            std::string::npos)
      << r.diagnostics[0].str();
}

TEST(Preprocessor, FileNamesAreQuotedInMarkers) {
  auto r = preprocessSource("x\n", "dir with \"quote\"\\x.sl", {});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.text.rfind("#line 1 \"dir with \\\"quote\\\"\\\\x.sl\"\n", 0), 0u) << r.text;
}

TEST(Preprocessor, SplitSearchPath) {
  auto v = tessera::slpp::splitSearchPath("a:b;;c:");
  EXPECT_EQ(v, (std::vector<std::string>{"a", "b", "c"}));
}

TEST(StandardHeaders, AreEmbeddedAndResolvable) {
  auto names = tessera::slpp::standardHeaderNames();
  for (const char* h : {"noises.h", "filterwidth.h", "patterns.h"})
    EXPECT_NE(std::find(names.begin(), names.end(), h), names.end()) << h;
  for (const char* form : {"#include \"noises.h\"\n", "#include <noises.h>\n"}) {
    auto r = preprocessSource(std::string(form) + "float f = fBm(P, filterwidthp(P), 4, 2, .5);\n",
                              "/nonexistent/s.sl", {});
    ASSERT_TRUE(r.ok) << r.messages();
    // noises.h brings filterwidth.h with it
    std::string out = tokens(r);
    EXPECT_NE(out.find("float fBm"), std::string::npos);
    EXPECT_NE(out.find("max(sqrt(area(P)), 1.0e-6)"), std::string::npos) << out;
    EXPECT_NE(std::find(r.dependencies.begin(), r.dependencies.end(), "<builtin>/filterwidth.h"),
              r.dependencies.end());
  }
  // including both (and twice) is harmless
  auto r = preprocessSource(
      "#include <filterwidth.h>\n#include <noises.h>\n#include <patterns.h>\n#include "
      "\"noises.h\"\nsnoise(P) snoise(P, t) vsnoise(s, t)\n",
      "x.sl", {});
  ASSERT_TRUE(r.ok) << r.messages();
  std::string out = tokens(r);
  EXPECT_EQ(std::count(out.begin(), out.end(), '#'), 0);
  EXPECT_NE(out.find("(2 * (float noise(P)) - 1) (2 * (float noise(P, t)) - 1) "
                     "(2 * (vector noise(s, t)) - 1)"),
            std::string::npos)
      << out;
  // a file beside the shader wins over the built-in header, but the built-in headers' own
  // includes find their siblings, not files of the current directory
  TempTree tree;
  tree.write("filterwidth.h", "#error wrong filterwidth.h\n");
  {
    auto cwd = fs::current_path();
    fs::current_path(tree.path(""));
    auto b = preprocessSource("#include <noises.h>\n", "s.sl", {});
    fs::current_path(cwd);
    EXPECT_TRUE(b.ok) << b.messages();
  }
  tree.write("noises.h", "mine\n");
  EXPECT_EQ(tokens(preprocessSource("#include \"noises.h\"\n", tree.path("a.sl"), {})), "mine");
}

#ifdef TESSERA_SEED_SHADERS
// Every listing of the course notes preprocesses cleanly (their headers sit beside them;
// noises.h and filterwidth.h come from the built-in headers).
TEST(SeedShaders, AllPreprocess) {
  int count = 0;
  for (const char* dir : {"fixed", "verbatim"}) {
    fs::path d = fs::path(TESSERA_SEED_SHADERS) / dir;
    if (!fs::is_directory(d)) GTEST_SKIP() << "no seed shaders at " << d;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() != ".sl") continue;
      auto r = preprocess(e.path().string(), {});
      EXPECT_TRUE(r.ok) << e.path() << "\n" << r.messages();
      ++count;
    }
  }
  EXPECT_GT(count, 20);
}
#endif
