// ribtool info, check and cat.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <map>
#include <ostream>

#include "tessera/rib/PrimVars.h"
#include "tessera/rib/SearchPath.h"
#include "tessera/rib/Tools.h"

namespace tessera::rib {

namespace {
std::string num(float f) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, f);
  return std::string(b, r.ptr);
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

std::string where(const SourceLoc& l) {
  return l.file + ":" + std::to_string(l.line);
}

std::string argText(const Arg& a, size_t maxValues = 16) {
  std::string s;
  auto list = [&](size_t n, auto&& item) {
    s += "[";
    for (size_t k = 0; k < n && k < maxValues; ++k) s += (k ? " " : "") + item(k);
    if (n > maxValues) s += " ... (" + std::to_string(n) + " values)";
    s += "]";
  };
  switch (a.kind) {
    case Arg::Kind::Float:
      return num(a.f);
    case Arg::Kind::Int:
      return std::to_string(a.i);
    case Arg::Kind::String:
      return quoted(a.s);
    case Arg::Kind::FloatArray:
      list(a.fa.size(), [&](size_t k) { return num(a.fa[k]); });
      break;
    case Arg::Kind::IntArray:
      list(a.ia.size(), [&](size_t k) { return std::to_string(a.ia[k]); });
      break;
    case Arg::Kind::StringArray:
      list(a.sa.size(), [&](size_t k) { return quoted(a.sa[k]); });
      break;
  }
  return s;
}

std::string requestText(const Request& r) {
  std::string s = r.name;
  for (const Arg& a : r.args) s += " " + argText(a);
  for (const Param& p : r.params) s += " " + quoted(p.name) + " " + formatValues(p);
  return s;
}

bool isShaderRequest(const std::string& n) {
  return n == "Surface" || n == "Displacement" || n == "LightSource" || n == "AreaLightSource" ||
         n == "Atmosphere" || n == "Interior" || n == "Exterior" || n == "Imager" ||
         n == "Deformation" || n == "Shader";
}

bool looksLikeTexture(const Param& p, const std::string& value) {
  if (value.empty()) return false;
  std::string n = p.name;
  std::transform(n.begin(), n.end(), n.begin(), ::tolower);
  for (const char* key : {"tex", "map", "shadow", "env", "refl", "bump", "image"})
    if (n.find(key) != std::string::npos) return true;
  size_t dot = value.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = value.substr(dot + 1);
  for (const char* e : {"tx", "tex", "tif", "tiff", "exr", "png", "jpg", "jpeg", "tdl", "sm", "shd",
                        "env", "zfile", "bkm", "ptc", "hdr"})
    if (ext == e) return true;
  return false;
}

bool fileExists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string joinPath(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& d : v) s += (s.empty() ? "" : ":") + d;
  return s.empty() ? "(empty)" : s;
}

// Applies Option "searchpath" "<kind>" "a:&:@" to a path.
void updatePath(std::vector<std::string>& path, const std::vector<std::string>& defaults,
                const std::string& value) {
  path = applySearchPath(path, defaults, value);
}

struct Diags {
  std::vector<Diagnostic> list;
  DiagnosticHandler handler() {
    return [this](const Diagnostic& d) { list.push_back(d); };
  }
};
}  // namespace

std::string formatValues(const Param& p, size_t maxValues) {
  std::string s = "[";
  const size_t n = p.valueCount();
  for (size_t k = 0; k < n && k < maxValues; ++k) {
    if (k) s += " ";
    if (p.decl.type == ParamType::String)
      s += quoted(p.strings[k]);
    else if (p.decl.type == ParamType::Integer)
      s += std::to_string(p.ints[k]);
    else
      s += num(p.floats[k]);
  }
  if (n > maxValues) s += " ... (" + std::to_string(n) + " values)";
  return s + "]";
}

// ------------------------------------------------------------------------------ info

