// test_control.cpp - closed-loop control on the paper's crane: the tip Jacobian and
// its damped inverse against finite differences, the feed-forward against the free rod
// speed, the joint law reaching and holding a target, anti-windup against plain PI,
// the tip law following a line, sway damping against the same law without it, a
// user's callable called at the period, and bad [control] values refused. Every
// controlled run on both hydraulic models, each checked physical (expect_physical); the
// cases the default design cannot meet are marked in known() with their reasons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/sim/control.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace jibsim {
namespace {

// central differences of smooth trigonometric functions with h = 1e-6: truncation
// O(h^2) ~ 1e-12 times the third derivative (~ l1 + l2 + u3 < 10 m), rounding ~ 1e-16 / h
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;

Vec4 pose(double alpha, double beta, double u3) { return {alpha, beta, u3, 0.0}; }

Eigen::Vector2d tip_of(const Crane& c, double alpha, double beta, double u3) {
  return body_points(c, pose(alpha, beta, u3)).tip;
}

// the paper's pose at t = 5 s of its simultaneous motion (docs/MODEL.md §11)
std::array<double, 3> paper_pose_at_5s() {
  Scenario s;
  s.solver.t_end = 5.0;
  const SimulationResult r = simulate(s);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  const Sample& last = r.samples.back();
  return {last.alpha, last.beta, last.u3};
}

// ---------------------------------------------------------------------------------------
// every controlled run on both hydraulic models, and physical

// the shipped scenario `name` (scenarios/<name>.toml)
Scenario shipped(const std::string& name) {
  return io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/" + name + ".toml", {});
}

// the spools' lag of the compressible runs: a proportional valve of 3.2 Hz bandwidth,
// the valve the laws' defaults are designed with (docs/CONTROL.md §8) [s]
constexpr double kSpoolTimeConstant = 0.05;

const HydraulicsModel kModels[] = {HydraulicsModel::paper, HydraulicsModel::compressible};

// `s` on `model`: the paper's drive as the paper has it; the compressible model with the
// hydraulics of paper2020_compressible.toml (its calibrated flows, 0.5 % air) and, with
// `lag`, spools of kSpoolTimeConstant (the paper's drive has no spool state). A crane of
// its own (loader_crane_15tm) keeps its flows.
Scenario on_model(Scenario s, HydraulicsModel model, bool lag = true) {
  s.crane.hydraulics.model = model;
  if (model != HydraulicsModel::compressible) return s;
  const Scenario c = shipped("paper2020_compressible");
  s.crane.hydraulics.air_fraction = c.crane.hydraulics.air_fraction;
  const Scenario paper;
  for (int i = 0; i < 3; ++i) {
    Cylinder& cyl = s.crane.cylinders[i];
    if (cyl.qmax == paper.crane.cylinders[i].qmax) cyl.qmax = c.crane.cylinders[i].qmax;
    if (lag) cyl.spool_time_constant = kSpoolTimeConstant;
  }
  return s;
}

// the largest dynamic coefficient a controlled move may show: a crane's structure is
// sized for the static load times a factor of about 2 for hoisting with loader cranes [-]
constexpr double kDynamicCoefficientBound = 2.5;

// What makes a run not physical, in words, and its numbers: the library's model_findings
// (the one definition behind summary.json "physical": slack rope, a chamber below vacuum,
// a pressure above its relief setting, a force beyond the rating), and for a controller
// a crane could run also every chamber within its relief setting (the compressible
// model's relief valves not even opening) and the dynamic coefficients below the bound.
struct Physics {
  std::vector<std::string> violations;
  std::string numbers;  // peak pressures, dynamic coefficients, chambers, rope
};

Physics physics_of(const Scenario& s, const SimulationResult& r) {
  Physics out;
  if (!r.status.ok()) out.violations.push_back("the run failed: " + r.status.message);
  const Measures m = measure_run(s, r);
  for (const ModelWarning& w : model_findings(s, m))
    if (w.non_physical) out.violations.push_back(w.message);
  const bool compressible = s.crane.hydraulics.compressible();
  double low = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    const std::string n = std::to_string(i + 1);
    if (compressible) {
      low = std::min({low, m.value("min_pA" + n), m.value("min_pB" + n)});
      if (m.value("max_pA" + n) > c.relief_pressure_a || m.value("max_pB" + n) > c.relief_pressure_b ||
          m.absent_reason("t_first_relief" + n).empty())
        out.violations.push_back("a relief valve of cylinder " + n + " opens");
    } else if (m.value("peak_pressure" + n) > std::max(c.relief_pressure_a, c.relief_pressure_b)) {
      out.violations.push_back("cylinder " + n + " above its relief setting");
    }
    const double k = m.value("dynamic_coefficient" + n);
    if (!(k < kDynamicCoefficientBound))
      out.violations.push_back(fmt::format("dynamic coefficient {} of cylinder {} at t = {:.3g} s, not below {}", k,
                                           n, m.value("t_peak_force" + n), kDynamicCoefficientBound));
  }
  out.numbers = fmt::format(
      "peak p {:.3g} / {:.3g} / {:.3g} MPa, dynamic coefficients {:.3g} / {:.3g} / {:.3g}{}, rope {}",
      m.value("peak_pressure1") * 1e-6, m.value("peak_pressure2") * 1e-6, m.value("peak_pressure3") * 1e-6,
      m.value("dynamic_coefficient1"), m.value("dynamic_coefficient2"), m.value("dynamic_coefficient3"),
      compressible ? fmt::format(", least chamber {:.3g} bar", low * 1e-5) : std::string(),
      std::isnan(m.value("t_rope_slack")) ? fmt::format("taut (least tension {:.4g} kN)", m.value("min_rope_tension") * 1e-3)
                                          : fmt::format("slack at {:.3g} s", m.value("t_rope_slack")));
  return out;
}

// A check of a controlled run, the outcome `ok`: passes when ok; a case marked `known`
// (the reason it cannot be met with a physical design, docs/CONTROL.md §8) is printed
// as such and must still fail, so that the mark goes when the case is met.
void expect_met(bool ok, const std::string& what, const char* known = nullptr) {
  if (!known) {
    EXPECT_TRUE(ok) << what;
    return;
  }
  std::printf("  KNOWN, not met: %s (%s)\n", what.c_str(), known);
  EXPECT_FALSE(ok) << what << ": now met, drop the mark \"" << known << "\"";
}

// the run `what` is physical (Physics above); prints its numbers
void expect_physical(const Scenario& s, const SimulationResult& r, const std::string& what,
                     const char* known = nullptr) {
  const Physics p = physics_of(s, r);
  std::printf("%s [%s]: %s\n", what.c_str(), to_string(s.crane.hydraulics.model), p.numbers.c_str());
  std::string all;
  for (const std::string& v : p.violations) all += "\n  " + v;
  expect_met(p.violations.empty(), std::string(what) + " [" + to_string(s.crane.hydraulics.model) +
                                       "] physical" + all, known);
}

// The cases of these tests that the default gains, a physical design, do not meet: each
// with the reason (docs/CONTROL.md §8, "Limits of each law"). nullptr: met.
const char* known(const std::string& what, HydraulicsModel model) {
  const bool paper = model == HydraulicsModel::paper;
  // the test's subject, a step target (setpoint_speed = 0): the first command saturates
  // every valve, and the paper's drive pushes with Pn A the moment a valve opens from
  // rest (cylinder 2: 3.17 at 0.01 s against 1.76 for the paper's opening over 0.1 s)
  if (what == "joint step target" && paper) return "the paper's drive opening from rest under a step target";
  // the test's subject, the joint law without its sway feedback: on the compressible
  // drives its loop pumps the pendulum through cylinder 1's resonance (the cargo's swing
  // grows over 12-18 s; cylinder 2's dynamic coefficient reaches 3.5 at 17.6 s)
  if (what == "joint without sway damping" && !paper) return "the joint law without sway feedback on the compressible drives";
  // the load compensation (C3b) takes the static holding load: under the path's
  // accelerations and the spool's lag the compressible drive still lags the path by a
  // few centimetres, and the P law takes it out after the path's end, not within 1 cm
  // 5.5 s later (2.0 cm), nor within 2 cm of the line while moving (2.8 cm)
  if ((what == "tip line end" || what == "tip off the line" || what == "loader tip end") && !paper)
    return "the compressible drive's lag under the path's accelerations";
  // the test's subject: steps of 0.25 in opening every 50 ms on the paper's drive
  if (what == "stepped commands" && paper) return "the test's stepped commands";
  // the paper's drive holding the links with openings near zero, where its pressure
  // jumps through s = 1 at every sign change: CVODE exceeds solver.max_steps at 12.98 s
  // (the cost of CONTROL.md §6; a spool overlap, deadband, holds the rods instead)
  if (what == "anti-windup run" && paper) return "the paper's drive holding at small openings";
  // the test's ki = 2 /s^2, eight times kp^2 / 4 (the PI zero at 2 rad/s, above the
  // crossover) under a step target: below saturation the compressible drive runs slower
  // than the feed-forward, the integral takes up the difference and carries the links
  // past; plain PI, the test's subject, overshoots by 30 % and loads cylinder 2 to 2.77
  // times its holding force as it turns back (13.1 s)
  if (what == "anti-windup overshoot" && !paper) return "ki = 2 /s^2 on the compressible drive";
  if (what == "plain PI" && !paper) return "plain PI's overshoot, the test's subject";
  // the compressible run's sway after the path carries the drives' 5-9 Hz ripple, whose
  // crests fall between 1 ms samples by 1.8e-3 of the peak (the bound is the pendulum's)
  if (what == "sway peak between samples" && !paper) return "the compressible drives' ripple on the sway";
  return nullptr;
}

// the paper's crane under the joint law towards `target` for t_end seconds
Scenario joint_scenario(const std::array<double, 3>& target, double t_end) {
  Scenario s;
  s.solver.t_end = t_end;
  s.solver.output_dt = 1e-2;
  s.control.law = ControlLaw::joint;
  s.control.target = target;
  return s;
}

// largest |nu| over the samples with t >= from [rad]
double sway_after(const std::vector<Sample>& samples, double from) {
  double m = 0.0;
  for (const Sample& x : samples)
    if (x.t >= from) m = std::max(m, std::abs(x.nu));
  return m;
}

