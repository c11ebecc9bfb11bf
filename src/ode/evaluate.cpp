// evaluate.cpp - the right-hand side of the crane's equations of motion.
#include "ode/evaluate.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "util/dual.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "model/mechanics_generic.hpp"
#include "model/slewing_generic.hpp"

namespace jibsim {

Mat4 relative_to_absolute() {
  Mat4 T = Mat4::Identity();
  T(kBeta, 0) = 1.0;  // beta = alpha + gamma
  return T;
}

namespace {

// the products with T of q = T z written out, for the planar four coordinates and the
// slewing crane's six (z = (alpha, gamma, u3, nu[, phi, psi])): T is the identity with a
// 1 at (beta, alpha), so T^T A T adds column beta to column alpha, then row beta to row
// alpha
template <int N>
Eigen::Matrix<double, N, N> relative_matrix_of(Eigen::Matrix<double, N, N> R) {
  R.col(kAlpha) += R.col(kBeta);
  R.row(kAlpha) += R.row(kBeta);
  return R;
}
// T^T v: the generalized force along alpha gains the one along beta
template <int N>
Eigen::Matrix<double, N, 1> relative_force_of(Eigen::Matrix<double, N, 1> v) {
  v[kAlpha] += v[kBeta];
  return v;
}
// T z: beta = alpha + gamma
template <int N>
Eigen::Matrix<double, N, 1> absolute_of_n(Eigen::Matrix<double, N, 1> z) {
  z[kBeta] += z[kAlpha];
  return z;
}
// the closed cylinders' holding forces from the multipliers lambda_k = (Mz z_ddot -
// rhs)_k = F_k dU_k/dz_k, and the cylinders' power sum F_k U_k_dot; the hydraulic
// states of the compressible model zero
template <class Residual>
void holding_forces_and_power(const ValveStates& open, const Residual& residual, Evaluation& e) {
  e.power = 0.0;
  e.pa = e.pb = e.qa = e.qb = e.q_relief = {0.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    if (!open[k]) e.force[k] = residual[k] / e.lever[k];
    e.power += e.force[k] * e.u_dot[k];
  }
}

Mat4 relative_matrix(const Mat4& A) { return relative_matrix_of<4>(A); }
Vec4 relative_force(const Vec4& v) { return relative_force_of<4>(v); }
Vec4 absolute_of(const Vec4& z) { return absolute_of_n<4>(z); }

// the mass matrix in z with the held coordinates replaced by identity rows and
// columns, so that one fixed-size factorisation serves every valve pattern
Mat4 masked(const Mat4& Mz, const ValveStates& open) {
  Mat4 A = Mz;
  for (int k = 0; k < 3; ++k) {
    if (open[k]) continue;
    A.row(k).setZero();
    A.col(k).setZero();
    A(k, k) = 1.0;
  }
  return A;
}

// the state, the mechanics terms, the cylinder lengths and lever arms, and the
// rates z_dot = (alpha_dot, gamma_dot, u3_dot): shared by both hydraulics models
void mechanics_and_kinematics(const Crane& c, const double* y, Evaluation& e, double (&z_dot)[3]) {
  e.q = Vec4(y[0], y[1], y[2], y[3]);
  e.q_dot = Vec4(y[4], y[5], y[6], y[7]);
  mechanics_terms(c, e.q, e.q_dot, e.terms);
  // U1(alpha), U2(gamma), U3 = u3
  const double gamma = e.q[kBeta] - e.q[kAlpha];
  e.k1 = cylinder1_kinematics(c.linkage, e.q[kAlpha]);
  e.k2 = cylinder2_kinematics(c.linkage, gamma);
  e.lever = {e.k1.dU1_dalpha, e.k2.dU2_dgamma, 1.0};
  e.u = {e.k1.U1, e.k2.U2, e.q[kU3]};
  z_dot[0] = e.q_dot[kAlpha];
  z_dot[1] = e.q_dot[kBeta] - e.q_dot[kAlpha];
  z_dot[2] = e.q_dot[kU3];
}

}  // namespace

Openings scheduled_openings(const Scenario& s, double t) {
  const Crane& c = s.crane;
  return {c.cylinders[0].spool.opening(t), c.cylinders[1].spool.opening(t), c.cylinders[2].spool.opening(t),
          s.slewing.enabled ? s.slewing.drive.spool.opening(t) : 0.0};
}

Vec6 slewing_coordinates(const double* y) {
  Vec6 q;
  q << y[0], y[1], y[2], y[3], y[kSlewStates], y[kSlewStates + 1];
  return q;
}

Vec6 slewing_rates(const double* y) {
  Vec6 v;
  v << y[4], y[5], y[6], y[7], y[kSlewStates + 2], y[kSlewStates + 3];
  return v;
}

namespace {

Mat6 relative_matrix6(const Mat6& A) { return relative_matrix_of<6>(A); }
Vec6 relative_force6(const Vec6& v) { return relative_force_of<6>(v); }
Vec6 absolute_of6(const Vec6& z) { return absolute_of_n<6>(z); }

// the held coordinates of z: the cylinders' whose valves are closed, and phi when the
// slew valve is shut
std::array<bool, 6> held_slewing(const ValveStates& open) {
  return {!open[0], !open[1], !open[2], false, !open[kSlewValve], false};
}
Mat6 masked(const Mat6& Mz, const std::array<bool, 6>& held) {
  Mat6 A = Mz;
  for (int k = 0; k < 6; ++k) {
    if (!held[k]) continue;
    A.row(k).setZero();
    A.col(k).setZero();
    A(k, k) = 1.0;
  }
  return A;
}

// M, h, G of (S6)-(S8) at q, q_dot, their block over (alpha, beta, u3, nu) in e.terms
SlewingTerms slewing_mechanics(const Scenario& s, const Vec6& q, const Vec6& q_dot, Evaluation& e) {
  SlewingTerms st;
  slewing_terms(s.crane, s.slewing, q, q_dot, st);
  e.terms.M = st.M.topLeftCorner<4, 4>();
  e.terms.h = st.h.head<4>();
  e.terms.G = st.G.head<4>();
  return st;
}

// (S6)-(S9) with the three cylinders' forces by virtual work (their lever arms do not
// depend on phi or psi) and the slew drive's torque (23) on phi; a shut valve holds
// its coordinate, with the multiplier as the holding force or torque (docs/MODEL.md §26)
void evaluate_slewing(const Scenario& s, const ValveStates& open, const Openings& opening, const double* y,
                      Evaluation& e, double (&z_dot)[3]) {
  const Crane& c = s.crane;
  const Vec6 q = slewing_coordinates(y), q_dot = slewing_rates(y);
  const SlewingTerms st = slewing_mechanics(s, q, q_dot, e);

  Vec6 Qz = Vec6::Zero();
  for (int i = 0; i < 3; ++i) {
    e.u_dot[i] = e.lever[i] * z_dot[i];
    e.opening[i] = opening[i];
    e.force[i] = e.dforce_dspeed[i] = e.flow[i] = 0.0;
    if (!open[i]) continue;
    const CylinderForce f = open_cylinder_force(c.cylinders[i], c.hydraulics, e.opening[i], open[i], e.u_dot[i]);
    e.force[i] = f.force;
    e.dforce_dspeed[i] = f.dforce_dspeed;
    e.flow[i] = f.flow;
    Qz[i] = f.force * e.lever[i];
  }
  SlewEvaluation& w = e.slew;
  w.phi = q[kPhi], w.psi = q[kPsi];
  w.phi_dot = q_dot[kPhi], w.psi_dot = q_dot[kPsi];
  w.opening = opening[kSlewValve];
  w.torque = w.flow = w.dtorque_dspeed = 0.0;
  if (open[kSlewValve]) {
    // the slew drive: (23) with the displacement for the area, phi_dot for the rod speed
    const CylinderForce f = open_cylinder_force(s.slewing.drive, c.hydraulics, w.opening, open[kSlewValve], w.phi_dot);
    w.torque = f.force;
    w.dtorque_dspeed = f.dforce_dspeed;
    w.flow = f.flow;
    Qz[kPhi] = f.force;
  }

  const std::array<bool, 6> held = held_slewing(open);
  const Mat6 Mz = relative_matrix6(st.M);
  const Vec6 rhs = Qz - relative_force6(st.h + st.G);
  Vec6 rhs_free = rhs;
  for (int k = 0; k < 6; ++k)
    if (held[k]) rhs_free[k] = 0.0;
  w.mass_z.compute(masked(Mz, held));
  const Vec6 z_ddot = w.mass_z.solve(rhs_free);
  const Vec6 q_ddot = absolute_of6(z_ddot);
  e.q_ddot = q_ddot.head<4>();
  w.phi_ddot = q_ddot[kPhi];
  w.psi_ddot = q_ddot[kPsi];

  // holding forces and torque from the multipliers, as in the planar model
  const Vec6 residual = Mz * z_ddot - rhs;
  holding_forces_and_power(open, residual, e);
  if (!open[kSlewValve]) w.torque = residual[kPhi];
  e.power += w.torque * w.phi_dot;
}

}  // namespace

void evaluate(const Scenario& s, const ValveStates& open, double t, const double* y,
              Evaluation& e) {
  evaluate(s, open, scheduled_openings(s, t), y, e);
}

void evaluate(const Scenario& s, const ValveStates& open, const Openings& opening,
              const double* y, Evaluation& e) {
  const Crane& c = s.crane;
  double z_dot[3];
  mechanics_and_kinematics(c, y, e, z_dot);
  if (s.slewing.enabled) {
    evaluate_slewing(s, open, opening, y, e, z_dot);
    return;
  }
  e.slew = SlewEvaluation{};

  // forces of the open cylinders, (23), as generalized forces in z by virtual work
  Vec4 Qz = Vec4::Zero();
  for (int i = 0; i < 3; ++i) {
    e.u_dot[i] = e.lever[i] * z_dot[i];
    e.opening[i] = opening[i];
    if (open[i]) {
      const CylinderForce f =
          open_cylinder_force(c.cylinders[i], c.hydraulics, e.opening[i], open[i], e.u_dot[i]);
      e.force[i] = f.force;
      e.dforce_dspeed[i] = f.dforce_dspeed;
      e.flow[i] = f.flow;
      Qz[i] = f.force * e.lever[i];
    } else {
      e.force[i] = 0.0;
      e.dforce_dspeed[i] = 0.0;
      e.flow[i] = 0.0;
    }
  }

  // (4) in z: T^T M T z_ddot = T^T (Q - h - G) + multipliers on the held coordinates
  const Mat4 Mz = relative_matrix(e.terms.M);
  Vec4 rhs = Qz - relative_force(e.terms.h + e.terms.G);
  Vec4 rhs_free = rhs;
  for (int k = 0; k < 3; ++k)
    if (!open[k]) rhs_free[k] = 0.0;
  e.mass_z.compute(masked(Mz, open));
  const Vec4 z_ddot = e.mass_z.solve(rhs_free);
  e.q_ddot = absolute_of(z_ddot);

  // holding forces from the multipliers: lambda_k = (Mz z_ddot - rhs)_k = F_k dU_k/dz_k
  const Vec4 residual = Mz * z_ddot - rhs;
  holding_forces_and_power(open, residual, e);
}

std::array<ChamberGeometry, 3> chamber_geometries(const Scenario& s) {
  const Crane& c = s.crane;
  const InitialState& x = s.initial;
  const double u0[3] = {cylinder1_kinematics(c.linkage, x.alpha).U1,
                        cylinder2_kinematics(c.linkage, x.beta - x.alpha).U2, x.u3};
  std::array<ChamberGeometry, 3> geo{};
  for (int i = 0; i < 3; ++i) geo[i] = chamber_geometry(c.cylinders[i], u0[i]);
  return geo;
}

void evaluate_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo, double t,
                           const double* y, Evaluation& e) {
  evaluate_compressible(s, geo, scheduled_openings(s, t), y, e);
}

