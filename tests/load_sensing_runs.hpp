// load_sensing_runs.hpp - what the tests of runs on the load-sensing supply share
// (test_load_sensing.cpp, test_load_sensing_slewing.cpp): the crane on that supply, the
// physical-truth checks of every sample, a run that must succeed and pass them, a window of samples and the flow a
// saturated pump leaves the sections.
//
// Header-only: every test file that includes it gets its own inline copies.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim::test {

/// The paper's crane on the compressible model and the load-sensing supply, every spool
/// closed, cargo `m4` [kg]; with the 0.5 % of air of scenarios/paper2020_compressible.toml,
/// which keeps the closed cylinders' unloaded chambers above vacuum as the crane sways.
inline Scenario ls_crane(Compensation comp, double m4 = 500.0) {
  Scenario s;
  Hydraulics& h = s.crane.hydraulics;
  h.model = HydraulicsModel::compressible;
  h.air_fraction = 0.005;
  h.supply = Supply::load_sensing;
  h.compensation = comp;
  s.crane.m4 = m4;
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
  return s;
}

/// The physical-truth checks of every sample: the cylinders' pressures (and on the slewing
/// crane the slew drive's) within their reliefs (the setting plus its override and rounding)
/// and above vacuum, the pump line's within the main relief, the rope taut.
inline void expect_physical(const Scenario& s, const SimulationResult& r) {
  const Hydraulics& h = s.crane.hydraulics;
  const double beyond = h.relief_override + h.laminar_pressure;
  const bool slew_chambers = s.slewing.enabled && h.compressible();
  const Cylinder& d = s.slewing.drive;
  for (const Sample& m : r.samples) {
    for (int i = 0; i < 3; ++i) {
      const Cylinder& c = s.crane.cylinders[i];
      ASSERT_LT(m.pa[i], c.relief_pressure_a + beyond) << "t = " << m.t;
      ASSERT_LT(m.pb[i], c.relief_pressure_b + beyond) << "t = " << m.t;
      ASSERT_GT(m.pa[i], -kAtmosphericPressure) << "cylinder " << i + 1 << " cap side at vacuum, t = " << m.t;
      ASSERT_GT(m.pb[i], -kAtmosphericPressure) << "cylinder " << i + 1 << " rod side at vacuum, t = " << m.t;
    }
    if (slew_chambers) {
      ASSERT_LT(m.pa_slew, d.relief_pressure_a + beyond) << "t = " << m.t;
      ASSERT_LT(m.pb_slew, d.relief_pressure_b + beyond) << "t = " << m.t;
      ASSERT_GT(m.pa_slew, -kAtmosphericPressure) << "slew chamber A at vacuum, t = " << m.t;
      ASSERT_GT(m.pb_slew, -kAtmosphericPressure) << "slew chamber B at vacuum, t = " << m.t;
    }
    if (h.load_sensing()) {
      ASSERT_LT(m.pump_pressure, h.pump_max_pressure + beyond) << "t = " << m.t;
      ASSERT_GT(m.pump_pressure, 0.0) << "t = " << m.t;
    }
    ASSERT_GT(m.rope_tension, 0.0) << "t = " << m.t;
  }
}

/// The run of `s`, which must succeed and stay physical.
inline SimulationResult run_checked(const Scenario& s) {
  SimulationResult r = simulate(s);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  expect_physical(s, r);
  return r;
}

/// The samples with t in [t0, t1].
inline std::vector<Sample> window(const SimulationResult& r, double t0, double t1) {
  std::vector<Sample> w;
  for (const Sample& m : r.samples)
    if (m.t >= t0 - 1e-9 && m.t <= t1 + 1e-9) w.push_back(m);
  return w;
}

/// What the saturated pump leaves the sections over the window `w`: Q_max less the oil
/// the pump line stores, V_P / K (p_P(end) - p_P(start)) / duration (35.1) [m^3/s].
inline double pump_flow_left(const Scenario& s, const std::vector<Sample>& w) {
  const Hydraulics& h = s.crane.hydraulics;
  const Sample &a = w.front(), &b = w.back();
  const double k = mixture_bulk_modulus(h, 0.5 * (a.pump_pressure + b.pump_pressure));
  return h.pump_max_flow - h.pump_volume / k * (b.pump_pressure - a.pump_pressure) / (b.t - a.t);
}

/// A spool opening to `opening` over the first `ramp` seconds, held after.
inline void open_to(Cylinder& c, double opening, double ramp = 1.0) {
  c.spool.points = {{0.0, 0.0}, {ramp, opening}};
}

}  // namespace jibsim::test
