#pragma once
// What every DEM engine reads from and writes to the protocol, written once for dem_service
// and dem_liggghts alike: the setup's domain, fixed partners and insertion as model types; the
// window's fluid samples per particle; the particle states and diagnostics of an AdvanceDone;
// the contact network's summary; the particle snapshot of the data schema (SCHEMA.md).
#include <cstdint>
#include <utility>
#include <vector>

#include "cfddem/models/FluidForces.hpp"
#include "cfddem/models/Geometry.hpp"
#include "cfddem/models/Insertion.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::protocol {

namespace pb = ::cfddem::v1;

// ---------------------------------------------------------------- setup
/// The particle domain and fixed partners of a DEM setup.
struct DemGeometry {
  dem::Box box;
  dem::Faces faces;
  std::vector<dem::StaticPartner> statics;  // the grains (obstacles) first, then the planes
  size_t grains = 0;
};
/// Refuses (ServiceError INVALID_ARGUMENT) a Configure whose dt_fluid is not substeps x dt_dem.
void requireSubsteps(const pb::Configure& c);
/// Throws dem::SetupError naming the field (faces, periodic pairs, grain radii).
DemGeometry readDemGeometry(const pb::DemSetup& d);
dem::InsertionSetup readInsertion(const pb::Insertion& in);
dem::DragIntegration readDragIntegration(const pb::DemSetup& d);

// ---------------------------------------------------------------- per window
/// The window's fluid action by particle id, every sample checked (drag coefficient >= 0 and
/// finite, finite vectors, void fraction in (0, 1]); the force is model A's -V_p (grad p - div tau).
/// Throws ServiceError(INVALID_ARGUMENT) naming the particle.
std::vector<std::pair<uint64_t, dem::FluidAction>> readFluidSamples(const pb::FluidSamples& s, double particleVolume);

/// The reply's particle states: ids, positions, velocities, radii and the window's mean drag.
void packParticleStates(const std::vector<uint64_t>& ids, const std::vector<dem::Vec3>& x,
                        const std::vector<dem::Vec3>& v, const std::vector<dem::Vec3>& meanDrag, double radius,
                        pb::ParticleStates& out);

/// One contact of the network (snapshots, diagnostics, the deposited flags).
struct ContactRecord {
  uint64_t idI = 0;
  uint64_t idJ = 0;      // particle id, or 0 for a static partner
  int32_t partner = -1;  // static partner index, or -1
  double overlap = 0;
  double radius = 0;     // contact radius, where the engine knows it
};

/// What the contact network says: contacts by partner kind, the largest overlap over the
/// diameter, and the deposited flags (cfddem/protocol/Deposited.hpp) of the particles `ids`
/// in that order.
struct ContactSummary {
  uint64_t particleParticle = 0, particleGrain = 0, particleWall = 0;
  double maxOverlapRatio = 0;
  std::vector<char> deposited;
  uint64_t depositedCount = 0;
};
ContactSummary summarizeContacts(const std::vector<uint64_t>& ids, const std::vector<ContactRecord>& contacts,
                                 const std::vector<dem::StaticPartner>& statics, double diameter);

/// The DEM's diagnostics of one window (the keys of schema::dem_keys).
struct DemCounters {
  uint64_t generated = 0, inDomain = 0, penetrated = 0, deposited = 0;
  uint64_t contactsPP = 0, contactsPG = 0, contactsPW = 0;
  double maxOverlapRatio = 0, kineticEnergy = 0, rotationalEnergy = 0;
  uint64_t insertionDeferred = 0, neighborBuilds = 0;
  uint64_t inserted = 0, removed = 0;  // in this window
  // Cumulative captures by the kind of the particle's first contact; reported only by engines
  // that follow it (reportsCaptures).
  uint64_t capturedByGrain = 0, capturedByParticle = 0;
  bool reportsCaptures = false;
  double radius = 0;  // of the particles (their volume in the domain)
};
/// Writes the counters, and a warning when the largest overlap exceeds `overlapWarn` (every
/// 1000th time, counted in `overlapWarnings`).
void addDemDiagnostics(const DemCounters& c, double overlapWarn, uint64_t& overlapWarnings, pb::Diagnostics& out);

// ---------------------------------------------------------------- snapshot
/// The particle snapshot of the data schema (schema::particles) from the engine's state;
/// `impactSpeed` per particle where the engine records it (nullptr: NaN, not recorded);
/// throws ServiceError(STATE_IO) when the file cannot be written.
void writeParticleSnapshot(const std::vector<uint64_t>& ids, const std::vector<dem::Vec3>& x,
                           const std::vector<dem::Vec3>& v, const std::vector<dem::Vec3>& w, double radius,
                           const std::vector<double>* impactSpeed, const std::vector<ContactRecord>& contacts,
                           const std::vector<dem::StaticPartner>& statics, uint64_t generated, uint64_t penetrated,
                           const pb::Snapshot& request, pb::SnapshotDone& done);

}  // namespace cfddem::protocol
