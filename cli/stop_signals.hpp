// stop_signals.hpp - SIGINT and SIGTERM turned into a stop flag that the library
// polls (SimulationOptions::stop_flag and the sweep's and optimiser's own), for the
// lifetime of one command; the previous handlers are restored after.
#pragma once

#include <csignal>

namespace jibsim::cli {

class StopSignals {
 public:
  StopSignals();  ///< clears the flag and installs the handlers
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// true once SIGINT or SIGTERM has arrived
  static const volatile bool* flag();
  static bool requested() { return *flag(); }
  /// the exit code for an interrupted command: 128 + the signal (130 SIGINT, 143 SIGTERM)
  static int exit_code();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace jibsim::cli
