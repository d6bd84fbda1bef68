// GLSL compute source -> SPIR-V through glslang (in process), with an on-disk cache keyed by
// a hash of the source and options. Used by tslc (offline) and the runtime (group linking).
//
// API CONTRACT (docs/ARCHITECTURE.md): other modules code against this header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::spirv {

struct GlslOptions {
  std::string name = "kernel";  // shown in error messages ("name:line: error: ...")
  bool optimize = true;         // run spirv-opt performance passes
  // Without `optimize`: a short spirv-opt list (inline, private globals to locals, SSA, dead
  // code). lavapipe builds the pipeline of such a module 2-3x faster (shading groups: 50-60
  // ms -> about 20 ms) for a fraction of the performance list's compile time.
  bool quickOptimize = false;
  bool useCache = true;  // cache directory: see cacheDirectory()
};

struct GlslResult {
  bool ok = false;
  std::vector<uint32_t> spirv;
  std::string log;  // glslang info log (errors reference lines of the GLSL source)
  bool fromCache = false;
};

// Target: Vulkan 1.1 / SPIR-V 1.3 (lavapipe on Debian 12 supports it).
GlslResult compileCompute(const std::string& glslSource, const GlslOptions& options = {});

// Runs the SPIR-V validator (libSPIRV-Tools). Returns empty string when valid.
std::string validate(const std::vector<uint32_t>& spirv);

// $TESSERA_CACHE_DIR, else $XDG_CACHE_HOME/tessera, else $HOME/.cache/tessera.
std::string cacheDirectory();

// 64-bit FNV-1a, used for cache keys everywhere.
uint64_t hash64(const void* data, size_t bytes, uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace tessera::spirv
