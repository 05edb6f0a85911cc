#include "RunDirectory.hpp"

#include "cfddem/common/DiskFull.hpp"

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include <filesystem>
#include <vector>

#include "AtomicFile.hpp"
#include "RunError.hpp"
#include "RunLayout.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

std::string outputDirectoryProblem(const std::string& out) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    return "--out '" + out + "' is a file, not a directory; choose a directory for the run's outputs";
  fs::create_directories(out, ec);
  if (ec) return "--out '" + out + "': cannot create the directory: " + ec.message();
  if (::access(out.c_str(), W_OK | X_OK) != 0)
    return "--out '" + out + "': cannot write into the directory: " + std::strerror(errno);
  return {};
}

bool hasCompleteCheckpoint(const std::string& out) {
  const std::string dir = layout::path(out, layout::kCheckpoints);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos &&
        fs::exists(e.path() / "manifest.json", ec))
      return true;
  }
  return false;
}

std::string linkedEntryProblem(const std::string& out) {
  using namespace layout;
  auto kind = [](const fs::path& p, std::error_code& ec) { return fs::symlink_status(p, ec).type(); };
  auto problem = [&](const fs::path& p, const char* what) {
    return "'" + p.string() + "' is " + what +
           ": the orchestrator writes its files in a run directory only as regular files and directories of their own, "
           "never through a link; remove it, or choose another --out (nothing was changed)";
  };
  std::error_code ec;
  for (const char* f : {kConfig, kConfigResumed, kLog, kDiagnostics, kSummary}) {
    const auto t = kind(path(out, f), ec);
    if (t == fs::file_type::symlink) return problem(path(out, f), "a symbolic link");
    if (t != fs::file_type::not_found && t != fs::file_type::none && t != fs::file_type::regular)
      return problem(path(out, f), "not a regular file");
  }
  for (const char* d : {kLogs, kSnapshots, kPlots, kCheckpoints, kFinal}) {
    const fs::path dir = path(out, d);
    const auto t = kind(dir, ec);
    if (t == fs::file_type::not_found || t == fs::file_type::none) continue;
    if (t == fs::file_type::symlink) return problem(dir, "a symbolic link");
    if (t != fs::file_type::directory) return problem(dir, "not a directory");
    const bool files = std::string(d) == kLogs || std::string(d) == kSnapshots || std::string(d) == kPlots;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const auto et = kind(e.path(), ec);
      if (et == fs::file_type::symlink) return problem(e.path(), "a symbolic link");
      if (files && et != fs::file_type::regular) return problem(e.path(), "not a regular file");
    }
  }
  return {};
}

void prepareRunDirectory(const std::string& out, StartMode start, const std::string& yamlText) {
  using namespace layout;
  fs::create_directories(out);
  if (const std::string p = linkedEntryProblem(out); !p.empty()) throw UsageError(p);
  const bool complete = hasCompleteCheckpoint(out) || fs::exists(path(out, kFinal));
  const bool started = complete || fs::exists(path(out, kCheckpoints)) || fs::exists(path(out, kDiagnostics)) ||
                       fs::exists(path(out, kSummary));
  if (start == StartMode::Fresh && complete)
    throw UsageError("output directory '" + out +
                   "' already holds a run; continue it with --resume, or choose another --out (nothing was changed)");
  if (start == StartMode::Fresh && started)
    throw UsageError("output directory '" + out +
                   "' holds a run that ended before its first complete checkpoint; continue it with --resume (it "
                   "starts again from window 0), or choose another --out (nothing was changed)");
  if (start == StartMode::Resume && !started && !fs::exists(path(out, kConfig)))
    throw UsageError("--resume: '" + out + "' holds no run to resume (no config.yaml, no checkpoints/); start one "
                   "without --resume");
  guardSpace(out, [&] {
    fs::create_directories(path(out, kLogs));
    fs::create_directories(path(out, kSnapshots));
  });
  try {
    log::setFile(path(out, kLog));
  } catch (const std::exception& e) {
    throw RunError(std::string("cannot open the log: ") + e.what());
  }
  // Key files of launched services (ServiceClient) that a killed session left: each holds
  // a service's secret; the lock we hold says no session uses them.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path(out, kLogs), ec)) {
    if (e.path().extension() != ".keys" || !e.is_regular_file(ec) || e.is_symlink(ec)) continue;
    if (fs::remove(e.path(), ec)) log::info("removed " + e.path().string() + ", a key file left by an earlier session");
  }
  const std::string config = path(out, kConfig);
  if (start == StartMode::Fresh || !fs::exists(config)) {
    writeFileAtomically(config, yamlText);
  } else if (readFile(config) != yamlText) {
    writeFileAtomically(path(out, kConfigResumed), yamlText);
  }
}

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
