// calibrate.cpp - Newton's method on the valve flows of the calibrated cylinders, in
// log(Qmax), with a forward-difference Jacobian of whole simulations.
#include "jibsim/studies/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "jibsim/util/error.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {

namespace {

using PositionFn = double (*)(const Sample&);

PositionFn position_of(const std::string& rate) {
  if (rate == "alpha_dot") return [](const Sample& s) { return s.alpha; };
  if (rate == "beta_dot") return [](const Sample& s) { return s.beta; };
  if (rate == "u3_dot") return [](const Sample& s) { return s.u3; };
  if (rate == "u1_dot") return [](const Sample& s) { return s.u[0]; };
  if (rate == "u2_dot") return [](const Sample& s) { return s.u[1]; };
  if (rate == "phi_dot") return [](const Sample& s) { return s.phi; };
  return nullptr;
}

// the flow a valve's target calibrates: a cylinder's, or the slew drive's
template <class S>
auto& valve_qmax(S& s, int valve) {
  return valve == kSlewValve ? s.slewing.drive.qmax : s.crane.cylinders[valve].qmax;
}

constexpr const char* kRates = "alpha_dot, beta_dot, u3_dot, u1_dot, u2_dot; phi_dot on the slewing crane";

// relative step of the forward differences in log(qmax): rates are smooth in qmax,
// and this keeps the truncation error near the simulation's own tolerance
constexpr double kLogStep = 1e-5;

}  // namespace

int rate_cylinder(const std::string& rate) {
  if (rate == "alpha_dot" || rate == "u1_dot") return 0;
  if (rate == "beta_dot" || rate == "u2_dot") return 1;
  if (rate == "u3_dot") return 2;
  if (rate == "phi_dot") return kSlewValve;
  return -1;
}

const char* rate_unit(const std::string& rate) {
  if (rate_cylinder(rate) < 0) return "";
  const Column* c = find_column(rate);
  return c ? c->unit : "";
}

void order_by_cylinder(std::vector<RateTarget>& targets) {
  std::stable_sort(targets.begin(), targets.end(), [](const RateTarget& a, const RateTarget& b) {
    return rate_cylinder(a.rate) < rate_cylinder(b.rate);
  });
}

double mean_rate(const Scenario& s, const std::string& rate, double t_a, double t_b) {
  const PositionFn pos = position_of(rate);
  if (!pos) throw InputError("calibrate", "target", rate, fmt::format("unknown rate ({})", kRates));
  Scenario run = s;
  run.solver.t_end = t_b;
  const SimulationResult r = simulate(run, {.sample_loads = false, .energy_account = false});
  if (!r.status.ok()) return std::numeric_limits<double>::quiet_NaN();
  return window_rate(r.samples, pos, {t_a, t_b});
}

