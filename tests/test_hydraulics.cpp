// test_hydraulics.cpp - the drive characteristic (23) as extended in docs/MODEL.md §6
// item 7: continuity and slope at the edges of the smoothing band, oddness, the
// force of an open rod at rest, and the speed derivative by finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "jibsim/model/crane.hpp"
#include "jibsim/model/hydraulics.hpp"

namespace jibsim {
namespace {

TEST(Drive, EqualsSignedSqrtOutsideTheBand) {
  const double eps = 1e-4;
  for (double s : {-2.0, -0.5, -1e-3, -eps, eps, 1e-3, 0.3, 1.0, 4.0}) {
    const DriveValue v = drive_characteristic(s, eps);
    EXPECT_DOUBLE_EQ(v.phi, std::copysign(std::sqrt(std::abs(s)), s)) << s;
  }
}

TEST(Drive, SmoothBandMeetsSqrtInValueAndSlope) {
  // the cubic and sqrt agree at |s| = eps to rounding, from both sides
  const double eps = 2.5e-5, d = 1e-12;
  for (double sign : {-1.0, 1.0}) {
    const DriveValue in = drive_characteristic(sign * (eps - d), eps);
    const DriveValue out = drive_characteristic(sign * (eps + d), eps);
    EXPECT_NEAR(in.phi, out.phi, 1e-9);
    EXPECT_NEAR(in.dphi_ds, out.dphi_ds, 1e-3 * out.dphi_ds);
  }
  // odd, increasing and finite-sloped through zero
  EXPECT_EQ(drive_characteristic(0.0, eps).phi, 0.0);
  EXPECT_NEAR(drive_characteristic(0.0, eps).dphi_ds, 1.25 / std::sqrt(eps), 1e-9);
  for (double s = -eps; s < eps; s += eps / 50) {
    EXPECT_EQ(drive_characteristic(s, eps).phi, -drive_characteristic(-s, eps).phi);
    EXPECT_GT(drive_characteristic(s, eps).dphi_ds, 0.0);
  }
}

TEST(Drive, SlopeMatchesFiniteDifferences) {
  const double eps = 1e-4;
  for (double s : {-0.7, -3e-4, -5e-5, 0.0, 2e-5, 9e-5, 0.02, 0.9}) {
    const double h = 1e-9;
    const double fd = (drive_characteristic(s + h, eps).phi - drive_characteristic(s - h, eps).phi) / (2 * h);
    EXPECT_NEAR(drive_characteristic(s, eps).dphi_ds, fd, 1e-5 * std::abs(fd)) << s;
  }
}

TEST(Drive, OpenRodAtRestPushesWithSupplyPressure) {
  // docs/MODEL.md §6 (§10, deviation 15): p = Pn while the rod is at rest, in the commanded direction
  const Hydraulics hyd;
  for (Direction d : {Direction::extend, Direction::retract}) {
    const Cylinder cyl{0.01, d, 3e-4, {}};
    const CylinderForce f = open_cylinder_force(cyl, hyd, 0.37, 1, 0.0);
    EXPECT_DOUBLE_EQ(f.force, sign_of(d) * hyd.pn * cyl.area);
    EXPECT_DOUBLE_EQ(working_pressure(cyl, f.force), hyd.pn);
  }
}

TEST(Drive, FlowLimitedSpeedAndBraking) {
  // at w = Q / A the force vanishes; faster, the meter-out side brakes
  const Hydraulics hyd;
  const Cylinder cyl{0.01, Direction::retract, 2e-4, {}};
  const double w_free = 2e-4 * 0.5 / 0.01;  // opening 0.5
  EXPECT_NEAR(open_cylinder_force(cyl, hyd, 0.5, 1, -w_free).force, 0.0, 1e-9);
  EXPECT_GT(open_cylinder_force(cyl, hyd, 0.5, 1, -1.5 * w_free).force, 0.0);  // braking pushes
  EXPECT_LT(open_cylinder_force(cyl, hyd, 0.5, 1, -0.5 * w_free).force, 0.0);  // driving pulls
}

TEST(Drive, SpeedDerivativeMatchesFiniteDifferences) {
  const Hydraulics hyd;
  for (Direction d : {Direction::extend, Direction::retract}) {
    const Cylinder cyl{0.00915, d, 3e-4, {}};
    for (double u_dot : {-0.05, -0.01, 0.0, 0.012, 0.03}) {
      const double h = 1e-9;
      const double fd = (open_cylinder_force(cyl, hyd, 0.8, 1, u_dot + h).force -
                         open_cylinder_force(cyl, hyd, 0.8, 1, u_dot - h).force) /
                        (2 * h);
      EXPECT_NEAR(open_cylinder_force(cyl, hyd, 0.8, 1, u_dot).dforce_dspeed, fd, 1e-5 * std::abs(fd));
    }
  }
}

TEST(Spool, LinearBetweenCornersHeldOutside) {
  const SpoolSchedule sp{{{0.0, 0.0}, {0.1, 1.0}, {2.0, 1.0}, {2.5, 0.2}}};
  EXPECT_EQ(sp.opening(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(sp.opening(0.05), 0.5);
  EXPECT_EQ(sp.opening(1.0), 1.0);
  EXPECT_DOUBLE_EQ(sp.opening(2.25), 0.6);
  EXPECT_DOUBLE_EQ(sp.opening(9.0), 0.2);
}

// The friction law of the compressible model: without a static friction it is
// viscous plus tanh-smoothed Coulomb; with one, the force peaks near F_s at low speed
// (v_s << v_st) and falls to F_c + c_v v once the speed is many v_st.
TEST(Friction, StribeckPeakAtLowSpeedCoulombBeyond) {
  Cylinder cyl;
  Hydraulics hyd;
  hyd.friction_velocity = 1e-4;
  hyd.stribeck_velocity = 1e-2;
  cyl.viscous_friction = 2e3;
  cyl.coulomb_friction = 1e3;
  // no Stribeck peak: exactly the viscous + Coulomb law, odd in the speed
  for (double v : {-0.3, -1e-4, 0.0, 3e-5, 0.02, 0.5}) {
    EXPECT_DOUBLE_EQ(friction_force(cyl, hyd, v),
                     2e3 * v + 1e3 * std::tanh(v / 1e-4));
  }
  cyl.static_friction = 2.5e3;
  double peak = 0.0, v_peak = 0.0;
  for (double v = 1e-6; v < 0.2; v *= 1.01) {
    const double f = friction_force(cyl, hyd, v);
    EXPECT_DOUBLE_EQ(friction_force(cyl, hyd, -v), -f);  // odd
    if (f > peak) peak = f, v_peak = v;
  }
  // the peak: tanh saturated (v >> v_s) while exp(-(v/v_st)^2) is still near 1; the
  // bound 0.98 F_s allows tanh(5) and exp(-(0.05)^2) at the speeds between
  EXPECT_GT(peak, 0.98 * 2.5e3);
  EXPECT_LT(peak, 2.5e3 + 2e3 * v_peak);
  EXPECT_GT(v_peak, 3.0 * hyd.friction_velocity);
  EXPECT_LT(v_peak, 0.2 * hyd.stribeck_velocity);
  // many v_st on: the peak has decayed (exp(-100) ~ 4e-44)
  const double v = 10.0 * hyd.stribeck_velocity;
  EXPECT_NEAR(friction_force(cyl, hyd, v), 1e3 + 2e3 * v, 1e-9);
}

}  // namespace
}  // namespace jibsim
