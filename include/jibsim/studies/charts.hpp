// charts.hpp - the crane's design charts: the statics of every pose of its working
// range, the load chart (rated capacity against outreach) and the lever arms.
//
// Problem. At a pose (alpha, beta, u3) with every valve closed, the cargo hanging
// still below the tip, the holding forces F_i (measures.hpp `holding_forces`) are
// affine in the cargo mass m4, and so are the working pressures p_i = d_i F_i / A_i
// (docs/MODEL.md §5-7):
//     p_i(m4) = a_i + b_i m4.
// The capacity of the pose is the largest m4 >= 0 with |p_i(m4)| <= pressure_limit_i
// for every cylinder; the cylinder whose limit binds first limits it. a_i and b_i
// come from holding_forces at two masses (one definition of the statics).
//
// Slewing crane. Gravity lies along the slewing axis, so the jib's statics do not
// depend on the slew angle: a slewing crane's charts are those of its jib plane. Its
// slewing bearing's loads at rest (slewing.hpp `bearing_loads`, zero velocities and
// accelerations) are affine in m4 as well; a rated bearing (slewing.bearing_moment_rating,
// bearing_axial_rating) also limits the capacity: |M(m4)| <= moment rating and
// |F(m4)| <= axial rating. The slew's holding torque is zero at rest (gravity has no
// moment about the vertical axis), so the charts carry none.
//
// Working range. The poses within every cylinder's stroke (Cylinder::retracted_length,
// stroke, resolved by `chamber_geometry`), with both lever arms at least
// kChartMinLeverArm (away from cylinder 1's lever-arm loss and cylinder 2's toggle),
// before the toggle (dU2/dgamma < 0) and with the linkage closing. Since U1 is
// monotone in alpha and U2 in gamma = beta - alpha between those limits, the range is
// a box in (alpha, gamma, u3); the grid of a chart spans it.
//
// Load chart. Outreach is the horizontal distance from the pivot O to the cargo
// (positive away from the column); for each telescope extension of the grid, the
// envelope is the set of poses no other pose of that extension beats in both outreach
// and capacity: capacity against outreach, the largest mass held at that outreach or
// beyond. docs/STUDIES.md §4 gives the definitions.
//
// Dynamic factor. A rated capacity may be the static one divided by a factor >= 1:
// a given number, or the dynamic coefficient k(m) of the standard move (the scenario's
// own valve schedule from its start pose carrying m; its measure
// `largest_dynamic_coefficient`, measures.hpp) at the rated mass of the start pose:
// the m with m k(m) = the start pose's static capacity. One number for the chart.
//
// Working-range diagram. The same grid's boom tips and cargo positions in the x-y
// plane (origin O), and the outline of each region: in each of a number of equal
// sectors of direction seen from O, the farthest and the nearest point of the grid.
//
// Stability chart. For a slewing crane on its vehicle (the scenario's [slewing] and
// [vehicle] tables, model/stability.hpp): the stability capacity of poses at slew angles,
// the largest cargo mass that keeps the machine's centre of gravity inside the support
// polygon, and the polygon's edge it would cross.
//
// Capacity chart. For each slew angle of a grid (the middle of a sector) and each
// telescope curve of the load chart, every grid pose's capacity is the smaller of its
// load-chart capacity (the cylinders' pressure limits, pose_capacity) and its stability
// capacity at that slew angle; the envelope over outreach of that capacity is the
// sector's chart, and each of its points says which of the two limits.
//
// Pure functions of the scenario; thread-safe.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "jibsim/model/scenario.hpp"

