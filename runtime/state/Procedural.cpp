// Procedural primitives (RISpec 3.2 section 5.7, PRMan's built-ins), expanded eagerly at the
// Procedural request in the attribute and transform state of the call, unless the bound lies
// entirely outside the view:
//   DelayedReadArchive ["file.rib"]       the archive, found as ReadArchive finds one
//                                         (as given, beside the including file, then on
//                                         Option "searchpath" "archive")
//   RunProgram ["prog args" "data"]       prog (Option "searchpath" "procedural", then $PATH)
//                                         gets "detail data\n" on stdin and answers with RIB
//                                         on stdout ended by a \377 byte; it keeps running
//                                         for later requests of the same prog+args, as in
//                                         PRMan, and is closed (stdin EOF) and reaped when the
//                                         graphics state ends
//   DynamicLoad ["name" "args"]           name or name.so on the procedural search path,
//                                         dlopened once; ConvertParameters(args), then
//                                         Subdivide(data, detail) whose Ri* calls reach this
//                                         state through the RI C API (ScopedRiContext), then
//                                         Free(data)
// detail is the raster-space area of the bound (times RelativeDetail; RI_INFINITY when the
// bound spans the eye plane or inside an object definition). Each expansion gets its own
// attribute block; blocks it leaves open are closed with a warning and ends it did not open
// are refused, so a procedural cannot disturb the scene around it.
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "runtime/state/Camera.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/state/SearchPath.h"
#include "tessera/rib/Declarations.h"
#include "tessera/rib/Reader.h"
#include "tessera/rib/RiApi.h"

extern char** environ;

namespace tessera::state {
namespace {

using ConvertParametersFn = void* (*)(char*);
using SubdivideFn = void (*)(void*, float);
using FreeFn = void (*)(void*);

std::string dirOf(const std::string& file) {
  if (file.empty() || file == "-" || file[0] == '<') return {};
  size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash);
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

bool isExecutableFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// Seconds a RunProgram may take to answer one request ($TESSERA_PROCEDURAL_TIMEOUT, default 60).
int programTimeoutMs() {
  if (const char* e = std::getenv("TESSERA_PROCEDURAL_TIMEOUT"); e && *e) {
    double s = std::atof(e);
    if (s > 0) return int(std::min(s, 86400.0) * 1000);
  }
  return 60000;
}

// A RunProgram process.
struct Program {
  pid_t pid = -1;
  int in = -1, out = -1;  // its stdin (we write) and stdout (we read)
  std::string pending;    // bytes read past the last \377
};

// Closes its pipes (EOF on stdin is its cue to exit) and reaps it, killing it if it lingers or
// when `kill`.
void closeProgram(Program& p, bool kill) {
  if (p.in >= 0) ::close(p.in);
  if (p.out >= 0) ::close(p.out);
  p.in = p.out = -1;
  if (p.pid <= 0) return;
  // Closed stdin is the program's cue to exit; give it a moment, then make sure.
  int status = 0;
  bool reaped = false;
  for (int k = 0; !kill && k < 200 && !reaped; ++k) {
    pid_t w = ::waitpid(p.pid, &status, WNOHANG);
    if (w == p.pid || (w < 0 && errno == ECHILD)) reaped = true;
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!reaped) {
    ::kill(p.pid, SIGKILL);
    while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  p.pid = -1;
}

// RunProgram: one request to a (running) program: writes `line`, reads up to the \377. False
// with *why set when it fails (the caller then closes the program).
bool askProgram(Program& p, const std::string& line, std::string* rib, std::string* why);

// Passes a procedural's requests to the graphics state inside the expansion's attribute block:
// an end it did not open, and world or frame blocks, are refused; blocks left open are closed
// by close(). Requests of a DynamicLoad module (loc "<api>") are given the Procedural's
// location so diagnostics name the RIB line. The RI C API's queries reach the state too.
class ProceduralScope : public rib::RequestHandler {
 public:
  ProceduralScope(GraphicsState& gs, const rib::Request& proc, bool apiLoc)
      : gs_(gs), proc_(proc), apiLoc_(apiLoc) {}
  void request(const rib::Request& in) override {
    const rib::Request* r = &in;
    rib::Request relocated;
    if (apiLoc_ && in.loc.file == "<api>") {
      relocated = in;
      relocated.loc = proc_.loc;
      r = &relocated;
    }
    const std::string& n = r->name;
    if (n == "WorldBegin" || n == "WorldEnd" || n == "FrameBegin" || n == "FrameEnd") {
      refuse(*r, n + " inside a procedural is ignored");
      return;
    }
    char open = n == "AttributeBegin"   ? 'A'
                : n == "TransformBegin" ? 'T'
                : n == "ObjectBegin"    ? 'O'
                : n == "SolidBegin"     ? 'S'
                : n == "MotionBegin"    ? 'M'
                                        : 0;
    char close = n == "AttributeEnd"   ? 'A'
                 : n == "TransformEnd" ? 'T'
                 : n == "ObjectEnd"    ? 'O'
                 : n == "SolidEnd"     ? 'S'
                 : n == "MotionEnd"    ? 'M'
                                       : 0;
    if (close) {
      if (open_.empty() || open_.back() != close) {
        refuse(*r, n + " without a matching begin inside the procedural is ignored");
        return;
      }
      open_.pop_back();
    }
    if (open) open_.push_back(open);
    gs_.request(*r);
  }
  void archiveRecord(const std::string&, const std::string&, const rib::SourceLoc&) override {}
  bool transformPoints(const std::string& from, const std::string& to, size_t n,
                       float* xyz) override {
    return gs_.transformPoints(from, to, n, xyz);
  }
  bool proceduralDetail(const float bound[6], float* detail) override {
    return gs_.proceduralDetail(bound, detail);
  }
  // Ends every block the procedural left open (innermost first).
  void closeOpenBlocks() {
    if (open_.empty()) return;
    gs_.diagnose({rib::Severity::Warning, proc_.loc,
                  "Procedural \"" + proc_.args[0].s + "\": " + std::to_string(open_.size()) +
                      " block(s) left open by the procedural were closed"});
    while (!open_.empty()) {
      char k = open_.back();
      open_.pop_back();
      rib::Request end;
      end.name = k == 'A'   ? "AttributeEnd"
                 : k == 'T' ? "TransformEnd"
                 : k == 'O' ? "ObjectEnd"
                 : k == 'S' ? "SolidEnd"
                            : "MotionEnd";
      end.loc = proc_.loc;
      gs_.request(end);
    }
  }

 private:
  void refuse(const rib::Request& r, const std::string& why) {
    gs_.diagnose({rib::Severity::Error, r.loc, why});
  }
  GraphicsState& gs_;
  const rib::Request& proc_;
  bool apiLoc_;
  std::vector<char> open_;
};

}  // namespace

// ---------------------------------------------------------------------------------------

struct GraphicsState::ProceduralRuntime {
  rib::DeclarationTable decls;  // the stream's declarations, for nested readers and modules

