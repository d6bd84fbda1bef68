#include "runtime/vk/HostReserve.h"

#include <sys/mman.h>

#include <cstdint>

#include "runtime/vk/HostVector.h"

namespace tessera::vk {
namespace {
constexpr size_t kHuge = size_t(2) << 20;
size_t roundUp(size_t n) {
  return (n + kHuge - 1) / kHuge * kHuge;
}
}  // namespace

HostReserve& HostReserve::global() {
  static HostReserve* reserve = new HostReserve;  // (outlives static destructors)
  return *reserve;
}

size_t HostReserve::touch(size_t bytes, const std::function<bool()>& stop) {
  {
    std::lock_guard lock(mutex_);
    if (!base_) {
      const size_t size = roundUp(bytes);
      // Mapped with a huge page of slack, so the reserve starts on a huge-page boundary.
      void* p =
          ::mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) return 0;
      char* start =
          reinterpret_cast<char*>((reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1));
      char* end = start + size;
      char* mapEnd = static_cast<char*>(p) + size + kHuge;
      if (start > p) ::munmap(p, size_t(start - static_cast<char*>(p)));
      if (mapEnd > end) ::munmap(end, size_t(mapEnd - end));
      adviseHugePages(start, size);
      base_ = start;
      size_ = size;
    }
  }
  // A step at a time under the lock, so that take() waits for one step at most.
  for (;;) {
    if (stop()) break;
    std::lock_guard lock(mutex_);
    if (!base_ || touched_ >= size_) break;  // taken meanwhile, or all touched
    // A write per 4 KiB page faults it in (the whole huge page where the kernel backs it so).
    volatile char* page = base_ + touched_;
    for (size_t off = 0; off < kHuge; off += 4096) page[off] = 0;
    touched_ += kHuge;
  }
  std::lock_guard lock(mutex_);
  return touched_;
}

void* HostReserve::take(size_t bytes) {
  std::lock_guard lock(mutex_);
  bytes = roundUp(bytes);
  if (!base_ || bytes > size_) return nullptr;
  if (bytes < size_) ::munmap(base_ + bytes, size_ - bytes);
  void* p = base_;
  base_ = nullptr;
  size_ = touched_ = 0;
  return p;
}

void HostReserve::release(void* p, size_t bytes) {
  if (p) ::munmap(p, roundUp(bytes));
}

bool HostReserve::holds(size_t bytes) const {
  std::lock_guard lock(mutex_);
  return base_ && roundUp(bytes) <= size_;
}

size_t HostReserve::touchedBytes() const {
  std::lock_guard lock(mutex_);
  return touched_;
}

void HostReserve::discard() {
  std::lock_guard lock(mutex_);
  if (base_) ::munmap(base_, size_);
  base_ = nullptr;
  size_ = touched_ = 0;
}

}  // namespace tessera::vk
