// simulate.cpp - integration of a scenario with SUNDIALS CVODE.
//
// Problem: y' = f(t, y), y = (q, q_dot, W) in R^9, from (4) solved for q_ddot
// (evaluate.cpp). Stiff near the start of every valve opening, so BDF with a
// dense direct linear solver and the analytic Jacobian (or CVODE's difference
// quotients on request). The time axis is cut at the spool corners: CVODE
// stops exactly at each (CVodeSetStopTime) and is re-initialised there, since
// the right-hand side is only piecewise smooth in t and the set of held
// coordinates may change. Root functions stop the run at the toggle position of
// cylinder 2, at the lever-arm loss of cylinder 1 and where the four-bar linkage
// stops closing. simulate() below cuts the time axis; the class Run integrates
// it segment by segment.
#include "jibsim/simulate.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include "evaluate.hpp"
#include "jibsim/hydraulics.hpp"
#include "jibsim/loads.hpp"
#include "jibsim/dynamics.hpp"
#include "segments.hpp"

namespace jibsim {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::completed: return "completed";
    case StopReason::toggle: return "toggle";
    case StopReason::lever_arm_lost: return "lever_arm_lost";
    case StopReason::linkage_open: return "linkage_open";
    case StopReason::solver_failure: return "solver_failure";
    case StopReason::interrupted: return "interrupted";
  }
  return "unknown";
}

namespace {

// every output of one state for known valve states; `energy` holds the integrals of
// the cylinders' EnergyFlows since t = 0 (3 kTerms entries), null when not known
Sample make_sample(const Scenario& s, const ValveStates& open, double t, const double* y,
                   const double* energy, const std::array<ChamberGeometry, 3>* geo = nullptr,
                   bool with_loads = true) {
  Evaluation e;
  const bool compressible = s.crane.hydraulics.compressible();
  if (compressible) {
    const std::array<ChamberGeometry, 3> own = geo ? *geo : chamber_geometries(s);
    evaluate_compressible(s, own, t, y, e);
  } else {
    evaluate(s, open, t, y, e);
  }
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
  const BodyPoints b = body_points(s.crane, e.q);
  out.cargo_x = b.cargo.x();
  out.cargo_y = b.cargo.y();
  out.tip_x = b.tip.x();
  out.tip_y = b.tip.y();
  out.work = y[8];
  out.energy_supplied = out.energy_dissipated = std::numeric_limits<double>::quiet_NaN();
  if (energy) {
    std::array<EnergyFlows, 3> cylinders;
    for (int i = 0; i < 3; ++i) cylinders[i] = EnergyFlows::from_array(energy + i * EnergyFlows::kTerms);
    const EnergyFlows sum = total(cylinders);
    out.energy_supplied = sum.input();
    out.energy_dissipated = sum.dissipated();
  }
  if (!with_loads) {
    // a light sample: the caller needs states, forces and pressures only
    constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
    out.reaction_O_x = out.reaction_O_y = out.reaction_E_x = out.reaction_E_y = kNotComputed;
    out.rope_tension = out.energy = kNotComputed;
    return out;
  }
  const JointLoads loads = joint_loads(s.crane, e.q, e.q_dot, e.q_ddot, e.force);
  out.reaction_O_x = loads.reaction_O.x();
  out.reaction_O_y = loads.reaction_O.y();
  out.reaction_E_x = loads.reaction_E.x();
  out.reaction_E_y = loads.reaction_E.y();
  out.rope_tension = loads.rope_tension;
  out.energy = 0.5 * e.q_dot.dot(e.terms.M * e.q_dot) + potential_energy(s.crane, e.q);
  return out;
}

}  // namespace

Sample evaluate_sample(const Scenario& s, double t, const double* y) {
  return make_sample(s, segment_at(s, t).open, t, y, nullptr);
}

