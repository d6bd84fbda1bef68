// Tests of the Vulkan compute core on whatever device is selected (lavapipe in CI), with the
// validation layer on: each GpuTest fails if the layer reports anything.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>
#include <thread>

#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/vk/Context.h"
#include "runtime/vk/HostReserve.h"
#include "runtime/vk/HostVector.h"
#include "runtime/vk/testing/GpuTest.h"

namespace tessera::vk {
namespace {

using testing::download;
using testing::GpuTest;
using testing::Groups;
using testing::runCompute;
using testing::upload;
namespace fs = std::filesystem;

const char* kSaxpy = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer Y { float y[]; };
layout(push_constant) uniform P { float a; uint n; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < n) y[i] = a * x[i] + y[i];
}
)";

std::vector<uint8_t> randomBytes(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(rng());
  return v;
}

TEST_F(GpuTest, DeviceIsReported) {
  EXPECT_FALSE(ctx().deviceName().empty());
  EXPECT_GE(ctx().subgroupSize(), 1u);
  EXPECT_GT(ctx().storageBufferOffsetAlignment(), 0u);
  EXPECT_GE(ctx().maxWorkGroupCount(0), 65535u);
}

TEST_F(GpuTest, FeaturesTheHiderNeedsAreReportedAndWork) {
  // Every device Tessera runs on (lavapipe here) has them; the hider refuses devices without.
  ASSERT_TRUE(ctx().hasInt64Atomics());
  ASSERT_TRUE(ctx().hasSubgroupArithmetic());
  // And they really are enabled: a kernel using both builds and computes.
  const char* src = R"(#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_KHR_shader_subgroup_arithmetic : require
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer B { uint64_t m[]; };
void main() {
  uint k = gl_LocalInvocationID.x;
  uint s = subgroupAdd(1u);  // the subgroup size
  atomicMin(m[0], (uint64_t(100u - k) << 32) | uint64_t(s));
}
)";
  vk::Buffer b = ctx().createBuffer(8, "int64");
  const uint64_t init = ~uint64_t(0);
  ctx().upload(b, &init, 8);
  vk::PipelineDesc pd;
  pd.name = "int64";
  spirv::GlslOptions go;
  go.useCache = false;
  spirv::GlslResult r = spirv::compileCompute(src, go);
  ASSERT_TRUE(r.ok) << r.log;
  pd.spirv = r.spirv;
  pd.numBuffers = 1;
  auto p = ctx().pipeline(pd);
  auto cl = ctx().begin();
  vk::BufferRange br[] = {b};
  cl->dispatch(*p, br, nullptr, 0, 1);
  ctx().submit(*cl);
  uint64_t got = 0;
  ctx().download(b, &got, 8);
  EXPECT_EQ(got >> 32, 100u - 63u);
  EXPECT_EQ(uint32_t(got), ctx().subgroupSize());
}

TEST_F(GpuTest, UploadDownloadRoundTripSizesAndOffsets) {
  for (size_t size : {size_t(1), size_t(3), size_t(4), size_t(255), size_t(4096),
                      size_t(1 << 20) + 7, size_t(40) << 20}) {
    auto data = randomBytes(size, static_cast<uint32_t>(size));
    Buffer b = ctx().createBuffer(size + 64, "roundtrip");
    for (size_t offset : {size_t(0), size_t(1), size_t(17), size_t(64)}) {
      ctx().upload(b, data.data(), size, offset);
      std::vector<uint8_t> back(size);
      ctx().download(b, back.data(), size, offset);
      ASSERT_EQ(back, data) << "size " << size << " offset " << offset;
    }
  }
}

TEST_F(GpuTest, TransfersOutsideTheBufferAreErrors) {
  Buffer b = ctx().createBuffer(16);
  uint8_t bytes[32] = {};
  EXPECT_THROW(ctx().upload(b, bytes, 17), Error);
  EXPECT_THROW(ctx().upload(b, bytes, 8, 9), Error);
  EXPECT_THROW(ctx().download(b, bytes, 1, 16), Error);
  Buffer empty;
  EXPECT_THROW(ctx().upload(empty, bytes, 1), Error);
}

TEST_F(GpuTest, SubAllocatorReusesFreedRangesAndTracksPeak) {
  const MemoryStats before = ctx().memoryStats();
  std::vector<Buffer> buffers;
  for (int i = 0; i < 64; ++i) buffers.push_back(ctx().createBuffer(100000));
  const MemoryStats during = ctx().memoryStats();
  EXPECT_GE(during.currentBytes - before.currentBytes, 64u * 100000u);
  EXPECT_EQ(during.buffers - before.buffers, 64u);
  EXPECT_LT(during.blocks - before.blocks, 4u) << "64 small buffers must share blocks";
  EXPECT_GE(during.peakBytes, during.currentBytes);
  buffers.clear();
  const MemoryStats after = ctx().memoryStats();
  EXPECT_EQ(after.currentBytes, before.currentBytes);
  EXPECT_EQ(after.peakBytes, during.peakBytes) << "the peak stays";
  // Same again: freed ranges are reused, so device memory does not grow.
  for (int i = 0; i < 64; ++i) buffers.push_back(ctx().createBuffer(100000));
  EXPECT_LE(ctx().memoryStats().deviceBytes, during.deviceBytes);
  // Each buffer keeps its own contents.
  for (size_t i = 0; i < buffers.size(); ++i) {
    std::vector<uint32_t> v(100000 / 4, static_cast<uint32_t>(i * 2654435761u));
    ctx().upload(buffers[i], v.data(), v.size() * 4);
  }
  for (size_t i = 0; i < buffers.size(); ++i) {
    std::vector<uint32_t> v(100000 / 4);
    ctx().download(buffers[i], v.data(), v.size() * 4);
    ASSERT_EQ(v.front(), static_cast<uint32_t>(i * 2654435761u));
    ASSERT_EQ(v.back(), static_cast<uint32_t>(i * 2654435761u));
  }
  buffers.clear();
  // A large buffer gets a block of its own size, kept when freed: later buffers that fit are
  // sub-allocated from it (memory already touched is cheaper than fresh memory).
  {
    Buffer big = ctx().createBuffer(200u << 20);
    // (Not before.deviceBytes + 200 MiB: empty blocks kept from earlier tests in this process
    // are released for a request none of them fits.)
    EXPECT_GE(ctx().memoryStats().deviceBytes, before.currentBytes + (200u << 20));
  }
  const size_t kept = ctx().memoryStats().deviceBytes;
  EXPECT_GE(ctx().memoryStats().largestFreeBytes, size_t(200u) << 20) << "the kept block is free";
  {
    Buffer a = ctx().createBuffer(120u << 20), b = ctx().createBuffer(70u << 20);
    EXPECT_EQ(ctx().memoryStats().deviceBytes, kept) << "both fit the kept block";
    std::vector<uint32_t> v(16, 7u), w(16, 0u);
    ctx().upload(b, v.data(), 64, (70u << 20) - 64);
    ctx().download(b, w.data(), 64, (70u << 20) - 64);
    EXPECT_EQ(w, v);
  }
  // A request larger than every empty block releases them first: memory stays bounded by
  // the live buffers and the blocks kept for reuse.
  {
    Buffer bigger = ctx().createBuffer(300u << 20);
    EXPECT_LT(ctx().memoryStats().deviceBytes, kept + (300u << 20));
  }
  // Reused memory: a free range counts up to where earlier buffers reached in its block (the
  // block of the 300 MiB buffer is its own size: all of it was occupied).
  EXPECT_GE(ctx().memoryStats().largestReusedFreeBytes, size_t(300u) << 20);
  EXPECT_LE(ctx().memoryStats().largestReusedFreeBytes, ctx().memoryStats().largestFreeBytes);
  {
    // With the large block occupied, the largest free range is the never-used tail of a
    // standard block (64 MiB, of which small buffers used the start): not reused memory.
    Buffer big = ctx().createBuffer(300u << 20);
    Buffer small = ctx().createBuffer(3u << 20);
    const MemoryStats s = ctx().memoryStats();
    EXPECT_GE(s.largestFreeBytes, size_t(56u) << 20);
    EXPECT_LT(s.largestReusedFreeBytes, s.largestFreeBytes);
  }
}

