// writers.cpp - trajectory.csv and summary.json, and writing files atomically.
//
// The writers turn a finished run into text; they know nothing of the solver
// beyond the SimulationResult. Files are written to a temporary name in the
// target directory (".name.tmp.<pid>"), flushed to disk, and renamed over the
// final name, so a reader sees either the old file or the complete new one.
// JSON never holds NaN or infinity: such numbers become null.
#include "jibsim/io/writers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "util/thread_pool.hpp"

namespace jibsim::io {

namespace fs = std::filesystem;

namespace {

std::string errno_text(int err) { return std::strerror(err); }

InputError output_error(const std::string& path, const std::string& problem) {
  return InputError(path, "output", "", problem);
}

// ".name.tmp.<pid>" beside the final file
std::string temporary_path(const std::string& path) {
  const fs::path p(path);
  const std::string name = fmt::format(".{}.tmp.{}", p.filename().string(), ::getpid());
  return (p.parent_path() / name).string();
}

// the directory must exist before anything is written into it
void check_directory(const std::string& path) {
  const fs::path p(path);
  if (p.filename().empty()) throw output_error(path, "not a file name");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status))
    throw output_error(path, "directory " + dir.string() + " does not exist");
  if (!fs::is_directory(status))
    throw output_error(path, dir.string() + " is not a directory");
}

// what stands at a path that is not a regular file, as people name it
const char* kind_of(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}


// writes the content of `f` to a new file `temp` and flushes it to disk
void write_temporary(const std::string& temp, const OutputFile& f) {
  const std::string& path = f.path;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw output_error(path, "cannot create a file in its directory: " + errno_text(errno));

  // each piece whole, resuming after short writes and signals
  auto emit = [&](std::string_view piece) {
    const char* data = piece.data();
    std::size_t left = piece.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, data, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw output_error(path, "write failed: " + errno_text(n < 0 ? errno : EIO));
      data += n;
      left -= static_cast<std::size_t>(n);
    }
  };
  // whatever fails while the content is written (a write, or the writer itself) leaves
  // no temporary behind
  try {
    if (f.writer)
      f.writer(emit);
    else
      emit(f.content);
  } catch (...) {
    ::close(fd);
    std::remove(temp.c_str());
    throw;
  }

  // on disk before the rename makes it visible
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    std::remove(temp.c_str());
    throw output_error(path, "flush to disk failed: " + errno_text(err));
  }
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(temp.c_str());
    throw output_error(path, "close failed: " + errno_text(err));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// atomic files

void check_replaceable(const std::string& path) {
  // the path itself, not what a link at it points to
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (!fs::exists(status) || fs::is_regular_file(status)) return;
  throw output_error(path, fmt::format("is {}; only a regular file is replaced", kind_of(status)));
}

void write_files_atomically(const std::vector<OutputFile>& files) {
  // every temporary first; on failure remove the ones already written
  std::vector<std::string> temps;
  for (const OutputFile& f : files) check_replaceable(f.path);
  try {
    for (const OutputFile& f : files) {
      check_directory(f.path);
      const std::string temp = temporary_path(f.path);
      write_temporary(temp, f);
      temps.push_back(temp);
    }
  } catch (...) {
    for (const std::string& t : temps) std::remove(t.c_str());
    throw;
  }

  // then the renames; a failure removes what this set already put in place
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (std::rename(temps[k].c_str(), files[k].path.c_str()) != 0) {
      const int err = errno;
      for (std::size_t j = k; j < files.size(); ++j) std::remove(temps[j].c_str());
      for (std::size_t j = 0; j < k; ++j) std::remove(files[j].path.c_str());
      throw output_error(files[k].path, "cannot rename the temporary file: " + errno_text(err));
    }
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_files_atomically({{path, content}});
}

// ---------------------------------------------------------------------------------------
// trajectory.csv

namespace {

// rows per piece of trajectory.csv: about 150 kB of text for the paper's columns
constexpr std::size_t kPieceRows = 256;

// the header: the column names with their units, name[unit] (docs/MEASURES.md)
std::string trajectory_header(const std::vector<Column>& cols) {
  std::string out;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (c) out += ',';
    out += unit_header(cols[c].name, cols[c].unit);
  }
  return out + '\n';
}

// the rows of samples [first, last) written from `out`, which has room for
// (last - first) rows of every column at its widest; returns the end of the text.
// 10 significant digits (printf's %.10g, write_general10), "0" for -0, a non-finite
// value an empty cell
char* write_rows(const std::vector<Sample>& samples, const std::vector<Column>& cols, std::size_t first,
                 std::size_t last, char* out) {
  for (std::size_t k = first; k < last; ++k) {
    const Sample& s = samples[k];
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) *out++ = ',';
      const double v = cols[c].get(s);
      if (std::isfinite(v)) out = write_general10(out, v == 0.0 ? 0.0 : v);
    }
    *out++ = '\n';
  }
  return out;
}

}  // namespace