TEST(ControlKinematics, TipJacobianMatchesFiniteDifferences) {
  const Crane c;
  for (const auto& q : {std::array<double, 3>{-0.3, -1.2, 1.0}, {0.2, 0.1, 1.4}, {0.6, -0.4, 0.3}}) {
    const Mat23 J = tip_jacobian(c, q[0], q[1], q[2]);
    for (int j = 0; j < 3; ++j) {
      std::array<double, 3> up = q, dn = q;
      up[j] += kFdStep, dn[j] -= kFdStep;
      const Eigen::Vector2d fd = (tip_of(c, up[0], up[1], up[2]) - tip_of(c, dn[0], dn[1], dn[2])) / (2 * kFdStep);
      EXPECT_NEAR(J(0, j), fd.x(), kFdTol) << "column " << j;
      EXPECT_NEAR(J(1, j), fd.y(), kFdTol) << "column " << j;
    }
  }
}

TEST(ControlKinematics, DampedInverseReproducesTheTipVelocity) {
  // at a non-singular pose the weighted inverse gives J q_dot = v up to the damping's
  // bias lambda^2 / sigma_min^2; the tip moved along q_dot (finite differences) does too
  const Crane c;
  const double a = -0.3, b = -1.2, u3 = 1.0;
  const Mat23 J = tip_jacobian(c, a, b, u3);
  const Eigen::Vector2d v(0.2, -0.1);
  const std::array<double, 3> w{1.0, 2.0, 5.0};
  const Vec3 exact = dls_joint_rates(J, w, 0.0, v);
  const Eigen::Vector2d moved = (tip_of(c, a + kFdStep * exact[0], b + kFdStep * exact[1], u3 + kFdStep * exact[2]) -
                                 tip_of(c, a - kFdStep * exact[0], b - kFdStep * exact[1], u3 - kFdStep * exact[2])) /
                                (2 * kFdStep);
  EXPECT_NEAR((moved - v).norm(), 0.0, kFdTol);
  // the weights: of all exact solutions the one of least sum w_j q_dot_j^2, so a
  // step along the null space of J costs more
  Eigen::FullPivLU<Mat23> lu(J);
  const Vec3 n = lu.kernel().col(0);
  const auto cost = [&](const Vec3& x) { return w[0] * x[0] * x[0] + w[1] * x[1] * x[1] + w[2] * x[2] * x[2]; };
  EXPECT_LT(cost(exact), cost(exact + 1e-3 * n));
  EXPECT_LT(cost(exact), cost(exact - 1e-3 * n));
  // a small damping leaves a bias of the order of lambda^2 / sigma_min^2 (sigma_min ~ 1 m)
  const double lambda = 0.05;
  const Vec3 damped = dls_joint_rates(J, w, lambda, v);
  const double sigma_min = Eigen::JacobiSVD<Mat23>(J * Vec3(1 / std::sqrt(w[0]), 1 / std::sqrt(w[1]), 1 / std::sqrt(w[2])).asDiagonal()).singularValues()[1];
  EXPECT_LT((J * damped - v).norm(), v.norm() * lambda * lambda / (sigma_min * sigma_min));
}

TEST(ControlKinematics, FeedforwardOpeningGivesTheRateAtFreeRodSpeed) {
  // o_i Qmax_i / A_i is the free rod speed; it must equal U_i' z_dot_i with the lever
  // arm by finite differences of U_i(z_i), in the sense of the cylinder's direction
  const Crane c = paper_scenario().crane;
  const double a = -0.3, g = -0.9;
  const Vec3 z_dot(0.05, -0.1, 0.02);
  const std::array<double, 3> o = feedforward_openings(c, a, g, z_dot);
  const double dU1 = (cylinder1_kinematics(c.linkage, a + kFdStep).U1 - cylinder1_kinematics(c.linkage, a - kFdStep).U1) / (2 * kFdStep);
  const double dU2 = (cylinder2_kinematics(c.linkage, g + kFdStep).U2 - cylinder2_kinematics(c.linkage, g - kFdStep).U2) / (2 * kFdStep);
  const double u_dot[3] = {dU1 * z_dot[0], dU2 * z_dot[1], z_dot[2]};
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = c.cylinders[i];
    const int sense = o[i] >= 0 ? 1 : -1;
    const double free_speed = cyl.drive_sign(sense) * std::abs(o[i]) * cyl.qmax / cyl.working_area(sense);
    EXPECT_NEAR(free_speed, u_dot[i], 1e-7) << "cylinder " << i + 1;  // FD error of the lever
  }
}

TEST(ControlKinematics, TheDriveGainIsTheSteadySpeedOfEachDriveModel) {
  // (C3b) against each model's own law at the speed it predicts, fully open: the
  // paper's drive (23) through open_cylinder_force gives back the holding force; the
  // orifice valve's two edges in series, the speed found by bisection on the force
  // balance with the model's orifice law, give the same speed
  const Scenario paper = paper_scenario();
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = paper.crane.cylinders[i];
    for (double force : {-0.6, -0.2, 0.0, 0.3, 0.7}) {
      for (bool extending : {true, false}) {
        const int sense = sign_of(cyl.direction) * (extending ? 1.0 : -1.0) > 0.0 ? 1 : -1;
        // a force the working chamber's pressure pushes against: force * Pn A along the sense
        const double f = cyl.drive_sign(sense) * force * paper.crane.hydraulics.pn * cyl.working_area(sense);
        const double g = drive_gain(cyl, paper.crane.hydraulics, f, extending);
        const double u_dot = (extending ? 1.0 : -1.0) * g * cyl.qmax / cyl.working_area(sense);
        const CylinderForce cf = open_cylinder_force(cyl, paper.crane.hydraulics, sense, sense, u_dot);
        EXPECT_NEAR(cf.force, f, 2e-3 * std::abs(cyl.working_area(sense) * paper.crane.hydraulics.pn))
            << "paper's drive, cylinder " << i + 1 << ", load " << force << ", extending " << extending;
      }
    }
  }
  Scenario c = on_model(paper_scenario(), HydraulicsModel::compressible);
  const Hydraulics& h = c.crane.hydraulics;
  // the edges to tank of the P edges' size, and passing qmax at 2 MPa (24b)
  for (double tank_edge_drop : {0.0, 2e6})
  for (int i = 0; i < 3; ++i) {
    Cylinder cyl = c.crane.cylinders[i];
    cyl.tank_edge_drop = tank_edge_drop;
    const ChamberGeometry geo = chamber_geometry(cyl, 1.0);
    const double dp = h.pn - h.tank_pressure, dp_t = tank_edge_drop > 0.0 ? tank_edge_drop : dp;
    for (double force : {-0.4, 0.0, 0.2, 0.5}) {
      for (bool extending : {true, false}) {
        const int sense = sign_of(cyl.direction) * (extending ? 1.0 : -1.0) > 0.0 ? 1 : -1;
        const double f = force * h.pn * geo.area_a;
        // the speed w at which both edges pass A w with the chambers balancing f
        const double a_in = extending ? geo.area_a : geo.area_b, a_out = extending ? geo.area_b : geo.area_a;
        auto chambers = [&](double w, double& p_in, double& p_out) {
          p_in = h.pn - dp * std::pow(a_in * w / cyl.qmax, 2);
          p_out = h.tank_pressure + dp_t * std::pow(a_out * w / cyl.qmax, 2);
        };
        auto excess = [&](double w) {  // the hydraulic force beyond f, along the motion
          double p_in, p_out;
          chambers(w, p_in, p_out);
          const double along = p_in * a_in - p_out * a_out;
          return along - (extending ? f : -f);
        };
        double lo = 0.0, hi = 10.0 * cyl.qmax / std::min(geo.area_a, geo.area_b);
        if (excess(lo) <= 0.0) continue;  // a load the supply cannot move
        for (int k = 0; k < 200; ++k) (excess(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
        const double w = 0.5 * (lo + hi);
        double p_in, p_out;
        chambers(w, p_in, p_out);
        // the model's orifice law passes A w through each edge there
        EXPECT_NEAR(cyl.qmax * orifice_characteristic(h.pn - p_in, dp, h.laminar_pressure), a_in * w,
                    1e-9 * cyl.qmax + 1e-3 * a_in * w);
        EXPECT_NEAR(cyl.qmax * orifice_characteristic(p_out - h.tank_pressure, dp_t, h.laminar_pressure), a_out * w,
                    1e-9 * cyl.qmax + 1e-3 * a_out * w);
        const double expected = std::clamp(w * cyl.working_area(sense) / cyl.qmax, kMinDriveGain, 1.0 / kMinDriveGain);
        EXPECT_NEAR(drive_gain(cyl, h, f, extending), expected, 1e-9)
            << "orifice valve, cylinder " << i + 1 << ", load " << force << ", extending " << extending
            << ", tank edge drop " << tank_edge_drop;
      }
    }
  }
}

TEST(ControlKinematics, TheSetPointRisesHoldsAndFallsOverThePendulumPeriod) {
  // (C11): the ends, the rate as the derivative of the position, the held rate, the
  // ramps of one pendulum period, and the duration rule read through (C3b): at its held
  // rate the slowest coordinate asks for an opening of exactly setpoint_speed
  const Scenario s = on_model(paper_scenario(), HydraulicsModel::compressible);
  const Vec3 z0(s.initial.alpha, s.initial.beta - s.initial.alpha, s.initial.u3);
  const std::array<double, 3> t = paper_pose_at_5s();
  const Vec3 z1(t[0], t[1] - t[0], t[2]);
  const double ramp = setpoint_ramp(s.crane);
  EXPECT_NEAR(ramp, 2 * std::numbers::pi * std::sqrt(s.crane.l3 / s.crane.g), 1e-12);
  const double duration = setpoint_duration(s, z0, z1, s.control.setpoint_speed, ramp);
  ASSERT_GT(duration, 2 * ramp);
  EXPECT_EQ(setpoint_at(z0, z1, duration, ramp, 0.0).z, z0);
  EXPECT_EQ(setpoint_at(z0, z1, duration, ramp, duration).z, z1);
  EXPECT_EQ(setpoint_at(z0, z1, duration, ramp, duration).z_dot, Vec3::Zero());
  const Vec3 held = (z1 - z0) / (duration - ramp);
  for (double x = 0.05; x < duration; x += 0.37) {
    const SetPoint p = setpoint_at(z0, z1, duration, ramp, x);
    const Vec3 fd = (setpoint_at(z0, z1, duration, ramp, x + 1e-6).z - setpoint_at(z0, z1, duration, ramp, x - 1e-6).z) / 2e-6;
    EXPECT_LT((p.z_dot - fd).norm(), 1e-6 * held.norm()) << "t = " << x;
    const double shape = std::min({1.0, x / ramp, (duration - x) / ramp});
    EXPECT_LT((p.z_dot - held * shape).norm(), 1e-12 * held.norm()) << "t = " << x;
  }
  const std::array<double, 3> o = law_openings(s, z0[0], z0[0] + z0[1], z0[2], held, Vec3::Zero());
  const double largest = std::max({std::abs(o[0]), std::abs(o[1]), std::abs(o[2])});
  EXPECT_NEAR(largest, s.control.setpoint_speed, 1e-9);
  // a step when setpoint_speed is 0, and nothing to move
  EXPECT_EQ(setpoint_duration(s, z0, z1, 0.0, ramp), 0.0);
  EXPECT_EQ(setpoint_at(z0, z1, 0.0, ramp, 0.0).z, z1);
  EXPECT_EQ(setpoint_duration(s, z0, z0, 0.8, ramp), 0.0);
}

TEST(ControlKinematics, TheReferenceSwayIsTheLinearPendulumUnderTheTipAcceleration) {
  // (C12) against the closed form: from rest under a constant acceleration a the
  // undamped pendulum swings about -a / g, nu = -(a / g)(1 - cos(omega t)); damped, its
  // swing decays as exp(-c t / 2)
  const Crane c;
  const double omega = std::sqrt(c.g / c.l3), a = 0.3;
  for (double t : {0.01, 0.37, 1.0, 2.5}) {
    const ReferenceSway x = advance_reference_sway(c, {}, a, 0.0, t);
    EXPECT_NEAR(x.nu, -a / c.g * (1.0 - std::cos(omega * t)), 1e-15) << t;
    EXPECT_NEAR(x.nu_dot, -a / c.g * omega * std::sin(omega * t), 1e-14) << t;
  }
  const double k = 4.0, wd = std::sqrt(omega * omega - k * k / 4.0), t = 1.3;
  const ReferenceSway d = advance_reference_sway(c, {0.01, 0.0}, 0.0, k, t);
  EXPECT_NEAR(d.nu, 0.01 * std::exp(-k * t / 2.0) * (std::cos(wd * t) + k / (2.0 * wd) * std::sin(wd * t)), 1e-14);
  // critically damped (c = 2 omega): nu = nu0 (1 + omega t) exp(-omega t), exactly on
  // the series branch; overdamped (c = 3 omega): the two real exponents r1,2 =
  // -zeta -+ sqrt(zeta^2 - omega^2) from nu0 at rest
  const ReferenceSway cd = advance_reference_sway(c, {0.01, 0.0}, 0.0, 2.0 * omega, t);
  EXPECT_NEAR(cd.nu, 0.01 * (1.0 + omega * t) * std::exp(-omega * t), 1e-15);
  EXPECT_NEAR(cd.nu_dot, -0.01 * omega * omega * t * std::exp(-omega * t), 1e-14);
  const double zeta = 1.5 * omega, root = std::sqrt(zeta * zeta - omega * omega);
  const double r1 = -zeta - root, r2 = -zeta + root;
  const ReferenceSway od = advance_reference_sway(c, {0.01, 0.0}, 0.0, 2.0 * zeta, t);
  EXPECT_NEAR(od.nu, 0.01 * (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1), 1e-15);
  EXPECT_NEAR(od.nu_dot, 0.01 * r1 * r2 * (std::exp(r1 * t) - std::exp(r2 * t)) / (r2 - r1), 1e-14);
  // the solution's flow: two steps are one step, in each regime and across the series'
  // threshold (c near 2 omega)
  for (double cr : {0.0, 4.0, 2.0 * omega * (1.0 - 1e-5), 2.0 * omega, 3.0 * omega}) {
    const ReferenceSway x0{0.02, -0.05};
    const ReferenceSway one = advance_reference_sway(c, x0, 0.3, cr, 0.9);
    const ReferenceSway two = advance_reference_sway(c, advance_reference_sway(c, x0, 0.3, cr, 0.4), 0.3, cr, 0.5);
    EXPECT_NEAR(one.nu, two.nu, 1e-15) << cr;
    EXPECT_NEAR(one.nu_dot, two.nu_dot, 1e-14) << cr;
  }
  // the set-point's tip velocity: (C1) times the joint rates of the driven rates
  const Vec3 z(-0.3, -0.9, 1.0), z_dot(0.05, -0.1, 0.02);
  const Vec3 q_dot(z_dot[0], z_dot[0] + z_dot[1], z_dot[2]);
  const Eigen::Vector2d up = tip_of(c, z[0] + kFdStep * q_dot[0], z[0] + z[1] + kFdStep * q_dot[1], z[2] + kFdStep * q_dot[2]);
  const Eigen::Vector2d dn = tip_of(c, z[0] - kFdStep * q_dot[0], z[0] + z[1] - kFdStep * q_dot[1], z[2] - kFdStep * q_dot[2]);
  EXPECT_NEAR(setpoint_tip_velocity_x(c, z, z_dot), (up.x() - dn.x()) / (2 * kFdStep), kFdTol);
}

TEST(ControlKinematics, TheCommandFilterLagsOnlyTheCompressibleSpoolsWithoutLag) {
  // (C13): a command of 1 held from t = 0 reaches 1 - exp(-t / tau) at the calls; a
  // spool with a lag of its own, and the paper's drive, get the command as it is
  Scenario s = on_model(Scenario{}, HydraulicsModel::compressible, false);
  s.crane.cylinders[1].spool_time_constant = kSpoolTimeConstant;
  CommandFilter f(s);
  Sample x{};
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.01 * k;
    const ValveCommands o = f.apply(t, x, {1.0, 1.0, -0.5});
    EXPECT_NEAR(*o[0], -std::expm1(-t / kDesignSpoolTimeConstant), 1e-12) << t;
    EXPECT_EQ(*o[1], 1.0) << t;
    EXPECT_NEAR(*o[2], 0.5 * std::expm1(-t / kDesignSpoolTimeConstant), 1e-12) << t;
  }
  CommandFilter paper(on_model(Scenario{}, HydraulicsModel::paper));
  EXPECT_EQ(*paper.apply(0.0, x, {0.7, 0.2, -0.1})[0], 0.7);
}