namespace {
class InfoHandler : public RequestHandler {
 public:
  void request(const Request& r) override {
    const std::string& n = r.name;
    ++requestCount;
    if (n == "FrameBegin") {
      frame = r.args.empty() ? -1 : r.args[0].i;
      cameraText.clear();
    } else if (n == "WorldBegin") {
      inWorld = true;
      std::string c = projection.empty() ? "Projection (default orthographic)" : projection;
      cameras.push_back((frame >= 0 ? "frame " + std::to_string(frame) + ": " : "") + c +
                        (cameraText.empty() ? "" : "; camera transform: " + cameraText) + "  (" +
                        where(r.loc) + ")");
    } else if (n == "WorldEnd") {
      inWorld = false;
      cameraText.clear();
    } else if (n == "Display") {
      displays.push_back(requestText(r) + "  (" + where(r.loc) + ")");
    } else if (n == "Format" || n == "FrameAspectRatio" || n == "ScreenWindow" ||
               n == "CropWindow" || n == "PixelSamples" || n == "PixelVariance" ||
               n == "PixelFilter" || n == "Exposure" || n == "Quantize" || n == "Hider" ||
               n == "Clipping" || n == "DepthOfField" || n == "Shutter" || n == "ColorSamples" ||
               n == "RelativeDetail" || n == "Option" || (n == "ShadingRate" && !inWorld)) {
      imageOptions.push_back(requestText(r));
    } else if (n == "Projection") {
      projection = requestText(r);
      cameraText.clear();
    } else if (n == "Camera") {
      cameras.push_back(
          "named camera " + quoted(r.s(0)) + ": " + (projection.empty() ? "" : projection + "; ") +
          (cameraText.empty() ? "" : "transform: " + cameraText) + "  (" + where(r.loc) + ")");
    } else if (!inWorld &&
               (n == "Identity" || n == "Transform" || n == "ConcatTransform" || n == "Translate" ||
                n == "Rotate" || n == "Scale" || n == "Skew" || n == "Perspective")) {
      if (n == "Identity" || n == "Transform") cameraText.clear();
      cameraText += (cameraText.empty() ? "" : ", ") + requestText(r);
    } else if (n == "LightSource" || n == "AreaLightSource") {
      std::string s = (n == "AreaLightSource" ? "area light " : "light ") + argText(r.args[1]) +
                      ": " + quoted(r.s(0));
      for (const Param& p : r.params) s += " " + quoted(p.name) + " " + formatValues(p);
      lights.push_back(s + "  (" + where(r.loc) + ")");
    } else if (n == "AttributeBegin") {
      stack.push_back(false);
    } else if (n == "AttributeEnd") {
      if (!stack.empty()) {
        if (stack.back()) --namedDepth;
        stack.pop_back();
      }
    } else if (n == "Attribute" && r.s(0) == "identifier") {
      if (const Param* p = r.param("name"); p && !p->strings.empty()) {
        objects.push_back(std::string(size_t(namedDepth) * 2, ' ') + p->strings[0] + "  (" +
                          where(r.loc) + ")");
        if (!stack.empty() && !stack.back()) {
          stack.back() = true;
          ++namedDepth;
        }
      }
    } else if (n == "ObjectBegin") {
      instancesDefined[argText(r.args[0])] = where(r.loc);
    } else if (n == "ObjectInstance") {
      ++instancesUsed[argText(r.args[0])];
    } else if (n == "MakeTexture" || n == "MakeBump" || n == "MakeLatLongEnvironment" ||
               n == "MakeShadow" || n == "MakeCubeFaceEnvironment") {
      made.push_back(requestText(r));
    } else if (n == "Procedural" || n == "Procedural2") {
      archives.push_back(requestText(r) + "  (" + where(r.loc) + ")");
    }
    if (isShaderRequest(n) && !r.args.empty() && r.args[0].kind == Arg::Kind::String) {
      ++shaders[n + " " + quoted(r.s(0))];
      for (const Param& p : r.params)
        if (p.decl.type == ParamType::String)
          for (const std::string& v : p.strings)
            if (looksLikeTexture(p, v)) ++textures[v];
    }
    static const std::set<std::string> kPrims = {"Polygon",
                                                 "GeneralPolygon",
                                                 "PointsPolygons",
                                                 "PointsGeneralPolygons",
                                                 "Patch",
                                                 "PatchMesh",
                                                 "NuPatch",
                                                 "SubdivisionMesh",
                                                 "Sphere",
                                                 "Cone",
                                                 "Cylinder",
                                                 "Hyperboloid",
                                                 "Paraboloid",
                                                 "Disk",
                                                 "Torus",
                                                 "Points",
                                                 "Curves",
                                                 "Blobby",
                                                 "Procedural",
                                                 "Geometry",
                                                 "HierarchicalSubdivisionMesh",
                                                 "Procedural2",
                                                 "Volume",
                                                 "TrimCurve"};
    if (kPrims.count(n)) ++primitives[n];
  }

