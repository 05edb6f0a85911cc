#include "RunDirectory.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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

void prepareRunDirectory(const std::string& out, StartMode start, const std::string& yamlText) {
  using namespace layout;
  fs::create_directories(out);
  const bool complete = hasCompleteCheckpoint(out) || fs::exists(path(out, kFinal));
  const bool started = complete || fs::exists(path(out, kCheckpoints)) || fs::exists(path(out, kDiagnostics)) ||
                       fs::exists(path(out, kSummary));
  if (start == StartMode::Fresh && complete)
    throw RunError("output directory '" + out +
                   "' already holds a run; continue it with --resume, or choose another --out (nothing was changed)");
  if (start == StartMode::Fresh && started)
    throw RunError("output directory '" + out +
                   "' holds a run that ended before its first complete checkpoint; continue it with --resume (it "
                   "starts again from window 0), or choose another --out (nothing was changed)");
  if (start == StartMode::Resume && !started && !fs::exists(path(out, kConfig)))
    throw RunError("--resume: '" + out + "' holds no run to resume (no config.yaml, no checkpoints/); start one "
                   "without --resume");
  fs::create_directories(path(out, kLogs));
  fs::create_directories(path(out, kSnapshots));
  log::setFile(path(out, kLog));
  const std::string config = path(out, kConfig);
  if (start == StartMode::Fresh || !fs::exists(config)) {
    writeFileAtomically(config, yamlText);
  } else if (readFile(config) != yamlText) {
    writeFileAtomically(path(out, kConfigResumed), yamlText);
  }
}

SocketDirectory::SocketDirectory() {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/cfddem-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw RunError("cannot create a directory for ipc sockets under " + templ);
  path_ = buf.data();
}

SocketDirectory::~SocketDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace cfddem::orch
