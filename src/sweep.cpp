// sweep.cpp - parameter sweeps: case generation, the thread-pool runner with its
// resumable journal, and the merge of shards (see sweep.hpp for the layout).
//
// Each worker thread takes the next pending case, builds its Scenario through
// io::parse_scenario (one Scenario per case, read-only during its run) and calls
// simulate, which owns its CVODE memory: nothing is shared between runs but the
// Definition, which is only read. Finished rows go to the journal under a mutex,
// one write(2) per row on an O_APPEND descriptor, so that a killed process leaves
// at most a partial last line, which the next call cuts off.
#include "jibsim/sweep.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "jibsim/error.hpp"
#include "io/file_set.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/metrics.hpp"
#include "jibsim/simulate.hpp"

namespace jibsim::sweep {

namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// the paper table's averaging window for steady rates and pressures [s]
constexpr double kWindowStart = 0.2;
constexpr double kWindowEnd = 0.4;
// residual sway is taken over this last stretch of the run [s]
constexpr double kResidualWindow = 1.0;
// refuse sweeps whose case count would not be a sensible batch
constexpr long kMaxCases = 1'000'000'000'000L;

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

// a whole string as a finite double
bool to_double(const std::string& text, double& x) {
  const std::string t = trim(text);
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+') ++first;
  const auto [end, err] = std::from_chars(first, last, x);
  return first != last && err == std::errc() && end == last && std::isfinite(x);
}

// a whole string as a long
bool to_long(const std::string& text, long& x) {
  const std::string t = trim(text);
  const auto [end, err] = std::from_chars(t.data(), t.data() + t.size(), x);
  return !t.empty() && err == std::errc() && end == t.data() + t.size();
}

// splits "key=rest", both trimmed; false without '=' or with an empty key
bool split_key(const std::string& spec, std::string& key, std::string& rest) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) return false;
  key = trim(std::string_view(spec).substr(0, eq));
  rest = trim(std::string_view(spec).substr(eq + 1));
  return !key.empty();
}

// splitmix64: a counter-based generator, the same on every platform
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// a uniform number in (0, 1] for (seed, draw, stream)
double unit_uniform(std::uint64_t seed, long draw, std::uint64_t stream) {
  const std::uint64_t h =
      splitmix64(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(draw))) ^ stream);
  return (static_cast<double>(h >> 11) + 1.0) * 0x1.0p-53;
}

// a number that reads back exactly; integral values stay TOML integers, which
// the scenario reader accepts for floats too
std::string number_text(double x) { return fmt::format("{}", x); }

// a CSV number field, empty when the value does not exist
std::string csv_number(double x) { return std::isfinite(x) ? number_text(x) : std::string(); }

// a CSV text field, always quoted; line breaks become spaces
std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

// the fields of one CSV line (quoted fields with "" escapes); false if malformed
bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') field += c;
      else if (i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
      else quoted = false;
    } else if (c == '"') {
      if (!field.empty() || was_quoted) return false;
      quoted = was_quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
      was_quoted = false;
    } else {
      if (was_quoted) return false;
      field += c;
    }
  }
  if (quoted) return false;
  fields.push_back(field);
  return true;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// FNV-1a, 64 bits, as 16 hex digits
std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

// the fixed columns after the case index and the varied inputs
const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols = {
      "status",       "message",          "t_final",         "nu_abs_max",
      "t_nu_abs_max", "residual_sway",    "p1_abs_max",      "p2_abs_max",
      "p3_abs_max",   "p1_steady",        "p2_steady",       "alpha_dot_steady",
      "beta_dot_steady", "u3_dot_steady", "steps",           "rhs_evals",
      "wall_time_s"};
  return cols;
}

// one parsed journal / results file: its header and rows by case index
struct RowFile {
  std::string header;
  std::map<long, std::string> rows;  // case index -> line without '\n'
  std::size_t valid_bytes = 0;       // length of the prefix made of valid lines
};

// reads the complete, well-formed lines of `text`, stopping at the first line that
// is partial (no '\n'), malformed, a duplicate or outside `accept`
template <class Accept>
RowFile read_rows(const std::string& text, std::size_t n_fields, Accept accept) {
  RowFile f;
  std::size_t pos = 0;
  std::vector<std::string> fields;
  bool first = true;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a partial last line
    const std::string line = text.substr(pos, nl - pos);
    if (first) {
      f.header = line;
      first = false;
    } else {
      long k = -1;
      if (!split_csv(line, fields) || fields.size() != n_fields || !to_long(fields[0], k) ||
          !accept(k) || f.rows.count(k))
        break;
      f.rows.emplace(k, line);
    }
    pos = nl + 1;
    f.valid_bytes = pos;
  }
  return f;
}

