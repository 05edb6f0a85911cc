#pragma once
// SIGINT/SIGTERM: the first asks for checkpoint-and-stop after the current window, the
// second aborts. SIGPIPE is ignored (a dead peer shows up as a failed send).
namespace cfddem::orch {

void installStopHandlers();
bool stopRequested();

}  // namespace cfddem::orch
