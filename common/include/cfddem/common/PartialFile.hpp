#pragma once
// A file being written that counts only once it is whole: unless keep() is called, the
// destructor removes it (an error on the way, a full disk, an exception of any kind), so
// that no reader finds a truncated file under its name (a snapshot that the index does not
// list, a state file that would not restore). Used by every service's snapshot and state
// writers.
#include <string>

namespace cfddem {

class PartialFile {
 public:
  /// A symbolic link or anything but a regular file at `path` is never removed (the writer
  /// refuses to write through it: Hdf5File, openForWriting).
  explicit PartialFile(std::string path);
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  /// The file is complete: it stays.
  void keep() { kept_ = true; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool kept_ = false;
};

}  // namespace cfddem
