// thread_pool.hpp - the one worker pool of the batch runners (sweep cases, optimiser
// starts): a fixed number of threads take job indices 0, 1, ... in order from a shared
// counter until none is left, each index exactly once.
//
// The caller's thread is one of the workers. A job that throws stops the dispatch of
// new indices; the first exception is rethrown by run_jobs once every thread has
// joined. The jobs themselves must be thread safe: run_jobs shares nothing but the
// counter.
#pragma once

#include <cstddef>
#include <functional>

namespace jibsim {

/// Threads for `jobs` jobs: `requested` (0 or less: every hardware thread), at most
/// one per job, at least one.
std::size_t worker_threads(int requested, std::size_t jobs);

/// Runs job(i) for every i in [0, count) on `threads` threads. `keep_going`, when
/// given, is polled before each index is taken: once it returns false no new job
/// starts (running ones finish). Rethrows the first exception of a job.
void run_jobs(std::size_t count, std::size_t threads, const std::function<void(std::size_t)>& job,
              const std::function<bool()>& keep_going = {});

}  // namespace jibsim
