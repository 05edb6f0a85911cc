#include "RunDirectory.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "AtomicFile.hpp"
#include "RunError.hpp"
#include "RunLayout.hpp"
#include "cfddem/common/DiskFull.hpp"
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

}  // namespace cfddem::orch
