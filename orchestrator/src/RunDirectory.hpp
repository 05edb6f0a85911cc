#pragma once
// Setting up the run directory for a session (the layout is rundir/RunLayout.hpp) and the
// private directory of the session's ipc sockets.
#include <string>

namespace cfddem::orch {

enum class StartMode { Fresh, Resume, Restart };

/// Prepares `outDir`: refuses a fresh start over an existing run and a resume without
/// checkpoints (RunError, nothing changed), creates logs/ and snapshots/, sends the log to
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
