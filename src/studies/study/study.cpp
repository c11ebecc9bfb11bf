// study.cpp - the combination study: builds the valve schedules of each strategy,
// finds the opening time of every later stage from a run of the stages before it,
// runs the whole strategy to rest and reduces the run to the study's numbers.
#include "jibsim/studies/study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "jibsim/util/error.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/target_move.hpp"
#include "util/thread_pool.hpp"

namespace jibsim::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kSource = "study";

// a link whose target is closer than this to its start does not move [m or rad]
constexpr double kNoMotion = 1e-12;
// slack on the ramp's travel when checking the final pose, for rounding [m or rad]
constexpr double kPoseSlack = 1e-9;
// a time this close to an output time (relative) is moved onto it, see on_grid [-]
constexpr double kGridSnap = 1e-9;
// attempts to find a stage's end, each with twice the time of the one before
constexpr int kHorizonAttempts = 3;

std::string num(double v) { return fmt::format("{}", v); }

// the start pose of a scenario
TargetPose start_pose(const Scenario& s) { return {s.initial.alpha, s.initial.beta, s.initial.u3}; }

DrivenPose driven(const TargetPose& p) { return {p.alpha, p.beta, p.u3}; }

// per cylinder: the rod length now and at the target [m]
std::array<double, 2> rod_lengths(const Crane& c, int i, const TargetPose& from, const TargetPose& to) {
  return {drive_lengths(c.linkage, driven(from))[i], drive_lengths(c.linkage, driven(to))[i]};
}

// +1 / -1: the sense the rod must move to reach the target; 0 when it is there
int rod_sense(const Crane& c, int i, const TargetPose& from, const TargetPose& to) {
  const auto [now, goal] = rod_lengths(c, i, from, to);
  if (std::abs(goal - now) <= kNoMotion) return 0;
  return goal > now ? 1 : -1;
}

// a rough time for a rod to travel to its target at the valve's full flow [s]
double travel_time(const Crane& c, int i, const TargetPose& from, const TargetPose& to) {
  const auto [now, goal] = rod_lengths(c, i, from, to);
  const Cylinder& cyl = c.cylinders[i];
  const int sense = (goal > now ? 1 : -1) * static_cast<int>(sign_of(cyl.direction));
  return std::abs(goal - now) / (cyl.qmax / cyl.working_area(sense));
}

