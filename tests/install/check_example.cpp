// check_example.cpp - checks what examples/cpp printed against a run of the library's
// own simulate() with the same valve change written into the scenario's schedule.
//
//   jibsim_check_example OUTPUT [SCENARIO.toml]    (no file: the paper's case)
//
// The example steps a Simulator and calls set_valve(c, o, ramp) at time t; here the
// schedule of valve c keeps its points before t, then runs linearly from its opening
// at t to o at t + ramp and holds it: the same command, written as schedule corners.
// Exit status 0 when both largest sways agree to the integration error and the change
// shows in the second.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/simulator.hpp"

namespace {

// simulate() stops exactly at the corner t of the changed schedule and restarts there;
// the Simulator steps past t and restarts from CVODE's interpolated state at t. The two
// runs then differ by the integration error, a small multiple of rtol times the
// solution: agreement to kAgreeRtols * rtol * |nu| leaves a margin of 10 over the
// 1.3e-8 relative measured on the compressible scenario.
constexpr double kAgreeRtols = 100.0;  // [-]
// the change must move the largest sway after it visibly, by a milliradian (the
// reversed valve moves it by 9 mrad on the paper's case), or the check could not
// tell a command that did nothing from one that did
constexpr double kChangeShows = 1e-3;  // [rad]

struct Printed {
  double t_change = NAN, opening = NAN, ramp = NAN;
  int cylinder = 0;                  // 1, 2, 3 as printed
  double whole = NAN, after = NAN;   // largest |nu| [rad]
  std::string status;
};

// the example's lines, by their leading words
Printed read_output(const std::string& path) {
  std::ifstream in(path);
  Printed p;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("change:", 0) == 0) {
      std::sscanf(line.c_str(), "change: t = %lf s, cylinder %d, opening %lf, ramp %lf s",
                  &p.t_change, &p.cylinder, &p.opening, &p.ramp);
    } else if (line.rfind("largest sway after the change:", 0) == 0) {
      std::sscanf(line.c_str(), "largest sway after the change: %lf", &p.after);
    } else if (line.rfind("largest sway:", 0) == 0) {
      std::sscanf(line.c_str(), "largest sway: %lf", &p.whole);
    } else if (line.rfind("status:", 0) == 0) {
      p.status = line.substr(8);
    }
  }
  return p;
}

// the largest |nu| of the samples at or after t_from [rad]
double largest_sway(const std::vector<jibsim::Sample>& samples, double t_from) {
  double largest = 0.0;
  for (const jibsim::Sample& s : samples)
    if (s.t >= t_from) largest = std::max(largest, std::abs(s.nu));
  return largest;
}

// the schedule of valve c with the command written in
jibsim::SpoolSchedule with_command(const jibsim::SpoolSchedule& old, double t, double opening,
                                   double ramp) {
  jibsim::SpoolSchedule changed;
  changed.points.clear();
  for (const jibsim::SpoolPoint& q : old.points)
    if (q.t < t) changed.points.push_back(q);
  changed.points.push_back({t, old.opening(t)});
  changed.points.push_back({t + ramp, opening});
  return changed;
}

bool check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok:   " : "FAIL: ") << what << "\n";
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: jibsim_check_example OUTPUT [SCENARIO.toml]\n";
    return 2;
  }
  const Printed p = read_output(argv[1]);
  bool ok = check(p.status == "completed", "the example's run completed");
  ok &= check(std::isfinite(p.t_change) && p.cylinder >= 1 && p.cylinder <= 3 && p.ramp > 0.0,
              "the example printed its change");
  ok &= check(std::isfinite(p.whole) && std::isfinite(p.after), "the example printed two sways");
  if (!ok) return 1;

  // the same scenario, once as it is and once with the command in its schedule
  const jibsim::Scenario base =
      argc > 2 ? jibsim::io::load_scenario_file(argv[2]) : jibsim::paper_scenario();
  if (base.crane.cylinders[p.cylinder - 1].close_at.enabled()) {
    std::cerr << "jibsim_check_example: a target close on that valve is not reproduced\n";
    return 2;
  }
  jibsim::Scenario changed = base;
  jibsim::Cylinder& c = changed.crane.cylinders[p.cylinder - 1];
  c.spool = with_command(c.spool, p.t_change, p.opening, p.ramp);
  jibsim::validate(changed, "the example's change");
  const jibsim::SimulationResult r = jibsim::simulate(changed);
  const jibsim::SimulationResult r0 = jibsim::simulate(base);

  // the example's numbers are those of simulate(), and the change shows
  const double whole = largest_sway(r.samples, 0.0), after = largest_sway(r.samples, p.t_change);
  const double after0 = largest_sway(r0.samples, p.t_change);
  std::ostringstream msg;
  msg.precision(17);
  msg << "largest sway " << p.whole << " rad agrees with simulate()'s " << whole;
  const double tol = kAgreeRtols * changed.solver.rtol * whole;  // [rad]
  ok &= check(r.status.ok() && std::abs(p.whole - whole) <= tol, msg.str());
  msg.str("");
  msg << "largest sway after the change " << p.after << " rad agrees with simulate()'s " << after;
  ok &= check(std::abs(p.after - after) <= tol, msg.str());
  msg.str("");
  msg << "without the change it would be " << after0 << " rad";
  ok &= check(std::abs(after - after0) > kChangeShows, msg.str());
  ok &= check(p.whole > 0.0 && p.whole < M_PI / 2, "the sway is below a quarter turn");
  return ok ? 0 : 1;
}
