#include "RunDirectory.hpp"

#include <stdlib.h>

#include <filesystem>
#include <vector>

#include "RunError.hpp"
#include "RunLayout.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

void prepareRunDirectory(const std::string& out, StartMode start, const std::string& yamlText) {
  using namespace layout;
  fs::create_directories(out);
  const bool hasRun = fs::exists(path(out, kCheckpoints)) || fs::exists(path(out, kDiagnostics)) ||
                      fs::exists(path(out, kFinal));
  if (start == StartMode::Fresh && hasRun)
    throw RunError("output directory '" + out +
                   "' already holds a run; continue it with --resume, or choose another --out (nothing was changed)");
  if (start == StartMode::Resume && !fs::exists(path(out, kCheckpoints)))
    throw RunError("--resume: '" + out + "' has no checkpoints/ directory to resume from");
  fs::create_directories(path(out, kLogs));
  fs::create_directories(path(out, kSnapshots));
  log::setFile(path(out, kLog));
  const std::string config = path(out, kConfig);
  if (start == StartMode::Fresh) {
    writeFile(config, yamlText);
  } else if (!fs::exists(config) || readFile(config) != yamlText) {
    writeFile(path(out, kConfigResumed), yamlText);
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
