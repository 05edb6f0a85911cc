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

#include "ContactLaw.hpp"
#include "NeighborList.hpp"
#include "ParticleStore.hpp"
#include "Insertion.hpp"
#include "Vec3.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem {
class Hdf5File;
}

namespace cfddem::dem {

namespace pb = ::cfddem::v1;

/// A setup value the DEM cannot work with; names the field.
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// A particle state the DEM cannot go on from (non-finite, outside the domain); names it.
class PhysicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class DragIntegration { Exponential, Implicit };

struct DemDiagnostics {
  uint64_t generated = 0, inDomain = 0, penetrated = 0, deposited = 0;
  uint64_t contactsPP = 0, contactsPG = 0, contactsPW = 0;
  double maxOverlapRatio = 0;  // largest compressive overlap / particle diameter
  double kineticEnergy = 0, rotationalEnergy = 0;
  uint64_t insertionDeferred = 0;
  uint64_t neighborBuilds = 0;
  // Cumulative particles counted as captured when they were first found deposited (at the
  // end of a run() call, i.e. of a coupling window), by the kind of their first contact:
  // a grain (captured by the collector) or another particle (captured by the deposit).
  uint64_t capturedByGrain = 0, capturedByParticle = 0;
};

/// One contact of the network, for snapshots and the deposit analysis.
struct ContactRecord {
  uint64_t idI = 0;
  uint64_t idJ = 0;      // particle id, or 0 for a static partner
  int32_t partner = -1;  // static partner index, or -1
  double overlap = 0;
  double radius = 0;
};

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
  std::vector<Vec3>& mutableVelocities() { return parts_.v; }
  std::vector<Vec3>& mutableAngularVelocities() { return parts_.w; }
  std::vector<Vec3>& mutablePositions() { return parts_.x; }
  double radius() const { return radius_; }
  uint64_t generated() const { return insertion_.generated(); }  // cumulative particles inserted
  uint64_t penetrated() const { return penetrated_; }            // cumulative particles out at the outlet
  double mass() const { return mass_; }
  double inertia() const { return inertia_; }
  const std::vector<StaticPartner>& statics() const { return statics_; }
  const ContactLaw& law() const { return law_; }
  const PairParams& pairParticle() const { return pp_; }
  const PairParams& pairStatic(size_t k) const { return ps_[k]; }

  // ---- fluid coupling for the current window
  /// Per-particle drag coefficient, fluid velocity, pressure gradient (by id); particles
  /// without a sample get no fluid force. Throws std::invalid_argument naming a bad value.
  void setFluidSamples(const pb::FluidSamples& s);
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

  DemDiagnostics diagnostics() const;
  /// The same with the deposit flags of the current state (depositedFlags()) given, so that a
  /// window analyses the deposit once (issue 11).
  DemDiagnostics diagnostics(const std::vector<char>& deposited) const;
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
  int faceKind_[6] = {0, 0, 0, 0, 0, 0};  // pb::BoundaryKind per face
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

  // ---- the force loop in fixed chunks (issue 11, item 4)
  // The particles are cut into chunks of kChunkParticles consecutive indices, whatever the
  // thread count; each thread computes its home chunks first and then takes those of another
  // home that are still free (below). A chunk writes the forces of its
  // own particles directly and the reaction of each pair whose partner lies in another chunk
  // to that pair's slot; the partner's chunk adds its slots afterwards, in slot order (the
  // pair order). Every sum is therefore formed in one fixed order: the same bits for any
  // thread count, and no thread waits for a slower core's share.
  static constexpr uint32_t kChunkParticles = 64;
  static constexpr uint32_t kNoSlot = UINT32_MAX;
  size_t chunkCount() const { return (parts_.size() + kChunkParticles - 1) / kChunkParticles; }
  size_t chunkBegin(size_t c) const { return c * kChunkParticles; }
  size_t chunkEnd(size_t c) const { return std::min(parts_.size(), (c + 1) * kChunkParticles); }
  /// Slots of the cross-chunk pairs and, per particle, the slots that act on it (after a build).
  void indexCrossPairs();
  void computeChunk(size_t c);
  /// Adds the cross-chunk reactions to the particles of chunk c, in slot order.
  void gatherChunk(size_t c);
  std::vector<uint32_t> crossSlot_;          // per particle-particle pair: its slot or kNoSlot
  std::vector<uint32_t> inStart_, inSlot_;   // CSR: the slots acting on particle j, ascending
  std::vector<uint32_t> recvStart_, receivers_;  // CSR per chunk: its particles with slots
  /// A cross-chunk pair's reaction on its partner, on one cache line: the chunk that computes
  /// the pair writes one line and the partner's chunk reads one line. (Measured against four
  /// arrays, which let gcc vectorise the force loop, 1 % fewer instructions than before the
  /// records and 3 % fewer than with them: on two threads with a slow line between the cores
  /// the records made 2.03-2.11e7 particle-steps/s, the arrays 1.84-1.92e7, also when the
  /// arrays were kept for one thread only; the same with a fast line.)
  struct alignas(64) Reaction {
    Vec3 force, torque;
    double roll = 0;
    uint64_t on = 0;  // the pair interacted this step
  };
  std::vector<Reaction> cross_;              // per slot
  std::vector<uint32_t> crossHomeStart_;     // nt + 1: the slots whose partner lies in home t, from another home
  // ---- home chunks and ghosts (issue 11, item 4): a cache line that one core writes and
  // the other reads costs up to 0.4 us on these machines (lockstep_bench core_round_trip_ns).
  // Each thread has a home range of chunks, [home_[t], home_[t+1]), balanced by work: it
  // kicks them, and takes them first in the force phase. A particle read by a pair of another
  // home has a ghost, a packed copy of its position, velocity and spin that its home thread
  // writes after the kick; the other thread reads the ghost (one line, in order) instead of
  // three scattered lines of the particle arrays, so that those arrays stay in one core's
  // cache. A ghost holds the same values as the particle: which one a pair reads changes no bit.
  struct Kinematics {
    Vec3 x, v, w;
  };
  std::vector<uint32_t> home_;               // nt + 1 chunk bounds
  std::vector<uint32_t> pairGhost_;          // per particle-particle pair: the partner's ghost or kNoSlot
  std::vector<uint32_t> ghostOf_;            // per ghost: its particle (ascending)
  std::vector<uint32_t> ghostStart_;         // CSR per chunk: its particles' ghosts
  std::vector<Kinematics> ghost_;
  /// home_ for the current chunks and thread count (uniform shares if the pairs are not indexed).
  void ensureHomes();
  /// Copies the particles of chunks [c0, c1) into their ghosts.
  void exportGhosts(size_t c0, size_t c1);
  /// Prefetches the lines of other homes that thread tid's kick (or force) phase will read or write.
  void prefetchShared(int tid, bool kickPhase) const;
  std::vector<std::vector<RollingPair>> rolling_;  // per chunk
  bool crossStale_ = true;

  NeighborList nl_;
  Insertion insertion_;
  uint64_t step_ = 0;
  uint64_t penetrated_ = 0;
  uint64_t capturedByGrain_ = 0, capturedByParticle_ = 0;
  uint64_t nextId_ = 1;
  bool forcesValid_ = false;
};

}  // namespace cfddem::dem