ContentWriter trajectory_csv_writer(const std::vector<Sample>& samples, int threads) {
  return trajectory_csv_writer(samples, trajectory_columns(), threads);
}

ContentWriter trajectory_csv_writer(const std::vector<Sample>& samples, const std::vector<Column>& cols,
                                    int threads) {
  return [&samples, &cols, threads](const std::function<void(std::string_view)>& emit) {
    emit(trajectory_header(cols));

    // pieces of kPieceRows rows: a thread takes the next piece, writes it into a buffer
    // and emits it once every earlier piece has been emitted, so the text does not
    // depend on the number of threads and each thread holds one buffer at a time
    const std::size_t pieces = (samples.size() + kPieceRows - 1) / kPieceRows;
    const std::size_t room = kPieceRows * (cols.size() * (kGeneral10Chars + 1) + 1);
    std::mutex mutex;
    std::condition_variable turn;
    std::size_t emitted = 0;  // pieces emitted so far
    bool failed = false;      // a piece failed: the others stop
    std::vector<std::unique_ptr<char[]>> spare;  // buffers of emitted pieces
    run_jobs(pieces, worker_threads(threads, pieces), [&](std::size_t i) {
      try {
        std::unique_ptr<char[]> buffer;
        {
          std::lock_guard lock(mutex);
          if (!spare.empty()) buffer = std::move(spare.back()), spare.pop_back();
        }
        if (!buffer) buffer = std::make_unique_for_overwrite<char[]>(room);
        const std::size_t first = i * kPieceRows, last = std::min(samples.size(), first + kPieceRows);
        const char* end = write_rows(samples, cols, first, last, buffer.get());
        {
          std::unique_lock lock(mutex);
          turn.wait(lock, [&] { return emitted == i || failed; });
          if (failed) return;
        }
        emit({buffer.get(), static_cast<std::size_t>(end - buffer.get())});  // alone: its turn
        {
          std::lock_guard lock(mutex);
          ++emitted;
          spare.push_back(std::move(buffer));
        }
        turn.notify_all();
      } catch (...) {
        {
          std::lock_guard lock(mutex);
          failed = true;
        }
        turn.notify_all();
        throw;
      }
    });
  };
}

std::string trajectory_csv(const std::vector<Sample>& samples, int threads) {
  return trajectory_csv(samples, trajectory_columns(), threads);
}

std::string trajectory_csv(const std::vector<Sample>& samples, const std::vector<Column>& cols, int threads) {
  std::string text;
  trajectory_csv_writer(samples, cols, threads)([&](std::string_view piece) { text += piece; });
  return text;
}

// ---------------------------------------------------------------------------------------
// summary.json

namespace {

// the flat vocabulary: values in SI, their units, and why the others are absent
void measures_json(const Scenario& s, const Measures& m, nlohmann::json& j) {
  nlohmann::json values = nlohmann::json::object(), units = nlohmann::json::object(),
                 absent = nlohmann::json::object();
  const std::vector<MeasureInfo>& table = measure_table();
  for (std::size_t k = 0; k < table.size(); ++k) {
    if (!(table[k].outputs & kInSummary) || !measure_applies(table[k], s)) continue;
    units[table[k].name] = table[k].unit;
    if (m.present(k))
      values[table[k].name] = m.value(k);
    else
      absent[table[k].name] = m.absent_reason(k);
  }
  j["measures"] = values;
  j["measure_units"] = units;
  j["measures_absent"] = absent;
}

}  // namespace

