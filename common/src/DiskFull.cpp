#include "cfddem/common/DiskFull.hpp"

#include <sys/stat.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <filesystem>

#include "cfddem/common/Strings.hpp"

namespace cfddem {

bool outOfSpace(const std::string& path, std::string* detail) {
  // A file's filesystem is its directory's; the path itself may be gone (a removed partial file).
  std::string dir = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    dir = std::filesystem::path(path).parent_path().string();
    if (dir.empty()) dir = ".";
  }
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return false;
  const unsigned long long freeBytes = static_cast<unsigned long long>(s.f_bavail) * s.f_frsize;
  const bool noInodes = s.f_files > 0 && s.f_favail == 0;
  if (detail) *detail = noInodes ? std::string("no free inodes") : strformat("%llu KiB free", freeBytes / 1024);
  return freeBytes < kDiskFullMargin || noInodes;
}

bool failedForSpace(const std::string& file, int err, std::string* detail) {
  const bool full = outOfSpace(file, detail);
  return full || err == ENOSPC || err == EDQUOT;
}

void throwIfDiskFull(const std::string& what, const std::string& file, int err) {
  std::string detail;
  if (failedForSpace(file, err, &detail)) throw DiskFullError(what + ": No space left on device (" + detail + ")");
}

}  // namespace cfddem