std::span<const SectionState> valve_bank(const Scenario& s, const Evaluation& e, std::array<SectionState, 4>& out) {
  for (int i = 0; i < 3; ++i) out[i] = {&s.crane.cylinders[i], e.opening[i], e.pa[i], e.pb[i]};
  if (!s.slewing.enabled) return std::span<const SectionState>(out.data(), 3);
  out[3] = {&s.slewing.drive, e.slew.opening, e.slew.pa, e.slew.pb};
  return out;
}

namespace {

// (33.1)-(35.1): the pump, the main relief and the pump line's pressure rate, with the
// line's power flows (§36)
void pump_line(const Hydraulics& hyd, Evaluation& e) {
  const double pp = e.pump_pressure, pt = hyd.tank_pressure;
  e.pump_flow = pump_flow(hyd, pp, e.load_pressure).flow;
  e.pump_relief = main_relief_flow(hyd, pp);
  // the three cylinders' sections and the slew's (0 in the planar model)
  const double drawn = e.q_supply[0] + e.q_supply[1] + e.q_supply[2] + e.slew.q_supply;
  const double k = mixture_bulk_modulus(hyd, pp);
  e.pump_pressure_dot = k / hyd.pump_volume * (e.pump_flow - drawn - e.pump_relief);
  EnergyFlows& w = e.pump_line;
  w = EnergyFlows{};
  w.supply = pp * (e.pump_flow - drawn);
  w.tank = pt * e.pump_relief;
  w.relief = (pp - pt) * e.pump_relief;
  w.compression = pp * hyd.pump_volume / k * e.pump_pressure_dot;
}

// the slew drive's spool with its lag and its chambers' pressures (S23), which the load
// signal (32.2) reads before the drive's flows
void slew_valve_states(const Scenario& s, const Openings& commanded, const double* y, SlewEvaluation& w) {
  const double* sh = y + kSlewChambers;
  const double tau = s.slewing.drive.spool_time_constant;
  w.opening = tau > 0.0 ? sh[2] : commanded[kSlewValve];
  w.hyd_dot[2] = tau > 0.0 ? (commanded[kSlewValve] - sh[2]) / tau : 0.0;
  w.pa = sh[0], w.pb = sh[1];
}

// the slewing crane on the compressible model: (S6)-(S9) with the cylinders' generalized
// forces Qz and the slew drive a rotary actuator with two chambers of constant volume,
// (S18)-(S22) by chamber_state with rotary_geometry, its P edges fed by `supply` on the
// load-sensing supply (§36a); every coordinate free
void compressible_slewing(const Scenario& s, const double* y, const Vec4& Qz4, const SectionSupply* supply,
                          Evaluation& e) {
  const Crane& c = s.crane;
  const Cylinder& drive = s.slewing.drive;
  const Vec6 q = slewing_coordinates(y), q_dot = slewing_rates(y);
  const SlewingTerms st = slewing_mechanics(s, q, q_dot, e);

  // the slew's chambers' flows and torque (S18)-(S22) at the states slew_valve_states read
  SlewEvaluation& w = e.slew;
  w.phi = q[kPhi], w.psi = q[kPsi];
  w.phi_dot = q_dot[kPhi], w.psi_dot = q_dot[kPsi];
  const ChamberState ch = chamber_state(drive, c.hydraulics, rotary_geometry(drive), w.opening, w.phi, w.phi_dot,
                                        w.pa, w.pb, supply);
  w.torque = ch.force;
  w.dtorque_dspeed = 0.0;
  w.qa = ch.qa, w.qb = ch.qb, w.q_relief = ch.q_relief;
  w.q_supply = ch.q_supply, w.compensator_drop = ch.compensator_drop;
  w.flows = ch.power;
  w.flow = drive.direction == Direction::extend ? ch.qa : ch.qb;
  w.hyd_dot[0] = ch.pa_dot, w.hyd_dot[1] = ch.pb_dot;
  e.power += ch.force * w.phi_dot;

  // (S6) in z with every coordinate free
  Vec6 Qz = Vec6::Zero();
  Qz.head<4>() = Qz4;
  Qz[kPhi] = w.torque;
  const Vec6 rhs = Qz - relative_force6(st.h + st.G);
  w.mass_z.compute(relative_matrix6(st.M));
  const Vec6 q_ddot = absolute_of6(w.mass_z.solve(rhs));
  e.q_ddot = q_ddot.head<4>();
  w.phi_ddot = q_ddot[kPhi];
  w.psi_ddot = q_ddot[kPsi];
}

}  // namespace

