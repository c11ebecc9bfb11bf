// control.cpp - the sampled-data loop: a controller called at t_k = k T, its
// commands sent to the Simulator's valves, then the run advanced to t_{k+1}.
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "jibsim/sim/control.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/util/error.hpp"

namespace jibsim {

namespace {

// a controller object around a callable
class FunctionController : public Controller {
 public:
  explicit FunctionController(ControlFunction f) : f_(std::move(f)) {}
  ValveCommands command(double t, const Sample& s) override { return f_(t, s); }

 private:
  ControlFunction f_;
};

}  // namespace

void run_closed_loop(Simulator& sim, Controller& controller, const ControlLoop& loop) {
  if (!std::isfinite(loop.period) || !(loop.period > 0.0))
    throw InputError("control", "period", fmt::format("{}", loop.period), "must be > 0 s");
  if (!std::isfinite(loop.ramp) || loop.ramp < 0.0 || loop.ramp > loop.period)
    throw InputError("control", "ramp", fmt::format("{}", loop.ramp),
                     fmt::format("must be in [0, period = {}] s", loop.period));
  controller.reset();
  const double t_end = sim.model().scenario().solver.t_end;
  for (long k = 0; !sim.finished(); ++k) {
    // the measured sample at t_k and the controller's commands from t_k on, sent
    // together (one solver restart; none when every valve holds its command)
    sim.set_valves(controller.command(sim.time(), sim.sample()), loop.ramp);
    // on to the next sampling instant (k T, not a sum of periods: no drift)
    const double next = std::min(double(k + 1) * loop.period, t_end);
    sim.advance_to(next);
  }
}

SimulationResult simulate_closed_loop(std::shared_ptr<const Model> model, Controller& controller,
                                      const ControlLoop& loop, const SimulationOptions& options) {
  Simulator sim(std::move(model), options);
  run_closed_loop(sim, controller, loop);
  return sim.take_result();
}

SimulationResult simulate_closed_loop(std::shared_ptr<const Model> model, ControlFunction controller,
                                      const ControlLoop& loop, const SimulationOptions& options) {
  FunctionController c(std::move(controller));
  return simulate_closed_loop(std::move(model), c, loop, options);
}

void run_scenario_control(Simulator& sim) {
  const Scenario& s = sim.model().scenario();
  std::unique_ptr<Controller> c = make_controller(s);
  if (!c) {
    sim.advance_to(s.solver.t_end);
    return;
  }
  run_closed_loop(sim, *c, {s.control.period, s.control.ramp});
}

}  // namespace jibsim
