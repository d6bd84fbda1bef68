// Fork-join on the machine's cores for the host's frame-level work (quantizing an image,
// compressing its strips, splitting primitives, building pipelines beside the frame loop),
// never for per-point or per-sample work, which is the GPU's.
//
// Work goes to threads started ahead (startHostThreads) where one is idle, else to a new
// thread, which stays for later work: creating a thread takes the dynamic loader's lock
// (its thread-local storage), which the Vulkan driver holds for the whole of its start-up
// (lavapipe: 40-60 ms mapping LLVM), so a thread created then waits that long. The CLI starts
// its threads before the driver loads.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace tessera {

// Threads worth starting for `most` independent pieces of work: the cores, at most 8 and at
// most `most`, at least 1.
inline size_t hostWorkers(size_t most) {
  return std::clamp<size_t>(std::thread::hardware_concurrency(), 1,
                            std::max<size_t>(std::min<size_t>(most, 8), 1));
}

namespace detail {
// Idle threads waiting for work, and the work handed to them. Never destroyed: its threads
// live until the process ends (they hold nothing but this queue).
class HostThreads {
 public:
  static HostThreads& get() {
    static HostThreads* threads = new HostThreads;
    return *threads;
  }
  // Runs `task` on an idle thread, or on a new one when none is idle (so work that waits for
  // other work never waits for a thread).
  void run(std::function<void()> task) {
    {
      std::lock_guard lock(mutex_);
      if (idle_ > queue_.size()) {
        queue_.push_back(std::move(task));
        wake_.notify_one();
        return;
      }
    }
    std::thread(&HostThreads::loop, this, std::move(task)).detach();
  }
  // Starts threads until `n` are idle; returns when they are.
  void start(size_t n) {
    std::unique_lock lock(mutex_);
    for (; idle_ + starting_ < n; ++starting_)
      std::thread(&HostThreads::loop, this, nullptr).detach();
    ready_.wait(lock, [&] { return starting_ == 0; });
  }
  size_t idle() {  // threads waiting for work, no task handed to them yet (tests)
    std::lock_guard lock(mutex_);
    return idle_ - queue_.size();
  }

 private:
  void loop(std::function<void()> task) {
    for (;;) {
      if (task) task();
      std::unique_lock lock(mutex_);
      if (!task && --starting_ == 0) ready_.notify_all();
      task = nullptr;
      ++idle_;
      wake_.wait(lock, [&] { return !queue_.empty(); });
      --idle_;
      task = std::move(queue_.front());
      queue_.pop_front();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, ready_;
  std::deque<std::function<void()>> queue_;
  size_t idle_ = 0, starting_ = 0;
};
}  // namespace detail

// Starts host threads until `n` are idle, for hostAsync and forEachPart to use later, and
// returns when they are.
inline void startHostThreads(size_t n) {
  detail::HostThreads::get().start(n);
}

// The result of hostAsync: a std::future whose destructor waits for the work, as
// std::async's does (work may refer to the caller's locals until it is done).
template <class T>
class HostFuture {
 public:
  HostFuture() = default;
  explicit HostFuture(std::future<T> f) : f_(std::move(f)) {}
  HostFuture(HostFuture&&) noexcept = default;
  HostFuture& operator=(HostFuture&& o) noexcept {
    if (f_.valid()) f_.wait();
    f_ = std::move(o.f_);
    return *this;
  }
  ~HostFuture() {
    if (f_.valid()) f_.wait();
  }
  bool valid() const { return f_.valid(); }
  void wait() const { f_.wait(); }
  T get() { return f_.get(); }

 private:
  std::future<T> f_;
};

// std::async(std::launch::async, fn) on a host thread (an idle one where there is one).
template <class F>
auto hostAsync(F&& fn) -> HostFuture<std::invoke_result_t<std::decay_t<F>>> {
  using R = std::invoke_result_t<std::decay_t<F>>;
  auto task = std::make_shared<std::packaged_task<R()>>(std::forward<F>(fn));
  std::future<R> result = task->get_future();
  detail::HostThreads::get().run([task] { (*task)(); });
  return HostFuture<R>(std::move(result));
}

// Calls fn(part) for every part in [0, parts): part 0 on the calling thread, the others on
// host threads. Returns when all are done; an exception of a part is rethrown.
template <class F>
void forEachPart(size_t parts, F&& fn) {
  std::vector<HostFuture<void>> others;
  for (size_t p = 1; p < parts; ++p) others.push_back(hostAsync([&fn, p] { fn(p); }));
  fn(size_t(0));  // if it throws, the futures' destructors wait for the other parts
  for (auto& f : others) f.get();
}

}  // namespace tessera
