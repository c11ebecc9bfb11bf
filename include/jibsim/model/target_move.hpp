// target_move.hpp - a move of the three drives from a scenario's start pose to a
// target pose, as the combination study (study.hpp) and the valve timing
// optimiser (optimize.hpp) both build it: the simultaneous opening, whose pose at
// a given time is their default target, and the schedules that open each valve
// toward its target and close it there with a TargetClose.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "jibsim/model/scenario.hpp"

namespace jibsim {

/// How long a move's runs go on after its valves have closed, the same in the study and
/// the optimiser (their option `settle`) [s]: residual_sway_amplitude is the swing's
/// amplitude from its energy with the boom held (docs/MEASURES.md), so it needs no long
/// tail; 3 s shows more than one and a half swings of the paper's 1.79 s pendulum.
inline constexpr double kSettleTime = 3.0;

/// The driven coordinates of a pose.
struct DrivenPose {
  double alpha = 0.0;  ///< [rad]
  double beta = 0.0;   ///< [rad]
  double u3 = 0.0;     ///< [m]
};

/// The drive lengths at a pose: U1(alpha) of (11), U2(beta - alpha) of (22) and
/// u3 [m].
std::array<double, 3> drive_lengths(const LinkageGeometry& g, const DrivenPose& pose);

/// The base scenario with every valve opened at t = 0 over `open_ramp` to full
/// opening and left open (no target closes), run to t_end [s].
Scenario simultaneous_opening(const Scenario& base, double open_ramp, double t_end);

/// One valve's schedule toward its target.
struct TargetMove {
  /// The spool starts to open [s]; NaN: the valve stays shut. At 0 or before, the
  /// spool opens from t = 0.
  double start = std::numeric_limits<double>::quiet_NaN();
  double full_open = 0.1;    ///< the spool is fully open: start + opening ramp, as the caller rounds it [s]
  double level = 1.0;        ///< |opening| once open, (0, 1] [-]
  double close_ramp = 0.1;   ///< closing time once the coordinate reaches its target [s]
  double close_shift = 0.0;  ///< close target minus the target coordinate [rad or m]
};

/// The slew as a movement of a move (the slewing crane, a [slewing] table): the slew
/// valve runs the scenario's own slew schedule, started at a chosen time. Throws
/// InputError(source, "slewing.spool", ...) unless the schedule starts shut (an
/// opening of 0 at its first point), opens and ends shut (0 at its last point), so
/// that the movement has an end: the time of its last point after its start.
void check_slew_movement(const Scenario& base, const std::string& source);

/// The slew schedule `given` started at `start` [s]: every point later by `start`,
/// shut from t = 0 up to its first point. NaN: shut throughout.
SpoolSchedule slew_schedule_from(const SpoolSchedule& given, double start);

/// The base scenario, run to t_end [s], with valve i opened as moves[i] says, the
/// sign of its opening driving its rod toward the drive length at `target`, and
/// closed by a TargetClose on alpha (cylinder 1), u2 (cylinder 2) or u3 (telescope)
/// at the target coordinate plus close_shift. A valve whose drive length at the
/// target is within `still` [m] of the start's stays shut. Not validated.
Scenario target_move_scenario(const Scenario& base, const DrivenPose& target,
                              const std::array<TargetMove, 3>& moves, double still, double t_end);

}  // namespace jibsim
