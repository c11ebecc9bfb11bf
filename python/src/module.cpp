// module.cpp - the Python module `jibsim`: the library's scenarios, runs and stepping
// simulator with numpy arrays (python/jibsim.pyi lists the API with its types).
#include "bindings.hpp"

PYBIND11_MODULE(jibsim, m) {
  m.doc() =
      "jibsim: a hydraulic loader crane (knuckle boom with telescope and swinging cargo)\n"
      "simulated with SUNDIALS CVODE; SI units everywhere.\n\n"
      "  sc = jibsim.Scenario.paper()        # the paper's case; also load(path), from_toml(text)\n"
      "  sc['crane.m4'] = 700                # validated like `jibsim run --set crane.m4=700`\n"
      "  r = jibsim.simulate(sc)             # r.time, r['nu'] (numpy), r.summary, r.status\n"
      "  sim = jibsim.Simulator(sc)          # advance_to, sample, set_valve, run(controller, period)\n"
      "  jibsim.sweep(sc, grid=[...])        # many cases: a DataFrame like results.csv\n"
      "  jibsim.optimize(sc, vary=[...])     # valve timings by NLopt, the files of `jibsim optimize`\n"
      "  jibsim.calibrate(sc, targets={...}) # valve flows for target mean rates\n\n"
      "Bad input raises jibsim.InputError (a ValueError with .source, .key, .value, .reason);\n"
      "solver trouble is result.status, not an exception.";
  m.attr("__version__") = JIBSIM_VERSION;
  jibsim::python::prepare_numpy();
  jibsim::python::bind_errors(m);
  jibsim::python::bind_scenario(m);
  jibsim::python::bind_result(m);
  jibsim::python::bind_simulator(m);
  jibsim::python::bind_sweep(m);
  jibsim::python::bind_optimize(m);
  jibsim::python::bind_calibrate(m);
}