CalibrationResult calibrate(const Scenario& s, const CalibrationRequest& req) {
  // check the request before spending any simulation on it
  const std::size_t n = req.targets.size();
  if (n == 0 || n > (s.slewing.enabled ? 4u : 3u))
    throw InputError("calibrate", "target", std::to_string(n) + " targets",
                     s.slewing.enabled ? "expected one to four targets, at most one per cylinder and one for the slew"
                                       : "expected one to three targets, at most one per cylinder");
  std::array<bool, kValves> taken{};
  for (const RateTarget& tg : req.targets) {
    const std::string given = fmt::format("{}={}", tg.rate, tg.value);
    const int cyl = rate_cylinder(tg.rate);
    if (cyl < 0 || !position_of(tg.rate))
      throw InputError("calibrate", "target", given, fmt::format("unknown rate ({})", kRates));
    if (cyl == kSlewValve && !s.slewing.enabled)
      throw InputError("calibrate", "target", given,
                       "phi_dot is the slew's rate, and the scenario has no [slewing] table");
    if (taken[cyl])
      throw InputError("calibrate", "target", given,
                       cyl == kSlewValve ? std::string("a second target for the slew; give one")
                                         : fmt::format("a second target for cylinder {}; give one per cylinder", cyl + 1));
    taken[cyl] = true;
    if (!std::isfinite(tg.value) || tg.value == 0.0)
      throw InputError("calibrate", "target", given, "the rate must be finite and non-zero");
  }
  const std::string window_text = fmt::format("{}:{}", req.window_start, req.window_end);
  if (!(req.window_start >= 0.0 && req.window_end > req.window_start))
    throw InputError("calibrate", "window", window_text, "needs 0 <= start < end");
  // the window lies in the scenario's run, and its runs keep no more rows than the scenario allows
  if (!(req.window_end <= s.solver.t_end))
    throw InputError("calibrate", "window", window_text,
                     fmt::format("ends after solver.t_end = {} s: the window must lie in the scenario's run", s.solver.t_end));
  const double rows = std::floor(req.window_end / std::min(s.solver.output_dt, req.window_end - req.window_start)) + 1.0;
  if (rows > double(s.solver.max_samples))
    throw InputError("calibrate", "window", window_text,
                     fmt::format("a run to its end, at most its length apart, keeps {:.0f} rows, above "
                                 "solver.max_samples = {}",
                                 rows, s.solver.max_samples));
  if (!(req.rel_tol > 0.0 && req.rel_tol < 1.0))
    throw InputError("calibrate", "rel_tol", fmt::format("{}", req.rel_tol),
                     "must be a relative error in (0, 1)");
  if (req.max_iterations < 1)
    throw InputError("calibrate", "max_iterations", fmt::format("{}", req.max_iterations), "must be at least 1");

  // the unknowns: log(qmax) of the targets' cylinders, in the targets' order
  CalibrationResult out;
  std::vector<int> cylinder(n);
  std::vector<PositionFn> positions(n);
  Eigen::VectorXd x(n);
  for (std::size_t k = 0; k < n; ++k) {
    cylinder[k] = rate_cylinder(req.targets[k].rate);
    positions[k] = position_of(req.targets[k].rate);
    x[k] = std::log(valve_qmax(s, cylinder[k]));
  }
  const TimeWindow window{req.window_start, req.window_end};
  double largest_error = std::numeric_limits<double>::quiet_NaN();  // of the accepted point

  // residuals: relative deviations of the mean rates from their targets
  auto residual = [&](const Eigen::VectorXd& lx, std::vector<double>* achieved) {
    Scenario run = s;
    for (std::size_t k = 0; k < n; ++k) valve_qmax(run, cylinder[k]) = std::exp(lx[k]);
    run.solver.t_end = req.window_end;
    run.solver.output_dt = std::min(run.solver.output_dt, req.window_end - req.window_start);
    const SimulationResult r = simulate(run, {.sample_loads = false, .energy_account = false});
    ++out.simulations;
    Eigen::VectorXd res(n);
    if (achieved) achieved->assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double rate = r.status.ok() ? window_rate(r.samples, positions[k], window)
                                        : std::numeric_limits<double>::quiet_NaN();
      if (achieved) (*achieved)[k] = rate;
      res[k] = rate / req.targets[k].value - 1.0;
    }
    if (req.progress) req.progress(out.simulations, out.iterations, largest_error);
    return res;
  };

  Eigen::VectorXd r = residual(x, &out.achieved);
  for (out.iterations = 0; out.iterations < req.max_iterations; ++out.iterations) {
    if (!r.allFinite()) {
      out.message = "a calibration run failed or did not reach the window";
      break;
    }
    largest_error = r.cwiseAbs().maxCoeff();
    if (largest_error <= req.rel_tol) {
      out.converged = true;
      break;
    }
    // forward-difference Jacobian of the residuals in log(qmax)
    Eigen::MatrixXd J(n, n);
    for (std::size_t j = 0; j < n; ++j) {
      Eigen::VectorXd xp = x;
      xp[j] += kLogStep;
      J.col(j) = (residual(xp, nullptr) - r) / kLogStep;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    Eigen::VectorXd step = lu.solve(-r);
    if (lu.rank() < static_cast<Eigen::Index>(n) || !step.allFinite()) {
      out.message = "the rates do not depend on the valve flows (singular Jacobian)";
      break;
    }
    // damped step: halve until the residual falls, at most a factor e per iteration
    const double cap = step.cwiseAbs().maxCoeff();
    if (cap > 1.0) step /= cap;
    std::vector<double> ach;
    Eigen::VectorXd x_new = x + step, r_new = residual(x_new, &ach);
    for (int h = 0; h < 8 && !(r_new.allFinite() && r_new.norm() < r.norm()); ++h) {
      step *= 0.5;
      x_new = x + step;
      r_new = residual(x_new, &ach);
    }
    x = x_new, r = r_new, out.achieved = ach;
  }
  for (int i = 0; i < 3; ++i) out.qmax[i] = s.crane.cylinders[i].qmax;
  out.qmax[kSlewValve] = s.slewing.drive.qmax;
  for (std::size_t k = 0; k < n; ++k) out.qmax[cylinder[k]] = std::exp(x[k]);
  if (out.converged)
    out.message = fmt::format("converged in {} iterations ({} simulations)", out.iterations, out.simulations);
  else if (out.message.empty())
    out.message = fmt::format("not converged after {} iterations", out.iterations);
  return out;
}

}  // namespace jibsim
