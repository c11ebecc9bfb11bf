// sweep_merge.cpp - joining shard directories into one: the same sweep (hash) in
// every directory, each shard complete, every case exactly once; the merged
// directory is itself a complete shard 0/1 (studies/sweep.hpp). The rows are
// streamed, a k-way merge of the shards' sorted results.csv: memory does not grow
// with the number of cases.
#include "jibsim/io/sweep_shard.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/sweep_journal.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"

namespace jibsim::io {

using namespace sweep;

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

namespace {

// one shard's results.csv, read a row at a time
struct ShardRows {
  std::string dir, shard;
  std::ifstream in;
  std::unique_ptr<RowReader> reader;
  long k = -1;  // the case of `line`, -1 once the file is read
  std::string line;
  void advance() {
    const long before = k;
    if (!reader->next(k, line)) {
      if (reader->valid_bytes() != fs::file_size(fs::path(dir) / "results.csv"))
        throw InputError(dir, "results.csv", "",
                         "a malformed row after case " + (before < 0 ? std::string("(none)") : std::to_string(before)));
      k = -1;
    } else if (k <= before) {
      throw InputError(dir, "results.csv", std::to_string(k), "the rows are not in case order");
    }
  }
};

// the rows of every directory's results.csv in case order, each case exactly once,
// to `emit` (the header first); throws InputError for anything that does not fit
void merge_rows(const std::vector<std::string>& dirs, long n_cases,
                const std::function<void(std::string_view)>& emit) {
  std::vector<std::unique_ptr<ShardRows>> files;
  std::string header;
  for (const std::string& dir : dirs) {
    const nlohmann::json j = read_sweep_json(fs::path(dir) / "sweep.json", dir);
    auto f = std::make_unique<ShardRows>();
    f->dir = dir;
    f->shard = j.contains("shard")
                   ? fmt::format("{}/{}", j["shard"].value("index", -1L), j["shard"].value("count", -1L))
                   : "?";
    const fs::path results_path = fs::path(dir) / "results.csv";
    if (!fs::exists(results_path))
      throw InputError(dir, "results.csv", f->shard,
                       "shard " + f->shard + " is not complete (no results.csv); rerun its sweep command");
    f->in.open(results_path, std::ios::binary);
    std::string h;
    std::getline(f->in, h);
    if (header.empty()) header = h;
    if (h != header) throw InputError(dir, "results.csv", "", "its header differs from " + dirs.front());
    f->in.clear();
    f->in.seekg(0);
    std::vector<std::string> cols;
    split_csv(header, cols);
    f->reader = std::make_unique<RowReader>(f->in, cols.size(), [n_cases](long k, const std::vector<std::string>&) {
      return k >= 0 && k < n_cases;
    });
    f->advance();
    files.push_back(std::move(f));
  }
  emit(header);
  emit("\n");

  // the next case of all files together: a k-way merge of sorted files
  long rows = 0, missing = -1;
  const ShardRows* previous = nullptr;
  long previous_k = -1;
  for (;;) {
    ShardRows* best = nullptr;
    for (auto& f : files)
      if (f->k >= 0 && (!best || f->k < best->k)) best = f.get();
    if (!best) break;
    if (best->k == previous_k)
      throw InputError(best->dir, "results.csv", std::to_string(best->k),
                       "case " + std::to_string(best->k) + " is also in " + previous->dir);
    if (missing < 0 && best->k != previous_k + 1) missing = previous_k + 1;
    emit(best->line);
    emit("\n");
    ++rows;
    previous = best;
    previous_k = best->k;
    best->advance();
  }

  // together they cover the sweep
  if (rows != n_cases) {
    if (missing < 0) missing = previous_k + 1;
    throw InputError("sweep-merge", "cases", std::to_string(rows),
                     fmt::format("the directories hold {} of {} cases (case {} is missing); "
                                 "is a shard directory left out?", rows, n_cases, missing));
  }
}

}  // namespace

long merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("sweep-merge", "DIR", "", "no shard directories given");
  // the same sweep in every directory
  nlohmann::json first;
  for (const std::string& dir : dirs) {
    const fs::path json_path = fs::path(dir) / "sweep.json";
    if (!fs::exists(json_path)) throw InputError(dir, "sweep.json", "", "not a sweep directory (no sweep.json)");
    const nlohmann::json j = read_sweep_json(json_path, dir);
    if (first.is_null())
      first = j;
    else if (j.value("hash", "") != first.value("hash", ""))
      throw InputError(dir, "sweep.json", j.value("hash", ""),
                       "another sweep than " + dirs.front() + " (hash " + first.value("hash", "") + ")");
  }
  const long n_cases = first.value("cases", 0L);

  // a first pass checks that the rows fit, without keeping them
  merge_rows(dirs, n_cases, [](std::string_view) {});

  // the merged directory is itself a complete shard 0/1: a new one, or an earlier merge
  // of this sweep, never another sweep's or a shard's directory
  refuse_other_sweep(out_dir, first.value("hash", ""));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError(out_dir, "output", "", "cannot create the output directory");
  nlohmann::json j = first;
  j["shard"] = {{"index", 0}, {"count", 1}};
  j["merged_from"] = dirs;
  auto rows = [&dirs, n_cases](const std::function<void(std::string_view)>& emit) { merge_rows(dirs, n_cases, emit); };
  write_files_atomically({
      {(fs::path(out_dir) / "sweep.json").string(), j.dump(2) + "\n"},
      {(fs::path(out_dir) / "journal.csv").string(), ContentWriter(rows)},
      {(fs::path(out_dir) / "results.csv").string(), ContentWriter(rows)},
  });
  return n_cases;
}

}  // namespace jibsim::io
