// simulate.cpp - a whole run as one Simulator advanced to t_end (or closed loop), and
// the measures of a run.
#include "jibsim/sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "ode/evaluate.hpp"
#include "jibsim/sim/control.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/loads.hpp"
#include "jibsim/sim/simulator.hpp"
#include "ode/make_sample.hpp"
#include "measures/accumulator.hpp"
#include "model/segments.hpp"

namespace jibsim {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::completed: return "completed";
    case StopReason::toggle: return "toggle";
    case StopReason::lever_arm_lost: return "lever_arm_lost";
    case StopReason::linkage_open: return "linkage_open";
    case StopReason::solver_failure: return "solver_failure";
    case StopReason::interrupted: return "interrupted";
    case StopReason::running: return "running";
  }
  return "unknown";
}

SimulationResult simulate(const Scenario& sc, const SimulationOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  // one Simulator per calling thread, reset for every run: sweeps, studies and the
  // optimiser, which call this once per case on their worker threads, reuse its memory
  thread_local std::unique_ptr<Simulator> sim;
  std::shared_ptr<const Model> model = Model::of_validated(sc);
  if (sim)
    sim->reset(std::move(model), opt);
  else
    sim = std::make_unique<Simulator>(std::move(model), opt);
  // open loop to t_end, or closed loop with the [control] table's law
  if (sc.control.enabled())
    run_scenario_control(*sim);
  else
    sim->advance_to(sc.solver.t_end);
  SimulationResult r = sim->take_result();
  r.stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}


Measures measure_run(const Scenario& s, const SimulationResult& r, const MeasureRequest& req) {
  // the measures the run took while it ran, else those of its samples as points
  Measures out;
  if (r.measures) {
    out = *r.measures;
  } else {
    MeasureAccumulator a(s);
    for (const Sample& m : r.samples) a.add_point(m);
    RunTotals totals{r.energy, r.mechanical_energy_change, r.stats.lock_loss_J, s.slewing.enabled, r.slew_energy};
    totals.load_sensing = s.crane.hydraulics.load_sensing();
    totals.pump_energy = r.pump_energy;
    out = a.finish(totals, req);
  }
  // what the caller leaves out
  for (std::size_t k = 0; k < measure_table().size(); ++k) {
    const MeasureNeeds n = measure_table()[k].needs;
    if ((n == MeasureNeeds::loads && !req.loads) || (n == MeasureNeeds::energy && !req.energy))
      out.set_absent(measure_table()[k].name, req.not_computed);
  }
  return out;
}

}  // namespace jibsim
