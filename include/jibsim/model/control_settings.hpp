// control_settings.hpp - the [control] table of a scenario: which built-in closed-loop
// law drives the valves, at what period, with which target or path, gains and weights.
//
// Plain data with the defaults of docs/CONTROL.md; `validate_control` checks it (called
// by validate(), scenario.hpp). The laws themselves are in control_laws.hpp, the loop
// that calls a controller at its period in control.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace jibsim {

struct Scenario;

/// The built-in closed-loop laws (docs/CONTROL.md §2-3).
enum class ControlLaw {
  none,   ///< open loop: the valves follow their spool schedules
  joint,  ///< each link to a target by PI control of its valve
  tip,    ///< the boom tip along a path, through the tip Jacobian
};
const char* to_string(ControlLaw law);

/// One point of a tip path: at time t the boom tip should be at (x, y), and on the
/// slewing crane the slew at phi (the tip in cylindrical coordinates: tip_x the radius
/// from O, tip_y the height, phi the slew angle).
struct PathPoint {
  double t = 0.0;  ///< [s]
  double x = 0.0;  ///< tip_x [m]
  double y = 0.0;  ///< tip_y [m]
  /// slew angle [rad]; NaN: not given (a point [t, x, y]), the slew held at its start
  double phi = std::numeric_limits<double>::quiet_NaN();
  bool has_phi() const { return phi == phi; }
};

/// The joint law's target: alpha, beta, u3 [rad, rad, m] and, on the slewing crane, the
/// slew angle phi [rad]; phi NaN (a target [alpha, beta, u3]) holds the slew at its start.
/// Indexed 0..3 in that order. Two targets are equal when every entry is, phi NaN equal
/// to phi NaN.
struct JointTarget {
  double alpha = -0.3, beta = -1.2, u3 = 1.0;
  double phi = std::numeric_limits<double>::quiet_NaN();

  JointTarget() = default;
  JointTarget(double a, double b, double u, double slew = std::numeric_limits<double>::quiet_NaN())
      : alpha(a), beta(b), u3(u), phi(slew) {}
  JointTarget(const std::array<double, 3>& q) : alpha(q[0]), beta(q[1]), u3(q[2]) {}  // NOLINT: implicit
  /// alpha, beta, u3
  operator std::array<double, 3>() const { return {alpha, beta, u3}; }  // NOLINT: implicit
  bool has_phi() const { return phi == phi; }
  /// the number of entries given: 3, or 4 with phi
  std::size_t size() const { return has_phi() ? 4 : 3; }
  double operator[](std::size_t i) const { return i == 0 ? alpha : i == 1 ? beta : i == 2 ? u3 : phi; }
  double& operator[](std::size_t i) { return i == 0 ? alpha : i == 1 ? beta : i == 2 ? u3 : phi; }
  bool operator==(const JointTarget& o) const {
    return alpha == o.alpha && beta == o.beta && u3 == o.u3 && (phi == o.phi || (!has_phi() && !o.has_phi()));
  }
};

struct ControlSettings {
  ControlLaw law = ControlLaw::none;
  double period = 0.01;  ///< T, control period: the law is called at t = k T [s]
  /// Each command's ramp from the present opening [s], 0 = a step; at most `period`.
  /// The default is the default period: ramped commands, continuous openings
  /// (docs/CONTROL.md §8); a shorter period needs a ramp of its own.
  double ramp = 0.01;

  // law = joint (docs/CONTROL.md §2)
  JointTarget target;  ///< alpha, beta, u3 [rad, rad, m] and on the slewing crane phi [rad] to reach
  /// proportional gains on alpha, gamma, u3 [1/s]: below 2 zeta_h omega_h of the
  /// stiffest-limited drive with a gain margin of about 2 (docs/CONTROL.md §8)
  std::array<double, 3> kp{1.0, 1.0, 1.0};
  /// integral gains [1/s^2]: kp^2 / 4, the PI zero at a quarter of the crossover
  std::array<double, 3> ki{0.25, 0.25, 0.25};
  /// true: conditional integration (the integral stops while its valve saturates and
  /// the error would drive it further); false: plain PI, for comparison.
  bool anti_windup = true;
  /// The set-point's held rate on the slowest coordinate as a fraction of the rate the
  /// drive gives it fully open at the start pose under the pose's holding load
  /// (docs/CONTROL.md (C11)); the set-point runs from the start pose to `target` with a
  /// trapezoidal rate. 0: the target as a step. In [0, 1].
  double setpoint_speed = 0.8;

  // law = tip (docs/CONTROL.md §3)
  std::vector<PathPoint> path;  ///< the tip's path; linear between points, held after the last
  double tip_kp = 1.0;          ///< K, feedback on the tip error [1/s] (docs/CONTROL.md §8)
  /// w_alpha, w_beta, w_u3 of the weighted least-squares inverse: the cost of each joint
  /// rate [s^2/rad^2, s^2/rad^2, s^2/m^2], relative to one another.
  std::array<double, 3> weights{1.0, 1.0, 1.0};
  double damping = 0.05;  ///< lambda of the damped inverse [m/rad]

  // either law (docs/CONTROL.md §4)
  /// true: the sway feedback (C5) on the sway beyond the joint set-point's own (C12); the
  /// laws' design includes it (docs/CONTROL.md §8)
  bool sway_damping = true;
  double sway_gain = 4.0;       ///< k_nu: tip speed l3 k_nu sin(nu) along x [1/s]
  double sway_rate_gain = 0.0;  ///< k_nu_dot: tip speed l3 k_nu_dot nu_dot along x [-]
  /// true: the feed-forward divides each opening by the drive's gain at the pose's
  /// holding load, its steady speed relative to the free speed (docs/CONTROL.md (C3b));
  /// false: the free speed of (C3).
  bool load_compensation = true;

  /// The band of the settling_time measure (docs/MEASURES.md): the tip's distance from
  /// the path's last point [m] (tip), or each coordinate's distance from its target
  /// [rad, rad, m] (joint). > 0.
  double settle_tolerance = 0.005;

  bool enabled() const { return law != ControlLaw::none; }
};

/// Checks s.control against the crane and the solver settings: period in (0, t_end],
/// ramp in [0, period], gains >= 0 and finite, weights > 0, a joint target the linkage
/// reaches on the start pose's side of the toggle, a path with strictly increasing
/// times >= 0 and finite points; a slew angle (target phi, path points' phi) only on the
/// slewing crane, on every path point or none, and within [slewing.phi_min, phi_max]. Throws InputError naming `source`, the key
/// ("control.kp[1]", ...) and the value. Nothing is checked when law is none.
void validate_control(const Scenario& s, const std::string& source);

/// The path's position and velocity at time t (linear between points, held before the
/// first and after the last: velocity 0 there); the slew angle and its rate likewise
/// where the points give phi (NaN and 0 where they do not).
struct PathState {
  Eigen::Vector2d position;  ///< [m]
  Eigen::Vector2d velocity;  ///< [m/s]
  double phi = std::numeric_limits<double>::quiet_NaN();  ///< [rad]
  double phi_dot = 0.0;                                   ///< [rad/s]
};
PathState path_at(const std::vector<PathPoint>& path, double t);

}  // namespace jibsim
