// Compile times of the seed shaders (issue 3): for every .sl of a directory, SL -> GLSL
// (preprocess, parse, check, code generation), GLSL -> SPIR-V (glslang, no cache) and the
// creation of a Vulkan compute pipeline from the standalone SPIR-V (a cold VkPipelineCache in
// a temporary directory) and its first dispatch (where lavapipe compiles to machine code), each
// the median of N runs. Driven by bench/compile_times.sh.
//
//   tessera_bench_compile_times [-n runs] DIR
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "compiler/shade/ShadingBindings.h"
#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/vk/Context.h"
#include "tessera/shading_abi.h"
#include "tessera/sl/Shader.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-n" && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else
      dir = a;
  }
  if (dir.empty()) {
    std::fprintf(stderr, "usage: tessera_bench_compile_times [-n runs] DIR\n");
    return 2;
  }
  if (!fs::is_directory(dir)) {
    std::printf("compile times: %s is absent, skipped\n", dir.c_str());
    return 0;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".sl") files.push_back(e.path());
  std::sort(files.begin(), files.end());

  // A cold pipeline cache: a fresh directory, removed at the end.
  fs::path cacheDir =
      fs::temp_directory_path() / ("tessera-compile-times-" + std::to_string(::getpid()));
  fs::create_directories(cacheDir);
  tessera::vk::ContextOptions co;
  co.pipelineCacheDir = cacheDir.string();
  std::unique_ptr<tessera::vk::Context> ctx = tessera::vk::Context::create(co);
  std::printf(
      "device: %s; median of %d runs; GLSL->SPIR-V without the SPIR-V cache, pipelines "
      "with a cold VkPipelineCache\n",
      ctx->deviceName().c_str(), runs);
  {
    // glslang builds its built-in symbol tables once per process: measured on its own, so the
    // first shader of the list is not charged for it.
    tessera::spirv::GlslOptions go;
    go.useCache = false;
    go.optimize = false;
    auto t0 = Clock::now();
    tessera::spirv::compileCompute("#version 450\nlayout(local_size_x = 1) in;\nvoid main() {}\n",
                                   go);
    std::printf("glslang start-up (once per process): %.1f ms\n", msSince(t0));
  }
  std::printf("%-22s %10s %12s %12s %12s %12s\n", "shader", "SL->GLSL", "GLSL->SPIR-V",
              "SL->SPIR-V", "pipeline", "1st dispatch");
  int failures = 0;
  for (const fs::path& f : files) {
    std::vector<double> front, glslang, pipe, firstDispatch;
    std::vector<uint32_t> spirv;
    std::string error;
    for (int r = 0; r < runs && error.empty(); ++r) {
      tessera::sl::CompileOptions o;
      o.includeDirs = {dir};
      o.buildSpirv = false;
      std::vector<tessera::sl::Diagnostic> diags;
      auto t0 = Clock::now();
      auto s = tessera::sl::compileFile(f.string(), o, diags);
      front.push_back(msSince(t0));
      if (!s) {
        error = tessera::sl::formatDiagnostics(diags);
        break;
      }
      tessera::spirv::GlslOptions go;
      go.name = f.filename().string();
      go.useCache = false;
      go.optimize = o.optimizeSpirv;  // off, as the renderer's group kernels: the short
      go.quickOptimize = true;        // spirv-opt list (GlslOptions::quickOptimize)
      t0 = Clock::now();
      tessera::spirv::GlslResult g = tessera::spirv::compileCompute(s->glslModule, go);
      glslang.push_back(msSince(t0));
      if (!g.ok) {
        error = g.log;
        break;
      }
      spirv = g.spirv;
    }
    // Pipelines are memoised by SPIR-V hash and kept in the VkPipelineCache: each run gets a
    // context of its own on a fresh cache directory.
    for (int r = 0; r < runs && error.empty(); ++r) {
      fs::path d = cacheDir / std::to_string(r) / f.stem();
      fs::create_directories(d);
      tessera::vk::ContextOptions c1;
      c1.pipelineCacheDir = d.string();
      std::unique_ptr<tessera::vk::Context> c = tessera::vk::Context::create(c1);
      tessera::vk::PipelineDesc pd =
          tessera::sl::shadingGroupPipeline(f.filename().string(), spirv);
      auto t0 = Clock::now();
      try {
        std::shared_ptr<tessera::vk::Pipeline> p = c->pipeline(pd);
        pipe.push_back(msSince(t0));
        // lavapipe compiles the shader to machine code at its first dispatch: one workgroup
        // of an empty batch (numGrids = 0 returns at once) measures that.
        std::vector<tessera::vk::Buffer> bufs;
        for (uint32_t b = 0; b < TSL_SHADE_BINDINGS; ++b)
          bufs.push_back(c->createBuffer(256, "compile_times"));
        std::vector<tessera::vk::BufferRange> ranges(bufs.begin(), bufs.end());
        tessera::abi::TslShadePush push{};
        t0 = Clock::now();
        auto cl = c->begin();
        cl->dispatch(*p, ranges, &push, sizeof push, 1);
        c->submit(*cl);
        firstDispatch.push_back(msSince(t0));
      } catch (const std::exception& e) {
        error = e.what();
        break;
      }
    }
    std::string name = f.filename().string();
    if (!error.empty()) {
      ++failures;
      std::printf("%-22s failed: %s\n", name.c_str(), error.substr(0, 200).c_str());
      continue;
    }
    double total = median(front) + median(glslang);
    std::printf("%-22s %8.1f ms %9.1f ms %9.1f ms %9.1f ms %9.1f ms", name.c_str(), median(front),
                median(glslang), total, median(pipe), median(firstDispatch));
    if (name == "uberlight.sl")
      std::printf("   target: SL->SPIR-V < 200 ms: %s", total < 200 ? "met" : "NOT met");
    std::printf("\n");
  }
  std::error_code ec;
  fs::remove_all(cacheDir, ec);
  return failures ? 1 : 0;
}
