// Vulkan implementation of the compute core (runtime/vk/Context.h).
//
// Design, briefly:
// - one instance, one device, one compute queue; no surface extensions (headless);
// - buffers are VkBuffers bound to sub-allocations of large VkDeviceMemory blocks;
// - every submit waits (the API is synchronous), so buffers and transfers never race the GPU;
// - command lists recycle pooled "frames" (command pool, fence, query and descriptor pools) so
//   a dispatch + submit costs a few Vulkan calls, not object creation;
// - pipelines are memoised by SPIR-V hash and built through a VkPipelineCache saved on disk.
#include "runtime/vk/Context.h"
#include "runtime/vk/HostReserve.h"
#include "runtime/vk/HostVector.h"

#include <sys/mman.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include "compiler/spirv/CacheFiles.h"
#include "compiler/spirv/GlslToSpirv.h"

namespace tessera::vk {

namespace {

const char* resultName(VkResult r) {
  switch (r) {
#define TESSERA_VK_RESULT(x) \
  case x:                    \
    return #x;
    TESSERA_VK_RESULT(VK_SUCCESS)
    TESSERA_VK_RESULT(VK_NOT_READY)
    TESSERA_VK_RESULT(VK_TIMEOUT)
    TESSERA_VK_RESULT(VK_INCOMPLETE)
    TESSERA_VK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    TESSERA_VK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    TESSERA_VK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    TESSERA_VK_RESULT(VK_ERROR_DEVICE_LOST)
    TESSERA_VK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    TESSERA_VK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    TESSERA_VK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    TESSERA_VK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    TESSERA_VK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    TESSERA_VK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    TESSERA_VK_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    TESSERA_VK_RESULT(VK_ERROR_FRAGMENTED_POOL)
    TESSERA_VK_RESULT(VK_ERROR_UNKNOWN)
    TESSERA_VK_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    TESSERA_VK_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    TESSERA_VK_RESULT(VK_ERROR_FRAGMENTATION)
    TESSERA_VK_RESULT(VK_ERROR_INVALID_SHADER_NV)
    TESSERA_VK_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
#undef TESSERA_VK_RESULT
    default:
      return "VK_ERROR_(unrecognised)";
  }
}

std::string explain(VkResult r) {
  switch (r) {
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      return " (out of host memory)";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      return " (out of GPU memory: the scene needs more memory than the device has)";
    case VK_ERROR_DEVICE_LOST:
      return " (the GPU device was lost: driver crash, reset or timeout)";
    case VK_ERROR_INITIALIZATION_FAILED:
      return " (the Vulkan driver failed to initialise)";
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      return " (no compatible Vulkan driver: install mesa-vulkan-drivers for lavapipe)";
    default:
      return "";
  }
}

[[noreturn]] void fail(VkResult r, const std::string& what) {
  throw Error("Vulkan: " + what + " failed: " + resultName(r) + explain(r));
}

inline void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) fail(r, what);
}

// Zero-initialised Vulkan structure with its sType (avoids -Wmissing-field-initializers).
template <class T>
T vkStruct(VkStructureType type) {
  T value{};
  value.sType = type;
  return value;
}

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) {
  return (v + a - 1) / a * a;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0 && lower(v) != "false" && lower(v) != "off";
}

const char* deviceTypeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "CPU";
    default:
      return "other";
  }
}

// Every Buffer can be any binding kind, a transfer end and indirect dispatch arguments.
constexpr VkBufferUsageFlags kBufferUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
    VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
    VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
constexpr VkDeviceSize kBlockSize = 64ull << 20;  // standard sub-allocation block
static_assert(Context::kOwnBlockRequestBytes == kBlockSize / 2);
constexpr size_t kKeptEmptyBytes = size_t(512) << 20;  // empty blocks kept for reuse, at most
constexpr VkDeviceSize kStagingBytes = 32ull << 20;    // staging chunk for non-mappable memory
constexpr uint32_t kQueriesPerPool = 256;
constexpr uint32_t kSetsPerDescriptorPool = 256;
constexpr uint32_t kMaxPushBytes = 128;

}  // namespace

class ContextImpl;

// ---------------------------------------------------------------------------------------------
// Memory: large blocks per memory type, first-fit free lists with coalescing.

struct MemoryBlock {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  uint32_t memoryType = 0;
  char* mapped = nullptr;  // persistent map when host-visible
  VkDeviceSize used = 0;
  VkDeviceSize everUsedEnd = 0;  // the highest end of any allocation made in the block
  std::map<VkDeviceSize, VkDeviceSize> freeRanges;  // offset -> size
  void* reserve = nullptr;  // HostReserve memory the block imported (unmapped after it)
};

struct Allocation {
  MemoryBlock* block = nullptr;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
};

struct Buffer::Impl {
  ContextImpl* context = nullptr;
  VkBuffer buffer = VK_NULL_HANDLE;
  Allocation allocation;
  size_t bytes = 0;
  // Imported host memory (importHostMemory): the buffer's own block, not the allocator's.
  std::unique_ptr<MemoryBlock> imported;
  // Texel views bound so far (BindingKind), made on first use and kept for the buffer's life:
  // a few per buffer (one per distinct range and format).
  struct View {
    VkDeviceSize offset, range;
    VkFormat format;
    VkBufferView view;
  };
  std::mutex viewMutex;
  std::vector<View> views;
  void destroyViews(VkDevice device) noexcept {
    for (const View& v : views) vkDestroyBufferView(device, v.view, nullptr);
    views.clear();
  }
  char* mapped() const {
    return allocation.block->mapped ? allocation.block->mapped + allocation.offset : nullptr;
  }
};

// ---------------------------------------------------------------------------------------------
// Pipelines

struct PipelineLayout {
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::vector<BindingKind> kinds;  // one per binding
  uint32_t pushRangeBytes = 0;     // multiple of 4
};

class PipelineImpl final : public Pipeline {
 public:
  const std::string& name() const override { return name_; }
  std::string name_;
  VkPipeline pipeline = VK_NULL_HANDLE;
  const PipelineLayout* layout = nullptr;
  uint32_t pushConstantBytes = 0;
};

// ---------------------------------------------------------------------------------------------
// Recycled per-command-list resources.

struct PassRecord {
  std::string name;
  uint32_t beginQuery = 0;
  uint32_t endQuery = ~0u;
};

struct Frame {
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> descriptorPools;
  size_t descriptorPoolInUse = 0;
  std::vector<VkQueryPool> queryPools;
  uint32_t queriesUsed = 0;
  std::vector<PassRecord> passes;
  std::vector<size_t> openPasses;
  bool recording = false;
  bool empty = true;     // nothing recorded since the last submit
  bool pending = false;  // submitted, fence not yet waited for
  uint64_t ticket = 0;
  std::mutex waitMutex;
  VkPipeline boundPipeline = VK_NULL_HANDLE;
};

class CommandListImpl;

// ---------------------------------------------------------------------------------------------

class ContextImpl final : public Context {
 public:
  explicit ContextImpl(const ContextOptions& options);
  ~ContextImpl() override;