TEST_F(GpuTest, SaxpyOneMillionMatchesCpu) {
  const uint32_t n = 1 << 20;
  std::vector<float> x(n), y(n);
  for (uint32_t i = 0; i < n; ++i) {
    x[i] = std::sin(float(i) * 0.001f);
    y[i] = float(i % 1000) * 0.5f;
  }
  Buffer bx = upload(x, "x"), by = upload(y, "y");
  struct {
    float a;
    uint32_t n;
  } push{2.5f, n};
  runCompute(kSaxpy, {bx, by}, push, {(n + 63) / 64}, "saxpy");
  auto result = download<float>(by);
  ASSERT_EQ(result.size(), n);
  for (uint32_t i = 0; i < n; ++i) ASSERT_FLOAT_EQ(result[i], 2.5f * x[i] + y[i]) << i;
}

TEST_F(GpuTest, PushConstantsReachTheShader) {
  const char* src = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer O { uint o[]; };
layout(push_constant) uniform P { uint a; float b; int c; uint d[29]; };
void main() { o[0] = a; o[1] = floatBitsToUint(b); o[2] = uint(c); o[3] = d[28]; }
)";
  struct {
    uint32_t a;
    float b;
    int32_t c;
    uint32_t d[29];
  } push{};
  static_assert(sizeof(push) == 128);
  push.a = 0xdeadbeef;
  push.b = -1.5f;
  push.c = -7;
  push.d[28] = 12345;
  Buffer out = ctx().createBuffer(16);
  runCompute(src, {out}, push, {1}, "push");
  auto r = download<uint32_t>(out);
  EXPECT_EQ(r[0], 0xdeadbeefu);
  float b;
  std::memcpy(&b, &r[1], 4);
  EXPECT_EQ(b, -1.5f);
  EXPECT_EQ(int32_t(r[2]), -7);
  EXPECT_EQ(r[3], 12345u);
}

TEST_F(GpuTest, DependentDispatchesWithBarrier) {
  // Pass 1 writes a[i] = i*i; pass 2 computes b[i] = a[n-1-i] + a[(i+1)%n], reading values
  // written by other workgroups, which needs the barrier.
  const char* square = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer A { uint a[]; };
layout(push_constant) uniform P { uint n; };
void main() { uint i = gl_GlobalInvocationID.x; if (i < n) a[i] = i * i; }
)";
  const char* gather = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer A { uint a[]; };
layout(std430, binding = 1) writeonly buffer B { uint b[]; };
layout(push_constant) uniform P { uint n; };
void main() { uint i = gl_GlobalInvocationID.x; if (i < n) b[i] = a[n - 1 - i] + a[(i + 1) % n]; }
)";
  const uint32_t n = 100000;
  Buffer a = ctx().createBuffer(n * 4, "a"), b = ctx().createBuffer(n * 4, "b");
  auto p1 = testing::computePipeline(square, 1, 4, "square");
  auto p2 = testing::computePipeline(gather, 2, 4, "gather");
  auto cmd = ctx().begin();
  cmd->fill(a, 0, n * 4, 0xffffffffu);
  cmd->barrier();
  BufferRange r1[] = {a};
  cmd->dispatch(*p1, r1, &n, 4, (n + 63) / 64);
  cmd->barrier();
  BufferRange r2[] = {a, b};
  cmd->dispatch(*p2, r2, &n, 4, (n + 63) / 64);
  ctx().submit(*cmd);
  auto out = download<uint32_t>(b);
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t j = n - 1 - i, k = (i + 1) % n;
    ASSERT_EQ(out[i], j * j + k * k) << i;
  }
}

TEST_F(GpuTest, FillAndCopy) {
  Buffer a = ctx().createBuffer(4096), b = ctx().createBuffer(4096);
  auto cmd = ctx().begin();
  cmd->fill(a, 0, 4096, 0x01020304u);
  cmd->fill(b, 0, 4096, 0);
  cmd->barrier();
  cmd->fill(a, 1024, 512, 0xabcdef01u);
  cmd->barrier();
  cmd->copy(a, 1000, b, 2000, 600);
  ctx().submit(*cmd);
  auto va = download<uint32_t>(a), vb = download<uint32_t>(b);
  for (size_t i = 0; i < 1024; ++i) {
    uint32_t expectA = (i >= 256 && i < 384) ? 0xabcdef01u : 0x01020304u;
    ASSERT_EQ(va[i], expectA) << i;
    uint32_t expectB = (i >= 500 && i < 650) ? va[i - 250] : 0u;
    ASSERT_EQ(vb[i], expectB) << i;
  }
  auto bad = ctx().begin();
  EXPECT_THROW(bad->fill(a, 2, 8, 0), Error);
  EXPECT_THROW(bad->fill(a, 4090, 8, 0), Error);
  EXPECT_THROW(bad->copy(a, 0, b, 4000, 100), Error);
}

