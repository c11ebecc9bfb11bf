// test_paper_predictions.cpp - the predicted rows of the paper's table (docs/MODEL.md
// §11) pinned to the values README.md prints for `jibsim run`, and the steady pressure of
// cylinder 1 against the statics of the crane's pose over the paper's window.
//
// The calibrated rows and the start pressures are checked in test_simulate.cpp
// (PaperTableStartPressuresAndCalibratedRates); here each predicted row is a number.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

// README.md prints four significant digits: half a unit of the last one
struct Printed {
  const char* measure;
  double value, tol;
};
const Printed kPredicted[] = {
    {"mean_p1", 8.693e6, 0.5e3},
    {"mean_p2", 4.04e6, 0.5e4},
    {"largest_sway", 0.2421, 0.5e-4},
};

TEST(PaperTable, ThePredictedRowsAreThoseREADMEPrints) {
  const Scenario s;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<PaperRow> rows = paper_table(measure_run(s, r));
  int pinned = 0;
  for (const PaperRow& row : rows) {
    if (row.role != "predicted") continue;
    if (row.measure.rfind("start_pressure", 0) == 0) {
      // an open rod at rest pushes with Pn (docs/MODEL.md §6)
      EXPECT_EQ(row.computed, s.crane.hydraulics.pn) << row.quantity;
      ++pinned;
      continue;
    }
    bool known = false;
    for (const Printed& p : kPredicted)
      if (row.measure == p.measure) {
        EXPECT_NEAR(row.computed, p.value, p.tol) << row.quantity;
        known = true;
        ++pinned;
      }
    EXPECT_TRUE(known) << "a predicted row without its printed value: " << row.measure;
    if (row.measure == "largest_sway") EXPECT_NEAR(row.at_time, 1.381, 0.5e-3);
  }
  EXPECT_EQ(pinned, 6);
}

TEST(PaperTable, TheSteadyPressureOfCylinderOneIsAboutTheStaticsOfItsPose) {
  // over the paper's window the boom turns at a nearly steady rate: p1 is the pressure
  // that holds the pose, plus what the swinging cargo and the slowly changing rates add
  // (docs/MODEL.md §11: about 8 MPa of statics against 8.7 MPa)
  constexpr double kDynamicShare = 0.12;
  const Scenario s;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok());
  const double mid = 0.5 * (kPaperWindow.start + kPaperWindow.end);
  const Sample* at = nullptr;
  for (const Sample& m : r.samples)
    if (!at && m.t >= mid) at = &m;
  ASSERT_NE(at, nullptr);
  const double statics = holding_forces(s, at->alpha, at->beta, at->u3)[0] / s.crane.cylinders[0].area;
  const double steady = measure_run(s, r).value("mean_p1");
  EXPECT_GT(steady, statics);  // the boom is lifted against its weight and the cargo's swing
  EXPECT_NEAR(steady, statics, kDynamicShare * statics);
}

}  // namespace
}  // namespace jibsim