namespace {

// what the CVODE callbacks see
struct Context {
  const Scenario* scenario;  // the run's own copy: target commands rewrite its spools
  std::array<int, 3> targets{};  // cylinders whose target-based close is armed, in root order
  int n_targets = 0;
  ValveStates open;
  std::string last_error;  // CVODE's last error message
  bool compressible = false;  // [hydraulics] model = "compressible"
  int n = kStateSize;         // size of the state vector
  std::array<ChamberGeometry, 3> geo{};  // chambers of the compressible model
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const double* yy = N_VGetArrayPointer(y);
  double* yd = N_VGetArrayPointer(ydot);
  Evaluation e;
  if (ctx.compressible)
    evaluate_compressible(*ctx.scenario, ctx.geo, t, yy, e);
  else
    evaluate(*ctx.scenario, ctx.open, t, yy, e);
  for (int k = 0; k < 4; ++k) {
    yd[k] = e.q_dot[k];
    yd[4 + k] = e.q_ddot[k];
  }
  yd[8] = e.power;
  if (ctx.compressible)
    for (int k = 0; k < kHydraulicStates; ++k) yd[kStateSize + k] = e.hyd_dot[k];
  // a non-finite derivative is a recoverable failure: CVODE retries with a smaller step
  for (int k = 0; k < ctx.n; ++k)
    if (!std::isfinite(yd[k])) return 1;
  return 0;
}

// the cylinders' EnergyFlows, integrated by CVODE as quadratures beside the state
constexpr int kEnergyTerms = 3 * EnergyFlows::kTerms;
int energy_rhs(sunrealtype t, N_Vector y, N_Vector yq_dot, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const Scenario& s = *ctx.scenario;
  const double* yy = N_VGetArrayPointer(y);
  double* out = N_VGetArrayPointer(yq_dot);
  Evaluation e;
  if (ctx.compressible) {
    evaluate_compressible(s, ctx.geo, t, yy, e);
  } else {
    evaluate(s, ctx.open, t, yy, e);
    // the paper's model: the working chamber at p takes the displaced flow A w
    const double pn = s.crane.hydraulics.pn;
    for (int i = 0; i < 3; ++i) {
      const WorkingChamber w = working_chamber(s.crane.cylinders[i], e.force[i], ctx.open[i], e.u_dot[i]);
      e.flows[i] = EnergyFlows{};
      e.flows[i].supply = pn * w.flow;
      e.flows[i].throttling = (pn - w.pressure) * w.flow;
      e.flows[i].work = e.force[i] * e.u_dot[i];
    }
  }
  for (int i = 0; i < 3; ++i) e.flows[i].to_array(out + i * EnergyFlows::kTerms);
  for (int k = 0; k < kEnergyTerms; ++k)
    if (!std::isfinite(out[k])) return 1;
  return 0;
}

// copies an N x N Jacobian into CVODE's matrix; a non-finite entry is recoverable
template <int N>
int store_jacobian(const double (&J)[N][N], SUNMatrix Jm) {
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      if (!std::isfinite(J[i][j])) return 1;
      SM_ELEMENT_D(Jm, i, j) = J[i][j];
    }
  return 0;
}

int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector,
             N_Vector) {
  const Context& ctx = *static_cast<Context*>(user);
  Evaluation e;
  if (ctx.compressible) {
    evaluate_compressible(*ctx.scenario, ctx.geo, t, N_VGetArrayPointer(y), e);
    double J[kCompressibleStateSize][kCompressibleStateSize];
    rhs_jacobian_compressible(*ctx.scenario, ctx.geo, e, J);
    return store_jacobian(J, Jm);
  }
  evaluate(*ctx.scenario, ctx.open, t, N_VGetArrayPointer(y), e);
  double J[kStateSize][kStateSize];
  rhs_jacobian(*ctx.scenario, ctx.open, e, J);
  return store_jacobian(J, Jm);
}

// value of a target coordinate at state y [rad or m]
double coordinate(const Crane& c, const std::string& name, const double* y) {
  if (name == "alpha") return y[kAlpha];
  if (name == "beta") return y[kBeta];
  if (name == "u3") return y[kU3];
  if (name == "u1") return cylinder1_kinematics(c.linkage, y[kAlpha]).U1;
  return cylinder2_kinematics(c.linkage, y[kBeta] - y[kAlpha]).U2;
}