void evaluate_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo,
                           const Openings& commanded_opening, const double* y, Evaluation& e) {
  const Crane& c = s.crane;
  double z_dot[3];
  mechanics_and_kinematics(c, y, e, z_dot);
  const bool slewing = s.slewing.enabled;
  const double* hyd = y + (slewing ? kSlewCylinderHydraulics : kStateSize);

  // every cylinder pushes with its chamber pressures; the spool follows its schedule
  // with a first-order lag when it has a time constant
  Vec4 Qz = Vec4::Zero();
  e.power = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = c.cylinders[i];
    const double commanded = commanded_opening[i];
    const double tau = cyl.spool_time_constant;
    e.opening[i] = tau > 0.0 ? hyd[6 + i] : commanded;
    e.hyd_dot[6 + i] = tau > 0.0 ? (commanded - hyd[6 + i]) / tau : 0.0;
    e.u_dot[i] = e.lever[i] * z_dot[i];
    e.pa[i] = hyd[2 * i];
    e.pb[i] = hyd[2 * i + 1];
  }
  if (slewing) slew_valve_states(s, commanded_opening, y, e.slew);
  // the load-sensing supply: the pump line's pressure and the highest load (32.2) over the
  // sections, the slew's the fourth on the slewing crane (§36a)
  const bool ls = c.hydraulics.load_sensing();
  SectionSupply supply{};
  if (ls) {
    std::array<SectionState, 4> bank;
    const HighestLoad load = highest_load(c.hydraulics, valve_bank(s, e, bank));
    supply = {y[pump_state(state_size(s))], load.pressure};
    e.pump_pressure = supply.pump_pressure;
    e.load_pressure = load.pressure;
    e.load_section = load.section;
  }
  for (int i = 0; i < 3; ++i) {
    const Cylinder& cyl = c.cylinders[i];
    const ChamberState ch = chamber_state(cyl, c.hydraulics, geo[i], e.opening[i], e.u[i], e.u_dot[i],
                                          e.pa[i], e.pb[i], ls ? &supply : nullptr);
    e.force[i] = ch.force;
    e.dforce_dspeed[i] = 0.0;
    e.qa[i] = ch.qa;
    e.qb[i] = ch.qb;
    e.q_relief[i] = ch.q_relief;
    e.flows[i] = ch.power;
    e.flow[i] = cyl.direction == Direction::extend ? ch.qa : ch.qb;
    e.hyd_dot[2 * i] = ch.pa_dot;
    e.hyd_dot[2 * i + 1] = ch.pb_dot;
    Qz[i] = ch.force * e.lever[i];
    e.power += ch.force * e.u_dot[i];
    e.q_supply[i] = ch.q_supply;
    e.compensator_drop[i] = ch.compensator_drop;
    e.cb_opening[i] = ch.cb_opening;
  }
  if (slewing) compressible_slewing(s, y, Qz, ls ? &supply : nullptr, e);
  if (ls) pump_line(c.hydraulics, e);
  if (slewing) return;

  // (4) in z with every coordinate free
  const Mat4 Mz = relative_matrix(e.terms.M);
  const Vec4 rhs = Qz - relative_force(e.terms.h + e.terms.G);
  e.mass_z.compute(Mz);
  e.q_ddot = absolute_of(e.mass_z.solve(rhs));
}

