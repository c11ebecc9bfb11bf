// target_move.cpp - the simultaneous opening and the target-closing valve
// schedules of a move to a target pose (target_move.hpp).
#include "jibsim/model/target_move.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "jibsim/model/linkage.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim {

std::array<double, 3> drive_lengths(const LinkageGeometry& g, const DrivenPose& pose) {
  return {cylinder1_kinematics(g, pose.alpha).U1, cylinder2_kinematics(g, pose.beta - pose.alpha).U2, pose.u3};
}

Scenario simultaneous_opening(const Scenario& base, double open_ramp, double t_end) {
  Scenario s = base;
  for (Cylinder& c : s.crane.cylinders) {
    c.spool.points = {{0.0, 0.0}, {open_ramp, 1.0}};
    c.close_at = TargetClose{};
  }
  s.solver.t_end = t_end;
  return s;
}

void check_slew_movement(const Scenario& base, const std::string& source) {
  if (!base.slewing.enabled) return;
  const std::vector<SpoolPoint>& p = base.slewing.drive.spool.points;
  const bool opens = std::any_of(p.begin(), p.end(), [](const SpoolPoint& q) { return q.opening != 0.0; });
  if (!p.empty() && p.front().opening == 0.0 && p.back().opening == 0.0 && opens) return;
  std::vector<std::string> text;
  for (const SpoolPoint& q : p) text.push_back(fmt::format("[{}, {}]", q.t, q.opening));
  throw InputError(source, "slewing.spool", fmt::format("[{}]", fmt::join(text, ", ")),
                   "the slew is a movement of the move: its schedule must start shut, open and end shut (an "
                   "opening of 0 at its first and last point, another between)");
}

SpoolSchedule slew_schedule_from(const SpoolSchedule& given, double start) {
  SpoolSchedule s;
  if (!std::isfinite(start) || given.points.empty()) {
    s.points = {{0.0, 0.0}};
    return s;
  }
  s.points.clear();
  if (start + given.points.front().t > 0.0) s.points.push_back({0.0, 0.0});
  for (const SpoolPoint& q : given.points) s.points.push_back({start + q.t, q.opening});
  return s;
}

Scenario target_move_scenario(const Scenario& base, const DrivenPose& target,
                              const std::array<TargetMove, 3>& moves, double still, double t_end) {
  Scenario s = base;
  s.solver.t_end = t_end;
  const LinkageGeometry& g = base.crane.linkage;
  const std::array<double, 3> u_now = drive_lengths(g, {base.initial.alpha, base.initial.beta, base.initial.u3});
  const std::array<double, 3> u_target = drive_lengths(g, target);
  // cylinder 2 closes on its own length, the others on their coordinates
  const std::array<TargetCoordinate, 3> coordinate{TargetCoordinate::alpha, TargetCoordinate::u2, TargetCoordinate::u3};
  const std::array<double, 3> value{target.alpha, u_target[1], target.u3};
  for (int i = 0; i < 3; ++i) {
    Cylinder& c = s.crane.cylinders[i];
    const TargetMove& m = moves[i];
    c.close_at = TargetClose{};
    if (!std::isfinite(m.start) || std::abs(u_target[i] - u_now[i]) <= still) {
      c.spool.points = {{0.0, 0.0}};  // shut throughout
      continue;
    }
    // the opening's sign: +1 drives the rod along U in the cylinder's direction
    const double rod = u_target[i] > u_now[i] ? 1.0 : -1.0;
    const double open = m.level * rod * sign_of(c.direction);
    if (m.start > 0.0)
      c.spool.points = {{0.0, 0.0}, {m.start, 0.0}, {m.full_open, open}};
    else
      c.spool.points = {{0.0, 0.0}, {m.full_open, open}};
    c.close_at = {coordinate[i], value[i] + m.close_shift, m.close_ramp};
  }
  return s;
}

}  // namespace jibsim
