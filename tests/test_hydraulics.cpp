// test_hydraulics.cpp - the drive characteristic (23) as extended in docs/MODEL.md §6
// item 7: continuity and slope at the edges of the smoothing band, oddness, the
// force of an open rod at rest, and the speed derivative by finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

// ---------------------------------------------------------------------------------------
// the limits of a real circuit in the paper's drive (docs/MODEL.md §6.1, (23b), (23c))

// (23) without spool overlap and relief cap, written out again: the default
// limits must leave it bit for bit
CylinderForce paper_23(const Cylinder& cyl, const Hydraulics& hyd, double opening, int sense, double u_dot) {
  const double d = cyl.drive_sign(sense), area = cyl.working_area(sense);
  const double q = std::max(cyl.qmax * std::abs(opening), cyl.qmax * hyd.flow_floor_fraction);
  const double s = 1.0 - area * (d * u_dot) / q;
  const double band = hyd.smoothing_pressure / hyd.pn;
  const DriveValue v = drive_characteristic(s, band * band);
  const double f0 = hyd.pn * area;
  return {d * f0 * v.phi, d * f0 * v.dphi_ds * (-area * d / q), q};
}

TEST(DriveLimits, NoOverlapAndPressuresBelowReliefAreThePapersDriveBitForBit) {
  const Hydraulics hyd;
  for (Direction dir : {Direction::extend, Direction::retract}) {
    const Cylinder cyl{0.01, dir, 3e-4, {}, 0.006};
    for (double opening : {1e-9, 0.02, 0.37, 1.0})
      for (int sense : {1, -1})
        for (double w : {-0.05, -0.01, 0.0, 0.004, 0.02, 0.1}) {
          const double u_dot = cyl.drive_sign(sense) * w;
          const CylinderForce a = open_cylinder_force(cyl, hyd, sense * opening, sense, u_dot);
          const CylinderForce b = paper_23(cyl, hyd, sense * opening, sense, u_dot);
          // only where (23) stays inside the relief settings' blend
          if (std::abs(working_pressure(cyl, b.force, sense)) >= cyl.relief_pressure_a - hyd.smoothing_pressure)
            continue;
          EXPECT_EQ(a.force, b.force) << opening << " " << sense << " " << w;
          EXPECT_EQ(a.dforce_dspeed, b.dforce_dspeed) << opening << " " << sense << " " << w;
          EXPECT_EQ(a.flow, b.flow);
        }
  }
}

TEST(DriveLimits, AValveReversedAgainstTheMovingRodGivesTheReliefPressureNotMore) {
  // an extending cylinder whose rod still extends while its spool opens the other way a
  // little: (23) would put the rod-side working chamber at Pn sqrt(1 + A w / Q), without
  // bound as Q -> 0; the relief valve of that chamber (relief_pressure_b, the chamber
  // that drives along -U) caps it at its setting
  const Hydraulics hyd;
  Cylinder cyl{0.01, Direction::extend, 3e-4, {}, 0.006};
  cyl.relief_pressure_a = 24e6;
  cyl.relief_pressure_b = 23e6;  // unlike a's, so that the chamber is told apart
  const int sense = -1;
  const double opening = -0.01;
  // the rod speed at which (23) reaches the setting plus the blend's half-width
  const double area = cyl.working_area(sense), q = cyl.qmax * 0.01;
  const double p_end = cyl.relief_pressure_b + 0.5 * hyd.smoothing_pressure;
  const double w_cap = (std::pow(p_end / hyd.pn, 2) - 1.0) * q / area;  // rod speed along +U
  double previous = 0.0;
  for (double k : {0.0, 0.5, 0.99, 1.0001, 1.01, 2.0, 10.0, 1e3}) {
    const double u_dot = k * w_cap;
    const CylinderForce f = open_cylinder_force(cyl, hyd, opening, sense, u_dot);
    const double p = working_pressure(cyl, f.force, sense);
    const double uncapped = working_pressure(cyl, paper_23(cyl, hyd, opening, sense, u_dot).force, sense);
    EXPECT_LE(p, cyl.relief_pressure_b) << k;                 // never more
    EXPECT_GE(p, previous) << k;                              // monotone in the speed
    EXPECT_GT(uncapped, k >= 1.0 ? p_end * (1 - 1e-12) : 0.0) << k;  // (23) alone would go on
    previous = p;
    if (k >= 1.0) {
      // on the cap: exactly the setting (the force d A p_r; p = d F / A within rounding)
      EXPECT_EQ(f.force, cyl.drive_sign(sense) * area * cyl.relief_pressure_b) << k;
      EXPECT_NEAR(p, cyl.relief_pressure_b, 4 * std::numeric_limits<double>::epsilon() * p) << k;
      EXPECT_EQ(f.dforce_dspeed, 0.0) << k;  // a relief valve's pressure does not follow the speed
    }
  }
  // the braking side: a rod overrunning its flow is braked by the other chamber, at most
  // at that chamber's setting (relief_pressure_a here)
  const CylinderForce brake = open_cylinder_force(cyl, hyd, opening, sense, -50.0 * q / area);
  EXPECT_DOUBLE_EQ(working_pressure(cyl, brake.force, sense), -cyl.relief_pressure_a);
}