// the energy account (docs/MODEL.md §19): per cylinder the integrals of its
// EnergyFlows, the totals, and the two balances with what is left of them; the slewing
// crane's fourth drive after the cylinders (docs/MODEL.md §26); on the load-sensing
// supply also the pump line's block and the compensators' term (§36); with a
// counterbalance valve the poppets' term (§19a)
nlohmann::json energy_json(const Scenario& s, const SimulationResult& r) {
  const bool load_sensing = s.crane.hydraulics.load_sensing();
  const bool counterbalance = std::any_of(s.crane.cylinders.begin(), s.crane.cylinders.end(),
                                          [](const Cylinder& c) { return c.counterbalance; });
  const auto num = json_number;
  nlohmann::json cyl = nlohmann::json::array();
  double hydraulic_residual = 0.0;
  const auto block = [&](const EnergyFlows& f) {
    nlohmann::json b = {{"supply_J", num(f.supply)},
                        {"tank_J", num(f.tank)},
                        {"throttling_J", num(f.throttling)},
                        {"relief_J", num(f.relief)},
                        {"leakage_J", num(f.leakage)},
                        {"compression_J", num(f.compression)},
                        {"friction_J", num(f.friction)},
                        {"end_stop_damping_J", num(f.stop_damping)},
                        {"end_stop_spring_J", num(f.stop_spring)},
                        {"work_J", num(f.work)}};
    if (load_sensing) b["compensation_J"] = num(f.compensation);
    if (counterbalance) b["counterbalance_J"] = num(f.counterbalance);
    hydraulic_residual += f.input() - f.dissipated() - f.compression - f.stop_spring - f.work;
    return b;
  };
  for (const EnergyFlows& f : r.energy) cyl.push_back(block(f));
  EnergyFlows sum = total(r.energy);
  if (s.slewing.enabled) {
    cyl.push_back(block(r.slew_energy));
    sum += r.slew_energy;
  }
  nlohmann::json pump;
  if (load_sensing) {
    pump = block(r.pump_energy);
    sum += r.pump_energy;
  }
  nlohmann::json out = {{"cylinders", cyl},
          {"hydraulic_input_J", num(sum.input())},
          {"dissipated_J", num(sum.dissipated())},
          {"stored_in_oil_J", num(sum.compression)},
          {"work_J", num(sum.work)},
          {"lock_loss_J", num(r.stats.lock_loss_J)},
          {"mechanical_change_J", num(r.mechanical_energy_change)},
          // input - dissipated - stored - end-stop springs - work: zero up to rounding
          {"hydraulic_balance_residual_J", num(hydraulic_residual)},
          // work - lock losses - change of kinetic + potential: the integration error
          {"mechanical_balance_residual_J",
           num(sum.work - r.stats.lock_loss_J - r.mechanical_energy_change)}};
  if (load_sensing) out["pump_line"] = pump;
  return out;
}

nlohmann::json summary_json(const Scenario& s, const SimulationResult& r) {
  const std::vector<Column>& cols = trajectory_columns(s);
  const Measures m = measure_run(s, r);
  nlohmann::json j;
  measures_json(s, m, j);

  // the scenario as resolved, and the units of the CSV columns
  j["scenario"] = to_json(s);
  nlohmann::json units = nlohmann::json::object();
  for (const Column& c : cols) units[c.name] = c.unit;
  j["columns"] = units;

  // how the run ended; "partial": the trajectory stops at status.t, before t_end, because
  // the run ended early (a geometric limit or a solver failure, see docs/VERIFICATION.md,
  // "The rules of robustness")
  j["status"] = {
      {"reason", to_string(r.status.reason)},
      {"partial", !r.status.ok()},
      {"t", json_number(r.status.t)},
      {"cvode_flag", r.status.cvode_flag},
      {"message", r.status.message},
      {"samples", r.samples.size()},
  };

  // CVODE's counters
  const SolverStats& st = r.stats;
  j["solver"] = {
      {"steps", st.steps},
      {"rhs_evals", st.rhs_evals},
      {"jac_evals", st.jac_evals},
      {"error_test_failures", st.error_test_failures},
      {"nonlinear_iterations", st.nonlinear_iterations},
      {"convergence_failures", st.convergence_failures},
      {"restarts", st.restarts},
      {"continued", st.continued},
      {"lock_loss_J", st.lock_loss_J},
      {"wall_time_s", json_number(st.wall_time_s)},
  };

  // min and max of every column with their times
  const std::vector<Extremum> ext = column_extremes(r.samples, cols);
  nlohmann::json extremes = nlohmann::json::object();
  for (std::size_t c = 0; c < cols.size() && c < ext.size(); ++c) {
    extremes[cols[c].name] = {
        {"min", json_number(ext[c].min)},
        {"t_min", json_number(ext[c].t_min)},
        {"max", json_number(ext[c].max)},
        {"t_max", json_number(ext[c].t_max)},
    };
  }
  j["extremes"] = extremes;

  // the paper's table, reported beside computed
  nlohmann::json table = nlohmann::json::array();
  for (const PaperRow& row : paper_table(m)) {
    table.push_back({
        {"quantity", row.quantity},
        {"measure", row.measure},
        {"unit", row.unit},
        {"reported", json_number(row.reported)},
        {"computed", json_number(row.computed)},
        {"at_time", json_number(row.at_time)},
        {"role", row.role},
    });
  }
  j["paper_table"] = table;
  j["energy"] = energy_json(s, r);
  j["warnings"] = model_warnings(s, m);
  // the run's status as physics: at the top of the file (summary_text)
  const RunPhysics physics = run_physics(s, m);
  j["physical"] = physics.physical;
  j["physical_reasons"] = physics.reasons;
  return j;
}

std::string summary_text(const nlohmann::json& summary) {
  // (nlohmann::json keeps its keys sorted: an ordered copy puts the status first)
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const char* k : {"physical", "physical_reasons"})
    if (summary.contains(k)) o[k] = nlohmann::ordered_json::parse(summary[k].dump());
  for (auto it = summary.begin(); it != summary.end(); ++it)
    if (!o.contains(it.key())) o[it.key()] = nlohmann::ordered_json::parse(it.value().dump());
  return o.dump(2) + "\n";
}

}  // namespace jibsim::io
