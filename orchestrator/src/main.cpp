// orchestrator: the one command a user runs (docs/architecture.md, "Processes").
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "CheckpointManifest.hpp"
#include "CheckpointStore.hpp"
#include "ConfigNode.hpp"
#include "Orchestrator.hpp"
#include "DepositAnalysis.hpp"
#include "Report.hpp"
#include "RunDirectory.hpp"
#include "RunLayout.hpp"
#include "RunLock.hpp"
#include "RunConfig.hpp"
#include "Sweep.hpp"
#include "SlurmEngine.hpp"
#include "cfddem/common/Allocator.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace {

const char* kUsage =
    "usage:\n"
    "  orchestrator run CONFIG [--out DIR] [--resume | --restart CHECKPOINT_DIR] [--force] [--quiet]\n"
    "  orchestrator check CONFIG        validate a configuration and exit\n"
    "  orchestrator report DIR          regenerate the analysis and plots of a finished run\n"
    "  orchestrator sweep SWEEP_CONFIG [--out DIR] [--engine local|slurm] [--jobs N] [--quiet]\n"
    "                                   run a parameter grid (resumable), then tables and plots;\n"
    "                                   --engine slurm submits it as one Slurm job array instead\n"
    "  orchestrator sweep status DIR    each case of a sweep: done / running / pending / failed\n"
    "  orchestrator sweep collect DIR   tables, plots and calibration report from the complete cases\n"
    "  orchestrator sweep task DIR N    run case N of DIR idempotently (what each Slurm task runs)\n"
    "\n"
    "  run        validates CONFIG, launches the services it names and drives the coupled run.\n"
    "             Outputs go to DIR (default runs/<run.name>).\n"
    "  --resume   continue the run in DIR from its newest complete checkpoint\n"
    "  --restart  continue from the given checkpoint directory\n"
    "  --force    accept a checkpoint written with a different configuration\n";

std::string exeDir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.parent_path().string();
}

