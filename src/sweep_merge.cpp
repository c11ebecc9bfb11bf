// sweep_merge.cpp - joining shard directories into one: the same sweep (hash) in
// every directory, each shard complete, every case exactly once; the merged
// directory is itself a complete shard 0/1 (see jibsim/sweep.hpp).
#include "jibsim/sweep.hpp"

#include <filesystem>
#include <map>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/sweep_journal.hpp"
#include "jibsim/error.hpp"
#include "io/file_set.hpp"
#include "jibsim/io/text.hpp"

namespace jibsim::sweep {

namespace fs = std::filesystem;

namespace {

// what `sweep` refuses too: a directory holding another sweep, a shard (whose journal
// the merge would replace) or a journal without its sweep.json
void refuse_other_sweep(const std::string& out_dir, const std::string& hash) {
  const fs::path json_path = fs::path(out_dir) / "sweep.json";
  if (!fs::exists(json_path)) {
    if (fs::exists(fs::path(out_dir) / "journal.csv"))
      throw InputError(out_dir, "journal.csv", "", "a journal without sweep.json; remove it or use a new directory");
    return;
  }
  const nlohmann::json old = read_sweep_json(json_path, out_dir);
  const std::string old_hash = old.value("hash", "");
  if (old_hash != hash)
    throw InputError(out_dir, "sweep.json", old_hash,
                     "the directory holds another sweep (hash " + old_hash + ", this one " + hash +
                         "); use a new directory or remove it");
  if (!old.contains("merged_from"))
    throw InputError(out_dir, "sweep.json", old_hash,
                     fmt::format("the directory holds shard {}/{} of this sweep; merge into a new directory",
                                 old.contains("shard") ? old["shard"].value("index", -1L) : -1L,
                                 old.contains("shard") ? old["shard"].value("count", -1L) : -1L));
}

}  // namespace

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
    const nlohmann::json j = read_sweep_json(json_path, dir);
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
    io::split_csv(header, cols);
    const RowFile f = read_rows(text, cols.size(), [&](long k, const std::vector<std::string>&) { return k >= 0 && k < n_cases; });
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

  // the merged directory is itself a complete shard 0/1: a new one, or an earlier merge
  // of this sweep, never another sweep's or a shard's directory
  refuse_other_sweep(out_dir, first.value("hash", ""));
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
