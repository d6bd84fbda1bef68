// tessera-shade: shades a W x H grid of points through a shader, like OSL's testshade.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "compiler/shade/Shade.h"

using namespace tessera;

namespace {

const char* kUsage =
    "usage: tessera-shade [options] shader.sl|shader.tso\n"
    "  -g W H                    grid size (default 64 64)\n"
    "  --param NAME TYPE VALUE...  a parameter of the shader; TYPE is float, point, vector,\n"
    "                            normal, color, matrix or string, optionally [N]\n"
    "  --light SHADER [NAME TYPE VALUE...]  a light (.sl or .tso) with its parameters\n"
    "  -o VAR FILE               write a global (Ci Oi P N Ng I Cs Os s t u v du dv dPdu dPdv\n"
    "                            dPdtime) or an output parameter to an image (.exr .tif: float,\n"
    "                            .png: 8 bit); repeatable; default: -o Ci shade.exr\n"
    "  -I DIR, -D NAME[=VALUE]   preprocessor include directory, definition\n"
    "  --attribute NAME TYPE VALUE...  what attribute(NAME, var) returns (\"user:foo\",\n"
    "                            \"identifier:name\", \"ShadingRate\" ...); TYPE as for --param\n"
    "  --option NAME TYPE VALUE...     what option(NAME, var) returns (\"Format\" defaults to\n"
    "                            W H 1)\n"
    "  --texturepath DIRS        ':'-separated directories textureinfo() searches\n"
    "  --time T, --dtime D, --frame N\n"
    "  --print VAR               print VAR at every point (x y: values) instead of, or as well "
    "as,\n"
    "                            images\n"
    "Points: u = x/(W-1), v = y/(H-1) for pixel (x, y), y from the top; s = u, t = v;\n"
    "P = (u, v, 1) in camera space (camera at the origin looking down +z), N = Ng = (0,0,-1),\n"
    "dPdu = (1,0,0), dPdv = (0,1,0), du = 1/(W-1), dv = 1/(H-1), I = P, Cs = Os = 1.\n";

bool isShaderFile(const std::string& a) {
  auto ends = [&](const char* s) {
    size_t n = std::strlen(s);
    return a.size() > n && a.compare(a.size() - n, n, s) == 0;
  };
  return ends(".sl") || ends(".tso");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  shade::ShadeOptions o;
  o.outputs.clear();
  std::vector<std::pair<std::string, std::string>> files;  // var, file
  std::vector<std::string> prints;
  std::string error;
  auto fail = [&](const std::string& msg) {
    std::fprintf(stderr, "tessera-shade: %s\n", msg.c_str());
    return 2;
  };
  for (size_t i = 0; i < args.size();) {
    const std::string& a = args[i];
    auto need = [&](size_t n) { return i + n < args.size(); };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "-g") {
      if (!need(2)) return fail("-g needs W and H");
      o.width = std::atoi(args[i + 1].c_str());
      o.height = std::atoi(args[i + 2].c_str());
      if (o.width < 1 || o.height < 1) return fail("bad grid size");
      i += 3;
    } else if (a == "--param") {
      if (!need(2)) return fail("--param needs NAME TYPE VALUE...");
      size_t k = i + 3;
      shade::ParamValue p;
      if (!shade::parseParam(args[i + 1], args[i + 2], args, &k, &p, &error)) return fail(error);
      o.shader.params.push_back(p);
      i = k;
    } else if (a == "--attribute" || a == "--option") {
      if (!need(2)) return fail(a + " needs NAME TYPE VALUE...");
      size_t k = i + 3;
      shade::ParamValue p;
      if (!shade::parseParam(args[i + 1], args[i + 2], args, &k, &p, &error))
        return fail(a + ": " + error);
      (a == "--attribute" ? o.attributes : o.options).push_back(p);
      i = k;
    } else if (a == "--texturepath") {
      if (!need(1)) return fail("--texturepath needs DIRS");
      for (size_t at = 0, end; at <= args[i + 1].size(); at = end + 1) {
        end = std::min(args[i + 1].find(':', at), args[i + 1].size());
        if (end > at) o.textureDirs.push_back(args[i + 1].substr(at, end - at));
      }
      i += 2;
    } else if (a == "--light") {
      if (!need(1)) return fail("--light needs a shader");
      shade::ShaderRef l;
      l.path = args[i + 1];
      size_t k = i + 2;
      while (k + 1 < args.size() && args[k][0] != '-' && !isShaderFile(args[k])) {
        shade::ParamValue p;
        size_t v = k + 2;
        if (!shade::parseParam(args[k], args[k + 1], args, &v, &p, &error))
          return fail("--light " + l.path + ": " + error);
        l.params.push_back(p);
        k = v;
      }
      o.lights.push_back(l);
      i = k;
    } else if (a == "-o") {
      if (!need(2)) return fail("-o needs VAR FILE");
      files.push_back({args[i + 1], args[i + 2]});
      i += 3;
    } else if (a == "--print") {
      if (!need(1)) return fail("--print needs VAR");
      prints.push_back(args[i + 1]);
      i += 2;
    } else if (a == "-I" || a == "-D") {
      if (!need(1)) return fail(a + " needs an argument");
      if (a == "-I")
        o.includeDirs.push_back(args[i + 1]);
      else
        o.defines.push_back(args[i + 1].find('=') == std::string::npos
                                ? std::make_pair(args[i + 1], std::string("1"))
                                : std::make_pair(args[i + 1].substr(0, args[i + 1].find('=')),
                                                 args[i + 1].substr(args[i + 1].find('=') + 1)));
      i += 2;
    } else if (a.rfind("-I", 0) == 0 && a.size() > 2) {
      o.includeDirs.push_back(a.substr(2));
      ++i;
    } else if (a == "--time" || a == "--dtime" || a == "--frame") {
      if (!need(1)) return fail(a + " needs a value");
      if (a == "--time") o.time = std::strtof(args[i + 1].c_str(), nullptr);
      if (a == "--dtime") o.dtime = std::strtof(args[i + 1].c_str(), nullptr);
      if (a == "--frame") o.frame = uint32_t(std::atoi(args[i + 1].c_str()));
      i += 2;
    } else if (!a.empty() && a[0] == '-') {
      return fail("unknown option " + a + " (try --help)");
    } else {
      if (!o.shader.path.empty()) return fail("more than one shader: " + o.shader.path + ", " + a);
      o.shader.path = a;
      ++i;
    }
  }
  if (o.shader.path.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (files.empty() && prints.empty()) files.push_back({"Ci", "shade.exr"});
  for (const auto& [var, file] : files) o.outputs.push_back(var);
  for (const auto& var : prints) o.outputs.push_back(var);

  shade::ShadeResult r = shade::shade(o);
  if (!r.warnings.empty()) std::fputs(r.warnings.c_str(), stderr);
  if (!r.ok) {
    std::fprintf(stderr, "%s\n", r.error.c_str());
    return 1;
  }
  int rc = 0;
  std::fputs(r.printed.c_str(), stdout);
  if (r.printLost)
    std::fprintf(stderr, "tessera-shade: %zu words of printf output did not fit the buffer\n",
                 r.printLost);
  for (const auto& [var, file] : files) {
    if (!shade::writeImage(*r.find(var), r.width, r.height, file, &error)) {
      std::fprintf(stderr, "tessera-shade: %s\n", error.c_str());
      rc = 1;
    }
  }
  for (const auto& var : prints) {
    const shade::Output* out = r.find(var);
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x) {
        std::printf("%s %d %d:", var.c_str(), x, y);
        for (int c = 0; c < out->channels; ++c) std::printf(" %g", double(r.at(var, x, y, c)));
        std::printf("\n");
      }
  }
  return rc;
}
