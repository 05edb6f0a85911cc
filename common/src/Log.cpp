#include "cfddem/common/Log.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>

namespace cfddem::log {
namespace {
struct State {
  std::mutex mutex;
  std::string component = "cfddem";
  Level level = Level::Info;
  bool toStderr = true;
  int fd = -1;  // the log file (setFile), appended to
};
State& state() {
  static State s;
  return s;
}
const char* levelName(Level l) {
  switch (l) {
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Warn: return "warning";
    case Level::Error: return "error";
  }
  return "?";
}
}  // namespace

void setComponent(const std::string& name) {
  std::lock_guard lock(state().mutex);
  state().component = name;
}
void setLevel(Level level) {
  std::lock_guard lock(state().mutex);
  state().level = level;
}
void setFile(const std::string& path) {
  std::lock_guard lock(state().mutex);
  auto& s = state();
  if (s.fd >= 0) ::close(s.fd);
  s.fd = -1;
  if (!path.empty()) s.fd = openForWriting(path, true);
}
void setStderr(bool enabled) {
  std::lock_guard lock(state().mutex);
  state().toStderr = enabled;
}

void write(Level level, const std::string& text) {
  auto& s = state();
  std::lock_guard lock(s.mutex);
  if (level < s.level) return;
  const auto now = std::chrono::system_clock::now();
  const std::time_t tt = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  localtime_r(&tt, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", &tm);
  const std::string line = strformat("[%s.%03d] [%s] %s: %s\n", stamp, static_cast<int>(ms), s.component.c_str(),
                                     levelName(level), text.c_str());
  if (s.toStderr) {
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  }
  if (s.fd >= 0) {
    size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(s.fd, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // a full disk: the record is lost from the file, not from stderr
      done += static_cast<size_t>(n);
    }
  }
}

}  // namespace cfddem::log
