// bench_jibsim.cpp - Google Benchmark suite of the simulator, apart from the tests and
// never in the pass/fail path.
//
// What is measured, on the paper's scenario (scenarios/paper2020.toml):
//   Rhs            one right-hand-side evaluation (evaluate.hpp), all valves open,
//                  at the state of t = 0.2 s; counter allocs_per_call
//   Jacobian/DQ    the 9 x 9 Jacobian by forward difference quotients from 1 + 9
//                  right-hand sides, CVODE's dense increments
//   Jacobian/Analytic  evaluate + rhs_jacobian (what CVODE's Jacobian callback does)
//   MechanicsTerms M, h, G at one state: mechanics_terms (planar) against slewing_terms
//   PaperRun       the 10 s run at rtol 1e-8, with and without samples, with the
//                  analytic and the difference-quotient Jacobian
//   CompressibleRun   the 10 s run with [hydraulics] model = "compressible" (18
//                  states), no samples, with the analytic and the difference-quotient
//                  Jacobian
//   TrajectoryCsv  trajectory.csv's text of the paper's run on 1 and 2 threads (the run
//                  outside the timing)
//   ClosedLoopCost  a 10 s run of scenarios/paper2020_tip_control.toml under its tip law
//                  against the same crane open loop, with measures, on the compressible
//                  model and on the paper's drive with overlap and relief
//   SlewingCost    scenarios/paper2020_slewing.toml against the same scenario without
//                  its [slewing] table (the planar paper run), with measures
//   ClosedValveSwing  all spools [[0, 0]], cargo released at nu = 0.3 rad, 10 s
//   SweepThroughput   16 paper-size cases through io::run_sweep on 1 and 2 threads, at
//                  rtol 1e-8 and at the sweep tolerance rtol 1e-7
//   SweepCaseCost  the same 16 cases: their runs alone, sweep::run_cases, io::run_sweep
//   LoadChart      the default load chart of the paper's crane (charts.hpp: 41 x 41 x 5
//                  poses, two holding_forces each), target under 1 s
//   RangeChart     the default working-range diagram (the load chart and two outlines
//                  of 72 sectors)
//   MoveFactor     the standard move's dynamic factor of the paper's case (the
//                  iteration m <- static / k(m), a 10 s run each)
//   DesignObjective  one evaluation of `jibsim optimize` for a design objective:
//                  linkage.OB set in the paper's crane (with_numbers, validate), its
//                  default load chart and full_outreach_capacity, no run
// Counters: steps, rhs_evals and jac_evals per run, sim_s_per_wall_s (simulated
// seconds per wall second), allocs_per_rhs / allocs_per_run (operator new calls,
// counted by the replaced global operator new below; C allocations inside
// SUNDIALS, which use malloc, are not seen).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "ode/evaluate.hpp"
#include "jibsim/studies/charts.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/sim/simulator.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/io/sweep_shard.hpp"
#include "jibsim/studies/sweep.hpp"

// ---------------------------------------------------------------------------------------
// counting heap allocations: every operator new of the process goes through here

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace jibsim;

constexpr ValveStates kAllOpen{1, 1, 1};
constexpr double kStateTime = 0.2;  // mid-run state for the single evaluations [s]

// the paper's scenario with overrides, as the tool would build it
Scenario paper(const std::vector<std::string>& overrides = {}) {
  return io::parse_scenario(io::embedded_paper_toml(), "<embedded paper2020>", overrides);
}

// the state vector y = (q, q_dot, W) of the paper's run at kStateTime
std::array<double, kStateSize> paper_state() {
  const SimulationResult r = simulate(paper({"solver.t_end=" + std::to_string(kStateTime)}));
  const Sample& s = r.samples.back();
  return {s.alpha, s.beta, s.u3, s.nu, s.alpha_dot, s.beta_dot, s.u3_dot, s.nu_dot, s.work};
}

// f(t, y) into out, as CVODE's callback computes it
void rhs(const Scenario& s, double t, const double* y, double* out, Evaluation& e) {
  evaluate(s, kAllOpen, t, y, e);
  for (int k = 0; k < 4; ++k) {
    out[k] = e.q_dot[k];
    out[4 + k] = e.q_ddot[k];
  }
  out[8] = e.power;
}

