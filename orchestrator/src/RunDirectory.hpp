#pragma once
// Setting up the run directory for a session (the layout is rundir/RunLayout.hpp) and the
// private directory of the session's ipc sockets.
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

/// A fresh directory under TMPDIR (or /tmp) for ipc sockets, whose paths must stay short
/// (about 100 bytes); removed with its contents at destruction. It holds a file `owner`
/// with the orchestrator's PID and start time, so that a directory left behind by a killed
/// orchestrator (kill -9 runs no destructor) is recognised and removed by the next one.
class SocketDirectory {
 public:
  /// `root`: where to create it (empty: TMPDIR or /tmp). Cleans stale ones there first.
  explicit SocketDirectory(const std::string& root = "");
  ~SocketDirectory();
  SocketDirectory(const SocketDirectory&) = delete;
  SocketDirectory& operator=(const SocketDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Removes the cfddem-* socket directories under `root` whose owner file names a process
/// that no longer exists (dead PID, or the PID now belongs to a process started at another
/// time). Leaves alone anything else: live owners, another user's, no or unreadable owner
/// file, symbolic links. Returns the paths removed.
std::vector<std::string> removeStaleSocketDirectories(const std::string& root);

/// "PID STARTTIME" of process `pid` (start time in clock ticks since boot, from
/// /proc/PID/stat); empty when there is no such process.
std::string processIdentity(long pid);

}  // namespace cfddem::orch
