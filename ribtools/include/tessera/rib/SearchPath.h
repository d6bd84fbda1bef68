// Option "searchpath" values: ':'-separated directory lists where "&" stands for the previous
// value and "@" for the default. The one splitter for the reader (archives), ribtool and the
// runtime (runtime/state/SearchPath.h keeps the stored-string form of the graphics state).
#pragma once

#include <string>
#include <vector>

namespace tessera::rib {

// The elements of a ':'-separated list, empty ones dropped.
std::vector<std::string> splitSearchPath(const std::string& value);

// The directories of `value` with "&" replaced by `previous` and "@" by `defaults`.
std::vector<std::string> applySearchPath(const std::vector<std::string>& previous,
                                         const std::vector<std::string>& defaults,
                                         const std::string& value);

}  // namespace tessera::rib
