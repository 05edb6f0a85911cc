#include "DiskSpace.hpp"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>

#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

bool outOfSpace(const std::string& dir, std::string* detail) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return false;
  const unsigned long long freeBytes = static_cast<unsigned long long>(s.f_bavail) * s.f_frsize;
  const bool noInodes = s.f_files > 0 && s.f_favail == 0;
  if (detail)
    *detail = noInodes ? std::string("no free inodes")
                       : strformat("%llu KiB free", freeBytes / 1024);
  return freeBytes < kDiskFullMargin || noInodes;
}

bool namesFullDisk(const std::string& what) {
  for (int e : {ENOSPC, EDQUOT})
    if (what.find(std::strerror(e)) != std::string::npos) return true;
  return false;
}

}  // namespace cfddem::orch
