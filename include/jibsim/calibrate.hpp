// calibrate.hpp - find the three valve flows Qmax_i that give target mean rates.
//
// The paper does not give the valve data of (24) (docs/MODEL.md §10, deviation 13); it
// reports the steady speeds instead. Calibration solves the 3x3 system
//     mean_rate_k(Qmax_1, Qmax_2, Qmax_3) = target_k,   k = 1..3,
// where a mean rate over the window [t_a, t_b] is the change of the coordinate
// divided by t_b - t_a, by Newton's method in log(Qmax) with a Jacobian from
// forward differences of whole simulations.
#pragma once

#include <array>
#include <string>

#include "jibsim/scenario.hpp"

namespace jibsim {

/// A rate to match: which coordinate ("alpha_dot", "beta_dot", "u3_dot",
/// "u1_dot", "u2_dot") and its target value [rad/s or m/s].
struct RateTarget {
  std::string rate;
  double value;
};

struct CalibrationRequest {
  std::array<RateTarget, 3> targets{{{"alpha_dot", 0.077}, {"beta_dot", 0.2}, {"u3_dot", 0.058}}};
  double window_start = 0.2;  ///< [s]
  double window_end = 0.4;    ///< [s]
  double rel_tol = 1e-9;      ///< stop when every rate is within this of its target [-]
  int max_iterations = 30;
};

struct CalibrationResult {
  std::array<double, 3> qmax{};       ///< [m^3/s]
  std::array<double, 3> achieved{};   ///< mean rates with these qmax
  int iterations = 0;
  int simulations = 0;
  bool converged = false;
  std::string message;
};

/// Mean of a rate over [t_a, t_b] for a scenario, from the positions at the window ends.
double mean_rate(const Scenario& s, const std::string& rate, double t_a, double t_b);

/// Runs the calibration. Throws InputError for an unknown rate name, a window
/// outside (0, t_end], or targets whose signs contradict the cylinder directions.
CalibrationResult calibrate(const Scenario& s, const CalibrationRequest& req);

}  // namespace jibsim
