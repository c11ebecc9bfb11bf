// sample.cpp - every output of one state: a row of trajectory.csv (ode/sample.hpp).
#include "jibsim/ode/sample.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/loads.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/model/stability.hpp"
#include "model/segments.hpp"
#include "ode/evaluate.hpp"
#include "ode/make_sample.hpp"

namespace jibsim {

namespace {

// the slewing crane's outputs of the state (docs/MODEL.md Part III) but for the loads; NaN
// in the planar model. Returns the world points of the state (S2), null in the planar model
std::optional<WorldPoints> fill_slewing(const Scenario& s, const ValveStates& open, const Evaluation& e,
                                        Sample& out) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out.pa_slew = out.pb_slew = out.qa_slew = out.qb_slew = out.q_relief_slew = kNaN;
  if (!s.slewing.enabled) {
    out.phi = out.psi = out.phi_dot = out.psi_dot = out.phi_ddot = out.psi_ddot = kNaN;
    out.p_slew = out.torque_slew = out.opening_slew = out.flow_slew = out.rope_angle = kNaN;
    out.cargo_world = out.tip_world = {kNaN, kNaN, kNaN};
    out.bearing_axial_force = out.bearing_radial_force = out.bearing_lateral_force = kNaN;
    out.bearing_tilting_moment = out.bearing_lateral_moment = out.bearing_slewing_torque = kNaN;
    return std::nullopt;
  }
  const SlewEvaluation& w = e.slew;
  out.phi = w.phi, out.psi = w.psi;
  out.phi_dot = w.phi_dot, out.psi_dot = w.psi_dot;
  out.phi_ddot = w.phi_ddot, out.psi_ddot = w.psi_ddot;
  if (s.crane.hydraulics.compressible()) {
    // the rotary actuator's chambers (S18)-(S22); p_slew the one the commanded direction
    // pressurises, as a cylinder's p
    out.pa_slew = w.pa, out.pb_slew = w.pb;
    out.qa_slew = w.qa, out.qb_slew = w.qb;
    out.q_relief_slew = w.q_relief;
    out.p_slew = s.slewing.drive.direction == Direction::extend ? w.pa : w.pb;
  } else {
    // the working chamber of (23) referred to the slew angle: T / D
    out.p_slew = working_chamber(s.slewing.drive, w.torque, open[kSlewValve], w.phi_dot).pressure;
  }
  out.torque_slew = w.torque;
  out.opening_slew = w.opening;
  out.flow_slew = w.flow;
  Vec6 q;
  q << e.q, w.phi, w.psi;
  const WorldPoints p = world_points(s.crane, s.slewing, q);
  out.cargo_world = {p.cargo.x(), p.cargo.y(), p.cargo.z()};
  out.tip_world = {p.tip.x(), p.tip.y(), p.tip.z()};
  out.rope_angle = rope_angle(e.q[kNu], w.psi);
  return p;
}

// the whole machine's centre of gravity at rest (T13) at the state's world points `p`;
// NaN without a [vehicle] table
void fill_machine_cg(const Scenario& s, const std::optional<WorldPoints>& p, Sample& out) {
  out.machine_cg_x = out.machine_cg_y = std::numeric_limits<double>::quiet_NaN();
  if (!s.vehicle.enabled || !p) return;
  const Vec2 cg = machine_cg(s.crane, s.slewing, s.vehicle, *p, s.crane.m4);
  out.machine_cg_x = cg.x();
  out.machine_cg_y = cg.y();
}

// the stability against overturning of an instant (docs/MODEL.md Part IV): the margin
// (T10) over the edges of `polygon` (null: the scenario's) and the support reactions
// (T11)-(T12) from the bearing's loads at slew angle phi; NaN without a [vehicle] table
// or without the loads
void fill_stability(const Scenario& s, const std::vector<SupportEdge>* polygon, const BearingLoads* bearing,
                    double phi, Sample& out) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out.stability_margin = out.stability_edge = kNaN;
  out.support_reaction.fill(kNaN);
  if (!s.vehicle.enabled || !bearing) return;
  const Vehicle& v = s.vehicle;
  // the weights' and the bearing's wrenches about G0 (T7)-(T8), once for the margin and the reactions
  const Wrench w = weight_wrench(v, s.slewing, s.crane.g), b = bearing_wrench(v, *bearing, phi);
  const StabilityMargin eta = polygon ? stability_margin(*polygon, w, b) : stability_margin(support_polygon(v), w, b);
  out.stability_margin = eta.margin;
  out.stability_edge = eta.edge;
  // everything acting on the chassis: the weights and the bearing's loads (T11)
  const SupportReactions r = support_reactions(v, {w.force + b.force, w.moment + b.moment});
  for (std::size_t k = 0; k < r.reaction.size(); ++k) out.support_reaction[k] = r.reaction[k];
}

}  // namespace