  void print(std::ostream& out) const {
    auto section = [&](const char* title, const std::vector<std::string>& items) {
      out << title << " (" << items.size() << ")\n";
      for (const auto& s : items) out << "  " << s << "\n";
    };
    section("Displays", displays);
    section("Image options", imageOptions);
    section("Cameras", cameras);
    section("Lights", lights);
    section("Named objects", objects);
    out << "Object instances (" << instancesDefined.size() << ")\n";
    for (const auto& [h, w] : instancesDefined) {
      auto it = instancesUsed.find(h);
      out << "  object " << h << " defined at " << w << ", instanced "
          << (it == instancesUsed.end() ? 0 : it->second) << " times\n";
    }
    out << "Shaders (" << shaders.size() << ")\n";
    for (const auto& [s, c] : shaders) out << "  " << s << " x" << c << "\n";
    out << "Textures (" << textures.size() << ")\n";
    for (const auto& [s, c] : textures) out << "  " << quoted(s) << " x" << c << "\n";
    section("Texture making", made);
    section("Archives and procedurals", archives);
    out << "Primitives\n";
    for (const auto& [s, c] : primitives) out << "  " << s << " x" << c << "\n";
    out << "Requests: " << requestCount << "\n";
  }

  std::vector<std::string> displays, imageOptions, cameras, lights, objects, made, archives;
  std::map<std::string, int> shaders, textures, primitives, instancesUsed;
  std::map<std::string, std::string> instancesDefined;
  std::vector<bool> stack;
  int namedDepth = 0;
  int frame = -1;
  bool inWorld = false;
  std::string projection, cameraText;
  long requestCount = 0;
};
}  // namespace

int ribInfo(const std::vector<std::string>& files, std::ostream& out, std::ostream& err) {
  InfoHandler h;
  Reader reader(h);
  reader.setDiagnosticHandler([&](const Diagnostic& d) { err << formatDiagnostic(d) << "\n"; });
  // Archives are read (their contents count) and listed with where they were found.
  reader.setArchiveResolver([&](const std::string& name, const SourceLoc& loc) {
    std::string path = reader.findArchive(name, loc.file);
    h.archives.push_back("ReadArchive " + quoted(name) +
                         (path.empty() ? " (not found)" : " -> " + path) + "  (" + where(loc) +
                         ")");
    if (!path.empty()) reader.readFile(path);
    return !path.empty();
  });
  bool ok = true;
  for (const std::string& f : files) {
    out << "File " << f << "\n";
    ok = reader.readFile(f) && ok;
  }
  h.print(out);
  return ok ? 0 : 1;
}

// ------------------------------------------------------------------------------ check