// The laws' defaults on the compressible model's own spools, without lag: the laws filter
// their commands (C13) at the design's valve bandwidth, so the joint law with its sway
// feedback converges (unfiltered, the same run swings the cargo to 0.25 rad by 28 s) and
// the shipped tip design holds
TEST(ControlStability, TheLawsAreStableOnSpoolsWithoutLag) {
  const std::array<double, 3> target = paper_pose_at_5s();
  const Scenario s = on_model(joint_scenario(target, 28.0), HydraulicsModel::compressible, false);
  const SimulationResult r = simulate(s);
  expect_physical(s, r, "joint law, spools without lag, 28 s");
  double worst = 0.0;
  for (const Sample& x : r.samples)
    if (x.t >= 10.0)
      worst = std::max({worst, std::abs(x.alpha - target[0]), std::abs(x.beta - target[1]), std::abs(x.u3 - target[2])});
  const double sway = sway_after(r.samples, 20.0);
  std::printf("joint law, spools without lag: largest error from 10 s %.3g, largest sway from 20 s %.3g rad\n", worst, sway);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(sway, 0.005);
  Scenario tip = shipped("paper2020_tip_control");
  for (Cylinder& c : tip.crane.cylinders) c.spool_time_constant = 0.0;
  expect_physical(tip, simulate(tip), "the shipped tip scenario, spools without lag");
}

TEST(ControlLoop, UserCallableIsCalledAtThePeriodAndItsCommandsAppear) {
  // each command ramped over the period (a step of 0.25 in opening every 50 ms slackens
  // the rope on the paper's drive); the compressible model's spools without a lag here,
  // so that the openings are the commands
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    Scenario s = on_model(Scenario{}, model, false);
    s.solver.t_end = 1.0;
    constexpr double kPeriod = 0.05;
    std::vector<double> times;
    auto f = [&](double t, const Sample& x) -> ValveCommands {
      EXPECT_EQ(x.t, t);
      times.push_back(t);
      // cylinder 1 alternates between 0.5 and 0.25; the others left to their schedules
      return {times.size() % 2 ? 0.5 : 0.25, std::nullopt, std::nullopt};
    };
    const SimulationResult r = simulate_closed_loop(std::make_shared<const Model>(s), f, {kPeriod, kPeriod});
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    // t_k = k T for k = 0 .. 19: the run ends at t_end = 20 T, no call there
    ASSERT_EQ(times.size(), 20u);
    for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], k * kPeriod, 1e-12);
    // a sample in (t_k, t_k+1] shows the ramp from the command of t_k-1 (at k = 0 the
    // schedule's opening) to that of t_k (one at t_k itself was recorded before the
    // command); cylinder 2 its schedule throughout
    const double start = r.samples.front().opening[0];
    for (const Sample& x : r.samples) {
      const long k = long(std::ceil(x.t / kPeriod - 1e-6)) - 1;  // 1e-6: grid rounding
      if (k < 0) continue;
      const double from = k == 0 ? start : (k % 2 == 1 ? 0.5 : 0.25), to = k % 2 == 0 ? 0.5 : 0.25;
      const double f_ramp = std::min(1.0, (x.t - double(k) * kPeriod) / kPeriod);
      EXPECT_NEAR(x.opening[0], from + f_ramp * (to - from), 1e-9) << "t = " << x.t;
      EXPECT_NEAR(x.opening[1], std::min(1.0, x.t / 0.1), 1e-12) << "t = " << x.t;
    }
    expect_physical(s, r, "a callable's ramped commands");
  }
}

