#pragma once
// `orchestrator sweep FILE --out DIR --jobs N`: the rolling-friction calibration grid
// (docs/case.md): one coupled run per (mu_r_pp, mu_r_pm), run as child orchestrators, N at a
// time; resumable (complete cases are skipped, interrupted ones resume from their newest
// checkpoint, failed ones are listed with their error); then a table (CSV and Markdown),
// plots against mu_r_pp (one line per mu_r_pm) and the calibration report.
#include <string>
#include <vector>

namespace cfddem::orch {

struct SweepConfig {
  std::string file, name, baseFile;
  std::vector<double> muPP, muPM;
  std::vector<std::pair<std::string, std::string>> overrides;  // dotted key -> YAML value
  std::string porosityVariant = "porosity_eq17";
  std::string coordinationVariant = "including_grains";
  double bandLo = 0.61, bandHi = 0.71, minCoordination = 2.13;
};

/// Loads and validates a sweep file; throws ConfigError listing every problem (the base
/// config and every generated case config are validated too).
SweepConfig loadSweepConfig(const std::string& file);

struct SweepOptions {
  std::string outDir;
  int jobs = 1;
  bool quiet = false;
  std::string exeDir;  // where orchestrator and the services live
};

/// Runs the sweep; returns the exit code (0 all complete, 1 some failed).
int runSweep(const SweepConfig& cfg, const SweepOptions& opts);

/// Writes the tables, plots and calibration report from the case summaries in outDir.
void writeSweepReport(const SweepConfig& cfg, const std::string& outDir);

/// Case name for a grid point, e.g. "pp0.6_pm2".
/// The passing grid points `ok` of the sorted grid as contiguous runs, e.g. "[0.1, 0.6] and
/// 1.8 (not one interval: ...)" when 1.2 between them fails.
std::string describeGridRuns(std::vector<double> grid, const std::vector<double>& ok);
std::string sweepCaseName(double pp, double pm);

}  // namespace cfddem::orch
