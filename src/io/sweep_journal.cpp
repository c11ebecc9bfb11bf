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
#include <iterator>
#include <queue>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/io/writers.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"
#include "jibsim/io/writers.hpp"

namespace jibsim::io {

using sweep::Definition;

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

// ---------------------------------------------------------------------------------------
// sets of cases and rows read a line at a time

bool IntervalSet::contains(long p) const {
  auto it = iv_.upper_bound(p);  // the first interval starting after p
  if (it == iv_.begin()) return false;
  --it;
  return p < it->second;
}

bool IntervalSet::insert(long p) {
  if (contains(p)) return false;
  ++size_;
  auto next = iv_.lower_bound(p + 1);  // starts after p (none starts at p)
  const bool joins_next = next != iv_.end() && next->first == p + 1;
  auto prev = next == iv_.begin() ? iv_.end() : std::prev(next);
  const bool joins_prev = prev != iv_.end() && prev->second == p;
  if (joins_prev && joins_next) {
    prev->second = next->second;
    iv_.erase(next);
  } else if (joins_prev) {
    prev->second = p + 1;
  } else if (joins_next) {
    const long end = next->second;
    iv_.erase(next);
    iv_.emplace(p, end);
  } else {
    iv_.emplace(p, p + 1);
  }
  return true;
}

RowReader::RowReader(std::istream& in, std::size_t n_fields, RowCheck accept)
    : in_(in), n_fields_(n_fields), accept_(std::move(accept)) {
  // the header: a complete first line
  if (std::getline(in_, header_) && !in_.eof()) {
    valid_bytes_ = header_.size() + 1;
  } else {
    header_.clear();
    stopped_ = true;
  }
}

bool RowReader::next(long& k, std::string& line) {
  if (stopped_) return false;
  if (!std::getline(in_, line) || in_.eof()) {  // the end, or a partial last line
    stopped_ = true;
    return false;
  }
  // text only: a NUL or another control byte is a damaged row
  const bool text_only = std::none_of(line.begin(), line.end(), [](char c) {
    return (static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == '\x7f';
  });
  k = -1;
  if (!text_only || !split_csv(line, fields_) || fields_.size() != n_fields_ || !parse_long(fields_[0], k) ||
      !accept_(k, fields_)) {
    stopped_ = true;
    return false;
  }
  valid_bytes_ += line.size() + 1;
  return true;
}

RowFile read_rows(const std::string& text, std::size_t n_fields, const RowCheck& accept) {
  RowFile f;
  std::istringstream in(text);
  RowReader reader(in, n_fields, [&](long k, const std::vector<std::string>& fields) {
    return !f.rows.count(k) && accept(k, fields);
  });
  f.header = reader.header();
  long k;
  std::string line;
  while (reader.next(k, line)) f.rows.emplace(k, line);
  f.valid_bytes = reader.valid_bytes();
  return f;
}

std::string row_status(const std::string& line, std::size_t n_inputs) {
  std::vector<std::string> fields;
  split_csv(line, fields);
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

Journal::Journal(const std::string& dir, const std::string& header, std::size_t n_fields, long shard_count,
                 const RowCheck& in_shard)
    : path_((fs::path(dir) / "journal.csv").string()), shard_count_(shard_count) {
  // a journal is a regular file: never appended through a link or into a device
  io::check_replaceable(path_);
  // keep the valid rows, cut off a partial or broken tail
  std::size_t valid_bytes = 0;
  if (fs::exists(path_)) {
    std::ifstream in(path_, std::ios::binary);
    RowReader reader(in, n_fields, [&](long k, const std::vector<std::string>& fields) {
      return !done_.contains(k / shard_count_) && in_shard(k, fields);
    });
    long k;
    std::string line;
    while (reader.next(k, line)) done_.insert(k / shard_count_);
    valid_bytes = reader.valid_bytes();
    if (valid_bytes > 0 && reader.header() != header)
      throw InputError(dir, "journal.csv", reader.header().substr(0, 60), "the journal's header does not match this sweep");
    in.close();
    if (valid_bytes < fs::file_size(path_)) fs::resize_file(path_, valid_bytes);
  }

  // append from here on; a new journal starts with the header
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, "output", "", std::strerror(errno));
  if (valid_bytes == 0 && !write_all(fd_, header + "\n")) {
    const int err = errno;
    ::close(fd_);
    throw InputError(path_, "output", "", std::strerror(err));
  }
}

Journal::~Journal() { ::close(fd_); }

void Journal::append(long k, const std::string& line) {
  if (!write_all(fd_, line)) throw InputError(path_, "output", "", std::strerror(errno));
  done_.insert(k / shard_count_);
}

void Journal::sync() { ::fsync(fd_); }

ContentWriter sorted_journal_writer(const std::string& journal_path, const std::string& header,
                                        std::size_t n_fields, long shard_index, long shard_count, long expected) {
  return [=](const std::function<void(std::string_view)>& emit) {
    std::ifstream in(journal_path, std::ios::binary);
    RowReader reader(in, n_fields, [](long, const std::vector<std::string>&) { return true; });
    emit(header);
    emit("\n");
    // rows ahead of the next case wait in a min-heap until it comes
    using Row = std::pair<long, std::string>;
    std::priority_queue<Row, std::vector<Row>, std::greater<>> ahead;
    long next = shard_index, written = 0;
    auto write_ready = [&] {
      while (!ahead.empty() && ahead.top().first == next) {
        emit(ahead.top().second);
        emit("\n");
        ahead.pop();
        next += shard_count;
        ++written;
      }
    };
    long k;
    std::string line;
    while (reader.next(k, line)) {
      if (k < next || (k - shard_index) % shard_count != 0)
        throw InputError(journal_path, "journal.csv", std::to_string(k), "a row of another shard or a duplicate");
      ahead.emplace(k, std::move(line));
      write_ready();
    }
    if (written != expected || !ahead.empty())
      throw InputError(journal_path, "journal.csv", std::to_string(written),
                       fmt::format("the journal holds {} of the shard's {} cases in order", written, expected));
  };
}

void write_results(const std::string& dir, const std::string& header, std::size_t n_fields, long shard_index,
                   long shard_count, long expected) {
  const std::string journal = (fs::path(dir) / "journal.csv").string();
  write_files_atomically({{(fs::path(dir) / "results.csv").string(),
                               sorted_journal_writer(journal, header, n_fields, shard_index, shard_count, expected)}});
}

}  // namespace jibsim::io
