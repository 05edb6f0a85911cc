#pragma once
// The run control's part of a checkpoint's manifest.json: what it records about the run
// (format, window, time, config hash, protocol version, services and their files, the
// orchestrator's state) and the checks before a run continues from a checkpoint. The
// checksums are the CheckpointStore's.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "CheckpointStore.hpp"
#include "RunConfig.hpp"

namespace cfddem::orch {

/// "major.minor" of this build's protocol.
std::string protocolVersionText();

/// The manifest of a checkpoint at `window` before its services are added.
nlohmann::json newManifest(const RunConfig& cfg, uint64_t window);

/// Checks that a run of `cfg` may continue from `info`: same configuration (unless
/// `force`, then a warning), same protocol major version, window within the run. A
/// different configuration throws RunError when `fatal`, CheckpointError otherwise (the
/// caller tries an older checkpoint); the other problems always throw RunError.
void checkManifest(const CheckpointInfo& info, const RunConfig& cfg, bool force, bool fatal);

}  // namespace cfddem::orch