// t moved onto the output grid k dt when it is within rounding of it: simulate cuts
// its time axis at spool corners and at k dt, and a corner a few ulps off a grid time
// makes a segment too short for CVODE ("tout too close to t0")
double on_grid(double t, double dt) {
  const double k = std::round(t / dt);
  const double grid = k * dt;
  return std::abs(t - grid) <= kGridSnap * std::max(1.0, std::abs(t)) ? grid : t;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// the strategies

const char* to_string(StrategyKind k) {
  switch (k) {
    case StrategyKind::single: return "single";
    case StrategyKind::sequential: return "sequential";
    case StrategyKind::pair: return "pair";
    case StrategyKind::simultaneous: return "simultaneous";
    case StrategyKind::staggered: return "staggered";
    case StrategyKind::triple: return "triple";
  }
  return "?";
}

int movements(const Scenario& s) { return s.slewing.enabled ? kValves : 3; }

namespace {

// the movements of a group for people: "link 1", "links 1 and 2", "links 1, 2 and the slew"
std::string group_words(const std::vector<int>& group) {
  std::vector<std::string> parts;
  int links = 0;
  for (int i : group) {
    if (i == kSlewValve) continue;
    parts.push_back(std::to_string(i + 1));
    ++links;
  }
  if (std::find(group.begin(), group.end(), kSlewValve) != group.end()) parts.push_back("the slew");
  std::string text = links == 0 ? "" : links == 1 ? "link " : "links ";
  for (std::size_t k = 0; k < parts.size(); ++k)
    text += (k == 0 ? "" : k + 1 == parts.size() ? " and " : ", ") + parts[k];
  return text;
}

// a later movement in a list for people: its number, or "the slew"
std::string later_word(int i) { return i == kSlewValve ? "the slew" : std::to_string(i + 1); }

// the movements' numbers run together: {0, 1} -> "12"
std::string digits(const std::vector<int>& group) {
  std::string d;
  for (int i : group) d += std::to_string(i + 1);
  return d;
}

}  // namespace

std::vector<Strategy> standard_strategies(const std::vector<double>& delays, int movements) {
  using K = StrategyKind;
  const int n = movements;
  std::vector<Strategy> out;
  // each movement alone, the others held
  for (int i = 0; i < n; ++i)
    out.push_back({fmt::format("alone-{}", i + 1), K::single,
                   i == kSlewValve ? std::string("the slew alone, the links held (reference, not the whole pose)")
                                   : fmt::format("link {} alone, the others held (reference, not the whole pose)",
                                                 i + 1),
                   {{{i, 0.0}}}});
  // one after another: every order, since each movement runs under the loads the others leave
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  do {
    Strategy st{"seq", K::sequential, group_words({order[0]}), {}};
    for (int i : order) {
      st.name += fmt::format("-{}", i + 1);
      if (i != order[0]) st.description += ", then " + later_word(i);
      st.stages.push_back({{i, 0.0}});
    }
    st.description += ", each when the one before has stopped";
    out.push_back(st);
  } while (std::next_permutation(order.begin(), order.end()));
  // a group at once, the rest at once when it has stopped: the groups of two, then (with
  // four movements) of three, each in increasing order of its movements
  for (int size = 2; size < n; ++size) {
    std::vector<bool> pick(n, false);
    std::fill(pick.begin(), pick.begin() + size, true);
    do {
      std::vector<int> group, rest;
      for (int i = 0; i < n; ++i) (pick[i] ? group : rest).push_back(i);
      Strategy st{fmt::format("{}-{}-then-{}", size == 2 ? "pair" : "triple", digits(group), digits(rest)),
                  size == 2 ? K::pair : K::triple,
                  group_words(group) + " at once, then " +
                      (rest.size() == 1 ? later_word(rest[0]) : group_words(rest) + " at once"),
                  {}};
      std::vector<StageValve> first, second;
      for (int i : group) first.push_back({i, 0.0});
      for (int i : rest) second.push_back({i, 0.0});
      st.stages = {first, second};
      out.push_back(st);
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  // the paper's case, each valve closing on its own target
  std::vector<StageValve> all;
  for (int i = 0; i < n; ++i) all.push_back({i, 0.0});
  out.push_back({"all-at-once", K::simultaneous,
                 n == 3 ? "all three links at once (the paper's case)" : "all three links and the slew at once",
                 {all}});
  // staggered starts: 1, then 2 after d, then 3 after 2 d (then the slew after 3 d), all in one stage
  for (double d : delays) {
    Strategy st{fmt::format("stagger-{}", d), K::staggered,
                fmt::format("link 1 at 0, link 2 at {} s, link 3 at {} s", d, 2 * d), {{}}};
    if (n > 3) st.description += fmt::format(", the slew at {} s", 3 * d);
    for (int i = 0; i < n; ++i) st.stages[0].push_back({i, i * d});
    out.push_back(st);
  }
  return out;
}

std::vector<std::string> strategy_names(const std::vector<double>& delays, int movements) {
  std::vector<std::string> names;
  for (StrategyKind k : {StrategyKind::single, StrategyKind::sequential, StrategyKind::pair,
                         StrategyKind::simultaneous, StrategyKind::staggered, StrategyKind::triple})
    if (k != StrategyKind::triple || movements > 3) names.push_back(to_string(k));
  for (const Strategy& s : standard_strategies(delays, movements)) names.push_back(s.name);
  return names;
}

// ---------------------------------------------------------------------------------------
// the checks and the target

namespace {

// the options that do not depend on the target
void check_options(const Options& o, int movements) {
  auto positive = [](const char* key, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) throw InputError(kSource, key, num(v), "must be a finite number > 0");
  };
  positive("target-time", o.target_time);
  positive("ramp", o.close_ramp);
  positive("open-ramp", o.open_ramp);
  positive("settle", o.settle);
  for (double d : o.stagger_delays) positive("stagger", d);
  const std::vector<std::string> known = strategy_names(o.stagger_delays, movements);
  for (const std::string& name : o.strategies)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(kSource, "strategies", name,
                       fmt::format("unknown strategy; one of {}", fmt::join(known, ", ")));
}

}  // namespace

void check(const Scenario& base, const Options& o, const TargetPose& target) {
  check_options(o, movements(base));
  check_slew_movement(base, kSource);

  // the target pose: finite, and reachable from the start along each drive
  const Crane& c = base.crane;
  const LinkageGeometry& g = c.linkage;
  const TargetPose from = start_pose(base);
  if (!std::isfinite(target.alpha)) throw InputError(kSource, "target-alpha", num(target.alpha), "must be finite");
  if (!std::isfinite(target.beta)) throw InputError(kSource, "target-beta", num(target.beta), "must be finite");
  if (!std::isfinite(target.u3)) throw InputError(kSource, "target-u3", num(target.u3), "must be finite");
  // cylinder 1 keeps its lever arm while the angle A-O-B = theta2 + alpha - theta3 is in (0, pi)
  const double lever_lost = g.theta3 - g.theta2;
  if (!(target.alpha > lever_lost && target.alpha < lever_lost + M_PI) ||
      std::abs(cylinder1_kinematics(g, target.alpha).dU1_dalpha) < 1e-6)
    throw InputError(kSource, "target-alpha", num(target.alpha),
                     fmt::format("cylinder 1 has no lever arm there: alpha must stay within ({:.4f}, {:.4f}) rad",
                                 lever_lost, lever_lost + M_PI));
  // cylinder 2: no toggle and a linkage that closes all the way from gamma_0 to gamma*
  const double gamma0 = from.beta - from.alpha, gamma1 = target.beta - target.alpha;
  const double sense0 = cylinder2_kinematics(g, gamma0).dU2_dgamma;
  constexpr double kScan = 1e-3;  // [rad], finer than any feature of U2
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(gamma1 - gamma0) / kScan)));
  for (int k = 1; k <= n; ++k) {
    const double gamma = gamma0 + (gamma1 - gamma0) * k / n;
    const Cylinder2Kinematics k2 = cylinder2_kinematics(g, gamma);
    if (k2.closing_margin <= kLinkageMarginStop)
      throw InputError(kSource, "target-beta", num(target.beta),
                       fmt::format("the four-bar linkage of cylinder 2 cannot close at gamma = beta - alpha = "
                                   "{:.4f} rad on the way to gamma* = {:.4f} rad",
                                   gamma, gamma1));
    if ((k2.dU2_dgamma < 0.0) != (sense0 < 0.0) || std::abs(k2.dU2_dgamma) < 1e-6)
      throw InputError(kSource, "target-beta", num(target.beta),
                       fmt::format("cylinder 2 passes its toggle position at gamma = beta - alpha = {:.4f} rad "
                                   "on the way to gamma* = {:.4f} rad",
                                   gamma, gamma1));
  }
  if (!(target.u3 > -0.5 * c.l2))
    throw InputError(kSource, "target-u3", num(target.u3),
                     fmt::format("the telescope cannot reach it (u3 > -l2/2 = {} m)", -0.5 * c.l2));
}