// the status field of a row
std::string row_status(const std::string& line, std::size_t n_inputs) {
  std::vector<std::string> fields;
  split_csv(line, fields);
  return fields.size() > n_inputs + 1 ? fields[n_inputs + 1] : std::string();
}

// writes all of `text` to a descriptor; false on error
bool write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

nlohmann::json read_json_file(const fs::path& p, const std::string& dir) {
  try {
    return nlohmann::json::parse(read_text(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(dir, "sweep.json", "", std::string("unreadable sweep.json: ") + e.what());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// axes

double GridAxis::value(long i) const {
  if (count <= 1) return start;
  if (i == count - 1) return stop;  // the end point exactly
  return start + (stop - start) * static_cast<double>(i) / static_cast<double>(count - 1);
}

GridAxis parse_grid_axis(const std::string& spec) {
  const char* shape = "expected KEY=START:STOP:COUNT, e.g. crane.m4=100:1000:10";
  GridAxis g;
  std::string rest;
  if (!split_key(spec, g.key, rest)) throw InputError("--grid", spec, "", shape);
  const auto c1 = rest.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : rest.find(':', c1 + 1);
  if (c2 == std::string::npos || rest.find(':', c2 + 1) != std::string::npos)
    throw InputError("--grid", spec, "", shape);
  if (!to_double(rest.substr(0, c1), g.start))
    throw InputError("--grid", g.key, rest, "START is not a finite number");
  if (!to_double(rest.substr(c1 + 1, c2 - c1 - 1), g.stop))
    throw InputError("--grid", g.key, rest, "STOP is not a finite number");
  if (!to_long(rest.substr(c2 + 1), g.count) || g.count < 1)
    throw InputError("--grid", g.key, rest, "COUNT must be a whole number >= 1");
  return g;
}

RandomAxis parse_random_axis(const std::string& spec) {
  const char* shape = "expected KEY=uniform(A,B) or KEY=normal(MU,SIGMA), e.g. crane.m4=uniform(100,1000)";
  RandomAxis r;
  std::string rest;
  if (!split_key(spec, r.key, rest)) throw InputError("--random", spec, "", shape);
  const auto open = rest.find('(');
  const auto comma = rest.find(',');
  if (open == std::string::npos || comma == std::string::npos || comma < open ||
      rest.back() != ')')
    throw InputError("--random", r.key, rest, shape);
  const std::string name = trim(std::string_view(rest).substr(0, open));
  if (name == "uniform") r.distribution = Distribution::uniform;
  else if (name == "normal") r.distribution = Distribution::normal;
  else throw InputError("--random", r.key, rest, "unknown distribution (known: uniform, normal)");
  if (!to_double(rest.substr(open + 1, comma - open - 1), r.a) ||
      !to_double(rest.substr(comma + 1, rest.size() - comma - 2), r.b))
    throw InputError("--random", r.key, rest, "the two parameters must be finite numbers");
  if (r.distribution == Distribution::uniform && r.a > r.b)
    throw InputError("--random", r.key, rest, "uniform(A,B) needs A <= B");
  if (r.distribution == Distribution::normal && r.b < 0.0)
    throw InputError("--random", r.key, rest, "normal(MU,SIGMA) needs SIGMA >= 0");
  return r;
}

void parse_shard(const std::string& spec, long& index, long& count) {
  const auto slash = spec.find('/');
  if (slash == std::string::npos || !to_long(spec.substr(0, slash), index) ||
      !to_long(spec.substr(slash + 1), count))
    throw InputError("--shard", spec, "", "expected I/N, e.g. 0/4 (0-based: 0 <= I < N)");
  if (count < 1 || index < 0 || index >= count)
    throw InputError("--shard", spec, "", "needs N >= 1 and 0 <= I < N (shards are 0-based)");
}

// ---------------------------------------------------------------------------------------
// cases

void check(const Definition& d) {
  // the base must parse on its own
  const Scenario base = io::parse_scenario(d.base_toml, d.base_source, d.base_overrides);

  // every varied key names a number of the resolved scenario, once
  const toml::table resolved = toml::parse(io::to_toml(base));
  std::set<std::string> seen;
  auto check_key = [&](const std::string& option, const std::string& key) {
    const toml::node* node = resolved.at_path(key).node();
    if (key.find('.') == std::string::npos || !node || !(node->is_floating_point() || node->is_integer()))
      throw InputError(option, key, "", "not a numeric key of the scenario format (e.g. crane.m4, initial.nu)");
    if (!seen.insert(key).second) throw InputError(option, key, "", "the key is varied twice");
  };
  for (const GridAxis& g : d.grid) check_key("--grid", g.key);
  for (const RandomAxis& r : d.random) check_key("--random", r.key);
  if (!d.random.empty() && d.samples < 1)
    throw InputError("--samples", std::to_string(d.samples), "", "--random needs --samples N with N >= 1");
  if (d.random.empty() && d.samples != 0)
    throw InputError("--samples", std::to_string(d.samples), "", "--samples needs at least one --random axis");

  // a batch of a size that can be counted
  double n = std::max<double>(1.0, static_cast<double>(d.samples));
  for (const GridAxis& g : d.grid) n *= static_cast<double>(g.count);
  if (n > static_cast<double>(kMaxCases))
    throw InputError("--grid", fmt::format("{:.3g} cases", n), "", "too many cases");
}

std::vector<std::string> varied_keys(const Definition& d) {
  std::vector<std::string> keys;
  for (const GridAxis& g : d.grid) keys.push_back(g.key);
  for (const RandomAxis& r : d.random) keys.push_back(r.key);
  return keys;
}

long case_count(const Definition& d) {
  long n = std::max<long>(1, d.samples);
  for (const GridAxis& g : d.grid) n *= g.count;
  return n;
}

std::vector<double> case_values(const Definition& d, long k) {
  const long draws = std::max<long>(1, d.samples);
  long point = k / draws;
  const long draw = k % draws;

  // grid point in mixed radix, the last axis fastest
  std::vector<double> values(d.grid.size() + d.random.size());
  for (std::size_t a = d.grid.size(); a-- > 0;) {
    values[a] = d.grid[a].value(point % d.grid[a].count);
    point /= d.grid[a].count;
  }
  // random draws: two streams per axis, shared by every grid point
  for (std::size_t a = 0; a < d.random.size(); ++a) {
    const RandomAxis& r = d.random[a];
    const double u1 = unit_uniform(d.seed, draw, 2 * a);
    double v;
    if (r.distribution == Distribution::uniform) {
      v = r.a + (r.b - r.a) * (1.0 - u1);  // in [a, b)
    } else {
      // Box-Muller
      const double u2 = unit_uniform(d.seed, draw, 2 * a + 1);
      v = r.a + r.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    }
    values[d.grid.size() + a] = v;
  }
  return values;
}

std::vector<std::string> case_overrides(const Definition& d, long k) {
  const std::vector<std::string> keys = varied_keys(d);
  const std::vector<double> values = case_values(d, k);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keys.size(); ++i) out.push_back(keys[i] + "=" + number_text(values[i]));
  return out;
}

Scenario case_scenario(const Definition& d, long k) {
  std::vector<std::string> overrides = d.base_overrides;
  for (std::string& o : case_overrides(d, k)) overrides.push_back(std::move(o));
  return io::parse_scenario(d.base_toml, d.base_source, overrides);
}

nlohmann::json definition_json(const Definition& d) {
  nlohmann::json j;
  j["format"] = "jibsim-sweep";
  j["format_version"] = 1;
  j["jibsim_version"] = JIBSIM_VERSION;
  j["base"] = {{"source", d.base_source}, {"toml", d.base_toml}, {"overrides", d.base_overrides}};
  j["grid"] = nlohmann::json::array();
  for (const GridAxis& g : d.grid)
    j["grid"].push_back({{"key", g.key}, {"start", g.start}, {"stop", g.stop}, {"count", g.count}});
  j["random"] = nlohmann::json::array();
  for (const RandomAxis& r : d.random) {
    if (r.distribution == Distribution::uniform)
      j["random"].push_back({{"key", r.key}, {"distribution", "uniform"}, {"a", r.a}, {"b", r.b}});
    else
      j["random"].push_back({{"key", r.key}, {"distribution", "normal"}, {"mu", r.a}, {"sigma", r.b}});
  }
  j["samples"] = d.samples;
  j["seed"] = d.seed;
  j["cases"] = case_count(d);
  return j;
}

std::string definition_hash(const Definition& d) {
  // the source path only shapes messages: the same text under another path is the same sweep
  nlohmann::json j = definition_json(d);
  j["base"].erase("source");
  return fnv1a_hex(j.dump());
}

// ---------------------------------------------------------------------------------------
// one case

CaseResult run_case(const Definition& d, long k, const volatile bool* stop_flag) {
  const auto wall0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.index = k;
  r.inputs = case_values(d, k);
  // metrics that a case does not reach stay empty
  r.t_final = r.nu_abs_max = r.t_nu_abs_max = r.residual_sway = kNaN;
  r.p_abs_max[0] = r.p_abs_max[1] = r.p_abs_max[2] = kNaN;
  r.p_steady[0] = r.p_steady[1] = kNaN;
  r.alpha_dot_steady = r.beta_dot_steady = r.u3_dot_steady = kNaN;
  auto stamp = [&] {
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };

  // the scenario: a refused input is this case's row
  Scenario scenario;
  try {
    scenario = case_scenario(d, k);
  } catch (const InputError& e) {
    r.status = "input_error";
    r.message = e.what();
    stamp();
    return r;
  }

  // the run, with the samples the metrics need
  SimulationOptions options;
  options.record_samples = true;
  options.sample_loads = false;  // the metrics below use states and pressures only
  options.energy_account = false;
  options.stop_flag = stop_flag;
  SimulationResult run;
  try {
    run = simulate(scenario, options);
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
    stamp();
    return r;
  }
  r.status = to_string(run.status.reason);
  r.message = run.status.message;
  if (!run.status.cvode_flag.empty()) r.message = run.status.cvode_flag + ": " + r.message;
  r.interrupted = run.status.reason == StopReason::interrupted;
  r.t_final = run.status.t;
  r.steps = run.stats.steps;
  r.rhs_evals = run.stats.rhs_evals;

  // extremes over the run and over its last second
  const std::vector<Sample>& ss = run.samples;
  if (!ss.empty()) {
    r.nu_abs_max = r.residual_sway = 0.0;
    r.t_nu_abs_max = ss.front().t;
    r.p_abs_max[0] = r.p_abs_max[1] = r.p_abs_max[2] = 0.0;
    const double t_residual = ss.back().t - kResidualWindow;
    for (const Sample& s : ss) {
      const double a = std::abs(s.nu);
      if (a > r.nu_abs_max) r.nu_abs_max = a, r.t_nu_abs_max = s.t;
      if (s.t >= t_residual) r.residual_sway = std::max(r.residual_sway, a);
      for (int i = 0; i < 3; ++i) r.p_abs_max[i] = std::max(r.p_abs_max[i], std::abs(s.p[i]));
    }
  }

  // the paper table's steady values (NaN when the run ends before the window)
  auto rate = [&](double (*pos)(const Sample&)) {
    return (interpolate(ss, pos, kWindowEnd) - interpolate(ss, pos, kWindowStart)) /
           (kWindowEnd - kWindowStart);
  };
  r.alpha_dot_steady = rate([](const Sample& s) { return s.alpha; });
  r.beta_dot_steady = rate([](const Sample& s) { return s.beta; });
  r.u3_dot_steady = rate([](const Sample& s) { return s.u3; });
  r.p_steady[0] = window_mean(ss, [](const Sample& s) { return s.p[0]; }, kWindowStart, kWindowEnd);
  r.p_steady[1] = window_mean(ss, [](const Sample& s) { return s.p[1]; }, kWindowStart, kWindowEnd);
  stamp();
  return r;
}

std::string csv_header(const Definition& d) {
  std::string h = "case";
  for (const std::string& k : varied_keys(d)) h += "," + k;
  for (const std::string& c : metric_columns()) h += "," + c;
  return h;
}

std::string csv_row(const CaseResult& r) {
  // appended field by field (comma, then the field)
  std::string line = std::to_string(r.index);
  auto field = [&line](const std::string& f) {
    line.push_back(',');
    line.append(f);
  };
  for (double v : r.inputs) field(csv_number(v));
  field(r.status);
  field(csv_text(r.message));
  for (double v : {r.t_final, r.nu_abs_max, r.t_nu_abs_max, r.residual_sway, r.p_abs_max[0],
                   r.p_abs_max[1], r.p_abs_max[2], r.p_steady[0], r.p_steady[1],
                   r.alpha_dot_steady, r.beta_dot_steady, r.u3_dot_steady})
    field(csv_number(v));
  field(std::to_string(r.steps));
  field(std::to_string(r.rhs_evals));
  field(fmt::format("{:.6g}", r.wall_time_s));
  line.push_back('\n');
  return line;
}

// ---------------------------------------------------------------------------------------
// a shard

RunSummary run_sweep(const Definition& d, const std::string& dir, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  check(d);
  const long n_cases = case_count(d);
  const std::string hash = definition_hash(d);
  const std::string header = csv_header(d);
  const std::size_t n_fields = varied_keys(d).size() + 1 + metric_columns().size();
  auto in_shard = [&](long k) { return k >= 0 && k < n_cases && k % opt.shard_count == opt.shard_index; };

  // the directory, and its sweep.json: written once, checked on every rerun
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir, "output", "", "cannot create the sweep directory" + (ec ? ": " + ec.message() : ""));
  const fs::path json_path = fs::path(dir) / "sweep.json";
  const fs::path journal_path = fs::path(dir) / "journal.csv";
  const fs::path results_path = fs::path(dir) / "results.csv";
  if (fs::exists(json_path)) {
    const nlohmann::json old = read_json_file(json_path, dir);
    const std::string old_hash = old.value("hash", "");
    const long old_i = old.contains("shard") ? old["shard"].value("index", -1L) : -1L;
    const long old_n = old.contains("shard") ? old["shard"].value("count", -1L) : -1L;
    if (old_hash != hash)
      throw InputError(dir, "sweep.json", old_hash,
                       "the directory holds another sweep (hash " + old_hash + ", this one " + hash +
                           "); use a new directory or remove it");
    if (old_i != opt.shard_index || old_n != opt.shard_count)
      throw InputError(dir, "sweep.json", fmt::format("{}/{}", old_i, old_n),
                       fmt::format("the directory holds shard {}/{} of this sweep, not {}/{}", old_i,
                                   old_n, opt.shard_index, opt.shard_count));
  } else {
    if (fs::exists(journal_path))
      throw InputError(dir, "journal.csv", "", "a journal without sweep.json; remove it or use a new directory");
    nlohmann::json j = definition_json(d);
    j["hash"] = hash;
    j["shard"] = {{"index", opt.shard_index}, {"count", opt.shard_count}};
    io::write_file_atomically(json_path.string(), j.dump(2) + "\n");
  }

  // the journal: keep its valid rows, cut off a partial or broken tail
  RowFile done;
  if (fs::exists(journal_path)) {
    const std::string text = read_text(journal_path);
    done = read_rows(text, n_fields, in_shard);
    if (done.valid_bytes > 0 && done.header != header)
      throw InputError(dir, "journal.csv", done.header.substr(0, 60), "the journal's header does not match this sweep");
    if (done.valid_bytes < text.size()) fs::resize_file(journal_path, done.valid_bytes);
  }
  const int fd = ::open(journal_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(journal_path.string(), "output", "", std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  if (done.valid_bytes == 0 && !write_all(fd, header + "\n"))
    throw InputError(journal_path.string(), "output", "", std::strerror(errno));

  // the pending cases of this shard, in case order
  RunSummary sum;
  std::vector<long> pending;
  for (long k = opt.shard_index; k < n_cases; k += opt.shard_count) {
    ++sum.shard_cases;
    if (!done.rows.count(k)) pending.push_back(k);
  }
  sum.resumed = sum.shard_cases - static_cast<long>(pending.size());
  const std::size_t n_inputs = varied_keys(d).size();
  for (const auto& [k, line] : done.rows)
    if (row_status(line, n_inputs) != "completed") ++sum.failed;

  // the pool: each worker takes the next pending case until none is left or a stop
  std::atomic<std::size_t> next{0};
  std::atomic<long> finished{0};
  std::atomic<bool> abort{false};
  std::mutex journal_mutex;
  std::exception_ptr failure;
  auto stop_requested = [&] {
    return abort.load() || (opt.stop_flag && *opt.stop_flag) ||
           (opt.stop_after >= 0 && finished.load() >= opt.stop_after);
  };
  auto worker = [&] {
    try {
      while (!stop_requested()) {
        const std::size_t slot = next.fetch_add(1);
        if (slot >= pending.size()) break;
        const long k = pending[slot];
        const CaseResult r = run_case(d, k, opt.stop_flag);
        if (r.interrupted) break;  // dropped: the rerun does it again
        const std::string line = csv_row(r);
        std::lock_guard lock(journal_mutex);
        if (!write_all(fd, line))
          throw InputError(journal_path.string(), "output", "", std::strerror(errno));
        done.rows.emplace(k, line.substr(0, line.size() - 1));
        ++sum.ran;
        if (r.status != "completed") ++sum.failed;
        ++finished;
        if (opt.progress) opt.progress(static_cast<long>(done.rows.size()), sum.shard_cases, sum.failed);
      }
    } catch (...) {
      std::lock_guard lock(journal_mutex);
      if (!failure) failure = std::current_exception();
      abort = true;
    }
  };
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t n_threads = std::min<std::size_t>(
      opt.threads > 0 ? static_cast<std::size_t>(opt.threads) : hw, std::max<std::size_t>(1, pending.size()));
  if (n_threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < n_threads; ++i) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  ::fsync(fd);

  // complete: results.csv in case order, atomically
  sum.complete = static_cast<long>(done.rows.size()) == sum.shard_cases;
  if (sum.complete) {
    std::string text = header + "\n";
    for (const auto& [k, line] : done.rows) text += line + "\n";
    io::write_file_atomically(results_path.string(), text);
  }
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

// ---------------------------------------------------------------------------------------
// merge

long merge(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("sweep-merge", "DIR", "", "no shard directories given");
  nlohmann::json first;
  std::string header;
  long n_cases = 0;
  std::map<long, std::string> rows;
  std::map<long, std::string> row_dir;
  for (const std::string& dir : dirs) {
    // the same sweep in every directory
    const fs::path json_path = fs::path(dir) / "sweep.json";
    if (!fs::exists(json_path)) throw InputError(dir, "sweep.json", "", "not a sweep directory (no sweep.json)");
    const nlohmann::json j = read_json_file(json_path, dir);
    if (first.is_null()) {
      first = j;
      n_cases = j.value("cases", 0L);
    } else if (j.value("hash", "") != first.value("hash", "")) {
      throw InputError(dir, "sweep.json", j.value("hash", ""),
                       "another sweep than " + dirs.front() + " (hash " + first.value("hash", "") + ")");
    }
    const std::string shard = j.contains("shard") ? fmt::format("{}/{}", j["shard"].value("index", -1L),
                                                                j["shard"].value("count", -1L))
                                                  : "?";

    // its complete results
    const fs::path results_path = fs::path(dir) / "results.csv";
    if (!fs::exists(results_path))
      throw InputError(dir, "results.csv", shard,
                       "shard " + shard + " is not complete (no results.csv); rerun its sweep command");
    const std::string text = read_text(results_path);
    const auto nl = text.find('\n');
    const std::string h = text.substr(0, nl == std::string::npos ? text.size() : nl);
    if (header.empty()) header = h;
    if (h != header) throw InputError(dir, "results.csv", "", "its header differs from " + dirs.front());
    std::vector<std::string> cols;
    split_csv(header, cols);
    const RowFile f = read_rows(text, cols.size(), [&](long k) { return k >= 0 && k < n_cases; });
    if (f.valid_bytes != text.size())
      throw InputError(dir, "results.csv", "", "a malformed row after case " +
                       (f.rows.empty() ? std::string("(none)") : std::to_string(f.rows.rbegin()->first)));
    for (const auto& [k, line] : f.rows) {
      if (rows.count(k))
        throw InputError(dir, "results.csv", std::to_string(k),
                         "case " + std::to_string(k) + " is also in " + row_dir[k]);
      rows.emplace(k, line);
      row_dir.emplace(k, dir);
    }
  }

  // together they cover the sweep
  if (static_cast<long>(rows.size()) != n_cases) {
    long missing = -1;
    for (long k = 0; k < n_cases && missing < 0; ++k)
      if (!rows.count(k)) missing = k;
    throw InputError("sweep-merge", "cases", std::to_string(rows.size()),
                     fmt::format("the directories hold {} of {} cases (case {} is missing); "
                                 "is a shard directory left out?", rows.size(), n_cases, missing));
  }

  // the merged directory is itself a complete shard 0/1
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError(out_dir, "output", "", "cannot create the output directory");
  std::string text = header + "\n";
  for (const auto& [k, line] : rows) text += line + "\n";
  nlohmann::json j = first;
  j["shard"] = {{"index", 0}, {"count", 1}};
  j["merged_from"] = dirs;
  io::write_files_atomically({
      {(fs::path(out_dir) / "sweep.json").string(), j.dump(2) + "\n"},
      {(fs::path(out_dir) / "journal.csv").string(), text},
      {(fs::path(out_dir) / "results.csv").string(), text},
  });
  return static_cast<long>(rows.size());
}

}  // namespace jibsim::sweep
