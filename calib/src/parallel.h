// Passes over the sightings on several threads, with results that do not
// depend on how many: the work is cut into chunks of a fixed size, whatever
// the thread count, and the caller keeps one partial result per chunk and
// adds them in chunk order. Internal to eocal::calib.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace eocal::calib::internal {

/// Sightings per chunk: enough that a thread's start is paid back, few
/// enough that two threads share 10^4 sightings.
inline constexpr std::size_t kChunkSize = 4096;

inline std::size_t NumChunks(std::size_t n) { return (n + kChunkSize - 1) / kChunkSize; }

/// f(begin, end, chunk) for every chunk of [0, n), on up to `threads`
/// threads (the calling one among them), each chunk exactly once. f must
/// not throw.
template <typename F>
void ForEachChunk(std::size_t n, int threads, const F& f) {
  const std::size_t chunks = NumChunks(n);
  const int workers = static_cast<int>(std::min<std::size_t>(std::max(threads, 1), chunks));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t c = next++; c < chunks; c = next++) f(c * kChunkSize, std::min(n, (c + 1) * kChunkSize), c);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
}

/// f(i) for every i of [0, n), each item on its own, on up to `threads`
/// threads: for a few items each a pass over the whole flight (a
/// likelihood at one point), where chunks of kChunkSize would be one. f
/// writes item i's result alone and must not throw.
template <typename F>
void ForEachItem(std::size_t n, int threads, const F& f) {
  const int workers = static_cast<int>(std::min<std::size_t>(std::max(threads, 1), n));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
}

/// For every chunk of [0, n) on up to `threads` threads: p = compute(begin,
/// end, chunk), then merge(p) in chunk order, one at a time. A partial
/// result lives only until it is merged, so memory holds about one per
/// thread, not one per chunk, and the merged result is the same for any
/// thread count. compute and merge must not throw.
template <typename Compute, typename Merge>
void ForEachChunkInOrder(std::size_t n, int threads, const Compute& compute, const Merge& merge) {
  const std::size_t chunks = NumChunks(n);
  const int workers = static_cast<int>(std::min<std::size_t>(std::max(threads, 1), chunks));
  std::atomic<std::size_t> next{0};
  std::size_t merged = 0;
  std::mutex mutex;
  std::condition_variable turn;
  auto work = [&] {
    for (std::size_t c = next++; c < chunks; c = next++) {
      auto partial = compute(c * kChunkSize, std::min(n, (c + 1) * kChunkSize), c);
      std::unique_lock<std::mutex> lock(mutex);
      turn.wait(lock, [&] { return merged == c; });
      merge(std::move(partial));
      ++merged;
      turn.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
}

}  // namespace eocal::calib::internal
