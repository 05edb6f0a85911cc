#pragma once
// dem_liggghts' protocol side: Configure / Advance / Checkpoint / Restore / Snapshot over a
// LIGGGHTS instance (LiggghtsEngine), with our insertion rule (dem_service's Insertion: the
// same seed, the same positions for the same particles), outlet removal counted as
// penetrated, mirror-reflecting or periodic sides, and the window's fluid forces applied
// every sub-step through fix external (see fluidForce in the .cpp for the integration).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cfddem/liggghts/LiggghtsEngine.hpp"
#include "cfddem/models/FluidForces.hpp"
#include "cfddem/models/Geometry.hpp"
#include "cfddem/models/Insertion.hpp"
#include "cfddem/models/Vec3.hpp"
#include "cfddem/protocol/DemExchange.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::lig {

namespace pb = ::cfddem::v1;
using dem::Vec3;

class LiggghtsService final : public protocol::ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_DEM; }
  std::string implementation() const override { return "cfddem dem_liggghts 0.1 (LIGGGHTS 3.8)"; }
  std::vector<std::string> capabilities() const override { return {"checkpoint", "snapshot", "contacts"}; }
  void configure(const pb::Configure& request, pb::ConfigureDone& done) override;
  void advance(const pb::Advance& request, pb::AdvanceDone& done) override;
  std::vector<std::string> writeState(const std::string& directory, uint64_t nextWindow) override;
  uint64_t readState(const std::string& directory, const std::vector<std::string>& files) override;
  void writeSnapshot(const pb::Snapshot& request, pb::SnapshotDone& done) override;

  // ---- in-process access (tests, the benchmark)
  struct Particle {
    uint64_t id;
    Vec3 x, v, w;
  };
  /// Particles by id, positions wrapped into the domain.
  std::vector<Particle> particles() const;
  uint64_t addParticle(const Vec3& x, const Vec3& v);
  uint64_t stepCount() const { return step_; }
  /// Uniform fluid data for every particle (tests).
  void setUniformFluid(double beta, const Vec3& u, const Vec3& gradP);
  /// Runs `steps` sub-steps outside the window protocol (tests).
  void run(uint64_t steps);
  /// The input lines LIGGGHTS ran (for the log and tests).
  const std::vector<std::string>& script() const;

  /// Called by fix external every step (and in each run's setup).
  void fluidForce(int nlocal, int* tags, double** fext);

 private:
  void build(const pb::Configure& request, const std::string& restartFile, std::vector<std::string>& warnings);
  void runSteps(uint64_t steps);
  void removeAtOutlets();
  void checkState() const;
  /// Throws UNEXPECTED when there is no usable LIGGGHTS instance.
  void requireEngine(const char* what) const;
  std::vector<protocol::ContactRecord> contacts(const std::vector<Particle>& ps) const;
  std::vector<Vec3> particlePositions() const;
  /// Atom i is one of our particles (not a grain, not the parked placeholder).
  bool isParticle(int i) const;
  size_t slot(int tag);

  pb::Configure cfg_;
  std::unique_ptr<LiggghtsEngine> engine_;
  std::vector<std::unique_ptr<LiggghtsEngine>> abandoned_;  // poisoned instances, never touched again
  dem::Box box_;
  dem::Faces faces_;
  std::vector<dem::StaticPartner> statics_;
  int grains_ = 0;  // atoms 1..grains_ are the frozen grains, grains_ + 1 the parked placeholder
  double radius_ = 0, mass_ = 0, inertia_ = 0, volume_ = 0, dt_ = 0;
  Vec3 gravity_;
  dem::DragIntegration dragMode_ = dem::DragIntegration::Exponential;
  bool fluidForces_ = true;
  dem::Insertion insertion_;
  uint64_t step_ = 0, penetrated_ = 0, nextId_ = 1, neighborBuilds_ = 0;
  // Per LIGGGHTS tag: our particle id (0: grain or none), the window's fluid data, the drag
  // impulse.
  std::vector<uint64_t> idOfTag_;
  std::vector<dem::FluidAction> fluid_;
  std::vector<Vec3> impulse_;
  uint64_t overlapWarnings_ = 0;
};

}  // namespace cfddem::lig