// roots: g0 = dU2/dgamma (toggle), g1 = dU1/dalpha (lever arm), g2 = closing margin
// above the stop value; then one per armed target, coordinate - target
constexpr int kGeometricRoots = 3;
int roots(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const double* yy = N_VGetArrayPointer(y);
  const Crane& c = ctx.scenario->crane;
  const Cylinder2Kinematics k2 = cylinder2_kinematics(c.linkage, yy[kBeta] - yy[kAlpha]);
  g[0] = k2.dU2_dgamma;
  g[1] = cylinder1_kinematics(c.linkage, yy[kAlpha]).dU1_dalpha;
  g[2] = k2.closing_margin - kLinkageMarginStop;
  for (int j = 0; j < ctx.n_targets; ++j) {
    const TargetClose& tc = c.cylinders[ctx.targets[j]].close_at;
    g[kGeometricRoots + j] = coordinate(c, tc.coordinate, yy) - tc.value;
  }
  return 0;
}

// arms the root functions for the targets still pending
void arm_targets(void* mem, Context& ctx) {
  ctx.n_targets = 0;
  for (int i = 0; i < 3; ++i)
    if (ctx.scenario->crane.cylinders[i].close_at.enabled()) ctx.targets[ctx.n_targets++] = i;
  CVodeRootInit(mem, kGeometricRoots + ctx.n_targets, roots);
}

// a target reached at time t: the spool runs from its opening to 0 over the ramp
void start_closing(Cylinder& cyl, double t) {
  const double from = cyl.spool.opening(t);
  std::vector<SpoolPoint> kept;
  for (const SpoolPoint& p : cyl.spool.points)
    if (p.t < t) kept.push_back(p);
  kept.push_back({t, from});
  kept.push_back({t + cyl.close_at.ramp, 0.0});
  cyl.spool.points = std::move(kept);
  cyl.close_at = TargetClose{};
}

void on_error(int, const char*, const char*, char* msg, void* user) {
  static_cast<Context*>(user)->last_error = msg ? msg : "";
}

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : fmt::format("CVODE flag {}", flag);
  std::free(name);
  return out;
}

// owners of the SUNDIALS objects, released in reverse order
struct Sundials {
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, y_out = nullptr;
  N_Vector energy = nullptr, energy_out = nullptr;  // quadratures
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~Sundials() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (abstol) N_VDestroy(abstol);
    if (y_out) N_VDestroy(y_out);
    if (energy_out) N_VDestroy(energy_out);
    if (energy) N_VDestroy(energy);
    if (y) N_VDestroy(y);
    if (sunctx) SUNContext_Free(&sunctx);
  }
};

void add_stats(void* mem, SolverStats& st) {
  long v = 0;
  CVodeGetNumSteps(mem, &v), st.steps += v;
  CVodeGetNumRhsEvals(mem, &v), st.rhs_evals += v;
  CVodeGetNumLinRhsEvals(mem, &v), st.rhs_evals += v;
  CVodeGetNumJacEvals(mem, &v), st.jac_evals += v;
  CVodeGetNumErrTestFails(mem, &v), st.error_test_failures += v;
  CVodeGetNumNonlinSolvIters(mem, &v), st.nonlinear_iterations += v;
  CVodeGetNumNonlinSolvConvFails(mem, &v), st.convergence_failures += v;
}

// times closer than this (relative) are one instant: rounding of corner and grid times
constexpr double kTimeEps = 1e-12;

// the status of a run stopped by one of the geometric roots found at time t
RunStatus geometric_stop(const int* found, double t, const double* y) {
  const double gamma = y[kBeta] - y[kAlpha];
  if (found[2])
    return {StopReason::linkage_open, t, {},
            fmt::format("the four-bar linkage E-D-F-G is about to stop closing at t = {:.6g} s "
                        "(beta - alpha = {:.6g} rad, triangle D-F-G within {} of flat)",
                        t, gamma, kLinkageMarginStop)};
  if (found[0])
    return {StopReason::toggle, t, {},
            fmt::format("cylinder 2 reached the toggle position at t = {:.6g} s "
                        "(beta - alpha = {:.6g} rad, dU2/dgamma = 0): no lever arm left",
                        t, gamma)};
  return {StopReason::lever_arm_lost, t, {},
          fmt::format("cylinder 1 lost its lever arm at t = {:.6g} s (alpha = {:.6g} rad)", t,
                      y[kAlpha])};
}