TEST_F(GpuTest, CommandListCanBeSubmittedAgain) {
  Buffer a = ctx().createBuffer(64);
  auto cmd = ctx().begin();
  cmd->fill(a, 0, 64, 7);
  ctx().submit(*cmd);
  EXPECT_EQ(download<uint32_t>(a)[15], 7u);
  cmd->fill(a, 0, 64, 9);
  ctx().submit(*cmd);
  EXPECT_EQ(download<uint32_t>(a)[15], 9u);
  ctx().submit(*cmd);  // empty: nothing to run
}

TEST_F(GpuTest, TimestampsPerPass) {
  if (!ctx().hasTimestamps()) GTEST_SKIP() << "device has no timestamps";
  ctx().takePassTimes();
  const uint32_t n = 1 << 20;
  Buffer x = ctx().createBuffer(n * 4), y = ctx().createBuffer(n * 4);
  auto p = testing::computePipeline(kSaxpy, 2, 8, "saxpy");
  struct {
    float a;
    uint32_t n;
  } push{1.0f, n};
  auto cmd = ctx().begin();
  cmd->beginPass("clear");
  cmd->fill(x, 0, n * 4, 0);
  cmd->fill(y, 0, n * 4, 0);
  cmd->endPass();
  cmd->barrier();
  cmd->beginPass("outer");
  cmd->beginPass("saxpy");
  BufferRange r[] = {x, y};
  cmd->dispatch(*p, r, &push, sizeof push, n / 64);
  cmd->endPass();
  cmd->endPass();
  ctx().submit(*cmd);
  auto times = ctx().takePassTimes();
  ASSERT_EQ(times.size(), 3u);
  EXPECT_EQ(times[0].name, "clear");
  EXPECT_EQ(times[1].name, "outer");
  EXPECT_EQ(times[2].name, "saxpy");
  for (auto& t : times) {
    EXPECT_GE(t.ms, 0.0) << t.name;
    EXPECT_LT(t.ms, 60000.0) << t.name;
  }
  EXPECT_GE(times[1].ms, times[2].ms) << "the outer pass contains the inner one";
  EXPECT_GT(times[2].ms, 0.0) << "a 1M-point dispatch takes measurable time";
  EXPECT_TRUE(ctx().takePassTimes().empty()) << "taken once";
  // More passes than one query pool holds.
  auto many = ctx().begin();
  for (int i = 0; i < 300; ++i) {
    many->beginPass("p" + std::to_string(i));
    many->fill(x, 0, 64, uint32_t(i));
    many->endPass();
    many->barrier();  // the fills write the same bytes
  }
  ctx().submit(*many);
  auto t2 = ctx().takePassTimes();
  ASSERT_EQ(t2.size(), 300u);
  EXPECT_EQ(t2[299].name, "p299");
}

TEST_F(GpuTest, DispatchArgumentErrorsAreClear) {
  auto p = testing::computePipeline(kSaxpy, 2, 8, "saxpy");
  Buffer x = ctx().createBuffer(256), y = ctx().createBuffer(256);
  auto cmd = ctx().begin();
  BufferRange one[] = {x};
  uint8_t push[8] = {};
  try {
    cmd->dispatch(*p, one, push, 8, 1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("saxpy"), std::string::npos) << e.what();
  }
  BufferRange two[] = {x, y};
  EXPECT_THROW(cmd->dispatch(*p, two, push, 16, 1), Error);  // too many push bytes
  BufferRange misaligned[] = {BufferRange(x, 4, 16), y};
  EXPECT_THROW(cmd->dispatch(*p, misaligned, push, 8, 1), Error);
  BufferRange outside[] = {BufferRange(x, 0, 512), y};
  EXPECT_THROW(cmd->dispatch(*p, outside, push, 8, 1), Error);
  EXPECT_THROW(cmd->dispatch(*p, two, push, 8, ctx().maxWorkGroupCount(0) + 1), Error);
}

TEST_F(GpuTest, PipelinesAreMemoised) {
  auto a = testing::computePipeline(kSaxpy, 2, 8, "saxpy");
  const auto before = ctx().pipelineStats();
  auto b = testing::computePipeline(kSaxpy, 2, 8, "saxpy-again");
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(ctx().pipelineStats().memoHits, before.memoHits + 1);
  EXPECT_EQ(ctx().pipelineStats().created, before.created);
}

TEST_F(GpuTest, BadSpirvIsAnErrorNotACrash) {
  PipelineDesc desc;
  desc.name = "garbage";
  desc.spirv = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(ctx().pipeline(desc), Error);
  desc.spirv.clear();
  EXPECT_THROW(ctx().pipeline(desc), Error);
  auto good = spirv::compileCompute(kSaxpy);
  ASSERT_TRUE(good.ok);
  desc.spirv = good.spirv;
  desc.numBuffers = 2;
  desc.pushConstantBytes = 200;
  EXPECT_THROW(ctx().pipeline(desc), Error);
}

// ---- Contexts of their own (not the shared one) ----

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "tessera-vk-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string path;
};

// Options of a context of its own: validation on, its pipeline cache in `dir`.
ContextOptions validatedOptions(const TempDir& dir) {
  ContextOptions options;
  options.validation = true;
  options.pipelineCacheDir = dir.path;
  return options;
}

TEST(ContextCreate, UnknownDeviceIsAClearError) {
  ContextOptions options;
  options.device = "no-such-gpu-xyz";
  options.pipelineCacheDir = TempDir().path;
  try {
    Context::create(options);
    FAIL() << "expected vk::Error";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("no-such-gpu-xyz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("available devices"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0: "), std::string::npos) << msg;
  }
  options.device = "99";
  EXPECT_THROW(Context::create(options), Error);
}

TEST(ContextCreate, SelectByIndexAndName) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  options.device = "0";
  auto first = Context::create(options);
  std::string name = first->deviceName();
  first.reset();
  options.device = name.substr(0, 4);  // a substring, in another case
  for (char& c : options.device) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto byName = Context::create(options);
  EXPECT_EQ(byName->deviceName().substr(0, 4), name.substr(0, 4));
  EXPECT_EQ(byName->validationMessages(), 0u);
}

