// sweep_journal.cpp - sweep.json, journal.csv and results.csv of a sweep directory:
// reading their valid rows, claiming a directory for a shard, appending to the
// journal and writing the results (see sweep_journal.hpp).
#include "io/sweep_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/error.hpp"
#include "io/file_set.hpp"
#include "jibsim/io/text.hpp"
#include "jibsim/io/writers.hpp"

namespace jibsim::sweep {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

RowFile read_rows(const std::string& text, std::size_t n_fields, const RowCheck& accept) {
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
      // text only: a NUL or another control byte is a damaged row
      const bool text_only = std::none_of(line.begin(), line.end(), [](char c) {
        return (static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == '\x7f';
      });
      long k = -1;
      if (!text_only || !io::split_csv(line, fields) || fields.size() != n_fields || !io::parse_long(fields[0], k) ||
          !accept(k, fields) || f.rows.count(k))
        break;
      f.rows.emplace(k, line);
    }
    pos = nl + 1;
    f.valid_bytes = pos;
  }
  return f;
}

std::string row_status(const std::string& line, std::size_t n_inputs) {
  std::vector<std::string> fields;
  io::split_csv(line, fields);
  return fields.size() > n_inputs + 1 ? fields[n_inputs + 1] : std::string();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

nlohmann::json read_sweep_json(const fs::path& p, const std::string& dir) {
  try {
    return nlohmann::json::parse(read_text(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(dir, "sweep.json", "", std::string("unreadable sweep.json: ") + e.what());
  }
}

void claim_directory(const Definition& d, const std::string& dir, const std::string& hash,
                     long shard_index, long shard_count) {
  // the directory, and its sweep.json: written once, checked on every rerun
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir, "output", "", "cannot create the sweep directory" + (ec ? ": " + ec.message() : ""));
  const fs::path json_path = fs::path(dir) / "sweep.json";
  const fs::path journal_path = fs::path(dir) / "journal.csv";
  if (fs::exists(json_path)) {
    const nlohmann::json old = read_sweep_json(json_path, dir);
    const std::string old_hash = old.value("hash", "");
    const long old_i = old.contains("shard") ? old["shard"].value("index", -1L) : -1L;
    const long old_n = old.contains("shard") ? old["shard"].value("count", -1L) : -1L;
    if (old_hash != hash)
      throw InputError(dir, "sweep.json", old_hash,
                       "the directory holds another sweep (hash " + old_hash + ", this one " + hash +
                           "); use a new directory or remove it");
    if (old_i != shard_index || old_n != shard_count)
      throw InputError(dir, "sweep.json", fmt::format("{}/{}", old_i, old_n),
                       fmt::format("the directory holds shard {}/{} of this sweep, not {}/{}", old_i,
                                   old_n, shard_index, shard_count));
  } else {
    if (fs::exists(journal_path))
      throw InputError(dir, "journal.csv", "", "a journal without sweep.json; remove it or use a new directory");
    nlohmann::json j = definition_json(d);
    j["hash"] = hash;
    j["shard"] = {{"index", shard_index}, {"count", shard_count}};
    io::write_file_atomically(json_path.string(), j.dump(2) + "\n");
  }
}

Journal::Journal(const std::string& dir, const std::string& header, std::size_t n_fields, const RowCheck& in_shard)
    : path_((fs::path(dir) / "journal.csv").string()) {
  // keep the valid rows, cut off a partial or broken tail
  RowFile done;
  if (fs::exists(path_)) {
    const std::string text = read_text(path_);
    done = read_rows(text, n_fields, in_shard);
    if (done.valid_bytes > 0 && done.header != header)
      throw InputError(dir, "journal.csv", done.header.substr(0, 60), "the journal's header does not match this sweep");
    if (done.valid_bytes < text.size()) fs::resize_file(path_, done.valid_bytes);
  }
  rows_ = std::move(done.rows);

  // append from here on; a new journal starts with the header
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, "output", "", std::strerror(errno));
  if (done.valid_bytes == 0 && !write_all(fd_, header + "\n")) {
    const int err = errno;
    ::close(fd_);
    throw InputError(path_, "output", "", std::strerror(err));
  }
}

Journal::~Journal() { ::close(fd_); }

void Journal::append(long k, const std::string& line) {
  if (!write_all(fd_, line)) throw InputError(path_, "output", "", std::strerror(errno));
  rows_.emplace(k, line.substr(0, line.size() - 1));
}

void Journal::sync() { ::fsync(fd_); }

void write_results(const std::string& dir, const std::string& header, const std::map<long, std::string>& rows) {
  std::string text = header + "\n";
  for (const auto& [k, line] : rows) text += line + "\n";
  io::write_file_atomically((fs::path(dir) / "results.csv").string(), text);
}

}  // namespace jibsim::sweep