// a CVODE set-up call that fails is a bug (or no memory), not a property of the scenario
void check_setup(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed: {}", what, flag_name(flag)));
}

// one run of simulate(): the SUNDIALS objects, the state, the output grid and the result
// being built. It integrates one segment of the time axis at a time; simulate() cuts the
// axis and says when to restart. Neither copied nor moved: CVODE holds a pointer to ctx_.
class Run {
 public:
  // how a segment ended: at its corner, at a target (CVODE restarted there, the spools
  // of the workspace rewritten), or with the end of the run (res_.status set)
  enum class End { corner, target, stopped };

  // the solver set up at t = 0 for the workspace `s` (the run's own copy of the
  // scenario) with the valve states of its first segment; the sample at t = 0 recorded
  Run(Scenario& s, const ValveStates& open, const SimulationOptions& opt);
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  double t() const { return t_; }
  void restart_at_corner(const Segment& seg);
  End integrate_segment(double t1);
  void complete();
  SimulationResult finish(std::chrono::steady_clock::time_point wall0);

 private:
  void create_state();
  void set_up_cvode();
  double grid_time(long k) const;
  void record_sample(double t, const double* state, const double* energy);
  void record_current() { record_sample(t_, y_, energy_); }  // the state at t_
  void record_grid_times_reached();
  int step(double t1);
  End on_root();
  void reinit(double t);
  End stop(StopReason r, std::string msg, std::string flag = {});

  Scenario& s_;  // the workspace: target closes rewrite its spools
  const SolverSettings& ss_;
  const SimulationOptions& opt_;
  SimulationResult res_;
  Context ctx_;
  Sundials sun_;
  double* y_ = nullptr;       // the state in sun_.y
  double* energy_ = nullptr;  // the energy integrals in sun_.energy
  long n_grid_ = 0, n_out_ = 0;  // output grid: the last whole k, and the number of outputs
  long k_next_ = 1;              // the next grid point to record
  long steps_since_output_ = 0;
  double t_ = 0.0;
};

Run::Run(Scenario& s, const ValveStates& open, const SimulationOptions& opt)
    : s_(s), ss_(s.solver), opt_(opt), ctx_{&s, {}, 0, open, {}} {
  ctx_.compressible = s.crane.hydraulics.compressible();
  ctx_.n = state_size(s);
  if (ctx_.compressible) ctx_.geo = chamber_geometries(s);

  // output grid t_k = k dt, and t_end itself when it falls between two grid points
  n_grid_ = static_cast<long>(std::floor(ss_.t_end / ss_.output_dt * (1.0 + 1e-12)));
  n_out_ = n_grid_ + (grid_time(n_grid_) < ss_.t_end * (1.0 - 1e-12) ? 2 : 1);
  if (opt_.record_samples) res_.samples.reserve(static_cast<std::size_t>(n_out_));

  create_state();
  set_up_cvode();
  record_current();
}

// the SUNDIALS context, the initial state and its absolute tolerances
void Run::create_state() {
  const int n = ctx_.n;
  SUNContext_Create(nullptr, &sun_.sunctx);
  sun_.y = N_VNew_Serial(n, sun_.sunctx);
  sun_.abstol = N_VNew_Serial(n, sun_.sunctx);
  y_ = N_VGetArrayPointer(sun_.y);
  const InitialState& x0 = s_.initial;
  const double init[kStateSize] = {x0.alpha,     x0.beta,     x0.u3,     x0.nu, x0.alpha_dot,
                                   x0.beta_dot, x0.u3_dot, x0.nu_dot, 0.0};
  std::copy(init, init + kStateSize, y_);
  // the compressible model starts from the chamber pressures that hold the start pose
  if (ctx_.compressible) {
    const std::array<double, kHydraulicStates> h = initial_hydraulic_states(s_, ctx_.geo, init);
    std::copy(h.begin(), h.end(), y_ + kStateSize);
  }
  // the work state W is in joules: its absolute tolerance is scaled by a typical force;
  // pressures by the supply pressure
  double* at = N_VGetArrayPointer(sun_.abstol);
  for (int k = 0; k < 8; ++k) at[k] = ss_.atol;
  at[8] = ss_.atol * s_.crane.hydraulics.pn * s_.crane.cylinders[0].area;
  for (int k = kStateSize; k < n; ++k)
    at[k] = k < kStateSize + 6 ? ss_.atol * s_.crane.hydraulics.pn : ss_.atol;
}

