#include "SocketDirectory.hpp"

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "RunError.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

namespace {
constexpr const char* kSocketDirPrefix = "cfddem-";
constexpr const char* kOwnerFile = "owner";

std::string socketRoot(const std::string& root) {
  if (!root.empty()) return root;
  const char* tmp = std::getenv("TMPDIR");
  return tmp && *tmp ? tmp : "/tmp";
}
}  // namespace

std::string processIdentity(long pid) {
  std::string stat;
  try {
    stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  } catch (const std::exception&) {
    return "";
  }
  // Field 2 (comm) is in parentheses and may hold spaces; start time is field 22.
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return "";
  std::istringstream rest(stat.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22 && rest >> field; ++i) {
    if (i == 22) return std::to_string(pid) + " " + field;
  }
  return "";
}

std::vector<std::string> removeStaleSocketDirectories(const std::string& root) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kSocketDirPrefix, 0) != 0) continue;
    struct stat st {};
    if (::lstat(entry.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::geteuid()) continue;
    std::string owner;
    try {
      owner = readFile((entry.path() / kOwnerFile).string());
    } catch (const std::exception&) {
      continue;  // no owner file: not ours to judge
    }
    char* end = nullptr;
    const long pid = std::strtol(owner.c_str(), &end, 10);
    if (end == owner.c_str() || pid <= 0) continue;
    while (!owner.empty() && (owner.back() == '\n' || owner.back() == ' ')) owner.pop_back();
    const bool alive = ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
    if (alive) {
      const std::string now = processIdentity(pid);
      if (now.empty() || now == owner) continue;  // its orchestrator still runs, or we cannot tell
    }
    std::error_code rec;
    fs::remove_all(entry.path(), rec);
    if (!rec) removed.push_back(entry.path().string());
  }
  return removed;
}

SocketDirectory::SocketDirectory(const std::string& rootIn) {
  const std::string root = socketRoot(rootIn);
  for (const auto& p : removeStaleSocketDirectories(root))
    log::info("removed the stale socket directory " + p + " of an orchestrator that no longer runs");
  std::string templ = root + "/" + kSocketDirPrefix + "XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw RunError("cannot create a directory for ipc sockets under " + templ);
  path_ = buf.data();
  try {
    writeFile(path_ + "/" + kOwnerFile, processIdentity(::getpid()) + "\n");
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(path_, ec);
    throw RunError("cannot write the owner file of the socket directory " + path_ + ": " + e.what());
  }
}

SocketDirectory::~SocketDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace cfddem::orch