std::array<double, kHydraulicStates> initial_hydraulic_states(
    const Scenario& s, const std::array<ChamberGeometry, 3>& geo, const double* y_mech) {
  // holding forces of the start state with every valve closed (the multipliers)
  Evaluation e;
  evaluate(s, ValveStates{0, 0, 0}, 0.0, y_mech, e);
  std::array<double, kHydraulicStates> h{};
  for (int i = 0; i < 3; ++i) {
    const ChamberPressures p = holding_pressures(s.crane.hydraulics, geo[i], e.force[i]);
    h[2 * i] = p.pa;
    h[2 * i + 1] = p.pb;
    h[6 + i] = s.crane.cylinders[i].spool.opening(0.0);
  }
  return h;
}

std::array<double, 3> initial_slew_states(const Scenario& s, const double* y_mech) {
  // the closed-valve holding torque of the start state, held by the trapped chambers
  Evaluation e;
  evaluate(s, ValveStates{0, 0, 0}, 0.0, y_mech, e);
  const ChamberPressures p = holding_pressures(s.crane.hydraulics, rotary_geometry(s.slewing.drive), e.slew.torque);
  return {p.pa, p.pb, s.slewing.drive.spool.opening(0.0)};
}

namespace {

// z = Tinv q: gamma = beta - alpha
Mat4 absolute_to_relative() {
  Mat4 Tinv = Mat4::Identity();
  Tinv(1, 0) = -1.0;
  return Tinv;
}

// how cylinder k's length, rod speed and lever arm change along the mechanical state j
// (0-3: q, 4-7: q_dot), through z = Tinv q and U_dot = lever(z_k) z_dot_k
struct CylinderChain {
  double du;      ///< dU_k/dy_j
  double du_dot;  ///< dU_dot_k/dy_j
  double dlever;  ///< d(dU_k/dz_k)/dy_j
};
// every cylinder's chain along every mechanical state, for one evaluation
struct CylinderChains {
  CylinderChain of[3][8];
  explicit CylinderChains(const Evaluation& e) {
    const Mat4 Tinv = absolute_to_relative();
    const Vec4 z_dot = Tinv * e.q_dot;
    const double lever_slope[3] = {e.k1.d2U1_dalpha2, e.k2.d2U2_dgamma2, 0.0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) {
        const double dz = Tinv(k, j);  // dz_k / dq_j, and dz_dot_k / dq_dot_j
        of[k][j] = {e.lever[k] * dz, lever_slope[k] * z_dot[k] * dz, lever_slope[k] * dz};
        of[k][4 + j] = {0.0, e.lever[k] * dz, 0.0};
      }
  }
};

// rows 0-8 of an N x N Jacobian (q_dot, q_ddot, power), the other rows zeroed, from the
// derivatives dF[k][j] of the cylinder forces along every state j. M, h, G depend on
// the 8 mechanical states only: their exact partials come from dual numbers. The held
// coordinates of `open` (none in the compressible model) keep their identity rows.
template <int N>
void mechanics_rows(const Crane& c, const ValveStates& open, const Evaluation& e,
                    const CylinderChains& chains, const double (&dF)[3][N], double (&J)[N][N]) {
  using D = Dual<8>;
  // exact partials of M, h, G along the 8 mechanical states by dual numbers
  D q[4], qd[4], Md[4][4], hd[4], Gd[4];
  for (int i = 0; i < 4; ++i) {
    q[i] = D::seed(e.q[i], i);
    qd[i] = D::seed(e.q_dot[i], 4 + i);
  }
  mechanics_terms_generic(c, q, qd, Md, hd, Gd);

  // the evaluation's factorisation of masked(Mz, open)
  const Eigen::LDLT<Mat4>& A = e.mass_z;
  const Vec4 z_ddot = absolute_to_relative() * e.q_ddot;

  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) J[i][j] = 0.0;
  for (int i = 0; i < 4; ++i) J[i][4 + i] = 1.0;  // d(q)/dt = q_dot

