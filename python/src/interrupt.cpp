// interrupt.cpp - a long library call (sweep, optimize, calibrate) from Python: it runs
// in a worker thread with the GIL released while the calling thread wakes every few
// tens of milliseconds to run Python's signal handlers; on Ctrl-C it sets the call's
// stop flag, waits for the worker and raises KeyboardInterrupt.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "bindings.hpp"

namespace jibsim::python {

namespace {

// how often the calling thread looks for Ctrl-C while the worker runs
constexpr auto kSignalPoll = std::chrono::milliseconds(30);

}  // namespace

void run_interruptible(const std::function<void()>& work, volatile bool& stop) {
  // the call in a worker thread; its exception kept for this thread
  std::exception_ptr failure;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    done = true;
    cv.notify_one();
  });

  // signal handlers every kSignalPoll until the worker is done
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(m);
      if (cv.wait_for(lock, kSignalPoll, [&] { return done; })) break;
    }
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
      break;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (interrupted) throw py::error_already_set();  // KeyboardInterrupt, still set
  if (failure) std::rethrow_exception(failure);
}

}  // namespace jibsim::python
