// option_names.cpp - the table of option keys and flags, and the messages built
// from it (see option_names.hpp).
#include "option_names.hpp"

#include <array>

namespace jibsim::cli {

namespace {

struct OptionName {
  const char* call;  ///< the library call whose options these are (InputError::source)
  const char* key;   ///< the option's own name (InputError::key)
  const char* flag;  ///< the command line's flag
};

// every option a library call refuses by key, with the flag that sets it
constexpr std::array<OptionName, 32> kOptionNames{{
    {"optimize", "vary", "--vary"},
    {"optimize", "fix", "--fix"},
    {"optimize", "objective", "--objective"},
    {"optimize", "method", "--method"},
    {"optimize", "target_time", "--target-time"},
    {"optimize", "target", "--target"},
    {"optimize", "max_pressure", "--max-pressure"},
    {"optimize", "pose_tolerance", "--pose-tolerance"},
    {"optimize", "settle", "--settle"},
    {"optimize", "t_end", "--t-end"},
    {"optimize", "starts", "--starts"},
    {"optimize", "seed", "--seed"},
    {"optimize", "max_evals", "--max-evals"},
    {"optimize", "max_time", "--max-time"},
    {"optimize", "xtol", "--xtol"},
    {"optimize", "chart_grid", "--chart-grid"},
    {"sweep", "grid", "--grid"},
    {"sweep", "random", "--random"},
    {"sweep", "samples", "--samples"},
    {"sweep", "shard", "--shard"},
    {"sweep", "measures", "--measures"},
    {"calibrate", "target", "--target"},
    {"calibrate", "window", "--window"},
    {"chart", "alpha_points", "--alpha-points"},
    {"chart", "gamma_points", "--gamma-points"},
    {"chart", "u3_points", "--u3-points"},
    {"chart", "pose", "--pose"},
    {"chart", "points", "--points"},
    {"chart", "sectors", "--sectors"},
    {"chart", "dynamic_factor", "--dynamic-factor"},
    {"chart", "slew", "--slew"},
    {"chart", "slew_points", "--slew-points"},
}};

}  // namespace

std::string option_flag(const std::string& call, const std::string& key) {
  for (const OptionName& o : kOptionNames)
    if (call == o.call && key == o.key) return o.flag;
  return {};
}

std::string cli_message(const InputError& e) {
  // a scenario override: given with --set
  if (e.source() == kOverrideSource) return InputError("--set", e.key(), e.value(), e.problem()).what();
  // an option: its flag and the value as it was given
  const std::string flag = option_flag(e.source(), e.key());
  if (flag.empty()) return e.what();
  return flag + (e.value().empty() ? "" : " " + e.value()) + ": " + e.problem();
}

}  // namespace jibsim::cli
