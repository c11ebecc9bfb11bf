// calibrate.cpp - Newton's method on the three valve flows, in log(Qmax), with a
// forward-difference Jacobian of whole simulations.
#include "jibsim/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "jibsim/error.hpp"
#include "jibsim/measures.hpp"
#include "jibsim/simulate.hpp"

namespace jibsim {

namespace {

using PositionFn = double (*)(const Sample&);

PositionFn position_of(const std::string& rate) {
  if (rate == "alpha_dot") return [](const Sample& s) { return s.alpha; };
  if (rate == "beta_dot") return [](const Sample& s) { return s.beta; };
  if (rate == "u3_dot") return [](const Sample& s) { return s.u3; };
  if (rate == "u1_dot") return [](const Sample& s) { return s.u[0]; };
  if (rate == "u2_dot") return [](const Sample& s) { return s.u[1]; };
  return nullptr;
}

// relative step of the forward differences in log(qmax): rates are smooth in qmax,
// and this keeps the truncation error near the simulation's own tolerance
constexpr double kLogStep = 1e-5;

}  // namespace

double mean_rate(const Scenario& s, const std::string& rate, double t_a, double t_b) {
  const PositionFn pos = position_of(rate);
  if (!pos) throw InputError("calibrate", "target", rate, "unknown rate (alpha_dot, beta_dot, u3_dot, u1_dot, u2_dot)");
  Scenario run = s;
  run.solver.t_end = t_b;
  const SimulationResult r = simulate(run, {.sample_loads = false, .energy_account = false});
  if (!r.status.ok()) return std::numeric_limits<double>::quiet_NaN();
  return window_rate(r.samples, pos, {t_a, t_b});
}

CalibrationResult calibrate(const Scenario& s, const CalibrationRequest& req) {
  // check the request before spending any simulation on it
  for (const RateTarget& tg : req.targets) {
    if (!position_of(tg.rate))
      throw InputError("calibrate", "target", fmt::format("{}={}", tg.rate, tg.value),
                       "unknown rate (alpha_dot, beta_dot, u3_dot, u1_dot, u2_dot)");
    if (!std::isfinite(tg.value) || tg.value == 0.0)
      throw InputError("calibrate", "target", fmt::format("{}={}", tg.rate, tg.value), "the rate must be finite and non-zero");
  }
  if (!(req.window_start >= 0.0 && req.window_end > req.window_start))
    throw InputError("calibrate", "window", fmt::format("{}:{}", req.window_start, req.window_end),
                     "needs 0 <= start < end");

  CalibrationResult out;
  Eigen::Vector3d x;  // log(qmax)
  for (int i = 0; i < 3; ++i) x[i] = std::log(s.crane.cylinders[i].qmax);

  // the coordinate of each target, looked up once
  std::array<PositionFn, 3> positions{};
  for (int k = 0; k < 3; ++k) positions[k] = position_of(req.targets[k].rate);
  const TimeWindow window{req.window_start, req.window_end};

  // residuals: relative deviations of the three mean rates from their targets
  auto residual = [&](const Eigen::Vector3d& lx, std::array<double, 3>* achieved) {
    Scenario run = s;
    for (int i = 0; i < 3; ++i) run.crane.cylinders[i].qmax = std::exp(lx[i]);
    run.solver.t_end = req.window_end;
    run.solver.output_dt = std::min(run.solver.output_dt, req.window_end - req.window_start);
    const SimulationResult r = simulate(run, {.sample_loads = false, .energy_account = false});
    ++out.simulations;
    Eigen::Vector3d res;
    for (int k = 0; k < 3; ++k) {
      const double rate = r.status.ok() ? window_rate(r.samples, positions[k], window)
                                        : std::numeric_limits<double>::quiet_NaN();
      if (achieved) (*achieved)[k] = rate;
      res[k] = rate / req.targets[k].value - 1.0;
    }
    return res;
  };

  Eigen::Vector3d r = residual(x, &out.achieved);
  for (out.iterations = 0; out.iterations < req.max_iterations; ++out.iterations) {
    if (!r.allFinite()) {
      out.message = "a calibration run failed or did not reach the window";
      break;
    }
    if (r.cwiseAbs().maxCoeff() <= req.rel_tol) {
      out.converged = true;
      break;
    }
    // forward-difference Jacobian of the residuals in log(qmax)
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d xp = x;
      xp[j] += kLogStep;
      J.col(j) = (residual(xp, nullptr) - r) / kLogStep;
    }
    Eigen::Vector3d step = J.fullPivLu().solve(-r);
    if (!step.allFinite()) {
      out.message = "the rates do not depend on the valve flows (singular Jacobian)";
      break;
    }
    // damped step: halve until the residual falls, at most a factor e per iteration
    const double cap = step.cwiseAbs().maxCoeff();
    if (cap > 1.0) step /= cap;
    std::array<double, 3> ach{};
    Eigen::Vector3d x_new = x + step, r_new = residual(x_new, &ach);
    for (int h = 0; h < 8 && !(r_new.allFinite() && r_new.norm() < r.norm()); ++h) {
      step *= 0.5;
      x_new = x + step;
      r_new = residual(x_new, &ach);
    }
    x = x_new, r = r_new, out.achieved = ach;
  }
  for (int i = 0; i < 3; ++i) out.qmax[i] = std::exp(x[i]);
  if (out.converged)
    out.message = fmt::format("converged in {} iterations ({} simulations)", out.iterations, out.simulations);
  else if (out.message.empty())
    out.message = fmt::format("not converged after {} iterations", out.iterations);
  return out;
}

}  // namespace jibsim
