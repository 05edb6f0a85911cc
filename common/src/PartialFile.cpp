#include "cfddem/common/PartialFile.hpp"

#include <sys/stat.h>
#include <unistd.h>

namespace cfddem {

PartialFile::PartialFile(std::string path) : path_(std::move(path)) {
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) kept_ = true;
}

PartialFile::~PartialFile() {
  if (!kept_) ::unlink(path_.c_str());
}

}  // namespace cfddem
