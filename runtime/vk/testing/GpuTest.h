// GoogleTest helpers for GPU tests of every module (library tessera_vk_testing).
//
//   #include "runtime/vk/testing/GpuTest.h"
//   using tessera::vk::testing::GpuTest;
//
//   TEST_F(GpuTest, DoublesValues) {
//     std::vector<float> in = {1, 2, 3};
//     auto buf = upload(in);                       // a Buffer holding `in`
//     struct { uint32_t n; } push{3};
//     runCompute(R"(#version 450
//       layout(local_size_x = 64) in;
//       layout(std430, binding = 0) buffer B { float v[]; };
//       layout(push_constant) uniform P { uint n; };
//       void main() { uint i = gl_GlobalInvocationID.x; if (i < n) v[i] *= 2.0; })",
//                {buf}, push, {1});
//     EXPECT_EQ(download<float>(buf), (std::vector<float>{2, 4, 6}));
//   }  // TearDown fails the test if the validation layer reported anything during it
//
// Link: target_link_libraries(my_tests PRIVATE tessera_vk_testing GTest::gtest_main)
// and register with gtest_discover_tests(my_tests PROPERTIES ENVIRONMENT TESSERA_VALIDATION=1).
//
// The shared Context is created on first use, once per process, with validation on (a test
// fails with a clear vk::Error if VK_LAYER_KHRONOS_validation is missing), including
// synchronization validation: a missing CommandList::barrier() between dependent commands
// (read-after-write, write-after-write on the same bytes) fails the test too.
// TESSERA_TEST_SYNC_VALIDATION=0 turns that part off.
//
// Caches: the pipeline cache and the SPIR-V cache of the test process live in
// $TESSERA_TEST_CACHE_DIR when set, else in <build dir>/test-cache, shared by all test
// processes of the build tree (atomic writes make that safe; keys cover source, options and
// tool versions), so each process does not recompile every kernel. TESSERA_TEST_CACHE_DIR=temp
// uses a fresh per-process temporary directory instead (removed at exit). TESSERA_CACHE_DIR
// is pointed at the chosen directory, so compileCompute() in the code under test never touches
// the user's ~/.cache/tessera.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "runtime/vk/Context.h"

namespace tessera::vk::testing {

// The process-wide test Context (validation on). Throws vk::Error when Vulkan is unusable.
Context& gpuContext();

// Where the shared context keeps its pipeline cache and SPIR-V cache.
const std::string& testCacheDirectory();

struct Groups {
  uint32_t x = 1, y = 1, z = 1;
};

// Compiles a GLSL compute shader (through tessera_spirv, cached) and builds its pipeline with
// `numBuffers` storage buffers at set 0, bindings 0..numBuffers-1, and `pushBytes` of push
// constants. Throws vk::Error carrying glslang's log ("ERROR: name:line: ...") on failure.
// `kinds`: the bindings' kinds where some are texel buffers (PipelineDesc::bindingKinds).
std::shared_ptr<Pipeline> computePipeline(const std::string& glsl, uint32_t numBuffers,
                                          uint32_t pushBytes, const std::string& name = "test",
                                          std::vector<BindingKind> kinds = {});

// Compiles `glsl`, dispatches it once over `groups` workgroups with `buffers` bound in order,
// submits and waits. Buffers are visible to download() afterwards.
void runCompute(const std::string& glsl, const std::vector<BufferRange>& buffers, const void* push,
                size_t pushBytes, Groups groups, const std::string& name = "test",
                std::vector<BindingKind> kinds = {});
inline void runCompute(const std::string& glsl, const std::vector<BufferRange>& buffers,
                       Groups groups, const std::string& name = "test") {
  runCompute(glsl, buffers, nullptr, 0, groups, name);
}
// `push` is any trivially copyable struct laid out like the shader's push_constant block.
template <class Push>
requires(std::is_trivially_copyable_v<Push> &&
         !std::is_pointer_v<Push>) void runCompute(const std::string& glsl,
                                                   const std::vector<BufferRange>& buffers,
                                                   const Push& push, Groups groups,
                                                   const std::string& name = "test") {
  runCompute(glsl, buffers, &push, sizeof(Push), groups, name);
}

// A new buffer holding `values` (size = values.size() * sizeof(T)).
template <class T>
Buffer upload(const std::vector<T>& values, const char* debugName = nullptr) {
  Buffer b = gpuContext().createBuffer(values.size() * sizeof(T), debugName);
  gpuContext().upload(b, values.data(), values.size() * sizeof(T));
  return b;
}

// The first `count` elements of `buffer` (all of it when count is ~0).
template <class T>
std::vector<T> download(const Buffer& buffer, size_t count = ~size_t(0), size_t byteOffset = 0) {
  if (count == ~size_t(0)) count = (buffer.size() - byteOffset) / sizeof(T);
  std::vector<T> out(count);
  gpuContext().download(buffer, out.data(), count * sizeof(T), byteOffset);
  return out;
}

// Records the validation-message count at construction; check() (and the destructor)
// report a failure naming `what` if it grew.
class ValidationGuard {
 public:
  explicit ValidationGuard(std::string what = "this test");
  ~ValidationGuard();
  void check();  // EXPECTs no new messages, then starts counting again

 private:
  std::string what_;
  size_t start_;
  bool checked_ = false;
};

// Fixture: gives ctx() and fails the test if validation messages appeared during it.
class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  Context& ctx() { return gpuContext(); }

 private:
  std::unique_ptr<ValidationGuard> guard_;
};

}  // namespace tessera::vk::testing
