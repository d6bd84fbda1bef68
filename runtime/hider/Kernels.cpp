#include "runtime/hider/Kernels.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "compiler/spirv/GlslToSpirv.h"
#include "tessera/embedded.h"

namespace tessera::hider {
namespace {

std::string embedded(const std::string& path) {
  std::string_view text;
  if (!embedded::find_tessera_kernels(path, &text))
    throw vk::Error("hider: embedded kernel \"" + path + "\" is missing from this build");
  return std::string(text);
}

void expand(const std::string& path, std::string& out, std::set<std::string>& seen, int depth) {
  if (depth > 8) throw vk::Error("hider: #include nesting too deep in " + path);
  std::string text = embedded(path);
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    const std::string tag = "#include \"";
    if (line.rfind(tag, 0) == 0) {
      size_t close = line.find('"', tag.size());
      std::string inc = line.substr(tag.size(), close - tag.size());
      if (seen.insert(inc).second) expand(inc, out, seen, depth + 1);
    } else {
      out += line;
      out += '\n';
    }
    pos = end + 1;
  }
}

}  // namespace

// Source-level unrolling, so that per-sample state indexed by the sample number becomes
// plain registers (spirv-opt keeps loops, and drivers put indexed arrays in memory):
//   // @unroll s SPP        (SPP: a number or a name #defined in `defines`)
//   ... body using s ...
//   // @end
// becomes SPP copies of the body, each in its own block with `const uint s = k;`.
static std::string unroll(const std::string& text, const std::string& defines) {
  std::string out;
  size_t pos = 0;
  const std::string tag = "// @unroll ";
  while (true) {
    size_t at = text.find(tag, pos);
    if (at == std::string::npos) break;
    size_t eol = text.find('\n', at);
    std::string spec = text.substr(at + tag.size(), eol - at - tag.size());
    size_t sp = spec.find(' ');
    std::string var = spec.substr(0, sp), count = spec.substr(sp + 1);
    while (!count.empty() && std::isspace(static_cast<unsigned char>(count.back())))
      count.pop_back();
    if (!std::isdigit(static_cast<unsigned char>(count[0]))) {
      size_t d = defines.find("#define " + count + " ");
      if (d == std::string::npos)
        throw vk::Error("hider: @unroll count " + count + " is not defined");
      count = defines.substr(d + 9 + count.size());
    }
    int n = std::stoi(count);
    size_t end = text.find("// @end", eol);
    if (end == std::string::npos) throw vk::Error("hider: @unroll without @end");
    std::string body = text.substr(eol + 1, end - eol - 1);
    out += text.substr(pos, at - pos);
    for (int k = 0; k < n; ++k)
      out += "{ const uint " + var + " = " + std::to_string(k) + "u;\n" + body + "}\n";
    pos = text.find('\n', end);
    pos = pos == std::string::npos ? text.size() : pos + 1;
  }
  return out + text.substr(pos);
}

std::string kernelSource(const std::string& path, const std::string& defines) {
  std::string body;
  std::set<std::string> seen{path};
  expand(path, body, seen, 0);
  body = unroll(body, defines);
  // #version must stay first: insert the defines right after it.
  size_t v = body.find("#version");
  size_t eol = v == std::string::npos ? 0 : body.find('\n', v) + 1;
  return body.substr(0, eol) + defines + body.substr(eol);
}

std::shared_ptr<vk::Pipeline> kernel(vk::Context& ctx, const std::string& path,
                                     const std::string& defines, uint32_t numBuffers,
                                     uint32_t pushBytes, std::vector<vk::BindingKind> kinds) {
  std::string source = kernelSource(path, defines);
  spirv::GlslOptions options;
  options.name = path;
  spirv::GlslResult result = spirv::compileCompute(source, options);
  if (!result.ok) throw vk::Error("hider: kernel " + path + " failed to compile:\n" + result.log);
  vk::PipelineDesc desc;
  desc.name = path;
  desc.spirv = std::move(result.spirv);
  desc.numBuffers = numBuffers;
  desc.pushConstantBytes = pushBytes;
  desc.bindingKinds = std::move(kinds);
  return ctx.pipeline(desc);
}

int filterIdFromName(const std::string& name) {
  std::string n;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) n += char(std::tolower(c));
  if (n.rfind("ri", 0) == 0 && n.size() > 8 && n.substr(n.size() - 6) == "filter")
    n = n.substr(2, n.size() - 8);  // RiGaussianFilter -> gaussian
  if (n == "box") return 0;
  if (n == "triangle") return 1;
  if (n == "catmullrom") return 2;
  if (n == "gaussian") return 3;
  if (n == "sinc") return 4;
  if (n == "disk") return 5;
  if (n == "mitchell") return 6;
  return -1;
}

}  // namespace tessera::hider
