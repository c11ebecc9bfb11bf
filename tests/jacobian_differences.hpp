// jacobian_differences.hpp - an analytic Jacobian against central differences, as the
// slewing crane's Jacobian tests take it (test_slewing_compressible.cpp,
// test_load_sensing_slewing.cpp), and the right-hand side they differentiate.
//
// Header-only: every test file that includes it gets its own inline copies.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "ode/evaluate.hpp"

namespace jibsim::test {

/// Expects the leading N x N block of the analytic Jacobian `J` of f at `y` to match central
/// differences with steps of 1e-7 of each state's scale `D`: entry (i, j) within
/// tol |fd| + rounding scale_i / step, scale_i the largest of |f_i(y)| and |J_ik| D_k.
/// Returns the largest error as a fraction of the allowed; `label` names the state in a
/// failure.
template <std::size_t N, std::size_t M, class F>
double expect_jacobian_matches_differences(F&& f, const std::array<double, N>& y, const double (&J)[M][M],
                                           const std::array<double, N>& D, double tol, double rounding, int label) {
  static_assert(M >= N);
  using State = std::array<double, N>;
  const State f0 = f(y);
  double worst = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    const double step = 1e-7 * D[j];
    State yp = y, ym = y;
    yp[j] += step, ym[j] -= step;
    const State fp = f(yp), fm = f(ym);
    for (std::size_t i = 0; i < N; ++i) {
      double scale = std::abs(f0[i]);
      for (std::size_t k = 0; k < N; ++k) scale = std::max(scale, std::abs(J[i][k]) * D[k]);
      const double fd = (fp[i] - fm[i]) / (2 * step);
      const double err = std::abs(J[i][j] - fd), allowed = tol * std::abs(fd) + rounding * scale / step;
      EXPECT_LE(err, allowed) << "state " << label << " row " << i << " col " << j << ": analytic " << J[i][j]
                              << ", differences " << fd;
      worst = std::max(worst, err / allowed);
    }
  }
  return worst;
}

/// f(t, y) of the slewing crane on the compressible model as CVODE's callback assembles
/// it, at t = 0: the 25 entries of (S23), and p_P's rate on the load-sensing supply.
template <std::size_t N>
std::array<double, N> compressible_slewing_rhs(const Scenario& s, const std::array<ChamberGeometry, 3>& geo,
                                               const std::array<double, N>& y) {
  Evaluation e;
  evaluate_compressible(s, geo, 0.0, y.data(), e);
  std::array<double, N> f{};
  for (int k = 0; k < 4; ++k) f[k] = e.q_dot[k], f[4 + k] = e.q_ddot[k];
  f[8] = e.power;
  f[kSlewStates] = e.slew.phi_dot, f[kSlewStates + 1] = e.slew.psi_dot;
  f[kSlewStates + 2] = e.slew.phi_ddot, f[kSlewStates + 3] = e.slew.psi_ddot;
  for (int k = 0; k < kHydraulicStates; ++k) f[kSlewCylinderHydraulics + k] = e.hyd_dot[k];
  for (int k = 0; k < 3; ++k) f[kSlewChambers + k] = e.slew.hyd_dot[k];
  if constexpr (N > static_cast<std::size_t>(kSlewPumpState)) f[kSlewPumpState] = e.pump_pressure_dot;
  return f;
}

}  // namespace jibsim::test
