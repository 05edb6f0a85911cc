#pragma once
// The run-directory format: where a run keeps each of its files, relative to its root.
// The orchestrator writes this layout, the report and the sweep read it.
#include <string>

namespace cfddem::orch::layout {

inline constexpr const char* kConfig = "config.yaml";
inline constexpr const char* kConfigResumed = "config.resumed.yaml";
inline constexpr const char* kLog = "orchestrator.log";
inline constexpr const char* kDiagnostics = "diagnostics.h5";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kCheckpoints = "checkpoints";
inline constexpr const char* kFinal = "final";
inline constexpr const char* kLogs = "logs";
inline constexpr const char* kSnapshots = "snapshots";
inline constexpr const char* kPlots = "plots";
inline constexpr const char* kLock = "run.lock";  // flock of the session that owns DIR (RunLock.hpp)

inline std::string path(const std::string& runDir, const char* entry) { return runDir + "/" + entry; }
/// snapshots/<service>_index.json ("dem" or "fluid").
inline std::string snapshotIndex(const std::string& runDir, const std::string& service) {
  return runDir + "/" + kSnapshots + "/" + service + "_index.json";
}

}  // namespace cfddem::orch::layout