namespace jibsim {

/// Smallest lever arm |dU1/dalpha|, |dU2/dgamma| of a pose in a chart [m/rad]: below
/// 1 mm/rad holding the paper's empty boom alone takes more than 30 MN in cylinder 1.
inline constexpr double kChartMinLeverArm = 1e-3;

/// An interval of one coordinate [rad or m].
struct CoordinateRange {
  double lo, hi;
};

/// The working range as a box in the relative coordinates.
struct WorkingRange {
  CoordinateRange alpha;  ///< [rad]
  CoordinateRange gamma;  ///< beta - alpha [rad]
  CoordinateRange u3;     ///< [m]
  std::array<CoordinateRange, 3> stroke;  ///< shortest and longest U_i of the strokes [m]
};

/// The working range of the scenario's crane, the box around its start pose.
/// Throws InputError(source, key, value) when the start pose lies outside it.
WorkingRange working_range(const Scenario& s, const std::string& source);

/// Why a pose is outside the working range; empty when it is inside.
std::string outside_working_range(const Scenario& s, double alpha, double beta, double u3);

/// Which capacity limits a pose of a chart: the cylinders' pressure limits
/// (hydraulics), the slewing bearing's ratings (bearing), the stability against
/// overturning at a slew angle (stability, the capacity chart's).
enum class CapacityLimit { hydraulics, stability, bearing };
const char* to_string(CapacityLimit limit);

/// The holding pressures of a pose as p_i = empty[i] + per_kg[i] m4.
struct HoldingPressures {
  std::array<double, 3> empty;   ///< a_i, with no cargo [Pa]
  std::array<double, 3> per_kg;  ///< b_i [Pa/kg]
};
HoldingPressures holding_pressures(const Scenario& s, double alpha, double beta, double u3);

/// The statics of one pose at its capacity.
struct PoseCapacity {
  double alpha, beta, u3;  ///< the pose [rad, rad, m]
  double outreach;         ///< horizontal distance from O to the cargo [m]
  double height;           ///< height of the cargo above O [m]
  double tip_x, tip_y;     ///< the boom tip relative to O [m]
  /// Largest cargo mass held with every |p_i| <= its limit, divided by the dynamic
  /// factor [kg]; 0 when even the empty crane exceeds a limit.
  double capacity;
  double dynamic_factor;   ///< what the static capacity was divided by [1]
  int limiting;            ///< the cylinder (0, 1, 2) whose limit binds; -1 none (or the bearing's)
  /// hydraulics, or bearing when a slewing bearing's rating binds before every cylinder
  CapacityLimit limit;
  /// A slewing crane's pose: the bearing's loads at rest at the capacity below hold,
  /// slewing.hpp BearingLoads (0 for a planar crane's)
  bool slewing;
  double bearing_axial_force;     ///< [N]
  double bearing_tilting_moment;  ///< [N m]
  std::array<double, 3> pressure;  ///< p_i at the capacity [Pa]
  double lifting_moment;   ///< capacity g outreach, the cargo's moment about O [N m]
  HoldingPressures holding;  ///< the pose's affine holding pressures p_i(m4) [Pa, Pa/kg]
};
/// The capacity of one pose (inside the working range or not: the caller checks),
/// the static capacity divided by `dynamic_factor` (>= 1).
PoseCapacity pose_capacity(const Scenario& s, double alpha, double beta, double u3, double dynamic_factor = 1.0);

/// The dynamic coefficient of the standard move at cargo mass `mass` [kg]: the scenario
/// run as it stands (its valve schedule from its start pose; for the paper's scenario the
/// 10 s move of docs/MODEL.md §11) with crane.m4 = mass, and of that run the measure
/// largest_dynamic_coefficient. Throws InputError(source, "crane.m4", mass) when the run
/// fails or the measure is absent.
/// `stop_flag` (may be null) stops the run; then it throws jibsim::Interrupted.
double standard_move_coefficient(const Scenario& s, double mass, const std::string& source,
                                 const volatile bool* stop_flag = nullptr);

/// The standard move's dynamic factor at the start pose's rated mass.
struct MoveFactor {
  double factor;           ///< k(carried), the measure of the last run [1]
  double static_capacity;  ///< of the start pose [kg]
  double carried;          ///< m4 of the last run: static_capacity / factor to kMoveFactorTol [kg]
  int iterations;          ///< runs of the move
};
/// Solves m k(m) = static capacity of the start pose by the iteration
/// m <- static / k(m) from m = static / 2, to kMoveFactorTol relative. Throws as
/// standard_move_coefficient, and InputError(source, "crane.m4", ...) when it does not
/// settle in 40 runs.
MoveFactor standard_move_factor(const Scenario& s, const std::string& source, const volatile bool* stop_flag = nullptr);
/// Relative change of the rated mass at which the iteration stops [1]: far above the
/// run's own tolerances' effect on a peak force (rtol 1e-8), far below a chart's digits.
inline constexpr double kMoveFactorTol = 1e-7;

/// Points of the chart's grid over the working range, each at least 2.
struct ChartGrid {
  int alpha_points = 41;
  int gamma_points = 41;
  int u3_points = 5;  ///< one curve of the load chart each
};

/// Most memory one chart may take: its poses (or rows) with their rows of text in the
/// chart's files [bytes]. 1 GiB, about 2.3 million poses of a load chart (the default
/// grid has 8405), refused before anything is computed.
inline constexpr double kChartMaxBytes = 1073741824.0;

/// Refuses a chart of `items` poses or rows of `item_bytes` each above kChartMaxBytes:
/// InputError(source, key, value, ...) with the memory it would need and the most
/// items the bound allows (`what` names them: "poses", "rows").
void check_chart_memory(double items, double item_bytes, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& value);

/// What one pose of a load or range chart takes, with its row of load_grid.csv [bytes].
double chart_pose_bytes();

/// Checks a load chart's grid before anything is computed: at least 2 points on each
/// axis, and the poses within kChartMaxBytes. With `key` empty the error names the axis,
/// InputError(source, "alpha_points" | "gamma_points" | "u3_points", count, ...) (for
/// the memory, the axis of most points); else InputError(source, key, "A:G:U", ...).
void check_chart_grid(const ChartGrid& grid, const std::string& source, const std::string& key = "");

/// One point of a load chart's envelope: a pose of the grid.
struct EnvelopePoint {
  double outreach;  ///< [m]
  double capacity;  ///< [kg]
  std::size_t pose; ///< index into LoadChart::poses
};

struct LoadChart {
  WorkingRange range;
  ChartGrid grid;
  double dynamic_factor = 1.0;  ///< every capacity's divisor [1]
  /// Every grid pose, u3 slowest, alpha fastest.
  std::vector<PoseCapacity> poses;
  std::vector<double> u3_values;  ///< [m], one per curve
  /// One curve per u3 value: the envelope, by increasing outreach.
  std::vector<std::vector<EnvelopePoint>> curves;
};

/// The load chart over `grid`, every capacity divided by `dynamic_factor`. Throws as
/// check_chart_grid(grid, "chart"), InputError("chart", "dynamic_factor", ...) for a
/// factor below 1, and as working_range. `stop_flag` (may be null) is polled at every
/// pose; once it is set the chart throws jibsim::Interrupted.
LoadChart load_chart(const Scenario& s, const ChartGrid& grid, const std::string& source,
                     double dynamic_factor = 1.0, const volatile bool* stop_flag = nullptr);

/// The envelope of a set of poses: those no other beats in both outreach and
/// capacity, by increasing outreach (indices into `poses`).
std::vector<EnvelopePoint> capacity_envelope(const std::vector<PoseCapacity>& poses,
                                             const std::vector<std::size_t>& which);

/// One point of a region's outline: the grid pose whose point lies farthest from (or
/// nearest to) O in its sector of direction.
struct OutlinePoint {
  double direction;  ///< atan2(y, x) of the point seen from O [rad]
  double distance;   ///< from O [m]
  double x, y;       ///< relative to O [m]
  std::size_t pose;  ///< index into the points (LoadChart::poses)
};
/// The outline of a set of points: for each sector of direction that holds one, the
/// farthest point (outer) and the nearest (inner), both by increasing direction.
struct ReachOutline {
  std::vector<OutlinePoint> outer, inner;
};
/// The outline of `points` (x, y relative to O [m]) over `sectors` equal sectors of the
/// full turn (sectors >= 1), sector k covering directions [-pi + k w, -pi + (k + 1) w), w = 2 pi / sectors.
ReachOutline reach_outline(const std::vector<std::array<double, 2>>& points, int sectors);

/// The working-range diagram: the load chart's grid (its poses are the reachable
/// points, one definition of the range) and the outlines of the tips and the cargo.
struct RangeChart {
  LoadChart load;
  int sectors;
  ReachOutline tip, cargo;
};
/// Throws InputError("chart", "sectors", ...) for fewer than 4 sectors, and as load_chart.
RangeChart range_chart(const Scenario& s, const ChartGrid& grid, int sectors, const std::string& source,
                       double dynamic_factor = 1.0, const volatile bool* stop_flag = nullptr);

/// The load chart read as a function: the largest capacity of the curve's points at
/// outreach >= r [kg]; NaN when none reaches r.
double capacity_at(const std::vector<EnvelopePoint>& curve, double r);

/// One row of a cylinder's lever-arm chart: its coordinate moved over the range
/// between its lever-arm losses, the other two held at the start pose.
struct LeverRow {
  double q;          ///< alpha, gamma or u3 [rad or m]
  double length;     ///< U_i [m]
  double lever_arm;  ///< dU_i/dq [m/rad, or 1 for the telescope]
  double force;      ///< holding force at the rated load m4 [N]
  double pressure;   ///< holding pressure at the rated load [Pa]
  bool in_range;     ///< inside the working range (stroke, lever arm, toggle)
};
struct LeverChart {
  std::array<std::vector<LeverRow>, 3> rows;
  /// Where the lever arm is lost: cylinder 1's dU1/dalpha = 0 (both ends) [rad];
  /// cylinder 2's toggle dU2/dgamma = 0 (gamma, NaN when none) [rad].
  std::array<double, 2> lever_loss_alpha;
  double toggle_gamma;
  double rated_load;  ///< m4 of the scenario [kg]
  std::array<double, 3> pressure_limit;  ///< Cylinder::pressure_limit [Pa]
};
/// The lever-arm chart with `points` rows per cylinder: InputError("chart", "points", ...)
/// below 2 or above kChartMaxBytes, checked before anything is computed. `stop_flag` (may
/// be null) is polled at every row; once it is set the chart throws jibsim::Interrupted.
LeverChart lever_chart(const Scenario& s, int points, const std::string& source,
                       const volatile bool* stop_flag = nullptr);

/// The stability capacity of one pose at one slew angle (stability_capacity, stability.hpp).
struct StabilityPoint {
  double alpha, beta, u3, phi;  ///< the pose and the slew angle [rad, rad, m, rad]
  /// Largest cargo mass keeping the machine's centre of gravity inside the support polygon,
  /// its weight times vehicle.stability_factor [kg]; 0 when the machine tips without cargo,
  /// +infinity when no edge limits (the tip inside the polygon).
  double capacity;
  int tipping_edge;  ///< the edge from support k to support k + 1 (the last to the first) crossed first; -1 none
};
/// Throws InputError(source, "vehicle", ...) when the scenario has no [vehicle] table.
void require_vehicle(const Scenario& s, const std::string& source);
/// The stability point of a pose and slew angle. Precondition: s.vehicle.enabled.
StabilityPoint stability_point(const Scenario& s, double alpha, double beta, double u3, double phi);

/// `points` slew angles over the slew's travel [rad]: the full turn, -pi + 2 pi k / points,
/// when the end stops hold [-pi, pi]; else from slewing.phi_min to phi_max, both ends
/// included. Throws InputError("chart", "slew_points", ...) below 2 points.
std::vector<double> slew_grid(const Slewing& slewing, int points);
/// The middles of `sectors` equal sectors of the same travel [rad]: -pi + 2 pi (k + 1/2) /
/// sectors over the full turn, else phi_min + (phi_max - phi_min) (k + 1/2) / sectors.
std::vector<double> sector_middles(const Slewing& slewing, int sectors);

/// The stability chart: every pose of `poses` (alpha, beta, u3) at every slew angle of
/// `slews`, the poses slowest. `stop_flag` (may be null) is polled at every row.
/// Precondition: s.vehicle.enabled.
std::vector<StabilityPoint> stability_chart(const Scenario& s, const std::vector<std::array<double, 3>>& poses,
                                            const std::vector<double>& slews,
                                            const volatile bool* stop_flag = nullptr);
/// What one row of a stability or capacity chart takes, with its row of text [bytes].
double stability_row_bytes();

/// One point of a sector's capacity chart: a grid pose at the sector's slew angle.
struct CapacityPoint {
  double phi;                 ///< the sector's slew angle [rad]
  double u3;                  ///< the curve's telescope extension [m]
  double outreach;            ///< horizontal distance from O to the cargo [m]
  double load_capacity;       ///< the load chart's (pose_capacity) [kg]
  double stability_capacity;  ///< at the slew angle (stability_point) [kg]
  double capacity;            ///< the smaller of the two [kg]
  CapacityLimit limit;        ///< the load capacity's (hydraulics, bearing) or stability when that is the smaller (the load's on a tie)
  int limiting_cylinder;      ///< the load capacity's cylinder (0, 1, 2); -1 none
  int tipping_edge;           ///< the stability capacity's edge; -1 none
  std::size_t pose;           ///< index into CapacityChart::load.poses
};
struct CapacityChart {
  LoadChart load;             ///< the load chart of the grid
  std::vector<double> slews;  ///< one per sector, the sector's middle [rad]
  /// Per sector (slews order) and curve (load.u3_values order), the envelope of the
  /// smaller capacity by increasing outreach.
  std::vector<CapacityPoint> points;
};
/// The capacity chart over `grid` and `sectors` equal sectors of the slew's travel (at
/// their middles, sector_middles). Throws as load_chart,
/// InputError("chart", "sectors", ...) below 4 sectors or above kChartMaxBytes, and as
/// require_vehicle.
CapacityChart capacity_chart(const Scenario& s, const ChartGrid& grid, int sectors, const std::string& source,
                             const volatile bool* stop_flag = nullptr);

// design measures: of the crane's load chart, not of a run (docs/STUDIES.md §4.8)

/// The rated capacity at the largest outreach of the chart's grid: of the grid poses
/// that reach farthest, the largest capacity [kg]; NaN for a chart without poses.
double full_outreach_capacity(const LoadChart& chart);
/// The largest holding |p_i| over the chart's grid poses and the three cylinders with the
/// cargo mass `mass` [kg] hanging still, from each pose's affine holding pressures [Pa];
/// NaN for a chart without poses.
double working_range_peak_pressure(const LoadChart& chart, double mass);

}  // namespace jibsim
