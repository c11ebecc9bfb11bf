// metrics.cpp - the trajectory columns, their extremes and the paper's table.
#include "jibsim/metrics.hpp"

#include <cmath>
#include <limits>

namespace jibsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"time", "s", [](const Sample& s) { return s.t; }},
      {"alpha", "rad", [](const Sample& s) { return s.alpha; }},
      {"beta", "rad", [](const Sample& s) { return s.beta; }},
      {"u3", "m", [](const Sample& s) { return s.u3; }},
      {"nu", "rad", [](const Sample& s) { return s.nu; }},
      {"alpha_dot", "rad/s", [](const Sample& s) { return s.alpha_dot; }},
      {"beta_dot", "rad/s", [](const Sample& s) { return s.beta_dot; }},
      {"u3_dot", "m/s", [](const Sample& s) { return s.u3_dot; }},
      {"nu_dot", "rad/s", [](const Sample& s) { return s.nu_dot; }},
      {"u1", "m", [](const Sample& s) { return s.u[0]; }},
      {"u2", "m", [](const Sample& s) { return s.u[1]; }},
      {"u1_dot", "m/s", [](const Sample& s) { return s.u_dot[0]; }},
      {"u2_dot", "m/s", [](const Sample& s) { return s.u_dot[1]; }},
      {"f1", "N", [](const Sample& s) { return s.f[0]; }},
      {"f2", "N", [](const Sample& s) { return s.f[1]; }},
      {"f3", "N", [](const Sample& s) { return s.f[2]; }},
      {"p1", "Pa", [](const Sample& s) { return s.p[0]; }},
      {"p2", "Pa", [](const Sample& s) { return s.p[1]; }},
      {"p3", "Pa", [](const Sample& s) { return s.p[2]; }},
      {"cargo_x", "m", [](const Sample& s) { return s.cargo_x; }},
      {"cargo_y", "m", [](const Sample& s) { return s.cargo_y; }},
      {"alpha_ddot", "rad/s^2", [](const Sample& s) { return s.alpha_ddot; }},
      {"beta_ddot", "rad/s^2", [](const Sample& s) { return s.beta_ddot; }},
      {"u3_ddot", "m/s^2", [](const Sample& s) { return s.u3_ddot; }},
      {"nu_ddot", "rad/s^2", [](const Sample& s) { return s.nu_ddot; }},
      {"opening1", "1", [](const Sample& s) { return s.opening[0]; }},
      {"opening2", "1", [](const Sample& s) { return s.opening[1]; }},
      {"opening3", "1", [](const Sample& s) { return s.opening[2]; }},
      {"flow1", "m^3/s", [](const Sample& s) { return s.flow[0]; }},
      {"flow2", "m^3/s", [](const Sample& s) { return s.flow[1]; }},
      {"flow3", "m^3/s", [](const Sample& s) { return s.flow[2]; }},
      {"tip_x", "m", [](const Sample& s) { return s.tip_x; }},
      {"tip_y", "m", [](const Sample& s) { return s.tip_y; }},
      {"energy", "J", [](const Sample& s) { return s.energy; }},
      {"work", "J", [](const Sample& s) { return s.work; }},
  };
  return cols;
}

std::vector<Extremum> column_extremes(const std::vector<Sample>& samples) {
  const std::vector<Column>& cols = trajectory_columns();
  std::vector<Extremum> out(cols.size(), Extremum{kNaN, kNaN, kNaN, kNaN});
  for (std::size_t c = 0; c < cols.size(); ++c) {
    for (const Sample& s : samples) {
      const double v = cols[c].get(s);
      if (std::isnan(out[c].min) || v < out[c].min) out[c].min = v, out[c].t_min = s.t;
      if (std::isnan(out[c].max) || v > out[c].max) out[c].max = v, out[c].t_max = s.t;
    }
  }
  return out;
}

double interpolate(const std::vector<Sample>& samples, double (*get)(const Sample&), double t) {
  if (samples.empty() || t < samples.front().t || t > samples.back().t) return kNaN;
  // binary search for the first sample at or after t
  std::size_t lo = 0, hi = samples.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (samples[mid].t < t ? lo : hi) = mid;
  }
  const Sample& a = samples[lo];
  const Sample& b = samples[hi];
  if (t <= a.t) return get(a);
  if (b.t <= a.t) return get(b);
  const double w = (t - a.t) / (b.t - a.t);
  return (1.0 - w) * get(a) + w * get(b);
}

double window_mean(const std::vector<Sample>& samples, double (*get)(const Sample&), double t_a,
                   double t_b) {
  if (samples.empty() || t_a < samples.front().t || t_b > samples.back().t || !(t_b > t_a))
    return kNaN;
  // trapezoidal rule over the samples inside, with interpolated end values
  double sum = 0.0, t_prev = t_a, v_prev = interpolate(samples, get, t_a);
  for (const Sample& s : samples) {
    if (s.t <= t_a) continue;
    if (s.t >= t_b) break;
    const double v = get(s);
    sum += 0.5 * (v + v_prev) * (s.t - t_prev);
    t_prev = s.t, v_prev = v;
  }
  sum += 0.5 * (interpolate(samples, get, t_b) + v_prev) * (t_b - t_prev);
  return sum / (t_b - t_a);
}

std::vector<PaperRow> paper_table(const std::vector<Sample>& samples, double t_a, double t_b) {
  // a steady rate is the change of the coordinate over the window divided by its length
  auto mean_rate = [&](double (*pos)(const Sample&)) {
    return (interpolate(samples, pos, t_b) - interpolate(samples, pos, t_a)) / (t_b - t_a);
  };
  std::vector<PaperRow> rows;
  rows.push_back({"telescope rod speed u3_dot (mean over window)", "m/s", 0.058,
                  mean_rate([](const Sample& s) { return s.u3; }), kNaN, "calibrated"});
  rows.push_back({"first section angular speed alpha_dot (mean over window)", "rad/s", 0.077,
                  mean_rate([](const Sample& s) { return s.alpha; }), kNaN, "calibrated"});
  rows.push_back({"second section angular speed beta_dot (mean over window)", "rad/s", 0.2,
                  mean_rate([](const Sample& s) { return s.beta; }), kNaN, "calibrated"});

  // start pressures: the first sample, taken once the valves have begun to open
  const bool have = !samples.empty();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({"pressure at the start of motion p" + std::to_string(i + 1), "Pa", 2e7,
                    have ? samples.front().p[i] : kNaN, have ? samples.front().t : kNaN,
                    "predicted"});
  }
  rows.push_back({"steady pressure p1 (mean over window)", "Pa", 5e6,
                  window_mean(samples, [](const Sample& s) { return s.p[0]; }, t_a, t_b), kNaN,
                  "predicted"});
  rows.push_back({"steady pressure p2 (mean over window)", "Pa", 5e6,
                  window_mean(samples, [](const Sample& s) { return s.p[1]; }, t_a, t_b), kNaN,
                  "predicted"});

  // the largest cargo deviation and when it happens
  double nu_max = kNaN, t_max = kNaN;
  for (const Sample& s : samples)
    if (std::isnan(nu_max) || std::abs(s.nu) > nu_max) nu_max = std::abs(s.nu), t_max = s.t;
  rows.push_back({"largest cargo deviation |nu|", "rad", 0.34, nu_max, t_max, "predicted"});
  return rows;
}

}  // namespace jibsim
