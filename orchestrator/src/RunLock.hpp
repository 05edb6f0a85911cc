#pragma once
// The advisory lock of a run directory: flock(2) on DIR/run.lock, taken before a session
// reads or writes anything else in DIR, held until the process ends. The kernel drops the
// lock when its holder dies (kill -9 included), so a stale lock file never blocks; the
// holder's PID is kept in the file only to name it to a refused second process. flock
// works where HDF5's own file locking is switched off (HDF5_USE_FILE_LOCKING=FALSE).
#include <string>

namespace cfddem::orch {

class RunLock {
 public:
  /// Locks `runDir` (which must exist) or throws UsageError naming the holder's PID (or a
  /// lock file that is a link or not a regular file; RunError when it cannot be opened).
  /// `purpose` ("run", "report") goes into the refusal message.
  explicit RunLock(const std::string& runDir, const std::string& purpose = "run");
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace cfddem::orch
