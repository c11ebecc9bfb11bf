// progress.hpp - the one-line progress display of the commands that run many
// simulations (sweep, optimize, calibrate): drawn on stderr only when it is a
// terminal, redrawn at most every 0.1 s, ended with a newline when it was drawn.
#pragma once

#include <unistd.h>

#include <chrono>
#include <string>
#include <utility>

#include "console.hpp"

namespace jibsim::cli {

class ProgressLine {
 public:
  /// `label` starts the line ("sweep", "optimize", "calibrate").
  explicit ProgressLine(std::string label) : label_(std::move(label)), shown_(::isatty(STDERR_FILENO) == 1) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { finish(); }

  /// Whether the display is drawn at all (stderr is a terminal).
  bool shown() const { return shown_; }

  /// Redraws "LABEL: [####      ] DONE/TOTAL UNIT, DETAIL, ELAPSED s, eta N s" (no bar
  /// and no eta when `total` is 0, unknown); `detail()` gives the text after the count
  /// and is called only when the line is drawn. The last step (done == total) is
  /// always drawn.
  template <typename Detail>
  void update(long done, long total, const char* unit, Detail&& detail) {
    if (!shown_) return;
    const auto now = std::chrono::steady_clock::now();
    if ((total == 0 || done < total) && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (first_done_ < 0) first_done_ = done - 1;
    const std::string text = detail();
    if (total <= 0) {
      print_stderr("\r{}: {} {}{}{}, {:.1f} s ", label_, done, unit, text.empty() ? "" : ", ", text, elapsed);
      return;
    }
    const double rate = elapsed > 0 ? (done - first_done_) / elapsed : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total);
    print_stderr("\r{}: [{:#<{}}{:<{}}] {}/{} {}{}{}, {:.1f} s, eta {:.0f} s ", label_, "", filled, "",
                 kWidth - filled, done, total, unit, text.empty() ? "" : ", ", text, elapsed, eta);
  }

  /// Ends the line (a newline) if anything was drawn; later updates start a new one.
  void finish() {
    if (drawn_) print_stderr("\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  bool shown_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  long first_done_ = -1;
};

}  // namespace jibsim::cli