TEST(DriveLimits, ReliefCapIsSmoothAndItsSlopeMatchesFiniteDifferences) {
  const ReliefSettings r{25e6, 22e6};
  const double b = 5e4;
  // value and slope continuous at the blend's edges, inside [-p^-, p^+] throughout
  for (double edge : {r.drive - 0.5 * b, r.drive + 0.5 * b, -r.brake + 0.5 * b, -r.brake - 0.5 * b}) {
    double s_in, s_out;
    const double in = relief_capped_pressure(edge - 1e-3, r, b, &s_in);
    const double out = relief_capped_pressure(edge + 1e-3, r, b, &s_out);
    EXPECT_NEAR(in, out, 2.1e-3) << edge;      // |slope| <= 1 over 2e-3 Pa
    EXPECT_NEAR(s_in, s_out, 1e-6) << edge;    // a slope change of 2e-3 / b
  }
  for (double p = -r.brake - b; p <= r.drive + b; p += b / 7.0) {
    double slope;
    const double v = relief_capped_pressure(p, r, b, &slope);
    EXPECT_LE(v, r.drive);
    EXPECT_GE(v, -r.brake);
    const double h = 1.0;  // [Pa]: the blend's curvature 1/b times h^2 is 2e-5 Pa
    const double fd = (relief_capped_pressure(p + h, r, b) - relief_capped_pressure(p - h, r, b)) / (2 * h);
    EXPECT_NEAR(slope, fd, 1e-6) << p;
  }
}

TEST(DriveLimits, OverlapClosesTheSpoolAndTheEdgeOpensFromZero) {
  const double db = 0.05;
  for (double o : {0.0, 0.01, -0.03, 0.05, -0.05}) {
    EXPECT_TRUE(inside_overlap(o, db)) << o;
    EXPECT_EQ(metered_opening(o, db), 0.0) << o;
  }
  EXPECT_FALSE(inside_overlap(0.0500001, db));
  EXPECT_FALSE(inside_overlap(1e-300, 0.0));
  EXPECT_TRUE(inside_overlap(0.0, 0.0));
  // the edge opens from zero at the overlap's end and fully at |o| = 1
  // (to the rounding of db + 1e-9: an ulp of 0.05 is 6.9e-18, divided by 1 - db)
  EXPECT_NEAR(metered_opening(db + 1e-9, db), 1e-9 / (1 - db), 1e-17);
  EXPECT_DOUBLE_EQ(metered_opening(1.0, db), 1.0);
  EXPECT_DOUBLE_EQ(metered_opening(-1.0, db), -1.0);
  EXPECT_DOUBLE_EQ(metered_opening(-0.525, db), -0.5);
  // no overlap: the opening itself, bit for bit
  for (double o : {-0.7, -1e-9, 0.0, 3e-5, 1.0}) EXPECT_EQ(metered_opening(o, 0.0), o);
  // the force past the overlap is that of the metered opening
  const Hydraulics hyd;
  Cylinder with{0.01, Direction::extend, 3e-4, {}};
  with.deadband = db;
  const Cylinder without{0.01, Direction::extend, 3e-4, {}};
  // (0.525 - 0.05) / 0.95 is 0.5 to rounding: the forces agree to a few ulps of s
  const double f_without = open_cylinder_force(without, hyd, 0.5, 1, 0.004).force;
  EXPECT_NEAR(open_cylinder_force(with, hyd, 0.525, 1, 0.004).force, f_without, 1e-12 * std::abs(f_without));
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
