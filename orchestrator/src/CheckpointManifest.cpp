#include "CheckpointManifest.hpp"

#include <ctime>

#include "RunError.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Version.hpp"

namespace cfddem::orch {

namespace {
std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

std::string protocolVersionText() { return strformat("%u.%u", protocol::kMajor, protocol::kMinor); }

nlohmann::json newManifest(const RunConfig& cfg, uint64_t window) {
  nlohmann::json manifest;
  manifest["format"] = "cfddem-checkpoint";
  manifest["format_version"] = 1;
  manifest["window"] = window;
  manifest["time"] = cfg.timeOf(window);
  manifest["config_hash"] = cfg.configHash;
  manifest["config_file"] = cfg.file;
  manifest["protocol_version"] = protocolVersionText();
  manifest["created"] = isoNow();
  return manifest;
}

void checkManifest(const CheckpointInfo& info, const RunConfig& cfg, bool force, bool fatal) {
  const auto& m = info.manifest;
  const std::string hash = m.value("config_hash", "");
  if (!cfg.matchesHash(hash)) {
    const std::string msg = strformat(
        "checkpoint '%s' was written with a different configuration (hash %s, this config %s)", info.path.c_str(),
        hash.substr(0, 12).c_str(), cfg.configHash.substr(0, 12).c_str());
    if (!force) {
      if (fatal) throw RunError(msg + "; pass --force to restart from it anyway");
      throw CheckpointError(msg);
    }
    log::warn(msg + " (--force: using it anyway)");
  }
  const std::string pv = m.value("protocol_version", "");
  if (pv.substr(0, pv.find('.')) != std::to_string(protocol::kMajor))
    throw RunError(strformat("checkpoint '%s' was written with protocol %s; this build speaks %s", info.path.c_str(),
                             pv.c_str(), protocolVersionText().c_str()));
  if (info.window > cfg.windows)
    throw RunError(strformat("checkpoint '%s' is at window %llu, beyond the end of this run (%llu windows)",
                             info.path.c_str(), static_cast<unsigned long long>(info.window),
                             static_cast<unsigned long long>(cfg.windows)));
}

}  // namespace cfddem::orch
