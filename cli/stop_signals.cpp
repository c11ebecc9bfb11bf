// stop_signals.cpp - the one signal handler of the tool: it only sets two flags.
#include "stop_signals.hpp"

#include "jibsim/report/external_program.hpp"

namespace jibsim::cli {

namespace {
volatile bool g_stop = false;
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop = true;
}
}  // namespace

StopSignals::StopSignals() {
  g_stop = false;
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
  report::set_stop_flag(&g_stop);  // a running gnuplot is ended too
}

StopSignals::~StopSignals() {
  report::set_stop_flag(nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const volatile bool* StopSignals::flag() { return &g_stop; }

int StopSignals::exit_code() { return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT); }

}  // namespace jibsim::cli