  std::string deviceName() const override { return properties_.deviceName; }
  bool isSoftware() const override { return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  uint32_t subgroupSize() const override { return subgroupSize_; }
  bool hasInt64Atomics() const override { return int64Atomics_; }
  bool hasSubgroupArithmetic() const override { return subgroupArithmetic_; }

  Buffer createBuffer(size_t bytes, const char* debugName) override;
  void upload(const Buffer& dst, const void* data, size_t bytes, size_t dstOffset) override;
  void download(const Buffer& src, void* data, size_t bytes, size_t srcOffset) override;
  std::shared_ptr<Pipeline> pipeline(const PipelineDesc& desc) override;
  std::unique_ptr<CommandList> begin() override;
  void submit(CommandList& commands) override;
  std::vector<PassTime> takePassTimes() override;
  MemoryStats memoryStats() const override;
  size_t validationMessages() const override { return validationCount_.load(); }
  size_t storageBufferOffsetAlignment() const override {
    return static_cast<size_t>(properties_.limits.minStorageBufferOffsetAlignment);
  }
  size_t maxStorageBufferRange() const override { return properties_.limits.maxStorageBufferRange; }
  Buffer importHostMemory(void* host, size_t bytes, const char* debugName) override;
  size_t hostImportAlignment() const override {
    return hostImportPointerProperties_ ? hostImportAlignment_ : 0;
  }
  size_t texelBufferOffsetAlignment() const override {
    return std::max<size_t>(properties_.limits.minTexelBufferOffsetAlignment, 4);
  }
  size_t maxTexelBufferElements() const override {
    return properties_.limits.maxTexelBufferElements;
  }
  // The texel view of `range` of `buffer` in `format`, made on first use (see Buffer::Impl).
  VkBufferView texelView(Buffer::Impl& buffer, VkDeviceSize offset, VkDeviceSize range,
                         VkFormat format);
  uint32_t maxWorkGroupCount(int axis) const override {
    return properties_.limits.maxComputeWorkGroupCount[std::clamp(axis, 0, 2)];
  }
  bool hasPushDescriptors() const override { return pushDescriptor_ != nullptr; }
  bool hasTimestamps() const override { return timestampMask_ != 0; }
  PipelineStats pipelineStats() const override {
    std::lock_guard lock(pipelineMutex_);
    return pipelineStats_;
  }
  std::string pipelineCachePath() const override { return pipelineCachePath_; }
  void savePipelineCache() override;
  uint64_t submitAsync(CommandList& commands) override;
  void wait(uint64_t ticket) override;
  void* map(const Buffer& buffer) override {
    return buffer.impl() && !forceStaging_ ? buffer.impl()->mapped() : nullptr;
  }

  void releaseBuffer(Buffer::Impl* impl) noexcept;

  // Used by CommandListImpl.
  VkDevice device() const { return device_; }
  void checkAlive() const {
    if (deviceLost_)
      throw Error(
          "Vulkan: the GPU context is unusable after an earlier error (device lost or GPU work "
          "that did not finish)");
  }
  Frame* acquireFrame();
  void releaseFrame(Frame* frame) noexcept;
  void startRecording(Frame& frame);
  VkQueryPool queryPoolFor(Frame& frame, uint32_t query);
  VkDescriptorSet allocateSet(Frame& frame, const PipelineLayout& layout);
  PFN_vkCmdPushDescriptorSetKHR pushDescriptor_ = nullptr;
  VkPhysicalDeviceProperties properties_{};

  static void countMessage(ContextImpl* self) { self->validationCount_.fetch_add(1); }

 private:
  void createInstance(bool validation, bool synchronization);
  void selectDevice(const std::string& request);
  void createDevice();
  void choseMemoryTypes();
  void loadPipelineCache(const std::string& dir);
  // A new block of a CPU device made of HostReserve's memory (touched while the driver
  // loaded) instead of fresh memory; false where there is none or the import fails.
  bool importReserve(MemoryBlock& block, VkDeviceSize request);
  // Own-size blocks (the reserve is touched for the first batch's) of a CPU device that
  // imports host memory.
  bool reserveApplies(VkDeviceSize request) const {
    return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU && hostImportAlignment_ != 0 &&
           request > kOwnBlockRequestBytes;
  }
  void freeBlockMemory(MemoryBlock& block);
  uint32_t memoryTypeFor(uint32_t typeBits, bool forStaging) const;
  Allocation allocate(const VkMemoryRequirements& req, uint32_t memoryType);
  Buffer adopt(std::unique_ptr<Buffer::Impl> impl, size_t bytes, const char* debugName);
  void freeAllocation(const Allocation& a);
  const PipelineLayout& layoutFor(const std::vector<BindingKind>& kinds, uint32_t pushBytes);
  void submitAndWait(Frame& frame, const char* what);
  void submitFrame(Frame& frame, const char* what);
  void waitFrame(Frame& frame);
  void stagedTransfer(const Buffer& buffer, size_t offset, void* hostData, size_t bytes,
                      bool toDevice);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  bool debugUtils_ = false;
  bool forceStaging_ = false;
  uint64_t gpuTimeoutNs_ = 600'000'000'000ull;
  // GPU work that never finished may still write our memory: never free anything then.
  std::atomic<bool> hung_{false};
  bool disablePushDescriptors_ = false;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  uint32_t apiVersion_ = VK_API_VERSION_1_1;
  VkPhysicalDeviceMemoryProperties memoryProperties_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  uint32_t subgroupSize_ = 1;
  bool int64Atomics_ = false, subgroupArithmetic_ = false;
  VkDeviceSize maxAllocationBytes_ = ~VkDeviceSize(0);
  uint64_t timestampMask_ = 0;
  double timestampPeriodNs_ = 1.0;
  bool creationFeedback_ = false;
  size_t hostImportAlignment_ = 0;  // VK_EXT_external_memory_host enabled when non-zero
  PFN_vkGetMemoryHostPointerPropertiesEXT hostImportPointerProperties_ = nullptr;
  std::atomic<bool> deviceLost_{false};
  std::atomic<size_t> validationCount_{0};

  // Memory
  mutable std::mutex memoryMutex_;
  std::vector<std::unique_ptr<MemoryBlock>> blocks_;
  bool preferHostVisibleDevice_ = false;
  size_t currentBytes_ = 0, peakBytes_ = 0, deviceBytes_ = 0, peakDeviceBytes_ = 0;
  size_t liveBuffers_ = 0;
  std::unordered_set<Buffer::Impl*> liveImpls_;  // to detach buffers that outlive the context
  void detachBuffers() noexcept {
    std::lock_guard lock(memoryMutex_);
    for (Buffer::Impl* impl : liveImpls_) {
      if (!hung_) {
        impl->destroyViews(device_);
        vkDestroyBuffer(device_, impl->buffer, nullptr);
        if (impl->imported) vkFreeMemory(device_, impl->imported->memory, nullptr);
      }
      impl->context = nullptr;
    }
    liveImpls_.clear();
  }

  // Staging for devices whose buffer memory is not host-visible.
  std::mutex stagingMutex_;
  Buffer staging_;

  // Pipelines
  mutable std::mutex pipelineMutex_;
  std::unordered_map<uint64_t, std::shared_ptr<PipelineImpl>> pipelines_;
  std::map<std::pair<std::vector<BindingKind>, uint32_t>, std::unique_ptr<PipelineLayout>> layouts_;
  PipelineStats pipelineStats_;
  VkPipelineCache pipelineCache_ = VK_NULL_HANDLE;
  std::string pipelineCachePath_;
  std::vector<char> expectedCacheHeader_;  // 32 bytes: size, version, vendor, device, uuid
  size_t pipelinesBuiltSinceSave_ = 0;

  // Frames and queue
  std::mutex frameMutex_;
  std::vector<std::unique_ptr<Frame>> allFrames_;
  std::vector<Frame*> freeFrames_;
  std::mutex queueMutex_;
  std::mutex ticketMutex_;
  uint64_t lastTicket_ = 0;
  std::unordered_map<uint64_t, Frame*> inFlight_;

  std::mutex passMutex_;
  std::vector<PassTime> passTimes_;

  friend class CommandListImpl;
};

// ---------------------------------------------------------------------------------------------
// Validation messages

static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  const bool isError = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  const bool fromValidation = types & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
  std::fprintf(stderr, "tessera: vulkan %s %s: %s\n", isError ? "error" : "warning",
               fromValidation ? "(validation)" : "(loader)",
               data && data->pMessage ? data->pMessage : "(no message)");
  if (user && (fromValidation || isError))
    ContextImpl::countMessage(static_cast<ContextImpl*>(user));
  return VK_FALSE;
}

// ---------------------------------------------------------------------------------------------
// Creation

std::unique_ptr<Context> Context::create(const ContextOptions& options) {
  return std::make_unique<ContextImpl>(options);
}

void Context::trimDriverLoading() {
  setenv("NODEVICE_SELECT", "1", 0);
  for (const char* v : {"VK_ICD_FILENAMES", "VK_DRIVER_FILES", "VK_ADD_DRIVER_FILES",
                        "VK_LOADER_DRIVERS_SELECT", "VK_LOADER_DRIVERS_DISABLE"})
    if (std::getenv(v)) return;
  if (cpuOnlyMachine()) setenv("VK_LOADER_DRIVERS_SELECT", "*lvp*,*swiftshader*", 0);
}

bool Context::cpuOnlyMachine() {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/dri", ec))
    if (e.path().filename().string().rfind("renderD", 0) == 0) return false;
  for (const char* node : {"/dev/nvidia0", "/dev/nvidiactl", "/dev/dxg", "/dev/kfd"})
    if (std::filesystem::exists(node, ec)) return false;
  return true;
}

std::future<std::unique_ptr<Context>> Context::createAsync(const ContextOptions& options) {
  trimDriverLoading();
  return std::async(std::launch::async, [options] { return Context::create(options); });
}

ContextImpl::ContextImpl(const ContextOptions& options) {
  try {
    const char* env = std::getenv("TESSERA_VALIDATION");
    const bool sync = options.synchronizationValidation || (env && lower(env) == "sync");
    forceStaging_ = options.forceStaging;
    double timeout = options.gpuTimeoutSeconds;
    if (timeout <= 0) {
      const char* t = std::getenv("TESSERA_GPU_TIMEOUT");
      timeout = t && *t ? std::atof(t) : 0;
    }
    if (timeout <= 0) timeout = 600;
    gpuTimeoutNs_ = static_cast<uint64_t>(std::min(timeout, 1e9) * 1e9);
    disablePushDescriptors_ = options.disablePushDescriptors;
    createInstance(sync || options.validation || envFlag("TESSERA_VALIDATION"), sync);
    std::string request = options.device;
    if (request.empty()) {
      if (const char* e = std::getenv("TESSERA_DEVICE")) request = e;
    }
    selectDevice(request);
    createDevice();
    choseMemoryTypes();
    loadPipelineCache(options.pipelineCacheDir.empty() ? spirv::cacheDirectory()
                                                       : options.pipelineCacheDir);
  } catch (...) {
    if (device_) vkDestroyDevice(device_, nullptr);
    if (messenger_) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
      if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    throw;
  }
}

void ContextImpl::createInstance(bool validation, bool synchronization) {
  uint32_t loaderVersion = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&loaderVersion) != VK_SUCCESS) loaderVersion = VK_API_VERSION_1_0;
  if (loaderVersion < VK_API_VERSION_1_1)
    throw Error("Vulkan: the Vulkan loader only supports Vulkan 1.0; Tessera needs 1.1");
  apiVersion_ = std::min(loaderVersion, static_cast<uint32_t>(VK_API_VERSION_1_3));

  std::vector<const char*> layers, extensions;
  if (validation) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> available(n);
    vkEnumerateInstanceLayerProperties(&n, available.data());
    bool found = std::any_of(available.begin(), available.end(), [](const VkLayerProperties& l) {
      return std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
    });
    if (!found)
      throw Error(
          "Vulkan: validation was requested (TESSERA_VALIDATION=1 or ContextOptions.validation) "
          "but the layer VK_LAYER_KHRONOS_validation is not installed (Debian: apt-get install "
          "vulkan-validationlayers)");
    layers.push_back("VK_LAYER_KHRONOS_validation");
    if (synchronization) {
      // VkValidationFeaturesEXT needs the layer's VK_EXT_validation_features.
      uint32_t m = 0;
      vkEnumerateInstanceExtensionProperties("VK_LAYER_KHRONOS_validation", &m, nullptr);
      std::vector<VkExtensionProperties> layerExts(m);
      vkEnumerateInstanceExtensionProperties("VK_LAYER_KHRONOS_validation", &m, layerExts.data());
      if (std::none_of(layerExts.begin(), layerExts.end(), [](const VkExtensionProperties& e) {
            return std::strcmp(e.extensionName, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME) == 0;
          }))
        throw Error("Vulkan: synchronization validation needs VK_EXT_validation_features");
      extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }
    vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
    debugUtils_ = std::any_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
      return std::strcmp(e.extensionName, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) == 0;
    });
    if (!debugUtils_)
      throw Error("Vulkan: validation was requested but VK_EXT_debug_utils is not available");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "tessera";
  app.applicationVersion = 1;
  app.pEngineName = "tessera";
  app.engineVersion = 1;
  app.apiVersion = apiVersion_;

  auto messengerInfo = vkStruct<VkDebugUtilsMessengerCreateInfoEXT>(
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
  messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                  VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messengerInfo.pfnUserCallback = debugCallback;
  messengerInfo.pUserData = this;

  auto info = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (debugUtils_) info.pNext = &messengerInfo;  // also reports problems in vkCreateInstance
  const VkValidationFeatureEnableEXT syncFeature =
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  auto features = vkStruct<VkValidationFeaturesEXT>(VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT);
  if (synchronization) {
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncFeature;
    features.pNext = info.pNext;
    info.pNext = &features;
  }
  check(vkCreateInstance(&info, nullptr, &instance_), "vkCreateInstance");

  if (debugUtils_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
    if (!create) throw Error("Vulkan: vkCreateDebugUtilsMessengerEXT is missing");
    check(create(instance_, &messengerInfo, nullptr, &messenger_),
          "vkCreateDebugUtilsMessengerEXT");
  }
}

