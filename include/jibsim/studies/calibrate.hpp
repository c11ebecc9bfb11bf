// calibrate.hpp - find the valve flows Qmax_i that give target mean rates.
//
// The paper does not give the valve data of (24) (docs/MODEL.md §10, deviation 13); it
// reports the steady speeds instead. Calibration solves the n x n system (n = 1..3,
// one target per calibrated cylinder; the other cylinders keep their flows)
//     mean_rate_k(Qmax) = target_k,   k = 1..n,
// where a mean rate over the window [t_a, t_b] is the change of the coordinate
// divided by t_b - t_a, by Newton's method in log(Qmax) of the calibrated cylinders
// with a Jacobian from forward differences of whole simulations.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "jibsim/model/scenario.hpp"
#include "jibsim/model/slewing.hpp"

namespace jibsim {

/// A rate to match: which coordinate ("alpha_dot", "beta_dot", "u3_dot",
/// "u1_dot", "u2_dot"; "phi_dot" on the slewing crane) and its target value [rad/s or m/s].
struct RateTarget {
  std::string rate;
  double value;
};

/// The valve (0, 1, 2, kSlewValve) whose flow drives a rate: alpha_dot and u1_dot
/// cylinder 1, beta_dot and u2_dot cylinder 2, u3_dot cylinder 3, phi_dot the slew
/// drive; -1 for an unknown name.
int rate_cylinder(const std::string& rate);
/// The unit of a rate, that of its trajectory.csv column ("rad/s" or "m/s"); "" for an
/// unknown name.
const char* rate_unit(const std::string& rate);
/// The targets in cylinder order (rate_cylinder, stable), as `jibsim calibrate` and
/// `jibsim.calibrate` give them to calibrate (CalibrationResult::achieved follows it).
void order_by_cylinder(std::vector<RateTarget>& targets);

struct CalibrationRequest {
  /// One to three targets, at most one per cylinder (rate_cylinder), and phi_dot on the
  /// slewing crane; the valves without a target keep their qmax. Default: the paper's
  /// steady speeds.
  std::vector<RateTarget> targets{{"alpha_dot", 0.077}, {"beta_dot", 0.2}, {"u3_dot", 0.058}};
  double window_start = 0.2;  ///< [s]
  double window_end = 0.4;    ///< [s]
  double rel_tol = 1e-9;      ///< stop when every rate is within this of its target [-]
  int max_iterations = 30;
  /// Called after every simulation with the simulations and iterations so far and
  /// the largest relative error of the last accepted point (NaN before the first).
  std::function<void(int simulations, int iterations, double largest_error)> progress;
};

struct CalibrationResult {
  /// Every valve's flow, calibrated or kept: the cylinders', then the slew drive's
  /// (slewing.qmax; the scenario's value on the planar crane) [m^3/s]
  std::array<double, kValves> qmax{};
  std::vector<double> achieved;       ///< mean rate of each target with these qmax
  int iterations = 0;
  int simulations = 0;
  bool converged = false;
  std::string message;
};

/// Mean of a rate over [t_a, t_b] for a scenario, from the positions at the window ends.
double mean_rate(const Scenario& s, const std::string& rate, double t_a, double t_b);

/// Runs the calibration. Throws InputError (source "calibrate", key "target" or
/// "window") for no target or more than three, an unknown rate name, two targets of
/// one cylinder, a zero or non-finite target, or a window that is not 0 <= start < end,
/// ends after solver.t_end, or whose runs would keep more than solver.max_samples rows;
/// (key "rel_tol" or "max_iterations") for a rel_tol outside (0, 1) or fewer than one
/// iteration.
CalibrationResult calibrate(const Scenario& s, const CalibrationRequest& req);

}  // namespace jibsim