namespace {

// one run of the study, stopped by the stop flag: an interrupted study keeps nothing
SimulationResult run_once(const Scenario& s, const Options& o) {
  SimulationOptions so;
  so.stop_flag = o.stop_flag;
  SimulationResult r = simulate(s, so);
  if (o.stop_flag && *o.stop_flag) throw Interrupted(fmt::format("the study stopped at t = {:.4g} s of a run", r.status.t));
  return r;
}

}  // namespace

TargetPose target_pose(const Scenario& base, const Options& o) {
  check_options(o, movements(base));
  check_slew_movement(base, kSource);
  TargetPose t{};
  if (!o.target_alpha || !o.target_beta || !o.target_u3) {
    // where the all-at-once motion is at target_time
    Scenario s = simultaneous_opening(base, o.open_ramp, o.target_time);
    validate(s, kSource);
    const SimulationResult r = run_once(s, o);
    if (!r.status.ok() || r.samples.empty())
      throw InputError(kSource, "target-time", num(o.target_time),
                       fmt::format("the all-at-once motion ends at t = {:.4g} s ({}: {}) before this time; "
                                   "choose an earlier target time or give the target pose",
                                   r.status.t, to_string(r.status.reason), r.status.message));
    const Sample& m = r.samples.back();
    t = {m.alpha, m.beta, m.u3, o.target_time};
  }
  if (o.target_alpha) t.alpha = *o.target_alpha;
  if (o.target_beta) t.beta = *o.target_beta;
  if (o.target_u3) t.u3 = *o.target_u3;
  return t;
}