void ContextImpl::selectDevice(const std::string& request) {
  uint32_t n = 0;
  check(vkEnumeratePhysicalDevices(instance_, &n, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(n);
  check(vkEnumeratePhysicalDevices(instance_, &n, devices.data()), "vkEnumeratePhysicalDevices");
  devices.resize(n);
  if (devices.empty())
    throw Error(
        "Vulkan: no Vulkan device found (for the software renderer install "
        "mesa-vulkan-drivers, which provides lavapipe)");
  std::vector<VkPhysicalDeviceProperties> props(devices.size());
  for (size_t i = 0; i < devices.size(); ++i) vkGetPhysicalDeviceProperties(devices[i], &props[i]);

  auto listing = [&] {
    std::string s;
    for (size_t i = 0; i < devices.size(); ++i)
      s += "\n  " + std::to_string(i) + ": " + props[i].deviceName + " (" +
           deviceTypeName(props[i].deviceType) + ")";
    return s;
  };

  int chosen = -1;
  if (!request.empty()) {
    bool isIndex = std::all_of(request.begin(), request.end(),
                               [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (isIndex) {
      size_t index = std::stoul(request);
      if (index < devices.size()) chosen = static_cast<int>(index);
    } else {
      std::string needle = lower(request);
      for (size_t i = 0; i < devices.size() && chosen < 0; ++i)
        if (lower(props[i].deviceName).find(needle) != std::string::npos)
          chosen = static_cast<int>(i);
    }
    if (chosen < 0)
      throw Error("Vulkan: no device matches '" + request +
                  "' (--device / TESSERA_DEVICE take an index or part of a name); available "
                  "devices:" +
                  listing());
  } else {
    // A real GPU when there is one, else the CPU (lavapipe).
    const VkPhysicalDeviceType order[] = {
        VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU,
        VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU, VK_PHYSICAL_DEVICE_TYPE_CPU,
        VK_PHYSICAL_DEVICE_TYPE_OTHER};
    for (auto type : order) {
      for (size_t i = 0; i < devices.size() && chosen < 0; ++i)
        if (props[i].deviceType == type && props[i].apiVersion >= VK_API_VERSION_1_1)
          chosen = static_cast<int>(i);
      if (chosen >= 0) break;
    }
    if (chosen < 0) throw Error("Vulkan: no device supports Vulkan 1.1; devices:" + listing());
  }
  physical_ = devices[chosen];
  properties_ = props[chosen];
  if (properties_.apiVersion < VK_API_VERSION_1_1)
    throw Error(std::string("Vulkan: device '") + properties_.deviceName +
                "' supports only Vulkan 1.0; Tessera needs 1.1");
  apiVersion_ = std::min(apiVersion_, properties_.apiVersion);
}

void ContextImpl::createDevice() {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
  int family = -1;
  // Prefer a dedicated compute family (async compute on GPUs), else any with compute.
  for (uint32_t i = 0; i < n && family < 0; ++i)
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) &&
        !(families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT))
      family = static_cast<int>(i);
  for (uint32_t i = 0; i < n && family < 0; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) family = static_cast<int>(i);
  if (family < 0)
    throw Error(std::string("Vulkan: device '") + properties_.deviceName +
                "' has no compute queue");
  queueFamily_ = static_cast<uint32_t>(family);
  const uint32_t validBits = families[queueFamily_].timestampValidBits;
  if (validBits > 0 && properties_.limits.timestampPeriod > 0) {
    timestampMask_ = validBits >= 64 ? ~0ull : ((1ull << validBits) - 1);
    timestampPeriodNs_ = properties_.limits.timestampPeriod;
  }

  // Extensions.
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> available(n);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, available.data());
  auto has = [&](const char* name) {
    return std::any_of(available.begin(), available.end(), [&](const VkExtensionProperties& e) {
      return std::strcmp(e.extensionName, name) == 0;
    });
  };
  std::vector<const char*> extensions;
  const bool pushDescriptors =
      !disablePushDescriptors_ && has(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  if (pushDescriptors) extensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  const bool atomicFloat = has(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
  if (atomicFloat) extensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
  creationFeedback_ = apiVersion_ >= VK_API_VERSION_1_3;
  if (!creationFeedback_ && has(VK_EXT_PIPELINE_CREATION_FEEDBACK_EXTENSION_NAME)) {
    extensions.push_back(VK_EXT_PIPELINE_CREATION_FEEDBACK_EXTENSION_NAME);
    creationFeedback_ = true;
  }
  const bool vk12 = apiVersion_ >= VK_API_VERSION_1_2;
  const bool scalarExt = !vk12 && has(VK_EXT_SCALAR_BLOCK_LAYOUT_EXTENSION_NAME);
  if (scalarExt) extensions.push_back(VK_EXT_SCALAR_BLOCK_LAYOUT_EXTENSION_NAME);
  if (has(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME)) {
    extensions.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
    auto hostProps = vkStruct<VkPhysicalDeviceExternalMemoryHostPropertiesEXT>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT);
    auto props2 =
        vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
    props2.pNext = &hostProps;
    vkGetPhysicalDeviceProperties2(physical_, &props2);
    hostImportAlignment_ = size_t(hostProps.minImportedHostPointerAlignment);
  }

  // Features: enable the useful ones the device has (shaders may use them; the validation
  // layer checks that every capability a shader declares is enabled).
  auto atomicFloatFeatures = vkStruct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
  auto scalarFeatures = vkStruct<VkPhysicalDeviceScalarBlockLayoutFeatures>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SCALAR_BLOCK_LAYOUT_FEATURES);
  auto f12 = vkStruct<VkPhysicalDeviceVulkan12Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
  auto f11 = vkStruct<VkPhysicalDeviceVulkan11Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
  auto supported =
      vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  void** tail = &supported.pNext;
  auto chain = [&](auto& s) {
    *tail = &s;
    tail = &s.pNext;
  };
  if (vk12) {
    chain(f11);
    chain(f12);
  } else if (scalarExt) {
    chain(scalarFeatures);
  }
  if (atomicFloat) chain(atomicFloatFeatures);
  vkGetPhysicalDeviceFeatures2(physical_, &supported);

  auto enabled = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  enabled.pNext = supported.pNext;  // the extension structs are enabled as reported, after masking
  auto& core = enabled.features;
  const auto& sc = supported.features;
  core.shaderInt64 = sc.shaderInt64;
  core.shaderInt16 = sc.shaderInt16;
  core.shaderFloat64 = sc.shaderFloat64;
  core.shaderStorageBufferArrayDynamicIndexing = sc.shaderStorageBufferArrayDynamicIndexing;
  core.fragmentStoresAndAtomics = VK_FALSE;
  if (vk12) {
    // Keep only what compute kernels may need; everything else off.
    auto k11 = vkStruct<VkPhysicalDeviceVulkan11Features>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
    k11.pNext = f11.pNext;
    k11.storageBuffer16BitAccess = f11.storageBuffer16BitAccess;
    k11.uniformAndStorageBuffer16BitAccess = f11.uniformAndStorageBuffer16BitAccess;
    k11.variablePointersStorageBuffer = f11.variablePointersStorageBuffer;
    k11.variablePointers = f11.variablePointers;
    f11 = k11;
    auto k12 = vkStruct<VkPhysicalDeviceVulkan12Features>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    k12.pNext = f12.pNext;
    k12.storageBuffer8BitAccess = f12.storageBuffer8BitAccess;
    k12.uniformAndStorageBuffer8BitAccess = f12.uniformAndStorageBuffer8BitAccess;
    k12.shaderBufferInt64Atomics = f12.shaderBufferInt64Atomics;
    int64Atomics_ = sc.shaderInt64 && f12.shaderBufferInt64Atomics;
    k12.shaderSharedInt64Atomics = f12.shaderSharedInt64Atomics;
    k12.shaderFloat16 = f12.shaderFloat16;
    k12.shaderInt8 = f12.shaderInt8;
    k12.scalarBlockLayout = f12.scalarBlockLayout;
    k12.uniformBufferStandardLayout = f12.uniformBufferStandardLayout;
    k12.shaderSubgroupExtendedTypes = f12.shaderSubgroupExtendedTypes;
    k12.hostQueryReset = f12.hostQueryReset;
    k12.vulkanMemoryModel = f12.vulkanMemoryModel;
    k12.vulkanMemoryModelDeviceScope = f12.vulkanMemoryModelDeviceScope;
    k12.subgroupBroadcastDynamicId = f12.subgroupBroadcastDynamicId;
    f12 = k12;
  }
  if (atomicFloat) {
    auto k = vkStruct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
    k.pNext = atomicFloatFeatures.pNext;
    k.shaderBufferFloat32Atomics = atomicFloatFeatures.shaderBufferFloat32Atomics;
    k.shaderBufferFloat32AtomicAdd = atomicFloatFeatures.shaderBufferFloat32AtomicAdd;
    k.shaderSharedFloat32Atomics = atomicFloatFeatures.shaderSharedFloat32Atomics;
    k.shaderSharedFloat32AtomicAdd = atomicFloatFeatures.shaderSharedFloat32AtomicAdd;
    atomicFloatFeatures = k;
  }

  const float priority = 1.0f;
  auto queueInfo = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;
  auto info = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  info.pNext = &enabled;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  check(vkCreateDevice(physical_, &info, nullptr, &device_), "vkCreateDevice");
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  if (pushDescriptors)
    pushDescriptor_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
  if (hostImportAlignment_)
    hostImportPointerProperties_ = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
        vkGetDeviceProcAddr(device_, "vkGetMemoryHostPointerPropertiesEXT"));

  auto subgroup = vkStruct<VkPhysicalDeviceSubgroupProperties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES);
  auto props2 =
      vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  auto maintenance3 = vkStruct<VkPhysicalDeviceMaintenance3Properties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES);
  subgroup.pNext = &maintenance3;
  props2.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(physical_, &props2);
  subgroupSize_ = std::max(1u, subgroup.subgroupSize);
  subgroupArithmetic_ = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) != 0 &&
                        (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT) != 0;
  maxAllocationBytes_ = maintenance3.maxMemoryAllocationSize ? maintenance3.maxMemoryAllocationSize
                                                             : ~VkDeviceSize(0);
}

void ContextImpl::choseMemoryTypes() {
  vkGetPhysicalDeviceMemoryProperties(physical_, &memoryProperties_);
  // On CPUs and integrated GPUs device memory is host memory: map it directly and skip staging.
  preferHostVisibleDevice_ = properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
                             properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU;
}

