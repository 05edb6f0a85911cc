#pragma once
// The DEM of adhesive spheres (docs/physics.md §1, 2, 5): particles with a contact law of
// sub-models, fixed grains and planes, insertion and removal, velocity-Verlet integration
// with the fluid drag integrated exactly (or implicitly) over each half-step, OpenMP over
// fixed chunks of particles with the reactions added in a fixed order: the same bits for
// any thread count.
//
// Its parts: the per-particle arrays (ParticleStore), the contact law (ContactLaw over the
// registry of dem_models), the neighbour lists (NeighborList), insertion (Insertion). The
// class itself is spread over files by job: DemSystem.cpp (setup, particles, time
// stepping with the force loop), DemSystemFluid.cpp (the window's fluid data),
// DemSystemAnalysis.cpp (read-outs), DemSystemState.cpp (state file).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "cfddem/dem/ChunkSchedule.hpp"
#include "cfddem/dem/NeighborList.hpp"
#include "cfddem/dem/ParticleStore.hpp"
#include "cfddem/models/ContactLaw.hpp"
#include "cfddem/models/FluidForces.hpp"
#include "cfddem/models/Geometry.hpp"
#include "cfddem/models/Insertion.hpp"
#include "cfddem/models/SetupError.hpp"
#include "cfddem/models/Vec3.hpp"
#include "cfddem/protocol/DemExchange.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem {
class Hdf5File;
}

namespace cfddem::dem {

namespace pb = ::cfddem::v1;

/// A particle state the DEM cannot go on from (non-finite, outside the domain); names it.
class PhysicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using DemCounters = protocol::DemCounters;
using ContactRecord = protocol::ContactRecord;

class DemSystem {
 public:
  /// Builds everything from the setup; throws SetupError naming the field.
  explicit DemSystem(const pb::Configure& configure);

  const pb::Configure& configure() const { return cfg_; }
  const std::vector<std::string>& setupWarnings() const { return warnings_; }
  double dt() const { return dt_; }
  uint64_t stepCount() const { return step_; }

  // ---- particles
  uint64_t addParticle(const Vec3& x, const Vec3& v, const Vec3& w = {});
  size_t size() const { return parts_.x.size(); }
  const std::vector<uint64_t>& ids() const { return parts_.id; }
  const std::vector<Vec3>& positions() const { return parts_.x; }
  const std::vector<Vec3>& velocities() const { return parts_.v; }
  const std::vector<Vec3>& angularVelocities() const { return parts_.w; }
  /// Per particle: the normal approach speed when it first touched another body (m/s; -1:
  /// not yet), ParticleStore::impactSpeed.
  const std::vector<double>& impactSpeeds() const { return parts_.impactSpeed; }
  std::vector<Vec3>& mutableVelocities() { return parts_.v; }
  std::vector<Vec3>& mutableAngularVelocities() { return parts_.w; }
  std::vector<Vec3>& mutablePositions() { return parts_.x; }
  double radius() const { return radius_; }
  uint64_t generated() const { return insertion_.generated(); }  // cumulative particles inserted
  uint64_t penetrated() const { return penetrated_; }            // cumulative particles out at the outlet
  double mass() const { return mass_; }
  double volume() const { return volume_; }
  double inertia() const { return inertia_; }
  const std::vector<StaticPartner>& statics() const { return statics_; }
  const ContactLaw& law() const { return law_; }
  const PairParams& pairParticle() const { return pp_; }
  const PairParams& pairStatic(size_t k) const { return ps_[k]; }

  // ---- fluid coupling for the current window
  /// The window's fluid action by particle id (protocol::readFluidSamples); particles without
  /// a sample, and every particle when the setup turns the fluid forces off, get none.
  void setFluid(const std::vector<std::pair<uint64_t, FluidAction>>& samples);
  /// Uniform fluid data for every particle (tests).
  void setUniformFluid(double beta, const Vec3& u, const Vec3& gradP);

  /// Runs `steps` DEM steps starting at global step `firstStep`, with insertion and
  /// removal; drag impulses accumulate into meanDrag (reset by resetDragAccumulators).
  void run(uint64_t steps);
  void resetDragAccumulators();
  /// Drag on particle i averaged over `duration` since the last reset.
  Vec3 meanDrag(size_t i, double duration) const { return (1.0 / duration) * parts_.dragImpulse[i]; }

  /// Checks every particle: finite, inside the domain. Throws PhysicsError naming it.
  void checkState() const;

