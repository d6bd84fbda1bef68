// tslc: compiles SL shaders to .tso files (SPIR-V + parameter metadata); --info prints the
// metadata of a compiled shader (or of a source) like sloinfo.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "compiler/preprocess/Preprocessor.h"
#include "compiler/spirv/GlslToSpirv.h"
#include "tessera/sl/Shader.h"

using namespace tessera::sl;

namespace {

void usage() {
  std::fprintf(
      stderr,
      "usage: tslc [-I dir] [-D name[=value]] [-O] [-o out.tso] [--glsl out.glsl] file.sl\n"
      "       (-O: run spirv-opt on the standalone kernel)\n"
      "       tslc --time file.sl   (compile times of each step, no output)\n"
      "       tslc --info file.tso|file.sl\n");
}

std::string baseName(const std::string& p) {
  size_t s = p.find_last_of('/');
  std::string b = s == std::string::npos ? p : p.substr(s + 1);
  size_t d = b.find_last_of('.');
  return d == std::string::npos ? b : b.substr(0, d);
}

std::string fmt(float f) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", double(f));
  return b;
}

void printInfo(const CompiledShader& s) {
  std::printf("%s \"%s\"\n", toString(s.kind), s.name.c_str());
  for (const ParamInfo& p : s.params) {
    std::string decl = std::string(p.output ? "output " : "") + "parameter " +
                       (p.varying ? "varying " : "uniform ") + toString(p.type);
    if (p.arraySize > 0) decl += "[" + std::to_string(p.arraySize) + "]";
    std::printf("    \"%s\" \"%s\"\n", p.name.c_str(), decl.c_str());
    std::string def;
    if (p.defaultIsConstant) {
      if (p.type == BaseType::String) {
        for (size_t i = 0; i < p.defaultStrings.size(); ++i)
          def += (i ? " " : "") + std::string("\"") + p.defaultStrings[i] + "\"";
      } else {
        bool many = p.defaultFloats.size() > 1;
        if (p.type == BaseType::Color)
          def += "\"rgb\" ";
        else if (p.type == BaseType::Point || p.type == BaseType::Vector ||
                 p.type == BaseType::Normal)
          def += "\"current\" ";
        if (many) def += "[";
        for (size_t i = 0; i < p.defaultFloats.size(); ++i)
          def += (i ? " " : "") + fmt(p.defaultFloats[i]);
        if (many) def += "]";
      }
    } else {
      def = "<computed> " + p.defaultText;
    }
    std::printf("\t\tDefault value: %s\n", def.c_str());
    // Shading groups are built per value of this parameter (it reaches a string operation).
    if (p.specialised) std::printf("\t\tSpecialised: one shading group per value\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CompileOptions opts;
  std::string out, input, glslOut;
  bool info = false, timing = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const std::string& flag) -> std::string {
      if (a.size() > flag.size()) return a.substr(flag.size());
      if (i + 1 >= argc) {
        std::fprintf(stderr, "tslc: %s needs a value\n", flag.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--info")
      info = true;
    else if (a == "--time")
      timing = true;
    else if (a == "-O")
      opts.optimizeSpirv = true;
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (a.rfind("-I", 0) == 0)
      opts.includeDirs.push_back(value("-I"));
    else if (a.rfind("-D", 0) == 0)
      opts.defines.push_back(tessera::slpp::parseDefine(value("-D")));
    else if (a == "-o")
      out = value("-o");
    else if (a == "--glsl")
      glslOut = value("--glsl");
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "tslc: unknown option %s\n", a.c_str());
      usage();
      return 2;
    } else if (input.empty())
      input = a;
    else {
      std::fprintf(stderr, "tslc: more than one input file\n");
      return 2;
    }
  }
  if (input.empty()) {
    usage();
    return 2;
  }
  bool isTso = input.size() > 4 && input.substr(input.size() - 4) == ".tso";
  if (info && isTso) {
    std::string err;
    auto s = readCompiledShader(input, &err);
    if (!s) {
      std::fprintf(stderr, "tslc: %s\n", err.c_str());
      return 1;
    }
    printInfo(*s);
    return 0;
  }
  std::vector<Diagnostic> diags;
  if (timing) {
    // SL -> GLSL, then GLSL -> SPIR-V without the cache (what a cold start pays).
    using clk = std::chrono::steady_clock;
    auto ms = [](clk::time_point a, clk::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    CompileOptions o = opts;
    o.buildSpirv = false;
    auto t0 = clk::now();
    auto s = compileFile(input, o, diags);
    auto t1 = clk::now();
    if (!s) {
      std::fputs(formatDiagnostics(diags).c_str(), stderr);
      return 1;
    }
    tessera::spirv::GlslOptions go;
    go.useCache = false;
    auto r = tessera::spirv::compileCompute(s->glslModule, go);
    auto t2 = clk::now();
    go.optimize = false;
    auto r2 = tessera::spirv::compileCompute(s->glslModule, go);
    auto t3 = clk::now();
    std::printf(
        "%s: SL->GLSL %.1f ms, GLSL->SPIR-V %.1f ms (%.1f ms unoptimised), GLSL %zu bytes, "
        "SPIR-V %zu words\n",
        input.c_str(), ms(t0, t1), ms(t1, t2), ms(t2, t3), s->glslModule.size(), r.spirv.size());
    return r.ok && r2.ok ? 0 : 1;
  }
  if (info) opts.buildSpirv = false;
  auto s = compileFile(input, opts, diags);
  std::fputs(formatDiagnostics(diags).c_str(), stderr);
  if (!s) return 1;
  if (info) {
    printInfo(*s);
    return 0;
  }
  if (!glslOut.empty()) {
    FILE* f = std::fopen(glslOut.c_str(), "wb");
    if (f) {
      std::fwrite(s->glslModule.data(), 1, s->glslModule.size(), f);
      std::fclose(f);
    }
  }
  if (out.empty()) out = baseName(input) + ".tso";
  std::string err;
  if (!writeCompiledShader(*s, out, &err)) {
    std::fprintf(stderr, "tslc: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
