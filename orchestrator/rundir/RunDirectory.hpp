#pragma once
// Setting up the run directory for a session: what its entries may be, the layout of
// RunLayout.hpp, the configuration kept beside the run.
#include <string>
#include <vector>

namespace cfddem::orch {

enum class StartMode { Fresh, Resume, Restart };

/// What is wrong with `outDir` as a run's output directory (a file, not creatable, not
/// writable), or empty when it is usable; creates it when missing. main turns a problem
/// into a usage error.
std::string outputDirectoryProblem(const std::string& outDir);

/// True when DIR/checkpoints holds a checkpoint directory with a manifest (not verified).
bool hasCompleteCheckpoint(const std::string& outDir);

/// What is wrong with the entries of `outDir` that a session writes (rundir/RunLayout.hpp):
/// a symbolic link in place of one of its files or directories (or of a file in logs/,
/// snapshots/, plots/), or something else than a regular file or directory there; empty
/// when nothing is. A link would have the session write through it into its target.
std::string linkedEntryProblem(const std::string& outDir);

/// Prepares `outDir` (the caller holds its RunLock): refuses a directory with a linked entry
/// (linkedEntryProblem), then (UsageError each) a fresh start over an existing
/// run, naming --resume (RunError, nothing changed), and a resume of a directory that holds
/// no run; creates logs/ and snapshots/, sends the log to
/// orchestrator.log, and keeps the configuration: config.yaml on a fresh start,
/// config.resumed.yaml when a continuation runs another text.
void prepareRunDirectory(const std::string& outDir, StartMode start, const std::string& yamlText);

}  // namespace cfddem::orch
