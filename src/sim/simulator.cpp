// simulator.cpp - the Model and the Simulator: integration of the crane with SUNDIALS
// CVODE, one segment of the time axis at a time.
//
// Problem: y' = f(t, y), y = (q, q_dot, W) in R^9 (the paper's model) or R^18 (the
// compressible one), from (4) solved for q_ddot (evaluate.cpp). Stiff near the start of
// every valve opening, so BDF with a dense direct linear solver and the analytic
// Jacobian (or CVODE's difference quotients on request). The time axis is cut at the
// corners of the valves' schedules: CVODE stops exactly at each (CVodeSetStopTime) and is
// re-initialised there, since the right-hand side is only piecewise smooth in t and the
// set of held coordinates may change. Root functions stop the run at the toggle position
// of cylinder 2, at the lever-arm loss of cylinder 1 and where the four-bar linkage stops
// closing, and start a valve's closing ramp when its coordinate reaches its target.
//
// The run's workspace is the Simulator's: the schedules it follows (the model's, then
// rewritten by targets and commands), the valves' states of the current segment, the
// CVODE memory and the samples. The Model is only read.
#include "jibsim/sim/simulator.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include "ode/evaluate.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/model/loads.hpp"
#include "jibsim/measures/measures.hpp"
#include "measures/accumulator.hpp"
#include "ode/make_sample.hpp"
#include "sim/sample_pipeline.hpp"
#include "model/segments.hpp"
#include "sim/sundials_kernels.hpp"
#include "util/thread_pool.hpp"

namespace jibsim {

// ---------------------------------------------------------------------------------------
// the model

Model::Model(Scenario scenario, const std::string& source) : Model(std::move(scenario), Unchecked{}) {
  validate(scenario_, source);
}

Model::Model(Scenario scenario, Unchecked) : scenario_(std::move(scenario)) {
  state_size_ = jibsim::state_size(scenario_);
  if (scenario_.crane.hydraulics.compressible()) chambers_ = chamber_geometries(scenario_);
  if (scenario_.vehicle.enabled) support_polygon_ = jibsim::support_polygon(scenario_.vehicle);
}

std::shared_ptr<const Model> Model::of_validated(Scenario scenario) {
  return std::shared_ptr<const Model>(new Model(std::move(scenario), Unchecked{}));
}

// ---------------------------------------------------------------------------------------
// the CVODE callbacks

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// times closer than this (relative) are one instant: rounding of corner and grid times
constexpr double kTimeEps = 1e-12;
bool same_time(double a, double b) { return std::abs(a - b) <= kTimeEps * (1.0 + std::abs(b)); }

// what the CVODE callbacks see: the model and the run's valve plan
struct Context {
  const Model* model = nullptr;
  Spools spools;                          // the schedules followed from now on
  std::array<TargetClose, 3> targets{};   // target closes still armed
  std::array<int, 3> armed{};             // cylinders whose target is armed, in root order
  int n_armed = 0;
  std::array<double, 2> stops{};          // the slew's end stops armed (an open slew valve)
  int n_stops = 0;
  SpoolSchedule slew_spool;               // the slew valve's schedule from now on (slewing crane)
  ValveStates open{};                     // the valves' states over the current segment
  std::string last_error;                 // CVODE's last error message

  const Scenario& scenario() const { return model->scenario(); }
  bool compressible() const { return scenario().crane.hydraulics.compressible(); }
  bool load_sensing() const { return scenario().crane.hydraulics.load_sensing(); }
  // where the load-sensing pump line's pressure is
  int pump_at() const { return pump_state(model->state_size()); }
  bool slewing() const { return scenario().slewing.enabled; }
  // the slew drive's rotary actuator with its chambers (the slewing crane on the compressible model)
  bool slew_chambers() const { return slewing() && compressible(); }
  // where the cylinders' hydraulic states begin
  int hydraulics_at() const { return hydraulic_offset(model->state_size()); }
  Openings openings(double t) const {
    return {spools[0].opening(t), spools[1].opening(t), spools[2].opening(t), slewing() ? slew_spool.opening(t) : 0.0};
  }
  void evaluate_at(double t, const double* y, Evaluation& e) const {
    if (compressible())
      evaluate_compressible(scenario(), model->chambers(), openings(t), y, e);
    else
      evaluate(scenario(), open, openings(t), y, e);
  }

  // the last evaluation, for the next one at the same t and state: CVODE's Jacobian at
  // Newton's first iterate (the predicted state, whose right-hand side CVODE has just
  // asked for), the measures' point at a step's end (where CVODES has just evaluated the
  // energy flows); forgotten whenever the valve plan or the model may have changed
  mutable Evaluation last;
  mutable double last_t = 0.0;
  mutable std::array<double, kMaxStateSize> last_y{};
  mutable bool last_valid = false;
  const Evaluation& evaluate_reusing(double t, const double* y) const {
    const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(model->state_size());
    if (last_valid && t == last_t && std::memcmp(y, last_y.data(), bytes) == 0) return last;
    evaluate_at(t, y, last);
    last_t = t;
    std::memcpy(last_y.data(), y, bytes);
    last_valid = true;
    return last;
  }
  void forget() const { last_valid = false; }
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const double* yy = N_VGetArrayPointer(y);
  double* yd = N_VGetArrayPointer(ydot);
  const Evaluation& e = ctx.evaluate_reusing(t, yy);
  for (int k = 0; k < 4; ++k) {
    yd[k] = e.q_dot[k];
    yd[4 + k] = e.q_ddot[k];
  }
  yd[8] = e.power;
  if (ctx.slewing()) {
    yd[kSlewStates] = e.slew.phi_dot;
    yd[kSlewStates + 1] = e.slew.psi_dot;
    yd[kSlewStates + 2] = e.slew.phi_ddot;
    yd[kSlewStates + 3] = e.slew.psi_ddot;
  }
  if (ctx.compressible())
    for (int k = 0; k < kHydraulicStates; ++k) yd[ctx.hydraulics_at() + k] = e.hyd_dot[k];
  if (ctx.load_sensing()) yd[ctx.pump_at()] = e.pump_pressure_dot;
  if (ctx.slew_chambers())
    for (int k = 0; k < 3; ++k) yd[kSlewChambers + k] = e.slew.hyd_dot[k];
  // a non-finite derivative is a recoverable failure: CVODE retries with a smaller step
  for (int k = 0; k < ctx.model->state_size(); ++k)
    if (!std::isfinite(yd[k])) return 1;
  return 0;
}

// the cylinders' EnergyFlows, then the slew drive's (the slewing crane), then the pump
// line's (the load-sensing supply), integrated by CVODE as quadratures beside the state
constexpr int kEnergyTerms = 3 * EnergyFlows::kTerms;
int energy_terms(const Model& m) { return energy_blocks(m.state_size()) * EnergyFlows::kTerms; }
// where the pump line's block begins: after the slew drive's on the slewing crane
int pump_energy_at(const Context& ctx) { return kEnergyTerms + (ctx.slewing() ? EnergyFlows::kTerms : 0); }

// the paper's model: the working chamber at p takes the displaced flow A w
EnergyFlows paper_drive_flows(const Cylinder& drive, const Hydraulics& hyd, double force, int open, double speed) {
  const WorkingChamber w = working_chamber(drive, force, open, speed);
  EnergyFlows f{};
  f.supply = hyd.pn * w.flow;
  f.throttling = (hyd.pn - w.pressure) * w.flow;
  f.work = force * speed;
  return f;
}

int energy_rhs(sunrealtype t, N_Vector y, N_Vector yq_dot, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const Scenario& s = ctx.scenario();
  const double* yy = N_VGetArrayPointer(y);
  double* out = N_VGetArrayPointer(yq_dot);
  // (CVODES asks at the step's end, where the measures take their point next: kept)
  const Evaluation& e = ctx.evaluate_reusing(t, yy);
  std::array<EnergyFlows, 3> flows = e.flows;
  if (!ctx.compressible())
    for (int i = 0; i < 3; ++i)
      flows[i] = paper_drive_flows(s.crane.cylinders[i], s.crane.hydraulics, e.force[i], ctx.open[i], e.u_dot[i]);
  for (int i = 0; i < 3; ++i) flows[i].to_array(out + i * EnergyFlows::kTerms);
  if (ctx.slew_chambers())
    e.slew.flows.to_array(out + kEnergyTerms);
  else if (ctx.slewing())
    paper_drive_flows(s.slewing.drive, s.crane.hydraulics, e.slew.torque, ctx.open[kSlewValve], e.slew.phi_dot)
        .to_array(out + kEnergyTerms);
  if (ctx.load_sensing()) e.pump_line.to_array(out + pump_energy_at(ctx));
  for (int k = 0; k < energy_terms(*ctx.model); ++k)
    if (!std::isfinite(out[k])) return 1;
  return 0;
}

// copies an N x N Jacobian into CVODE's matrix; a non-finite entry is recoverable
// (its leading n x n block when n < N)
template <int N>
int store_jacobian(const double (&J)[N][N], SUNMatrix Jm, int n = N) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(J[i][j])) return 1;
      SM_ELEMENT_D(Jm, i, j) = J[i][j];
    }
  return 0;
}

