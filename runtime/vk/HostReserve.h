// A process-wide reserve of host memory touched ahead of need, for a CPU Vulkan device
// (lavapipe) to import as its first large memory block.
//
// Why: lavapipe's device memory is process memory, and every page the frame's first batch
// touches for the first time costs the kernel's fault and zeroing, on the CI's VMs about 1 ms a
// MiB even with huge pages (a 64 MiB first touch: 80-145 ms; the second pass: 2 ms). The first
// batch's 48 MiB of point rows made its dice pass 30-45 ms instead of 6-8. Meanwhile, before
// the Vulkan device exists, the renderer's thread waits 20-30 ms for the driver to load (LLVM's
// relocations, single-threaded): the reserve is touched in that wait, and the allocator
// imports it (VK_EXT_external_memory_host) instead of allocating fresh memory.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>

namespace tessera::vk {

class HostReserve {
 public:
  static HostReserve& global();
  HostReserve() = default;
  HostReserve(const HostReserve&) = delete;
  HostReserve& operator=(const HostReserve&) = delete;
  ~HostReserve() { discard(); }

  // Maps `bytes` (rounded up to 2 MiB, huge pages advised) where there is no reserve, then
  // touches it 2 MiB at a time, from the start, until all of it is touched, it is taken, or
  // `stop()` returns true (asked before each step). Returns the bytes touched so far.
  size_t touch(size_t bytes, const std::function<bool()>& stop);

  // Hands the reserve's first `bytes` (rounded up to 2 MiB) to the caller, who then owns that
  // mapping (unmap with release(p, bytes)); the rest of the reserve is unmapped, and there is
  // no reserve until the next touch(). nullptr when there is none or it is smaller than
  // `bytes`.
  void* take(size_t bytes);
  // Unmaps memory handed out by take().
  static void release(void* p, size_t bytes);

  size_t touchedBytes() const;
  // Whether take(bytes) would hand memory over now.
  bool holds(size_t bytes) const;
  // Unmaps the reserve nobody took (a GPU device, or a first batch smaller than a block).
  void discard();

 private:
  mutable std::mutex mutex_;
  char* base_ = nullptr;
  size_t size_ = 0, touched_ = 0;
};

}  // namespace tessera::vk