  for (int j = 0; j < N; ++j) {
    const bool mechanical = j < 8;
    // derivative of the cylinders' generalized forces F_k lever_k and of their power
    Vec4 dQz = Vec4::Zero();
    double dpower = 0.0;
    for (int k = 0; k < 3; ++k) {
      const CylinderChain ch = mechanical ? chains.of[k][j] : CylinderChain{};
      dQz[k] = dF[k][j] * e.lever[k] + e.force[k] * ch.dlever;
      dpower += dF[k][j] * e.u_dot[k];
      dpower += e.force[k] * ch.du_dot;
    }
    J[8][j] = dpower;
    if (!mechanical && (dQz.array() == 0.0).all()) continue;
    // implicit differentiation of A z_ddot = r: A dz_ddot = dr - dA z_ddot
    Vec4 rhs = dQz;
    if (mechanical) {
      Mat4 dM;
      Vec4 dhG;
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) dM(a, b) = Md[a][b].d[j];
        dhG[a] = hd[a].d[j] + Gd[a].d[j];
      }
      rhs = dQz - relative_force(dhG) - relative_matrix(dM) * z_ddot;
    }
    for (int k = 0; k < 3; ++k)
      if (!open[k]) rhs[k] = 0.0;
    const Vec4 dq_ddot = absolute_of(A.solve(rhs));
    for (int i = 0; i < 4; ++i) J[4 + i][j] = dq_ddot[i];
  }
}

// d(out)/dy_j of one chamber output along the mechanical state j, through U and U_dot
double along(const ChamberSensitivity& s, const CylinderChain& ch) {
  return s.u * ch.du + s.u_dot * ch.du_dot;
}

// the rows of the three cylinders' pressure rates, their hydraulic states from `at` on
// (pA1, pB1, ..., then the spools): along the mechanical states through U and U_dot, the
// own chambers and (with a lag) the own spool directly; a lagged spool's rate
// (o_cmd - o) / tau
template <int N>
void cylinder_pressure_rows(const Crane& c, const std::array<ChamberPartials, 3>& cp, const CylinderChains& chains,
                            int at, double (&J)[N][N]) {
  for (int k = 0; k < 3; ++k) {
    const int ia = at + 2 * k, ib = ia + 1, io = at + 6 + k;
    const bool lagged = c.cylinders[k].spool_time_constant > 0.0;
    const ChamberSensitivity* rows[2] = {&cp[k].pa_dot, &cp[k].pb_dot};
    for (int r = 0; r < 2; ++r) {
      const ChamberSensitivity& d = *rows[r];
      double* Jr = J[ia + r];
      for (int j = 0; j < 8; ++j) Jr[j] = along(d, chains.of[k][j]);
      Jr[ia] = d.pa;
      Jr[ib] = d.pb;
      if (lagged) Jr[io] = d.opening;
    }
    if (lagged) J[io][io] = -1.0 / c.cylinders[k].spool_time_constant;
  }
}

// one section's place in a Jacobian on the load-sensing supply: the partials of its
// chamber outputs, the states of its chambers and lagged spool (-1 without a lag), and
// the mechanical states its length and speed move with
struct MechanicalSlope {
  int state;
  double du, du_dot;  ///< dU/dy, dU_dot/dy along that state
};
struct SectionRows {
  const ChamberPartials* cp = nullptr;
  int ia = 0, ib = 0, io = -1;
  std::array<MechanicalSlope, 8> along{};
  int n_along = 0;
};

// cylinder k's section: its hydraulic states from `at` on, U and U_dot along the 8
// mechanical states through its chain
SectionRows cylinder_section_rows(const ChamberPartials& cp, const CylinderChains& chains, int k, int at,
                                  bool lagged) {
  SectionRows r{&cp, at + 2 * k, at + 2 * k + 1, lagged ? at + 6 + k : -1, {}, 8};
  for (int j = 0; j < 8; ++j) r.along[j] = {j, chains.of[k][j].du, chains.of[k][j].du_dot};
  return r;
}

