// parallelFor and resolveThreads (tableclear/core/parallel.hpp), and msSince
// (tableclear/core/stopwatch.hpp).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/parallel.hpp"
#include "tableclear/core/stopwatch.hpp"

namespace tableclear {
namespace {

TEST(Parallel, ResolveThreadsTakesAPositiveCountAsItIs) {
  EXPECT_EQ(resolveThreads(3), 3);
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(resolveThreads(0), hw);
  EXPECT_EQ(resolveThreads(-2), hw);
}

TEST(Parallel, RunsEveryIndexOnceAndResultsAreTheSerialOnes) {
  const std::size_t n = 1000;
  std::vector<std::atomic<int>> runs(n);
  std::vector<long> squares(n, -1);
  parallelFor(n, 4, [&](std::size_t i) {
    ++runs[i];
    squares[i] = static_cast<long>(i * i);
  });
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(runs[i].load(), 1) << i;
    EXPECT_EQ(squares[i], static_cast<long>(i * i)) << i;
  }
}

TEST(Parallel, NothingToDoRunsNothing) {
  bool ran = false;
  parallelFor(0, 4, [&](std::size_t) { ran = true; });
  EXPECT_FALSE(ran);
}

TEST(Parallel, UsesNoMoreThreadsThanJobsAndTheCallerIsOneOfThem) {
  std::mutex m;
  std::set<std::thread::id> ids;
  auto record = [&](std::size_t) {
    const std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  };
  parallelFor(1, 8, record);
  EXPECT_EQ(ids, std::set<std::thread::id>{std::this_thread::get_id()});
  ids.clear();
  parallelFor(50, 1, record);
  EXPECT_EQ(ids, std::set<std::thread::id>{std::this_thread::get_id()});
  ids.clear();
  // Each job waits until three have started, so three threads must be running them.
  std::atomic<int> started{0};
  parallelFor(3, 3, [&](std::size_t i) {
    ++started;
    while (started.load() < 3) std::this_thread::yield();
    record(i);
  });
  EXPECT_EQ(ids.size(), 3u);
}

TEST(Parallel, RethrowsTheLowestIndexThatThrewWhateverFinishedFirst) {
  // Index 3 throws late, index 7 at once: the caller sees index 3's, as a serial loop would.
  std::vector<std::atomic<int>> runs(100);
  auto job = [&](std::size_t i) {
    ++runs[i];
    if (i == 3) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      throw std::runtime_error("three");
    }
    if (i == 7) throw std::runtime_error("seven");
  };
  try {
    parallelFor(runs.size(), 4, job);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "three");
  }
  for (std::size_t i = 0; i <= 7; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
}

TEST(Parallel, StartsNoJobAfterOneThrew) {
  int runs = 0;
  EXPECT_THROW(parallelFor(100, 1,
                           [&](std::size_t i) {
                             ++runs;
                             if (i == 4) throw std::logic_error("four");
                           }),
               std::logic_error);
  EXPECT_EQ(runs, 5);
}

TEST(Stopwatch, MsSinceCountsMilliseconds) {
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double ms = msSince(t0);
  EXPECT_GE(ms, 20.0);
  EXPECT_LT(ms, 20000.0);
  EXPECT_LE(ms, msSince(t0));
}

}  // namespace
}  // namespace tableclear
