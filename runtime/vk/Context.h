// The Vulkan compute core: one Context per process. Everything the GPU does goes through
// here (buffers, compute pipelines, dispatches, timing), so no other module includes
// <vulkan/vulkan.h>. Errors are thrown as tessera::vk::Error with a message for the user.
//
// API CONTRACT (docs/ARCHITECTURE.md): other modules code against this header; the owner
// of runtime/vk may extend it but must not change existing signatures.
#pragma once

#include <cstddef>
#include <cstdint>
#include <future>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera::vk {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ContextOptions {
  std::string device;       // substring of the device name or index ("0"); empty: $TESSERA_DEVICE,
                            // then the first discrete/integrated GPU, else lavapipe
  bool validation = false;  // also enabled by TESSERA_VALIDATION=1; messages are counted
  // empty: $TESSERA_CACHE_DIR or $XDG_CACHE_HOME/tessera or ~/.cache/tessera
  std::string pipelineCacheDir;

  // ---- Added by the vk owner ----
  // Also report missing barriers (synchronization validation; slow). Implies validation.
  // Also enabled by TESSERA_VALIDATION=sync.
  bool synchronizationValidation = false;
  // Test hooks: exercise the paths real GPUs take, on lavapipe.
  bool disablePushDescriptors = false;  // descriptor pools even where push descriptors exist
  bool forceStaging = false;            // transfers through staging copies, never a direct map
  // A submission still running after this many seconds is reported as an Error (a shader in
  // an endless loop must not hang the renderer); the context is unusable afterwards.
  // 0: $TESSERA_GPU_TIMEOUT when set, else 600 s.
  double gpuTimeoutSeconds = 0;
};

class Context;
class ContextImpl;

// A device buffer usable as a storage buffer and as transfer source/destination.
// Movable, not copyable; released when destroyed (destroy buffers before their Context).
class Buffer {
 public:
  Buffer() = default;
  Buffer(Buffer&&) noexcept;
  Buffer& operator=(Buffer&&) noexcept;
  ~Buffer();
  size_t size() const { return size_; }
  explicit operator bool() const { return impl_ != nullptr; }
  struct Impl;
  Impl* impl() const { return impl_; }

 private:
  friend class Context;
  friend class ContextImpl;
  Impl* impl_ = nullptr;
  size_t size_ = 0;
};

// A range of a buffer bound to one storage-buffer binding of a pipeline.
struct BufferRange {
  const Buffer* buffer = nullptr;
  size_t offset = 0;
  size_t size = ~size_t(0);                     // whole buffer from offset
  BufferRange(const Buffer& b) : buffer(&b) {}  // NOLINT: implicit on purpose
  BufferRange(const Buffer& b, size_t off, size_t sz) : buffer(&b), offset(off), size(sz) {}
};

// What one binding of a pipeline is (added by the vk owner). A storage buffer is read and
// written lane by lane on lavapipe (a loop with a branch per lane and component); a read-only
// uniform texel buffer (GLSL `samplerBuffer`/`usamplerBuffer` read with texelFetch) is gathered
// for all lanes at once, about 4x cheaper per vec4 there (measured), and goes through the
// texture cache on GPUs. The texel kinds name the view's format.
enum class BindingKind : uint8_t {
  Storage,
  TexelR32f,      // samplerBuffer, .x
  TexelR32ui,     // usamplerBuffer, .x
  TexelRg32ui,    // usamplerBuffer, .xy (e.g. a uint64 as two words, low first)
  TexelRgba32f,   // samplerBuffer
  TexelRgba32ui,  // usamplerBuffer
};

struct PipelineDesc {
  std::string name;                // for messages and timing
  std::vector<uint32_t> spirv;     // compute shader, entry point "main"
  uint32_t numBuffers = 0;         // storage buffers at set 0, bindings 0..numBuffers-1
  uint32_t pushConstantBytes = 0;  // <= 128
  // Added by the vk owner: the kind of each binding 0..numBuffers-1; empty: all Storage.
  // A texel binding's BufferRange offset must be a multiple of texelBufferOffsetAlignment();
  // its size is rounded down to whole texels (a range smaller than one texel binds one texel
  // of the buffer, nothing of which may be read).
  std::vector<BindingKind> bindingKinds;
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  virtual const std::string& name() const = 0;
};