CheckOptions defaultCheckOptions() {
  CheckOptions o;
  auto env = [](const char* name, std::vector<std::string>* out) {
    if (const char* v = std::getenv(name)) *out = splitSearchPath(v);
  };
  env("TESSERA_SHADERPATH", &o.shaderPath);
  env("TESSERA_TEXTUREPATH", &o.texturePath);
  env("TESSERA_ARCHIVEPATH", &o.archivePath);
  env("TESSERA_PROCEDURALPATH", &o.proceduralPath);
  if (o.shaderPath.empty()) {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
      std::string exe(buf, size_t(n));
      std::string dir = exe.substr(0, exe.rfind('/'));
      o.shaderPath.push_back(dir + "/../shaders");
    }
  }
  return o;
}

namespace {
class CheckHandler : public RequestHandler {
 public:
  CheckHandler(const CheckOptions& o, std::ostream& out) : def_(o), cur_(o), out_(out) {}

  void request(const Request& r) override {
    const std::string& n = r.name;
    if (n == "Option" && r.s(0) == "searchpath") {
      for (const Param& p : r.params) {
        if (p.strings.empty()) continue;
        if (p.name == "shader")
          updatePath(cur_.shaderPath, def_.shaderPath, p.strings[0]);
        else if (p.name == "texture")
          updatePath(cur_.texturePath, def_.texturePath, p.strings[0]);
        else if (p.name == "archive")
          updatePath(cur_.archivePath, def_.archivePath, p.strings[0]);
        else if (p.name == "procedural")
          updatePath(cur_.proceduralPath, def_.proceduralPath, p.strings[0]);
      }
    } else if (n == "AttributeBegin" || n == "WorldBegin" || n == "FrameBegin" ||
               n == "SolidBegin" || n == "ObjectBegin") {
      steps_.push_back(steps_.empty() ? std::pair{3, 3} : steps_.back());
    } else if ((n == "AttributeEnd" || n == "WorldEnd" || n == "FrameEnd" || n == "SolidEnd" ||
                n == "ObjectEnd") &&
               !steps_.empty()) {
      steps_.pop_back();
    } else if (n == "Basis") {
      if (steps_.empty()) steps_.push_back({3, 3});
      steps_.back() = {r.i(1), r.i(3)};
    } else if (n == "Procedural") {
      const std::string& kind = r.s(0);
      const auto& a = r.sa(1);
      if (a.empty()) return;
      if (kind == "DelayedReadArchive") {
        if (!findIn(a[0], cur_.archivePath, r.loc))
          missing(r.loc, "archive", a[0], cur_.archivePath);
      } else if (kind == "RunProgram") {
        std::string prog = a[0].substr(0, a[0].find(' '));
        auto path = cur_.proceduralPath;
        if (const char* p = std::getenv("PATH"))
          for (auto& d : splitSearchPath(p)) path.push_back(d);
        if (!findIn(prog, path, r.loc)) missing(r.loc, "procedural program", prog, path);
      } else if (kind == "DynamicLoad") {
        if (!findIn(a[0], cur_.proceduralPath, r.loc) &&
            !findIn(a[0] + ".so", cur_.proceduralPath, r.loc))
          missing(r.loc, "procedural DSO", a[0], cur_.proceduralPath);
      }
    } else if (n == "MakeTexture" || n == "MakeBump" || n == "MakeLatLongEnvironment" ||
               n == "MakeShadow") {
      if (!findIn(r.s(0), cur_.texturePath, r.loc))
        missing(r.loc, "picture", r.s(0), cur_.texturePath);
    } else if (n == "MakeCubeFaceEnvironment") {
      for (size_t k = 0; k < 6; ++k)
        if (!findIn(r.s(k), cur_.texturePath, r.loc))
          missing(r.loc, "picture", r.s(k), cur_.texturePath);
    }
    if (isShaderRequest(n) && !r.args.empty() && r.args[0].kind == Arg::Kind::String) {
      const std::string& s = r.s(0);
      if (n == "Shader" || !s.empty()) {
        if (!findIn(s + ".tso", cur_.shaderPath, r.loc) &&
            !findIn(s + ".sl", cur_.shaderPath, r.loc) && !findIn(s, cur_.shaderPath, r.loc))
          missing(r.loc, "shader", s, cur_.shaderPath);
      }
      for (const Param& p : r.params)
        if (p.decl.type == ParamType::String)
          for (const std::string& v : p.strings)
            if (looksLikeTexture(p, v) && !findIn(v, cur_.texturePath, r.loc))
              missing(r.loc, "texture", v, cur_.texturePath);
    }
    std::vector<Diagnostic> d;
    auto st = steps_.empty() ? std::pair{3, 3} : steps_.back();
    if (!checkPrimitiveVariableCounts(r, d, st.first, st.second))
      for (const auto& x : d) report(x);
  }