// ---------------------------------------------------------------------------------------
// one strategy's scenario and its reading

Scenario strategy_scenario(const Scenario& base, const TargetPose& target, const std::array<double, kValves>& open_time,
                           double open_ramp, double close_ramp, double t_end) {
  // each valve opens at its time, snapped onto the output grid with the end of its
  // opening ramp (on_grid), and closes over close_ramp on its target
  const double dt = base.solver.output_dt;
  std::array<TargetMove, 3> moves;
  for (int i = 0; i < 3; ++i) {
    TargetMove& m = moves[i];
    m.close_ramp = close_ramp;
    if (!std::isfinite(open_time[i])) continue;  // shut throughout
    m.start = on_grid(open_time[i], dt);
    m.full_open = m.start > 0.0 ? on_grid(m.start + open_ramp, dt) : open_ramp;
  }
  Scenario s = target_move_scenario(base, driven(target), moves, kNoMotion, t_end);
  if (!base.slewing.enabled) return s;

  // the slew runs the base's schedule from its opening time, its corners on the grid
  const double start = std::isfinite(open_time[kSlewValve]) ? on_grid(open_time[kSlewValve], dt) : kNaN;
  s.slewing.drive.spool = slew_schedule_from(base.slewing.drive.spool, start);
  for (SpoolPoint& q : s.slewing.drive.spool.points) q.t = on_grid(q.t, dt);
  return s;
}

namespace {

// the numbers of one run (the last one of a strategy)
void reduce(const Scenario& s, const SimulationResult& r, const TargetPose& target, double close_ramp,
            StrategyResult& out) {
  const std::vector<Sample>& v = r.samples;
  out.measures = measure_run(s, r);
  out.status = r.status;
  out.t_end = s.solver.t_end;

  // the largest rates of the driven coordinates, for the ramp's travel below
  double max_rate[3] = {0.0, 0.0, 0.0};  // |alpha_dot|, |gamma_dot|, |u3_dot|
  for (const Sample& e : v) {
    max_rate[0] = std::max(max_rate[0], std::abs(e.alpha_dot));
    max_rate[1] = std::max(max_rate[1], std::abs(e.beta_dot - e.alpha_dot));
    max_rate[2] = std::max(max_rate[2], std::abs(e.u3_dot));
  }

  // the final pose against the target, and the travel a closing ramp allows
  if (v.empty()) return;
  const Sample& e = v.back();
  out.final_error = {e.alpha - target.alpha, e.beta - target.beta, e.u3 - target.u3};
  const double gamma_error = (e.beta - e.alpha) - (target.beta - target.alpha);
  const double tol_alpha = max_rate[0] * close_ramp + kPoseSlack;
  const double tol_gamma = max_rate[1] * close_ramp + kPoseSlack;
  out.tolerance = {tol_alpha, tol_alpha + tol_gamma, max_rate[2] * close_ramp + kPoseSlack};
  out.target_reached = out.strategy.kind != StrategyKind::single && out.all_closed && r.status.ok() &&
                       std::abs(out.final_error[0]) <= tol_alpha && std::abs(gamma_error) <= tol_gamma &&
                       std::abs(out.final_error[2]) <= out.tolerance[2];
}

// a strategy that fell short has no cycle, so nothing after it either
void set_no_cycle(Measures& m) {
  for (const char* n : {"cycle_time", "residual_sway_amplitude", "residual_sway_peak"})
    m.set_absent(n, "the strategy did not close every valve it opened");
}

// one strategy in progress: the base, the options and the target
struct Runner {
  const Scenario& base;
  const Options& o;
  TargetPose target;

