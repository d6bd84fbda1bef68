// GLSL helper functions the generated code calls (tsl_*), emitted only when used, plus the
// SL run-time library of kernels/sl/*.glsl split into top-level definitions so that only the
// functions a kernel reaches are pasted into it.
#pragma once

#include <string>
#include <vector>

namespace tessera::sl {

// Appends to `out` every definition (compiler prelude or run-time library) that `code`
// reaches, transitively, in dependency order. Names already in `have` are skipped.
std::string preludeFor(const std::string& code);

// The identifiers of GLSL text, in order, with repeats (words starting with a letter or '_').
std::vector<std::string> identifiers(const std::string& code);

}  // namespace tessera::sl