// CVODE: BDF, dense Newton, analytic Jacobian, roots, the energy quadratures
void Run::set_up_cvode() {
  const int n = ctx_.n;
  sun_.mem = CVodeCreate(CV_BDF, sun_.sunctx);
  sun_.A = SUNDenseMatrix(n, n, sun_.sunctx);
  sun_.LS = SUNLinSol_Dense(sun_.y, sun_.A, sun_.sunctx);
  if (!sun_.mem || !sun_.A || !sun_.LS)
    throw std::runtime_error("cannot allocate the CVODE solver");
  check_setup(CVodeInit(sun_.mem, rhs, 0.0, sun_.y), "CVodeInit");
  check_setup(CVodeSetUserData(sun_.mem, &ctx_), "CVodeSetUserData");
  check_setup(CVodeSetErrHandlerFn(sun_.mem, on_error, &ctx_), "CVodeSetErrHandlerFn");
  check_setup(CVodeSVtolerances(sun_.mem, ss_.rtol, sun_.abstol), "CVodeSVtolerances");
  check_setup(CVodeSetLinearSolver(sun_.mem, sun_.LS, sun_.A), "CVodeSetLinearSolver");
  // the energy account as quadratures: integrated with the state's steps, not part of
  // its error test, so that the steps (and every other output) are the same without it
  sun_.energy = N_VNew_Serial(kEnergyTerms, sun_.sunctx);
  sun_.energy_out = N_VClone(sun_.energy);
  if (!sun_.energy || !sun_.energy_out)
    throw std::runtime_error("cannot allocate the CVODE solver");
  N_VConst(opt_.energy_account ? 0.0 : std::numeric_limits<double>::quiet_NaN(), sun_.energy);
  N_VConst(std::numeric_limits<double>::quiet_NaN(), sun_.energy_out);
  if (opt_.energy_account) {
    check_setup(CVodeQuadInit(sun_.mem, energy_rhs, sun_.energy), "CVodeQuadInit");
    check_setup(CVodeSetQuadErrCon(sun_.mem, SUNFALSE), "CVodeSetQuadErrCon");
  }
  energy_ = N_VGetArrayPointer(sun_.energy);
  // both models have an analytic Jacobian; without it CVODE takes difference quotients
  if (opt_.analytic_jacobian) check_setup(CVodeSetJacFn(sun_.mem, jacobian), "CVodeSetJacFn");
  check_setup(CVodeSetMaxNumSteps(sun_.mem, ss_.max_steps), "CVodeSetMaxNumSteps");
  arm_targets(sun_.mem, ctx_);
  // the drive's damping changes like 1/Q while a spool opens and like 1/sqrt(s) with
  // the load, so a Jacobian kept from earlier steps misstates the stiffness and lets
  // Newton stop before it has converged (seen as repeated error-test failures):
  // a fresh Jacobian at every step costs less than the failures it prevents. The
  // compressible model keeps CVODE's reuse: there a Jacobian every step took 2-3 times
  // the CPU time for the same steps (docs/HYDRAULICS.md §4)
  if (!ctx_.compressible) {
    check_setup(CVodeSetJacEvalFrequency(sun_.mem, 1), "CVodeSetJacEvalFrequency");
    check_setup(CVodeSetLSetupFrequency(sun_.mem, 1), "CVodeSetLSetupFrequency");
  }
  // samples between CVODE's steps come from its interpolating polynomial
  sun_.y_out = N_VClone(sun_.y);
}