// the load-sensing supply's entries of an N x N Jacobian whose chamber rows the drives
// have filled: p_LS (32.2) moves with the states of the section that sets it, every P
// edge sees p_P (state `pump`) and p_LS, and the row of (35.1); `bank` and `rows` the
// same sections in the same order (the slew's the fourth on the slewing crane, §36a)
template <int N>
void load_sensing_rows(const Hydraulics& h, const Evaluation& e, std::span<const SectionState> bank,
                       std::span<const SectionRows> rows, int pump, double (&J)[N][N]) {
  const int m = e.load_section;
  double dls[N] = {};
  if (m >= 0) {
    const SectionState& x = bank[m];
    const LoadSignal sig = load_signal(*x.valve, h, x.opening, x.pa, x.pb);
    dls[rows[m].ia] = sig.d_pa;
    dls[rows[m].ib] = sig.d_pb;
    if (rows[m].io >= 0) dls[rows[m].io] = sig.d_opening;
  }
  for (const SectionRows& sec : rows) {
    const ChamberSensitivity* rates[2] = {&sec.cp->pa_dot, &sec.cp->pb_dot};
    for (int r = 0; r < 2; ++r) {
      double* Jr = J[sec.ia + r];
      Jr[pump] = rates[r]->p_pump;
      for (int j = 0; j < N; ++j) Jr[j] += rates[r]->p_ls * dls[j];
    }
  }
  // (35.1): dp_P/dt = K(p_P) / V_P (Q_P(p_P, p_LS) - sum q_k - Q_R(p_P))
  double dk, dr;
  const double kp = mixture_bulk_modulus(h, e.pump_pressure, &dk) / h.pump_volume;
  const PumpFlow pf = pump_flow(h, e.pump_pressure, e.load_pressure);
  main_relief_flow(h, e.pump_pressure, &dr);
  double* Jp = J[pump];
  double along_ls = pf.d_ls;  // d(net flow into the line)/dp_LS
  double d_pump = pf.d_pump - dr;
  for (const SectionRows& sec : rows) {
    const ChamberSensitivity& q = sec.cp->q_supply;
    for (int a = 0; a < sec.n_along; ++a) {
      const MechanicalSlope& g = sec.along[a];
      Jp[g.state] -= kp * (q.u * g.du + q.u_dot * g.du_dot);
    }
    Jp[sec.ia] -= kp * q.pa;
    Jp[sec.ib] -= kp * q.pb;
    if (sec.io >= 0) Jp[sec.io] -= kp * q.opening;
    along_ls -= q.p_ls;
    d_pump -= q.p_pump;
  }
  for (int j = 0; j < N; ++j) Jp[j] += kp * along_ls * dls[j];
  Jp[pump] = kp * d_pump + dk / (kp * h.pump_volume) * e.pump_pressure_dot;
}

// the state of each of the slewing crane's 12 mechanical duals: q (alpha, beta, u3, nu,
// phi, psi), then their rates
constexpr int kSlewDualState[12] = {0, 1, 2, 3, kSlewStates, kSlewStates + 1, 4, 5, 6, 7, kSlewStates + 2,
                                    kSlewStates + 3};
// M, h, G of the six coordinates at the state of `e` on dual numbers seeded along the 12
// mechanical states in the order of kSlewDualState: their exact partials
struct SlewingDualTerms {
  Dual<12> M[6][6], h[6], G[6];
};
void slewing_dual_terms(const Scenario& s, const Evaluation& e, SlewingDualTerms& out) {
  using D = Dual<12>;
  const SlewEvaluation& w = e.slew;
  const double qv[6] = {e.q[0], e.q[1], e.q[2], e.q[3], w.phi, w.psi};
  const double qdv[6] = {e.q_dot[0], e.q_dot[1], e.q_dot[2], e.q_dot[3], w.phi_dot, w.psi_dot};
  D q[6], qd[6];
  for (int i = 0; i < 6; ++i) {
    q[i] = D::seed(qv[i], i);
    qd[i] = D::seed(qdv[i], 6 + i);
  }
  slewing_terms_generic(s.crane, s.slewing, q, qd, out.M, out.h, out.G);
}

// a slewing crane's Jacobian zeroed but for the rows d(q)/dt = q_dot of the six
// coordinates; the relative accelerations z_ddot of the evaluation `e`
template <int N>
Vec6 slewing_jacobian_start(const Evaluation& e, double (&J)[N][N]) {
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) J[i][j] = 0.0;
  for (int i = 0; i < 4; ++i) J[i][4 + i] = 1.0;
  J[kSlewStates][kSlewStates + 2] = 1.0;
  J[kSlewStates + 1][kSlewStates + 3] = 1.0;
  Vec6 z_ddot;
  z_ddot << e.q_ddot, e.slew.phi_ddot, e.slew.psi_ddot;
  z_ddot[kBeta] -= z_ddot[kAlpha];
  return z_ddot;
}

}  // namespace

void rhs_jacobian(const Scenario& s, const ValveStates& open, const Evaluation& e,
                  double (&J)[9][9]) {
  // an open cylinder's force (23) depends on its rod speed only; a held one's is a
  // multiplier, whose rows the mechanics replace
  const CylinderChains chains(e);
  double dF[3][kStateSize] = {};
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 8; ++j)
      if (open[k]) dF[k][j] = e.dforce_dspeed[k] * chains.of[k][j].du_dot;
  mechanics_rows(s.crane, open, e, chains, dF, J);
}

