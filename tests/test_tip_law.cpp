// test_tip_law.cpp - the tip law's weighted damped least-squares inverse (docs/CONTROL.md
// (C2)) against an independent minimiser, and a run under the tip law whose weights are
// unequal.
//
// (C2) gives the joint rates q_dot = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1 v, the
// minimiser of
//     c(q_dot) = |J q_dot - v|^2 + lambda^2 q_dot^T W q_dot.
// The test solves the 3 x 3 normal equations (J^T J + lambda^2 W) q_dot = J^T v of that
// objective by Cramer's rule (another formulation: the primal form against (C2)'s dual
// one), checks that no step along any axis lowers c, and for lambda = 0 that the rates
// meet J q_dot = v with the least weighted norm (W q_dot orthogonal to J's null space).
// Poses, weights and damping vary; the weights are unequal, so that a swap of two weights
// or a lost damping term changes the answer.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

// Cramer's rule and (C2) round differently: a few ulps of the rates' size
constexpr double kSolveRel = 1e-9;

double det3(const double m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// (J^T J + lambda^2 W) x = J^T v by Cramer's rule
std::array<double, 3> normal_equations(const Mat23& J, const std::array<double, 3>& w, double lambda,
                                       const Eigen::Vector2d& v) {
  double a[3][3], b[3];
  for (int i = 0; i < 3; ++i) {
    b[i] = J(0, i) * v[0] + J(1, i) * v[1];
    for (int j = 0; j < 3; ++j) a[i][j] = J(0, i) * J(0, j) + J(1, i) * J(1, j) + (i == j ? lambda * lambda * w[i] : 0.0);
  }
  const double d = det3(a);
  std::array<double, 3> x{};
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = j == k ? b[i] : a[i][j];
    x[k] = det3(m) / d;
  }
  return x;
}

double objective(const Mat23& J, const std::array<double, 3>& w, double lambda, const Eigen::Vector2d& v,
                 const std::array<double, 3>& q) {
  double c = 0.0;
  for (int r = 0; r < 2; ++r) {
    const double e = J(r, 0) * q[0] + J(r, 1) * q[1] + J(r, 2) * q[2] - v[r];
    c += e * e;
  }
  for (int i = 0; i < 3; ++i) c += lambda * lambda * w[i] * q[i] * q[i];
  return c;
}

struct Pose {
  double alpha, beta, u3;
};
const Pose kPoses[] = {{-0.3, -1.2, 1.0}, {0.4, -0.2, 0.5}, {0.9, 0.6, 1.6}, {-0.1, -1.5, 0.2}};
const std::array<double, 3> kWeights[] = {{1.0, 1.0, 1.0}, {1.0, 4.0, 25.0}, {30.0, 1.0, 0.2}, {0.5, 8.0, 2.0}};
const Eigen::Vector2d kVelocities[] = {{0.1, 0.0}, {0.0, -0.2}, {0.07, 0.05}};

TEST(TipLaw, TheDampedInverseIsTheMinimiserOfTheDampedObjective) {
  const Crane crane;
  int cases = 0;
  for (const Pose& p : kPoses)
    for (const auto& w : kWeights)
      for (double lambda : {0.05, 0.3, 1.0})
        for (const Eigen::Vector2d& v : kVelocities) {
          SCOPED_TRACE(testing::Message() << "pose " << p.alpha << " " << p.beta << " " << p.u3 << ", weights "
                                          << w[0] << " " << w[1] << " " << w[2] << ", lambda " << lambda
                                          << ", v " << v.transpose());
          const Mat23 J = tip_jacobian(crane, p.alpha, p.beta, p.u3);
          const Vec3 q = dls_joint_rates(J, w, lambda, v);
          const std::array<double, 3> x = normal_equations(J, w, lambda, v);
          const double size = std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]);
          for (int i = 0; i < 3; ++i) EXPECT_NEAR(q[i], x[i], kSolveRel * size) << i;
          // a minimum: no step along an axis, either way, lowers the objective
          const std::array<double, 3> qa{q[0], q[1], q[2]};
          const double c0 = objective(J, w, lambda, v, qa);
          for (int i = 0; i < 3; ++i)
            for (double h : {-1e-4 * size, 1e-4 * size}) {
              std::array<double, 3> qs = qa;
              qs[i] += h;
              EXPECT_GE(objective(J, w, lambda, v, qs), c0) << "axis " << i << " step " << h;
            }
          ++cases;
        }
  EXPECT_EQ(cases, 4 * 4 * 3 * 3);
}

