#pragma once
// The run configuration: the YAML case validated as a whole and turned into the two
// services' Configure messages plus the orchestrator's own settings. This is the only
// place that reads YAML; the services get typed protobuf messages.
#include <cstdint>
#include <string>
#include <vector>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

namespace pb = ::cfddem::v1;

struct ServiceLaunch {
  std::vector<std::string> command;  // argv; the orchestrator appends --endpoint ADDRESS
  std::string endpoint;              // "ipc", "tcp" or a full ZeroMQ address
  /// Prefix that runs the command elsewhere (e.g. [srun, --nodes=1, --ntasks=1] or
  /// [ip, netns, exec, NAME]); the launcher's exit is the service's exit. Empty: run here.
  std::vector<std::string> launcher;
  /// With endpoint tcp: the interface name or address the orchestrator listens on (the
  /// service connects to that address); empty: 127.0.0.1.
  std::string bind;
};

struct RunConfig {
  std::string file;
  std::string directory;  // of the config file, for relative paths
  std::string yamlText;   // the file as read
  std::string name;

  double dtFluid = 0;
  double dtDem = 0;
  uint32_t substeps = 0;
  uint64_t windows = 0;
  uint64_t seed = 0;
  std::string scheme;  // serial | parallel

  ServiceLaunch fluid;
  ServiceLaunch dem;

  uint64_t checkpointEvery = 0;  // 0: no periodic checkpoints (every_windows: off)
  uint32_t checkpointKeep = 3;

  double replyTimeout = 120;
  double startupTimeout = 30;
  uint32_t maxFailures = 3;
  double shutdownGrace = 5;

  uint64_t diagnosticsEvery = 100;
  uint64_t snapshotEvery = 0;
  std::vector<uint64_t> snapshotWindows;
  double progressInterval = 5;
  bool plots = true;
  std::vector<double> pictureTimes;

  // Analysis settings (deposit statistics), see DepositAnalysis.
  double depositRegionPad = 0;
  double geometricVoxel = 0;
  // What counts as a contact in the coordination number, histograms and pm share:
  // "interacting" (every live contact) or "touching" (overlap >= 0); DepositAnalysis.hpp.
  std::string contactDefinition;

  /// Accepted settings that are probably not meant ("file:line:col: key: why"); `check`
  /// prints them, `run` logs them.
  std::vector<std::string> warnings;

  pb::Configure fluidConfigure;
  pb::Configure demConfigure;

  /// SHA-256 over everything that determines the simulated states: both Configure
  /// messages, dt, sub-steps, seed and the coupling scheme (not the end time, outputs,
  /// checkpoint cadence or supervision, which a restarted run may change, nor the thread
  /// counts fluid.solver.threads and dem.threads: the states are the same bits for every
  /// count, so a run may resume on fewer threads).
  std::string configHash;
  /// True when `hash` (of a checkpoint or a summary) is this configuration's.
  bool matchesHash(const std::string& hash) const { return hash == configHash; }

  double timeOf(uint64_t window) const { return static_cast<double>(window) * dtFluid; }
};

/// Whether the configuration runs on this host, so that what only this host can say (the
/// interface or address of services.NAME.bind) is checked here: a problem when it runs
/// here (check, run, a local sweep), a warning when it runs elsewhere (a Slurm submission
/// from a login node, a report, sweep status).
enum class HostChecks { Here, Elsewhere };

/// Loads and validates the whole file; throws ConfigError listing every problem found.
RunConfig loadRunConfig(const std::string& file, HostChecks host = HostChecks::Here);
/// Same, from YAML text (file is used in messages only).
RunConfig parseRunConfig(const std::string& yamlText, const std::string& file, HostChecks host = HostChecks::Here);

}  // namespace cfddem::orch