double Run::grid_time(long k) const {
  return k == n_grid_ + 1 ? ss_.t_end : double(k) * ss_.output_dt;
}

void Run::record_sample(double t, const double* state, const double* energy) {
  if (opt_.record_samples)
    res_.samples.push_back(
        make_sample(s_, ctx_.open, t, state, energy, &ctx_.geo, opt_.sample_loads));
}

// CVODE restarted at time t from y and the energy integrals so far
void Run::reinit(double t) {
  CVodeReInit(sun_.mem, t, sun_.y);
  if (opt_.energy_account) CVodeQuadReInit(sun_.mem, sun_.energy);
}

Run::End Run::stop(StopReason r, std::string msg, std::string flag) {
  res_.status = {r, t_, std::move(flag), std::move(msg)};
  return End::stopped;
}

// restart at the corner with the valve states of this segment; valves that close
// here stop their rods by an impulse along the held coordinates
void Run::restart_at_corner(const Segment& seg) {
  add_stats(sun_.mem, res_.stats);
  bool closing = false;
  // (in the compressible model a closed valve traps the oil: no constraint, no impulse)
  for (int i = 0; i < 3; ++i) closing |= ctx_.open[i] && !seg.open[i] && !ctx_.compressible;
  ctx_.open = seg.open;
  if (closing) {
    const Vec4 q(y_[0], y_[1], y_[2], y_[3]), v0(y_[4], y_[5], y_[6], y_[7]);
    const Vec4 v = lock_velocities(s_, ctx_.open, q, v0);
    for (int k = 0; k < 4; ++k) y_[4 + k] = v[k];
    // the kinetic energy the impulse takes out, kept so that E - E0 = W - losses
    res_.stats.lock_loss_J += kinetic_energy(s_.crane, q, v0) - kinetic_energy(s_.crane, q, v);
  }
  reinit(seg.t0);
}

// integrates from t_ to the corner t1, where CVODE stops exactly
Run::End Run::integrate_segment(double t1) {
  // every segment counts as one start in the statistics: the first CVodeInit, then a
  // restart at each corner or target
  ++res_.stats.restarts;
  CVodeSetStopTime(sun_.mem, t1);
  while (t_ < t1) {
    record_grid_times_reached();
    if (t1 - t_ <= kTimeEps * (1.0 + t_)) break;
    if (opt_.stop_flag && *opt_.stop_flag)
      return stop(StopReason::interrupted, fmt::format("interrupted at t = {:.6g} s", t_));
    const int flag = step(t1);
    if (flag < 0) {
      CVodeGetCurrentTime(sun_.mem, &t_);
      return stop(StopReason::solver_failure,
                  fmt::format("CVODE failed at t = {:.6g} s: {}", t_, ctx_.last_error),
                  flag_name(flag));
    }
    // solver.max_steps bounds the work between two outputs, as CVODE's own limit
    // would in its normal mode
    if (steps_since_output_ > ss_.max_steps)
      return stop(StopReason::solver_failure,
                  fmt::format("CVODE failed at t = {:.6g} s: more than solver.max_steps = {} "
                              "steps since the last output",
                              t_, ss_.max_steps),
                  "CV_TOO_MUCH_WORK");
    if (flag == CV_ROOT_RETURN) return on_root();
  }
  return End::corner;
}

// grid times that rounding put at or behind the current time (a corner or a target a
// few ulps past a grid point): record the state here instead of asking CVODE for a
// time it has passed
void Run::record_grid_times_reached() {
  while (opt_.record_samples && k_next_ < n_out_ &&
         grid_time(k_next_) <= t_ + kTimeEps * (1.0 + t_)) {
    record_current();
    ++k_next_;
  }
}

