#pragma once
// The private directory of a session's ipc sockets (0700, removed with the session; one left
// by a killed orchestrator is recognised by its owner file and removed by the next).
#include <string>
#include <vector>

namespace cfddem::orch {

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