  std::map<std::string, Program> programs;  // by "path args"

  struct Module {
    void* handle = nullptr;
    ConvertParametersFn convert = nullptr;
    SubdivideFn subdivide = nullptr;
    FreeFn free = nullptr;
  };
  std::map<std::string, Module> modules;  // by path

  ~ProceduralRuntime() {
    for (auto& [key, p] : programs) closeProgram(p, false);
    for (auto& [path, m] : modules)
      if (m.handle) ::dlclose(m.handle);
  }
};

bool GraphicsState::proceduralRequest(const rib::Request& r) {
  const std::string& n = r.name;
  if (n != "Procedural" && n != "Declare" && n != "ColorSamples") return false;
  if (!procedurals_) procedurals_ = std::make_shared<ProceduralRuntime>();
  if (n == "Declare") {
    // The reader checked it; keep a copy of the table for the readers of procedurals.
    if (r.args.size() >= 2) {
      auto d = rib::parseDeclaration(r.args[1].s, false, nullptr, nullptr,
                                     procedurals_->decls.colorComponents());
      if (d) procedurals_->decls.declare(r.args[0].s, *d);
    }
    return false;
  }
  if (n == "ColorSamples") {
    if (!r.args.empty() && r.args[0].fa.size() >= 3)
      procedurals_->decls.setColorComponents(int(r.args[0].fa.size() / 3));
    return false;
  }
  expandProcedural(r);
  return true;
}

bool GraphicsState::spaceToCamera(const std::string& space, Matrix* out) const {
  const Matrix worldToCamera = inWorld_ ? options_.worldToCamera : transforms_.back();
  if (space == "camera") {
    *out = Matrix::identity();
  } else if (space == "world") {
    *out = worldToCamera;
  } else if (space == "object") {
    *out = currentToCamera();
  } else if (space == "shader") {
    const Attributes& a = *attributes_.back();
    if (!a.surface) return false;
    *out = a.surface->shaderToCamera;
  } else if (space == "screen" || space == "NDC" || space == "raster") {
    Camera cam = Camera::fromOptions(options_);
    const Matrix& c = space == "screen" ? cam.cameraToScreen
                      : space == "NDC"  ? cam.cameraToNdc
                                        : cam.cameraToRaster;
    *out = c.inverse();
  } else {
    auto it = world_.coordinateSystems.find(space);
    if (it == world_.coordinateSystems.end()) return false;
    *out = it->second;
  }
  return true;
}

bool GraphicsState::transformPoints(const std::string& from, const std::string& to, size_t n,
                                    float* xyz) {
  Matrix fromToCamera, toToCamera;
  if (!spaceToCamera(from, &fromToCamera) || !spaceToCamera(to, &toToCamera)) return false;
  if (std::fabs(toToCamera.determinant3()) < 1e-300 && to != "screen" && to != "NDC" &&
      to != "raster")
    return false;
  const Matrix m = fromToCamera * toToCamera.inverse();
  for (size_t k = 0; k < n; ++k) {
    Vec3 p = m.transformPoint(Vec3(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]));
    xyz[3 * k] = float(p.x);
    xyz[3 * k + 1] = float(p.y);
    xyz[3 * k + 2] = float(p.z);
  }
  return true;
}

bool GraphicsState::proceduralDetail(const float b[6], float* detail) {
  *detail = 1e38f;
  // Inside an object definition the transform is relative to the object, and before the
  // world there is no camera yet: expand, with the largest detail.
  if (!inWorld_ || !definingObject_.empty()) return true;
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(b[k]) || std::fabs(b[k]) >= 1e37f) return true;  // unbounded
  const Camera cam = Camera::fromOptions(options_);
  const Matrix toCamera = currentToCamera();
  Vec3 q[8];
  for (int c = 0; c < 8; ++c)
    q[c] = toCamera.transformPoint(Vec3(b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + (c >> 2)]));
  // Visible region: the screen window grown by half the pixel filter (a primitive just outside
  // still adds to the edge pixels), between the clipping planes. The bound is culled when all
  // its corners lie outside one plane of that frustum.
  const double padX = 0.5 * options_.filterWidth[0] * (cam.screen[1] - cam.screen[0]) / cam.xres;
  const double padY = 0.5 * options_.filterWidth[1] * (cam.screen[3] - cam.screen[2]) / cam.yres;
  const double l = cam.screen[0] - padX, r = cam.screen[1] + padX;
  const double bo = cam.screen[2] - padY, t = cam.screen[3] + padY;
  const double tf = cam.orthographic ? 0 : cam.tanHalfFov;
  auto allOutside = [&](auto&& outside) {
    for (const Vec3& p : q)
      if (!outside(p)) return false;
    return true;
  };
  if (allOutside([&](const Vec3& p) { return p.z < cam.nearClip; }) ||
      allOutside([&](const Vec3& p) { return p.z > cam.farClip; }))
    return false;
  if (cam.orthographic) {
    if (allOutside([&](const Vec3& p) { return p.x < l; }) ||
        allOutside([&](const Vec3& p) { return p.x > r; }) ||
        allOutside([&](const Vec3& p) { return p.y < bo; }) ||
        allOutside([&](const Vec3& p) { return p.y > t; }))
      return false;
  } else {
    // The side planes pass through the eye: x = l tan(fov/2) z, ...
    if (allOutside([&](const Vec3& p) { return p.x < l * tf * p.z; }) ||
        allOutside([&](const Vec3& p) { return p.x > r * tf * p.z; }) ||
        allOutside([&](const Vec3& p) { return p.y < bo * tf * p.z; }) ||
        allOutside([&](const Vec3& p) { return p.y > t * tf * p.z; }))
      return false;
  }
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec3& p : q) {
    if (!cam.orthographic && p.z <= cam.nearClip) return true;  // spans the eye plane
    Vec3 s = cam.toRaster(p);
    x0 = std::min(x0, s.x), x1 = std::max(x1, s.x);
    y0 = std::min(y0, s.y), y1 = std::max(y1, s.y);
  }
  *detail = float(std::min((x1 - x0) * (y1 - y0) * options_.relativeDetail, 1e38));
  return true;
}

