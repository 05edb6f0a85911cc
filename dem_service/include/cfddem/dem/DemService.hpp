#pragma once
// dem_service's protocol side: maps Configure / Advance / Checkpoint / Restore / Snapshot
// onto a DemSystem. Tests drive it in-process through the same handler.
#include <memory>

#include "cfddem/dem/DemSystem.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::dem {

class DemService final : public protocol::ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_DEM; }
  std::string implementation() const override;
  std::vector<std::string> capabilities() const override { return {"checkpoint", "snapshot", "threads", "contacts"}; }
  void configure(const pb::Configure& request, pb::ConfigureDone& done) override;
  void advance(const pb::Advance& request, pb::AdvanceDone& done) override;
  std::vector<std::string> writeState(const std::string& directory, uint64_t nextWindow) override;
  uint64_t readState(const std::string& directory, const std::vector<std::string>& files) override;
  void writeSnapshot(const pb::Snapshot& request, pb::SnapshotDone& done) override;

  DemSystem* system() { return system_.get(); }

 private:
  std::unique_ptr<DemSystem> system_;
  uint64_t overlapWarnings_ = 0;
};

}  // namespace cfddem::dem
