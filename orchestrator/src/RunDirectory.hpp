#pragma once
// Setting up the run directory for a session (the layout is rundir/RunLayout.hpp) and the
// private directory of the session's ipc sockets.
#include <string>

namespace cfddem::orch {

enum class StartMode { Fresh, Resume, Restart };

/// What is wrong with `outDir` as a run's output directory (a file, not creatable, not
/// writable), or empty when it is usable; creates it when missing. main turns a problem
/// into a usage error.
std::string outputDirectoryProblem(const std::string& outDir);

/// True when DIR/checkpoints holds a checkpoint directory with a manifest (not verified).
bool hasCompleteCheckpoint(const std::string& outDir);

/// Prepares `outDir` (the caller holds its RunLock): refuses a fresh start over an existing
/// run, naming --resume (RunError, nothing changed), and a resume of a directory that holds
/// no run; creates logs/ and snapshots/, sends the log to
/// orchestrator.log, and keeps the configuration: config.yaml on a fresh start,
/// config.resumed.yaml when a continuation runs another text.
void prepareRunDirectory(const std::string& outDir, StartMode start, const std::string& yamlText);

/// A fresh directory under TMPDIR (or /tmp) for ipc sockets, whose paths must stay short
/// (about 100 bytes); removed with its contents at destruction.
class SocketDirectory {
 public:
  SocketDirectory();
  ~SocketDirectory();
  SocketDirectory(const SocketDirectory&) = delete;
  SocketDirectory& operator=(const SocketDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace cfddem::orch