uint32_t ContextImpl::memoryTypeFor(uint32_t typeBits, bool forStaging) const {
  const VkMemoryPropertyFlags hostMask =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  struct Preference {
    VkMemoryPropertyFlags required, avoid;
  };
  std::vector<Preference> prefs;
  if (forStaging) {
    prefs = {{hostMask | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0}, {hostMask, 0}};
  } else if (preferHostVisibleDevice_) {
    prefs = {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | hostMask, 0},
             {hostMask, 0},
             {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0}};
  } else {
    prefs = {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT},
             {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0},
             {0, 0}};
  }
  for (const auto& p : prefs)
    for (uint32_t i = 0; i < memoryProperties_.memoryTypeCount; ++i) {
      auto flags = memoryProperties_.memoryTypes[i].propertyFlags;
      if ((typeBits & (1u << i)) && (flags & p.required) == p.required && !(flags & p.avoid))
        return i;
    }
  throw Error("Vulkan: no suitable memory type for a buffer");
}

// ---------------------------------------------------------------------------------------------
// Pipeline cache on disk

void ContextImpl::loadPipelineCache(const std::string& dir) {
  // Vulkan's own cache header: length, version, vendor, device, pipelineCacheUUID.
  expectedCacheHeader_.resize(16 + VK_UUID_SIZE);
  uint32_t header[4] = {16 + VK_UUID_SIZE, VK_PIPELINE_CACHE_HEADER_VERSION_ONE,
                        properties_.vendorID, properties_.deviceID};
  std::memcpy(expectedCacheHeader_.data(), header, 16);
  std::memcpy(expectedCacheHeader_.data() + 16, properties_.pipelineCacheUUID, VK_UUID_SIZE);
  // One file per device/driver build, so switching devices never discards the other's cache.
  uint64_t key = spirv::hash64(expectedCacheHeader_.data(), expectedCacheHeader_.size());
  key = spirv::hash64(&properties_.driverVersion, sizeof properties_.driverVersion, key);
  char name[48];
  std::snprintf(name, sizeof name, "pipelines-%016llx.bin", static_cast<unsigned long long>(key));
  pipelineCachePath_ = dir + "/" + name;

  std::vector<char> initial;
  if (auto data = spirv::readFile(pipelineCachePath_)) {
    if (data->size() >= expectedCacheHeader_.size() &&
        std::equal(expectedCacheHeader_.begin(), expectedCacheHeader_.end(), data->begin()))
      initial = std::move(*data);  // else foreign or damaged: ignored, rewritten at save
  }
  auto info = vkStruct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = initial.size();
  info.pInitialData = initial.empty() ? nullptr : initial.data();
  if (vkCreatePipelineCache(device_, &info, nullptr, &pipelineCache_) != VK_SUCCESS) {
    info.initialDataSize = 0;  // a driver that rejects the data still gets an empty cache
    info.pInitialData = nullptr;
    check(vkCreatePipelineCache(device_, &info, nullptr, &pipelineCache_), "vkCreatePipelineCache");
  }
  pipelineStats_.cacheFileBytesLoaded = initial.size();
}

void ContextImpl::savePipelineCache() {
  std::lock_guard lock(pipelineMutex_);
  if (!pipelineCache_ || pipelinesBuiltSinceSave_ == 0 || deviceLost_) return;
  // Merge what other processes saved meanwhile, so parallel runs do not drop each other's work.
  if (auto data = spirv::readFile(pipelineCachePath_)) {
    if (data->size() >= expectedCacheHeader_.size() &&
        std::equal(expectedCacheHeader_.begin(), expectedCacheHeader_.end(), data->begin())) {
      auto info = vkStruct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
      info.initialDataSize = data->size();
      info.pInitialData = data->data();
      VkPipelineCache other = VK_NULL_HANDLE;
      if (vkCreatePipelineCache(device_, &info, nullptr, &other) == VK_SUCCESS) {
        vkMergePipelineCaches(device_, pipelineCache_, 1, &other);
        vkDestroyPipelineCache(device_, other, nullptr);
      }
    }
  }
  size_t size = 0;
  if (vkGetPipelineCacheData(device_, pipelineCache_, &size, nullptr) != VK_SUCCESS || size == 0)
    return;
  std::vector<char> data(size);
  if (vkGetPipelineCacheData(device_, pipelineCache_, &size, data.data()) != VK_SUCCESS) return;
  data.resize(size);
  if (spirv::writeFileAtomically(pipelineCachePath_, data.data(), data.size())) {
    pipelinesBuiltSinceSave_ = 0;
    pipelineStats_.cacheFileBytesSaved = data.size();
  }
}

ContextImpl::~ContextImpl() {
  if (hung_) {
    std::fprintf(stderr,
                 "tessera: GPU work did not finish; its Vulkan objects are left to process exit\n");
    detachBuffers();
    return;
  }
  if (device_ && !deviceLost_) vkDeviceWaitIdle(device_);
  try {
    savePipelineCache();
  } catch (...) {
  }
  staging_ = Buffer();
  for (auto& [key, p] : pipelines_) vkDestroyPipeline(device_, p->pipeline, nullptr);
  pipelines_.clear();
  for (auto& [key, l] : layouts_) {
    vkDestroyPipelineLayout(device_, l->layout, nullptr);
    vkDestroyDescriptorSetLayout(device_, l->setLayout, nullptr);
  }
  if (pipelineCache_) vkDestroyPipelineCache(device_, pipelineCache_, nullptr);
  for (auto& f : allFrames_) {
    for (auto pool : f->descriptorPools) vkDestroyDescriptorPool(device_, pool, nullptr);
    for (auto pool : f->queryPools) vkDestroyQueryPool(device_, pool, nullptr);
    vkDestroyFence(device_, f->fence, nullptr);
    vkDestroyCommandPool(device_, f->pool, nullptr);
  }
  if (liveBuffers_ > 0)
    std::fprintf(stderr, "tessera: warning: %zu GPU buffers outlive their Vulkan context\n",
                 liveBuffers_);
  detachBuffers();  // their destructors then only free their handles
  for (auto& b : blocks_) freeBlockMemory(*b);
  if (device_) vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

// ---------------------------------------------------------------------------------------------
// Buffers

Allocation ContextImpl::allocate(const VkMemoryRequirements& req, uint32_t memoryType) {
  const VkDeviceSize align = std::max<VkDeviceSize>(req.alignment, 16);
  const VkDeviceSize size = alignUp(req.size, align);
  std::lock_guard lock(memoryMutex_);
  // First fit in any block of the type, large requests included: a block that held the
  // frame's point batches is then reused by the hider's sample buffers. Memory the process has
  // touched before is much cheaper than fresh memory (the kernel zeroes each new page: about 1
  // ms per MiB on the CI machines, without huge pages several), so a range wholly below a
  // block's high-water mark is taken first, before a block's never-used tail (the 1080p
  // frame's micropolygon rectangles landed in a fresh tail beside the freed point batches).
  // A large request that finds no used range takes the host reserve, touched while the driver
  // loaded (importReserve), before a fresh tail.
  const bool reserve = reserveApplies(size) && HostReserve::global().holds(size);
  for (bool reusedOnly : {true, false})
    for (auto& block : blocks_) {
      if (!reusedOnly && reserve) break;
      if (block->memoryType != memoryType) continue;
      for (auto it = block->freeRanges.begin(); it != block->freeRanges.end(); ++it) {
        const VkDeviceSize start = it->first, end = it->first + it->second;
        const VkDeviceSize aligned = alignUp(start, align);
        if (aligned + size > end || (reusedOnly && aligned + size > block->everUsedEnd)) continue;
        block->freeRanges.erase(it);
        if (aligned > start) block->freeRanges[start] = aligned - start;
        if (aligned + size < end) block->freeRanges[aligned + size] = end - (aligned + size);
        block->used += size;
        block->everUsedEnd = std::max(block->everUsedEnd, aligned + size);
        return {block.get(), aligned, size};
      }
    }
  // Nothing fits: the empty blocks of the type are smaller than the request (an empty block at
  // least as large would have held it), so they go before a new one is allocated and memory
  // stays bounded by the live buffers plus the blocks kept for reuse.
  for (auto it = blocks_.begin(); it != blocks_.end();) {
    if ((*it)->memoryType == memoryType && (*it)->used == 0) {
      freeBlockMemory(**it);
      deviceBytes_ -= (*it)->size;
      it = blocks_.erase(it);
    } else {
      ++it;
    }
  }
  auto block = std::make_unique<MemoryBlock>();
  // Large requests get a block of their own size (rounded to whole huge pages), later shared.
  block->size = size > kBlockSize / 2 ? alignUp(size, VkDeviceSize(2) << 20) : kBlockSize;
  block->memoryType = memoryType;
  // Too large for the device at all: say so instead of asking the driver (the validation layer
  // rejects allocations larger than the heap).
  const VkDeviceSize heapBytes =
      memoryProperties_.memoryHeaps[memoryProperties_.memoryTypes[memoryType].heapIndex].size;
  if (size > heapBytes || size > maxAllocationBytes_)
    throw Error("Vulkan: out of GPU memory: a buffer of " + std::to_string(size >> 20) +
                " MiB is larger than the device allows (memory heap " +
                std::to_string(heapBytes >> 20) + " MiB, largest allocation " +
                std::to_string(std::min(heapBytes, maxAllocationBytes_) >> 20) + " MiB)");
  block->size = std::min({block->size, heapBytes, maxAllocationBytes_});
  auto info = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  info.allocationSize = block->size;
  info.memoryTypeIndex = memoryType;
  VkResult r = importReserve(*block, size)
                   ? VK_SUCCESS
                   : vkAllocateMemory(device_, &info, nullptr, &block->memory);
  if (r != VK_SUCCESS)
    fail(r, "vkAllocateMemory of " + std::to_string(block->size >> 20) + " MiB (" +
                std::to_string(deviceBytes_ >> 20) + " MiB already allocated)");
  // Only coherent memory is mapped: transfers through the map then need no flushes.
  const VkMemoryPropertyFlags coherentHost =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  if (block->reserve) {
    block->mapped = static_cast<char*>(block->reserve);  // (host memory: already mapped)
  } else if ((memoryProperties_.memoryTypes[memoryType].propertyFlags & coherentHost) ==
             coherentHost) {
    void* p = nullptr;
    r = vkMapMemory(device_, block->memory, 0, VK_WHOLE_SIZE, 0, &p);
    if (r != VK_SUCCESS) {
      vkFreeMemory(device_, block->memory, nullptr);
      fail(r, "vkMapMemory");
    }
    block->mapped = static_cast<char*>(p);
    // lavapipe's device memory is ordinary process memory, first touched by our uploads or by
    // the GPU threads: on VMs a 4 KiB page fault costs ~30 us, huge pages make that first
    // touch run at memset speed (vk::adviseHugePages, shared with HostVector).
    if (properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) adviseHugePages(p, block->size);
  }
  if (size < block->size) block->freeRanges[size] = block->size - size;
  block->used = size;
  block->everUsedEnd = size;
  deviceBytes_ += block->size;
  peakDeviceBytes_ = std::max(peakDeviceBytes_, deviceBytes_);
  blocks_.push_back(std::move(block));
  return {blocks_.back().get(), 0, size};
}

bool ContextImpl::importReserve(MemoryBlock& block, VkDeviceSize request) {
  if (!reserveApplies(request) || block.size % hostImportAlignment_ != 0) return false;
  void* host = HostReserve::global().take(block.size);
  if (!host) return false;
  auto properties = vkStruct<VkMemoryHostPointerPropertiesEXT>(
      VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT);
  auto import = vkStruct<VkImportMemoryHostPointerInfoEXT>(
      VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT);
  import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  import.pHostPointer = host;
  auto alloc = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  alloc.pNext = &import;
  alloc.allocationSize = block.size;
  alloc.memoryTypeIndex = block.memoryType;
  if (hostImportPointerProperties_(device_, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT,
                                   host, &properties) != VK_SUCCESS ||
      !(properties.memoryTypeBits & (1u << block.memoryType)) ||
      vkAllocateMemory(device_, &alloc, nullptr, &block.memory) != VK_SUCCESS) {
    HostReserve::release(host, block.size);
    block.memory = VK_NULL_HANDLE;
    return false;
  }
  block.reserve = host;
  return true;
}

void ContextImpl::freeBlockMemory(MemoryBlock& block) {
  vkFreeMemory(device_, block.memory, nullptr);
  block.memory = VK_NULL_HANDLE;
  HostReserve::release(block.reserve, block.size);  // (after the memory that imported it)
  block.reserve = nullptr;
}

void ContextImpl::freeAllocation(const Allocation& a) {
  std::lock_guard lock(memoryMutex_);
  MemoryBlock* block = a.block;
  block->used -= a.size;
  auto [it, inserted] = block->freeRanges.emplace(a.offset, a.size);
  // Coalesce with the following and the preceding free range.
  auto next = std::next(it);
  if (next != block->freeRanges.end() && it->first + it->second == next->first) {
    it->second += next->second;
    block->freeRanges.erase(next);
  }
  if (it != block->freeRanges.begin()) {
    auto prev = std::prev(it);
    if (prev->first + prev->second == it->first) {
      prev->second += it->second;
      block->freeRanges.erase(it);
    }
  }
  // Empty blocks are kept for reuse (allocate() releases them when a request outgrows them),
  // up to kKeptEmptyBytes in all.
  if (block->used != 0) return;
  size_t keptEmpty = 0;
  for (const auto& b : blocks_)
    if (b.get() != block && b->used == 0) keptEmpty += b->size;
  if (keptEmpty + block->size <= kKeptEmptyBytes) return;
  freeBlockMemory(*block);
  deviceBytes_ -= block->size;
  blocks_.erase(std::find_if(blocks_.begin(), blocks_.end(),
                             [&](const auto& b) { return b.get() == block; }));
}

Buffer ContextImpl::createBuffer(size_t bytes, const char* debugName) {
  checkAlive();
  auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = std::max<size_t>(bytes, 16);  // Vulkan has no empty buffers
  info.usage = kBufferUsage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  // On a CPU device a block may be imported host memory (importReserve), and a buffer bound
  // to imported memory must say so when it is created.
  auto external = vkStruct<VkExternalMemoryBufferCreateInfo>(
      VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO);
  external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  if (properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU && hostImportAlignment_ != 0)
    info.pNext = &external;
  auto impl = std::make_unique<Buffer::Impl>();
  impl->context = this;
  impl->bytes = bytes;
  VkResult r = vkCreateBuffer(device_, &info, nullptr, &impl->buffer);
  if (r != VK_SUCCESS)
    fail(r, "vkCreateBuffer of " + std::to_string(bytes) + " bytes" +
                (debugName ? std::string(" ('") + debugName + "')" : ""));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, impl->buffer, &req);
  try {
    impl->allocation = allocate(req, memoryTypeFor(req.memoryTypeBits, false));
    check(vkBindBufferMemory(device_, impl->buffer, impl->allocation.block->memory,
                             impl->allocation.offset),
          "vkBindBufferMemory");
  } catch (...) {
    if (impl->allocation.block) freeAllocation(impl->allocation);
    vkDestroyBuffer(device_, impl->buffer, nullptr);
    throw;
  }
  return adopt(std::move(impl), bytes, debugName);
}