TEST(ControlLoop, TheSampleAtTimeZeroIsThatOfTheCommandsFromTimeZero) {
  // a controller that opens the valves to fixed commands at t = 0 as steps and holds
  // them is the open-loop run whose schedules are those openings from t = 0: the two
  // runs' samples at t = 0 (the first row of trajectory.csv) are the same state, not
  // the scenario's own schedule that the commands replace
  const ValveCommands fixed{0.3, 0.2, -0.1};
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    Scenario s = on_model(Scenario{}, model, false);
    s.solver.t_end = 0.05;
    const SimulationResult closed = simulate_closed_loop(
        std::make_shared<const Model>(s), [&](double, const Sample&) { return fixed; }, {0.01, 0.0});
    Scenario open = s;
    for (int i = 0; i < 3; ++i) {
      open.crane.cylinders[i].spool.points = {{0.0, *fixed[i]}};
      open.crane.cylinders[i].close_at = TargetClose{};
    }
    const SimulationResult reference = simulate(open);
    ASSERT_TRUE(closed.status.ok() && reference.status.ok());
    const Sample& a = closed.samples.front();
    const Sample& b = reference.samples.front();
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(a.opening[i], *fixed[i]) << "opening" << i + 1;
      EXPECT_NEAR(a.f[i], b.f[i], 1e-6 * std::abs(b.f[i]) + 1e-6) << "f" << i + 1;
      EXPECT_NEAR(a.p[i], b.p[i], 1e-6 * std::abs(b.p[i]) + 1e-3) << "p" << i + 1;
    }
    EXPECT_NEAR(a.rope_tension, b.rope_tension, 1e-6 * std::abs(b.rope_tension)) << "rope_tension";
    EXPECT_NEAR(a.nu_ddot, b.nu_ddot, 1e-9 + 1e-6 * std::abs(b.nu_ddot)) << "nu_ddot";
  }
}

TEST(ControlJoint, BringsEachLinkToThePaperPoseAtFiveSecondsAndHoldsIt) {
  const std::array<double, 3> target = paper_pose_at_5s();
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    const Scenario s = on_model(joint_scenario(target, 14.0), model);
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    // the tolerance, 0.005 rad / 0.005 m, from 10 s on (the paper's open-loop move
    // takes 5 s at full opening; the PI law slows down near the target)
    constexpr double kTol = 0.005, kSettled = 10.0;
    double worst[3] = {0, 0, 0};
    for (const Sample& x : r.samples) {
      if (x.t < kSettled) continue;
      worst[0] = std::max(worst[0], std::abs(x.alpha - target[0]));
      worst[1] = std::max(worst[1], std::abs(x.beta - target[1]));
      worst[2] = std::max(worst[2], std::abs(x.u3 - target[2]));
    }
    std::printf("joint law [%s]: largest error after %g s: %.3g rad, %.3g rad, %.3g m\n", to_string(model), kSettled,
                worst[0], worst[1], worst[2]);
    expect_met(std::max({worst[0], worst[1], worst[2]}) < kTol, "each coordinate within 0.005 from 10 s on",
               known("joint tracking", model));
    expect_physical(s, r, "joint law", known("joint with a set-point", model));
  }
}

// the largest overshoot of each driven coordinate past its target, in the direction of
// the move from the start [rad, rad, m]
std::array<double, 3> overshoot(const std::vector<Sample>& samples, const std::array<double, 3>& target) {
  const Sample& x0 = samples.front();
  const double z0[3] = {x0.alpha, x0.beta - x0.alpha, x0.u3};
  const double zt[3] = {target[0], target[1] - target[0], target[2]};
  std::array<double, 3> worst{0, 0, 0};
  for (const Sample& x : samples) {
    const double z[3] = {x.alpha, x.beta - x.alpha, x.u3};
    for (int i = 0; i < 3; ++i)
      worst[i] = std::max(worst[i], (z[i] - zt[i]) * (zt[i] > z0[i] ? 1.0 : -1.0));
  }
  return worst;
}

TEST(ControlJoint, AntiWindupKeepsTheOvershootSmallWherePlainPiOvershoots) {
  // the target as a step (setpoint_speed 0): the move to the paper's 5 s pose saturates
  // every valve for seconds (a demand of kp e = 0.4 rad/s against the 0.077 rad/s of a
  // fully open valve 1); a strong integral gain then winds up without anti-windup and
  // carries the links past their targets
  const std::array<double, 3> target = paper_pose_at_5s();
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    Scenario s = on_model(joint_scenario(target, 14.0), model);
    s.control.ki = {2.0, 2.0, 2.0};
    s.control.setpoint_speed = 0.0;
    // the PI law alone: a step target has no reference sway (C12), so the sway feedback
    // would act on the whole swing the step starts and add its own overshoot
    s.control.sway_damping = false;
    const SimulationResult with = simulate(s);
    Scenario plain = s;
    plain.control.anti_windup = false;
    const SimulationResult without = simulate(plain);
    const bool ran = with.status.ok() && without.status.ok();
    expect_met(ran, "both runs reach t_end: " + with.status.message + " / " + without.status.message,
               known("anti-windup run", model));
    if (!ran) continue;
    const std::array<double, 3> o_with = overshoot(with.samples, target), o_without = overshoot(without.samples, target);
    std::printf("[%s] overshoot alpha, gamma, u3: anti-windup %.3g %.3g %.3g, plain PI %.3g %.3g %.3g\n",
                to_string(model), o_with[0], o_with[1], o_with[2], o_without[0], o_without[1], o_without[2]);
    // bound: 5 % of each coordinate's step, a well-damped response; plain PI exceeds it
    const Sample& x0 = with.samples.front();
    const double step[3] = {std::abs(target[0] - x0.alpha), std::abs(target[1] - target[0] - (x0.beta - x0.alpha)),
                            std::abs(target[2] - x0.u3)};
    for (int i = 0; i < 3; ++i) {
      expect_met(o_with[i] < 0.05 * step[i], fmt::format("anti-windup overshoot of coordinate {} below 5 %", i),
                 known("anti-windup overshoot", model));
      EXPECT_GT(o_without[i], 0.05 * step[i]) << "coordinate " << i;
    }
    expect_physical(s, with, "joint law, ki 2, anti-windup", known("joint step target", model));
    expect_physical(plain, without, "joint law, ki 2, plain PI", known("plain PI", model));
  }
}

// the tip of a crane's start pose (the paper's by default), and a line of 1.2 m from it,
// outwards and up, from t0 to t1 = t0 + 6 s. A crane cannot jump in speed: the tip
// speeds up and slows down at 0.24 m/s^2 over the first and the last second (a path
// linear between points, in steps of 0.048 m/s every 0.2 s, as the shipped scenario's
// path), 0.24 m/s between.
struct Line {
  Eigen::Vector2d a, b;
  double t0, t1;
};
Line tip_line(const Scenario& base = Scenario{}) {
  const InitialState& x = base.initial;
  const Eigen::Vector2d a = tip_of(base.crane, x.alpha, x.beta, x.u3);
  const Eigen::Vector2d dir(std::cos(0.5), std::sin(0.5));  // outwards and up
  return {a, a + 1.2 * dir, 0.5, 6.5};
}

constexpr double kLineSpeedUp = 1.0;  // [s]
constexpr int kLineSteps = 5;         // speed steps over kLineSpeedUp

std::vector<PathPoint> line_path(const Line& l) {
  const double T = l.t1 - l.t0, length = (l.b - l.a).norm();
  const double v = length / (T - kLineSpeedUp), acc = v / kLineSpeedUp;
  const auto travelled = [&](double t) {  // constant acceleration, cruise, deceleration
    if (t < kLineSpeedUp) return 0.5 * acc * t * t;
    if (t < T - kLineSpeedUp) return 0.5 * acc * kLineSpeedUp * kLineSpeedUp + v * (t - kLineSpeedUp);
    return length - 0.5 * acc * (T - t) * (T - t);
  };
  const Eigen::Vector2d dir = (l.b - l.a) / length;
  std::vector<PathPoint> path{{0.0, l.a.x(), l.a.y()}};
  std::vector<double> times;
  for (int k = 0; k <= kLineSteps; ++k) times.push_back(kLineSpeedUp * k / kLineSteps);
  for (int k = kLineSteps; k >= 0; --k) times.push_back(T - kLineSpeedUp * k / kLineSteps);
  for (double t : times) {
    const Eigen::Vector2d p = t >= T ? l.b : Eigen::Vector2d(l.a + travelled(t) * dir);
    path.push_back({l.t0 + t, p.x(), p.y()});
  }
  return path;
}

Scenario tip_scenario(bool sway) {
  const Line l = tip_line();
  Scenario s;
  s.solver.t_end = 12.0;
  s.solver.output_dt = 1e-2;
  s.control.law = ControlLaw::tip;
  s.control.path = line_path(l);
  s.control.sway_damping = sway;
  return s;
}

// largest distance of the tip from the line segment [rad]
double off_line(const std::vector<Sample>& samples, const Line& l) {
  const Eigen::Vector2d d = (l.b - l.a).normalized();
  double m = 0.0;
  for (const Sample& x : samples) {
    const Eigen::Vector2d p(x.tip_x - l.a.x(), x.tip_y - l.a.y());
    m = std::max(m, std::abs(d.x() * p.y() - d.y() * p.x()));
  }
  return m;
}

TEST(ControlTip, FollowsAStraightLineAndStopsAtItsEnd) {
  const Line l = tip_line();
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    const Scenario s = on_model(tip_scenario(false), model);
    const SimulationResult r = simulate(s);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    // tracking error against the moving reference after 1 s of settling past the start
    double track = 0.0;
    for (const Sample& x : r.samples) {
      if (x.t < l.t0 + 1.0) continue;
      const PathState p = path_at(s.control.path, x.t);
      track = std::max(track, (p.position - Eigen::Vector2d(x.tip_x, x.tip_y)).norm());
    }
    const Sample& last = r.samples.back();
    const double end = (Eigen::Vector2d(last.tip_x, last.tip_y) - l.b).norm();
    const double line = off_line(r.samples, l);
    std::printf("tip law [%s]: largest distance from the line %.3g m, tracking error %.3g m, end %.3g m\n",
                to_string(model), line, track, end);
    // the bounds: 2 cm off the line, 1 cm at the end
    expect_met(line < 0.02, fmt::format("off the line {:.3g} m < 0.02 m", line), known("tip off the line", model));
    expect_met(end < 0.01, fmt::format("end {:.3g} m < 0.01 m", end), known("tip line end", model));
    expect_physical(s, r, "tip law along the line");
  }
}

// the tip law along tip_line() with each command ramped over the whole period (so that
// the openings are continuous), for t_end seconds, samples every 1 ms (an error after a
// corner lasts a few milliseconds)
Scenario ramped_tip_scenario(HydraulicsModel model, double t_end, double rtol) {
  Scenario s = on_model(tip_scenario(false), model);
  s.solver.output_dt = 1e-3;
  s.solver.t_end = t_end;
  s.solver.rtol = rtol;
  s.solver.atol = rtol / 100.0;
  s.control.ramp = s.control.period;
  return s;
}

struct RampedRun {
  std::vector<double> end;  // the state at t_end
  std::vector<Sample> samples;
  SolverStats stats;
  long commands = 0;
  SimulationResult result;
};