  bool findIn(const std::string& name, const std::vector<std::string>& path,
              const SourceLoc& loc) const {
    if (name.empty()) return false;
    if (name[0] == '/') return fileExists(name);
    if (fileExists(name)) return true;
    std::string dir =
        loc.file.substr(0, loc.file.rfind('/') == std::string::npos ? 0 : loc.file.rfind('/'));
    if (!dir.empty() && fileExists(dir + "/" + name)) return true;
    for (const auto& d : path)
      if (fileExists(d + "/" + name)) return true;
    return false;
  }

  void missing(const SourceLoc& loc, const char* what, const std::string& name,
               const std::vector<std::string>& path) {
    ++missingCount;
    out_ << where(loc) << ": error: " << what << " " << quoted(name) << " not found (searched "
         << joinPath(path) << ")\n";
  }

  void report(const Diagnostic& d) {
    if (d.severity == Severity::Error || d.severity == Severity::Severe) ++errorCount;
    out_ << formatDiagnostic(d) << "\n";
  }

  Reader* reader = nullptr;
  int missingCount = 0, errorCount = 0;
  CheckOptions def_, cur_;

 private:
  std::ostream& out_;
  std::vector<std::pair<int, int>> steps_;
};
}  // namespace

int ribCheck(const std::vector<std::string>& files, const CheckOptions& opt, std::ostream& out) {
  CheckHandler h(opt, out);
  Reader reader(h);
  reader.setCheckPrimitiveVariables(false);  // the handler reports counts itself
  h.reader = &reader;
  reader.setArchiveSearchPath(opt.archivePath);
  reader.setDiagnosticHandler([&](const Diagnostic& d) {
    if (d.message.rfind("ReadArchive: cannot find archive", 0) == 0) {
      ++h.missingCount;
      out << formatDiagnostic(d) << "\n";  // the reader names the searched directories
      return;
    }
    h.report(d);
  });
  for (const std::string& f : files) reader.readFile(f);
  out << files.size() << " file(s) checked: " << h.missingCount << " missing, " << h.errorCount
      << " error(s)\n";
  return h.missingCount + h.errorCount == 0 ? 0 : 1;
}

// ------------------------------------------------------------------------------ cat

int ribCat(const std::vector<std::string>& files, const std::string& output, const CatOptions& opt,
           std::ostream& err) {
  Writer w(output, opt.writer);
  if (!w.ok()) {
    err << "ribtool: cannot write " << output << ": " << w.error() << "\n";
    return 1;
  }
  Reader reader(w);
  reader.setExpandArchives(opt.expandArchives);
  reader.setCheckPrimitiveVariables(false);
  reader.setDiagnosticHandler([&](const Diagnostic& d) { err << formatDiagnostic(d) << "\n"; });
  bool ok = true;
  for (const std::string& f : files) ok = reader.readFile(f) && ok;
  if (!w.close()) {
    err << "ribtool: writing " << output << ": " << w.error() << "\n";
    return 1;
  }
  return ok ? 0 : 1;
}

}  // namespace tessera::rib
