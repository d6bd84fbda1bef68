#include "runtime/state/SearchPath.h"

#include <sys/stat.h>

#include "runtime/state/GraphicsState.h"
#include "tessera/rib/SearchPath.h"

namespace tessera::state {
namespace {

bool isRegularFile(const std::string& p) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string joinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace

std::string expandSearchPath(const std::string& value, const std::string& previous) {
  std::string out;
  for (const std::string& e : rib::splitSearchPath(value)) {
    const std::string& part = e == "&" ? previous : e;
    if (part.empty()) continue;
    if (!out.empty()) out += ':';
    out += part;
  }
  return out.empty() ? "@" : out;
}

std::vector<std::string> searchDirectories(const std::string& path,
                                           const std::vector<std::string>& defaults) {
  std::vector<std::string> out;
  for (const std::string& e : rib::splitSearchPath(path.empty() ? "@" : path)) {
    if (e == "@")
      out.insert(out.end(), defaults.begin(), defaults.end());
    else
      out.push_back(e);
  }
  return out;
}

std::string findOnSearchPath(const std::string& name, const std::string& storedPath,
                             const std::vector<std::string>& defaults, const std::string& ribDir) {
  if (name.empty()) return {};
  if (name[0] == '/') return isRegularFile(name) ? name : std::string();
  for (const std::string& d : searchDirectories(storedPath, defaults)) {
    std::string p = joinPath(d, name);
    if (isRegularFile(p)) return p;
    if (d[0] != '/' && !ribDir.empty()) {
      p = joinPath(joinPath(ribDir, d), name);
      if (isRegularFile(p)) return p;
    }
  }
  if (isRegularFile(name)) return name;
  if (!ribDir.empty() && isRegularFile(joinPath(ribDir, name))) return joinPath(ribDir, name);
  return {};
}

std::string Options::searchPath(const std::string& kind) const {
  auto it = searchPaths.find(kind);
  return it == searchPaths.end() ? "@" : it->second;
}

// ErrorHandler policy (RISpec RiErrorIgnore / RiErrorPrint / RiErrorAbort).
void GraphicsState::diagnose(const rib::Diagnostic& d) {
  bool isError = d.severity == rib::Severity::Error || d.severity == rib::Severity::Severe;
  if (isError) ++errors_;
  if (errorMode_ == ErrorMode::Ignore) return;
  if (diagnostics_) diagnostics_(d);
  if (isError && errorMode_ == ErrorMode::Abort && !aborted_) {
    aborted_ = true;
    if (abortHandler_) abortHandler_();
  }
}

}  // namespace tessera::state