RampedRun run_ramped(const Scenario& s, RampContinuation c = RampContinuation::automatic) {
  SimulationOptions opt;
  opt.ramp_continuation = c;
  Simulator sim(std::make_shared<const Model>(s), opt);
  run_scenario_control(sim);
  EXPECT_TRUE(sim.status().ok()) << sim.status().message;
  return {sim.state(), sim.samples(), sim.stats(), std::lround(s.solver.t_end / s.control.period), sim.result()};
}

// largest difference of alpha, beta, u3 at the end [rad or m]
double end_pose_difference(const RampedRun& a, const RampedRun& b) {
  double d = 0.0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a.end[k] - b.end[k]));
  return d;
}

// largest difference of a trajectory column over the samples, relative to that column's
// largest magnitude in `ref` (columns that are zero throughout left out): of every
// column, or of those named in `only`
double worst_column_difference(const RampedRun& a, const RampedRun& ref, std::string& where,
                               const std::vector<std::string>& only = {}) {
  double worst = 0.0;
  for (const Column& c : trajectory_columns()) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < ref.samples.size() && k < a.samples.size(); ++k) {
      scale = std::max(scale, std::abs(c.get(ref.samples[k])));
      diff = std::max(diff, std::abs(c.get(a.samples[k]) - c.get(ref.samples[k])));
    }
    if (scale > 0.0 && diff / scale > worst) worst = diff / scale, where = c.name;
  }
  return worst;
}

// A ramped command starts from the present opening, so in the compressible model CVODE
// goes on with its history at the command and at the ramp's end instead of restarting
// from order 1 (docs/CONTROL.md §6); the paper's drive restarts (see the next
// test). Checked against the same run at rtol 1e-11: the end pose within 1e-5 (the loop
// feeds each period's integration error back, so the pose differs by more than rtol;
// 1e-5 rad is 0.1 mm at the tip, against the law's centimetres), every column within
// 2e-4 of its range (measured on 3 s of the benchmark's path, 1 ms samples: 4.8e-5 at most,
// u3_ddot, against 1.0e-4 with a restart at every command; here 1.6e-5).
TEST(ControlLoop, RampedCommandsContinueTheCompressibleIntegration) {
  const Scenario s = ramped_tip_scenario(HydraulicsModel::compressible, 3.0, 1e-8);
  const RampedRun r = run_ramped(s);
  expect_physical(s, r.result, "tip law, 3 s, ramped");
  const RampedRun ref = run_ramped(ramped_tip_scenario(HydraulicsModel::compressible, 3.0, 1e-11));
  std::string where;
  const double worst = worst_column_difference(r, ref, where);
  const double d = end_pose_difference(r, ref);
  std::printf("compressible, %ld ramped commands: %ld continued, %ld restarts, %ld steps; end pose %.2g, "
              "%s %.2g of its range from rtol 1e-11\n",
              r.commands, r.stats.continued, r.stats.restarts, r.stats.steps, d, where.c_str(), worst);
  EXPECT_LT(d, 1e-5);
  EXPECT_LT(worst, 2e-4) << where;
  // each period continues at its command and at its ramp's end (the same instant as
  // the next command, so once or twice); restarts only where a valve changes state
  // (a valve the hold kept closed starts to open)
  EXPECT_GT(r.stats.continued, r.commands - 10);
  EXPECT_LT(r.stats.restarts, 10);
}

// The paper's drive makes its force of the rod speed with a damping that grows as 1/Q:
// the speed error a continued history leaves at a ramp's corner, within the error test,
// puts its forces, pressures and loads far off. Continued anyway (`always`): some force,
// pressure or joint load more than 1e-5 of its range from rtol 1e-11 (measured 8.5e-5);
// with the restarts of `automatic`, below 1e-6 (measured 4e-8). And where the drive
// holds the start pose with openings of 1e-5 (the path's first 0.5 s) the continued
// corrector fails as the path starts to move: CVODE restarts from its last step there
// (without that the run ends in a solver failure at t = 0.5 s).
TEST(ControlLoop, ThePaperDriveRestartsAtRampsForItsForces) {
  auto scenario = [](double rtol) {
    Scenario s = ramped_tip_scenario(HydraulicsModel::paper, 3.0, rtol);
    s.control.path = {{0.0, 4.9084, -3.9782}, {0.5, 4.9084, -3.9782}, {5.5, 4.9084, -2.9782}};
    return s;
  };
  const RampedRun ref = run_ramped(scenario(1e-11));
  const RampedRun restarted = run_ramped(scenario(1e-8));
  expect_physical(scenario(1e-8), restarted.result, "tip law from the hold, 3 s", known("paper restarts path", HydraulicsModel::paper));
  const RampedRun continued = run_ramped(scenario(1e-8), RampContinuation::always);
  const std::vector<std::string> loads{"f1", "f2", "f3", "p1", "p2", "p3", "reaction_O_x", "reaction_O_y",
                                       "reaction_E_x", "reaction_E_y", "rope_tension"};
  std::string w_restarted, w_continued;
  const double e_restarted = worst_column_difference(restarted, ref, w_restarted, loads);
  const double e_continued = worst_column_difference(continued, ref, w_continued, loads);
  std::printf("paper drive from the hold: restarted %s %.2g, continued %s %.2g of its range from rtol 1e-11; "
              "continued %ld, restarts %ld\n",
              w_restarted.c_str(), e_restarted, w_continued.c_str(), e_continued, continued.stats.continued,
              continued.stats.restarts);
  EXPECT_EQ(restarted.stats.continued, 0);
  EXPECT_LT(e_restarted, 1e-6) << w_restarted;
  EXPECT_GT(e_continued, 1e-5) << w_continued;
  // the continued run reached t_end (run_ramped checks the status) with one restart
  // from its last step where the hold ends, and every other instant continued
  EXPECT_GT(continued.stats.continued, continued.commands);
  EXPECT_LT(end_pose_difference(continued, ref), 1e-5);
}

// Which instants continue: cylinder 1 alternating between 0.5 and 0.25 every 0.05 s for
// 1 s, the others on the paper's schedules (a corner at 0.1 s, the end of their ramps),
// continued wherever allowed (`always`). Ramped, every command and every end of a
// commanded ramp continues, and the scenario's corner at 0.1 s restarts; stepped, every
// command restarts.
TEST(ControlLoop, OnlyContinuousCommandsContinueAndScenarioCornersRestart) {
  Scenario s;
  s.solver.t_end = 1.0;
  constexpr double kPeriod = 0.05;
  long calls = 0;
  auto f = [&](double, const Sample&) -> ValveCommands {
    return {++calls % 2 ? 0.5 : 0.25, std::nullopt, std::nullopt};
  };
  const auto model = std::make_shared<const Model>(s);
  SimulationOptions opt;
  opt.record_samples = false;
  opt.ramp_continuation = RampContinuation::always;
  const SimulationResult ramped_run = simulate_closed_loop(model, f, {kPeriod, kPeriod}, opt);
  const SolverStats ramped = ramped_run.stats;
  calls = 0;
  const SimulationResult stepped_run = simulate_closed_loop(model, f, {kPeriod, 0.0}, opt);
  const SolverStats stepped = stepped_run.stats;
  expect_physical(s, ramped_run, "a callable's ramped commands, continued");
  expect_physical(s, stepped_run, "a callable's stepped commands", known("stepped commands", HydraulicsModel::paper));
  // 20 commands, and 19 ends of a ramp at the next command (the last ends at t_end),
  // but the one at 0.1 s is the scenario's corner too, which restarts
  EXPECT_EQ(ramped.restarts, 2);  // t = 0 and the scenario's corner at 0.1 s
  EXPECT_EQ(ramped.continued, 20 + 18);
  EXPECT_EQ(stepped.continued, 0);
  EXPECT_EQ(stepped.restarts, 1 + 20 + 1);  // t = 0, each command, the corner at 0.1 s
  // never: the same ramps restart at every command
  opt.ramp_continuation = RampContinuation::never;
  calls = 0;
  const SolverStats never = simulate_closed_loop(model, f, {kPeriod, kPeriod}, opt).stats;
  EXPECT_EQ(never.continued, 0);
  EXPECT_GE(never.restarts, 1 + 20);
}

TEST(ControlTip, TrajectoryCarriesTheCommandedTipAndItsError) {
  // the commanded tip is the path's point at each row's time, found here by linear
  // interpolation between the path's points (held at a before t0 and at b after t1); the
  // error is its distance from the tip
  const Line l = tip_line();
  const Scenario s = tip_scenario(false);
  const std::vector<PathPoint>& path = s.control.path;
  const auto commanded_at = [&](double t) -> Eigen::Vector2d {
    if (t <= l.t0) return l.a;
    if (t >= l.t1) return l.b;
    std::size_t k = 1;
    while (path[k].t <= t) ++k;
    const double f = (t - path[k - 1].t) / (path[k].t - path[k - 1].t);
    return {path[k - 1].x + f * (path[k].x - path[k - 1].x), path[k - 1].y + f * (path[k].y - path[k - 1].y)};
  };
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r, "tip law along the line");
  const std::vector<Column>& cols = trajectory_columns();
  auto column = [&](const char* name) {
    const auto it = std::find_if(cols.begin(), cols.end(), [&](const Column& c) { return std::string(c.name) == name; });
    EXPECT_NE(it, cols.end()) << name;
    return it == cols.end() ? nullptr : it->get;
  };
  const auto x_command = column("tip_x_command"), y_command = column("tip_y_command"), error = column("tip_error");
  ASSERT_TRUE(x_command && y_command && error);
  for (const Sample& x : r.samples) {
    const Eigen::Vector2d commanded = commanded_at(x.t);
    ASSERT_NEAR(x_command(x), commanded.x(), 1e-12) << "t = " << x.t;
    ASSERT_NEAR(y_command(x), commanded.y(), 1e-12) << "t = " << x.t;
    ASSERT_NEAR(error(x), (commanded - Eigen::Vector2d(x.tip_x, x.tip_y)).norm(), 1e-12) << "t = " << x.t;
  }
  // the CSV header names them; an open-loop run leaves them empty
  const std::string csv = io::trajectory_csv(r.samples);
  EXPECT_NE(csv.find("tip_x_command[m],tip_y_command[m],tip_error[m]"), std::string::npos);
  Scenario open_loop;
  open_loop.solver.t_end = 0.01;
  const SimulationResult paper = simulate(open_loop);
  ASSERT_TRUE(paper.status.ok());
  for (const Sample& x : paper.samples) {
    EXPECT_TRUE(std::isnan(x_command(x)) && std::isnan(y_command(x)) && std::isnan(error(x)));
  }
  const std::string paper_csv = io::trajectory_csv(paper.samples);
  const std::string row = paper_csv.substr(paper_csv.find('\n') + 1);
  std::size_t tip_y_field = 0;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (std::string(cols[i].name) == "tip_y") tip_y_field = i;
  std::size_t at = 0;
  for (std::size_t i = 0; i <= tip_y_field; ++i) at = row.find(',', at) + 1;
  EXPECT_EQ(row.substr(at, 3), ",,,") << row;
}