// every output of one state for known valve states; `energy` holds the integrals of
// the cylinders' EnergyFlows since t = 0 (3 kTerms entries, then the slew drive's for
// the slewing crane), null when not known
Sample make_sample(const Scenario& s, const ValveStates& open, const Openings& opening, double t,
                   const double* y, const double* energy, const std::array<ChamberGeometry, 3>* geo,
                   const std::vector<SupportEdge>* polygon, bool with_loads, bool mechanical_energy) {
  Evaluation e;
  if (s.crane.hydraulics.compressible()) {
    const std::array<ChamberGeometry, 3> own = geo ? *geo : chamber_geometries(s);
    evaluate_compressible(s, own, opening, y, e);
  } else {
    evaluate(s, open, opening, y, e);
  }
  return sample_of(s, open, e, t, y, energy, polygon, with_loads, mechanical_energy);
}

Sample sample_of(const Scenario& s, const ValveStates& open, const Evaluation& e, double t, const double* y,
                 const double* energy, const std::vector<SupportEdge>* polygon, bool with_loads,
                 bool mechanical_energy) {
  const bool compressible = s.crane.hydraulics.compressible();
  Sample out{};
  out.t = t;
  out.alpha = e.q[kAlpha];
  out.beta = e.q[kBeta];
  out.u3 = e.q[kU3];
  out.nu = e.q[kNu];
  out.alpha_dot = e.q_dot[kAlpha];
  out.beta_dot = e.q_dot[kBeta];
  out.u3_dot = e.q_dot[kU3];
  out.nu_dot = e.q_dot[kNu];
  out.alpha_ddot = e.q_ddot[kAlpha];
  out.beta_ddot = e.q_ddot[kBeta];
  out.u3_ddot = e.q_ddot[kU3];
  out.nu_ddot = e.q_ddot[kNu];
  out.u = e.u;
  out.u_dot = e.u_dot;
  out.f = e.force;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = s.crane.cylinders[i];
    if (compressible) {
      // the pressure of the chamber the commanded direction pressurises
      out.p[i] = cyl.direction == Direction::extend ? e.pa[i] : e.pb[i];
      out.pa[i] = e.pa[i], out.pb[i] = e.pb[i];
      out.qa[i] = e.qa[i], out.qb[i] = e.qb[i];
      out.q_relief[i] = e.q_relief[i];
      continue;
    }
    // the paper's equivalents: the working chamber at p taking in A w, the other at tank
    const WorkingChamber w = working_chamber(cyl, e.force[i], open[i], e.u_dot[i]);
    out.p[i] = w.pressure;
    out.pa[i] = w.drive > 0.0 ? w.pressure : 0.0;
    out.pb[i] = w.drive > 0.0 ? 0.0 : w.pressure;
    out.qa[i] = w.drive > 0.0 ? w.flow : 0.0;
    out.qb[i] = w.drive > 0.0 ? 0.0 : w.flow;
    out.q_relief[i] = 0.0;
  }
  out.opening = e.opening;
  out.flow = e.flow;
  // the load-sensing supply (docs/MODEL.md Part V)
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  const bool ls = s.crane.hydraulics.load_sensing();
  out.pump_pressure = ls ? e.pump_pressure : kNone;
  out.pump_flow = ls ? e.pump_flow : kNone;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = s.crane.cylinders[i];
    out.flow_demand[i] = ls ? cyl.qmax * std::abs(metered_opening(e.opening[i], cyl)) : kNone;
    out.flow_granted[i] = ls ? e.q_supply[i] : kNone;
    out.compensator_drop[i] = ls ? e.compensator_drop[i] : kNone;
    out.cb_opening[i] = s.crane.cylinders[i].counterbalance ? e.cb_opening[i] : kNone;
  }
  // the slew valve, the fourth section (§36a)
  const bool ls_slew = ls && s.slewing.enabled;
  const Cylinder& sd = s.slewing.drive;
  out.flow_demand_slew = ls_slew ? sd.qmax * std::abs(metered_opening(e.slew.opening, sd)) : kNone;
  out.flow_granted_slew = ls_slew ? e.slew.q_supply : kNone;
  out.compensator_drop_slew = ls_slew ? e.slew.compensator_drop : kNone;
  const BodyPoints b = body_points(s.crane, e.q);
  out.cargo_x = b.cargo.x();
  out.cargo_y = b.cargo.y();
  out.tip_x = b.tip.x();
  out.tip_y = b.tip.y();
  out.tip_x_command = out.tip_y_command = std::numeric_limits<double>::quiet_NaN();
  if (s.control.law == ControlLaw::tip) {
    const PathState commanded = path_at(s.control.path, t);
    out.tip_x_command = commanded.position.x();
    out.tip_y_command = commanded.position.y();
  }
  out.work = y[8];
  out.energy_supplied = out.energy_dissipated = std::numeric_limits<double>::quiet_NaN();
  if (energy) {
    std::array<EnergyFlows, 3> cylinders;
    for (int i = 0; i < 3; ++i) cylinders[i] = EnergyFlows::from_array(energy + i * EnergyFlows::kTerms);
    EnergyFlows sum = total(cylinders);
    // the slewing crane's fourth drive, then the load-sensing pump line, follow the
    // cylinders' (energy_blocks of kTerms entries)
    for (int k = 3; k < energy_blocks(state_size(s)); ++k)
      sum += EnergyFlows::from_array(energy + k * EnergyFlows::kTerms);
    out.energy_supplied = sum.input();
    out.energy_dissipated = sum.dissipated();
  }
  fill_machine_cg(s, fill_slewing(s, open, e, out), out);
  fill_stability(s, polygon, nullptr, kNone, out);
  if (!with_loads) {
    // a light sample: the caller needs states, forces and pressures only
    constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
    out.reaction_O_x = out.reaction_O_y = out.reaction_E_x = out.reaction_E_y = kNotComputed;
    out.rope_tension = out.energy = kNotComputed;
    out.bearing_axial_force = out.bearing_radial_force = out.bearing_lateral_force = kNotComputed;
    out.bearing_tilting_moment = out.bearing_lateral_moment = out.bearing_slewing_torque = kNotComputed;
    return out;
  }
  // the linkage angles of the evaluation: the loads without solving the linkage again
  const JointLoads loads = joint_loads(s.crane, e.q, e.q_dot, e.q_ddot, e.force, e.k2);
  out.reaction_O_x = loads.reaction_O.x();
  out.reaction_O_y = loads.reaction_O.y();
  out.reaction_E_x = loads.reaction_E.x();
  out.reaction_E_y = loads.reaction_E.y();
  out.rope_tension = loads.rope_tension;
  out.energy = mechanical_energy ? 0.5 * e.q_dot.dot(e.terms.M * e.q_dot) + potential_energy(s.crane, e.q)
                                 : std::numeric_limits<double>::quiet_NaN();
  if (!s.slewing.enabled) return out;
  // the slewing crane: the rope's tension and the bearing's loads from the world
  // accelerations (S17), (S10)-(S12); the joint reactions stay those of §4 (docs/MODEL.md §26)
  const Vec6 q = slewing_coordinates(y), q_dot = slewing_rates(y);
  Vec6 q_ddot;
  q_ddot << e.q_ddot, e.slew.phi_ddot, e.slew.psi_ddot;
  out.rope_tension = slewing_rope_tension(s.crane, s.slewing, q, q_dot, q_ddot);
  const BearingLoads bearing = bearing_loads(s.crane, s.slewing, q, q_dot, q_ddot);
  out.bearing_axial_force = bearing.axial_force;
  out.bearing_radial_force = bearing.radial_force;
  out.bearing_lateral_force = bearing.lateral_force;
  out.bearing_tilting_moment = bearing.tilting_moment;
  out.bearing_lateral_moment = bearing.lateral_moment;
  out.bearing_slewing_torque = bearing.slewing_torque;
  fill_stability(s, polygon, &bearing, e.slew.phi, out);
  if (mechanical_energy) {
    // (S3) + (S4) of the six coordinates
    out.energy = slewing_kinetic_energy(s.crane, s.slewing, q, q_dot) + slewing_potential_energy(s.crane, s.slewing, q);
  }
  return out;
}


Sample evaluate_sample(const Scenario& s, double t, const double* y) {
  return make_sample(s, segment_at(s, t).open, scheduled_openings(s, t), t, y, nullptr);
}

}  // namespace jibsim
