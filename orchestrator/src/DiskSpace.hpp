#pragma once
// Telling a full disk from a service failure. A write that fails on a full filesystem
// leaves its partial file behind until cleaned up, so at the moment the failure is caught
// the filesystem of the run directory is (nearly) out of blocks or inodes; statvfs(2) of
// the run directory then decides, whatever layer (a service's HDF5, ours, the C++ library)
// reported the failure. Such a failure is not cured by relaunching the services.
#include <string>

namespace cfddem::orch {

/// Free space below which a failed write is taken for a full disk (bytes).
inline constexpr unsigned long long kDiskFullMargin = 1ull << 20;

/// True when the filesystem holding `dir` has less than kDiskFullMargin bytes or no
/// inodes left for an unprivileged writer; `detail` gets e.g. "96 KiB free".
bool outOfSpace(const std::string& dir, std::string* detail = nullptr);

/// True when an error text names ENOSPC or EDQUOT (strerror's words), e.g. a quota hit
/// while the filesystem itself still has room.
bool namesFullDisk(const std::string& what);

}  // namespace cfddem::orch
