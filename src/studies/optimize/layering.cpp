// layering.cpp - options laid over a base problem (studies/optimize.hpp,
// layered_options): the one rule by which `jibsim optimize` lays its command line over
// a problem file and jibsim.optimize its keyword arguments over one.
#include <algorithm>
#include <iterator>

#include "jibsim/util/error.hpp"
#include "jibsim/studies/optimize.hpp"

namespace jibsim::optimize {

namespace {

// base = value when the override is given, its key noted
template <typename T, typename U>
void lay(const std::optional<T>& value, U& base, const char* key, std::set<std::string>& replaced) {
  if (!value) return;
  base = *value;
  replaced.insert(key);
}

}  // namespace

Options layered_options(Options opt, const OptionOverrides& o, std::set<std::string>* replaced_keys) {
  std::set<std::string> replaced;

  // a variable given replaces the base's of the same name or adds one; a fixed
  // parameter leaves the variables, and one given both ways is refused
  std::vector<Fixed> fixes;
  for (const std::string& f : o.fix) fixes.push_back(parse_fixed(f));
  const std::size_t from_base = opt.variables.size();
  for (const std::string& spec : o.vary) {
    const Variable v = parse_variable(spec);
    for (const Fixed& f : fixes)
      if (f.name() == v.name())
        throw InputError("optimize", "fix", f.spec, "this parameter is also in vary; it is either varied or fixed");
    const auto end = opt.variables.begin() + static_cast<std::ptrdiff_t>(from_base);
    const auto same = std::find_if(opt.variables.begin(), end, [&](const Variable& w) { return w.name() == v.name(); });
    if (same != end)
      *same = v;
    else
      opt.variables.push_back(v);
  }
  for (const Fixed& f : fixes) {
    std::erase_if(opt.variables, [&](const Variable& w) { return w.name() == f.name(); });
    apply_fixed(f, opt.fixed);
  }

  // one value each; either target option sets the target pose
  if (o.objective) {
    opt.objective = parse_objective(*o.objective);
    replaced.insert("objective");
  }
  if (o.method) {
    opt.method = parse_method(*o.method);
    replaced.insert("method");
  }
  if (o.target || o.target_time) {
    replaced.insert({"target", "target_time"});
    opt.has_target = o.target.has_value();
    if (o.target) opt.target = *o.target;
    if (o.target_time) opt.target_time = *o.target_time;
  }
  lay(o.max_pressure, opt.max_pressure, "max_pressure", replaced);
  lay(o.pose_tolerance, opt.pose_tolerance, "pose_tolerance", replaced);
  lay(o.settle, opt.settle, "settle", replaced);
  lay(o.t_end, opt.t_end, "t_end", replaced);
  lay(o.starts, opt.starts, "starts", replaced);
  lay(o.seed, opt.seed, "seed", replaced);
  lay(o.max_evals, opt.max_evals, "max_evals", replaced);
  lay(o.max_time, opt.max_time, "max_time", replaced);
  lay(o.xtol, opt.xtol, "xtol", replaced);
  lay(o.chart_grid, opt.chart_grid, "chart_grid", replaced);
  if (o.threads) opt.threads = *o.threads;  // not a problem key: how, not what
  if (replaced_keys) replaced_keys->insert(replaced.begin(), replaced.end());
  return opt;
}

}  // namespace jibsim::optimize