// Names a new buffer for the validation layer, counts it live and hands it out. Imported host
// memory is the caller's: it counts as a buffer but not in the device-memory bytes.
Buffer ContextImpl::adopt(std::unique_ptr<Buffer::Impl> impl, size_t bytes, const char* debugName) {
  if (setObjectName_ && debugName) {
    auto name =
        vkStruct<VkDebugUtilsObjectNameInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT);
    name.objectType = VK_OBJECT_TYPE_BUFFER;
    name.objectHandle = reinterpret_cast<uint64_t>(impl->buffer);
    name.pObjectName = debugName;
    setObjectName_(device_, &name);
  }
  {
    std::lock_guard lock(memoryMutex_);
    if (!impl->imported) {
      currentBytes_ += impl->allocation.size;
      peakBytes_ = std::max(peakBytes_, currentBytes_);
    }
    ++liveBuffers_;
    liveImpls_.insert(impl.get());
  }
  Buffer b;
  b.impl_ = impl.release();
  b.size_ = bytes;
  return b;
}

Buffer ContextImpl::importHostMemory(void* host, size_t bytes, const char* debugName) {
  checkAlive();
  const size_t align = hostImportAlignment();
  if (align == 0 || bytes == 0 || reinterpret_cast<uintptr_t>(host) % align != 0 ||
      bytes % align != 0)
    return {};
  auto properties = vkStruct<VkMemoryHostPointerPropertiesEXT>(
      VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT);
  if (hostImportPointerProperties_(device_, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT,
                                   host, &properties) != VK_SUCCESS)
    return {};
  auto external = vkStruct<VkExternalMemoryBufferCreateInfo>(
      VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO);
  external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.pNext = &external;
  info.size = bytes;
  info.usage = kBufferUsage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  auto impl = std::make_unique<Buffer::Impl>();
  impl->context = this;
  impl->bytes = bytes;
  if (vkCreateBuffer(device_, &info, nullptr, &impl->buffer) != VK_SUCCESS) return {};
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, impl->buffer, &req);
  const uint32_t types = req.memoryTypeBits & properties.memoryTypeBits;
  uint32_t type = 0;
  while (type < 32 && !(types & (1u << type))) ++type;
  auto import = vkStruct<VkImportMemoryHostPointerInfoEXT>(
      VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT);
  import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  import.pHostPointer = host;
  auto alloc = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  alloc.pNext = &import;
  alloc.allocationSize = bytes;
  alloc.memoryTypeIndex = type;
  auto block = std::make_unique<MemoryBlock>();
  block->size = bytes;
  block->memoryType = type;
  block->mapped = static_cast<char*>(host);
  if (type == 32 || req.size > bytes ||
      vkAllocateMemory(device_, &alloc, nullptr, &block->memory) != VK_SUCCESS) {
    vkDestroyBuffer(device_, impl->buffer, nullptr);
    return {};  // the caller downloads instead
  }
  if (vkBindBufferMemory(device_, impl->buffer, block->memory, 0) != VK_SUCCESS) {
    vkDestroyBuffer(device_, impl->buffer, nullptr);
    vkFreeMemory(device_, block->memory, nullptr);
    return {};
  }
  impl->allocation = {block.get(), 0, bytes};
  impl->imported = std::move(block);
  return adopt(std::move(impl), bytes, debugName);
}

void ContextImpl::releaseBuffer(Buffer::Impl* impl) noexcept {
  {
    std::lock_guard lock(memoryMutex_);
    liveImpls_.erase(impl);
  }
  if (hung_) return;  // the GPU may still write it
  impl->destroyViews(device_);
  vkDestroyBuffer(device_, impl->buffer, nullptr);
  if (impl->imported) {
    vkFreeMemory(device_, impl->imported->memory, nullptr);
    std::lock_guard lock(memoryMutex_);
    --liveBuffers_;
    return;
  }
  freeAllocation(impl->allocation);
  std::lock_guard lock(memoryMutex_);
  currentBytes_ -= impl->allocation.size;
  --liveBuffers_;
}

VkBufferView ContextImpl::texelView(Buffer::Impl& buffer, VkDeviceSize offset, VkDeviceSize range,
                                    VkFormat format) {
  std::lock_guard lock(buffer.viewMutex);
  for (const auto& v : buffer.views)
    if (v.offset == offset && v.range == range && v.format == format) return v.view;
  auto info = vkStruct<VkBufferViewCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO);
  info.buffer = buffer.buffer;
  info.format = format;
  info.offset = offset;
  info.range = range;
  VkBufferView view = VK_NULL_HANDLE;
  check(vkCreateBufferView(device_, &info, nullptr, &view), "vkCreateBufferView");
  buffer.views.push_back({offset, range, format, view});
  return view;
}

MemoryStats ContextImpl::memoryStats() const {
  std::lock_guard lock(memoryMutex_);
  MemoryStats s;
  s.currentBytes = currentBytes_;
  s.peakBytes = peakBytes_;
  s.deviceBytes = deviceBytes_;
  s.peakDeviceBytes = peakDeviceBytes_;
  s.blocks = blocks_.size();
  s.buffers = liveBuffers_;
  for (const auto& b : blocks_)
    for (const auto& [offset, bytes] : b->freeRanges) {
      s.largestFreeBytes = std::max<size_t>(s.largestFreeBytes, bytes);
      if (offset < b->everUsedEnd)
        s.largestReusedFreeBytes = std::max<size_t>(
            s.largestReusedFreeBytes, std::min(offset + bytes, b->everUsedEnd) - offset);
    }
  return s;
}

