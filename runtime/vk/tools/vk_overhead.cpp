// Measures the fixed costs of the compute core on the selected device: context creation,
// pipeline creation (cold and memoised), empty and tiny submits, and a 1M-point dispatch.
// Not a test (no assertions); prints numbers for performance notes.
//   tessera_vk_overhead [iterations] [kernel.comp]
// With a kernel file (one storage buffer at binding 0, no push constants, dispatched over
// 1024 workgroups): also times its GLSL compile and pipeline build.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/vk/Context.h"

using namespace tessera;
using Clock = std::chrono::steady_clock;

static double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

static const char* kSaxpy = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer Y { float y[]; };
layout(push_constant) uniform P { float a; uint n; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < n) y[i] = a * x[i] + y[i];
}
)";

int main(int argc, char** argv) {
  const int iterations = argc > 1 ? std::atoi(argv[1]) : 200;
  try {
    auto t = Clock::now();
    auto ctx = vk::Context::create({});
    std::printf("device: %s (validation %s)\n", ctx->deviceName().c_str(),
                std::getenv("TESSERA_VALIDATION") ? std::getenv("TESSERA_VALIDATION") : "off");
    std::printf("Context::create            %8.2f ms\n", msSince(t));
    ctx.reset();
    t = Clock::now();
    ctx = vk::Context::create({});
    std::printf("Context::create (again)    %8.2f ms\n", msSince(t));

    t = Clock::now();
    auto compiled = spirv::compileCompute(kSaxpy, {.name = "saxpy", .useCache = false});
    std::printf("compileCompute (no cache)  %8.2f ms\n", msSince(t));
    t = Clock::now();
    compiled = spirv::compileCompute(kSaxpy, {.name = "saxpy"});
    compiled = spirv::compileCompute(kSaxpy, {.name = "saxpy"});
    std::printf("compileCompute (cached)    %8.2f ms\n", msSince(t) / 2);
    vk::PipelineDesc desc{"saxpy", compiled.spirv, 2, 8, {}};
    t = Clock::now();
    auto pipeline = ctx->pipeline(desc);
    std::printf("pipeline (first)           %8.2f ms\n", msSince(t));
    t = Clock::now();
    for (int i = 0; i < iterations; ++i) ctx->pipeline(desc);
    std::printf("pipeline (memoised)        %8.4f ms\n", msSince(t) / iterations);

    const uint32_t n = 1 << 20;
    vk::Buffer x = ctx->createBuffer(n * 4), y = ctx->createBuffer(n * 4);
    std::vector<float> host(n, 1.0f);
    t = Clock::now();
    ctx->upload(x, host.data(), n * 4);
    std::printf("upload 4 MiB (first touch) %8.3f ms\n", msSince(t));
    t = Clock::now();
    ctx->upload(x, host.data(), n * 4);
    std::printf("upload 4 MiB (again)       %8.3f ms\n", msSince(t));
    t = Clock::now();
    ctx->download(x, host.data(), n * 4);
    std::printf("download 4 MiB             %8.3f ms\n", msSince(t));

    t = Clock::now();
    for (int i = 0; i < iterations; ++i) {
      auto cmd = ctx->begin();
      ctx->submit(*cmd);
    }
    std::printf("begin+submit (empty)       %8.4f ms\n", msSince(t) / iterations);
    t = Clock::now();
    for (int i = 0; i < iterations; ++i) {
      auto cmd = ctx->begin();
      cmd->fill(x, 0, 4, 0);
      ctx->submit(*cmd);
    }
    std::printf("begin+fill(4 B)+submit     %8.4f ms\n", msSince(t) / iterations);
    struct {
      float a;
      uint32_t n;
    } push{1.0f, 64};
    vk::BufferRange ranges[] = {x, y};
    t = Clock::now();
    for (int i = 0; i < iterations; ++i) {
      auto cmd = ctx->begin();
      cmd->dispatch(*pipeline, ranges, &push, sizeof push, 1);
      ctx->submit(*cmd);
    }
    std::printf("1-group dispatch+submit    %8.4f ms\n", msSince(t) / iterations);
    t = Clock::now();
    {
      auto cmd = ctx->begin();
      for (int i = 0; i < iterations; ++i) cmd->dispatch(*pipeline, ranges, &push, sizeof push, 1);
      ctx->submit(*cmd);
    }
    std::printf("1-group dispatch (batched) %8.4f ms each\n", msSince(t) / iterations);
    push.n = n;
    ctx->takePassTimes();
    double gpu = 0;
    t = Clock::now();
    const int big = std::max(1, iterations / 20);
    for (int i = 0; i < big; ++i) {
      auto cmd = ctx->begin();
      cmd->beginPass("saxpy");
      cmd->dispatch(*pipeline, ranges, &push, sizeof push, n / 64);
      cmd->endPass();
      ctx->submit(*cmd);
    }
    const double wall = msSince(t) / big;
    for (auto& p : ctx->takePassTimes()) gpu += p.ms;
    std::printf("1M-point saxpy submit      %8.3f ms wall, %.3f ms GPU timestamps (%.1f Mpts/s)\n",
                wall, gpu / big, n / (gpu / big) / 1e3);
    auto stats = ctx->memoryStats();
    std::printf("memory: %zu bytes in %zu buffers, %zu device bytes in %zu blocks\n",
                stats.currentBytes, stats.buffers, stats.deviceBytes, stats.blocks);
    if (argc > 2) {
      std::ifstream in(argv[2]);
      if (!in) throw std::runtime_error(std::string("cannot read ") + argv[2]);
      std::stringstream text;
      text << in.rdbuf();
      t = Clock::now();
      auto k = spirv::compileCompute(text.str(), {.name = argv[2], .useCache = false});
      if (!k.ok) throw std::runtime_error(k.log);
      std::printf("%s: compile+opt %8.2f ms (%zu words)\n", argv[2], msSince(t), k.spirv.size());
      t = Clock::now();
      auto unopt = spirv::compileCompute(text.str(), {.optimize = false, .useCache = false});
      std::printf("%s: compile -O0 %8.2f ms (%zu words)\n", argv[2], msSince(t),
                  unopt.spirv.size());
      t = Clock::now();
      const bool o0 = std::getenv("TESSERA_OVERHEAD_O0") && *std::getenv("TESSERA_OVERHEAD_O0");
      auto kp = ctx->pipeline({"kernel", o0 ? unopt.spirv : k.spirv, 1, 0, {}});
      if (o0) std::printf("(pipeline from the -O0 SPIR-V)\n");
      std::printf("%s: pipeline    %8.2f ms\n", argv[2], msSince(t));
      vk::Buffer out = ctx->createBuffer(size_t(1024) * 256 * 16);
      vk::BufferRange r[] = {out};
      for (int rep = 0; rep < 2; ++rep) {
        t = Clock::now();
        auto cmd = ctx->begin();
        cmd->dispatch(*kp, r, nullptr, 0, 1024);
        ctx->submit(*cmd);
        std::printf("%s: dispatch %d  %8.2f ms (262144 invocations)\n", argv[2], rep, msSince(t));
      }
    }
    std::printf("validation messages: %zu\n", ctx->validationMessages());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