// A request that fits memory an earlier buffer occupied goes there before a block's never-used
// tail: fresh memory is pages the process touches for the first time, and the hider's
// buffers at resolve() otherwise landed beside the frame's freed point batches. (Own context:
// the shared one's blocks depend on the tests before.)
TEST(ContextCreate, AllocationsPreferMemoryUsedBefore) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  auto ctx = Context::create(options);
  Buffer small = ctx->createBuffer(1u << 20);     // a standard block (64 MiB), its tail unused
  { Buffer big = ctx->createBuffer(70u << 20); }  // a block of its own, then empty (kept)
  EXPECT_EQ(ctx->memoryStats().blocks, 2u);
  EXPECT_EQ(ctx->memoryStats().largestReusedFreeBytes, size_t(70u) << 20);
  // In the emptied block, though the standard block's tail comes first: 62 MiB of the used
  // range left (the tail would have left all 70).
  Buffer rects = ctx->createBuffer(8u << 20);
  EXPECT_EQ(ctx->memoryStats().largestReusedFreeBytes, size_t(62u) << 20);
  Buffer keys = ctx->createBuffer(24u << 20);
  EXPECT_EQ(ctx->memoryStats().largestReusedFreeBytes, size_t(38u) << 20);
  // What no used range holds goes to a tail (the standard block's), not to a new block.
  Buffer tail = ctx->createBuffer(50u << 20);
  EXPECT_EQ(ctx->memoryStats().blocks, 2u);
  EXPECT_EQ(ctx->memoryStats().largestReusedFreeBytes, size_t(38u) << 20);
  EXPECT_EQ(ctx->validationMessages(), 0u);
}

// The host reserve touches its memory 2 MiB at a time until stopped, and hands it over once.
TEST(HostReserve, TouchesUntilStoppedAndHandsItsMemoryOverOnce) {
  HostReserve r;  // its own, not the process's
  int asked = 0;
  EXPECT_EQ(r.touch(5u << 20, [&] { return asked++ == 2; }), size_t(4) << 20);  // 2 steps
  EXPECT_EQ(r.touchedBytes(), size_t(4) << 20);
  EXPECT_EQ(r.touch(5u << 20, [] { return false; }), size_t(6) << 20);  // rounded to 2 MiB
  EXPECT_EQ(r.take(8u << 20), nullptr) << "larger than the reserve";
  void* p = r.take(4u << 20);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % (2u << 20), 0u);
  std::vector<unsigned char> resident((4u << 20) / 4096);
  ASSERT_EQ(mincore(p, 4u << 20, resident.data()), 0);
  for (size_t i = 0; i < resident.size(); ++i) ASSERT_TRUE(resident[i] & 1) << "page " << i;
  EXPECT_EQ(r.take(1), nullptr) << "handed over once";
  EXPECT_FALSE(r.holds(1));
  EXPECT_EQ(r.touchedBytes(), 0u);
  HostReserve::release(p, 4u << 20);
  EXPECT_EQ(r.touch(1u << 20, [] { return false; }), size_t(2) << 20) << "a new reserve";
  EXPECT_TRUE(r.holds(2u << 20));
}

// On a CPU device the first block of its own (a request over kOwnBlockRequestBytes) is made
// of the process's host reserve: its pages are resident before anything writes the buffer,
// and it works as device memory.
TEST(ContextCreate, ACpuDeviceMakesItsFirstLargeBlockOfTheHostReserve) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  auto ctx = Context::create(options);
  if (!ctx->isSoftware()) GTEST_SKIP() << "device memory is not process memory here";
  HostReserve& reserve = HostReserve::global();
  reserve.discard();
  const size_t bytes = size_t(40) << 20;
  static_assert(size_t(40) << 20 > Context::kOwnBlockRequestBytes);
  ASSERT_EQ(reserve.touch(bytes, [] { return false; }), bytes);
  Buffer small = ctx->createBuffer(1u << 20);  // a standard block: not the reserve
  EXPECT_EQ(reserve.touchedBytes(), bytes);
  // (It would fit the standard block's fresh tail: the touched reserve goes first.)
  Buffer big = ctx->createBuffer(bytes);
  EXPECT_EQ(reserve.touchedBytes(), 0u) << "taken";
  EXPECT_EQ(ctx->memoryStats().blocks, 2u);
  auto* p = static_cast<unsigned char*>(ctx->map(big));
  ASSERT_NE(p, nullptr);
  std::vector<unsigned char> resident(bytes / 4096);
  ASSERT_EQ(mincore(p, bytes, resident.data()), 0);
  size_t pages = 0;
  for (unsigned char r : resident) pages += r & 1;
  EXPECT_EQ(pages, resident.size());
  auto cmd = ctx->begin();
  cmd->fill(big, 0, bytes, 0x01020304u);
  ctx->submit(*cmd);
  std::vector<uint32_t> back(bytes / 4);
  ctx->download(big, back.data(), bytes);
  for (size_t i = 0; i < back.size(); i += 4099) ASSERT_EQ(back[i], 0x01020304u) << i;
  EXPECT_EQ(back.back(), 0x01020304u);
  EXPECT_EQ(ctx->validationMessages(), 0u);
}

TEST(ContextCreate, PipelineCacheFileIsWrittenAndReused) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  auto compiled = spirv::compileCompute(kSaxpy, {.useCache = false});
  ASSERT_TRUE(compiled.ok) << compiled.log;
  PipelineDesc desc{"saxpy", compiled.spirv, 2, 8, {}};
  std::string path;
  {
    auto ctx = Context::create(options);
    path = ctx->pipelineCachePath();
    EXPECT_EQ(path.rfind(dir.path, 0), 0u) << path;
    EXPECT_EQ(ctx->pipelineStats().cacheFileBytesLoaded, 0u);
    ctx->pipeline(desc);
    EXPECT_EQ(ctx->pipelineStats().created, 1u);
    EXPECT_EQ(ctx->validationMessages(), 0u);
  }  // saved here
  ASSERT_TRUE(fs::exists(path));
  const auto size = fs::file_size(path);
  EXPECT_GE(size, 32u) << "at least Vulkan's cache header (lavapipe stores nothing more)";
  {
    auto ctx = Context::create(options);
    EXPECT_EQ(ctx->pipelineStats().cacheFileBytesLoaded, size);
    auto p = ctx->pipeline(desc);
    ASSERT_TRUE(p);
    // Drivers that report creation feedback must report the hit.
    const auto stats = ctx->pipelineStats();
    EXPECT_EQ(stats.created, 1u);
    std::printf("pipeline cache: %zu bytes, second context cache hits: %zu, create %.2f ms\n",
                size_t(size), stats.cacheHits, stats.createMs);
    // And it works.
    Buffer x = ctx->createBuffer(64 * 4), y = ctx->createBuffer(64 * 4);
    std::vector<float> ones(64, 1.0f);
    ctx->upload(x, ones.data(), 256);
    ctx->upload(y, ones.data(), 256);
    struct {
      float a;
      uint32_t n;
    } push{3.0f, 64};
    auto cmd = ctx->begin();
    BufferRange r[] = {x, y};
    cmd->dispatch(*p, r, &push, sizeof push, 1);
    ctx->submit(*cmd);
    std::vector<float> out(64);
    ctx->download(y, out.data(), 256);
    EXPECT_EQ(out[63], 4.0f);
    EXPECT_EQ(ctx->validationMessages(), 0u);
  }
  // A damaged cache file is ignored (and replaced at the next save).
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("not a pipeline cache", f);
    std::fclose(f);
  }
  {
    auto ctx = Context::create(options);
    EXPECT_EQ(ctx->pipelineStats().cacheFileBytesLoaded, 0u);
    ctx->pipeline(desc);
  }
  EXPECT_EQ(fs::file_size(path), size) << "rewritten with valid data";
  // No temp files left in the directory.
  size_t files = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir.path)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(GlslErrors, SyntaxErrorNamesLine) {
  const char* src =
      "#version 450\nlayout(local_size_x = 1) in;\nvoid main() {\n  int x = 1 +;\n}\n";
  auto r = spirv::compileCompute(src, {.name = "bad.comp", .useCache = false});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.log.find("bad.comp:4:"), std::string::npos) << r.log;
  try {
    testing::computePipeline(src, 0, 0, "bad.comp");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ERROR: bad.comp:4:"), std::string::npos) << e.what();
  }
}