  Scenario scenario(const std::array<double, kValves>& open_time, double t_end) const {
    Scenario s = strategy_scenario(base, target, open_time, o.open_ramp, o.close_ramp, t_end);
    validate(s, kSource);
    return s;
  }

  // close times of every valve from one run; NaN where a valve was still open
  std::array<double, kValves> read_closes(const SimulationResult& r,
                                         const std::array<double, kValves>& open_time) const {
    std::array<double, kValves> c{};
    for (int i = 0; i < kValves; ++i)
      c[i] = std::isfinite(open_time[i]) ? valve_close_time(r.samples, i, open_time[i]) : kNaN;
    return c;
  }

  // the last run made for a strategy, and its scenario
  struct LastRun {
    Scenario scenario;
    SimulationResult result;
  };

  // the valves of one stage, opened: the cylinders that move and a horizon long enough
  // for them to arrive [s]
  struct OpenedStage {
    std::vector<int> moving;
    double horizon = 0.0;
  };

  // opens the valves of `stage` that have a way to go at t_stage + their delay
  OpenedStage open_stage(const std::vector<StageValve>& stage, double t_stage, const TargetPose& from,
                         StrategyResult& out) const {
    OpenedStage opened;
    for (const StageValve& sv : stage) {
      const bool slew = sv.cylinder == kSlewValve;
      if (!slew && rod_sense(base.crane, sv.cylinder, from, target) == 0) continue;
      out.open_time[sv.cylinder] = on_grid(t_stage + sv.delay, base.solver.output_dt);
      opened.moving.push_back(sv.cylinder);
      // the slew's schedule ends shut at its last point (check_slew_movement)
      const double run_time = slew ? base.slewing.drive.spool.points.back().t
                                   : o.open_ramp + 3.0 * travel_time(base.crane, sv.cylinder, from, target) +
                                         o.close_ramp;
      opened.horizon = std::max(opened.horizon, sv.delay + run_time + 1.0);
    }
    return opened;
  }

  // when the last valve of an opened stage has shut, from runs with longer and longer
  // horizons; NaN when it does not
  double stage_end(const OpenedStage& opened, double t_stage, StrategyResult& out, LastRun& last) {
    auto end_of = [&](const std::array<double, kValves>& c) {
      double t = t_stage;
      for (int i : opened.moving) t = std::isfinite(t) && std::isfinite(c[i]) ? std::max(t, c[i]) : kNaN;
      return t;
    };
    double t_next = kNaN;
    double horizon = opened.horizon;
    for (int attempt = 0; attempt < kHorizonAttempts && !std::isfinite(t_next); ++attempt, horizon *= 2.0) {
      last.scenario = scenario(out.open_time, t_stage + horizon);
      last.result = run_once(last.scenario, o);
      ++out.runs;
      const std::array<double, kValves> c = read_closes(last.result, out.open_time);
      t_next = end_of(c);
      if (!last.result.status.ok()) break;
    }
    return t_next;
  }