// Records GPU work. Dispatches execute in order; call barrier() between passes that depend
// on each other's results.
class CommandList {
 public:
  virtual ~CommandList() = default;
  virtual void dispatch(const Pipeline& p, std::span<const BufferRange> buffers, const void* push,
                        size_t pushBytes, uint32_t gx, uint32_t gy = 1, uint32_t gz = 1) = 0;
  virtual void barrier() = 0;  // all prior compute/transfer writes visible to later reads
  virtual void copy(const Buffer& src, size_t srcOffset, const Buffer& dst, size_t dstOffset,
                    size_t bytes) = 0;
  virtual void fill(const Buffer& dst, size_t offset, size_t bytes, uint32_t value) = 0;
  // GPU timestamps around a named region; reported by Context::takePassTimes().
  virtual void beginPass(const std::string& name) = 0;
  virtual void endPass() = 0;
  // Added by the vk owner: like dispatch(), with the workgroup counts read by the GPU from
  // three uint32 (x, y, z) at `argsOffset` (a multiple of 4) in `args`, e.g. written by an
  // earlier pass (then call barrier() between). Saves a download + host round trip.
  virtual void dispatchIndirect(const Pipeline& p, std::span<const BufferRange> buffers,
                                const void* push, size_t pushBytes, const Buffer& args,
                                size_t argsOffset) = 0;
};

struct PassTime {
  std::string name;
  double ms;
};

struct MemoryStats {
  size_t currentBytes = 0;  // bytes of live buffers (after alignment)
  size_t peakBytes = 0;     // maximum of currentBytes over the context's life
  // Added by the vk owner: the VkDeviceMemory behind the buffers (blocks are sub-allocated).
  size_t deviceBytes = 0;      // allocated device memory now
  size_t peakDeviceBytes = 0;  // maximum of deviceBytes
  size_t blocks = 0;           // VkDeviceMemory allocations now
  size_t buffers = 0;          // live buffers
  // The largest free range of any block: a buffer up to this size needs no new block (its
  // pages may still be fresh: see largestReusedFreeBytes).
  size_t largestFreeBytes = 0;
  // The largest free range that earlier buffers have occupied (below the highest end of any
  // allocation in its block): a buffer up to this size lands in pages already touched, where
  // a block's never-used tail would be fresh.
  size_t largestReusedFreeBytes = 0;
};

// Pipeline creation counters (added by the vk owner).
struct PipelineStats {
  size_t created = 0;    // VkPipelines built by this context
  size_t memoHits = 0;   // pipeline() calls answered from the in-memory memo
  size_t cacheHits = 0;  // of `created`, those the driver reports as found in the VkPipelineCache
                         // (VK_EXT_pipeline_creation_feedback; 0 where the driver does not say)
  double createMs = 0;   // host time spent in vkCreateComputePipelines
  size_t cacheFileBytesLoaded = 0;  // size of the on-disk pipeline cache read at create()
  size_t cacheFileBytesSaved = 0;   // size written by the last savePipelineCache()
};

class Context {
 public:
  virtual ~Context() = default;
  static std::unique_ptr<Context> create(const ContextOptions& options);
  // Added by the vk owner: starts create() on another thread so the caller can parse input
  // meanwhile (instance creation alone is ~70 ms on lavapipe: the driver's LLVM is loaded).
  // get() on the future rethrows create()'s Error. Calls trimDriverLoading() first, in the
  // caller's thread.
  static std::future<std::unique_ptr<Context>> createAsync(const ContextOptions& options);
  // Start-up: most of Vulkan's on a machine without a GPU is the loader mapping every installed
  // driver (Mesa's Intel and AMD drivers pull in libdrm, wayland, xcb...) to ask each for
  // devices, and Mesa's device-select layer parsing its configuration. Tessera chooses its
  // device itself, so this skips that layer (NODEVICE_SELECT=1) and, where the machine has no
  // GPU device node (/dev/dri/renderD*, /dev/nvidia*, /dev/dxg), loads only the CPU drivers
  // (VK_LOADER_DRIVERS_SELECT). Variables the user set are left alone. Sets environment
  // variables: call it before other threads start (createAsync does).
  static void trimDriverLoading();
  // No GPU device node on this machine (/dev/dri/renderD*, /dev/nvidia*, /dev/dxg, /dev/kfd):
  // the device will be a CPU one (lavapipe).
  static bool cpuOnlyMachine();
  // Requests of more than this get a memory block of their own; on a CPU device such a block
  // is made of HostReserve's memory when the reserve is large enough (HostReserve.h).
  static constexpr size_t kOwnBlockRequestBytes = size_t(32) << 20;

