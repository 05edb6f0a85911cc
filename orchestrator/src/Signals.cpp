#include "Signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>

namespace cfddem::orch {

namespace {

volatile std::sig_atomic_t gStopSignals = 0;

void say(const char* msg, size_t n) { (void)!::write(STDERR_FILENO, msg, n); }

void onStopSignal(int sig) {
  const bool repeat = gStopSignals > 0;
  gStopSignals = gStopSignals + 1;
  if (!repeat) return;
  if (sig == SIGINT) {
    const char msg[] = "\norchestrator: second interrupt, aborting without a checkpoint\n";
    say(msg, sizeof msg - 1);
    ::_exit(130);  // the services die with us (PR_SET_PDEATHSIG)
  }
  const char msg[] = "\norchestrator: SIGTERM again: still finishing the window and writing the checkpoint "
                     "(a second Ctrl-C or SIGKILL ends the run without one)\n";
  say(msg, sizeof msg - 1);
}

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waits return and the loop checks the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stopRequested() { return gStopSignals > 0; }

}  // namespace cfddem::orch
