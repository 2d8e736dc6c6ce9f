// kaiten's thread pool (renderer/io/parallel.h): every index once, any thread count, nested
// calls, and an exception that waits for the work already started.
#include "renderer/io/parallel.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "test_support.h"

using namespace kaiten;

TEST_CASE("parallel_for: every index exactly once, whatever the thread count", "[parallel]") {
  for (int threads : {0, 1, 2, 3, 8, 64}) {
    for (std::int64_t n : {0, 1, 2, 7, 1000}) {
      CAPTURE(threads, n);
      std::vector<std::atomic<int>> hits(std::size_t(std::max<std::int64_t>(n, 1)));
      parallel_for(n, threads, [&](std::int64_t i) { hits[std::size_t(i)].fetch_add(1); });
      for (std::int64_t i = 0; i < n; ++i) CHECK(hits[std::size_t(i)].load() == 1);
    }
  }
}

TEST_CASE("parallel_for: one thread runs every index on the caller, in order", "[parallel]") {
  std::vector<std::int64_t> order;
  const auto caller = std::this_thread::get_id();
  bool elsewhere = false;
  parallel_for(50, 1, [&](std::int64_t i) {
    order.push_back(i);
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
  });
  CHECK_FALSE(elsewhere);
  REQUIRE(order.size() == 50);
  for (std::int64_t i = 0; i < 50; ++i) CHECK(order[std::size_t(i)] == i);
}

TEST_CASE("parallel_for: more than one thread works at once", "[parallel]") {
  // Two indexes that each wait for the other to have started: only two threads end this.
  std::atomic<int> started{0};
  parallel_for(2, 2, [&](std::int64_t) {
    started.fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (started.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  });
  CHECK(started.load() == 2);
}

TEST_CASE("parallel_for: calls inside calls, from several threads at once, all finish", "[parallel]") {
  std::atomic<std::int64_t> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 3; ++c)
    callers.emplace_back([&] {
      parallel_for(8, 4, [&](std::int64_t i) {
        parallel_for(16, 4, [&](std::int64_t j) { sum.fetch_add(i * 16 + j); });
      });
    });
  for (auto& t : callers) t.join();
  CHECK(sum.load() == 3 * (127 * 128 / 2));
}

TEST_CASE("parallel_for: the first exception is rethrown after the work started has ended", "[parallel]") {
  std::atomic<int> running{0}, ran{0};
  CHECK_THROWS_WITH(parallel_for(100, 4,
                                 [&](std::int64_t i) {
                                   running.fetch_add(1);
                                   std::this_thread::sleep_for(std::chrono::milliseconds(1));
                                   ran.fetch_add(1);
                                   running.fetch_sub(1);
                                   if (i == 3) throw std::runtime_error("index 3");
                                 }),
                    "index 3");
  CHECK(running.load() == 0);  // nothing still runs once the call has returned
  CHECK(ran.load() < 100);      // the rest were not run
}
