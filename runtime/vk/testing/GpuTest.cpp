#include "runtime/vk/testing/GpuTest.h"

#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "compiler/spirv/GlslToSpirv.h"

namespace tessera::vk::testing {

namespace {

std::string g_cacheDir;
bool g_removeCacheDir = false;
std::unique_ptr<Context> g_context;

void cleanup() {
  g_context.reset();  // saves the pipeline cache
  if (g_removeCacheDir) {
    std::error_code ec;
    std::filesystem::remove_all(g_cacheDir, ec);
  }
}

void initCacheDir() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::string dir;
    if (const char* d = std::getenv("TESSERA_TEST_CACHE_DIR"); d && *d) dir = d;
#ifdef TESSERA_TEST_CACHE_DEFAULT
    if (dir.empty()) dir = TESSERA_TEST_CACHE_DEFAULT;
#endif
    std::error_code ec;
    if (dir != "temp" && !dir.empty() && (std::filesystem::create_directories(dir, ec), !ec)) {
      g_cacheDir = dir;
    } else {
      std::string tmpl =
          (std::filesystem::temp_directory_path() / "tessera-gputest-XXXXXX").string();
      if (!mkdtemp(tmpl.data())) throw Error("GpuTest: cannot create a temporary directory");
      g_cacheDir = tmpl;
      g_removeCacheDir = true;
    }
    setenv("TESSERA_CACHE_DIR", g_cacheDir.c_str(), 1);
  });
}

}  // namespace

const std::string& testCacheDirectory() {
  initCacheDir();
  return g_cacheDir;
}

Context& gpuContext() {
  static std::once_flag once;
  std::call_once(once, [] {
    initCacheDir();
    ContextOptions options;
    options.validation = true;
    // Missing barriers are bugs on real GPUs even where lavapipe happens to run in order.
    const char* sync = std::getenv("TESSERA_TEST_SYNC_VALIDATION");
    options.synchronizationValidation = !(sync && std::string(sync) == "0");
    options.pipelineCacheDir = g_cacheDir;
    g_context = Context::create(options);
    std::atexit(cleanup);
  });
  if (!g_context) throw Error("GpuTest: the Vulkan context could not be created (see above)");
  return *g_context;
}

std::shared_ptr<Pipeline> computePipeline(const std::string& glsl, uint32_t numBuffers,
                                          uint32_t pushBytes, const std::string& name,
                                          std::vector<BindingKind> kinds) {
  testCacheDirectory();  // the SPIR-V cache goes to the test directory
  spirv::GlslOptions options;
  options.name = name;
  spirv::GlslResult compiled = spirv::compileCompute(glsl, options);
  if (!compiled.ok) throw Error("GLSL kernel '" + name + "' does not compile:\n" + compiled.log);
  PipelineDesc desc;
  desc.name = name;
  desc.spirv = std::move(compiled.spirv);
  desc.numBuffers = numBuffers;
  desc.pushConstantBytes = pushBytes;
  desc.bindingKinds = std::move(kinds);
  return gpuContext().pipeline(desc);
}

void runCompute(const std::string& glsl, const std::vector<BufferRange>& buffers, const void* push,
                size_t pushBytes, Groups groups, const std::string& name,
                std::vector<BindingKind> kinds) {
  auto pipeline = computePipeline(glsl, static_cast<uint32_t>(buffers.size()),
                                  static_cast<uint32_t>(pushBytes), name, std::move(kinds));
  Context& ctx = gpuContext();
  auto commands = ctx.begin();
  commands->dispatch(*pipeline, buffers, push, pushBytes, groups.x, groups.y, groups.z);
  ctx.submit(*commands);
}

ValidationGuard::ValidationGuard(std::string what)
    : what_(std::move(what)), start_(gpuContext().validationMessages()) {}

ValidationGuard::~ValidationGuard() {
  if (!checked_) check();
}

void ValidationGuard::check() {
  checked_ = true;
  const size_t now = gpuContext().validationMessages();
  EXPECT_EQ(now - start_, 0u) << "the Vulkan validation layer reported " << (now - start_)
                              << " message(s) during " << what_ << " (printed on stderr)";
  start_ = now;
}

void GpuTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  guard_ = std::make_unique<ValidationGuard>(
      info ? std::string(info->test_suite_name()) + "." + info->name() : "this test");
}

void GpuTest::TearDown() {
  if (guard_) guard_->check();
  guard_.reset();
}

}  // namespace tessera::vk::testing
