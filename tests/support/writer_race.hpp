#pragma once
// A race for the file-writing tests: several writer threads against one reader thread.
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace sphereguard::testing {

/// Runs `writers` threads, each calling write(w) `rounds` times, while one thread calls read()
/// again and again until every writer is done. Returns how many writes threw.
template <typename Write, typename Read>
int race_writers_against_reader(int writers, int rounds, Write&& write, Read&& read) {
  std::atomic<bool> done{false};
  std::atomic<int> failures{0};
  std::thread reader([&] {
    while (!done) read();
  });
  std::vector<std::thread> pool;
  for (int w = 0; w < writers; ++w) {
    pool.emplace_back([&, w] {
      for (int round = 0; round < rounds; ++round) {
        try {
          write(w);
        } catch (const std::exception&) {
          ++failures;
        }
      }
    });
  }
  for (std::thread& t : pool) t.join();
  done = true;
  reader.join();
  return failures;
}

}  // namespace sphereguard::testing
