#include "runner/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pgbench {

int hardware_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void()>& tick, int tick_ms, const std::atomic<bool>* stop) {
  if (n == 0) return;
  const auto workers =
      static_cast<std::size_t>(std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, n));
  std::atomic<std::size_t> next{0};
  std::size_t finished_workers = 0;
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;

  auto work = [&] {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      if (stop && stop->load()) break;  // stop handing out jobs
      try {
        job(i);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
        next.store(n);  // stop handing out jobs
      }
    }
    std::lock_guard lock(mu);
    ++finished_workers;
    cv.notify_all();
  };

  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work);
  {
    std::unique_lock lock(mu);
    while (finished_workers < workers) {
      cv.wait_for(lock, std::chrono::milliseconds(tick_ms));
      if (tick) {
        lock.unlock();
        tick();
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace pgbench