  // a strategy stopped at stage `stage_number` (from 1): the run ended early, or a valve
  // never reached its target
  void stopped(std::size_t stage_number, const LastRun& last, StrategyResult& out) const {
    out.close_time = read_closes(last.result, out.open_time);
    const RunStatus& status = last.result.status;
    out.note = status.ok() ? fmt::format("a valve of stage {} did not reach its target by t = {:.4g} s",
                                         stage_number, last.scenario.solver.t_end)
                           : fmt::format("the run ended at t = {:.4g} s: {}", status.t, status.message);
    reduce(last.scenario, last.result, target, o.close_ramp, out);
    set_no_cycle(out.measures);
  }

  // the whole strategy, on to settle seconds after the last valve has shut at t_last
  void final_run(double t_last, StrategyResult& out) {
    LastRun last;
    last.scenario = scenario(out.open_time, t_last + o.settle);
    last.result = run_once(last.scenario, o);
    ++out.runs;
    out.close_time = read_closes(last.result, out.open_time);
    out.all_closed = last.result.status.ok();
    for (int i = 0; i < kValves; ++i)
      if (std::isfinite(out.open_time[i]) && !std::isfinite(out.close_time[i])) out.all_closed = false;
    if (!last.result.status.ok())
      out.note = fmt::format("the run ended at t = {:.4g} s: {}", last.result.status.t, last.result.status.message);
    reduce(last.scenario, last.result, target, o.close_ramp, out);
    if (!out.all_closed) set_no_cycle(out.measures);
  }

  // stage by stage: open its valves, then find when the last of them has shut
  StrategyResult run(const Strategy& st) {
    StrategyResult out{};
    out.strategy = st;
    out.open_time.fill(kNaN);
    out.close_time.fill(kNaN);
    out.final_error.fill(kNaN);
    out.tolerance.fill(kNaN);
    const TargetPose from = start_pose(base);
    double t_stage = 0.0;
    for (std::size_t k = 0; k < st.stages.size(); ++k) {
      const OpenedStage opened = open_stage(st.stages[k], t_stage, from, out);
      if (opened.moving.empty()) continue;
      LastRun last;
      const double t_next = stage_end(opened, t_stage, out, last);
      if (!std::isfinite(t_next)) {
        stopped(k + 1, last, out);
        return out;
      }
      t_stage = t_next;
    }
    final_run(t_stage, out);
    return out;
  }
};

}  // namespace

StudyResult run_study(const Scenario& base, const Options& o) {
  StudyResult res;
  res.options = o;
  res.movements = movements(base);
  res.base = base;
  res.start = start_pose(base);
  res.target = target_pose(base, o);
  check(base, o, res.target);
  res.target_source =
      o.target_alpha && o.target_beta && o.target_u3
          ? std::string("given")
          : fmt::format("the all-at-once motion at t = {} s{}", res.target.from_time,
                        o.target_alpha || o.target_beta || o.target_u3 ? ", with the given coordinates" : "");
  res.u2_target = cylinder2_kinematics(base.crane.linkage, res.target.beta - res.target.alpha).U2;

  // the selected strategies, in the standard order
  std::vector<Strategy> wanted;
  for (const Strategy& st : standard_strategies(o.stagger_delays, res.movements))
    if (o.strategies.empty() ||
        std::find_if(o.strategies.begin(), o.strategies.end(), [&](const std::string& n) {
          return n == st.name || n == to_string(st.kind);
        }) != o.strategies.end())
      wanted.push_back(st);

  // one strategy per job, each with a runner of its own: no run depends on which
  // strategies another thread ran before, so the rows are the same for any thread count
  res.rows.resize(wanted.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  run_jobs(
      wanted.size(), worker_threads(o.threads, wanted.size()),
      [&](std::size_t k) {
        Runner runner{base, o, res.target};
        res.rows[k] = runner.run(wanted[k]);
        const std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        if (o.progress) o.progress(done, wanted.size());
      },
      [&] { return !(o.stop_flag && *o.stop_flag); });
  if (done < wanted.size()) throw Interrupted("the study stopped between two strategies");
  return res;
}

}  // namespace jibsim::study
