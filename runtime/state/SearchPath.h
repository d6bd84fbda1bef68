// Option "searchpath" values: ':'-separated lists where "&" stands for the previous value and
// "@" for the default (kept in the stored value: each consumer knows its defaults).
#pragma once

#include <string>
#include <vector>

namespace tessera::state {

// The new value of a search path given in a RIB: "&" elements replaced by `previous`.
std::string expandSearchPath(const std::string& value, const std::string& previous);
// The directories of a stored search path, "@" elements replaced by `defaults`.
std::vector<std::string> searchDirectories(const std::string& path,
                                           const std::vector<std::string>& defaults);

// The file `name` resolves to, "" when none exists. An absolute name is used as given.
// A relative one is tried, in order: in each directory of `storedPath` (an
// Options::searchPath() value; "@" elements are `defaults`), a relative directory first as
// given (from the current directory) and then under `ribDir`; then `name` from the current
// directory; then under `ribDir` (the directory of the RIB file that named it; may be "").
// Only regular files (or links to them) count: a directory of that name is skipped.
std::string findOnSearchPath(const std::string& name, const std::string& storedPath,
                             const std::vector<std::string>& defaults, const std::string& ribDir);

}  // namespace tessera::state
