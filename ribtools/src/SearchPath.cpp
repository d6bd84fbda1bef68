#include "tessera/rib/SearchPath.h"

namespace tessera::rib {

std::vector<std::string> splitSearchPath(const std::string& value) {
  std::vector<std::string> out;
  size_t s = 0;
  while (s <= value.size()) {
    size_t e = value.find(':', s);
    if (e == std::string::npos) e = value.size();
    if (e > s) out.push_back(value.substr(s, e - s));
    s = e + 1;
  }
  return out;
}

std::vector<std::string> applySearchPath(const std::vector<std::string>& previous,
                                         const std::vector<std::string>& defaults,
                                         const std::string& value) {
  std::vector<std::string> out;
  for (const std::string& d : splitSearchPath(value)) {
    if (d == "&")
      out.insert(out.end(), previous.begin(), previous.end());
    else if (d == "@")
      out.insert(out.end(), defaults.begin(), defaults.end());
    else
      out.push_back(d);
  }
  return out;
}

}  // namespace tessera::rib
