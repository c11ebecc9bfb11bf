// test_linkage.cpp - cylinder lengths U1(alpha), U2(gamma): finite differences of
// every analytic derivative, an independent geometric construction of the
// four-bar linkage, continuity through the 90-degree point of angle EDG and the
// toggle position of docs/MODEL.md §4.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/linkage.hpp"

namespace jibsim {
namespace {

// central differences with step h have truncation error ~h^2 |f'''| / 6 ~ 1e-10
// and rounding error ~1e-16 / h ~ 1e-11 for these O(1) functions
constexpr double kStep = 1e-5;
constexpr double kFdTol = 1e-8;

TEST(Linkage, Cylinder1DerivativesMatchFiniteDifferences) {
  const LinkageGeometry g;
  for (double a = -0.9; a <= 1.2; a += 0.05) {
    const auto k = cylinder1_kinematics(g, a);
    const auto p = cylinder1_kinematics(g, a + kStep), m = cylinder1_kinematics(g, a - kStep);
    EXPECT_NEAR(k.dU1_dalpha, (p.U1 - m.U1) / (2 * kStep), kFdTol) << "alpha " << a;
    EXPECT_NEAR(k.d2U1_dalpha2, (p.dU1_dalpha - m.dU1_dalpha) / (2 * kStep), kFdTol) << "alpha " << a;
  }
}

TEST(Linkage, Cylinder1LeverArmAtThePaperPose) {
  // docs/MODEL.md §4: dU1/dalpha = 0.407 m/rad at alpha = -0.3 (three digits given)
  EXPECT_NEAR(cylinder1_kinematics(LinkageGeometry{}, -0.3).dU1_dalpha, 0.407, 5e-4);
}

TEST(Linkage, Cylinder2DerivativesMatchFiniteDifferences) {
  const LinkageGeometry g;
  for (double gm = -1.3; gm <= 1.3; gm += 0.025) {
    const auto k = cylinder2_kinematics(g, gm);
    ASSERT_GT(k.closing_margin, 0.0);
    const auto p = cylinder2_kinematics(g, gm + kStep), m = cylinder2_kinematics(g, gm - kStep);
    EXPECT_NEAR(k.dU2_dgamma, (p.U2 - m.U2) / (2 * kStep), kFdTol) << "gamma " << gm;
    EXPECT_NEAR(k.d2U2_dgamma2, (p.dU2_dgamma - m.dU2_dgamma) / (2 * kStep), 10 * kFdTol)
        << "gamma " << gm;
  }
}

// the linkage built point by point in the plane, with D at the origin and the first
// section along +x towards E: no law-of-cosines chain, only circle intersections
double u2_by_construction(const LinkageGeometry& g, double gamma) {
  using P = std::complex<double>;
  const double psi = g.theta5 + gamma;
  const P D(0.0, 0.0), E(g.DE, 0.0);
  // G: |EG| given, interior angle DEG = pi - psi between E->D and E->G, G above the section
  const P G = E + std::polar(g.EG, psi);
  // F: intersection of the circles (D, DF) and (G, FG), on the far side of D-G from E
  const double dg = std::abs(G - D);
  const double along = (g.DF * g.DF - g.FG * g.FG + dg * dg) / (2 * dg);
  const double across = std::sqrt(g.DF * g.DF - along * along);
  const P u = (G - D) / dg;
  const P F = D + along * u + across * (P(0, 1) * u);
  // C: at CD from D, at theta4 to the first section, on the side of the pivot O
  const P C = D + std::polar(g.CD, M_PI + g.theta4);
  return std::abs(F - C);
}

TEST(Linkage, Cylinder2EqualsAGeometricConstruction) {
  const LinkageGeometry g;
  for (double gm = -1.3; gm <= 1.3; gm += 0.05)
    EXPECT_NEAR(cylinder2_kinematics(g, gm).U2, u2_by_construction(g, gm), 1e-12) << "gamma " << gm;
}

TEST(Linkage, AngleEdgPassesNinetyDegreesWithoutAJump) {
  // docs/MODEL.md §4 (§10, deviation 6): angle EDG = 90 degrees at beta - alpha = 0.644 with the paper's
  // dimensions, where the printed arcsin would switch branch
  const LinkageGeometry g;
  const double g90 = std::acos(-g.DE / g.EG) - g.theta5;  // DE + EG cos(psi) = 0
  EXPECT_NEAR(g90, 0.644, 5e-4);
  EXPECT_NEAR(cylinder2_kinematics(g, g90).angle_EDG, M_PI / 2, 1e-12);
  // U2 and its slope are continuous across: one-sided differences agree
  const double h = 1e-6;
  const auto a = cylinder2_kinematics(g, g90 - h), b = cylinder2_kinematics(g, g90 + h);
  const auto c = cylinder2_kinematics(g, g90);
  EXPECT_NEAR((c.U2 - a.U2) / h, (b.U2 - c.U2) / h, 1e-5);
  EXPECT_NEAR(a.dU2_dgamma, b.dU2_dgamma, 1e-5);
}

TEST(Linkage, ToggleWhereU2IsSmallest) {
  // docs/MODEL.md §4 (§10, deviation 9): U2 has its minimum (dU2/dbeta = 0) at beta - alpha = 1.022
  const LinkageGeometry g;
  const double gt = find_toggle_gamma(g, -1.2, 2.0);
  EXPECT_NEAR(gt, 1.022, 5e-4);
  EXPECT_NEAR(cylinder2_kinematics(g, gt).dU2_dgamma, 0.0, 1e-12);
  const double u = cylinder2_kinematics(g, gt).U2;
  EXPECT_LT(u, cylinder2_kinematics(g, gt - 0.01).U2);
  EXPECT_LT(u, cylinder2_kinematics(g, gt + 0.01).U2);
  // U2 shortens as beta rises before the toggle (docs/MODEL.md §4; §10, deviation 14)
  EXPECT_LT(cylinder2_kinematics(g, -0.9).dU2_dgamma, 0.0);
}

TEST(Linkage, ClosingMarginFallsToZeroWhenTheTriangleDfgIsFlat) {
  LinkageGeometry g;
  g.DF = g.FG = 0.33;  // DF + FG = 0.66 < DG at small psi
  const double psi_flat = std::acos(((0.66 * 0.66) - g.EG * g.EG - g.DE * g.DE) / (2 * g.EG * g.DE));
  const double gamma_flat = psi_flat - g.theta5;
  EXPECT_GT(cylinder2_kinematics(g, gamma_flat + 1e-3).closing_margin, 0.0);
  EXPECT_LT(cylinder2_kinematics(g, gamma_flat - 1e-3).closing_margin, 0.0);
  EXPECT_NEAR(cylinder2_kinematics(g, gamma_flat).closing_margin, 0.0, 1e-12);
  // past the limit every field stays finite
  const auto k = cylinder2_kinematics(g, gamma_flat - 0.1);
  EXPECT_TRUE(std::isfinite(k.U2) && std::isfinite(k.dU2_dgamma) && std::isfinite(k.d2U2_dgamma2));
}

}  // namespace
}  // namespace jibsim