int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector,
             N_Vector) {
  const Context& ctx = *static_cast<Context*>(user);
  const Evaluation& e = ctx.evaluate_reusing(t, N_VGetArrayPointer(y));
  if (ctx.slew_chambers()) {
    double J[kSlewingLoadSensingStateSize][kSlewingLoadSensingStateSize];
    rhs_jacobian_compressible_slewing(ctx.scenario(), ctx.model->chambers(), e, J);
    return store_jacobian(J, Jm, ctx.model->state_size());
  }
  if (ctx.compressible()) {
    double J[kLoadSensingStateSize][kLoadSensingStateSize];
    rhs_jacobian_compressible(ctx.scenario(), ctx.model->chambers(), e, J);
    return store_jacobian(J, Jm, ctx.model->state_size());
  }
  if (ctx.slewing()) {
    double J[kSlewingStateSize][kSlewingStateSize];
    rhs_jacobian_slewing(ctx.scenario(), ctx.open, e, J);
    return store_jacobian(J, Jm);
  }
  double J[kStateSize][kStateSize];
  rhs_jacobian(ctx.scenario(), ctx.open, e, J);
  return store_jacobian(J, Jm);
}

// value of a target coordinate at state y [rad or m]
double coordinate(const Crane& c, TargetCoordinate name, const double* y) {
  switch (name) {
    case TargetCoordinate::alpha: return y[kAlpha];
    case TargetCoordinate::beta: return y[kBeta];
    case TargetCoordinate::u3: return y[kU3];
    case TargetCoordinate::u1: return cylinder1_kinematics(c.linkage, y[kAlpha]).U1;
    case TargetCoordinate::u2:
    case TargetCoordinate::none: break;  // none is never armed
  }
  return cylinder2_kinematics(c.linkage, y[kBeta] - y[kAlpha]).U2;
}

// roots: g0 = dU2/dgamma (toggle), g1 = dU1/dalpha (lever arm), g2 = closing margin
// above the stop value; then one per armed target, coordinate - target
constexpr int kGeometricRoots = 3;
int roots(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
  const Context& ctx = *static_cast<Context*>(user);
  const double* yy = N_VGetArrayPointer(y);
  const Crane& c = ctx.scenario().crane;
  const Cylinder2Kinematics k2 = cylinder2_kinematics(c.linkage, yy[kBeta] - yy[kAlpha]);
  g[0] = k2.dU2_dgamma;
  g[1] = cylinder1_kinematics(c.linkage, yy[kAlpha]).dU1_dalpha;
  g[2] = k2.closing_margin - kLinkageMarginStop;
  for (int j = 0; j < ctx.n_armed; ++j) {
    const TargetClose& tc = ctx.targets[ctx.armed[j]];
    g[kGeometricRoots + j] = coordinate(c, tc.coordinate, yy) - tc.value;
  }
  // the slewing crane: phi at an end stop
  for (int j = 0; j < ctx.n_stops; ++j) g[kGeometricRoots + ctx.n_armed + j] = yy[kSlewStates] - ctx.stops[j];
  return 0;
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

// a CVODE set-up call that fails is a bug (or no memory), not a property of the scenario
void check_setup(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed: {}", what, flag_name(flag)));
}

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

// owners of the SUNDIALS objects, released in reverse order
struct Sundials {
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, y_out = nullptr, y_now = nullptr, y_measure = nullptr;
  N_Vector energy = nullptr, energy_out = nullptr, energy_now = nullptr;  // quadratures
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  Sundials() = default;
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
  ~Sundials() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector* v : {&abstol, &y_out, &y_now, &y_measure, &energy_out, &energy_now, &energy, &y})
      if (*v) N_VDestroy(*v);
    if (sunctx) SUNContext_Free(&sunctx);
  }
};

