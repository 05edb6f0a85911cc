#pragma once
// `orchestrator sweep FILE --out DIR --jobs N`: the rolling-friction calibration grid
// (docs/case.md): one coupled run per (mu_r_pp, mu_r_pm), run as child orchestrators, N at a
// time; resumable (complete cases are skipped, interrupted ones resume from their newest
// checkpoint, failed ones are listed with their error); then a table (CSV and Markdown),
// plots against mu_r_pp (one line per mu_r_pm) and the calibration report.
#include <string>
#include <vector>

#include "RunConfig.hpp"

namespace cfddem::orch {

/// The sweep file's `engine:` block: how `--engine slurm` asks Slurm for each case's task
/// (the local engine ignores it). Defaults: no partition/account (the cluster's), 1 h,
/// 2 CPUs per task (orchestrator + two services), no throttle, TERM 120 s before the limit.
struct SlurmSettings {
  std::string partition, account;
  std::string timeLimit = "01:00:00";
  long long timeLimitSeconds = 3600;
  int cpusPerTask = 2;
  int throttle = 0;  // %K: at most K tasks at once (0: no limit)
  int signalSeconds = 120;
  std::vector<std::string> extraOptions;  // each "--option[=value]", one #SBATCH line each
};

struct SweepConfig {
  std::string file, name, baseFile;
  SlurmSettings slurm;
  std::string yamlText;  // the sweep file as read
  std::vector<double> muPP, muPM;
  std::vector<std::pair<std::string, std::string>> overrides;  // dotted key -> YAML value
  std::string porosityVariant = "porosity_eq17";
  std::string coordinationVariant = "including_grains";
  double bandLo = 0.61, bandHi = 0.71, minCoordination = 2.13;
};

/// Loads and validates a sweep file; throws ConfigError listing every problem (the base
/// config and every generated case config are validated too, for running `host`).
SweepConfig loadSweepConfig(const std::string& file, HostChecks host = HostChecks::Here);

struct SweepOptions {
  std::string outDir;
  int jobs = 1;
  bool quiet = false;
  std::string exeDir;  // where orchestrator and the services live
};

/// Runs the sweep; returns the exit code (0 all complete, 1 some failed).
int runSweep(const SweepConfig& cfg, const SweepOptions& opts);

/// One grid point of the sweep, in the order of the grid (mu_r_pp outer, mu_r_pm inner);
/// the index is the Slurm array task id.
struct SweepCase {
  std::string name;
  double pp = 0, pm = 0;
};
std::vector<SweepCase> sweepCases(const SweepConfig& cfg);
/// The generated run configuration of a case (YAML text).
std::string sweepCaseYaml(const SweepConfig& cfg, const SweepCase& k);
/// True when the case's summary says complete for its current configuration.
bool sweepCaseComplete(const SweepConfig& cfg, const SweepCase& k, const std::string& outDir);
/// Parses a Slurm time limit ("MM", "MM:SS", "HH:MM:SS", "D-HH", "D-HH:MM", "D-HH:MM:SS";
/// minutes and seconds after another field below 60, hours after the days below 24); -1
/// when it is none of these.
long long parseSlurmTimeLimit(const std::string& text);

/// Writes the tables, plots and calibration report from the case summaries in outDir.
void writeSweepReport(const SweepConfig& cfg, const std::string& outDir);

/// Case name for a grid point, e.g. "pp0.6_pm2".
/// The passing grid points `ok` of the sorted grid as contiguous runs, e.g. "[0.1, 0.6] and
/// 1.8 (not one interval: ...)" when 1.2 between them fails.
std::string describeGridRuns(std::vector<double> grid, const std::vector<double>& ok);
std::string sweepCaseName(double pp, double pm);

}  // namespace cfddem::orch