void BM_Rhs(benchmark::State& state) {
  const Scenario s = paper();
  const auto y = paper_state();
  double out[kStateSize];
  Evaluation e;
  const long before = g_allocations.load();
  for (auto _ : state) {
    rhs(s, kStateTime, y.data(), out, e);
    benchmark::DoNotOptimize(out);
  }
  state.counters["allocs_per_call"] =
      static_cast<double>(g_allocations.load() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Rhs);

// forward differences with CVODE's dense increments: sigma_j = max(sqrt(uround) |y_j|,
// min_inc), min_inc from the weighted norm of f (here a fixed small floor)
void BM_JacobianDQ(benchmark::State& state) {
  const Scenario s = paper();
  const auto y0 = paper_state();
  const double sqrt_uround = std::sqrt(2.220446049250313e-16);
  double f0[kStateSize], f1[kStateSize], J[kStateSize][kStateSize];
  Evaluation e;
  const long before = g_allocations.load();
  for (auto _ : state) {
    auto y = y0;
    rhs(s, kStateTime, y.data(), f0, e);
    for (int j = 0; j < kStateSize; ++j) {
      const double inc = std::max(sqrt_uround * std::abs(y[j]), 1e-10);
      const double saved = y[j];
      y[j] += inc;
      rhs(s, kStateTime, y.data(), f1, e);
      for (int i = 0; i < kStateSize; ++i) J[i][j] = (f1[i] - f0[i]) / inc;
      y[j] = saved;
    }
    benchmark::DoNotOptimize(J);
  }
  state.counters["rhs_per_jacobian"] = 1 + kStateSize;
  state.counters["allocs_per_call"] =
      static_cast<double>(g_allocations.load() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_JacobianDQ)->Name("Jacobian/DQ");

void BM_JacobianAnalytic(benchmark::State& state) {
  const Scenario s = paper();
  const auto y = paper_state();
  double J[kStateSize][kStateSize];
  Evaluation e;
  const long before = g_allocations.load();
  for (auto _ : state) {
    evaluate(s, kAllOpen, kStateTime, y.data(), e);
    rhs_jacobian(s, kAllOpen, e, J);
    benchmark::DoNotOptimize(J);
  }
  state.counters["allocs_per_call"] =
      static_cast<double>(g_allocations.load() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_JacobianAnalytic)->Name("Jacobian/Analytic");

// M, h, G at one state: the planar model's mechanics_terms against the slewing crane's
// slewing_terms (6 coordinates), the paper's crane at t = 0.2 s, turning and swung out
void BM_MechanicsTerms(benchmark::State& state) {
  const bool slewing = state.range(0) != 0;
  const Scenario s = paper();
  const auto y = paper_state();
  Slewing sl;
  sl.enabled = true;
  sl.j0 = 400.0;
  sl.offset = 0.35;
  Vec4 q4, qd4;
  for (int k = 0; k < 4; ++k) q4[k] = y[k], qd4[k] = y[4 + k];
  Vec6 q6, qd6;
  q6 << q4, 0.3, 0.05;
  qd6 << qd4, 0.2, 0.1;
  MechanicsTerms planar;
  SlewingTerms turning;
  for (auto _ : state) {
    if (slewing) {
      slewing_terms(s.crane, sl, q6, qd6, turning);
      benchmark::DoNotOptimize(turning);
    } else {
      mechanics_terms(s.crane, q4, qd4, planar);
      benchmark::DoNotOptimize(planar);
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MechanicsTerms)->ArgName("slewing")->Arg(0)->Arg(1);

// one whole run per iteration, with CVODE's effort as counters
void run_benchmark(benchmark::State& state, const Scenario& s, const SimulationOptions& opt) {
  SimulationResult r;
  const long before = g_allocations.load();
  for (auto _ : state) {
    r = simulate(s, opt);
    benchmark::DoNotOptimize(r.samples.data());
  }
  if (!r.status.ok()) state.SkipWithError(r.status.message.c_str());
  const double runs = static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.stats.jac_evals);
  state.counters["allocs_per_run"] = static_cast<double>(g_allocations.load() - before) / runs;
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(s.solver.t_end, benchmark::Counter::kIsIterationInvariantRate);
}

// args: record_samples (0/1), analytic_jacobian (0/1), energy account (0/1), the
// measures taken during the integration (0/1, SimulationOptions::measure)
void BM_PaperRun(benchmark::State& state) {
  const Scenario s = paper();
  SimulationOptions opt;
  opt.record_samples = state.range(0) != 0;
  opt.analytic_jacobian = state.range(1) != 0;
  opt.energy_account = state.range(2) != 0;
  opt.measure = state.range(3) != 0;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_PaperRun)
    ->ArgNames({"record", "analytic", "energy", "measure"})
    ->Args({0, 1, 1, 1})
    ->Args({0, 1, 1, 0})
    ->Args({0, 1, 0, 0})
    ->Args({1, 1, 1, 1})
    ->Args({0, 0, 1, 1})
    ->Args({1, 0, 1, 1})
    ->Unit(benchmark::kMillisecond);

// the paper's run with its 10 001 samples (loads, energies, measures: what `jibsim run`
// asks for) built on `threads` threads (SimulationOptions::sample_threads; 1: on the
// integrating thread); wall time, since the workers' CPU is not the main thread's
void BM_PaperRunSampleThreads(benchmark::State& state) {
  SimulationOptions opt;
  opt.sample_threads = static_cast<int>(state.range(0));
  run_benchmark(state, paper(), opt);
}
BENCHMARK(BM_PaperRunSampleThreads)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// trajectory.csv's text of the paper's run (10 001 rows) on `threads` threads, the run
// itself outside the timing: what `jibsim run` spends on the file before writing it
void BM_TrajectoryCsv(benchmark::State& state) {
  static const SimulationResult r = simulate(paper());
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    io::trajectory_csv_writer(r.samples, static_cast<int>(state.range(0)))(
        [&](std::string_view piece) { bytes += piece.size(); });
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_TrajectoryCsv)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// the paper's run through a Simulator advanced in steps of `period` microseconds (a
// controller's sampling period; 0: one advance_to(t_end)) and reset between runs
// instead of built anew: what a control loop or a sweep thread pays per run
void BM_SimulatorSteps(benchmark::State& state) {
  const auto model = std::make_shared<const Model>(paper());
  SimulationOptions opt;
  opt.record_samples = false;
  opt.energy_account = false;
  Simulator sim(model, opt);
  const double period = state.range(0) * 1e-6, t_end = model->scenario().solver.t_end;
  for (auto _ : state) {
    sim.reset();
    if (period > 0.0)
      for (double t = period; t < t_end; t += period) sim.advance_to(t);
    benchmark::DoNotOptimize(sim.advance_to(t_end));
  }
}
BENCHMARK(BM_SimulatorSteps)->ArgName("period_us")->Arg(0)->Arg(10000)->Arg(1000)->Unit(benchmark::kMillisecond);

// a 10 s closed-loop run of the paper's crane under the tip law at a 10 ms period
// (docs/CONTROL.md): the tip held 0.5 s, then 1 m up in 5 s; no samples, no energy
// account, no measures (as BM_PaperRun/record:0/analytic:1/energy:0/measure:0 and, for
// the compressible model, BM_CompressibleRun/analytic:1/energy:0: the open-loop references).
// args: each command's ramp as a fraction of the period in percent (0: steps); the
// compressible model (0/1); ramp continuation (0: never, 1: automatic, which continues
// in the compressible model only: SimulationOptions::ramp_continuation)
void BM_ClosedLoopRun(benchmark::State& state) {
  Scenario s = state.range(1) != 0 ? paper({"hydraulics.model=\"compressible\""}) : paper();
  s.control.law = ControlLaw::tip;
  s.control.path = {{0.0, 4.9084, -3.9782}, {0.5, 4.9084, -3.9782}, {5.5, 4.9084, -2.9782}};
  s.control.ramp = s.control.period * static_cast<double>(state.range(0)) / 100.0;
  SimulationOptions opt;
  opt.record_samples = false;
  opt.energy_account = false;
  opt.measure = false;
  opt.ramp_continuation = state.range(2) != 0 ? RampContinuation::automatic : RampContinuation::never;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_ClosedLoopRun)
    ->ArgNames({"ramp_pct", "compressible", "continue"})
    ->Args({0, 0, 1})
    ->Args({100, 0, 1})
    ->Args({0, 1, 1})
    ->Args({100, 1, 0})
    ->Args({100, 1, 1})
    ->Unit(benchmark::kMillisecond);

// the cost of closed loop: a 10 s run of scenarios/paper2020_tip_control.toml
// (the tip law at a 10 ms period, ramped commands) against the same crane open loop
// (control.law = "none": the valves on their spool schedules, [[0, 0], [0.1, 1]]), each
// with the measures and the energy account taken as `jibsim run` takes them, no samples.
// args: setup 0, the compressible model as shipped; setup 1, the paper's drive (the
// paper's flows) with a spool overlap of 2 % and the relief cap (docs/MODEL.md (23b),
// (23c)); closed (0/1).
// The ratio is of two rows of one run of the binary (docs/CONTROL.md §7, "Cost").
void BM_ClosedLoopCost(benchmark::State& state) {
  Scenario s = io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_tip_control.toml", {});
  s.solver.t_end = 10.0;
  if (state.range(0) == 1) {
    // the paper's drive with the paper's calibrated flows (the compressible model's are
    // larger and take the open-loop run into cylinder 2's toggle at 7.1 s)
    s.crane.hydraulics.model = HydraulicsModel::paper;
    const Crane paper_crane;
    for (int i = 0; i < 3; ++i) {
      s.crane.cylinders[i].qmax = paper_crane.cylinders[i].qmax;
      s.crane.cylinders[i].deadband = 0.02;
    }
  }
  if (state.range(1) == 0) s.control.law = ControlLaw::none;
  SimulationOptions opt;
  opt.record_samples = false;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_ClosedLoopCost)
    ->ArgNames({"setup", "closed"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// the cost of slewing: scenarios/paper2020_slewing.toml (the paper's motion while the
// column slews, 13 states) against the same scenario without its [slewing] table (the
// planar paper run, 9 states), both at the scenario's tolerance with the measures and
// the energy account as `jibsim run` takes them, no samples. args: slewing (0/1).
// The ratio is of two rows of one run of the binary (docs/PERFORMANCE.md).
void BM_SlewingCost(benchmark::State& state) {
  Scenario s = io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_slewing.toml", {});
  if (state.range(0) == 0) {
    s.slewing.enabled = false;
    s.initial.phi = s.initial.psi = s.initial.phi_dot = s.initial.psi_dot = 0.0;
  }
  SimulationOptions opt;
  opt.record_samples = false;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_SlewingCost)->ArgName("slewing")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// the load-sensing supply against the constant pressure: scenarios/paper2020_load_sensing.toml
// (K = 1: the pump and its compensated sections, 19 states) and the same scenario on the
// constant-pressure supply pn (K = 0: the compressible model's 18 states, the paper's
// compressible run); 10 s with the measures and the energy account, no samples
void BM_LoadSensingCost(benchmark::State& state) {
  Scenario s = io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_load_sensing.toml", {});
  if (state.range(0) == 0) s.crane.hydraulics.supply = Supply::constant_pressure;
  SimulationOptions opt;
  opt.record_samples = false;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_LoadSensingCost)->ArgName("load_sensing")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// args: analytic_jacobian (0/1), energy account (0/1); no samples, no measures
void BM_CompressibleRun(benchmark::State& state) {
  const Scenario s = paper({"hydraulics.model=\"compressible\""});
  SimulationOptions opt;
  opt.record_samples = false;
  opt.measure = false;
  opt.analytic_jacobian = state.range(0) != 0;
  opt.energy_account = state.range(1) != 0;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_CompressibleRun)
    ->ArgNames({"analytic", "energy"})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond);

// args: analytic_jacobian (0/1); no samples
void BM_ClosedValveSwing(benchmark::State& state) {
  const Scenario s = paper({"cylinder1.spool=[[0.0, 0.0]]", "cylinder2.spool=[[0.0, 0.0]]",
                            "cylinder3.spool=[[0.0, 0.0]]", "initial.nu=0.3"});
  SimulationOptions opt;
  opt.record_samples = false;
  opt.analytic_jacobian = state.range(0) != 0;
  run_benchmark(state, s, opt);
}
BENCHMARK(BM_ClosedValveSwing)->ArgName("analytic")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// a sweep of paper-size cases (10 s each, cargo mass varied) into a fresh directory
// per iteration; args: threads, and -log10 of solver.rtol (8: the scenario's 1e-8 with
// atol 1e-10; 7: rtol 1e-7 with atol 1e-9, looser than a
// sweep may be: docs/MODEL.md §8, "Peaks at the start of an opening")
void BM_SweepThroughput(benchmark::State& state) {
  constexpr long kCases = 16;
  sweep::Definition d;
  d.base_source = "<embedded paper2020>";
  d.base_toml = std::string(io::embedded_paper_toml());
  if (state.range(1) == 7) d.base_overrides = {"solver.rtol=1e-7", "solver.atol=1e-9"};
  d.grid.push_back(sweep::parse_grid_axis("crane.m4=300:700:" + std::to_string(kCases)));
  io::parse_sweep_base(d);
  io::SweepOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  const auto root = std::filesystem::temp_directory_path() /
                    ("jibsim_bench_" + std::to_string(std::random_device{}()));
  long iteration = 0;
  for (auto _ : state) {
    const io::SweepSummary sum = io::run_sweep(d, (root / std::to_string(iteration++)).string(), opt);
    if (!sum.complete || sum.failed) state.SkipWithError("sweep incomplete or a case failed");
  }
  std::filesystem::remove_all(root);
  state.counters["cases_per_s"] =
      benchmark::Counter(kCases, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(kCases * 10.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SweepThroughput)
    ->ArgNames({"threads", "rtol_exp"})
    ->Args({1, 8})
    ->Args({2, 8})
    ->Args({1, 7})
    ->Args({2, 7})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// what a sweep case costs beyond its run: the 16 cases of BM_SweepThroughput (rtol 1e-8,
// one thread) as `path` 0, their runs alone (each case's Scenario built outside the
// timing, simulate without samples and measure_run, as run_case does); 1, run_cases in
// memory (the scenarios built by with_numbers, the rows); 2, run_sweep into a directory
// (also the journal, results.csv and sweep.json). The ratios of one run of the binary
// are the overhead of the scenarios and rows, and of the files.
void BM_SweepCaseCost(benchmark::State& state) {
  constexpr long kCases = 16;
  sweep::Definition d;
  d.base_source = "<embedded paper2020>";
  d.base_toml = std::string(io::embedded_paper_toml());
  d.grid.push_back(sweep::parse_grid_axis("crane.m4=300:700:" + std::to_string(kCases)));
  io::parse_sweep_base(d);
  const sweep::CaseScenarios cases(d);
  std::vector<Scenario> scenarios;
  for (long k = 0; k < kCases; ++k) scenarios.push_back(cases.scenario(k));
  const auto root = std::filesystem::temp_directory_path() /
                    ("jibsim_bench_cost_" + std::to_string(std::random_device{}()));
  long iteration = 0;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      SimulationOptions opt;
      opt.record_samples = false;
      for (const Scenario& s : scenarios) benchmark::DoNotOptimize(measure_run(s, simulate(s, opt)));
    } else if (state.range(0) == 1) {
      benchmark::DoNotOptimize(sweep::run_cases(cases));
    } else {
      io::SweepOptions opt;
      opt.threads = 1;
      benchmark::DoNotOptimize(io::run_sweep(d, (root / std::to_string(iteration++)).string(), opt));
    }
  }
  std::filesystem::remove_all(root);
  state.counters["cases_per_s"] = benchmark::Counter(kCases, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SweepCaseCost)->ArgNames({"path"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// the default load chart of the paper's crane: every pose's statics and the envelopes
void BM_LoadChart(benchmark::State& state) {
  const Scenario s = paper_scenario();
  std::size_t poses = 0;
  for (auto _ : state) {
    const LoadChart chart = load_chart(s, ChartGrid{}, "bench");
    poses = chart.poses.size();
    benchmark::DoNotOptimize(chart.curves.data());
  }
  state.counters["poses"] = double(poses);
}
BENCHMARK(BM_LoadChart)->Unit(benchmark::kMillisecond);

void BM_RangeChart(benchmark::State& state) {
  const Scenario s = paper_scenario();
  for (auto _ : state) {
    const RangeChart chart = range_chart(s, ChartGrid{}, 72, "bench");
    benchmark::DoNotOptimize(chart.cargo.outer.data());
  }
}
BENCHMARK(BM_RangeChart)->Unit(benchmark::kMillisecond);

void BM_MoveFactor(benchmark::State& state) {
  const Scenario s = paper_scenario();
  int runs = 0;
  for (auto _ : state) {
    const MoveFactor f = standard_move_factor(s, "bench");
    runs = f.iterations;
    benchmark::DoNotOptimize(f.factor);
  }
  state.counters["runs"] = runs;
}
BENCHMARK(BM_MoveFactor)->Unit(benchmark::kMillisecond);

// one design-objective candidate of the optimiser: the crane with OB set, its chart's measure
void BM_DesignObjective(benchmark::State& state) {
  const Scenario base = paper_scenario();
  optimize::Options o;
  o.variables.push_back(optimize::parse_variable("linkage.OB=0.4:0.6"));
  o.objective = optimize::parse_objective("-1e-3*full_outreach_capacity");
  const optimize::TargetPose target{base.initial.alpha, base.initial.beta, base.initial.u3};
  double objective = 0.0;
  for (auto _ : state) {
    const Scenario s = optimize::design_scenario(base, o, {0.55});
    objective = optimize::evaluate(s, target, o).objective;
    benchmark::DoNotOptimize(objective);
  }
  state.counters["objective"] = objective;
}
BENCHMARK(BM_DesignObjective)->Unit(benchmark::kMillisecond);


}  // namespace

BENCHMARK_MAIN();