void add_counters(void* mem, SolverStats& st) {
  long v = 0;
  CVodeGetNumSteps(mem, &v), st.steps += v;
  CVodeGetNumRhsEvals(mem, &v), st.rhs_evals += v;
  CVodeGetNumLinRhsEvals(mem, &v), st.rhs_evals += v;
  CVodeGetNumJacEvals(mem, &v), st.jac_evals += v;
  CVodeGetNumErrTestFails(mem, &v), st.error_test_failures += v;
  CVodeGetNumNonlinSolvIters(mem, &v), st.nonlinear_iterations += v;
  CVodeGetNumNonlinSolvConvFails(mem, &v), st.convergence_failures += v;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// the simulator's data

struct Simulator::Impl {
  Impl(std::shared_ptr<const Model> m, const SimulationOptions& o);
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::shared_ptr<const Model> model;
  SimulationOptions opt;
  Context ctx;  // CVODE holds a pointer to it: Impl is never moved (it lives behind a unique_ptr)
  Sundials sun;
  double* y = nullptr;       // CVODE's state at t_int, in sun.y
  double* energy = nullptr;  // the energy integrals at t_int, in sun.energy

  // the time axis
  double t = 0.0;          // the simulator's time
  double t_int = 0.0;      // CVODE's time (>= t; the state at t comes from its interpolant)
  double seg_end = 0.0;    // the corner that ends the current segment
  // the valves that follow a Simulator's command (their corners are the ends of its
  // ramps, never a scenario's corner), and whether the current segment goes on from
  // CVODE's history before its start instead of a restart
  std::array<bool, 3> commanded{};
  bool slew_commanded = false;  // the slew valve follows a command (the slewing crane)
  bool continued = false;
  bool pending_root = false;  // CVODE returned a root at t_int > t, not handled yet
  int root_found[kGeometricRoots + 3 + 2] = {};

  // the output grid t_k = k dt, and t_end itself when it falls between two grid points
  long n_grid = 0, n_out = 0;
  long k_next = 1;  // the next grid point to record
  long steps_since_output = 0;

  // what the run gives
  std::vector<Sample> samples;
  double last_record_t = -std::numeric_limits<double>::infinity();  // the latest sample's time
  // the samples of a long advance_to, built on worker threads as the run captures them
  // (SimulationOptions::sample_threads); active only within advance_to, so that outside
  // it `samples` holds every sample recorded
  SamplePipeline pipeline;
  RunStatus status;
  SolverStats stats;  // counters of the CVODE starts before the current one
  double wall_s = 0.0;
  std::array<std::vector<SpoolPoint>, 3> followed;

  // the measures, taken as the run goes up to fed_t: every CVODE step is a stretch,
  // looked into through the interpolant of the step; a stretch ends where CVODE's step
  // does, or at a command, never where advance_to stops (so that a run advanced in
  // pieces takes the measures of one advanced at once)
  struct Interpolant final : SampleSource {
    const Impl* m = nullptr;
    Sample at(double at_t) const override {
      CVodeGetDky(m->sun.mem, at_t, 0, m->sun.y_measure);
      return m->measure_point(at_t, N_VGetArrayPointer(m->sun.y_measure));
    }
  };
  MeasureAccumulator measures;
  Interpolant interpolant;
  double fed_t = 0.0;

  const Scenario& scenario() const { return model->scenario(); }
  const SolverSettings& solver() const { return model->scenario().solver; }
  bool finished() const { return status.reason != StopReason::running; }
  bool synced() const { return t == t_int; }

  void build_solver();
  void set_tolerances();
  void start();
  double grid_time(long k) const {
    return k == n_grid + 1 ? solver().t_end : double(k) * solver().output_dt;
  }
  // the state and energy integrals at t (CVODE's, or interpolated)
  const double* state_now() const { return synced() ? y : N_VGetArrayPointer(sun.y_now); }
  const double* energy_now() const {
    if (!synced()) return N_VGetArrayPointer(sun.energy_now);
    fetch_energy();
    return energy;
  }
  // the energy integrals at CVODE's time are fetched from it only when something reads
  // them (a sample, the result, a restart), not after every step
  mutable bool energy_behind = false;
  void fetch_energy() const {
    if (!energy_behind) return;
    double t_quad;
    CVodeGetQuad(sun.mem, &t_quad, sun.energy);
    energy_behind = false;
  }
  Sample make(double at, const double* state, const double* en, bool with_loads) const {
    return make_sample(scenario(), ctx.open, ctx.openings(at), at, state,
                       opt.energy_account && opt.sample_energy ? en : nullptr, &model->chambers(), &model->support_polygon(), with_loads);
  }
  // a point for the measures: the sample with its loads, without what no measure reads
  // (the cumulative energies, the mechanical energy T + V)
  Sample measure_point(double at, const double* state) const {
    return sample_of(scenario(), ctx.open, ctx.evaluate_reusing(at, state), at, state, nullptr,
                     &model->support_polygon(), true, false);
  }
  void record(double at, const double* state, const double* en) {
    if (!opt.record_samples) return;
    if (en == energy) fetch_energy();
    last_record_t = at;
    if (pipeline.active()) {
      if (!pipeline.full()) {
        pipeline.capture(at, ctx.open, ctx.openings(at), state, model->state_size(),
                         opt.energy_account && opt.sample_energy ? en : nullptr);
        return;
      }
      pipeline.finish();  // (more samples than foreseen: the rest built here)
    }
    samples.push_back(make(at, state, en, opt.sample_loads));
  }
  void start_pipeline(double target);
  // the run from fed_t to x (at most CVODE's time, within its last step) to the measures
  void feed_to(double x) {
    if (!opt.measure || !(x > fed_t)) return;
    const double* state = y;
    if (x != t_int) {
      CVodeGetDky(sun.mem, x, 0, sun.y_measure);
      state = N_VGetArrayPointer(sun.y_measure);
    }
    measures.add_stretch(measure_point(x, state), interpolant);
    fed_t = x;
  }
  // the state where a segment starts (after a corner's impulse, with its valves)
  void feed_point(double x) {
    if (!opt.measure) return;
    measures.add_point(measure_point(x, y));
    fed_t = x;
  }

  RunStatus advance_to(double target);
  void record_grid_times_reached(double limit);
  int step(double limit);
  void record_interpolated(double limit);
  void handle_root();
  void begin_segment(double t0, bool first, bool may_continue = false);
  bool continues_at(double t0, const ValveStates& open) const;
  bool only_ramp_ends_at(double corner) const;
  void reinit(double at);
  void restart_here(bool continuous);
  void sync();
  void stop(StopReason r, std::string msg, std::string flag = {});
  void complete();
  void arm_targets();
  void command(int i, double to, double ramp);
  bool holds(int i, double opening) const;
  void command_slew(double to, double ramp);
  bool slew_holds(double opening) const;
  void plan(int i, std::vector<SpoolPoint> from_now, double at);
  SolverStats current_stats() const;
  SimulationResult result(bool move_samples);
};

Simulator::Impl::Impl(std::shared_ptr<const Model> m, const SimulationOptions& o)
    : model(std::move(m)), opt(o), measures(model->scenario()) {
  ctx.model = model.get();
  interpolant.m = this;
  build_solver();
  start();
}

// the SUNDIALS objects for the model's state size: CVODE BDF with a dense Newton
// solver, the analytic Jacobian, the root functions and the energy quadratures
void Simulator::Impl::build_solver() {
  const int n = model->state_size();
  check_setup(SUNContext_Create(nullptr, &sun.sunctx), "SUNContext_Create");
  sun.y = N_VNew_Serial(n, sun.sunctx);
  sun.abstol = N_VNew_Serial(n, sun.sunctx);
  sun.mem = CVodeCreate(CV_BDF, sun.sunctx);
  sun.A = SUNDenseMatrix(n, n, sun.sunctx);
  sun.LS = SUNLinSol_Dense(sun.y, sun.A, sun.sunctx);
  sun.energy = N_VNew_Serial(energy_terms(*model), sun.sunctx);
  if (!sun.y || !sun.abstol || !sun.mem || !sun.A || !sun.LS || !sun.energy)
    throw std::runtime_error("cannot allocate the CVODE solver");
  // CVODE's arithmetic compiled with the project, the same to the bit (sundials_kernels.hpp);
  // CVODE's own vectors, cloned from these two, inherit the operations
  use_compiled_vector_ops(sun.y);
  use_compiled_vector_ops(sun.energy);
  // the slewing crane's error test weighs the planar entries as the planar run's does
  if (ctx.slew_chambers() && ctx.load_sensing())
    use_norm_per_load_sensing_entry(sun.y);
  else if (ctx.slew_chambers())
    use_norm_per_compressible_entry(sun.y);
  else if (ctx.slewing())
    use_norm_per_planar_entry(sun.y);
  use_compiled_dense_matrix_ops(sun.A);
  use_compiled_dense_solver(sun.LS);
  sun.y_out = N_VClone(sun.y);
  sun.y_now = N_VClone(sun.y);
  sun.y_measure = N_VClone(sun.y);
  sun.energy_out = N_VClone(sun.energy);
  sun.energy_now = N_VClone(sun.energy);
  if (!sun.y_out || !sun.y_now || !sun.y_measure || !sun.energy_out || !sun.energy_now)
    throw std::runtime_error("cannot allocate the CVODE solver");
  y = N_VGetArrayPointer(sun.y);
  energy = N_VGetArrayPointer(sun.energy);
  N_VConst(0.0, sun.y);
  check_setup(CVodeInit(sun.mem, rhs, 0.0, sun.y), "CVodeInit");
  check_setup(CVodeSetUserData(sun.mem, &ctx), "CVodeSetUserData");
  check_setup(CVodeSetErrHandlerFn(sun.mem, on_error, &ctx), "CVodeSetErrHandlerFn");
  set_tolerances();
  check_setup(CVodeSetLinearSolver(sun.mem, sun.LS, sun.A), "CVodeSetLinearSolver");
  // the energy account as quadratures: integrated with the state's steps, not part of
  // its error test, so that the steps (and every other output) are the same without it
  N_VConst(0.0, sun.energy);
  if (opt.energy_account) {
    check_setup(CVodeQuadInit(sun.mem, energy_rhs, sun.energy), "CVodeQuadInit");
    check_setup(CVodeSetQuadErrCon(sun.mem, SUNFALSE), "CVodeSetQuadErrCon");
  }
  // every model has an analytic Jacobian; without it CVODE takes difference quotients
  if (opt.analytic_jacobian) check_setup(CVodeSetJacFn(sun.mem, jacobian), "CVodeSetJacFn");
  // the drive's damping changes like 1/Q while a spool opens and like 1/sqrt(s) with
  // the load, so a Jacobian kept from earlier steps misstates the stiffness and lets
  // Newton stop before it has converged: a fresh Jacobian at every step costs less than
  // the error-test failures it prevents (docs/MODEL.md §8). The compressible model keeps
  // CVODE's reuse: a Jacobian every step costs it more than it saves (docs/MODEL.md §17)
  if (!ctx.compressible()) {
    check_setup(CVodeSetJacEvalFrequency(sun.mem, 1), "CVodeSetJacEvalFrequency");
    check_setup(CVodeSetLSetupFrequency(sun.mem, 1), "CVodeSetLSetupFrequency");
  }
}

// the tolerances and the step limit of the model's solver settings; the work state W is
// in joules: its absolute tolerance is scaled by a typical force; pressures by the supply
void Simulator::Impl::set_tolerances() {
  const SolverSettings& ss = solver();
  const Scenario& s = scenario();
  const int n = model->state_size();
  double* at = N_VGetArrayPointer(sun.abstol);
  for (int k = 0; k < 8; ++k) at[k] = ss.atol;
  at[8] = ss.atol * s.crane.hydraulics.pn * s.crane.cylinders[0].area;
  // the chamber pressures: the cylinders' six, the pump line's, the slew drive's two
  const int h = ctx.hydraulics_at();
  for (int k = kStateSize; k < n; ++k) {
    const bool pressure = (k >= h && k < h + 6) || (ctx.load_sensing() && k == ctx.pump_at()) ||
                          (ctx.slew_chambers() && k >= kSlewChambers && k < kSlewChambers + 2);
    at[k] = ctx.compressible() && pressure ? ss.atol * s.crane.hydraulics.pn : ss.atol;
  }
  check_setup(CVodeSVtolerances(sun.mem, ss.rtol, sun.abstol), "CVodeSVtolerances");
  check_setup(CVodeSetMaxNumSteps(sun.mem, ss.max_steps), "CVodeSetMaxNumSteps");
}

// t = 0: the initial state, the model's schedules, the first sample, the first segment
void Simulator::Impl::start() {
  const Scenario& s = scenario();
  const SolverSettings& ss = solver();
  for (int i = 0; i < 3; ++i) {
    ctx.spools[i] = s.crane.cylinders[i].spool;
    ctx.targets[i] = s.crane.cylinders[i].close_at;
    followed[i] = ctx.spools[i].points;
    commanded[i] = false;
  }
  ctx.slew_spool = s.slewing.drive.spool;
  slew_commanded = false;
  ctx.last_error.clear();
  const InitialState& x0 = s.initial;
  const double init[kStateSize] = {x0.alpha,     x0.beta,     x0.u3,     x0.nu, x0.alpha_dot,
                                   x0.beta_dot, x0.u3_dot, x0.nu_dot, 0.0};
  std::copy(init, init + kStateSize, y);
  if (ctx.slewing()) {
    y[kSlewStates] = x0.phi;
    y[kSlewStates + 1] = x0.psi;
    y[kSlewStates + 2] = x0.phi_dot;
    y[kSlewStates + 3] = x0.psi_dot;
  }
  // the compressible model starts from the chamber pressures that hold the start pose
  if (ctx.compressible()) {
    // (y holds the slewing crane's thirteen mechanical states by now)
    const std::array<double, kHydraulicStates> h = initial_hydraulic_states(s, model->chambers(), y);
    std::copy(h.begin(), h.end(), y + ctx.hydraulics_at());
    if (ctx.slew_chambers()) {
      const std::array<double, 3> w = initial_slew_states(s, y);
      std::copy(w.begin(), w.end(), y + kSlewChambers);
    }
    // the load-sensing pump line idle over the start's load (35.2), the highest of the
    // sections' (p_LS does not depend on p_P)
    if (ctx.load_sensing()) {
      y[ctx.pump_at()] = s.crane.hydraulics.tank_pressure;
      Evaluation e;
      ctx.evaluate_at(0.0, y, e);
      y[ctx.pump_at()] = idle_pressure(s.crane.hydraulics, e.load_pressure);
    }
  }
  N_VConst(opt.energy_account ? 0.0 : kNaN, sun.energy);
  energy_behind = false;
  N_VConst(kNaN, sun.energy_out);
  t = t_int = 0.0;
  pending_root = false;
  n_grid = static_cast<long>(std::floor(ss.t_end / ss.output_dt * (1.0 + 1e-12)));
  n_out = n_grid + (grid_time(n_grid) < ss.t_end * (1.0 - 1e-12) ? 2 : 1);
  k_next = 1;
  steps_since_output = 0;
  samples.clear();
  last_record_t = -std::numeric_limits<double>::infinity();
  if (opt.record_samples) samples.reserve(static_cast<std::size_t>(n_out));
  status = {StopReason::running, 0.0, {}, "running"};
  stats = SolverStats{};
  wall_s = 0.0;
  measures.reset(s);
  fed_t = 0.0;
  reinit(0.0);
  begin_segment(0.0, true);
  record(0.0, y, energy);
}

void Simulator::Impl::reinit(double at) {
  ctx.forget();
  fetch_energy();
  CVodeReInit(sun.mem, at, sun.y);
  if (opt.energy_account) CVodeQuadReInit(sun.mem, sun.energy);
}

// the root functions for the targets still armed
void Simulator::Impl::arm_targets() {
  ctx.n_armed = 0;
  for (int i = 0; i < 3; ++i)
    if (ctx.targets[i].enabled()) ctx.armed[ctx.n_armed++] = i;
  // the slew's end stops, while its valve is open (a shut one holds phi: rigidly, or on
  // the compressible model by its trapped oil)
  ctx.n_stops = 0;
  if (ctx.slewing() && ctx.open[kSlewValve])
    for (const double stop : {scenario().slewing.phi_min, scenario().slewing.phi_max})
      if (std::isfinite(stop)) ctx.stops[ctx.n_stops++] = stop;
  CVodeRootInit(sun.mem, kGeometricRoots + ctx.n_armed + ctx.n_stops, roots);
}

// true when CVODE may go on at t0 with the history of its steps before it: the options
// want it for this model (SimulationOptions::ramp_continuation), it stands exactly at
// t0, every opening is continuous there (the caller's word: `may_continue`), no valve
// changes its state and no target is armed (a target is enabled only by start(), and
// every enabled one is armed, so n_armed counts them, or more after a command dropped one
// since: its root function is gone only after a restart). Then the right-hand side only changes its
// slope in time at t0 (a ramp's corner), which CVODE's error test follows at less cost
// than a restart from order 1 (docs/CONTROL.md §6).
bool Simulator::Impl::continues_at(double t0, const ValveStates& open) const {
  const bool wanted = opt.ramp_continuation == RampContinuation::always ||
                      (opt.ramp_continuation == RampContinuation::automatic && ctx.compressible());
  return wanted && t_int == t0 && open == ctx.open && ctx.n_armed == 0;
}

// true when no valve but one following a command has a corner at `corner`: then the
// corner is the end of a commanded ramp, where the opening is continuous
bool Simulator::Impl::only_ramp_ends_at(double corner) const {
  for (int i = 0; i < 3; ++i) {
    if (commanded[i]) continue;
    for (const SpoolPoint& p : ctx.spools[i].points)
      if (same_time(p.t, corner)) return false;
  }
  if (ctx.slewing() && !slew_commanded)
    for (const SpoolPoint& p : ctx.slew_spool.points)
      if (same_time(p.t, corner)) return false;
  return true;
}

// a segment of the time axis starts at t0: it runs to the next corner of the schedules,
// with the valves' states over it; CVODE stops exactly there. Not the first: CVODE
// restarts at t0, and valves that close here stop their rods by an impulse along the
// held coordinates; or, where the caller says the openings are continuous at t0 and
// `continues_at` allows it, CVODE goes on without a restart
void Simulator::Impl::begin_segment(double t0, bool first, bool may_continue) {
  const Deadbands overlaps = scenario_deadbands(scenario());
  seg_end = next_corner(ctx.spools, t0, solver().t_end, overlaps);
  const double slew_deadband = scenario().slewing.drive.deadband;
  if (ctx.slewing()) seg_end = next_corner(ctx.slew_spool, slew_deadband, t0, seg_end);
  ValveStates open = valve_states(ctx.spools, t0, seg_end, overlaps);
  if (ctx.slewing()) open[kSlewValve] = valve_state(ctx.slew_spool, slew_deadband, t0, seg_end);
  continued = !first && may_continue && continues_at(t0, open);
  if (continued) {
    ++stats.continued;
    CVodeSetStopTime(sun.mem, seg_end);
    feed_point(t0);
    return;
  }
  // every other segment counts as one start in the statistics
  ++stats.restarts;
  if (!first) {
    add_counters(sun.mem, stats);
    // (in the compressible model a closed valve traps the oil: no constraint, no impulse)
    bool closing = false;
    for (int i = 0; i < 4; ++i) closing |= ctx.open[i] && !open[i] && !ctx.compressible();
    ctx.open = open;
    if (closing && ctx.slewing()) {
      // the six coordinates: a shut slew valve stops phi as a closed cylinder its rod
      const Scenario& sc = scenario();
      const Vec6 q = slewing_coordinates(y), v0 = slewing_rates(y);
      const Vec6 v = lock_velocities(sc, ctx.open, q, v0);
      for (int k = 0; k < 4; ++k) y[4 + k] = v[k];
      y[kSlewStates + 2] = v[kPhi];
      y[kSlewStates + 3] = v[kPsi];
      stats.lock_loss_J += slewing_kinetic_energy(sc.crane, sc.slewing, q, v0) -
                           slewing_kinetic_energy(sc.crane, sc.slewing, q, v);
    } else if (closing) {
      const Vec4 q(y[0], y[1], y[2], y[3]), v0(y[4], y[5], y[6], y[7]);
      const Vec4 v = lock_velocities(scenario(), ctx.open, q, v0);
      for (int k = 0; k < 4; ++k) y[4 + k] = v[k];
      // the kinetic energy the impulse takes out, kept so that E - E0 = W - losses
      stats.lock_loss_J += kinetic_energy(scenario().crane, q, v0) - kinetic_energy(scenario().crane, q, v);
    }
    reinit(t0);
  } else {
    ctx.open = open;
  }
  ctx.forget();
  arm_targets();
  CVodeSetStopTime(sun.mem, seg_end);
  feed_point(t0);
}

// moves CVODE to the simulator's time: the interpolated state becomes CVODE's, to
// restart there
void Simulator::Impl::sync() {
  if (synced()) return;
  N_VScale(1.0, sun.y_now, sun.y);
  N_VScale(1.0, sun.energy_now, sun.energy);
  energy_behind = false;
  t_int = t;
  pending_root = false;
}

// a command at t: CVODE restarts here with the new plan, or goes on where the command
// is `continuous` and begin_segment allows it (the measures take the run up to t from
// the old one)
void Simulator::Impl::restart_here(bool continuous) {
  feed_to(t);
  const bool at_cvode_time = synced();
  sync();
  begin_segment(t, false, continuous && at_cvode_time);
  // commands at t = 0 replace the start's sample: a run's sample at t = 0 is that of
  // the valves' plan from t = 0 on, the commanded one
  if (t == 0.0 && opt.record_samples && samples.size() == 1 && !pipeline.active()) {
    samples.pop_back();
    record(0.0, y, energy);
  }
}

void Simulator::Impl::stop(StopReason r, std::string msg, std::string flag) {
  status = {r, t, std::move(flag), std::move(msg)};
}

// grid times that rounding put at or behind CVODE's time (a corner or a target a few
// ulps past a grid point), up to `limit`: recorded with CVODE's state instead of asking
// for a time it has passed
void Simulator::Impl::record_grid_times_reached(double limit) {
  while (opt.record_samples && k_next < n_out && grid_time(k_next) <= t_int + kTimeEps * (1.0 + t_int) &&
         grid_time(k_next) <= limit) {
    record(t_int, y, energy);
    ++k_next;
  }
}

// one step towards the corner; the grid times the step passed (before a root, if it
// found one), up to `limit`, are sampled from CVODE's interpolant. Returns CVODE's flag.
int Simulator::Impl::step(double limit) {
  const int flag = CVode(sun.mem, seg_end, sun.y, &t_int, CV_ONE_STEP);
  ++steps_since_output;
  if (flag < 0) return flag;
  if (opt.energy_account) energy_behind = true;
  record_interpolated(limit);
  return flag;
}

// the grid times strictly before CVODE's time, up to `limit`, from the interpolant of
// its last step
void Simulator::Impl::record_interpolated(double limit) {
  while (opt.record_samples && k_next < n_out && grid_time(k_next) < t_int - kTimeEps * (1.0 + t_int) &&
         grid_time(k_next) <= limit) {
    const double tk = grid_time(k_next);
    CVodeGetDky(sun.mem, tk, 0, sun.y_out);
    if (opt.energy_account && opt.sample_energy) CVodeGetQuadDky(sun.mem, tk, 0, sun.energy_out);
    record(tk, N_VGetArrayPointer(sun.y_out), N_VGetArrayPointer(sun.energy_out));
    ++k_next;
    steps_since_output = 0;
  }
}

// the root CVODE returned at t_int: targets reached and no geometric limit start their
// valves' closing ramps and restart CVODE there; a geometric limit ends the run
void Simulator::Impl::handle_root() {
  pending_root = false;
  t = t_int;
  feed_to(t);
  const int* found = root_found;
  const bool geometric = found[0] || found[1] || found[2];
  // the slew at an end stop: its valve shuts there by a step, which locks phi (the
  // impulse of begin_segment), and stays shut
  bool at_stop = false;
  for (int j = 0; j < ctx.n_stops; ++j) at_stop |= found[kGeometricRoots + ctx.n_armed + j] != 0;
  bool target = false;
  for (int j = 0; j < ctx.n_armed; ++j)
    if (found[kGeometricRoots + j]) {
      // the target reached: the valve closes over its ramp from here
      const int i = ctx.armed[j];
      command(i, 0.0, ctx.targets[i].ramp);
      target = true;
    }
  if (at_stop && !geometric) {
    ctx.forget();
    ctx.slew_spool.points = {{t, 0.0}};
    begin_segment(t, false);
    return;
  }
  if (target && !found[0] && !found[1] && !found[2]) {
    // the closing valve is still open over the new segment: no impulse
    add_counters(sun.mem, stats);
    reinit(t);
    ++stats.restarts;
    seg_end = next_corner(ctx.spools, t, solver().t_end, scenario_deadbands(scenario()));
    arm_targets();
    CVodeSetStopTime(sun.mem, seg_end);
    return;
  }
  // a geometric limit: record the state there and end the run
  record(t, y, energy);
  status = geometric_stop(found, t, y);
}

// valve i's schedule from `at` on is `from_now`; the followed record keeps what came before
void Simulator::Impl::plan(int i, std::vector<SpoolPoint> from_now, double at) {
  std::vector<SpoolPoint>& f = followed[i];
  while (!f.empty() && f.back().t > at) f.pop_back();
  f.push_back({at, ctx.spools[i].opening(at)});
  f.insert(f.end(), from_now.begin(), from_now.end());
}

// valve i from t on: its spool runs linearly from its opening at t to `to` over `ramp`
// seconds (0: a step) and holds it; the rest of its schedule and its target are dropped
void Simulator::Impl::command(int i, double to, double ramp) {
  ctx.forget();
  SpoolSchedule& sp = ctx.spools[i];
  const double from = sp.opening(t);
  plan(i, {{t + ramp, to}}, t);
  commanded[i] = true;
  if (ramp > 0.0)
    sp.points = {{t, from}, {t + ramp, to}};
  else
    sp.points = {{t, to}};
  ctx.targets[i] = TargetClose{};
}

// true when valve i holds `opening` from t on: no target armed and no corner ahead
bool Simulator::Impl::holds(int i, double opening) const {
  if (ctx.targets[i].enabled()) return false;
  const SpoolSchedule& sp = ctx.spools[i];
  if (sp.opening(t) != opening) return false;
  for (const SpoolPoint& p : sp.points)
    if (p.t > t && p.opening != opening) return false;
  return true;
}

// the slew valve from t on, as command() a cylinder's (the slewing crane)
void Simulator::Impl::command_slew(double to, double ramp) {
  ctx.forget();
  SpoolSchedule& sp = ctx.slew_spool;
  const double from = sp.opening(t);
  slew_commanded = true;
  if (ramp > 0.0)
    sp.points = {{t, from}, {t + ramp, to}};
  else
    sp.points = {{t, to}};
}

// true when the slew valve holds `opening` from t on: no corner ahead
bool Simulator::Impl::slew_holds(double opening) const {
  const SpoolSchedule& sp = ctx.slew_spool;
  if (sp.opening(t) != opening) return false;
  for (const SpoolPoint& p : sp.points)
    if (p.t > t && p.opening != opening) return false;
  return true;
}

void Simulator::Impl::complete() {
  // a final point between grid points is recorded once
  t = t_int;
  feed_to(t);
  if (opt.record_samples && last_record_t < t) record(t, y, energy);
  stop(StopReason::completed, fmt::format("completed at t = {:.6g} s", t));
}

// the samples of an advance to `target` on worker threads, when it passes enough
// output times to pay for them: room for every grid time up to the target and the
// final point of a run that ends (more would be built on this thread)
void Simulator::Impl::start_pipeline(double target) {
  // (fewer output times: starting and joining the threads would take much of what they save)
  constexpr long kPipelineMin = 256;
  // (the slewing crane's samples are built on this thread: the captures hold three drives' energies)
  if (!opt.record_samples || opt.sample_threads == 1 || finished() || ctx.slewing()) return;
  const double span = (target - t) / solver().output_dt;
  const long room = std::min(n_out - k_next, static_cast<long>(std::min(span, double(n_out))) + 2) + 2;
  if (room < kPipelineMin) return;
  const int workers = static_cast<int>(worker_threads(opt.sample_threads, static_cast<std::size_t>(room))) - 1;
  if (workers < 1) return;
  pipeline.start(scenario(), &model->chambers(), &model->support_polygon(), opt.sample_loads, samples, static_cast<std::size_t>(room),
                 workers);
}

RunStatus Simulator::Impl::advance_to(double target) {
  const auto wall0 = std::chrono::steady_clock::now();
  start_pipeline(target);
  // the pipeline's samples are all built when this returns, or throws
  struct Finish {
    SamplePipeline& p;
    ~Finish() {
      if (!p.active()) return;
      try {
        p.finish();
      } catch (...) {
        // (the exception that is propagating is the one to see)
      }
    }
  } finish_samples{pipeline};
  const double t_end = solver().t_end;
  const double eps = kTimeEps * (1.0 + target);
  while (!finished()) {
    // grid times CVODE has passed, up to the target (left by an earlier call that
    // stopped short of CVODE's time), from the interpolant of its last step
    record_interpolated(target);
    // a root CVODE found past the previous target time, now reached
    if (pending_root && t_int <= target + eps) {
      handle_root();
      continue;
    }
    // CVODE past the target: the state there from its interpolant
    if (t_int > target + eps) {
      CVodeGetDky(sun.mem, target, 0, sun.y_now);
      if (opt.energy_account)
        CVodeGetQuadDky(sun.mem, target, 0, sun.energy_now);
      else
        N_VConst(kNaN, sun.energy_now);
      t = target;
      break;
    }
    // the corner that ends the segment: the end of the run, or the next segment
    if (t_int >= seg_end || same_time(t_int, seg_end)) {
      // CVODE a rounding short of the corner: grid times it has reached are sampled
      // before the restart, with the valves as they were (one at a corner itself after it)
      if (t_int < seg_end) {
        t = t_int;
        record_grid_times_reached(target);
      }
      if (seg_end >= t_end) {
        complete();
        break;
      }
      const double corner = seg_end;
      feed_to(t_int);
      // (CVODE a rounding short of the corner cannot go on from there)
      const bool at_corner = t_int == corner;
      t = t_int = corner;
      begin_segment(corner, false, at_corner && only_ramp_ends_at(corner));
      continue;
    }
    t = t_int;
    feed_to(t_int);
    record_grid_times_reached(target);
    if (same_time(t_int, target)) break;
    // one more step towards the corner
    if (opt.stop_flag && *opt.stop_flag) {
      stop(StopReason::interrupted, fmt::format("interrupted at t = {:.6g} s", t));
      break;
    }
    const int flag = step(target);
    if (flag < 0 && continued) {
      // the history CVODE went on with failed it (the corrector at a ramp's corner where
      // the drive is very stiff): a restart from its last step, once
      // (the energy integrals there come with the restart: reinit fetches them)
      CVodeGetCurrentTime(sun.mem, &t_int);
      CVodeGetDky(sun.mem, t_int, 0, sun.y);
      t = t_int;
      begin_segment(t_int, false);
      continue;
    }
    if (flag < 0) {
      CVodeGetCurrentTime(sun.mem, &t_int);
      t = t_int;
      stop(StopReason::solver_failure,
           fmt::format("CVODE failed at t = {:.6g} s: {}", t, ctx.last_error), flag_name(flag));
      break;
    }
    // solver.max_steps bounds the work between two outputs, as CVODE's own limit
    // would in its normal mode
    if (steps_since_output > solver().max_steps) {
      t = t_int;
      stop(StopReason::solver_failure,
           fmt::format("CVODE failed at t = {:.6g} s: more than solver.max_steps = {} "
                       "steps since the last output",
                       t, solver().max_steps),
           "CV_TOO_MUCH_WORK");
      break;
    }
    // a root: handled at the top of the loop (at once, unless it lies past the target)
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(sun.mem, root_found);
      pending_root = true;
    }
  }
  if (pipeline.active()) pipeline.finish();
  if (!finished()) status = {StopReason::running, t, {}, "running"};
  wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return status;
}

