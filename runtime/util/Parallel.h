// Fork-join on the machine's cores for the host's frame-level work (quantizing an image,
// compressing its strips, splitting primitives), never for per-point or per-sample work,
// which is the GPU's.
#pragma once

#include <algorithm>
#include <cstddef>
#include <future>
#include <thread>
#include <vector>

namespace tessera {

// Threads worth starting for `most` independent pieces of work: the cores, at most 8 and at
// most `most`, at least 1.
inline size_t hostWorkers(size_t most) {
  return std::clamp<size_t>(std::thread::hardware_concurrency(), 1,
                            std::max<size_t>(std::min<size_t>(most, 8), 1));
}

// Calls fn(part) for every part in [0, parts): part 0 on the calling thread, the others on
// threads of their own. Returns when all are done; an exception of a part is rethrown.
template <class F>
void forEachPart(size_t parts, F&& fn) {
  std::vector<std::future<void>> others;
  for (size_t p = 1; p < parts; ++p)
    others.push_back(std::async(std::launch::async, [&fn, p] { fn(p); }));
  fn(size_t(0));  // if it throws, the futures' destructors wait for the other parts
  for (auto& f : others) f.get();
}

}  // namespace tessera
