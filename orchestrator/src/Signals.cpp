#include "Signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>

namespace cfddem::orch {

namespace {

volatile std::sig_atomic_t gStopSignals = 0;

void onStopSignal(int) {
  gStopSignals = gStopSignals + 1;
  if (gStopSignals >= 2) {
    const char msg[] = "\norchestrator: second interrupt, aborting without a checkpoint\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(130);  // the services die with us (PR_SET_PDEATHSIG)
  }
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