SolverStats Simulator::Impl::current_stats() const {
  SolverStats st = stats;
  add_counters(sun.mem, st);
  st.wall_time_s = wall_s;
  return st;
}

SimulationResult Simulator::Impl::result(bool move_samples) {
  SimulationResult r;
  if (move_samples)
    r.samples = std::move(samples);
  else
    r.samples = samples;
  r.status = status;
  r.stats = current_stats();
  const double* en = energy_now();
  for (int i = 0; i < 3; ++i) r.energy[i] = EnergyFlows::from_array(en + i * EnergyFlows::kTerms);
  if (ctx.slewing()) r.slew_energy = EnergyFlows::from_array(en + kEnergyTerms);
  if (ctx.load_sensing()) r.pump_energy = EnergyFlows::from_array(en + pump_energy_at(ctx));
  r.mechanical_energy_change = kNaN;
  if (opt.energy_account && ctx.slewing()) {
    const Scenario& sc = scenario();
    const InitialState& x0 = sc.initial;
    const double* yy = state_now();
    const double y0[kSlewingStateSize] = {x0.alpha, x0.beta, x0.u3, x0.nu, x0.alpha_dot, x0.beta_dot, x0.u3_dot,
                                          x0.nu_dot, 0.0, x0.phi, x0.psi, x0.phi_dot, x0.psi_dot};
    const auto energy_of = [&](const double* state) {
      const Vec6 q = slewing_coordinates(state);
      return slewing_kinetic_energy(sc.crane, sc.slewing, q, slewing_rates(state)) +
             slewing_potential_energy(sc.crane, sc.slewing, q);
    };
    r.mechanical_energy_change = energy_of(yy) - energy_of(y0);
  } else if (opt.energy_account) {
    const InitialState& x0 = scenario().initial;
    const Crane& c = scenario().crane;
    const double* yy = state_now();
    const Vec4 q0(x0.alpha, x0.beta, x0.u3, x0.nu);
    const Vec4 v0(x0.alpha_dot, x0.beta_dot, x0.u3_dot, x0.nu_dot);
    const Vec4 q(yy[0], yy[1], yy[2], yy[3]), v(yy[4], yy[5], yy[6], yy[7]);
    r.mechanical_energy_change = kinetic_energy(c, q, v) + potential_energy(c, q) -
                                 kinetic_energy(c, q0, v0) - potential_energy(c, q0);
  }
  r.followed_schedules = followed;
  if (opt.measure) {
    // the run up to t; a piece of CVODE's last step before t is taken on a copy
    RunTotals totals{r.energy, r.mechanical_energy_change, r.stats.lock_loss_J, ctx.slewing(), r.slew_energy};
    totals.load_sensing = ctx.load_sensing();
    totals.pump_energy = r.pump_energy;
    const MeasureRequest request{.loads = true, .energy = opt.energy_account};
    if (fed_t < t) {
      MeasureAccumulator upto_t = measures;
      CVodeGetDky(sun.mem, t, 0, sun.y_measure);
      upto_t.add_stretch(measure_point(t, N_VGetArrayPointer(sun.y_measure)), interpolant);
      r.measures = std::make_shared<const Measures>(upto_t.finish(totals, request));
    } else {
      r.measures = std::make_shared<const Measures>(measures.finish(totals, request));
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// the public face

Simulator::Simulator(std::shared_ptr<const Model> model, const SimulationOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const Model& Simulator::model() const { return *impl_->model; }
const std::shared_ptr<const Model>& Simulator::model_ptr() const { return impl_->model; }

RunStatus Simulator::advance_to(double t) {
  Impl& m = *impl_;
  if (m.finished()) return m.status;
  const double t_end = m.solver().t_end;
  if (!std::isfinite(t) || t < m.t || t > t_end * (1.0 + kTimeEps) + kTimeEps)
    throw InputError("simulator", "t", fmt::format("{}", t),
                     fmt::format("the time to advance to must lie in [{}, {}] s (now to solver.t_end)",
                                 m.t, t_end));
  return m.advance_to(std::min(t, t_end));
}

double Simulator::time() const { return impl_->t; }
const RunStatus& Simulator::status() const { return impl_->status; }
bool Simulator::finished() const { return impl_->finished(); }

std::vector<double> Simulator::state() const {
  const double* y = impl_->state_now();
  return std::vector<double>(y, y + impl_->model->state_size());
}

Sample Simulator::sample() const {
  const Impl& m = *impl_;
  return m.make(m.t, m.state_now(), m.energy_now(), true);
}

namespace {

// a cylinder by its number, 1, 2 or 3, as the scenario's [cylinderN] tables name it
std::size_t cylinder_index(int cylinder) {
  if (cylinder < 1 || cylinder > 3)
    throw InputError("simulator", "cylinder", std::to_string(cylinder), "must be 1, 2 or 3");
  return static_cast<std::size_t>(cylinder - 1);
}

}  // namespace

double Simulator::opening(int cylinder) const { return impl_->ctx.spools[cylinder_index(cylinder)].opening(impl_->t); }

double Simulator::slew_opening() const {
  const Impl& m = *impl_;
  if (!m.ctx.slewing())
    throw InputError("simulator", "valve", "slew", "the planar crane has no slew valve (give a [slewing] table)");
  return m.ctx.slew_spool.opening(m.t);
}

void Simulator::set_valve(int cylinder, double opening, double ramp) {
  ValveCommands c;
  c[cylinder_index(cylinder)] = opening;
  set_valves(c, ramp);
}

void Simulator::set_valves(const ValveCommands& openings, double ramp) {
  Impl& m = *impl_;
  for (const std::optional<double>& o : openings)
    if (o && (!std::isfinite(*o) || *o < -1.0 || *o > 1.0))
      throw InputError("simulator", "opening", fmt::format("{}", *o),
                       "must be in [-1, 1] (negative: the other way)");
  if (!std::isfinite(ramp) || ramp < 0.0)
    throw InputError("simulator", "ramp", fmt::format("{}", ramp), "must be >= 0 s");
  const std::optional<double>& slew = openings[kSlewValve];
  if (slew && !m.ctx.slewing())
    throw InputError("simulator", "opening", fmt::format("{}", *slew),
                     "a command to the slew valve needs a slewing crane (a [slewing] table)");
  if (m.finished())
    throw InputError("simulator", "t", fmt::format("{}", m.t),
                     fmt::format("the run has ended ({}): reset it first", m.status.message));
  // the valves whose plan changes (a step to the opening a valve holds changes
  // nothing); none: no restart
  std::array<bool, 3> change{};
  bool any = false;
  for (int i = 0; i < 3; ++i) any |= change[i] = openings[i] && !(ramp == 0.0 && m.holds(i, *openings[i]));
  const bool change_slew = slew && !(ramp == 0.0 && m.slew_holds(*slew));
  any |= change_slew;
  if (!any) return;
  // the new schedules from now on, then one restart for them all
  for (int i = 0; i < 3; ++i)
    if (change[i]) m.command(i, *openings[i], ramp);
  if (change_slew) m.command_slew(*slew, ramp);
  // a ramp starts from the present opening: continuous, so CVODE may go on
  m.restart_here(ramp > 0.0);
}

void Simulator::reset() { impl_->start(); }

void Simulator::reset(std::shared_ptr<const Model> model) { reset(std::move(model), impl_->opt); }

void Simulator::reset(std::shared_ptr<const Model> model, const SimulationOptions& options) {
  Impl& m = *impl_;
  // the solver is set up for a state size, a Jacobian and the energy quadratures: a
  // change of any of them builds it anew
  if (model->state_size() != m.model->state_size() ||
      options.analytic_jacobian != m.opt.analytic_jacobian ||
      options.energy_account != m.opt.energy_account) {
    impl_ = std::make_unique<Impl>(std::move(model), options);
    return;
  }
  m.model = std::move(model);
  m.opt = options;
  m.ctx.model = m.model.get();
  m.set_tolerances();
  m.start();
}

const std::vector<Sample>& Simulator::samples() const { return impl_->samples; }
SolverStats Simulator::stats() const { return impl_->current_stats(); }
std::array<std::vector<SpoolPoint>, 3> Simulator::followed_schedules() const {
  return impl_->followed;
}
SimulationResult Simulator::result() const { return impl_->result(false); }
SimulationResult Simulator::take_result() { return impl_->result(true); }

}  // namespace jibsim