TEST(Spirv, ValidatorRejectsGarbage) {
  EXPECT_NE(spirv::validate({0x07230203u, 0x00010300u, 0, 10, 0, 99, 98}), "");
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

// The paths a discrete GPU takes (staging copies, descriptor pools), forced on lavapipe.
// Texel bindings (BindingKind) of ranges written by a storage-buffer pass: RGBA32F at a texel
// offset, R32F of the same buffer, RG32UI of 64-bit words (low word first), and an empty range.
// Returns the number of mismatches; run on push descriptors and on descriptor pools.
int checkTexelBindings(Context& ctx) {
  const char* write = R"(#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 64) in;
layout(std430, binding = 0) writeonly buffer V { vec4 v[]; };
layout(std430, binding = 1) writeonly buffer K { uint64_t k[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  v[i] = vec4(i, -float(i), 0.5 * float(i), 7.0);
  k[i] = (uint64_t(i * 3u + 1u) << 32) | uint64_t(~i);
}
)";
  const char* read = R"(#version 450
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer v4;   // from texel 4 on
layout(binding = 1) uniform samplerBuffer v1;   // the same buffer as floats
layout(binding = 2) uniform usamplerBuffer k2;  // 64-bit words as (low, high)
layout(binding = 3) uniform samplerBuffer none; // empty range
layout(std430, binding = 4) writeonly buffer O { vec4 o[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  vec4 a = texelFetch(v4, int(i));  // = v[i + 4]
  uvec2 k = texelFetch(k2, int(i)).xy;
  o[3u * i] = a;
  o[3u * i + 1u] = vec4(texelFetch(v1, int(4u * i + 1u)).x, uintBitsToFloat(k.x),
                        uintBitsToFloat(k.y), float(textureSize(none)));
  o[3u * i + 2u] = vec4(float(textureSize(v4)), float(textureSize(k2)), 0.0, 0.0);
}
)";
  const uint32_t n = 256;
  auto w = spirv::compileCompute(write, {.useCache = false});
  auto r = spirv::compileCompute(read, {.useCache = false});
  if (!w.ok || !r.ok) return -1;
  auto pw = ctx.pipeline({"texel write", w.spirv, 2, 0, {}});
  auto pr =
      ctx.pipeline({"texel read",
                    r.spirv,
                    5,
                    0,
                    {BindingKind::TexelRgba32f, BindingKind::TexelR32f, BindingKind::TexelRg32ui,
                     BindingKind::TexelRgba32f, BindingKind::Storage}});
  const size_t align = ctx.texelBufferOffsetAlignment();
  Buffer v = ctx.createBuffer((n + 4) * 16), k = ctx.createBuffer(n * 8);
  Buffer o = ctx.createBuffer(n * 3 * 16);
  auto cmd = ctx.begin();
  BufferRange wb[] = {v, k};
  cmd->dispatch(*pw, wb, nullptr, 0, (n + 4 + 63) / 64);
  cmd->barrier();
  // Texel 4 on, rounded to the alignment (16 bytes covers it on every device Tessera knows).
  const size_t offset = (64 + align - 1) / align * align, skip = offset / 16;
  BufferRange rb[] = {BufferRange(v, offset, n * 16), v, k, BufferRange(v, 0, 0), o};
  cmd->dispatch(*pr, rb, nullptr, 0, n / 64);
  ctx.submit(*cmd);
  std::vector<float> out(n * 12);
  ctx.download(o, out.data(), out.size() * 4);
  int bad = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const float* a = &out[12 * i];
    const float j = float(i + skip);
    bad += a[0] != j || a[1] != -j || a[2] != 0.5f * j || a[3] != 7.0f;
    uint32_t lo, hi;
    std::memcpy(&lo, &a[5], 4);
    std::memcpy(&hi, &a[6], 4);
    bad += a[4] != -float(i) || lo != ~i || hi != i * 3u + 1u;
    bad += a[7] != 1.0f;  // an empty range binds one texel
    bad += a[8] != float(n) || a[9] != float(n);
  }
  return bad;
}

TEST_F(GpuTest, TexelBindingsReadWhatStorageBuffersWrote) {
  EXPECT_EQ(checkTexelBindings(ctx()), 0);
  EXPECT_GE(ctx().maxTexelBufferElements(), 65536u);  // Vulkan's guaranteed minimum
  // A misaligned offset is a clear error, not undefined behaviour.
  auto r = spirv::compileCompute(R"(#version 450
layout(local_size_x = 1) in;
layout(binding = 0) uniform samplerBuffer t;
layout(std430, binding = 1) writeonly buffer O { vec4 o[]; };
void main() { o[0] = texelFetch(t, 0); }
)",
                                 {.useCache = false});
  ASSERT_TRUE(r.ok) << r.log;
  auto p = ctx().pipeline(
      {"texel misaligned", r.spirv, 2, 0, {BindingKind::TexelRgba32f, BindingKind::Storage}});
  Buffer t = ctx().createBuffer(1024), o = ctx().createBuffer(16);
  auto cmd = ctx().begin();
  BufferRange b[] = {BufferRange(t, ctx().texelBufferOffsetAlignment() / 2, 256), o};
  try {
    cmd->dispatch(*p, b, nullptr, 0, 1);
    ADD_FAILURE() << "misaligned texel offset accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("texel binding 0 offset"), std::string::npos) << e.what();
  }
  // Kinds that do not match the bindings are refused when the pipeline is made.
  EXPECT_THROW(ctx().pipeline({"texel kinds", r.spirv, 2, 0, {BindingKind::TexelR32f}}), Error);
}