static void checkRange(const Buffer& b, size_t offset, size_t bytes, const char* what) {
  if (!b.impl())
    throw Error(std::string(what) + ": buffer is empty (default-constructed or moved from)");
  if (offset > b.size() || bytes > b.size() - offset)
    throw Error(std::string(what) + ": range [" + std::to_string(offset) + ", " +
                std::to_string(offset + bytes) + ") is outside the buffer of " +
                std::to_string(b.size()) + " bytes");
}

void ContextImpl::upload(const Buffer& dst, const void* data, size_t bytes, size_t dstOffset) {
  checkAlive();
  checkRange(dst, dstOffset, bytes, "upload");
  if (bytes == 0) return;
  if (char* p = forceStaging_ ? nullptr : dst.impl()->mapped()) {
    std::memcpy(p + dstOffset, data, bytes);  // coherent memory: visible to the next submit
    return;
  }
  stagedTransfer(dst, dstOffset, const_cast<void*>(data), bytes, true);
}

void ContextImpl::download(const Buffer& src, void* data, size_t bytes, size_t srcOffset) {
  checkAlive();
  checkRange(src, srcOffset, bytes, "download");
  if (bytes == 0) return;
  if (const char* p = forceStaging_ ? nullptr : src.impl()->mapped()) {
    std::memcpy(data, p + srcOffset, bytes);
    return;
  }
  stagedTransfer(src, srcOffset, data, bytes, false);
}

void ContextImpl::stagedTransfer(const Buffer& buffer, size_t offset, void* hostData, size_t bytes,
                                 bool toDevice) {
  std::lock_guard lock(stagingMutex_);
  if (!staging_) {
    // Host-visible staging memory, bound like any buffer but from the staging memory type.
    auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
    info.size = kStagingBytes;
    info.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    auto impl = std::make_unique<Buffer::Impl>();
    impl->context = this;
    impl->bytes = kStagingBytes;
    check(vkCreateBuffer(device_, &info, nullptr, &impl->buffer), "vkCreateBuffer (staging)");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device_, impl->buffer, &req);
    impl->allocation = allocate(req, memoryTypeFor(req.memoryTypeBits, true));
    check(vkBindBufferMemory(device_, impl->buffer, impl->allocation.block->memory,
                             impl->allocation.offset),
          "vkBindBufferMemory (staging)");
    {
      std::lock_guard mlock(memoryMutex_);
      currentBytes_ += impl->allocation.size;
      peakBytes_ = std::max(peakBytes_, currentBytes_);
      ++liveBuffers_;
      liveImpls_.insert(impl.get());
    }
    staging_.impl_ = impl.release();
    staging_.size_ = kStagingBytes;
  }
  char* mapped = staging_.impl()->mapped();
  char* host = static_cast<char*>(hostData);
  Frame* frame = acquireFrame();
  try {
    for (size_t done = 0; done < bytes; done += kStagingBytes) {
      const size_t n = std::min<size_t>(kStagingBytes, bytes - done);
      if (toDevice) std::memcpy(mapped, host + done, n);
      startRecording(*frame);
      VkBufferCopy region{};
      region.size = n;
      if (toDevice) {
        region.dstOffset = offset + done;
        vkCmdCopyBuffer(frame->cmd, staging_.impl()->buffer, buffer.impl()->buffer, 1, &region);
      } else {
        region.srcOffset = offset + done;
        vkCmdCopyBuffer(frame->cmd, buffer.impl()->buffer, staging_.impl()->buffer, 1, &region);
      }
      frame->empty = false;
      submitAndWait(*frame, toDevice ? "upload" : "download");
      if (!toDevice) std::memcpy(host + done, mapped, n);
    }
  } catch (...) {
    releaseFrame(frame);
    throw;
  }
  releaseFrame(frame);
}

Buffer::Buffer(Buffer&& o) noexcept : impl_(o.impl_), size_(o.size_) {
  o.impl_ = nullptr;
  o.size_ = 0;
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    if (impl_) {
      if (impl_->context) impl_->context->releaseBuffer(impl_);
      delete impl_;
    }
    impl_ = o.impl_;
    size_ = o.size_;
    o.impl_ = nullptr;
    o.size_ = 0;
  }
  return *this;
}

Buffer::~Buffer() {
  if (impl_) {
    if (impl_->context) impl_->context->releaseBuffer(impl_);
    delete impl_;
  }
}

// ---------------------------------------------------------------------------------------------
// Pipelines

const PipelineLayout& ContextImpl::layoutFor(const std::vector<BindingKind>& kinds,
                                             uint32_t pushBytes) {
  // Called with pipelineMutex_ held.
  const uint32_t pushRange = (pushBytes + 3) / 4 * 4;
  const uint32_t numBuffers = static_cast<uint32_t>(kinds.size());
  auto& slot = layouts_[{kinds, pushRange}];
  if (slot) return *slot;
  auto layout = std::make_unique<PipelineLayout>();
  layout->kinds = kinds;
  layout->pushRangeBytes = pushRange;
  std::vector<VkDescriptorSetLayoutBinding> bindings(numBuffers);
  for (uint32_t i = 0; i < numBuffers; ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = kinds[i] == BindingKind::Storage
                                     ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                     : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  auto setInfo = vkStruct<VkDescriptorSetLayoutCreateInfo>(
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  if (pushDescriptor_) setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = numBuffers;
  setInfo.pBindings = bindings.data();
  check(vkCreateDescriptorSetLayout(device_, &setInfo, nullptr, &layout->setLayout),
        "vkCreateDescriptorSetLayout");
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushRange};
  auto info = vkStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  info.setLayoutCount = 1;
  info.pSetLayouts = &layout->setLayout;
  info.pushConstantRangeCount = pushRange ? 1 : 0;
  info.pPushConstantRanges = &range;
  VkResult r = vkCreatePipelineLayout(device_, &info, nullptr, &layout->layout);
  if (r != VK_SUCCESS) {
    vkDestroyDescriptorSetLayout(device_, layout->setLayout, nullptr);
    fail(r, "vkCreatePipelineLayout");
  }
  slot = std::move(layout);
  return *slot;
}

std::shared_ptr<Pipeline> ContextImpl::pipeline(const PipelineDesc& desc) {
  checkAlive();
  const std::string label = "pipeline '" + desc.name + "'";
  if (desc.spirv.size() < 5 || desc.spirv[0] != 0x07230203u)
    throw Error(label + ": not a SPIR-V module (" + std::to_string(desc.spirv.size()) + " words)");
  const uint32_t maxPush = std::min(kMaxPushBytes, properties_.limits.maxPushConstantsSize);
  if (desc.pushConstantBytes > maxPush)
    throw Error(label + ": " + std::to_string(desc.pushConstantBytes) +
                " push-constant bytes exceed the limit of " + std::to_string(maxPush));
  if (!desc.bindingKinds.empty() && desc.bindingKinds.size() != desc.numBuffers)
    throw Error(label + ": " + std::to_string(desc.bindingKinds.size()) + " binding kinds for " +
                std::to_string(desc.numBuffers) + " bindings");
  std::vector<BindingKind> kinds = desc.bindingKinds;
  kinds.resize(desc.numBuffers, BindingKind::Storage);
  // Each kind against its own per-stage limit (uniform texel buffers count as sampled images);
  // a push-descriptor set holds 32 descriptors of any kind.
  const auto storage = uint32_t(std::count(kinds.begin(), kinds.end(), BindingKind::Storage));
  const uint32_t texel = desc.numBuffers - storage;
  const auto& limits = properties_.limits;
  if (storage > limits.maxPerStageDescriptorStorageBuffers)
    throw Error(label + ": " + std::to_string(storage) +
                " storage buffers exceed the device limit of " +
                std::to_string(limits.maxPerStageDescriptorStorageBuffers));
  if (texel > limits.maxPerStageDescriptorSampledImages)
    throw Error(label + ": " + std::to_string(texel) +
                " texel buffers exceed the device limit of " +
                std::to_string(limits.maxPerStageDescriptorSampledImages));
  if (pushDescriptor_ && desc.numBuffers > 32)
    throw Error(label + ": " + std::to_string(desc.numBuffers) +
                " bindings exceed the push-descriptor limit of 32");

  uint64_t key = spirv::hash64(desc.spirv.data(), desc.spirv.size() * 4);
  const uint32_t shape[2] = {desc.numBuffers, desc.pushConstantBytes};
  key = spirv::hash64(shape, sizeof shape, key);
  key = spirv::hash64(kinds.data(), kinds.size(), key);
  const PipelineLayout* layout;
  {
    std::lock_guard lock(pipelineMutex_);
    if (auto it = pipelines_.find(key); it != pipelines_.end()) {
      ++pipelineStats_.memoHits;
      return it->second;
    }
    layout = &layoutFor(kinds, desc.pushConstantBytes);
  }

  // Built outside the lock so threads compile different pipelines in parallel
  // (VkPipelineCache is internally synchronised).
  const auto start = std::chrono::steady_clock::now();
  auto moduleInfo = vkStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  moduleInfo.codeSize = desc.spirv.size() * 4;
  moduleInfo.pCode = desc.spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VkResult r = vkCreateShaderModule(device_, &moduleInfo, nullptr, &module);
  if (r != VK_SUCCESS) fail(r, label + ": vkCreateShaderModule");

  VkPipelineCreationFeedback feedback{}, stageFeedback{};
  auto feedbackInfo = vkStruct<VkPipelineCreationFeedbackCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_CREATION_FEEDBACK_CREATE_INFO);
  feedbackInfo.pPipelineCreationFeedback = &feedback;
  feedbackInfo.pipelineStageCreationFeedbackCount = 1;
  feedbackInfo.pPipelineStageCreationFeedbacks = &stageFeedback;

  auto info = vkStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  if (creationFeedback_) info.pNext = &feedbackInfo;
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.layout = layout->layout;
  auto p = std::make_shared<PipelineImpl>();
  p->name_ = desc.name;
  p->layout = layout;
  p->pushConstantBytes = desc.pushConstantBytes;
  r = vkCreateComputePipelines(device_, pipelineCache_, 1, &info, nullptr, &p->pipeline);
  vkDestroyShaderModule(device_, module, nullptr);
  if (r != VK_SUCCESS) {
    if (r == VK_ERROR_DEVICE_LOST) deviceLost_ = true;
    fail(r, "building compute " + label + " (vkCreateComputePipelines)");
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  std::lock_guard lock(pipelineMutex_);
  auto [it, inserted] = pipelines_.emplace(key, p);
  if (!inserted) {  // another thread built the same pipeline meanwhile
    vkDestroyPipeline(device_, p->pipeline, nullptr);
    ++pipelineStats_.memoHits;
    return it->second;
  }
  ++pipelineStats_.created;
  ++pipelinesBuiltSinceSave_;
  pipelineStats_.createMs += ms;
  if (creationFeedback_ && (feedback.flags & VK_PIPELINE_CREATION_FEEDBACK_VALID_BIT) &&
      (feedback.flags & VK_PIPELINE_CREATION_FEEDBACK_APPLICATION_PIPELINE_CACHE_HIT_BIT))
    ++pipelineStats_.cacheHits;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Frames: recycled command pool + fence + query/descriptor pools

Frame* ContextImpl::acquireFrame() {
  {
    std::lock_guard lock(frameMutex_);
    if (!freeFrames_.empty()) {
      Frame* f = freeFrames_.back();
      freeFrames_.pop_back();
      return f;
    }
  }
  auto frame = std::make_unique<Frame>();
  auto poolInfo = vkStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  check(vkCreateCommandPool(device_, &poolInfo, nullptr, &frame->pool), "vkCreateCommandPool");
  auto alloc =
      vkStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  alloc.commandPool = frame->pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkResult r = vkAllocateCommandBuffers(device_, &alloc, &frame->cmd);
  auto fenceInfo = vkStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  if (r == VK_SUCCESS) r = vkCreateFence(device_, &fenceInfo, nullptr, &frame->fence);
  if (r != VK_SUCCESS) {
    vkDestroyCommandPool(device_, frame->pool, nullptr);
    fail(r, "creating a command list");
  }
  std::lock_guard lock(frameMutex_);
  allFrames_.push_back(std::move(frame));
  return allFrames_.back().get();
}

void ContextImpl::releaseFrame(Frame* frame) noexcept {
  try {
    waitFrame(*frame);  // a list destroyed while its async submission runs
  } catch (const Error& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
  }
  if (frame->recording) {
    // Recorded but never submitted: throw the commands away.
    vkEndCommandBuffer(frame->cmd);
    vkResetCommandPool(device_, frame->pool, 0);
    frame->recording = false;
  }
  frame->passes.clear();
  frame->openPasses.clear();
  std::lock_guard lock(frameMutex_);
  freeFrames_.push_back(frame);
}

void ContextImpl::startRecording(Frame& frame) {
  if (frame.recording) return;
  checkAlive();
  waitFrame(frame);  // reusing a list whose async submission may still run
  check(vkResetCommandPool(device_, frame.pool, 0), "vkResetCommandPool");
  for (auto pool : frame.descriptorPools) vkResetDescriptorPool(device_, pool, 0);
  frame.descriptorPoolInUse = 0;
  frame.queriesUsed = 0;
  frame.passes.clear();
  frame.openPasses.clear();
  frame.boundPipeline = VK_NULL_HANDLE;
  frame.empty = true;
  auto info = vkStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(frame.cmd, &info), "vkBeginCommandBuffer");
  frame.recording = true;
}

VkQueryPool ContextImpl::queryPoolFor(Frame& frame, uint32_t query) {
  const uint32_t index = query / kQueriesPerPool;
  if (index >= frame.queryPools.size()) {
    auto info = vkStruct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = kQueriesPerPool;
    VkQueryPool pool = VK_NULL_HANDLE;
    check(vkCreateQueryPool(device_, &info, nullptr, &pool), "vkCreateQueryPool");
    frame.queryPools.push_back(pool);
  }
  VkQueryPool pool = frame.queryPools[index];
  // Queries must be reset before their first write in each recording.
  if (query % kQueriesPerPool == 0) vkCmdResetQueryPool(frame.cmd, pool, 0, kQueriesPerPool);
  return pool;
}

VkDescriptorSet ContextImpl::allocateSet(Frame& frame, const PipelineLayout& layout) {
  for (;;) {
    if (frame.descriptorPoolInUse == frame.descriptorPools.size()) {
      const VkDescriptorPoolSize sizes[2] = {
          {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerDescriptorPool * 8},
          {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kSetsPerDescriptorPool * 4}};
      auto info =
          vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
      info.maxSets = kSetsPerDescriptorPool;
      info.poolSizeCount = 2;
      info.pPoolSizes = sizes;
      VkDescriptorPool pool = VK_NULL_HANDLE;
      check(vkCreateDescriptorPool(device_, &info, nullptr, &pool), "vkCreateDescriptorPool");
      frame.descriptorPools.push_back(pool);
    }
    auto info =
        vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    info.descriptorPool = frame.descriptorPools[frame.descriptorPoolInUse];
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout.setLayout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkResult r = vkAllocateDescriptorSets(device_, &info, &set);
    if (r == VK_SUCCESS) return set;
    if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL)
      fail(r, "vkAllocateDescriptorSets");
    ++frame.descriptorPoolInUse;  // this pool is full: move on to the next
  }
}