  virtual std::string deviceName() const = 0;
  virtual bool isSoftware() const = 0;  // lavapipe / CPU device
  virtual uint32_t subgroupSize() const = 0;
  // Device features kernels may rely on, as enabled: 64-bit integers with buffer atomics
  // (shaderInt64 + shaderBufferInt64Atomics), subgroup arithmetic in compute shaders.
  virtual bool hasInt64Atomics() const = 0;
  virtual bool hasSubgroupArithmetic() const = 0;

  virtual Buffer createBuffer(size_t bytes, const char* debugName = nullptr) = 0;
  // Synchronous transfers through staging memory (or a direct map on host-visible memory).
  virtual void upload(const Buffer& dst, const void* data, size_t bytes, size_t dstOffset = 0) = 0;
  virtual void download(const Buffer& src, void* data, size_t bytes, size_t srcOffset = 0) = 0;

  // Compute pipeline, built through the on-disk VkPipelineCache; memoised by SPIR-V hash.
  virtual std::shared_ptr<Pipeline> pipeline(const PipelineDesc& desc) = 0;

  virtual std::unique_ptr<CommandList> begin() = 0;
  // Submits and waits. Throws Error on device loss or out-of-memory.
  virtual void submit(CommandList& commands) = 0;

  virtual std::vector<PassTime> takePassTimes() = 0;
  virtual MemoryStats memoryStats() const = 0;
  // Number of validation-layer messages (warnings and errors) seen so far.
  virtual size_t validationMessages() const = 0;

  // ---- Added by the vk owner (additive; existing signatures above are unchanged) ----
  // BufferRange offsets bound to a dispatch must be multiples of this (16 on lavapipe).
  virtual size_t storageBufferOffsetAlignment() const = 0;
  // Largest range one binding may cover (128 MiB on lavapipe); split bigger work.
  virtual size_t maxStorageBufferRange() const = 0;
  // Texel bindings (BindingKind): offset alignment and the most texels one may cover.
  virtual size_t texelBufferOffsetAlignment() const = 0;
  virtual size_t maxTexelBufferElements() const = 0;
  // Largest workgroup count per dispatch along axis 0, 1, 2 (65535 on lavapipe).
  virtual uint32_t maxWorkGroupCount(int axis) const = 0;
  virtual bool hasPushDescriptors() const = 0;  // VK_KHR_push_descriptor in use
  virtual bool hasTimestamps() const = 0;       // beginPass/endPass produce PassTimes
  virtual PipelineStats pipelineStats() const = 0;
  // The on-disk VkPipelineCache file of this device (in ContextOptions.pipelineCacheDir).
  virtual std::string pipelineCachePath() const = 0;
  // Writes the pipeline cache now (also done at destruction) when new pipelines were built.
  virtual void savePipelineCache() = 0;

  // Submits without waiting; returns a ticket for wait() (0: there was nothing to run). Until
  // wait() returns, the GPU may still use the list's buffers: do not upload to, download
  // from, map or destroy them. Recording into, submitting or destroying the same list waits
  // first. submit() is submitAsync() + wait().
  virtual uint64_t submitAsync(CommandList& commands) = 0;
  // Waits for a submission; throws Error like submit(). Its pass times are then available.
  // Waiting twice, or for ticket 0, returns at once.
  virtual void wait(uint64_t ticket) = 0;
  // Host pointer to the buffer's memory where it is host-visible and coherent (lavapipe,
  // integrated GPUs), else nullptr (then use upload/download). Valid for the buffer's life;
  // writes are seen by later submissions, GPU results after submit()/wait() returns.
  virtual void* map(const Buffer& buffer) = 0;

  // A buffer over host memory the caller owns (VK_EXT_external_memory_host): the GPU reads and
  // writes `host` itself, so results need no download and no second frame-sized host array.
  // `host` and `bytes` must be multiples of hostImportAlignment(); the memory must stay mapped
  // until the buffer is destroyed. Returns an empty Buffer where the device cannot import
  // (hostImportAlignment() == 0, or the driver refuses this range): then use download().
  virtual Buffer importHostMemory(void* host, size_t bytes, const char* debugName = nullptr) = 0;
  virtual size_t hostImportAlignment() const = 0;
};

}  // namespace tessera::vk