TEST(ContextPaths, StagingAndDescriptorPools) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  options.forceStaging = true;
  options.disablePushDescriptors = true;
  auto ctx = Context::create(options);
  EXPECT_FALSE(ctx->hasPushDescriptors());
  // Round trip larger than one staging chunk (32 MiB), at an odd offset.
  const size_t size = (40u << 20) + 3;
  auto data = randomBytes(size, 7);
  Buffer b = ctx->createBuffer(size + 5);
  ctx->upload(b, data.data(), size, 5);
  std::vector<uint8_t> back(size);
  ctx->download(b, back.data(), size, 5);
  EXPECT_TRUE(back == data);

  // More dispatches in one list than one descriptor pool holds: y += 1 each time.
  auto compiled = spirv::compileCompute(kSaxpy, {.useCache = false});
  ASSERT_TRUE(compiled.ok);
  auto p = ctx->pipeline({"saxpy", compiled.spirv, 2, 8, {}});
  const uint32_t n = 1000;
  std::vector<float> ones(n, 1.0f), zeros(n, 0.0f);
  Buffer x = ctx->createBuffer(n * 4), y = ctx->createBuffer(n * 4);
  ctx->upload(x, ones.data(), n * 4);
  ctx->upload(y, zeros.data(), n * 4);
  struct {
    float a;
    uint32_t n;
  } push{1.0f, n};
  auto cmd = ctx->begin();
  BufferRange r[] = {x, y};
  const int dispatches = 600;
  for (int i = 0; i < dispatches; ++i) {
    cmd->dispatch(*p, r, &push, sizeof push, (n + 63) / 64);
    cmd->barrier();
  }
  ctx->submit(*cmd);
  std::vector<float> out(n);
  ctx->download(y, out.data(), n * 4);
  for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(out[i], float(dispatches)) << i;
  // And the list is reusable after its pools were reset.
  cmd->dispatch(*p, r, &push, sizeof push, (n + 63) / 64);
  ctx->submit(*cmd);
  ctx->download(y, out.data(), n * 4);
  EXPECT_EQ(out[0], float(dispatches + 1));
  // Texel bindings through descriptor sets too.
  EXPECT_EQ(checkTexelBindings(*ctx), 0);
  EXPECT_EQ(ctx->validationMessages(), 0u);
}

// Proves the messenger counts: a missing barrier is a hazard synchronization validation sees.
TEST(ContextValidation, MissingBarrierIsCountedBySyncValidation) {
  TempDir dir;
  ContextOptions options;
  options.synchronizationValidation = true;
  options.pipelineCacheDir = dir.path;
  auto ctx = Context::create(options);
  Buffer a = ctx->createBuffer(4096), b = ctx->createBuffer(4096);
  {
    auto good = ctx->begin();
    good->fill(a, 0, 4096, 1);
    good->barrier();
    good->copy(a, 0, b, 0, 4096);
    ctx->submit(*good);
  }
  EXPECT_EQ(ctx->validationMessages(), 0u);
  std::fprintf(stderr, "(a synchronization hazard message is expected next)\n");
  {
    auto bad = ctx->begin();
    bad->fill(a, 0, 4096, 2);
    bad->copy(a, 0, b, 0, 4096);  // read-after-write without barrier()
    ctx->submit(*bad);
  }
  EXPECT_GE(ctx->validationMessages(), 1u);
}

TEST(ContextErrors, BufferLargerThanTheDeviceIsAClearError) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  auto ctx = Context::create(options);
  try {
    Buffer huge = ctx->createBuffer(size_t(1) << 50, "huge");
    FAIL() << "expected vk::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of GPU memory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ctx->memoryStats().buffers, 0u);
  // The context is still usable.
  Buffer ok = ctx->createBuffer(64);
  uint32_t v = 42, w = 0;
  ctx->upload(ok, &v, 4);
  ctx->download(ok, &w, 4);
  EXPECT_EQ(w, 42u);
  EXPECT_EQ(ctx->validationMessages(), 0u);
}

TEST(ContextCreate, AsyncCreationDeliversAContextOrTheError) {
  TempDir dir;
  ContextOptions options;
  options.pipelineCacheDir = dir.path;
  auto future = Context::createAsync(options);
  auto ctx = future.get();
  ASSERT_TRUE(ctx);
  EXPECT_FALSE(ctx->deviceName().empty());
  options.device = "no-such-gpu-xyz";
  auto failing = Context::createAsync(options);
  EXPECT_THROW(failing.get(), Error);
}

TEST_F(GpuTest, ThreadsRecordAndSubmitConcurrently) {
  const char* addK = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer A { uint a[]; };
layout(push_constant) uniform P { uint k; uint n; };
void main() { uint i = gl_GlobalInvocationID.x; if (i < n) a[i] += k; }
)";
  auto p = testing::computePipeline(addK, 1, 8, "addk");
  const uint32_t n = 4096;
  std::vector<Buffer> buffers;
  for (int t = 0; t < 4; ++t) buffers.push_back(ctx().createBuffer(n * 4));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      auto cmd = ctx().begin();
      cmd->fill(buffers[t], 0, n * 4, 0);
      for (int i = 0; i < 50; ++i) {
        cmd->barrier();
        struct {
          uint32_t k, n;
        } push{uint32_t(t + 1), n};
        BufferRange r[] = {buffers[t]};
        cmd->dispatch(*p, r, &push, sizeof push, n / 64);
      }
      ctx().submit(*cmd);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    auto v = download<uint32_t>(buffers[t]);
    EXPECT_EQ(v[0], uint32_t(50 * (t + 1)));
    EXPECT_EQ(v[n - 1], uint32_t(50 * (t + 1)));
  }
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

