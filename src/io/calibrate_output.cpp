// calibrate_output.cpp - a finished calibration as JSON (calibrate_output.hpp).
#include "jibsim/io/calibrate_output.hpp"

#include <array>
#include <limits>

#include <nlohmann/json.hpp>

#include "jibsim/util/text.hpp"

namespace jibsim::io {

nlohmann::json calibration_json(const Scenario& s, const CalibrationRequest& req, const CalibrationResult& r) {
  nlohmann::json targets = nlohmann::json::array();
  std::array<bool, kValves> calibrated{};
  for (std::size_t k = 0; k < req.targets.size(); ++k) {
    const RateTarget& t = req.targets[k];
    const int cylinder = rate_cylinder(t.rate);
    if (cylinder >= 0) calibrated[cylinder] = true;
    const double achieved = k < r.achieved.size() ? r.achieved[k] : std::numeric_limits<double>::quiet_NaN();
    targets.push_back({{"rate", t.rate},
                       {"unit", rate_unit(t.rate)},
                       {"cylinder", cylinder + 1},
                       {"target", t.value},
                       {"achieved", json_number(achieved)},
                       {"relative_error", json_number((achieved - t.value) / t.value)}});
  }
  nlohmann::json cylinders = nlohmann::json::array();
  for (std::size_t k = 0; k < 3; ++k)
    cylinders.push_back({{"cylinder", k + 1}, {"qmax_m3_per_s", r.qmax[k]}, {"calibrated", calibrated[k]}});
  // the slewing crane's slew drive (its targets' "cylinder" is 4, kSlewValve + 1)
  nlohmann::json j;
  if (s.slewing.enabled)
    j["slew"] = {{"qmax_m3_per_s", r.qmax[kSlewValve]}, {"calibrated", calibrated[kSlewValve]}};
  j["scenario"] = s.name;
  j["window_s"] = {req.window_start, req.window_end};
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["simulations"] = r.simulations;
  j["message"] = r.message;
  j["targets"] = targets;
  j["cylinders"] = cylinders;
  return j;
}

}  // namespace jibsim::io