TEST(ControlTip, SwayDampingLeavesFarLessResidualSway) {
  const Line l = tip_line();
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    const Scenario sp = on_model(tip_scenario(false), model), sd = on_model(tip_scenario(true), model);
    const SimulationResult plain = simulate(sp);
    const SimulationResult damped = simulate(sd);
    ASSERT_TRUE(plain.status.ok()) << plain.status.message;
    ASSERT_TRUE(damped.status.ok()) << damped.status.message;
    // residual sway: from 2 s after the path's end (the tip then stands still)
    const double from = l.t1 + 2.0;
    const double a_plain = sway_after(plain.samples, from), a_damped = sway_after(damped.samples, from);
    const Sample& last = damped.samples.back();
    const double end = (Eigen::Vector2d(last.tip_x, last.tip_y) - l.b).norm();
    std::printf("[%s] residual sway: %.3g rad without, %.3g rad with damping (factor %.3g); damped run off the line "
                "%.3g m, end %.3g m\n",
                to_string(model), a_plain, a_damped, a_plain / a_damped, off_line(damped.samples, l), end);
    expect_met(a_plain > 5.0 * a_damped, fmt::format("sway factor {:.3g} > 5", a_plain / a_damped),
               known("tip sway factor", model));
    expect_met(end < 0.01, fmt::format("end {:.3g} m < 0.01 m", end), known("tip end", model));
    expect_physical(sd, damped, "tip law along the line with sway damping");
  }
}

TEST(ControlJoint, SwayDampingLeavesFarLessResidualSway) {
  const std::array<double, 3> target = paper_pose_at_5s();
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    Scenario s = on_model(joint_scenario(target, 18.0), model);
    s.control.sway_damping = false;
    const SimulationResult plain = simulate(s);
    const Scenario sp = s;
    s.control.sway_damping = true;
    const SimulationResult damped = simulate(s);
    ASSERT_TRUE(plain.status.ok()) << plain.status.message;
    ASSERT_TRUE(damped.status.ok()) << damped.status.message;
    const double a_plain = sway_after(plain.samples, 12.0), a_damped = sway_after(damped.samples, 12.0);
    const Sample& last = damped.samples.back();
    std::printf("[%s] joint law residual sway after 12 s: %.3g rad without, %.3g rad with damping (factor %.3g); end "
                "errors %.3g %.3g %.3g\n",
                to_string(model), a_plain, a_damped, a_plain / a_damped, last.alpha - target[0],
                last.beta - target[1], last.u3 - target[2]);
    EXPECT_GT(a_plain, 5.0 * a_damped);
    const double e = std::max({std::abs(last.alpha - target[0]), std::abs(last.beta - target[1]),
                               std::abs(last.u3 - target[2])});
    expect_met(e < 0.005, fmt::format("end error {:.3g} < 0.005", e), known("joint sway end", model));
    expect_physical(sp, plain, "joint law, 18 s", known("joint without sway damping", model));
    expect_physical(s, damped, "joint law with sway damping", known("joint with a set-point", model));
  }
}

// ---------------------------------------------------------------------------------------
// the [control] table