// one step towards the corner t1; the grid times the step passed (before a root, if it
// found one) are sampled from CVODE's interpolant. Returns CVODE's flag.
int Run::step(double t1) {
  const int flag = CVode(sun_.mem, t1, sun_.y, &t_, CV_ONE_STEP);
  ++steps_since_output_;
  if (flag < 0) return flag;
  if (opt_.energy_account) {
    double t_quad;
    CVodeGetQuad(sun_.mem, &t_quad, sun_.energy);
  }
  while (opt_.record_samples && k_next_ < n_out_ &&
         grid_time(k_next_) < t_ - kTimeEps * (1.0 + t_)) {
    const double tk = grid_time(k_next_);
    CVodeGetDky(sun_.mem, tk, 0, sun_.y_out);
    if (opt_.energy_account) CVodeGetQuadDky(sun_.mem, tk, 0, sun_.energy_out);
    record_sample(tk, N_VGetArrayPointer(sun_.y_out), N_VGetArrayPointer(sun_.energy_out));
    ++k_next_;
    steps_since_output_ = 0;
  }
  return flag;
}

// a root at t_: targets reached and no geometric limit restart CVODE here; a geometric
// limit ends the run
Run::End Run::on_root() {
  int found[kGeometricRoots + 3] = {0, 0, 0, 0, 0, 0};
  CVodeGetRootInfo(sun_.mem, found);
  // a target reached: that valve starts closing; CVODE restarts here and simulate()
  // cuts the time axis anew
  bool target = false;
  for (int j = 0; j < ctx_.n_targets; ++j) {
    if (!found[kGeometricRoots + j]) continue;
    start_closing(s_.crane.cylinders[ctx_.targets[j]], t_);
    target = true;
  }
  if (target && !found[0] && !found[1] && !found[2]) {
    add_stats(sun_.mem, res_.stats);
    reinit(t_);
    arm_targets(sun_.mem, ctx_);
    return End::target;
  }
  // a geometric limit: record the state there and end the run
  record_current();
  res_.status = geometric_stop(found, t_, y_);
  return End::stopped;
}

// the run reached t_end
void Run::complete() {
  // a final point between grid points is recorded once
  if (opt_.record_samples && (res_.samples.empty() || res_.samples.back().t < t_)) record_current();
  stop(StopReason::completed, fmt::format("completed at t = {:.6g} s", t_));
}

// the statistics, the energy account up to the end of the run and the wall time
SimulationResult Run::finish(std::chrono::steady_clock::time_point wall0) {
  add_stats(sun_.mem, res_.stats);
  for (int i = 0; i < 3; ++i)
    res_.energy[i] = EnergyFlows::from_array(energy_ + i * EnergyFlows::kTerms);
  res_.mechanical_energy_change = std::numeric_limits<double>::quiet_NaN();
  if (opt_.energy_account) {
    const InitialState& x0 = s_.initial;
    const Vec4 q0(x0.alpha, x0.beta, x0.u3, x0.nu);
    const Vec4 v0(x0.alpha_dot, x0.beta_dot, x0.u3_dot, x0.nu_dot);
    const Vec4 q(y_[0], y_[1], y_[2], y_[3]), v(y_[4], y_[5], y_[6], y_[7]);
    const Crane& c = s_.crane;
    res_.mechanical_energy_change = kinetic_energy(c, q, v) + potential_energy(c, q) -
                                    kinetic_energy(c, q0, v0) - potential_energy(c, q0);
  }
  res_.stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return std::move(res_);
}

}  // namespace

SimulationResult simulate(const Scenario& sc, const SimulationOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  // the run's workspace: its own spool schedules, rewritten when a target is reached
  Scenario own = sc;
  std::vector<Segment> segs = segments(own);
  Run run(own, segs.front().open, opt);
  // the time axis is cut at the spool corners; CVODE integrates one segment after the
  // other and restarts at each corner but the first of a list
  for (std::size_t si = 0; si < segs.size(); ++si) {
    if (si > 0) run.restart_at_corner(segs[si]);
    switch (run.integrate_segment(segs[si].t1)) {
      case Run::End::corner:
        break;
      case Run::End::target:
        // a valve started closing at its target: cut the time axis anew from here
        segs = segments(own, run.t());
        si = static_cast<std::size_t>(-1);  // the loop's ++si starts the new list
        break;
      case Run::End::stopped:
        return run.finish(wall0);
    }
  }
  run.complete();
  return run.finish(wall0);
}

}  // namespace jibsim
