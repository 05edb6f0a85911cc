#pragma once
// Owns simulated time: launches the two services, drives integer-numbered coupling
// windows through a coupling scheme, writes checkpoints and outputs, recovers from
// service failures, and stops cleanly on SIGINT/SIGTERM.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "CheckpointStore.hpp"
#include "CouplingScheme.hpp"
#include "DiagnosticsSeries.hpp"
#include "RunConfig.hpp"
#include "ServiceClient.hpp"
#include "Xdmf.hpp"

namespace cfddem::orch {

struct RunOptions {
  enum class Start { Fresh, Resume, Restart };
  std::string outDir;
  Start start = Start::Fresh;
  std::string restartPath;
  bool force = false;       // accept a checkpoint whose config hash differs
  std::string exeDir;       // directory of the orchestrator executable
  bool quiet = false;       // no progress lines on stdout
  /// Called once the run is complete and its files are closed (main: the report). An
  /// exception it throws is logged as a warning; the run stays complete.
  std::function<void(const std::string& outDir, const RunConfig& cfg)> afterComplete;
};

/// A run that cannot start or go on for a reason that is not a service failure.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the SIGINT/SIGTERM handlers: the first asks for checkpoint-and-stop after the
/// current window, the second aborts.
void installStopHandlers();
bool stopRequested();

class Orchestrator {
 public:
  Orchestrator(RunConfig config, RunOptions options);
  ~Orchestrator();
  /// Runs to the end; returns the process exit code (0 done or stopped with a checkpoint).
  int run();

 private:
  void prepareOutput();
  std::optional<CheckpointInfo> startingCheckpoint();
  void checkManifest(const CheckpointInfo& info, bool fatal);
  void launchAndConfigure(int attempt);
  void restore(const CheckpointInfo& info);
  void resetFresh();
  std::string writeState(uint64_t window, const std::string& finalDir);
  void writeOrchestratorState(const std::string& path, uint64_t window) const;
  void readOrchestratorState(const std::string& path, uint64_t window);
  void afterWindow(uint64_t window, const WindowResult& result, const WindowTiming& timing);
  void takeSnapshots(uint64_t window);
  bool snapshotDue(uint64_t window) const;
  void progress(uint64_t window, const WindowResult& result, bool force);
  void writeSummary(const std::string& status);
  void stopServices(const std::string& reason);
  void killServices();

  RunConfig cfg_;
  RunOptions opts_;
  std::string socketDir_;
  std::unique_ptr<ServiceClient> fluid_;
  std::unique_ptr<ServiceClient> dem_;
  std::unique_ptr<CouplingScheme> scheme_;
  std::unique_ptr<CheckpointStore> store_;
  std::unique_ptr<DiagnosticsSeries> series_;
  ExchangeState exchange_;
  std::vector<std::string> checkpointsWritten_;
  std::vector<uint64_t> snapshotWindows_;
  std::vector<SnapshotRecord> demSnapshots_, fluidSnapshots_;
  WindowResult lastResult_;
  uint64_t startWindow_ = 0;
  uint64_t windowsThisSession_ = 0;
  double wallStart_ = 0;
  double wallBase_ = 0;  // wall seconds of earlier sessions of this run
  double lastProgress_ = -1e30;
  double demWait_ = 0, fluidWait_ = 0;
  double demCompute_ = 0, fluidCompute_ = 0;
  int recoveries_ = 0;
};

}  // namespace cfddem::orch