// the InputError of parsing `text`; fails the test when there is none
InputError parse_error(const std::string& text) {
  try {
    io::parse_scenario(text, "ctl.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "", "none");
}

TEST(ControlToml, EveryKeyRoundTrips) {
  Scenario s;
  s.control.law = ControlLaw::tip;
  s.control.period = 0.02;
  s.control.ramp = 0.005;
  s.control.kp = {1.5, 2.5, 3.5};
  s.control.ki = {0.25, 0.125, 1.0 / 3.0};
  s.control.anti_windup = false;
  s.control.setpoint_speed = 0.375;
  s.control.path = {{0.0, 4.9, -4.0}, {1.0 / 3.0, 5.0, -3.9}};
  s.control.tip_kp = 1.25;
  s.control.weights = {1.0, 2.0, 0.1};
  s.control.damping = 0.01;
  s.control.sway_damping = true;
  s.control.sway_gain = 3.0;
  s.control.sway_rate_gain = 0.2;
  s.control.load_compensation = false;
  s.control.settle_tolerance = 0.01;
  const std::string text = io::to_toml(s);
  const Scenario back = io::parse_scenario(text, "roundtrip.toml");
  EXPECT_EQ(io::to_json(back).at("control"), io::to_json(s).at("control"));
  EXPECT_EQ(io::to_toml(back), text);
  EXPECT_EQ(io::to_json(back).at("control").size(), 17u);  // every key of docs/CONTROL.md §5
  // the joint law's target (under the tip law it keeps its default: validate refuses another)
  Scenario joint = s;
  joint.control.law = ControlLaw::joint;
  joint.control.path.clear();
  joint.control.target = {-0.2, -1.0, 1.1};
  const std::string joint_text = io::to_toml(joint);
  EXPECT_EQ(io::to_json(io::parse_scenario(joint_text, "roundtrip.toml")).at("control"), io::to_json(joint).at("control"));
  // an open-loop scenario writes no [control] table
  EXPECT_FALSE(io::to_json(Scenario{}).contains("control"));
}

TEST(ControlToml, BadInputNamesFileKeyAndValue) {
  const std::string tip = "[control]\nlaw = \"tip\"\npath = [[0.0, 4.9, -4.0], [5.0, 5.9, -4.0]]\n";
  struct Case {
    std::string text, key, value;
  };
  const std::vector<Case> cases{
      {"[control]\nlaw = \"pid\"\n", "control.law", "'pid'"},
      {"[control]\nlaww = \"tip\"\n", "control.laww", "'tip'"},
      {tip + "period = 0.0\n", "control.period", "0"},
      {tip + "period = 11.0\n", "control.period", "11"},
      {tip + "period = nan\n", "control.period", "nan"},
      {tip + "ramp = 0.5\n", "control.ramp", "0.5"},
      {tip + "tip_kp = -1.0\n", "control.tip_kp", "-1"},
      {tip + "kp = [1.0, -2.0, 1.0]\n", "control.kp[1]", "-2"},
      {tip + "kp = [1.0, 2.0]\n", "control.kp", "[ 1.0, 2.0 ]"},
      {tip + "weights = [1.0, 0.0, 1.0]\n", "control.weights[1]", "0"},
      {tip + "settle_tolerance = 0.0\n", "control.settle_tolerance", "0"},
      {tip + "sway_damping = 1\n", "control.sway_damping", "1"},
      {"[control]\nlaw = \"tip\"\npath = [[1.0, 4.9, -4.0], [1.0, 5.9, -4.0]]\n", "control.path[1]", "[1, 5.9, -4]"},
      {"[control]\nlaw = \"tip\"\n", "control.path", "[]"},
      {"[control]\nlaw = \"joint\"\ntarget = [-0.3, 0.9, 1.0]\n", "control.target", "[-0.3, 0.9, 1]"},
      {"[control]\nlaw = \"joint\"\ntarget = [2.5, 1.0, 1.0]\n", "control.target", "[2.5, 1, 1]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const InputError e = parse_error(c.text);
    EXPECT_EQ(e.source(), "ctl.toml");
    EXPECT_EQ(e.key(), c.key);
    EXPECT_EQ(e.value(), c.value);
  }
}

// ---------------------------------------------------------------------------------------
// the control measures (docs/MEASURES.md)

// samples every dt over [0, t_end] whose tip is `offset(t)` [m] above the path's point
std::vector<Sample> tip_samples(const ControlSettings& k, double t_end, double dt, double (*offset)(double)) {
  std::vector<Sample> v;
  const long n = std::lround(t_end / dt);
  for (long j = 0; j <= n; ++j) {
    Sample m{};
    m.t = double(j) * dt;
    const PathState p = path_at(k.path, m.t);
    m.tip_x_command = m.tip_x = p.position.x();
    m.tip_y_command = p.position.y();
    m.tip_y = p.position.y() + offset(m.t);
    v.push_back(m);
  }
  return v;
}

ControlSettings tip_settings() {
  ControlSettings k;
  k.law = ControlLaw::tip;
  k.path = {{0.0, 4.9, -4.0}, {2.0, 5.9, -3.5}, {3.0, 5.9, -3.5}};
  return k;
}

TEST(ControlMeasures, TipErrorOfConstructedTrajectories) {
  const ControlSettings k = tip_settings();
  // a constant offset of 3 cm: largest and RMS error 0.03 m (rounding only)
  const std::vector<Sample> flat = tip_samples(k, 4.0, 0.01, [](double) { return 0.03; });
  EXPECT_NEAR(tip_error_max(k, flat).value, 0.03, 1e-12);
  EXPECT_NEAR(tip_error_rms(k, flat), 0.03, 1e-12);
  // e = c t over [0, T] with n intervals: max c T; the trapezoidal rule integrates
  // t^2 to T^3/3 + T^3/(6 n^2) exactly, so the RMS is c T sqrt(1/3 + 1/(6 n^2))
  const std::vector<Sample> growing = tip_samples(k, 4.0, 0.01, [](double t) { return 0.01 * t; });
  const double T = 4.0, n = 400.0;
  EXPECT_NEAR(tip_error_max(k, growing).value, 0.01 * T, 1e-12);
  EXPECT_NEAR(tip_error_max(k, growing).t, T, 1e-12);
  EXPECT_NEAR(tip_error_rms(k, growing), 0.01 * T * std::sqrt(1.0 / 3.0 + 1.0 / (6.0 * n * n)), 1e-12);
  // not the tip law: absent
  ControlSettings joint = k;
  joint.law = ControlLaw::joint;
  EXPECT_TRUE(std::isnan(tip_error_max(joint, flat).value));
  EXPECT_TRUE(std::isnan(tip_error_rms(joint, flat)));
}

TEST(ControlMeasures, SettlingTimeOfAnExponentialApproach) {
  // the joint law's alpha approaches its target as e0 exp(-t / tau): within the band
  // from t* = tau ln(e0 / tol) on, so the settling time is the first sample after t*
  ControlSettings k;
  k.law = ControlLaw::joint;
  k.target = {-0.3, -1.2, 1.0};
  k.settle_tolerance = 0.005;
  const double e0 = 0.2, tau = 0.7, dt = 0.01;
  std::vector<Sample> v;
  for (int j = 0; j <= 1000; ++j) {
    Sample m{};
    m.t = j * dt;
    m.alpha = k.target[0] + e0 * std::exp(-m.t / tau);
    m.beta = k.target[1] + (m.alpha - k.target[0]);  // gamma = beta - alpha on its target
    m.u3 = k.target[2];
    v.push_back(m);
  }
  const double t_star = tau * std::log(e0 / k.settle_tolerance);
  EXPECT_NEAR(settling_time(k, v), std::ceil(t_star / dt) * dt, 1e-9);
  EXPECT_NEAR(controlled_motion_end(k, v), settling_time(k, v), 0.0);
  // leaving the band again at the end: not settled
  v.back().u3 += 0.01;
  EXPECT_TRUE(std::isnan(settling_time(k, v)));
  // the tip law settles no earlier than the path's last time
  const ControlSettings tip = tip_settings();
  const std::vector<Sample> on_path = tip_samples(tip, 4.0, 0.01, [](double) { return 0.0; });
  EXPECT_NEAR(settling_time(tip, on_path), 3.0, 1e-9);
  EXPECT_NEAR(controlled_motion_end(tip, on_path), 3.0, 0.0);
  // open loop: absent
  EXPECT_TRUE(std::isnan(settling_time(ControlSettings{}, on_path)));
}

TEST(ControlMeasures, ControlledRunsCountTheResidualSwayFromTheEndOfTheirMotion) {
  // the tip law: cycle_time is the path's last time, residual_sway_peak the largest |nu|
  // from then on; the tip measures as recomputed from the samples here
  for (HydraulicsModel model : kModels) {
  SCOPED_TRACE(to_string(model));
  // 1 ms samples (the measures do not depend on them; the comparisons with the samples
  // below do), and 22 s, the shipped scenario's, for the compressible drive to settle
  Scenario s = on_model(tip_scenario(true), model);
  s.solver.output_dt = 1e-3;
  s.solver.t_end = 22.0;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r, "tip law along the line with sway damping");
  const Measures m = measure_run(s, r);
  const double t_end_path = s.control.path.back().t;
  EXPECT_EQ(m.value("cycle_time"), t_end_path);
  // the measures' extremes are located in continuous time: at least the samples' (every
  // sample is a point of the run), above them by a crest between two samples, which a
  // 10 ms grid misses by (omega dt)^2 / 8 of it: 5e-5 for the cargo's omega of 2 rad/s;
  // the tip error's crests are sharper, the controller's commands every 10 ms
  constexpr double kBetweenSamples = 1e-3;  // relative
  const double sampled_sway = sway_after(r.samples, t_end_path);
  EXPECT_GE(m.value("residual_sway_peak"), sampled_sway);
  expect_met(std::abs(m.value("residual_sway_peak") - sampled_sway) <= kBetweenSamples * sampled_sway,
             fmt::format("residual_sway_peak {:.6g} within {} of the samples' {:.6g}", m.value("residual_sway_peak"),
                         kBetweenSamples, sampled_sway),
             known("sway peak between samples", model));
  const Sample& last = r.samples.back();
  EXPECT_EQ(m.value("residual_sway_amplitude"), sway_amplitude(s.crane.l3, s.crane.g, last.nu, last.nu_dot));
  double largest = 0.0;
  for (const Sample& x : r.samples) largest = std::max(largest, tip_error(x));
  EXPECT_GE(m.value("tip_error_max"), largest);
  EXPECT_NEAR(m.value("tip_error_max"), largest, kBetweenSamples * largest);
  EXPECT_GT(m.value("tip_error_rms"), 0.0);
  EXPECT_LT(m.value("tip_error_rms"), largest);
  EXPECT_GE(m.value("settling_time"), t_end_path);
  std::printf("tip law with sway damping: tip error max %.3g m, RMS %.3g m, settled (5 mm) at %.3g s, residual "
              "amplitude %.3g rad\n",
              m.value("tip_error_max"), m.value("tip_error_rms"), m.value("settling_time"),
              m.value("residual_sway_amplitude"));
  // the joint law with sway feedback: the motion ends when the links have settled
  // (18 s: the set-point ends near 8 s, the links settle after it)
  Scenario j = on_model(joint_scenario(paper_pose_at_5s(), 18.0), model);
  j.control.sway_damping = true;
  const SimulationResult rj = simulate(j);
  expect_physical(j, rj, "joint law with sway damping, 18 s");
  const Measures mj = measure_run(j, rj);
  EXPECT_GT(mj.value("settling_time"), 0.0);
  EXPECT_EQ(mj.value("cycle_time"), mj.value("settling_time"));
  EXPECT_TRUE(std::isnan(mj.value("tip_error_max")));
  EXPECT_FALSE(mj.absent_reason("tip_error_max").empty());
  // open loop: no control measure, cycle_time from the valves
  const Measures open = measure_run(Scenario{}, simulate(Scenario{}));
  EXPECT_FALSE(open.absent_reason("settling_time").empty());
  }
}

// ---------------------------------------------------------------------------------------
// controllers a crane could run: physical loads on both hydraulic models

// the shipped controlled scenario
Scenario shipped_tip_scenario() { return shipped("paper2020_tip_control"); }

// the tip at the path's last point: within this of it at the end, as the paper-drive
// line test asks (1 cm) [m]
constexpr double kEndTolerance = 0.01;

TEST(ControlPhysical, TheShippedTipScenarioIsPhysicalOnBothHydraulicModels) {
  for (HydraulicsModel model : {HydraulicsModel::compressible, HydraulicsModel::paper}) {
    Scenario s = shipped_tip_scenario();
    s.crane.hydraulics.model = model;
    const SimulationResult r = simulate(s);
    expect_physical(s, r, to_string(model));
    const Measures m = measure_run(s, r);
    const PathPoint& end = s.control.path.back();
    const Sample& last = r.samples.back();
    const double off = (Eigen::Vector2d(last.tip_x, last.tip_y) - Eigen::Vector2d(end.x, end.y)).norm();
    std::printf("%s: peak p %.4g / %.4g / %.4g MPa, dynamic coefficients %.3g / %.3g / %.3g, tip error max %.3g m, "
                "rms %.3g m, end %.3g m\n",
                to_string(model), m.value("peak_pressure1") * 1e-6, m.value("peak_pressure2") * 1e-6,
                m.value("peak_pressure3") * 1e-6, m.value("dynamic_coefficient1"), m.value("dynamic_coefficient2"),
                m.value("dynamic_coefficient3"), m.value("tip_error_max"), m.value("tip_error_rms"), off);
    EXPECT_LT(off, kEndTolerance) << to_string(model);
  }
}

// The shipped tip scenario on valves with a progressive flow curve (MODEL.md (23d)): the
// law meters its flows through the curves' inverse (23f), so it tracks the path as on the
// linear valves (within 5 % in the largest and the RMS tip error) and stays physical.
TEST(ControlPhysical, TheShippedTipScenarioTracksAsWellOnValvesWithAFlowCurve) {
  const Scenario linear = shipped_tip_scenario();
  Scenario curved = linear;
  for (Cylinder& c : curved.crane.cylinders) c.flow_curve = FlowCurve{{{0.3, 0.1}, {0.6, 0.35}, {0.85, 0.8}}};
  const SimulationResult rl = simulate(linear), rc = simulate(curved);
  expect_physical(curved, rc, "the shipped tip scenario, progressive flow curves");
  const Measures ml = measure_run(linear, rl), mc = measure_run(curved, rc);
  for (const char* name : {"tip_error_max", "tip_error_rms"}) {
    std::printf("  %s: linear %.4g m, flow curve %.4g m\n", name, ml.value(name), mc.value(name));
    EXPECT_NEAR(mc.value(name) / ml.value(name), 1.0, 0.05) << name;
  }
}

// The design of the shipped scenario (its [control] table and its 50 ms spools) on the
// second crane the repository ships, with the path moved to that crane's start tip: a
// 6 m + 3 m crane with 1.5 t at 280 bar, whose drives and pendulum (l3 = 1.5 m) differ
TEST(ControlPhysical, TheShippedDesignIsPhysicalOnTheLargerCraneOnBothModels) {
  const Scenario design = shipped_tip_scenario();
  for (HydraulicsModel model : {HydraulicsModel::paper, HydraulicsModel::compressible}) {
    Scenario s = io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/loader_crane_15tm.toml", {});
    s.crane.hydraulics.model = model;
    s.crane.hydraulics.air_fraction = design.crane.hydraulics.air_fraction;
    for (int i = 0; i < 3; ++i) s.crane.cylinders[i].spool_time_constant = design.crane.cylinders[i].spool_time_constant;
    s.solver.t_end = design.solver.t_end;
    s.solver.output_dt = 0.01;
    s.control = design.control;
    // the path from this crane's start tip
    const Eigen::Vector2d tip = tip_of(s.crane, s.initial.alpha, s.initial.beta, s.initial.u3);
    const Eigen::Vector2d shift = tip - Eigen::Vector2d(design.control.path.front().x, design.control.path.front().y);
    for (PathPoint& p : s.control.path) p.x += shift.x(), p.y += shift.y();
    const SimulationResult r = simulate(s);
    expect_physical(s, r, std::string("loader_crane_15tm, ") + to_string(model));
  }
}

// The laws' default gains on the second crane the repository ships: the joint law to
// that crane's pose 5 s into its open-loop move, the tip law along the line from its
// start tip with sway damping; the tolerances of the tests on the paper's crane
TEST(ControlPhysical, TheDefaultGainsOnTheLargerCraneOnBothModels) {
  const Scenario loader = shipped("loader_crane_15tm");
  for (HydraulicsModel model : kModels) {
    SCOPED_TRACE(to_string(model));
    const Scenario base = on_model(loader, model);
    Scenario open = base;
    open.solver.t_end = 5.0;
    const SimulationResult run5 = simulate(open);
    const Sample& at5 = run5.samples.back();
    const std::array<double, 3> target{at5.alpha, at5.beta, at5.u3};
    Scenario j = base;
    j.solver.t_end = 14.0;
    j.solver.output_dt = 1e-2;
    j.control.law = ControlLaw::joint;
    j.control.target = target;
    const SimulationResult rj = simulate(j);
    double worst = 0.0;
    for (const Sample& x : rj.samples)
      if (x.t >= 10.0)
        worst = std::max({worst, std::abs(x.alpha - target[0]), std::abs(x.beta - target[1]), std::abs(x.u3 - target[2])});
    std::printf("loader_crane_15tm [%s], joint law: largest error after 10 s %.3g\n", to_string(model), worst);
    expect_met(worst < 0.005, "loader joint law within 0.005 from 10 s on", known("loader joint tracking", model));
    expect_physical(j, rj, "loader_crane_15tm, joint law", known("loader joint first opening", model));

    const Line l = tip_line(base);
    Scenario t = base;
    t.solver.t_end = 12.0;
    t.solver.output_dt = 1e-2;
    t.control.law = ControlLaw::tip;
    t.control.path = line_path(l);
    t.control.sway_damping = true;
    const SimulationResult rt = simulate(t);
    const Sample& last = rt.samples.back();
    const double end = (Eigen::Vector2d(last.tip_x, last.tip_y) - l.b).norm(), line = off_line(rt.samples, l);
    std::printf("loader_crane_15tm [%s], tip law with sway damping: off the line %.3g m, end %.3g m, sway from %g s "
                "%.3g rad\n",
                to_string(model), line, end, l.t1 + 2.0, sway_after(rt.samples, l.t1 + 2.0));
    expect_met(end < 0.01, fmt::format("loader end {:.3g} m < 0.01 m", end), known("loader tip end", model));
    expect_physical(t, rt, "loader_crane_15tm, tip law with sway damping");
  }
}

// a tip controller not designed for the hydraulics (the paper's drive, a path whose
// velocity jumps at its corners, tip_kp = 2 /s, commands as steps): without the relief
// cap its peak pressures reach 105, 94 and 85 MPa against a 20 MPa supply. With the cap
// (23c) they stay at the settings; the run is still not physical (its rope goes slack as
// the valves open), and says so.
TEST(ControlPhysical, TheFormerTipScenarioStaysWithinTheReliefSettingsAndSaysItIsNotPhysical) {
  Scenario s;
  s.solver.t_end = 16.0;
  s.solver.output_dt = 0.005;
  s.control.law = ControlLaw::tip;
  s.control.path = {{0.0, 4.9084, -3.9782}, {0.5, 4.9084, -3.9782}, {5.5, 4.9084, -2.9782}, {10.5, 5.9084, -2.9782}};
  s.control.tip_kp = 2.0;
  s.control.ramp = 0.0;  // steps
  s.control.sway_damping = true;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Measures m = measure_run(s, r);
  for (int i = 0; i < 3; ++i) {
    const Cylinder& c = s.crane.cylinders[i];
    const std::string n = std::to_string(i + 1);
    EXPECT_LE(m.value("peak_pressure" + n), std::max(c.relief_pressure_a, c.relief_pressure_b)) << n;
    EXPECT_LE(m.value("peak_force" + n), rated_force(s, i)) << n;
  }
  const RunPhysics physics = run_physics(s, m);
  EXPECT_FALSE(physics.physical);
  bool slack = false;
  for (const std::string& why : physics.reasons) slack |= why.find("rope goes slack") != std::string::npos;
  EXPECT_TRUE(slack);
}

// A controller that holds the load with commands inside the overlap: the valves are
// closed (23b), so the rods are locked exactly and the cylinders carry the statics; the
// commands chatter in sign every period, which without overlap would open the valves
// and push with Pn A each time. The compressible model's valves pass no flow.
TEST(ControlOverlap, CommandsInsideTheDeadbandLockTheCylindersAtTheirStaticForces) {
  constexpr double kDeadband = 0.05;
  constexpr double kInside = 0.04;  // |command| inside the overlap
  // a held run integrates a state at rest: its forces are the statics' to the solver's
  // tolerances (rtol 1e-8), as tests/test_scenarios.cpp's held runs
  constexpr double kHeldTol = 1e-6;
  for (HydraulicsModel model : {HydraulicsModel::paper, HydraulicsModel::compressible}) {
    SCOPED_TRACE(to_string(model));
    Scenario s;
    s.crane.hydraulics.model = model;
    s.solver.t_end = 2.0;
    s.solver.output_dt = 0.01;
    for (Cylinder& c : s.crane.cylinders) {
      c.deadband = kDeadband;
      c.spool.points = {{0.0, 0.0}};
    }
    long k = 0;
    auto chatter = [&](double, const Sample&) -> ValveCommands {
      const double o = (k++ % 2 ? 1.0 : -1.0) * kInside;
      return {o, -o, o};
    };
    const SimulationResult r = simulate_closed_loop(std::make_shared<const Model>(s), chatter, {0.01, 0.0});
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_GE(k, 199);
    const InitialState& x = s.initial;
    const std::array<double, 3> F = holding_forces(s, x.alpha, x.beta, x.u3);
    for (const Sample& m : r.samples) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(std::abs(m.opening[i]), kInside);
        if (model == HydraulicsModel::compressible) {
          // trapped oil: no valve flow at all (the rods rest on the oil's stiffness)
          ASSERT_EQ(m.qa[i], 0.0) << m.t;
          ASSERT_EQ(m.qb[i], 0.0) << m.t;
          continue;
        }
        ASSERT_EQ(m.u_dot[i], 0.0) << "cylinder " << i + 1 << " at " << m.t;
        EXPECT_NEAR(m.f[i], F[i], kHeldTol * std::abs(F[i])) << "cylinder " << i + 1 << " at " << m.t;
        EXPECT_NEAR(m.p[i], working_pressure(s.crane.cylinders[i], F[i]), kHeldTol * std::abs(m.p[i])) << m.t;
      }
      if (model == HydraulicsModel::paper) {
        ASSERT_EQ(m.alpha, x.alpha);
        ASSERT_EQ(m.beta, x.beta);
        ASSERT_EQ(m.u3, x.u3);
      }
    }
    // the same commands without overlap move the rods: the test can tell
    if (model == HydraulicsModel::paper) {
      for (Cylinder& c : s.crane.cylinders) c.deadband = 0.0;
      k = 0;
      const SimulationResult open = simulate_closed_loop(std::make_shared<const Model>(s), chatter, {0.01, 0.0});
      double moved = 0.0;
      for (const Sample& m : open.samples) moved = std::max(moved, std::abs(m.u_dot[0]));
      EXPECT_GT(moved, 0.0);
    }
  }
}

