#pragma once
// Writing a run-directory file so that it is either the old content or the new one, never
// a truncated or empty file: the text goes to a temporary beside the target, is written
// and synced with every error checked, then renamed over the target. A failure (a full
// disk, most often) removes the temporary and throws WriteError with the errno and file.
#include <stdexcept>
#include <string>

namespace cfddem::orch {

class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& what, std::string file, int err)
      : std::runtime_error(what), file_(std::move(file)), errno_(err) {}
  const std::string& file() const { return file_; }
  int error() const { return errno_; }

 private:
  std::string file_;
  int errno_;
};

/// Replaces `path` with `data` atomically (temp file, fsync, rename); throws WriteError.
void writeFileAtomically(const std::string& path, const std::string& data);

}  // namespace cfddem::orch