// ---------------------------------------------------------------------------------------------
// Command lists

class CommandListImpl final : public CommandList {
 public:
  CommandListImpl(ContextImpl& context, Frame* frame) : ctx_(context), frame_(frame) {
    ctx_.startRecording(*frame_);
  }
  ~CommandListImpl() override { ctx_.releaseFrame(frame_); }

  void dispatch(const Pipeline& p, std::span<const BufferRange> buffers, const void* push,
                size_t pushBytes, uint32_t gx, uint32_t gy, uint32_t gz) override {
    const PipelineImpl* pipe = checkDispatch(p, buffers, push, pushBytes);
    const std::string& name = pipe->name();
    const auto& limits = ctx_.properties_.limits;
    const uint32_t groups[3] = {gx, gy, gz};
    for (int a = 0; a < 3; ++a)
      if (groups[a] > limits.maxComputeWorkGroupCount[a])
        throw Error("dispatch '" + name + "': " + std::to_string(groups[a]) +
                    " workgroups along axis " + std::to_string(a) + " exceed the device limit of " +
                    std::to_string(limits.maxComputeWorkGroupCount[a]));
    if (gx == 0 || gy == 0 || gz == 0) return;

    bindResources(*pipe, buffers, push, pushBytes);
    vkCmdDispatch(frame_->cmd, gx, gy, gz);
    frame_->empty = false;
  }

  void dispatchIndirect(const Pipeline& p, std::span<const BufferRange> buffers, const void* push,
                        size_t pushBytes, const Buffer& args, size_t argsOffset) override {
    const PipelineImpl* pipe = checkDispatch(p, buffers, push, pushBytes);
    checkRange(args, argsOffset, 12, ("dispatchIndirect '" + pipe->name() + "' arguments").c_str());
    if (argsOffset % 4 != 0)
      throw Error("dispatchIndirect '" + pipe->name() + "': argument offset " +
                  std::to_string(argsOffset) + " is not a multiple of 4");
    bindResources(*pipe, buffers, push, pushBytes);
    vkCmdDispatchIndirect(frame_->cmd, args.impl()->buffer, argsOffset);
    frame_->empty = false;
  }

  void barrier() override {
    ctx_.startRecording(*frame_);
    auto b = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
    b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                      VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                      VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
    const VkPipelineStageFlags stages =
        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    vkCmdPipelineBarrier(frame_->cmd, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1,
                         &b, 0, nullptr, 0, nullptr);
  }

  void copy(const Buffer& src, size_t srcOffset, const Buffer& dst, size_t dstOffset,
            size_t bytes) override {
    ctx_.checkAlive();
    checkRange(src, srcOffset, bytes, "copy (source)");
    checkRange(dst, dstOffset, bytes, "copy (destination)");
    if (bytes == 0) return;
    if (&src == &dst && srcOffset < dstOffset + bytes && dstOffset < srcOffset + bytes)
      throw Error("copy: source and destination ranges overlap");
    ctx_.startRecording(*frame_);
    VkBufferCopy region{srcOffset, dstOffset, bytes};
    vkCmdCopyBuffer(frame_->cmd, src.impl()->buffer, dst.impl()->buffer, 1, &region);
    frame_->empty = false;
  }

  void fill(const Buffer& dst, size_t offset, size_t bytes, uint32_t value) override {
    ctx_.checkAlive();
    checkRange(dst, offset, bytes, "fill");
    if (offset % 4 != 0 || bytes % 4 != 0)
      throw Error("fill: offset " + std::to_string(offset) + " and size " + std::to_string(bytes) +
                  " must be multiples of 4");
    if (bytes == 0) return;
    ctx_.startRecording(*frame_);
    vkCmdFillBuffer(frame_->cmd, dst.impl()->buffer, offset, bytes, value);
    frame_->empty = false;
  }

  void beginPass(const std::string& name) override {
    ctx_.startRecording(*frame_);
    if (!ctx_.hasTimestamps()) return;
    PassRecord pass;
    pass.name = name;
    pass.beginQuery = writeTimestamp();
    frame_->openPasses.push_back(frame_->passes.size());
    frame_->passes.push_back(std::move(pass));
  }

  void endPass() override {
    if (!ctx_.hasTimestamps()) return;
    if (frame_->openPasses.empty()) throw Error("endPass without a matching beginPass");
    ctx_.startRecording(*frame_);
    frame_->passes[frame_->openPasses.back()].endQuery = writeTimestamp();
    frame_->openPasses.pop_back();
  }

  Frame* frame() { return frame_; }

 private:
  const PipelineImpl* checkDispatch(const Pipeline& p, std::span<const BufferRange> buffers,
                                    const void* push, size_t pushBytes) {
    ctx_.checkAlive();
    ctx_.startRecording(*frame_);
    const auto* pipe = dynamic_cast<const PipelineImpl*>(&p);
    if (!pipe) throw Error("dispatch: the pipeline does not belong to this context");
    const std::string& name = pipe->name();
    const PipelineLayout& layout = *pipe->layout;
    if (buffers.size() != layout.kinds.size())
      throw Error("dispatch '" + name + "': " + std::to_string(buffers.size()) +
                  " buffers given, the pipeline has " + std::to_string(layout.kinds.size()));
    if (pushBytes > pipe->pushConstantBytes || (pushBytes > 0 && !push))
      throw Error("dispatch '" + name + "': " + std::to_string(pushBytes) +
                  " push-constant bytes given, the pipeline declares " +
                  std::to_string(pipe->pushConstantBytes));
    return pipe;
  }

