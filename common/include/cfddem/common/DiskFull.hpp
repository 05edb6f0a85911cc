#pragma once
// A write that failed because the filesystem holding its file is full, or the writer's quota
// spent: decided where the write fails (the errno of the failing call, and the free space of
// the filesystem, since some layers report no errno), raised as its own type, and not a
// failure that relaunching a service cures. The orchestrator stops with exit status 3 on it;
// a service answers with ERROR_CODE_DISK_FULL.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace cfddem {

class DiskFullError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Free space below which a failed write is taken for a full disk (bytes).
inline constexpr unsigned long long kDiskFullMargin = 1ull << 20;

/// True when the filesystem holding `path` (a directory, or a file's directory) has less than
/// kDiskFullMargin bytes or no inodes left for an unprivileged writer; `detail` gets e.g.
/// "96 KiB free".
bool outOfSpace(const std::string& path, std::string* detail = nullptr);

/// A write to `file` failed with errno `err` (0 when the layer gave none): true when that was
/// for want of space (ENOSPC, EDQUOT, or the filesystem out of space); `detail` says how much
/// is left.
bool failedForSpace(const std::string& file, int err, std::string* detail = nullptr);

/// Throws DiskFullError "WHAT: No space left on device (DETAIL)" when failedForSpace(file,
/// err), else returns (the caller throws its own error).
void throwIfDiskFull(const std::string& what, const std::string& file, int err);

/// Runs a std::filesystem write on `path` (a copy, a rename, a directory), turning its
/// failure for want of space into DiskFullError; other failures pass unchanged.
template <class F>
auto guardSpace(const std::string& path, F&& write) -> decltype(write()) {
  try {
    return write();
  } catch (const std::filesystem::filesystem_error& e) {
    throwIfDiskFull(e.what(), path, e.code().value());
    throw;
  }
}

}  // namespace cfddem
