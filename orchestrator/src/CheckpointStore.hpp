#pragma once
// Checkpoint directories DIR/checkpoints/<window>/: the services' HDF5 state, the
// orchestrator's state and manifest.json (window, time, config hash, protocol version,
// SHA-256 per file). Written under a temporary name and renamed into place, so a
// checkpoint is either complete or absent.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem::orch {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointInfo {
  uint64_t window = 0;
  std::string path;
  nlohmann::json manifest;
};

class CheckpointStore {
 public:
  explicit CheckpointStore(std::string root);
  const std::string& root() const { return root_; }

  /// A fresh temporary directory for the checkpoint at `window`.
  std::string beginTemp(uint64_t window);
  /// Adds checksums of `files` (names inside tempDir) to the manifest, writes it, syncs
  /// and renames tempDir to `finalDir` (replacing an older directory of that name).
  void commit(const std::string& tempDir, const std::string& finalDir, nlohmann::json manifest,
              const std::vector<std::string>& files);
  std::string pathFor(uint64_t window) const;

  /// Windows of the checkpoint directories present, ascending (not verified).
  std::vector<uint64_t> windows() const;
  /// Newest checkpoint whose manifest and checksums verify; skipped ones are reported in
  /// `warnings`.
  std::optional<CheckpointInfo> newestValid(std::vector<std::string>& warnings) const;
  /// Keeps the newest `keep` checkpoints; removes stale temporaries.
  void prune(uint32_t keep) const;
  void removeTemps() const;

  /// Reads and verifies one checkpoint directory; throws CheckpointError saying what is wrong.
  static CheckpointInfo verify(const std::string& path);

 private:
  std::string root_;
};

}  // namespace cfddem::orch
