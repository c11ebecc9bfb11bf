// sample_pipeline.hpp (internal) - a run's trajectory samples built on worker threads
// while the run goes on.
//
// The integrating thread only captures what a sample needs at its time (the state, the
// energy integrals, the valves' states and spool openings in force then); worker threads
// turn the captures into Samples by make_sample (sample.hpp), each into its own slot of
// the run's sample vector, so the samples are those the integrating thread would have
// made, bit for bit and in order, whatever the number of threads; the integrating
// thread never waits for a worker but at the end. When the run stops
// (finish), the integrating thread builds what is left together with the workers, and
// the workers are joined. Between start and finish nothing but the pipeline touches the
// sample vector.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>
#include <thread>
#include <vector>

#include "ode/evaluate.hpp"
#include "jibsim/sim/simulator.hpp"
#include "model/segments.hpp"

namespace jibsim {

/// What a sample needs, captured at its time t during the run.
struct SampleCapture {
  double t = 0.0;                     ///< [s]
  ValveStates open{};                 ///< the valves' states in force at t
  Openings opening{};                 ///< the spool openings at t [-]
  bool has_energy = false;            ///< false: the sample's cumulative energies are NaN
  std::array<double, kMaxStateSize> y{};          ///< the state (state_size entries)
  /// the EnergyFlows' integrals (energy_blocks of them) [J]
  std::array<double, kMaxEnergyBlocks * EnergyFlows::kTerms> energy{};
};

class SamplePipeline {
 public:
  SamplePipeline() = default;
  SamplePipeline(const SamplePipeline&) = delete;
  SamplePipeline& operator=(const SamplePipeline&) = delete;
  /// Joins the workers of a pipeline not finished (the samples of its captures dropped).
  ~SamplePipeline();

  /// Starts `workers` (>= 1) threads that build the samples of `s` (with the chambers
  /// `geo` of the compressible model and the vehicle's support polygon `polygon`, with or
  /// without loads) appended to `out`, for at most `capacity` captures, through a ring of
  /// `ring` captures. `s`, `geo`, `polygon` and `out` must outlive finish().
  void start(const Scenario& s, const std::array<ChamberGeometry, 3>* geo,
             const std::vector<SupportEdge>* polygon, bool with_loads,
             std::vector<Sample>& out, std::size_t capacity, int workers, std::size_t ring = kRing);
  bool active() const { return out_ != nullptr; }
  /// true when no further capture fits: finish, then build samples directly.
  bool full() const { return count_ == capacity_; }
  /// The sample at t of state y (`n` entries) and energy integrals `energy` (null: NaN).
  /// While the ring's oldest capture is still to be read, this thread builds the oldest
  /// piece not yet claimed, or, that one being built, this sample itself: it never
  /// waits for a worker.
  void capture(double t, const ValveStates& open, const Openings& opening, const double* y, int n,
               const double* energy);
  /// Every capture built into `out` (the calling thread helps), the workers joined;
  /// rethrows the first exception of a worker. The pipeline is inactive afterwards.
  void finish();

  /// The captures not yet built live in a ring of kRing entries by default: written
  /// and read while they are in the cache, whatever the length of the run.
  static constexpr std::size_t kRing = 512;

 private:
  // the workers' loop, also the finishing thread's: claims pieces of the captures
  // published so far and builds them, until every capture is built (or one failed)
  void build_published(std::size_t self);
  // claims and builds the next piece of the first n captures as thread `self`; false
  // when none is left to claim
  bool build_piece(std::size_t self, std::size_t n);
  // true when capture c is built and no thread reads its ring entry any more
  bool consumed(std::size_t c) const;
  void ensure_ready();  // the sample vector sized (by the first thread to ask)
  void fail(std::exception_ptr e);  // keeps the first exception, stops every thread
  void stop_workers();

  static constexpr std::size_t kDone = std::size_t{1} << (sizeof(std::size_t) * 8 - 1);
  static constexpr std::size_t kIdle = ~std::size_t{0};
  const Scenario* scenario_ = nullptr;
  const std::array<ChamberGeometry, 3>* geo_ = nullptr;
  const std::vector<SupportEdge>* polygon_ = nullptr;
  bool with_loads_ = true;
  std::vector<Sample>* out_ = nullptr;
  std::size_t base_ = 0;                     // out's size at start
  std::size_t capacity_ = 0;                 // room for captures (out's slots from base)
  std::size_t count_ = 0;                    // captures so far (the integrating thread's)
  std::vector<SampleCapture> ring_;          // capture k in entry k % ring_.size()
  std::vector<unsigned char> built_here_;    // per capture: built by the capturing thread
  Sample* slots_ = nullptr;                  // out's slots from base on, once ready
  std::atomic<std::size_t> published_{0};    // captures written, | kDone when no more come
  std::atomic<std::size_t> next_{0};         // the next capture to claim
  // for each thread (the workers, then the integrating one) the first capture of the
  // piece it builds, kIdle when none: a ring entry is reused only once no thread is
  // at or before it
  std::unique_ptr<std::atomic<std::size_t>[]> busy_;
  std::atomic<bool> sizing_{false};          // a thread has taken on sizing out
  std::atomic<bool> ready_{false};           // out sized
  std::atomic<bool> abort_{false};
  std::atomic<bool> failed_{false};
  std::exception_ptr failure_;               // the first exception (read after the join)
  std::vector<std::thread> threads_;
};

}  // namespace jibsim
