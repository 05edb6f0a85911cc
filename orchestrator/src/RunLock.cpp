#include "RunLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "RunError.hpp"
#include "RunLayout.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace {
std::string holderOf(int fd) {
  char buf[64] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? std::string("unknown") : s;
}
}  // namespace

RunLock::RunLock(const std::string& runDir, const std::string& purpose)
    : path_(layout::path(runDir, layout::kLock)) {
  // Never through a symbolic link (it would write our PID into its target), and only a
  // regular file; O_NONBLOCK: a FIFO there must not block the open.
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  const char* notOurs = ": the orchestrator writes its files in a run directory only as regular files of its own, "
                        "never through a link; remove it, or choose another --out (nothing was changed)";
  if (fd_ < 0) {
    const int err = errno;
    if (err == ELOOP) throw UsageError("'" + path_ + "' is a symbolic link" + notOurs);
    throw RunError(strformat("cannot open the lock file '%s': %s", path_.c_str(), std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw UsageError("'" + path_ + "' is not a regular file" + notOurs);
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = err == EWOULDBLOCK ? holderOf(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw UsageError(strformat("run directory '%s' is in use by another orchestrator (pid %s holds %s); wait for it "
                               "to end or stop it, then %s again (nothing was changed)",
                               runDir.c_str(), holder.c_str(), path_.c_str(), purpose.c_str()));
    throw RunError(strformat("cannot lock '%s': %s", path_.c_str(), std::strerror(err)));
  }
  // Ours now: record our PID for the message a second process gets. A full disk may refuse
  // these few bytes; the lock holds without them.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)w;
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace cfddem::orch
