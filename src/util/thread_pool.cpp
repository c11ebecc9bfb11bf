// thread_pool.cpp - run_jobs: an atomic counter hands out the indices, the first
// exception is kept and stops the dispatch (see thread_pool.hpp).
#include "util/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace jibsim {

std::size_t worker_threads(int requested, std::size_t jobs) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t wanted = requested > 0 ? static_cast<std::size_t>(requested) : hw;
  return std::min(wanted, std::max<std::size_t>(1, jobs));
}

void run_jobs(std::size_t count, std::size_t threads, const std::function<void(std::size_t)>& job,
              const std::function<bool()>& keep_going) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::mutex failure_mutex;
  std::exception_ptr failure;

  // each worker takes the next index until none is left, a job failed or keep_going says stop
  auto worker = [&] {
    try {
      while (!abort.load() && (!keep_going || keep_going())) {
        const std::size_t i = next.fetch_add(1);
        if (i >= count) break;
        job(i);
      }
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      abort = true;
    }
  };

  // the caller's thread is the last worker
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < std::max<std::size_t>(1, threads); ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace jibsim
