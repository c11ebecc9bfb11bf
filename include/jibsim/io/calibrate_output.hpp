// calibrate_output.hpp - a finished calibration as JSON: calibration.json of
// `jibsim calibrate -o DIR` and the dict `jibsim.calibrate` returns in Python, one
// shape for both (docs/MODEL.md §9).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "jibsim/studies/calibrate.hpp"

namespace jibsim::io {

/// The request (window, targets in the order calibrate saw them) and the result: for
/// each target its rate, unit, cylinder (1, 2, 3), target, achieved value and relative
/// error; for each cylinder its flow qmax_m3_per_s and whether it was calibrated (a
/// cylinder without a target keeps its flow); converged, iterations, simulations and
/// calibrate's message. SI units; an achieved rate that is not finite is null.
nlohmann::json calibration_json(const Scenario& s, const CalibrationRequest& req, const CalibrationResult& r);

}  // namespace jibsim::io
