#pragma once
// SIGINT/SIGTERM ask for an orderly stop: the current window is finished, a checkpoint is
// written and the run exits 0 (README, "Ctrl-C or SIGTERM"). The rule for repeats:
//  * SIGTERM never aborts, however often it comes. Slurm's scancel sends TERM to every
//    process of the job and the sweep's task runner forwards the one it gets, so a run
//    under Slurm sees two; a process manager may signal the whole group. Each repeat is
//    noted on stderr and the stop goes on.
//  * SIGINT after an earlier stop signal (a second Ctrl-C) aborts at once, without a
//    checkpoint (exit 130): the one way to give up on the orderly stop from a terminal.
// SIGKILL ends a run without a checkpoint too; the services die with it (PR_SET_PDEATHSIG).
// SIGPIPE is ignored (a dead peer shows up as a failed send).
namespace cfddem::orch {

void installStopHandlers();
bool stopRequested();

}  // namespace cfddem::orch
