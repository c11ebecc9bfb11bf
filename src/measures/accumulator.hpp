// accumulator.hpp (internal) - every measure of one run taken as the run goes, from
// CVODE's interpolant inside each step (the Simulator feeds it), or from samples as points.
#pragma once

#include <array>
#include <limits>
#include <memory>

#include "jibsim/measures/measures.hpp"

namespace jibsim {

/// The trajectory over the stretch being fed: the solver's interpolant.
class SampleSource {
 public:
  /// Every output at time t of the stretch, loads included: a function of t (the
  /// accumulator asks for each instant of a stretch once and reuses the point).
  virtual Sample at(double t) const = 0;

 protected:
  ~SampleSource() = default;
};

/// What a run adds up beside its trajectory.
struct RunTotals {
  std::array<EnergyFlows, 3> energy{};  ///< SimulationResult::energy [J]
  double mechanical_energy_change = std::numeric_limits<double>::quiet_NaN();  ///< [J]
  double lock_loss_J = 0.0;             ///< SolverStats::lock_loss_J [J]
  /// SimulationResult::slew_energy, counted with the cylinders' when `slewing` [J]
  bool slewing = false;
  EnergyFlows slew_energy{};
  /// SimulationResult::pump_energy, counted with the cylinders' when `load_sensing` [J]
  bool load_sensing = false;
  EnergyFlows pump_energy{};
};

/// Takes every measure of measure_table() while a run goes: fed its points in time
/// order (add_point: a sample, or the state where a segment starts) and the stretches
/// between them (add_stretch: a CVODE step, with the interpolant to look inside it).
/// The scenario must outlive it. Not thread-safe: one per run.
class MeasureAccumulator {
 public:
  explicit MeasureAccumulator(const Scenario& s);
  ~MeasureAccumulator();
  MeasureAccumulator(const MeasureAccumulator& other);
  MeasureAccumulator(MeasureAccumulator&&) noexcept;
  MeasureAccumulator& operator=(MeasureAccumulator&&) noexcept;

  /// Back to an empty run of `s` (its memory reused).
  void reset(const Scenario& s);
  /// A point of the trajectory, later than (or at) the last one; between the two the
  /// measures take every column as linear in time.
  void add_point(const Sample& m);
  /// The trajectory from the last point to `end` (end.t later), any time between them
  /// given by `source`.
  void add_stretch(const Sample& end, const SampleSource& source);
  /// The measures of the run so far.
  Measures finish(const RunTotals& totals, const MeasureRequest& request = {}) const;
  /// Points evaluated inside stretches so far (midpoints, refinements, quadrature nodes),
  /// each instant of a stretch once.
  long evaluations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jibsim