// The tip law's sway feedback on the shipped scenario, with against without, on both
// models: the largest |nu| from 2 s after the path's end (the tip then stands still)
TEST(ControlStability, SwayDampingLeavesAtLeastFiveTimesLessResidualSwayOnBothModels) {
  for (HydraulicsModel model : {HydraulicsModel::compressible, HydraulicsModel::paper}) {
    Scenario s = shipped_tip_scenario();
    s.crane.hydraulics.model = model;
    const double from = s.control.path.back().t + 2.0;
    const SimulationResult damped = simulate(s);
    s.control.sway_damping = false;
    const SimulationResult plain = simulate(s);
    ASSERT_TRUE(damped.status.ok()) << damped.status.message;
    ASSERT_TRUE(plain.status.ok()) << plain.status.message;
    const double a_plain = sway_after(plain.samples, from), a_damped = sway_after(damped.samples, from);
    std::printf("%s: residual sway %.3g rad without, %.3g rad with damping (factor %.3g)\n", to_string(model),
                a_plain, a_damped, a_plain / a_damped);
    EXPECT_GT(a_plain, 5.0 * a_damped) << to_string(model);  // damping cuts the sway by more than a factor 5
  }
}

class ControlCli : public test::DirectoryTest {
 protected:
  ControlCli() : DirectoryTest("jibsim_control_cli_") {}
};

TEST_F(ControlCli, RunRefusesBadControlWithExitThreeNamingKeyAndValue) {
  const std::filesystem::path f = dir_ / "bad.toml";
  test::write_text(f, "format_version = 1\n[control]\nlaw = \"tip\"\nperiod = -0.01\n"
                      "path = [[0.0, 4.9, -4.0]]\n");
  const test::Outcome r = jibsim("run " + test::quoted(f.string()) + " -o " + test::quoted((dir_ / "out").string()));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("control.period"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-0.01"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "summary.json"));
}

// a run that is not physical says so first: the first keys of summary.json, the first
// line printed; --strict makes it exit 6, a physical run exits 0 with it. The paper's
// case on the compressible model without air: its telescope's cap side falls below
// vacuum at about 0.19 s (tests/test_compressible.cpp)
TEST_F(ControlCli, ANonPhysicalRunSaysSoFirstAndStrictExitsSix) {
  const std::string out = " -o " + test::quoted((dir_ / "out").string());
  const std::string vacuum = "run --set 'hydraulics.model=\"compressible\"' --set solver.t_end=0.5";
  test::Outcome r = jibsim(vacuum + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("jibsim: physical: NO, 1 condition the model does not cover:\n  - chamber A of cylinder 3", 0), 0u)
      << r.out;
  const std::string text = test::read_text(dir_ / "out" / "summary.json");
  EXPECT_EQ(text.rfind("{\n  \"physical\": false,\n  \"physical_reasons\": [", 0), 0u) << text.substr(0, 200);
  const nlohmann::json j = nlohmann::json::parse(text);
  ASSERT_EQ(j.at("physical_reasons").size(), 1u);
  EXPECT_EQ(j.at("physical_reasons")[0], j.at("warnings")[0]);
  r = jibsim(vacuum + " --strict" + out);
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_NE(r.err.find("--strict: the run is not physical"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "trajectory.csv"));
  // the paper's case is physical: --strict changes nothing
  r = jibsim("run --strict --set solver.t_end=0.5" + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("jibsim: physical: yes", 0), 0u) << r.out;
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(dir_ / "out" / "summary.json")).at("physical").get<bool>());
}

// the overlap is a key of its own, checked as every number: negative, or 1 and beyond
// (a valve that never opens), refused naming the key and the value
TEST(ControlOverlap, BadDeadbandNamesKeyAndValue) {
  for (const char* v : {"-0.01", "1.0", "1.5"}) {
    const std::string text = std::string("format_version = 1\n[cylinder2]\ndeadband = ") + v + "\n";
    const InputError e = parse_error(text);
    EXPECT_EQ(e.key(), "cylinder2.deadband") << e.what();
    EXPECT_EQ(std::stod(e.value()), std::stod(v)) << e.what();
    EXPECT_NE(std::string(e.what()).find(e.value()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jibsim