void GraphicsState::expandProcedural(const rib::Request& r) {
  if (r.args.size() < 3 || r.args[0].kind != rib::Arg::Kind::String ||
      r.args[1].kind != rib::Arg::Kind::StringArray || r.args[2].fa.size() < 6) {
    report(rib::Severity::Error, r, "Procedural expects a type, a string array and a bound");
    return;
  }
  const std::string& kind = r.args[0].s;
  const std::vector<std::string>& sa = r.args[1].sa;
  const std::string what = "Procedural \"" + kind + "\"";
  if (kind != "DelayedReadArchive" && kind != "RunProgram" && kind != "DynamicLoad") {
    report(rib::Severity::Error, r,
           what + ": unknown procedural (DelayedReadArchive, RunProgram or DynamicLoad)");
    return;
  }
  if (sa.size() < (kind == "DelayedReadArchive" ? 1u : 2u)) {
    report(rib::Severity::Error, r,
           what + (kind == "DelayedReadArchive" ? " expects [\"file\"]"
                                                : " expects [\"name\" \"arguments\"]"));
    return;
  }
  if (!inWorld_ && definingObject_.empty()) {
    report(rib::Severity::Error, r, "Procedural outside WorldBegin/WorldEnd is ignored");
    return;
  }
  if (proceduralDepth_ >= kMaxProceduralDepth) {
    report(rib::Severity::Error, r,
           what + ": procedurals nested more than " + std::to_string(kMaxProceduralDepth) +
               " deep (does a procedural emit itself?); not expanded");
    return;
  }
  float detail = 1e38f;
  if (!proceduralDetail(r.args[2].fa.data(), &detail)) return;  // outside the view: culled

  ProceduralRuntime& rt = *procedurals_;
  const std::string ribDir = dirOf(r.loc.file);
  ProceduralScope scope(*this, r, kind == "DynamicLoad");
  rib::Request begin;
  begin.name = "AttributeBegin";
  begin.loc = r.loc;
  request(begin);
  ++proceduralDepth_;
  auto diagnostics = [this](const rib::Diagnostic& d) { diagnose(d); };

  if (kind == "DelayedReadArchive") {
    rib::Reader reader(scope);
    reader.declarations() = rt.decls;
    reader.setDiagnosticHandler(diagnostics);
    reader.setArchiveSearchPath(searchDirectories(options_.searchPath("archive"), {}));
    std::string path = reader.findArchive(sa[0], r.loc.file);
    if (path.empty()) {
      std::string searched = ".";
      if (!ribDir.empty()) searched += ":" + ribDir;
      for (const std::string& d : reader.archiveSearchPath()) searched += ":" + d;
      report(rib::Severity::Error, r,
             what + ": cannot find archive \"" + sa[0] + "\" (searched " + searched + ")");
    } else {
      reader.readFile(path);
    }
  } else if (kind == "DynamicLoad") {
    // name, name.so, on the procedural search path (then beside the RIB file).
    const std::string stored = options_.searchPath("procedural");
    std::string path = findOnSearchPath(sa[0], stored, {}, ribDir);
    if (path.empty() && (sa[0].size() < 3 || sa[0].compare(sa[0].size() - 3, 3, ".so") != 0))
      path = findOnSearchPath(sa[0] + ".so", stored, {}, ribDir);
    ProceduralRuntime::Module* m = nullptr;
    if (path.empty()) {
      report(rib::Severity::Error, r,
             what + ": cannot find \"" + sa[0] + "\" or \"" + sa[0] +
                 ".so\" on the procedural search path \"" + stored + "\"");
    } else if (auto it = rt.modules.find(path); it != rt.modules.end()) {
      m = &it->second;
    } else {
      // RTLD_LOCAL: modules do not see each other's symbols; their Ri* calls bind to the
      // process's libtessera_ri.
      void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        const char* e = ::dlerror();
        report(rib::Severity::Error, r,
               what + ": cannot load \"" + path + "\": " + (e ? e : "dlopen failed"));
      } else {
        ProceduralRuntime::Module mod;
        mod.handle = h;
        mod.convert = reinterpret_cast<ConvertParametersFn>(::dlsym(h, "ConvertParameters"));
        mod.subdivide = reinterpret_cast<SubdivideFn>(::dlsym(h, "Subdivide"));
        mod.free = reinterpret_cast<FreeFn>(::dlsym(h, "Free"));
        if (!mod.convert || !mod.subdivide || !mod.free) {
          std::string missing;
          if (!mod.convert) missing += " ConvertParameters";
          if (!mod.subdivide) missing += " Subdivide";
          if (!mod.free) missing += " Free";
          report(rib::Severity::Error, r,
                 what + ": \"" + path + "\" lacks the entry point(s)" + missing +
                     " (extern \"C\" RtPointer ConvertParameters(RtString), RtVoid "
                     "Subdivide(RtPointer, RtFloat), RtVoid Free(RtPointer))");
          ::dlclose(h);
        } else {
          m = &rt.modules.emplace(path, mod).first->second;
        }
      }
    }
    if (m) {
      std::string params = sa[1];  // ConvertParameters may modify its argument
      void* data = m->convert(params.data());
      {
        // The module's RI errors are reported at the Procedural, through the ErrorHandler.
        auto onError = [&](int, int severity, const std::string& message) {
          rib::Severity sev = severity <= 0   ? rib::Severity::Info
                              : severity == 1 ? rib::Severity::Warning
                              : severity == 2 ? rib::Severity::Error
                                              : rib::Severity::Severe;
          diagnose({sev, r.loc, what + " \"" + sa[0] + "\": " + message});
        };
        rib::ScopedRiContext context(scope, &rt.decls, onError);
        m->subdivide(data, detail);
      }
      m->free(data);
    }
  } else {  // RunProgram
    std::vector<std::string> words = splitWords(sa[0]);
    std::string path;
    if (!words.empty()) {
      path = findOnSearchPath(words[0], options_.searchPath("procedural"), {}, ribDir);
      if (!path.empty() && !isExecutableFile(path)) path.clear();
      if (path.empty() && words[0].find('/') == std::string::npos) {
        const char* env = std::getenv("PATH");
        for (const std::string& d : searchDirectories(env ? env : "", {}))
          if (isExecutableFile(d + "/" + words[0])) {
            path = d + "/" + words[0];
            break;
          }
      }
    }
    if (path.empty()) {
      report(rib::Severity::Error, r,
             what + ": cannot find the program \"" + (words.empty() ? sa[0] : words[0]) +
                 "\" on the procedural search path \"" + options_.searchPath("procedural") +
                 "\" or $PATH");
    } else {
      std::string key = path;
      for (size_t k = 1; k < words.size(); ++k) key += " " + words[k];
      auto it = rt.programs.find(key);
      std::string why;
      if (it == rt.programs.end()) {
        // Pipes are close-on-exec so no other child inherits them (its EOF would never come).
        int toChild[2], fromChild[2];
        if (::pipe2(toChild, O_CLOEXEC) != 0) {
          why = std::string("pipe: ") + std::strerror(errno);
        } else if (::pipe2(fromChild, O_CLOEXEC) != 0) {
          why = std::string("pipe: ") + std::strerror(errno);
          ::close(toChild[0]);
          ::close(toChild[1]);
        } else {
          posix_spawn_file_actions_t fa;
          posix_spawn_file_actions_init(&fa);
          posix_spawn_file_actions_adddup2(&fa, toChild[0], 0);
          posix_spawn_file_actions_adddup2(&fa, fromChild[1], 1);
          std::vector<std::string> argvText = words;
          argvText[0] = path;
          std::vector<char*> argv;
          for (std::string& a : argvText) argv.push_back(a.data());
          argv.push_back(nullptr);
          pid_t pid = -1;
          int e = ::posix_spawn(&pid, path.c_str(), &fa, nullptr, argv.data(), environ);
          posix_spawn_file_actions_destroy(&fa);
          ::close(toChild[0]);
          ::close(fromChild[1]);
          if (e != 0) {
            why = std::string("cannot start: ") + std::strerror(e);
            ::close(toChild[1]);
            ::close(fromChild[0]);
          } else {
            Program p;
            p.pid = pid;
            p.in = toChild[1];
            p.out = fromChild[0];
            ::fcntl(p.in, F_SETFL, ::fcntl(p.in, F_GETFL) | O_NONBLOCK);
            it = rt.programs.emplace(key, p).first;
          }
        }
      }
      std::string rib;
      if (it != rt.programs.end()) {
        char num[64];
        std::snprintf(num, sizeof num, "%g ", double(detail));
        if (!askProgram(it->second, num + sa[1] + "\n", &rib, &why)) {
          closeProgram(it->second, true);
          rt.programs.erase(it);
        } else {
          why.clear();
        }
      }
      if (!why.empty()) {
        report(rib::Severity::Error, r, what + " \"" + sa[0] + "\": " + why);
      } else {
        rib::Reader reader(scope);
        reader.declarations() = rt.decls;
        reader.setDiagnosticHandler(diagnostics);
        reader.setArchiveSearchPath(searchDirectories(options_.searchPath("archive"), {}));
        reader.readString(rib, words[0] + " (RunProgram at " + r.loc.file + ":" +
                                   std::to_string(r.loc.line) + ")");
      }
    }
  }

  --proceduralDepth_;
  scope.closeOpenBlocks();
  rib::Request end;
  end.name = "AttributeEnd";
  end.loc = r.loc;
  request(end);
}

