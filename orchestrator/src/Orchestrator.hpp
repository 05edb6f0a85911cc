#pragma once
// Owns simulated time: launches the two services, drives integer-numbered coupling
// windows through a coupling scheme, writes checkpoints and outputs, recovers from
// service failures, and stops cleanly on SIGINT/SIGTERM.
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "CheckpointStore.hpp"
#include "CouplingScheme.hpp"
#include "DiagnosticsSeries.hpp"
#include "RunConfig.hpp"
#include "RunDirectory.hpp"
#include "SocketDirectory.hpp"
#include "RunError.hpp"
#include "RunLock.hpp"
#include "ServiceClient.hpp"
#include "Signals.hpp"
#include "SnapshotSchedule.hpp"

namespace cfddem::orch {

struct RunOptions {
  using Start = StartMode;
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

class Orchestrator {
 public:
  Orchestrator(RunConfig config, RunOptions options);
  ~Orchestrator();
  /// Runs to the end; returns the process exit code (0 done or stopped with a checkpoint,
  /// 1 failed, kExitDiskFull when the disk filled up).
  int run();
  /// Exit code of a run stopped by a full disk (resumable once space is freed).
  static constexpr int kExitDiskFull = 3;

 private:
  void prepareOutput();
  std::optional<CheckpointInfo> startingCheckpoint();
  std::optional<CheckpointInfo> olderCheckpoint(uint64_t below, std::vector<std::string>& warnings) const;
  void openDiagnostics(const std::optional<CheckpointInfo>& from);
  /// What the failures since the run started left to go on with.
  struct Recovery {
    int attempt = 0;              // launches so far (names the services' logs)
    uint32_t failures = 0;        // consecutive service failures
    uint64_t failureWindow = 0;   // the latest window one of them reached
    std::set<uint64_t> unrestorable;  // checkpoints that verified but did not restore
  };
  /// The windows from startWindow_ to the end, with periodic and stop checkpoints; the exit code.
  int runWindows(std::optional<CheckpointInfo>& from, Recovery& rec);
  /// The final state, summary and report of a complete run; the exit code.
  int finishRun();
  /// After a service failure: the services ended and the checkpoint to restart from chosen;
  /// an exit code when the run cannot go on, nullopt to relaunch.
  std::optional<int> recover(const ServiceFailure& f, std::optional<CheckpointInfo>& from, Recovery& rec);
  /// A checkpoint that verified but did not restore: `from` becomes the next older restorable
  /// one (or none: window 0); false for a --restart checkpoint outside the store.
  bool fallBack(std::optional<CheckpointInfo>& from, Recovery& rec, const std::string& why);
  int failedRestart(const std::string& why);
  std::optional<CheckpointInfo> newestRestorable(uint64_t below, const Recovery& rec) const;
  /// A write failed for want of space (DiskFullError, or a service's ERROR_CODE_DISK_FULL):
  /// stops without relaunching, exit status kExitDiskFull.
  int stopForDiskFull(const std::string& what);
  void launchAndConfigure(int attempt);
  void restore(const CheckpointInfo& info);
  void resetFresh();
  std::string writeState(uint64_t window, const std::string& finalDir);
  void afterWindow(uint64_t window, const WindowResult& result, const WindowTiming& timing);
  void progress(uint64_t window, const WindowResult& result, bool force);
  /// False when summary.json could not be written (then it is absent, never empty).
  bool writeSummary(const std::string& status, const std::string& reason = "");
  void stopServices(const std::string& reason);
  void killServices();

  RunConfig cfg_;
  RunOptions opts_;
  std::unique_ptr<RunLock> lock_;  // first taken, last released
  SnapshotSchedule snapshots_;
  std::unique_ptr<SocketDirectory> sockets_;
  std::unique_ptr<ServiceClient> fluid_;
  std::unique_ptr<ServiceClient> dem_;
  std::unique_ptr<CouplingScheme> scheme_;
  std::unique_ptr<CheckpointStore> store_;
  std::unique_ptr<DiagnosticsSeries> series_;
  IntervalAccumulator interval_;  // the windows since the last diagnostics row
  ExchangeState exchange_;
  WindowResult lastResult_;
  nlohmann::json fluidSpinup_;  // the fluid's spin-up at configure (null: none)
  uint64_t startWindow_ = 0;
  uint64_t windowReached_ = 0;  // windows completed (what summary.json reports)
  std::string writing_;         // the output being written, for a disk-full message
  std::string summaryError_;    // why the last summary write failed
  bool summaryDiskFull_ = false;  // ... and whether for want of space
  uint64_t windowsThisSession_ = 0;
  double wallStart_ = 0;
  double wallBase_ = 0;  // wall seconds of earlier sessions of this run
  double lastProgress_ = -1e30;
  double rateMarkTime_ = -1;       // end of this process's first window (progress(): the ETA's rate)
  uint64_t rateMarkWindows_ = 0;   // windowsThisSession_ then
  double demWait_ = 0, fluidWait_ = 0;
  double demCompute_ = 0, fluidCompute_ = 0;
  int recoveries_ = 0;
};

}  // namespace cfddem::orch
