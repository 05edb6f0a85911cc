#include "AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

void writeFileAtomically(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  auto fail = [&](const std::string& step, int err, int fd) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    const std::string what = strformat("cannot %s '%s': %s", step.c_str(), path.c_str(), std::strerror(err));
    throwIfDiskFull(what, path, err);
    throw WriteError(what, path, err);
  };
  // A fresh temporary (whatever has its name is removed first, a symbolic link as a link),
  // created exclusively: nothing is written through a link. The rename replaces a link at
  // `path` itself, never its target.
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail("write", errno, -1);
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", errno, fd);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("sync", errno, fd);
  if (::close(fd) != 0) fail("close", errno, -1);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename a temporary over", errno, -1);
}

}  // namespace cfddem::orch
