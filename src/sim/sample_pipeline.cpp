// sample_pipeline.cpp - the captures of a run turned into its samples on worker threads
// (see sample_pipeline.hpp): the integrating thread publishes a count of captures, every
// thread claims the next piece of them from a shared counter and builds each into its
// slot of the sample vector; a capture's ring entry is written again only once every
// thread has gone past it.
#include "sim/sample_pipeline.hpp"

#include <algorithm>
#include <cstring>

#include "ode/make_sample.hpp"

namespace jibsim {

namespace {

// captures a thread claims at once: a piece costs about 20 us to build, small beside
// the run
constexpr std::size_t kPiece = 16;
// captures between two wake-ups of the workers that wait for more: fewer wake-ups cost
// less (each is a system call and a context switch), a ring's length holds several
constexpr std::size_t kWake = 128;

}  // namespace

SamplePipeline::~SamplePipeline() {
  if (!active()) return;
  abort_.store(true);
  stop_workers();
}

void SamplePipeline::start(const Scenario& s, const std::array<ChamberGeometry, 3>* geo,
                           const std::vector<SupportEdge>* polygon, bool with_loads, std::vector<Sample>& out,
                           std::size_t capacity, int workers, std::size_t ring) {
  scenario_ = &s;
  geo_ = geo;
  polygon_ = polygon;
  with_loads_ = with_loads;
  base_ = out.size();
  capacity_ = capacity;
  if (ring_.size() != ring) ring_.assign(std::max<std::size_t>(ring, 1), SampleCapture{});
  built_here_.assign(capacity, 0);
  count_ = 0;
  slots_ = nullptr;
  published_.store(0);
  next_.store(0);
  busy_ = std::make_unique<std::atomic<std::size_t>[]>(static_cast<std::size_t>(workers) + 1);
  for (int w = 0; w <= workers; ++w) busy_[w].store(kIdle);
  sizing_.store(false);
  ready_.store(false);
  abort_.store(false);
  failed_.store(false);
  failure_ = nullptr;
  out_ = &out;
  // the first worker to run sizes the sample vector (its pages faulted in off the
  // integrating thread, unless that one needs the slots first)
  try {
    for (int w = 0; w < workers; ++w)
      threads_.emplace_back([this, self = static_cast<std::size_t>(w)] {
        try {
          build_published(self);
        } catch (...) {
          fail(std::current_exception());
        }
      });
  } catch (...) {
    // a thread that cannot start: the ones started are stopped, nothing was captured
    abort_.store(true);
    ready_.store(true);
    ready_.notify_all();
    stop_workers();
    out.resize(base_);
    out_ = nullptr;
    throw;
  }
}

void SamplePipeline::capture(double t, const ValveStates& open, const Openings& opening, const double* y,
                             int n, const double* energy) {
  if (abort_.load()) return;  // a thread failed: nothing more is built, finish() reports it
  // the ring entry of the capture a ring's length before is still to be read: this
  // thread builds the oldest piece not yet claimed (the workers are behind), or, that
  // one being built by a worker (perhaps descheduled), this sample itself at once
  bool here = false;
  if (count_ >= ring_.size()) {
    const std::size_t oldest = count_ - ring_.size();
    try {
      while (!consumed(oldest)) {
        ensure_ready();
        if (abort_.load()) return;
        if (next_.load() <= oldest) {
          build_piece(threads_.size(), count_);
          continue;
        }
        slots_[count_] = make_sample(*scenario_, open, opening, t, y, energy, geo_, polygon_, with_loads_);
        here = true;
        break;
      }
    } catch (...) {
      fail(std::current_exception());
      throw;
    }
  }
  built_here_[count_] = here;
  if (!here) {
    SampleCapture& c = ring_[count_ % ring_.size()];
    c.t = t;
    c.open = open;
    c.opening = opening;
    std::memcpy(c.y.data(), y, sizeof(double) * static_cast<std::size_t>(n));
    c.has_energy = energy != nullptr;
    if (energy)
      std::memcpy(c.energy.data(), energy,
                  sizeof(double) * static_cast<std::size_t>(energy_blocks(n) * EnergyFlows::kTerms));
  }
  // published for the workers; waiting ones are woken every kWake captures
  ++count_;
  published_.store(count_, std::memory_order_release);
  if (count_ % kWake == 0) published_.notify_all();
}

void SamplePipeline::finish() {
  published_.store(count_ | kDone, std::memory_order_release);
  published_.notify_all();
  // what is left is built here too; then every worker has ended
  std::exception_ptr own;
  try {
    build_published(threads_.size());
  } catch (...) {
    own = std::current_exception();
    abort_.store(true);
  }
  stop_workers();
  const bool ok = !own && !failure_;
  out_->resize(base_ + (ok ? count_ : 0));
  out_ = nullptr;
  if (own) std::rethrow_exception(own);
  if (failure_) std::rethrow_exception(failure_);
}

void SamplePipeline::ensure_ready() {
  // the first thread here sizes the sample vector, the others wait for it
  bool sized = false;
  if (sizing_.compare_exchange_strong(sized, true)) {
    try {
      out_->resize(base_ + capacity_);
      slots_ = out_->data() + base_;
    } catch (...) {
      fail(std::current_exception());
    }
    ready_.store(true);
    ready_.notify_all();
  }
  while (!ready_.load()) ready_.wait(false);
}

void SamplePipeline::build_published(std::size_t self) {
  ensure_ready();
  for (;;) {
    if (abort_.load(std::memory_order_relaxed)) return;
    const std::size_t p = published_.load(std::memory_order_acquire);
    if (build_piece(self, p & ~kDone)) continue;
    if (p & kDone) return;
    published_.wait(p, std::memory_order_acquire);
  }
}

bool SamplePipeline::build_piece(std::size_t self, std::size_t n) {
  // (the claim is announced in busy_ before the counter moves, so that whoever sees
  // the counter past a capture also sees every thread that may still read it)
  std::size_t i = next_.load();
  while (i < n) {
    busy_[self].store(i);
    const std::size_t j = std::min(n, i + kPiece);
    if (next_.compare_exchange_weak(i, j)) {
      for (std::size_t k = i; k < j; ++k) {
        if (built_here_[k]) continue;  // (by the capturing thread, its entry not written)
        const SampleCapture& c = ring_[k % ring_.size()];
        slots_[k] = make_sample(*scenario_, c.open, c.opening, c.t, c.y.data(),
                                c.has_energy ? c.energy.data() : nullptr, geo_, polygon_, with_loads_);
      }
      busy_[self].store(kIdle);
      return true;
    }
  }
  busy_[self].store(kIdle);
  return false;
}

bool SamplePipeline::consumed(std::size_t c) const {
  if (next_.load() <= c) return false;
  for (std::size_t w = 0; w <= threads_.size(); ++w)
    if (busy_[w].load() <= c) return false;
  return true;
}

void SamplePipeline::fail(std::exception_ptr e) {
  bool first = false;
  if (failed_.compare_exchange_strong(first, true)) failure_ = std::move(e);
  abort_.store(true);
}

void SamplePipeline::stop_workers() {
  published_.fetch_or(kDone);
  published_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

}  // namespace jibsim
