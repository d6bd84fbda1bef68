// Host buffers for frame-sized results (pixels read back from the device, quantized display
// data): std::vector with an allocator that maps large arrays with transparent huge pages.
//
// Why: every page a process touches for the first time is zeroed by the kernel. On the
// virtual machines Tessera's CI and users' render farms run on, that costs 1-3 ms per MiB with
// 4 KiB pages (a 1080p RGBA float image and its depth: 41 MB, 120-150 ms measured, more than
// the whole filter pass) and several times less with 2 MiB pages. Small arrays use the heap.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <utility>
#include <vector>

namespace tessera::vk {

// Advises the whole 2 MiB-aligned pages inside [p, p + bytes) for transparent huge pages (only
// whole, aligned huge pages can be backed so); advice only, failure leaves 4 KiB pages.
inline void adviseHugePages(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// ValueInit false: growing a vector leaves the new elements default-initialised (for floats:
// not written), see HostArray.
template <class T, bool ValueInit = true>
struct LargePageAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = LargePageAllocator<U, ValueInit>;
  };
  static constexpr size_t kLargeBytes = size_t(1) << 20;  // mapped (and advised) from here up
  static constexpr size_t kHugePage = size_t(2) << 20;

  LargePageAllocator() = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U, ValueInit>&) noexcept {}

  // resize(n) without a value: value-initialised (zero) elements, or, for HostArray, no write
  // at all: fresh allocations read as zero anyway (mapped pages; the heap path zeroes).
  template <class U>
  void construct(U* p) {
    if constexpr (ValueInit)
      ::new (static_cast<void*>(p)) U();
    else
      ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes) {
      void* p = ::operator new(bytes);
      if constexpr (!ValueInit) std::memset(p, 0, bytes);
      return static_cast<T*>(p);
    }
    // Mapped one huge page larger and trimmed to a huge-page boundary: only whole, aligned
    // 2 MiB ranges can be huge pages.
    const size_t size = roundUp(bytes);
    void* m = ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                     -1, 0);
    if (m == MAP_FAILED) throw std::bad_alloc();
    char* base = static_cast<char*>(m);
    char* p = reinterpret_cast<char*>(roundUp(reinterpret_cast<size_t>(base)));
    if (p > base) ::munmap(base, size_t(p - base));
    if (base + size + kHugePage > p + size)
      ::munmap(p + size, size_t(base + size + kHugePage - (p + size)));
    adviseHugePages(p, size);
    return reinterpret_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) noexcept {
    const size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes)
      ::operator delete(p);
    else
      ::munmap(p, roundUp(bytes));
  }
  template <class U>
  bool operator==(const LargePageAllocator<U, ValueInit>&) const noexcept {
    return true;
  }

 private:
  static size_t roundUp(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
};

template <class T>
using HostVector = std::vector<T, LargePageAllocator<T>>;

// A HostVector for arrays the GPU fills (Context::importHostMemory): resize(n) on a fresh
// array touches no page, so the first touch is the GPU's write instead of a host zero-fill
// followed by a copy. Elements that reuse memory of earlier, larger contents (resize after a
// shrink) keep those old values: resize only fresh arrays, or write every element.
template <class T>
using HostArray = std::vector<T, LargePageAllocator<T, false>>;

}  // namespace tessera::vk
