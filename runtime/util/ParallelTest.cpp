// Host threads (Parallel.h): work runs on threads started ahead where they are idle, results
// and exceptions come back through the futures, and work that waits for other work never
// waits for a thread.
#include "runtime/util/Parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>

namespace tessera {
namespace {

TEST(HostThreads, AsyncReturnsResultsAndRethrows) {
  HostFuture<int> six = hostAsync([] { return 6; });
  EXPECT_EQ(six.get(), 6);
  HostFuture<void> fails = hostAsync([] { throw std::runtime_error("part failed"); });
  EXPECT_THROW(fails.get(), std::runtime_error);
}

TEST(HostThreads, WorkRunsAtOnceOffTheCallingThread) {
  startHostThreads(3);
  // Three tasks that each wait for the others to begin cannot finish unless they run at once
  // (bounded: a pool that ran them one by one would fail the count, not hang).
  std::atomic<int> begun{0};
  std::vector<HostFuture<std::thread::id>> tasks;
  for (int i = 0; i < 3; ++i)
    tasks.push_back(hostAsync([&begun] {
      ++begun;
      auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (begun.load() < 3 && std::chrono::steady_clock::now() < until)
        std::this_thread::yield();
      return std::this_thread::get_id();
    }));
  std::set<std::thread::id> ids;
  for (auto& t : tasks) ids.insert(t.get());
  EXPECT_EQ(begun.load(), 3);
  EXPECT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids.count(std::this_thread::get_id()), 0u);
}

// Threads started ahead, and those that finished their work, take later work: no thread is
// created for it (creating one is what waits for the loader's lock while a driver loads).
TEST(HostThreads, IdleThreadsTakeLaterWork) {
  auto threads = [] {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task"))
      ++n;
    return n;
  };
  auto untilIdle = [](size_t n) {  // the last task's thread goes back to waiting
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (detail::HostThreads::get().idle() < n && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
  };
  startHostThreads(2);  // returns when they wait for work
  const size_t before = threads();
  for (int i = 0; i < 20; ++i) {
    hostAsync([] {}).get();
    untilIdle(2);
  }
  EXPECT_EQ(threads(), before);
}

// Work that waits for other work (the frame loop's pipelines wait for the context) gets a
// thread of its own when none is idle: more waiting tasks than started threads finish.
TEST(HostThreads, WaitingWorkNeverWaitsForAThread) {
  startHostThreads(1);
  std::promise<void> go;
  std::shared_future<void> gate = go.get_future().share();
  std::vector<HostFuture<int>> waiting;
  // (Bounded waits: a pool that queued work behind waiting work would fail, not hang.)
  for (int i = 0; i < 6; ++i)
    waiting.push_back(hostAsync([gate, i] {
      return gate.wait_for(std::chrono::seconds(20)) == std::future_status::ready ? i : -1;
    }));
  HostFuture<void> opener = hostAsync([&go] { go.set_value(); });
  opener.get();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(waiting[size_t(i)].get(), i);
}

// A HostFuture waits for its work when destroyed (as std::async's does), so work may use the
// caller's locals.
TEST(HostThreads, DestroyingTheFutureWaitsForTheWork) {
  std::atomic<bool> done{false};
  {
    HostFuture<void> f = hostAsync([&done] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      done = true;
    });
  }
  EXPECT_TRUE(done.load());
}

TEST(HostThreads, ForEachPartCallsEveryPartOnceAndNests) {
  std::vector<std::atomic<int>> calls(64);
  forEachPart(8,
              [&](size_t part) { forEachPart(8, [&](size_t sub) { ++calls[part * 8 + sub]; }); });
  for (const auto& c : calls) EXPECT_EQ(c.load(), 1);
  EXPECT_THROW(forEachPart(4,
                           [](size_t part) {
                             if (part == 2) throw std::runtime_error("part 2");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace tessera