/// What makes `path` unusable for --restart with `cfg` (empty when it is a complete
/// checkpoint this run may continue from): checked before anything is created, so that a
/// mistyped path leaves no run skeleton behind (which a fresh run would then refuse).
std::string restartProblem(const std::string& path, const cfddem::orch::RunConfig& cfg, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return "'" + path + "' does not exist; expected a checkpoint directory (DIR/checkpoints/WINDOW)";
  if (!fs::is_directory(path, ec))
    return "'" + path + "' is not a directory; expected a checkpoint directory (DIR/checkpoints/WINDOW)";
  try {
    const auto info = cfddem::orch::CheckpointStore::verify(path);
    cfddem::orch::checkManifest(info, cfg, force, true);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

/// A decimal integer >= 0 written with digits only (no sign, space, suffix or exponent:
/// std::stoi would take '2abc' as 2); nullopt otherwise.
std::optional<long long> wholeNumber(const std::string& s) {
  if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoll(s);
}

int usage(const std::string& msg) {
  if (!msg.empty()) std::fprintf(stderr, "orchestrator: %s\n", msg.c_str());
  std::fprintf(stderr, "%s", kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cfddem;
  log::setComponent("orchestrator");
  // Every HDF5 file is closed before main returns; one that could not be (a full disk)
  // must not crash the exit (Hdf5File.hpp).
  disableHdf5ExitCleanup();
  tuneAllocatorForMessages();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help") return usage(args.empty() ? "missing command" : "");
  const std::string cmd = args[0];
  if (cmd != "run" && cmd != "check" && cmd != "report" && cmd != "sweep")
    return usage("unknown command '" + cmd + "'");
  if (cmd == "report") {
    if (args.size() != 2) return usage("report takes one run directory");
    const std::string dir = args[1];
    try {
      const orch::RunLock lock(dir, "report");  // the report writes summary.json and plots/
      const orch::RunConfig cfg =
          orch::loadRunConfig(orch::layout::path(dir, orch::layout::kConfig), orch::HostChecks::Elsewhere);
      const auto r = orch::writeReport(dir, cfg);
      std::printf("%s: %s deposited, %s penetrated, %s suspended of %s generated; plots in %s\n", dir.c_str(),
                  r["particles_deposited"].dump().c_str(), r["particles_penetrated"].dump().c_str(),
                  r["particles_suspended"].dump().c_str(), r["particles_generated"].dump().c_str(),
                  orch::layout::path(dir, orch::layout::kPlots).c_str());
      return 0;
    } catch (const orch::ConfigError& e) {
      std::fprintf(stderr, "%s", e.what());
      return 2;
    } catch (const orch::UsageError& e) {
      std::fprintf(stderr, "orchestrator report: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "orchestrator report: %s\n", e.what());
      return 1;
    }
  }
  if (cmd == "sweep" && args.size() >= 2 && (args[1] == "status" || args[1] == "collect" || args[1] == "task")) {
    const std::string sub = args[1];
    if (sub == "task" ? args.size() != 4 : args.size() != 3)
      return usage("sweep " + sub + (sub == "task" ? " takes a sweep directory and a case index" : " takes one sweep directory"));
    try {
      if (sub == "status") return orch::sweepStatus(args[2]);
      if (sub == "collect") return orch::sweepCollect(args[2]);
      const auto index = wholeNumber(args[3]);
      if (!index || *index > 1000000)
        return usage("sweep task: case index expects an integer >= 0, got '" + args[3] + "'");
      return orch::runSweepTask(args[2], static_cast<int>(*index), exeDir());
    } catch (const orch::ConfigError& e) {
      std::fprintf(stderr, "%s", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "orchestrator sweep %s: %s\n", sub.c_str(), e.what());
      return 1;
    }
  }
  if (cmd == "sweep") {
    if (args.size() < 2) return usage("missing SWEEP_CONFIG");
    orch::SweepOptions so;
    so.exeDir = exeDir();
    std::string engine = "local";
    bool jobsGiven = false;
    std::set<std::string> given;
    for (size_t i = 2; i < args.size(); ++i) {
      const std::string& a = args[i];
      if ((a == "--out" || a == "--jobs" || a == "--engine") && !given.insert(a).second)
        return usage(a + " is given twice; give it once");
      if (a == "--out" && i + 1 < args.size()) so.outDir = args[++i];
      else if (a == "--jobs" && i + 1 < args.size()) {
        const auto jobs = wholeNumber(args[++i]);
        if (!jobs || *jobs < 1 || *jobs > 64) return usage("--jobs expects an integer 1..64, got '" + args[i] + "'");
        so.jobs = static_cast<int>(*jobs);
        jobsGiven = true;
      } else if (a == "--engine" && i + 1 < args.size()) {
        engine = args[++i];
        if (engine != "local" && engine != "slurm")
          return usage("--engine expects local or slurm, got '" + engine + "'");
      } else if (a == "--quiet") so.quiet = true;
      else return usage("unknown or incomplete option '" + a + "'");
    }
    try {
      // A Slurm sweep runs on the compute nodes, which check their own interfaces.
      const orch::SweepConfig sc =
          orch::loadSweepConfig(args[1], engine == "slurm" ? orch::HostChecks::Elsewhere : orch::HostChecks::Here);
      if (so.outDir.empty()) so.outDir = "runs/" + sc.name;
      if (engine == "slurm") {
        if (jobsGiven)
          return usage("--jobs is for --engine local; with --engine slurm, engine.throttle in the sweep file limits "
                       "how many tasks run at once");
        return orch::submitSlurmSweep(sc, so);
      }
      return orch::runSweep(sc, so);
    } catch (const orch::ConfigError& e) {
      std::fprintf(stderr, "%s", e.what());
      std::fprintf(stderr, "nothing was started.\n");
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "orchestrator sweep: %s\n", e.what());
      return 1;
    }
  }
  if (args.size() < 2) return usage("missing CONFIG");
  if (cmd == "check" && args.size() != 2) return usage("check takes one configuration file");
  const std::string configPath = args[1];
  orch::RunOptions opts;
  opts.exeDir = exeDir();
  bool haveOut = false;
  std::set<std::string> given;
  for (size_t i = 2; i < args.size(); ++i) {
    const std::string& a = args[i];
    if ((a == "--out" || a == "--resume" || a == "--restart") && !given.insert(a).second)
      return usage(a + " is given twice; give it once");
    if (a == "--out" && i + 1 < args.size()) {
      opts.outDir = args[++i];
      haveOut = true;
    } else if (a == "--resume") {
      if (opts.start != orch::RunOptions::Start::Fresh) return usage("--resume and --restart exclude each other");
      opts.start = orch::RunOptions::Start::Resume;
    } else if (a == "--restart" && i + 1 < args.size()) {
      if (opts.start != orch::RunOptions::Start::Fresh) return usage("--resume and --restart exclude each other");
      opts.start = orch::RunOptions::Start::Restart;
      opts.restartPath = args[++i];
    } else if (a == "--force") {
      opts.force = true;
    } else if (a == "--quiet") {
      opts.quiet = true;
    } else {
      return usage("unknown or incomplete option '" + a + "'");
    }
  }
  orch::RunConfig cfg;
  try {
    cfg = orch::loadRunConfig(configPath);
  } catch (const orch::ConfigError& e) {
    std::fprintf(stderr, "%s", e.what());
    std::fprintf(stderr, "nothing was started.\n");
    return 2;
  }
  for (const auto& w : cfg.warnings) log::warn(w);
  if (cmd == "check") {
    std::printf("%s: valid; %llu windows, %u DEM sub-steps per window, %s coupling, config hash %s\n",
                configPath.c_str(), static_cast<unsigned long long>(cfg.windows), cfg.substeps, cfg.scheme.c_str(),
                cfg.configHash.c_str());
    return 0;
  }
  if (!haveOut) opts.outDir = "runs/" + cfg.name;
  if (opts.start == orch::RunOptions::Start::Restart) {
    if (const std::string problem = restartProblem(opts.restartPath, cfg, opts.force); !problem.empty()) {
      std::fprintf(stderr, "orchestrator: --restart: %s (nothing was started)\n", problem.c_str());
      return 2;
    }
  }
  if (const std::string problem = orch::outputDirectoryProblem(opts.outDir); !problem.empty()) {
    std::fprintf(stderr, "orchestrator: %s (nothing was started)\n", problem.c_str());
    return 2;
  }
  opts.afterComplete = [](const std::string& outDir, const orch::RunConfig& c) {
    nlohmann::json rep;
    try {
      rep = orch::writeReport(outDir, c);
    } catch (const orch::MissingSnapshotData& e) {
      // Expected of a DEM service without the 'contacts' capability (warned at launch);
      // anything else missing is a schema violation.
      if (e.contactNetworkOnly()) log::info(std::string("report: no deposit analysis: ") + e.what());
      else log::warn(std::string("report: no deposit analysis: ") + e.what());
      return;
    }
    log::info(strformat("deposit: %s deposited, %s penetrated of %s generated; plots in %s",
                        rep["particles_deposited"].dump().c_str(), rep["particles_penetrated"].dump().c_str(),
                        rep["particles_generated"].dump().c_str(),
                        orch::layout::path(outDir, orch::layout::kPlots).c_str()));
  };
  orch::installStopHandlers();
  try {
    orch::Orchestrator o(std::move(cfg), opts);
    return o.run();
  } catch (const orch::UsageError& e) {
    log::error(e.what());
    return 2;
  } catch (const orch::RunError& e) {
    log::error(e.what());
    return 1;
  } catch (const std::exception& e) {
    log::error(std::string("unexpected error: ") + e.what());
    return 1;
  }
}