namespace {

// How an ended program ended, waiting briefly for it to be reapable (its stdout closes as it
// exits); reaps it.
std::string exitText(Program& p) {
  int status = 0;
  for (int k = 0; k < 400 && p.pid > 0; ++k) {
    pid_t w = ::waitpid(p.pid, &status, WNOHANG);
    if (w == p.pid) {
      p.pid = -1;
      if (WIFEXITED(status))
        return " (it exited with status " + std::to_string(WEXITSTATUS(status)) + ")";
      if (WIFSIGNALED(status))
        return " (it was killed by signal " + std::to_string(WTERMSIG(status)) + ")";
      return "";
    }
    if (w < 0 && errno != EINTR) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return "";
}

bool askProgram(Program& p, const std::string& line, std::string* rib, std::string* why) {
  // Writes and reads together (poll), so a program that answers before reading all its input
  // cannot deadlock us; SIGPIPE is blocked while writing so a program that exited only makes
  // write() fail.
  sigset_t pipeSet, oldSet;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &oldSet);
  size_t written = 0;
  const int timeoutMs = programTimeoutMs();
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  bool ok = false, done = false;
  std::string& buf = p.pending;
  size_t end = buf.find('\377');
  if (end != std::string::npos) done = ok = true;  // answered ahead of time
  while (!done) {
    pollfd fds[2];
    int nfds = 0;
    fds[nfds++] = {p.out, POLLIN, 0};
    if (written < line.size()) fds[nfds++] = {p.in, POLLOUT, 0};
    int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(
                       deadline - std::chrono::steady_clock::now())
                       .count());
    if (left <= 0) {
      *why = "no answer (\\377) within " + std::to_string(timeoutMs / 1000) +
             " s ($TESSERA_PROCEDURAL_TIMEOUT); the program was stopped";
      break;
    }
    int n = ::poll(fds, nfds_t(nfds), left);
    if (n < 0) {
      if (errno == EINTR) continue;
      *why = std::string("poll: ") + std::strerror(errno);
      break;
    }
    if (nfds > 1 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      ssize_t w = ::write(p.in, line.data() + written, line.size() - written);
      if (w > 0) {
        written += size_t(w);
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        // It stopped reading (exited?): whatever it already wrote may still be the answer.
        written = line.size();
      }
    }
    if (fds[0].revents & (POLLIN | POLLERR | POLLHUP)) {
      char chunk[65536];
      ssize_t got = ::read(p.out, chunk, sizeof chunk);
      if (got > 0) {
        size_t before = buf.size();
        buf.append(chunk, size_t(got));
        end = buf.find('\377', before);
        if (end != std::string::npos) ok = done = true;
      } else if (got == 0) {
        *why = "the program ended without answering (no \\377 after its RIB)" + exitText(p);
        break;
      } else if (errno != EINTR && errno != EAGAIN) {
        *why = std::string("read: ") + std::strerror(errno);
        break;
      }
    }
  }
  // Drop a SIGPIPE raised while it was blocked, then restore the mask.
  timespec zero{0, 0};
  siginfo_t info;
  while (sigtimedwait(&pipeSet, &info, &zero) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &oldSet, nullptr);
  if (!ok) return false;
  rib->assign(buf, 0, end);
  buf.erase(0, end + 1);
  return true;
}

}  // namespace

}  // namespace tessera::state