  /// The counters of the current state (the window's inserted / removed left 0); the contact
  /// part from `summary`, the summary of contacts().
  DemCounters diagnostics(const protocol::ContactSummary& summary) const;
  DemCounters diagnostics() const;
  protocol::ContactSummary contactSummary() const;
  /// Counts the particles found deposited for the first time by the contact that deposited
  /// them: the one through which each joined the grain-connected network (protocol/SCHEMA.md,
  /// captured_by_*). That is a grain when the particle touches one at the end of the window
  /// in which it is first found deposited (captured by the collector), else another
  /// particle (captured by the deposit). Contacts made in flight do not count: a particle
  /// that touched another on its way and then landed on the grain is captured by the grain.
  /// The service calls it at the end of every coupling window, so the counts depend on the
  /// windows, not on output.
  void countCaptures();
  void countCaptures(const std::vector<char>& deposited);
  double kineticEnergy() const;
  double rotationalEnergy() const;
  uint64_t capturedByGrain() const { return capturedByGrain_; }
  uint64_t capturedByParticle() const { return capturedByParticle_; }
  /// Elastic energy stored in the contacts (Hertz only; 0 otherwise).
  double elasticEnergy() const;
  std::vector<ContactRecord> contacts() const;
  /// Per particle: deposited, i.e. on a grain or connected to one through alive particle
  /// contacts (cfddem/protocol/Deposited.hpp; wall planes do not count).
  std::vector<char> depositedFlags() const;
  /// Current contact force on particle i from contacts, gravity and pressure gradient.
  const Vec3& force(size_t i) const { return parts_.f[i]; }

  // ---- state
  void writeState(Hdf5File& f) const;
  /// Restores a state written by writeState into a system built from the same setup.
  void readState(const Hdf5File& f);

 private:
  void buildStatics();
  void halfKick(size_t begin, size_t end, double h);
  void applyRelativeRolling(double h);
  /// The lubrication impulses of the last force pass's film pairs over a kick of length h, the
  /// positions corrected by `drift` times the velocity change.
  void applyLubrication(double h, double drift);
  std::pair<double, int> kickDrift(size_t begin, size_t end, double h);
  void boundaries();
  void ensureNeighbors();
 public:
  /// The contact that deposited a particle (ParticleStore::captureContact), set by
  /// countCaptures.
  enum CaptureContact : uint64_t { NotCaptured = 0, ByGrain = 1, ByParticle = 2 };
 private:

  pb::Configure cfg_;
  std::vector<std::string> warnings_;
  double dt_ = 0;
  int threads_ = 1;
  ContactLaw law_;
  PairParams pp_;
  std::vector<PairParams> ps_;  // per static partner
  std::vector<StaticPartner> statics_;
  Box box_;
  Faces faces_;
  double lowLimit_[3] = {0, 0, 0}, highLimit_[3] = {0, 0, 0};
  double radius_ = 0, mass_ = 0, inertia_ = 0, volume_ = 0;
  Vec3 gravity_;
  DragIntegration dragMode_ = DragIntegration::Exponential;
  bool fluidForces_ = true;

  ParticleStore parts_;  // index order = id order between neighbour builds

  // A cdt_relative contact found by the force loop: its limit is applied after the kick
  // (applyRelativeRolling), in chunk order then contact order: the same for every thread count.
  struct RollingPair {
    uint32_t i, j;  // j = kFixedPartner for a grain or wall
    Vec3 n;         // unit normal from i to j
    double limit;   // mu_r F_load R* (N m)
    double Ii, Ij;  // moments of inertia (Ij unused for a fixed partner)
  };
  static constexpr uint32_t kFixedPartner = UINT32_MAX;

  // ---- the force loop in the fixed chunks of the thread schedule (ChunkSchedule.hpp): a
  // chunk writes the forces of its own particles directly and the reaction of each pair whose
  // partner lies in another chunk to that pair's slot; the partner's chunk adds its slots
  // afterwards, in slot order (the pair order).
  size_t chunkCount() const { return ChunkSchedule::chunkCount(parts_.size()); }
  size_t chunkBegin(size_t c) const { return ChunkSchedule::chunkBegin(c); }
  size_t chunkEnd(size_t c) const { return ChunkSchedule::chunkEnd(c, parts_.size()); }
  /// The schedule's slots and ghosts for the current neighbour list, and the rolling pairs per chunk.
  void indexCrossPairs();
  void computeChunk(size_t c);
  /// Adds the cross-chunk reactions to the particles of chunk c, in slot order.
  void gatherChunk(size_t c);
  struct StepWork;  // what the schedule's loop calls (DemSystem.cpp)
  ChunkSchedule sched_;
  std::vector<std::vector<RollingPair>> rolling_;  // per chunk
  // A pair across a lubricating film found by the force loop (LubricationReynolds.hpp): its
  // impulse is applied after the kick (applyLubrication), in chunk order then pair order.
  struct FilmPair {
    uint32_t i, j;  // j = kFixedPartner for a grain or wall
    Vec3 n;         // unit normal from i to j
    double beta;    // 6 pi mu R*^2 / max(h, h_min) (kg/s)
  };
  std::vector<std::vector<FilmPair>> films_;  // per chunk

  NeighborList nl_;
  Insertion insertion_;
  uint64_t step_ = 0;
  uint64_t penetrated_ = 0;
  uint64_t capturedByGrain_ = 0, capturedByParticle_ = 0;
  uint64_t nextId_ = 1;
  bool forcesValid_ = false;
};

}  // namespace cfddem::dem