TEST_F(GpuTest, AsyncSubmissionsOverlapHostWork) {
  const char* addK = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer A { uint a[]; };
layout(push_constant) uniform P { uint k; uint n; };
void main() { uint i = gl_GlobalInvocationID.x; if (i < n) a[i] += k; }
)";
  auto p = testing::computePipeline(addK, 1, 8, "addk");
  const uint32_t n = 1 << 16;
  Buffer a = ctx().createBuffer(n * 4), b = ctx().createBuffer(n * 4);
  ctx().takePassTimes();
  auto la = ctx().begin(), lb = ctx().begin();
  la->fill(a, 0, n * 4, 10);
  la->barrier();
  lb->fill(b, 0, n * 4, 20);
  lb->barrier();
  struct {
    uint32_t k, n;
  } push{5, n};
  BufferRange ra[] = {a}, rb[] = {b};
  la->beginPass("a");
  la->dispatch(*p, ra, &push, sizeof push, n / 64);
  la->endPass();
  lb->dispatch(*p, rb, &push, sizeof push, n / 64);
  const uint64_t ta = ctx().submitAsync(*la);
  const uint64_t tb = ctx().submitAsync(*lb);
  EXPECT_NE(ta, 0u);
  EXPECT_NE(ta, tb);
  ctx().wait(tb);
  ctx().wait(ta);
  ctx().wait(ta);  // twice: no-op
  ctx().wait(0);
  EXPECT_EQ(download<uint32_t>(a)[n - 1], 15u);
  EXPECT_EQ(download<uint32_t>(b)[0], 25u);
  auto times = ctx().takePassTimes();
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0].name, "a");
  // Recording into a list whose submission is in flight waits for it first.
  la->dispatch(*p, ra, &push, sizeof push, n / 64);
  ctx().submitAsync(*la);
  la->barrier();
  la->dispatch(*p, ra, &push, sizeof push, n / 64);
  ctx().submit(*la);
  EXPECT_EQ(download<uint32_t>(a)[7], 25u);
  // Destroying a list with a submission in flight is safe.
  lb->dispatch(*p, rb, &push, sizeof push, n / 64);
  ctx().submitAsync(*lb);
  lb.reset();
  EXPECT_EQ(download<uint32_t>(b)[9], 30u);
  EXPECT_EQ(ctx().submitAsync(*la), 0u) << "nothing recorded";
}

TEST_F(GpuTest, MapGivesHostAccessWhereMemoryIsHostVisible) {
  Buffer a = ctx().createBuffer(1024);
  auto* p = static_cast<uint32_t*>(ctx().map(a));
  if (!p) GTEST_SKIP() << "device memory is not host-visible here";
  for (uint32_t i = 0; i < 256; ++i) p[i] = i * 3;
  auto cmd = ctx().begin();
  Buffer b = ctx().createBuffer(1024);
  cmd->copy(a, 0, b, 0, 1024);
  ctx().submit(*cmd);
  auto v = download<uint32_t>(b);
  EXPECT_EQ(v[255], 765u);
  const auto* q = static_cast<const uint32_t*>(ctx().map(b));
  EXPECT_EQ(q[100], 300u);
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

// A shader that never ends must give an Error, not hang the renderer.
TEST(ContextErrors, EndlessShaderTimesOutWithAClearError) {
  TempDir dir;
  ContextOptions options = validatedOptions(dir);
  options.gpuTimeoutSeconds = 1;
  auto ctx = Context::create(options);
  // lavapipe ends any loop after 65535 iterations, so "endless" here is 65535 workgroups of
  // 64 invocations doing 65535 atomics each: hours of work.
  const char* endless = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) coherent buffer B { uint flag; uint count; };
void main() { while (flag != 12345u) { atomicAdd(count, 1u); } }
)";
  auto compiled = spirv::compileCompute(endless, {.name = "endless", .useCache = false});
  ASSERT_TRUE(compiled.ok) << compiled.log;
  auto p = ctx->pipeline({"endless", compiled.spirv, 1, 0, {}});
  Buffer b = ctx->createBuffer(8);
  auto cmd = ctx->begin();
  cmd->fill(b, 0, 8, 0);
  cmd->barrier();
  BufferRange r[] = {b};
  cmd->dispatch(*p, r, nullptr, 0, 65535);
  try {
    ctx->submit(*cmd);
    FAIL() << "expected a timeout error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ctx->begin(), Error) << "the context is unusable afterwards";
  EXPECT_THROW(cmd->barrier(), Error);
  EXPECT_EQ(ctx->validationMessages(), 0u);
  // Destroying the list, buffer and context afterwards must not crash.
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

// Pass 1 decides on the GPU how many workgroups pass 2 runs; no host round trip.
TEST_F(GpuTest, DispatchIndirectUsesCountsWrittenByTheGpu) {
  const char* plan = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Args { uint pad; uint gx; uint gy; uint gz; };
layout(push_constant) uniform P { uint items; };
void main() { gx = (items + 63u) / 64u; gy = 1u; gz = 1u; }
)";
  const char* mark = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer O { uint o[]; };
void main() { o[gl_GlobalInvocationID.x] = gl_WorkGroupID.x + 1u; }
)";
  auto planP = testing::computePipeline(plan, 1, 4, "plan");
  auto markP = testing::computePipeline(mark, 1, 0, "mark");
  Buffer args = ctx().createBuffer(16), out = ctx().createBuffer(64 * 20 * 4);
  const uint32_t items = 64 * 7 + 5;  // 8 workgroups
  auto cmd = ctx().begin();
  cmd->fill(out, 0, out.size(), 0);
  BufferRange ra[] = {args};
  cmd->dispatch(*planP, ra, &items, 4, 1);
  cmd->barrier();
  BufferRange ro[] = {out};
  cmd->dispatchIndirect(*markP, ro, nullptr, 0, args, 4);
  ctx().submit(*cmd);
  auto v = download<uint32_t>(out);
  for (uint32_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], i < 8 * 64 ? i / 64 + 1 : 0u) << i;
  auto bad = ctx().begin();
  EXPECT_THROW(bad->dispatchIndirect(*markP, ro, nullptr, 0, args, 8), Error);  // 8 + 12 > 16
  EXPECT_THROW(bad->dispatchIndirect(*markP, ro, nullptr, 0, args, 2), Error);
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