void rhs_jacobian_slewing(const Scenario& s, const ValveStates& open, const Evaluation& e,
                          double (&J)[kSlewingStateSize][kSlewingStateSize]) {
  constexpr int kPhiDot = kSlewStates + 2;
  const SlewEvaluation& w = e.slew;
  SlewingDualTerms duals;
  slewing_dual_terms(s, e, duals);

  const CylinderChains chains(e);
  const std::array<bool, 6> held = held_slewing(open);
  const Vec6 z_ddot = slewing_jacobian_start(e, J);

  for (int m = 0; m < 12; ++m) {
    const int j = kSlewDualState[m];
    const bool planar = j < 8;
    // the drives' generalized forces and power along state j: the cylinders through
    // their chains (an open one's force (23) by its rod speed), the slew's by phi_dot
    Vec6 dQz = Vec6::Zero();
    double dpower = 0.0;
    for (int k = 0; k < 3; ++k) {
      const CylinderChain ch = planar ? chains.of[k][j] : CylinderChain{};
      const double dF = open[k] ? e.dforce_dspeed[k] * ch.du_dot : 0.0;
      dQz[k] = dF * e.lever[k] + e.force[k] * ch.dlever;
      dpower += dF * e.u_dot[k] + e.force[k] * ch.du_dot;
    }
    if (j == kPhiDot) {
      const double dT = open[kSlewValve] ? w.dtorque_dspeed : 0.0;
      dQz[kPhi] = dT;
      dpower += dT * w.phi_dot + w.torque;
    }
    J[kStateSize - 1][j] = dpower;
    // implicit differentiation of A z_ddot = r: A dz_ddot = dr - dA z_ddot
    Mat6 dM;
    Vec6 dhG;
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) dM(a, b) = duals.M[a][b].d[m];
      dhG[a] = duals.h[a].d[m] + duals.G[a].d[m];
    }
    Vec6 rhs = dQz - relative_force6(dhG) - relative_matrix6(dM) * z_ddot;
    for (int k = 0; k < 6; ++k)
      if (held[k]) rhs[k] = 0.0;
    const Vec6 dq_ddot = absolute_of6(w.mass_z.solve(rhs));
    for (int i = 0; i < 4; ++i) J[4 + i][j] = dq_ddot[i];
    J[kSlewStates + 2][j] = dq_ddot[kPhi];
    J[kSlewStates + 3][j] = dq_ddot[kPsi];
  }
}

void rhs_jacobian_compressible(const Scenario& s, const std::array<ChamberGeometry, 3>& geo,
                               const Evaluation& e,
                               double (&J)[kLoadSensingStateSize][kLoadSensingStateSize]) {
  constexpr int N = kLoadSensingStateSize;
  const Crane& c = s.crane;
  const Hydraulics& h = c.hydraulics;
  const bool ls = h.load_sensing();
  const SectionSupply supply{e.pump_pressure, e.load_pressure};
  // the partials of each cylinder's force and pressure rates at its inputs
  std::array<ChamberPartials, 3> cp;
  for (int k = 0; k < 3; ++k)
    cp[k] = chamber_partials(c.cylinders[k], h, geo[k], e.opening[k], e.u[k], e.u_dot[k], e.pa[k],
                             e.pb[k], ls ? &supply : nullptr);

  // state indices of cylinder k's chambers and spool
  auto ia = [](int k) { return kStateSize + 2 * k; };
  auto ib = [](int k) { return kStateSize + 2 * k + 1; };
  auto io = [](int k) { return kStateSize + 6 + k; };
  auto lagged = [&](int k) { return c.cylinders[k].spool_time_constant > 0.0; };

  // the forces along every state: the mechanical ones through U and U_dot, the own
  // chambers and (with a lag) the own spool directly
  const CylinderChains chains(e);
  double dF[3][N] = {};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 8; ++j) dF[k][j] = along(cp[k].force, chains.of[k][j]);
    dF[k][ia(k)] = cp[k].force.pa;
    dF[k][ib(k)] = cp[k].force.pb;
    if (lagged(k)) dF[k][io(k)] = cp[k].force.opening;
  }
  const ValveStates all_free{1, 1, 1};
  mechanics_rows(c, all_free, e, chains, dF, J);

  // the pressure rates, the same way; a lagged spool's rate (o_cmd - o) / tau
  cylinder_pressure_rows(c, cp, chains, kStateSize, J);
  if (!ls) return;

  std::array<SectionRows, 3> sections;
  for (int k = 0; k < 3; ++k) sections[k] = cylinder_section_rows(cp[k], chains, k, kStateSize, lagged(k));
  std::array<SectionState, 4> bank;
  load_sensing_rows(h, e, valve_bank(s, e, bank), sections, kPumpState, J);
}

