// main.cpp - embed the jibsim simulator: load a scenario, step a Simulator, change a
// valve's opening from this program halfway through the run, print the largest sway.
//
//   jibsim_example [SCENARIO.toml]     (no file: the paper's case built into jibsim)
//
// At half of solver.t_end the valve of cylinder 2 (driving the second jib section) is
// reversed over kRampTime, so that the section swings back; the other valves keep their
// schedules. Output, one item a line, every number in the fewest digits that read back
// as the same double:
//   change: t = T s, cylinder C, opening O, ramp R s
//   largest sway: NU rad at t = T s                  (|nu| over the whole run)
//   largest sway after the change: NU rad at t = T s
//   status: completed
// Exit status 0 when the run completed, 1 when it ended early, 3 for bad input.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "jibsim/jibsim.hpp"

namespace {

constexpr int kCylinder = 2;         // drives the second jib section
constexpr double kOpening = -1.0;    // open its valve fully the other way ...
constexpr double kRampTime = 0.05;   // ... over 50 ms [s]

// the scenario named on the command line, or the paper's case
jibsim::Scenario load(int argc, char** argv) {
  if (argc > 1) return jibsim::io::load_scenario_file(argv[1]);
  return jibsim::paper_scenario();
}

// x in the fewest digits that read back as x (0.05, not 0.050000000000000003)
std::string shortest(double x) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, x);
  return std::string(text, end);
}

// the largest |nu| of the samples at or after t_from, and its time
struct Sway {
  double nu = 0.0;  ///< [rad]
  double t = 0.0;   ///< [s]
};
Sway largest_sway(const std::vector<jibsim::Sample>& samples, double t_from) {
  Sway largest;
  for (const jibsim::Sample& s : samples) {
    if (s.t >= t_from && std::abs(s.nu) > largest.nu) largest = {std::abs(s.nu), s.t};
  }
  return largest;
}

}  // namespace

int main(int argc, char** argv) try {
  // an immutable, validated model and one run of it
  const auto model = std::make_shared<const jibsim::Model>(load(argc, argv),
                                                           argc > 1 ? argv[1] : "paper2020");
  jibsim::Simulator sim(model);

  // first half with the scenario's own schedules, then this program's command
  const double t_half = 0.5 * model->scenario().solver.t_end;
  jibsim::RunStatus status = sim.advance_to(t_half);
  if (!sim.finished()) {
    std::printf("change: t = %s s, cylinder %d, opening %s, ramp %s s\n", shortest(sim.time()).c_str(),
                kCylinder, shortest(kOpening).c_str(), shortest(kRampTime).c_str());
    sim.set_valve(kCylinder, kOpening, kRampTime);
    status = sim.advance_to(model->scenario().solver.t_end);
  }

  // the largest |nu| over the run, and from the change on
  const Sway whole = largest_sway(sim.samples(), 0.0);
  const Sway after = largest_sway(sim.samples(), t_half);
  std::printf("largest sway: %s rad at t = %s s\n", shortest(whole.nu).c_str(), shortest(whole.t).c_str());
  std::printf("largest sway after the change: %s rad at t = %s s\n", shortest(after.nu).c_str(),
              shortest(after.t).c_str());
  std::printf("status: %s\n", jibsim::to_string(status.reason));
  return status.ok() ? 0 : 1;
} catch (const jibsim::InputError& e) {
  std::fprintf(stderr, "jibsim_example: %s\n", e.what());
  return 3;
} catch (const std::exception& e) {
  std::fprintf(stderr, "jibsim_example: %s\n", e.what());
  return 1;
}
