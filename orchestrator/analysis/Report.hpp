#pragma once
// The user's read-out of a finished run (docs/case.md "What the user reads out of a run"):
// deposit analysis of the final particle snapshot merged into summary.json, time series of
// pressure drop, penetrated particles and capture efficiency, the coordination histogram
// and pictures of the deposit at the configured times, all as PNG in DIR/plots.
// `orchestrator report DIR` regenerates them from the HDF5 files of a run.
#include <string>

#include <nlohmann/json.hpp>

#include "RunConfig.hpp"

namespace cfddem::orch {

/// Analyses the run in `runDir` (diagnostics.h5, snapshots/), merges the results into
/// runDir/summary.json and returns them; writes plots when cfg.plots. Throws
/// std::runtime_error naming the missing or unreadable file.
nlohmann::json writeReport(const std::string& runDir, const RunConfig& cfg);

}  // namespace cfddem::orch
