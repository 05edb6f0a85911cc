#include "cfddem/common/Strings.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <cstring>
#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfddem/common/DiskFull.hpp"

namespace cfddem {

std::string strformat(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  va_list ap2;
  va_copy(ap2, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string out;
  if (n > 0) {
    out.resize(static_cast<size_t>(n) + 1);
    std::vsnprintf(out.data(), out.size(), fmt, ap2);
    out.resize(static_cast<size_t>(n));
  }
  va_end(ap2);
  return out;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == sep) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

std::string formatDouble(double v) {
  for (int prec = 6; prec <= 17; ++prec) {
    std::string s = strformat("%.*g", prec, v);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return strformat("%.17g", v);
}

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) return strformat("%.1f s", s);
  if (s < 3600) return strformat("%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return strformat("%d h %02d min", static_cast<int>(s / 3600), (static_cast<int>(s) % 3600) / 60);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(strformat("cannot read '%s': %s", path.c_str(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int openForWriting(const std::string& path, bool append) {
  // O_NONBLOCK: opening a FIFO for writing would wait for a reader; it is refused below.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | (append ? O_APPEND : 0),
                        0644);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error(strformat("cannot write '%s': %s", path.c_str(),
                                       err == ELOOP ? "it is a symbolic link (not followed)" : std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(strformat("cannot write '%s': it is not a regular file", path.c_str()));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  if (!append && ::ftruncate(fd, 0) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(strformat("cannot truncate '%s': %s", path.c_str(), std::strerror(err)));
  }
  return fd;
}

void writeFile(const std::string& path, const std::string& data) {
  const int fd = openForWriting(path, false);
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      const std::string what = strformat("write to '%s' failed: %s", path.c_str(), std::strerror(err));
      throwIfDiskFull(what, path, err);
      throw std::runtime_error(what);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    const std::string what = strformat("write to '%s' failed: %s", path.c_str(), std::strerror(err));
    throwIfDiskFull(what, path, err);
    throw std::runtime_error(what);
  }
}

std::string tailFile(const std::string& path, int n) {
  std::ifstream in(path);
  if (!in) return {};
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > n) lines.pop_front();
  }
  std::string out;
  for (auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace cfddem