  void bindResources(const PipelineImpl& pipeline, std::span<const BufferRange> buffers,
                     const void* push, size_t pushBytes) {
    const PipelineImpl* pipe = &pipeline;
    const std::string& name = pipe->name();
    const PipelineLayout& layout = *pipe->layout;
    const auto& limits = ctx_.properties_.limits;
    infos_.resize(buffers.size());
    views_.assign(buffers.size(), VK_NULL_HANDLE);
    for (size_t i = 0; i < buffers.size(); ++i) {
      const BufferRange& range = buffers[i];
      if (!range.buffer || !range.buffer->impl())
        throw Error("dispatch '" + name + "': binding " + std::to_string(i) + " has no buffer");
      const size_t size = range.buffer->size();
      if (layout.kinds[i] == BindingKind::Storage &&
          range.offset % limits.minStorageBufferOffsetAlignment != 0)
        throw Error("dispatch '" + name + "': binding " + std::to_string(i) + " offset " +
                    std::to_string(range.offset) + " is not a multiple of " +
                    std::to_string(limits.minStorageBufferOffsetAlignment));
      if (range.offset > size || (range.size != ~size_t(0) && range.size > size - range.offset))
        throw Error("dispatch '" + name + "': binding " + std::to_string(i) +
                    " range is outside its buffer of " + std::to_string(size) + " bytes");
      size_t offset = range.offset;
      size_t bytes = range.size == ~size_t(0) ? size - range.offset : range.size;
      if (layout.kinds[i] != BindingKind::Storage) {
        bindTexel(name, i, *range.buffer->impl(), offset, bytes, layout.kinds[i]);
        continue;
      }
      if (bytes > limits.maxStorageBufferRange)
        throw Error("dispatch '" + name + "': binding " + std::to_string(i) + " is " +
                    std::to_string(bytes) + " bytes, over the device's maxStorageBufferRange of " +
                    std::to_string(limits.maxStorageBufferRange) + "; split the work");
      infos_[i].buffer = range.buffer->impl()->buffer;
      infos_[i].offset = offset;
      infos_[i].range = bytes;
      if (bytes == 0) {
        // Vulkan has no empty ranges: bind the (internally non-empty) buffer; nothing is read.
        infos_[i].offset = 0;
        infos_[i].range = VK_WHOLE_SIZE;
      }
    }
    writes_.resize(buffers.size());
    for (size_t i = 0; i < buffers.size(); ++i) {
      writes_[i] = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
      writes_[i].dstBinding = static_cast<uint32_t>(i);
      writes_[i].descriptorCount = 1;
      if (layout.kinds[i] == BindingKind::Storage) {
        writes_[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes_[i].pBufferInfo = &infos_[i];
      } else {
        writes_[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        writes_[i].pTexelBufferView = &views_[i];
      }
    }

    VkCommandBuffer cmd = frame_->cmd;
    if (frame_->boundPipeline != pipe->pipeline) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->pipeline);
      frame_->boundPipeline = pipe->pipeline;
    }
    if (!writes_.empty()) {
      if (ctx_.pushDescriptor_) {
        ctx_.pushDescriptor_(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.layout, 0,
                             static_cast<uint32_t>(writes_.size()), writes_.data());
      } else {
        VkDescriptorSet set = ctx_.allocateSet(*frame_, layout);
        for (auto& w : writes_) w.dstSet = set;
        vkUpdateDescriptorSets(ctx_.device(), static_cast<uint32_t>(writes_.size()), writes_.data(),
                               0, nullptr);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.layout, 0, 1, &set, 0,
                                nullptr);
      }
    }
    if (layout.pushRangeBytes > 0) {
      // Zero-padded to the declared range so the shader never reads undefined constants.
      uint8_t bytes[kMaxPushBytes] = {};
      if (pushBytes) std::memcpy(bytes, push, pushBytes);
      vkCmdPushConstants(cmd, layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, layout.pushRangeBytes,
                         bytes);
    }
  }

  // views_[i] for a texel binding of `bytes` at `offset` (already checked against the buffer).
  void bindTexel(const std::string& name, size_t i, Buffer::Impl& buffer, size_t offset,
                 size_t bytes, BindingKind kind) {
    VkFormat format = VK_FORMAT_R32_SFLOAT;
    size_t texel = 4;
    switch (kind) {
      case BindingKind::TexelR32f:
        break;
      case BindingKind::TexelR32ui:
        format = VK_FORMAT_R32_UINT;
        break;
      case BindingKind::TexelRg32ui:
        format = VK_FORMAT_R32G32_UINT, texel = 8;
        break;
      case BindingKind::TexelRgba32f:
        format = VK_FORMAT_R32G32B32A32_SFLOAT, texel = 16;
        break;
      case BindingKind::TexelRgba32ui:
        format = VK_FORMAT_R32G32B32A32_UINT, texel = 16;
        break;
      case BindingKind::Storage:
        break;
    }
    const std::string what = "dispatch '" + name + "': texel binding " + std::to_string(i);
    if (offset % ctx_.texelBufferOffsetAlignment() != 0)
      throw Error(what + " offset " + std::to_string(offset) + " is not a multiple of " +
                  std::to_string(ctx_.texelBufferOffsetAlignment()));
    size_t texels = bytes / texel;
    if (texels > ctx_.maxTexelBufferElements())
      throw Error(what + " covers " + std::to_string(texels) +
                  " texels, over the device's maxTexelBufferElements of " +
                  std::to_string(ctx_.maxTexelBufferElements()) + "; split the work");
    if (texels == 0) {  // no empty views: one texel of the (internally non-empty) buffer
      offset = 0;
      texels = 1;
    }
    views_[i] = ctx_.texelView(buffer, offset, texels * texel, format);
  }

  uint32_t writeTimestamp() {
    const uint32_t query = frame_->queriesUsed++;
    VkQueryPool pool = ctx_.queryPoolFor(*frame_, query);
    vkCmdWriteTimestamp(frame_->cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool,
                        query % kQueriesPerPool);
    frame_->empty = false;
    return query;
  }

  ContextImpl& ctx_;
  Frame* frame_;
  std::vector<VkDescriptorBufferInfo> infos_;
  std::vector<VkBufferView> views_;
  std::vector<VkWriteDescriptorSet> writes_;
};

std::unique_ptr<CommandList> ContextImpl::begin() {
  checkAlive();
  return std::make_unique<CommandListImpl>(*this, acquireFrame());
}

void ContextImpl::submitFrame(Frame& frame, const char* what) {
  auto toHost = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  // Makes GPU writes visible to host reads of mapped memory after the fence.
  vkCmdPipelineBarrier(frame.cmd,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0, nullptr);
  frame.recording = false;
  check(vkEndCommandBuffer(frame.cmd), "vkEndCommandBuffer");
  auto info = vkStruct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  info.commandBufferCount = 1;
  info.pCommandBuffers = &frame.cmd;
  VkResult r;
  {
    std::lock_guard lock(queueMutex_);
    r = vkQueueSubmit(queue_, 1, &info, frame.fence);
  }
  if (r != VK_SUCCESS) {
    if (r == VK_ERROR_DEVICE_LOST) deviceLost_ = true;
    fail(r, std::string("submitting GPU work (") + what + ")");
  }
  frame.pending = true;
}

// Waits for the frame's submission (if any), then turns its timestamps into pass times.
void ContextImpl::waitFrame(Frame& frame) {
  std::lock_guard waitLock(frame.waitMutex);
  if (!frame.pending) return;
  frame.pending = false;
  if (frame.ticket) {
    std::lock_guard lock(ticketMutex_);
    inFlight_.erase(frame.ticket);
    frame.ticket = 0;
  }
  VkResult r = vkWaitForFences(device_, 1, &frame.fence, VK_TRUE, gpuTimeoutNs_);
  if (r == VK_TIMEOUT) {
    hung_ = true;
    deviceLost_ = true;
    frame.passes.clear();
    throw Error("Vulkan: GPU work did not finish within " +
                std::to_string(gpuTimeoutNs_ / 1'000'000'000ull) +
                " s (a shader in an endless loop?); set TESSERA_GPU_TIMEOUT to allow longer");
  }
  if (r == VK_SUCCESS) r = vkResetFences(device_, 1, &frame.fence);
  if (r != VK_SUCCESS) {
    if (r == VK_ERROR_DEVICE_LOST) deviceLost_ = true;
    frame.passes.clear();
    fail(r, "running GPU work");
  }
  if (frame.passes.empty()) return;
  std::vector<uint64_t> stamps(frame.queriesUsed);
  for (uint32_t first = 0; first < frame.queriesUsed; first += kQueriesPerPool) {
    const uint32_t count = std::min(kQueriesPerPool, frame.queriesUsed - first);
    r = vkGetQueryPoolResults(device_, frame.queryPools[first / kQueriesPerPool], 0, count,
                              count * sizeof(uint64_t), stamps.data() + first, sizeof(uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (r == VK_ERROR_DEVICE_LOST) deviceLost_ = true;
    if (r != VK_SUCCESS) frame.passes.clear();
    check(r, "vkGetQueryPoolResults");
  }
  std::lock_guard lock(passMutex_);
  for (const auto& pass : frame.passes) {
    if (pass.endQuery == ~0u) continue;
    const uint64_t ticks = (stamps[pass.endQuery] - stamps[pass.beginQuery]) & timestampMask_;
    passTimes_.push_back({pass.name, double(ticks) * timestampPeriodNs_ * 1e-6});
  }
  frame.passes.clear();
}

void ContextImpl::submitAndWait(Frame& frame, const char* what) {
  submitFrame(frame, what);
  waitFrame(frame);
}

void ContextImpl::submit(CommandList& commands) {
  const uint64_t ticket = submitAsync(commands);
  wait(ticket);
}

uint64_t ContextImpl::submitAsync(CommandList& commands) {
  checkAlive();
  auto* list = dynamic_cast<CommandListImpl*>(&commands);
  if (!list) throw Error("submit: the command list does not belong to this context");
  Frame& frame = *list->frame();
  waitFrame(frame);                                   // an earlier async submission of this list
  if (!frame.recording || frame.empty) return 0;      // nothing to run
  while (!frame.openPasses.empty()) list->endPass();  // close passes left open
  submitFrame(frame, "submit");
  std::lock_guard lock(ticketMutex_);
  frame.ticket = ++lastTicket_;
  inFlight_[frame.ticket] = &frame;
  return frame.ticket;
}

void ContextImpl::wait(uint64_t ticket) {
  if (ticket == 0) return;
  Frame* frame = nullptr;
  {
    std::lock_guard lock(ticketMutex_);
    auto it = inFlight_.find(ticket);
    if (it == inFlight_.end()) return;  // already waited for
    frame = it->second;
  }
  waitFrame(*frame);
}

std::vector<PassTime> ContextImpl::takePassTimes() {
  std::lock_guard lock(passMutex_);
  std::vector<PassTime> out;
  out.swap(passTimes_);
  return out;
}

}  // namespace tessera::vk
