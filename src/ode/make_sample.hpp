// make_sample.hpp (internal) - every output of one state: a row of trajectory.csv.
#pragma once

#include <array>
#include <vector>

#include "ode/evaluate.hpp"
#include "jibsim/model/stability.hpp"
#include "jibsim/ode/sample.hpp"
#include "model/segments.hpp"

namespace jibsim {

/// The Sample at time t of state y for the valves' states `open` and spool openings
/// `opening`; `energy` holds the integrals of the cylinders' EnergyFlows since t = 0 (3
/// kTerms entries), null when not known (NaN then); `geo` the chambers of the
/// compressible model and `polygon` the vehicle's support polygon (support_polygon), each
/// null: resolved from the scenario. Without loads the joint
/// reactions, the rope tension and the energy are NaN; without `mechanical_energy` the
/// energy T + V is NaN (a trajectory column that no measure reads).
Sample make_sample(const Scenario& s, const ValveStates& open, const Openings& opening, double t,
                   const double* y, const double* energy,
                   const std::array<ChamberGeometry, 3>* geo = nullptr,
                   const std::vector<SupportEdge>* polygon = nullptr, bool with_loads = true,
                   bool mechanical_energy = true);

/// The same from the evaluation `e` of the model at t and y (as make_sample makes it, for
/// the same open and openings): for a caller that has just evaluated the state.
Sample sample_of(const Scenario& s, const ValveStates& open, const Evaluation& e, double t, const double* y,
                 const double* energy, const std::vector<SupportEdge>* polygon, bool with_loads,
                 bool mechanical_energy);

}  // namespace jibsim