TEST(ContextCreate, MissingValidationLayerIsAClearError) {
  TempDir noLayers;
  const char* old = std::getenv("VK_LAYER_PATH");
  std::string saved = old ? old : "";
  setenv("VK_LAYER_PATH", noLayers.path.c_str(), 1);  // the loader then finds no explicit layers
  ContextOptions options;
  options.validation = true;
  options.pipelineCacheDir = noLayers.path;
  std::string message;
  try {
    Context::create(options);
  } catch (const Error& e) {
    message = e.what();
  }
  if (old)
    setenv("VK_LAYER_PATH", saved.c_str(), 1);
  else
    unsetenv("VK_LAYER_PATH");
  EXPECT_NE(message.find("VK_LAYER_KHRONOS_validation"), std::string::npos) << message;
  EXPECT_NE(message.find("vulkan-validationlayers"), std::string::npos) << message;
}

}  // namespace
}  // namespace tessera::vk

namespace tessera::vk {
namespace {

TEST(ContextLifetime, BuffersOutlivingTheContextDoNotCrash) {
  TempDir dir;
  ContextOptions options;
  options.pipelineCacheDir = dir.path;
  Buffer survivor;
  {
    auto ctx = Context::create(options);
    survivor = ctx->createBuffer(1024);
  }  // warns on stderr
  EXPECT_TRUE(bool(survivor));
  survivor = Buffer();  // releasing it after the context is gone is harmless
  EXPECT_FALSE(bool(survivor));
}

// Host memory imported as a buffer (VK_EXT_external_memory_host): a kernel's writes land in the
// caller's array with no download; ranges the device cannot import give an empty Buffer.
TEST_F(GpuTest, ImportedHostMemoryReceivesKernelWritesInPlace) {
  const size_t align = ctx().hostImportAlignment();
  if (align == 0) GTEST_SKIP() << "device cannot import host memory";
  const uint32_t n = 1u << 20;  // 4 MiB: mapped, huge-page aligned
  HostArray<float> host;
  host.reserve(n);
  host.resize(n);
  std::vector<float> x(n);
  for (uint32_t i = 0; i < n; ++i) x[i] = float(i % 4096);
  Buffer bx = upload(x, "x");
  {
    Buffer y = ctx().importHostMemory(host.data(), size_t(n) * 4, "imported");
    ASSERT_TRUE(bool(y));
    EXPECT_EQ(ctx().map(y), static_cast<void*>(host.data()));
    for (uint32_t i = 0; i < n; i += 1000) host[i] = 1.0f;  // the kernel reads these too
    struct {
      float a;
      uint32_t n;
    } push{2.0f, n};
    runCompute(kSaxpy, {bx, y}, push, {n / 64}, "saxpy imported");
  }  // destroyed before the array
  for (uint32_t i = 0; i < n; ++i)
    ASSERT_EQ(host[i], 2.0f * float(i % 4096) + (i % 1000 == 0 ? 1.0f : 0.0f)) << i;
  // Misaligned pointer or size: no buffer, the caller downloads instead.
  EXPECT_FALSE(bool(ctx().importHostMemory(host.data() + 1, align, "misaligned")));
  EXPECT_FALSE(bool(ctx().importHostMemory(host.data(), align + 4, "odd size")));
}

}  // namespace
}  // namespace tessera::vk

// Frame-sized host arrays are mapped on huge-page boundaries (runtime/vk/HostVector.h); small
// ones come from the heap. Either way they behave as vectors.
TEST(HostVector, LargeArraysAreHugePageAlignedAndHoldTheirValues) {
  tessera::vk::HostVector<float> big(3u << 20, 1.5f);  // 12 MiB
  EXPECT_EQ(reinterpret_cast<uintptr_t>(big.data()) % (2u << 20), 0u);
  for (size_t i = 0; i < big.size(); i += 4097) big[i] = float(i);
  tessera::vk::HostVector<float> copy = big;
  copy.resize(copy.size() + (1u << 20), -1.0f);  // grows into a new mapping
  for (size_t i = 0; i < big.size(); i += 4097) ASSERT_EQ(copy[i], float(i));
  EXPECT_EQ(copy[big.size() + 5], -1.0f);
  EXPECT_EQ(copy[1], 1.5f);
  tessera::vk::HostVector<uint8_t> small(100, 7);
  EXPECT_EQ(small[99], 7);
  small.assign(5u << 20, 3);  // from the heap to a mapping
  EXPECT_EQ(small[(5u << 20) - 1], 3);
}

// HostArray: growing a fresh array writes nothing (its pages stay untouched until the GPU or
// the caller writes them: mincore sees none resident) and it still reads as zero.
TEST(HostVector, FreshHostArraysAreNotTouchedByResize) {
  tessera::vk::HostArray<float> a;
  a.resize(4u << 20);  // 16 MiB
  const long page = sysconf(_SC_PAGESIZE);
  const size_t pages = (a.size() * 4 + size_t(page) - 1) / size_t(page);
  std::vector<unsigned char> resident(pages);
  ASSERT_EQ(mincore(a.data(), a.size() * 4, resident.data()), 0);
  size_t touched = 0;
  for (unsigned char r : resident) touched += r & 1u;
  EXPECT_EQ(touched, 0u);
  for (size_t i = 0; i < a.size(); i += 100003) ASSERT_EQ(a[i], 0.0f);
  tessera::vk::HostArray<float> small;
  small.resize(100);  // heap: zeroed when allocated
  for (float f : small) ASSERT_EQ(f, 0.0f);
  tessera::vk::HostVector<float> v;
  v.resize(4u << 20);  // HostVector value-initialises as std::vector does
  ASSERT_EQ(mincore(v.data(), v.size() * 4, resident.data()), 0);
  touched = 0;
  for (unsigned char r : resident) touched += r & 1u;
  EXPECT_GT(touched, 0u);
}

// Start-up trimming of the Vulkan loader's work (Context::trimDriverLoading): the device-select
// layer is skipped, and a driver choice the user made is never overridden.
TEST(ContextStartup, TrimDriverLoadingKeepsTheUsersDriverChoice) {
  const char* before = std::getenv("VK_LOADER_DRIVERS_SELECT");
  const std::string saved = before ? before : "";
  setenv("VK_LOADER_DRIVERS_SELECT", "*users-choice*", 1);
  tessera::vk::Context::trimDriverLoading();
  EXPECT_STREQ(std::getenv("VK_LOADER_DRIVERS_SELECT"), "*users-choice*");
  ASSERT_NE(std::getenv("NODEVICE_SELECT"), nullptr);
  if (before)
    setenv("VK_LOADER_DRIVERS_SELECT", saved.c_str(), 1);
  else
    unsetenv("VK_LOADER_DRIVERS_SELECT");
  // Whatever it chose, the default device still comes up.
  tessera::vk::Context::trimDriverLoading();
  auto ctx = tessera::vk::Context::create({});
  EXPECT_FALSE(ctx->deviceName().empty());
}