void rhs_jacobian_compressible_slewing(
    const Scenario& s, const std::array<ChamberGeometry, 3>& geo, const Evaluation& e,
    double (&J)[kSlewingLoadSensingStateSize][kSlewingLoadSensingStateSize]) {
  constexpr int N = kSlewingLoadSensingStateSize;
  const Crane& c = s.crane;
  const Hydraulics& h = c.hydraulics;
  const Cylinder& drive = s.slewing.drive;
  const SlewEvaluation& w = e.slew;
  const bool ls = h.load_sensing();
  const SectionSupply supply{e.pump_pressure, e.load_pressure};
  const SectionSupply* fed = ls ? &supply : nullptr;
  // the partials of each drive's force (torque) and pressure rates at its inputs
  std::array<ChamberPartials, 3> cp;
  for (int k = 0; k < 3; ++k)
    cp[k] = chamber_partials(c.cylinders[k], h, geo[k], e.opening[k], e.u[k], e.u_dot[k], e.pa[k], e.pb[k], fed);
  const ChamberPartials sp =
      chamber_partials(drive, h, rotary_geometry(drive), w.opening, w.phi, w.phi_dot, w.pa, w.pb, fed);

  // state indices (S23): cylinder k's chambers and spool, the slew's
  auto ia = [](int k) { return kSlewCylinderHydraulics + 2 * k; };
  auto ib = [](int k) { return kSlewCylinderHydraulics + 2 * k + 1; };
  auto io = [](int k) { return kSlewCylinderHydraulics + 6 + k; };
  auto lagged = [&](int k) { return c.cylinders[k].spool_time_constant > 0.0; };
  constexpr int kA = kSlewChambers, kB = kSlewChambers + 1, kO = kSlewChambers + 2;
  constexpr int kPhiState = kSlewStates, kPhiDot = kSlewStates + 2;
  const bool slew_lagged = drive.spool_time_constant > 0.0;

  // exact partials of M, h, G along the 12 mechanical states by dual numbers
  SlewingDualTerms duals;
  slewing_dual_terms(s, e, duals);
  int dual_of[N];
  std::fill(dual_of, dual_of + N, -1);
  for (int m = 0; m < 12; ++m) dual_of[kSlewDualState[m]] = m;

  const CylinderChains chains(e);
  const Vec6 z_ddot = slewing_jacobian_start(e, J);

  for (int j = 0; j < N; ++j) {
    const bool planar = j < 8;
    // the drives' generalized forces and power along state j: the cylinders through
    // their chains and their own states, the slew's torque by phi, phi_dot and its own
    Vec6 dQz = Vec6::Zero();
    double dpower = 0.0;
    for (int k = 0; k < 3; ++k) {
      const CylinderChain ch = planar ? chains.of[k][j] : CylinderChain{};
      double dF = planar ? along(cp[k].force, ch) : 0.0;
      if (j == ia(k)) dF = cp[k].force.pa;
      if (j == ib(k)) dF = cp[k].force.pb;
      if (lagged(k) && j == io(k)) dF = cp[k].force.opening;
      dQz[k] = dF * e.lever[k] + e.force[k] * ch.dlever;
      dpower += dF * e.u_dot[k] + e.force[k] * ch.du_dot;
    }
    double dT = 0.0;
    if (j == kPhiState) dT = sp.force.u;
    if (j == kPhiDot) dT = sp.force.u_dot;
    if (j == kA) dT = sp.force.pa;
    if (j == kB) dT = sp.force.pb;
    if (slew_lagged && j == kO) dT = sp.force.opening;
    dQz[kPhi] = dT;
    dpower += dT * w.phi_dot + (j == kPhiDot ? w.torque : 0.0);
    J[kStateSize - 1][j] = dpower;
    // implicit differentiation of Mz z_ddot = r: Mz dz_ddot = dr - dMz z_ddot
    Vec6 rhs = dQz;
    const int m = dual_of[j];
    if (m >= 0) {
      Mat6 dM;
      Vec6 dhG;
      for (int a = 0; a < 6; ++a) {
        for (int b = 0; b < 6; ++b) dM(a, b) = duals.M[a][b].d[m];
        dhG[a] = duals.h[a].d[m] + duals.G[a].d[m];
      }
      rhs = dQz - relative_force6(dhG) - relative_matrix6(dM) * z_ddot;
    } else if ((dQz.array() == 0.0).all()) {
      continue;
    }
    const Vec6 dq_ddot = absolute_of6(w.mass_z.solve(rhs));
    for (int i = 0; i < 4; ++i) J[4 + i][j] = dq_ddot[i];
    J[kSlewStates + 2][j] = dq_ddot[kPhi];
    J[kSlewStates + 3][j] = dq_ddot[kPsi];
  }

  // the cylinders' pressure rates and lagged spools, as rhs_jacobian_compressible's
  cylinder_pressure_rows(c, cp, chains, kSlewCylinderHydraulics, J);
  // the slew's (S21) along phi, phi_dot and its own states, its spool's lag
  const ChamberSensitivity* rows[2] = {&sp.pa_dot, &sp.pb_dot};
  for (int r = 0; r < 2; ++r) {
    const ChamberSensitivity& d = *rows[r];
    double* Jr = J[kA + r];
    Jr[kPhiState] = d.u;
    Jr[kPhiDot] = d.u_dot;
    Jr[kA] = d.pa;
    Jr[kB] = d.pb;
    if (slew_lagged) Jr[kO] = d.opening;
  }
  if (slew_lagged) J[kO][kO] = -1.0 / drive.spool_time_constant;
  if (!ls) return;

  // the load-sensing supply with the slew the fourth section (§36a): its torque's U and
  // U_dot are phi and phi_dot
  std::array<SectionRows, 4> sections;
  for (int k = 0; k < 3; ++k)
    sections[k] = cylinder_section_rows(cp[k], chains, k, kSlewCylinderHydraulics, lagged(k));
  sections[3] = {&sp, kA, kB, slew_lagged ? kO : -1, {}, 2};
  sections[3].along[0] = {kPhiState, 1.0, 0.0};
  sections[3].along[1] = {kPhiDot, 0.0, 1.0};
  std::array<SectionState, 4> bank;
  load_sensing_rows(h, e, valve_bank(s, e, bank), sections, kSlewPumpState, J);
}

Vec4 lock_velocities(const Scenario& s, const ValveStates& open, const Vec4& q,
                     const Vec4& q_dot) {
  MechanicsTerms t;
  mechanics_terms(s.crane, q, q_dot, t);
  const Mat4 Mz = relative_matrix(t.M);
  const Vec4 z_dot = absolute_to_relative() * q_dot;
  // momentum of the free coordinates is kept; the held ones stop
  Vec4 p = Mz * z_dot;
  for (int k = 0; k < 3; ++k)
    if (!open[k]) p[k] = 0.0;
  return absolute_of(masked(Mz, open).ldlt().solve(p));
}

Vec6 lock_velocities(const Scenario& s, const ValveStates& open, const Vec6& q, const Vec6& q_dot) {
  SlewingTerms t;
  slewing_terms(s.crane, s.slewing, q, q_dot, t);
  const Mat6 Mz = relative_matrix6(t.M);
  Vec6 z_dot = q_dot;
  z_dot[kBeta] -= z_dot[kAlpha];
  const std::array<bool, 6> held = held_slewing(open);
  Vec6 p = Mz * z_dot;
  for (int k = 0; k < 6; ++k)
    if (held[k]) p[k] = 0.0;
  return absolute_of6(masked(Mz, held).ldlt().solve(p));
}

}  // namespace jibsim
