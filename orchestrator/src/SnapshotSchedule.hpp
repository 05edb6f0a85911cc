#pragma once
// When the run takes snapshots (every output.snapshot_every_windows, at the picture
// times, and the final window) and what it records of them: asks each service that can
// for a snapshot, keeps the per-service index and the XDMF descriptor of the run
// directory up to date (rundir/Xdmf.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "RunConfig.hpp"
#include "ServiceClient.hpp"
#include "Xdmf.hpp"

namespace cfddem::orch {

class SnapshotSchedule {
 public:
  explicit SnapshotSchedule(const RunConfig& cfg);
  bool due(uint64_t window) const;
  /// Loads the indexes of an earlier session of the run in `runDir`.
  void load(const std::string& runDir);
  /// Forgets the snapshots after `window` (a run continuing from there).
  void dropAfter(uint64_t window);
  /// Snapshots of both services at `window` into runDir/snapshots; rewrites the indexes
  /// and the XDMF descriptors.
  void take(uint64_t window, const std::string& runDir, ServiceClient& dem, ServiceClient& fluid);

 private:
  const RunConfig& cfg_;
  std::vector<uint64_t> windows_;
  std::vector<SnapshotRecord> dem_, fluid_;
};

}  // namespace cfddem::orch