TEST(TipLaw, WithoutDampingTheInverseMeetsTheVelocityWithTheLeastWeightedNorm) {
  const Crane crane;
  for (const Pose& p : kPoses)
    for (const auto& w : kWeights) {
      const Mat23 J = tip_jacobian(crane, p.alpha, p.beta, p.u3);
      const Eigen::Vector2d v(0.08, -0.03);
      const Vec3 q = dls_joint_rates(J, w, 0.0, v);
      // exactly the velocity
      EXPECT_NEAR((J * q - v).norm(), 0.0, 1e-12);
      // W q orthogonal to J's null space n = row0 x row1: no rates along n lower q^T W q
      const Vec3 n = Vec3(J(0, 0), J(0, 1), J(0, 2)).cross(Vec3(J(1, 0), J(1, 1), J(1, 2)));
      const double wq_n = w[0] * q[0] * n[0] + w[1] * q[1] * n[1] + w[2] * q[2] * n[2];
      EXPECT_NEAR(wq_n, 0.0, 1e-12 * q.norm() * n.norm() * (w[0] + w[1] + w[2]));
    }
}

TEST(TipLaw, AHeavierWeightSlowsItsJointAndTheOthersTakeOver) {
  // one pose, one velocity: raising w_u3 slows the telescope's rate and leaves the tip's
  // velocity (almost, by the damping) to the angles
  const Crane crane;
  const Mat23 J = tip_jacobian(crane, -0.3, -1.2, 1.0);
  const Eigen::Vector2d v(0.0, 0.1);  // straight up
  double last = INFINITY;
  for (double w3 : {0.1, 1.0, 10.0, 100.0}) {
    const Vec3 q = dls_joint_rates(J, {1.0, 1.0, w3}, 0.05, v);
    EXPECT_LT(std::abs(q[2]), last) << w3;
    last = std::abs(q[2]);
    EXPECT_NEAR((J * q - v).norm(), 0.0, 0.1 * v.norm()) << w3;  // the tip still follows
  }
}

// ---------------------------------------------------------------------------------------
// a run under the tip law: the shipped scenario over its vertical lift (0.9 m up from
// 1.1 s to 5.3 s), with the telescope's rate made costly or cheap

struct LiftRun {
  double du3;        ///< |u3(end) - u3(0)| [m]
  double dalpha;     ///< |alpha(end) - alpha(0)| [rad]
  double tip_error;  ///< the largest tip error [m]
};
LiftRun lift_with(const std::array<double, 3>& weights) {
  Scenario s = io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_tip_control.toml");
  s.control.weights = weights;
  s.solver.t_end = 6.0;
  s.solver.output_dt = 0.01;
  const SimulationResult r = simulate(s);
  EXPECT_EQ(r.status.reason, StopReason::completed) << r.status.message;
  LiftRun out{std::abs(r.samples.back().u3 - r.samples.front().u3),
              std::abs(r.samples.back().alpha - r.samples.front().alpha), 0.0};
  for (const Sample& m : r.samples)
    if (std::isfinite(m.tip_x_command))
      out.tip_error = std::max(out.tip_error, std::hypot(m.tip_x - m.tip_x_command, m.tip_y - m.tip_y_command));
  std::printf("  weights %g %g %g: du3 %.4g m, dalpha %.4g rad, tip error %.4g m\n", weights[0], weights[1],
              weights[2], out.du3, out.dalpha, out.tip_error);
  return out;
}

TEST(TipLawRun, UnequalWeightsMoveTheCheapJointMoreAndTheTipStillFollows) {
  const LiftRun equal = lift_with({1.0, 1.0, 1.0});
  const LiftRun costly_telescope = lift_with({1.0, 1.0, 100.0});
  const LiftRun cheap_telescope = lift_with({100.0, 100.0, 1.0});
  // the tip follows the lift (0.2 m/s) within the lag of the feedback alone, v / tip_kp
  // = 0.2 m; the angles lift it about as well as all three joints do, the telescope
  // alone, pointing down along beta, far worse
  EXPECT_LT(equal.tip_error, 0.2);
  EXPECT_LT(costly_telescope.tip_error, 1.25 * equal.tip_error);
  EXPECT_GT(cheap_telescope.tip_error, 2.0 * equal.tip_error);
  // a costly telescope moves less than under equal weights, and the first section
  // lifts more instead; a cheap telescope moves more
  EXPECT_LT(costly_telescope.du3, 0.5 * equal.du3);
  EXPECT_GT(costly_telescope.dalpha, equal.dalpha);
  EXPECT_GT(cheap_telescope.du3, 1.5 * equal.du3);
}

}  // namespace
}  // namespace jibsim
