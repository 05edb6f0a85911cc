#pragma once
// The data schema: what a service writes into its snapshot files and which diagnostic
// keys it reports each window (protocol/SCHEMA.md explains it in prose). The services
// write through these constants and the orchestrator's report reads through them, so a
// swapped-in engine that follows this header gets the full report.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cfddem::protocol::schema {

/// Symbolic extents of a dataset's dimensions.
enum class Dim : uint8_t {
  None,       // unused trailing slot
  Particles,  // N: particles in the domain
  Contacts,   // C: live contacts (particle-particle and particle-static)
  Statics,    // S: static bodies (grains and wall planes)
  Three,      // a 3-vector component (x, y, z)
  Counters,   // 4: the cumulative particle counters
  CellsX,     // fluid cells along x, y, z
  CellsY,
  CellsZ,
  NodesX,     // fluid cell faces (cells + 1) along x, y, z
  NodesY,
  NodesZ,
};

/// Values of the symbolic extents for one snapshot.
struct Extents {
  uint64_t particles = 0, contacts = 0, statics = 0;
  uint64_t cells[3] = {0, 0, 0};
};

uint64_t extent(Dim d, const Extents& e);

/// The HDF5 attribute every schema dataset carries with its unit ("1" for dimensionless,
/// "count" for counts, "id" for identifiers, "flag" for 0/1 values, "index" for indices).
inline constexpr const char* kUnitsAttribute = "units";

struct Dataset {
  const char* path;       // HDF5 path in the snapshot file
  const char* type;       // float64 | int64 | uint64 | int32 (DatasetInfo.type)
  std::array<Dim, 4> shape;
  const char* units;
  const char* xdmf;       // attribute name in the XDMF descriptor; "" when not declared
  const char* center;     // Node | Cell (XDMF centring)
  const char* meaning;

  std::vector<uint64_t> shapeFor(const Extents& e) const;
  size_t rank() const;
};

// ---------------------------------------------------------------- particle snapshots
// One file per snapshot, topology polyvertex. Root attributes "time" (s) and "window".
namespace particles {
inline constexpr const char* kTopology = "polyvertex";
using D = Dim;
inline constexpr Dataset kPosition{"/position", "float64", {D::Particles, D::Three}, "m", "geometry", "Node",
                                   "particle centres"};
inline constexpr Dataset kVelocity{"/velocity", "float64", {D::Particles, D::Three}, "m/s", "velocity", "Node",
                                   "translational velocity"};
inline constexpr Dataset kAngularVelocity{"/angular_velocity", "float64", {D::Particles, D::Three}, "rad/s",
                                          "angular_velocity", "Node", "angular velocity"};
inline constexpr Dataset kId{"/id", "uint64", {D::Particles}, "id", "id", "Node",
                             "particle identifier, unique over the run"};
inline constexpr Dataset kRadius{"/radius", "float64", {D::Particles}, "m", "radius", "Node", "particle radius"};
inline constexpr Dataset kCoordination{"/coordination", "int32", {D::Particles}, "count", "coordination", "Node",
                                       "particle-particle contacts of the particle"};
inline constexpr Dataset kGrainContacts{"/grain_contacts", "int32", {D::Particles}, "count", "grain_contacts", "Node",
                                        "contacts of the particle with statics (grains and planes)"};
inline constexpr Dataset kDeposited{"/deposited", "int32", {D::Particles}, "flag", "deposited", "Node",
                                    "1 when deposited (SCHEMA.md \"deposited\")"};
inline constexpr Dataset kImpactSpeed{"/impact_speed", "float64", {D::Particles}, "m/s", "impact_speed", "Node",
                                      "normal approach speed of the contact points when the particle first touched "
                                      "another body (overlap >= 0); -1: not yet; NaN: not recorded by the engine"};
// The contact network (capability "contacts").
inline constexpr Dataset kContactI{"/contacts/id_i", "uint64", {D::Contacts}, "id", "", "",
                                   "particle id of the contact's first body"};
inline constexpr Dataset kContactJ{"/contacts/id_j", "uint64", {D::Contacts}, "id", "", "",
                                   "particle id of the second body (particle-particle contacts)"};
inline constexpr Dataset kContactStatic{"/contacts/static_partner", "int64", {D::Contacts}, "index", "", "",
                                        "index into /statics of the second body; -1 for a particle-particle contact"};
inline constexpr Dataset kContactOverlap{"/contacts/overlap", "float64", {D::Contacts}, "m", "", "",
                                         "normal overlap"};
// The static bodies.
inline constexpr Dataset kStaticCentre{"/statics/centre", "float64", {D::Statics, D::Three}, "m", "", "",
                                       "grain centre; for a wall plane (x, y, plane height)"};
inline constexpr Dataset kStaticRadius{"/statics/radius", "float64", {D::Statics}, "m", "", "",
                                       "grain radius (0 or unused for planes)"};
inline constexpr Dataset kStaticPlane{"/statics/plane", "int32", {D::Statics}, "flag", "", "",
                                      "1 for a wall plane, 0 for a grain"};
inline constexpr Dataset kCounters{"/counters", "float64", {D::Counters}, "count", "", "",
                                   "generated, penetrated, in domain, deposited (cumulative)"};

inline constexpr std::array<Dataset, 17> kAll{kPosition,      kVelocity,     kAngularVelocity, kId,
                                              kRadius,        kCoordination, kGrainContacts,   kDeposited,
                                              kImpactSpeed,   kContactI,     kContactJ,        kContactStatic,
                                              kContactOverlap, kStaticCentre, kStaticRadius,   kStaticPlane,
                                              kCounters};
/// What the deposit analysis reads.
inline constexpr std::array<Dataset, 9> kForDeposit{kId,       kPosition,      kRadius,       kContactI,   kContactJ,
                                                    kContactStatic, kStaticRadius, kStaticCentre, kStaticPlane};
}  // namespace particles

// ---------------------------------------------------------------- fluid snapshots
// One file per snapshot, topology rectilinear; cell fields are [nz][ny][nx](,3).
namespace fluid {
inline constexpr const char* kTopology = "rectilinear";
using D = Dim;
inline constexpr Dataset kXNodes{"/x_nodes", "float64", {D::NodesX}, "m", "x_nodes", "Node", "cell faces along x"};
inline constexpr Dataset kYNodes{"/y_nodes", "float64", {D::NodesY}, "m", "y_nodes", "Node", "cell faces along y"};
inline constexpr Dataset kZNodes{"/z_nodes", "float64", {D::NodesZ}, "m", "z_nodes", "Node", "cell faces along z"};
inline constexpr Dataset kPressure{"/pressure", "float64", {D::CellsZ, D::CellsY, D::CellsX}, "Pa", "pressure",
                                   "Cell", "cell pressure"};
inline constexpr Dataset kVoidFraction{"/void_fraction", "float64", {D::CellsZ, D::CellsY, D::CellsX}, "1",
                                       "void_fraction", "Cell", "fluid volume fraction of the cell"};
inline constexpr Dataset kVelocity{"/velocity", "float64", {D::CellsZ, D::CellsY, D::CellsX, D::Three}, "m/s",
                                   "velocity", "Cell", "interstitial fluid velocity at the cell centre"};
inline constexpr Dataset kPressureGradient{"/pressure_gradient", "float64",
                                           {D::CellsZ, D::CellsY, D::CellsX, D::Three}, "Pa/m", "pressure_gradient",
                                           "Cell", "pressure gradient at the cell centre"};
inline constexpr Dataset kSolid{"/solid", "int32", {D::CellsZ, D::CellsY, D::CellsX}, "flag", "solid", "Cell",
                                "1 for a cell inside a grain"};

inline constexpr std::array<Dataset, 8> kAll{kXNodes,       kYNodes,   kZNodes,           kPressure,
                                             kVoidFraction, kVelocity, kPressureGradient, kSolid};
}  // namespace fluid

// ---------------------------------------------------------------- diagnostic keys
// Scalars each service reports in every AdvanceDone (Diagnostics.scalars); the
// orchestrator stores them as /dem/<key> and /fluid/<key> in diagnostics.h5.
inline constexpr const char* kComputeSeconds = "compute_seconds";  // both services: wall time of the window

namespace dem_keys {
inline constexpr const char* kGenerated = "generated";      // cumulative particles inserted (report)
inline constexpr const char* kInDomain = "in_domain";       // particles now in the domain
inline constexpr const char* kPenetrated = "penetrated";    // cumulative particles out through the outlet (report)
inline constexpr const char* kDeposited = "deposited";      // particles deposited now, SCHEMA.md definition (report)
inline constexpr const char* kContactsPP = "contacts_pp";   // live particle-particle contacts
inline constexpr const char* kContactsPG = "contacts_pg";   // live particle-grain contacts
inline constexpr const char* kContactsPW = "contacts_pw";   // live particle-wall-plane contacts
inline constexpr const char* kMaxOverlapRatio = "max_overlap_ratio";
inline constexpr const char* kKineticEnergy = "kinetic_energy";        // J
inline constexpr const char* kRotationalEnergy = "rotational_energy";  // J
inline constexpr const char* kInsertionDeferred = "insertion_deferred";
inline constexpr const char* kNeighborBuilds = "neighbor_builds";
inline constexpr const char* kInserted = "inserted";  // particles inserted in the window
inline constexpr const char* kRemoved = "removed";    // particles removed (outlet) in the window
inline constexpr const char* kParticleVolume = "particle_volume";  // m^3, particles in the domain
// Cumulative particles counted when first found deposited (at a window's end), by the kind
// of their first contact: a grain, or another particle (issue 15).
inline constexpr const char* kCapturedByGrain = "captured_by_grain";
inline constexpr const char* kCapturedByParticle = "captured_by_particle";
}  // namespace dem_keys

// What the fluid reports of its clean-bed spin-up in ConfigureDone.diagnostics (fluid.spinup):
// each wire key with the name summary.json gives it under fluid_spinup.
namespace spinup_keys {
struct Key {
  const char* wire;
  const char* summary;
};
inline constexpr Key kSteps{"spinup_steps", "steps"};                // pseudo-time steps taken
inline constexpr Key kChange{"spinup_change", "change"};             // last max|du| / max|u| of a step
inline constexpr Key kSeconds{"spinup_seconds", "seconds"};          // wall time
inline constexpr Key kConverged{"spinup_converged", "converged"};    // 1 when below the tolerance
inline constexpr Key kPressureDrop{"spinup_pressure_drop", "pressure_drop"};  // Pa, of the spun-up flow
inline constexpr std::array<Key, 5> kAll{kSteps, kChange, kSeconds, kConverged, kPressureDrop};
}  // namespace spinup_keys

namespace fluid_keys {
inline constexpr const char* kPressureDrop = "pressure_drop";  // Pa, inlet minus outlet (report)
inline constexpr const char* kContinuityResidual = "continuity_residual";
inline constexpr const char* kDragForceZ = "drag_force_z";  // N
inline constexpr const char* kMomentumExchangedX = "momentum_exchanged_x";  // N s, cumulative
inline constexpr const char* kMomentumExchangedY = "momentum_exchanged_y";
inline constexpr const char* kMomentumExchangedZ = "momentum_exchanged_z";
inline constexpr const char* kForceLostToSolidsZ = "force_lost_to_solids_z";  // N
inline constexpr const char* kMinVoidFraction = "min_void_fraction";
inline constexpr const char* kCourant = "courant";
inline constexpr const char* kSuperficialVelocityZ = "superficial_velocity_z";  // m/s
inline constexpr const char* kPressureIterations = "pressure_iterations";
inline constexpr const char* kMomentumIterations = "momentum_iterations";
inline constexpr const char* kParticles = "particles";
inline constexpr const char* kUnmappedParticles = "unmapped_particles";
// Continuity bookkeeping per window (issue 10), m^3: fluid volume in through the inlet and
// out through the outlet; the particle volume the fluid sees, sum (1 - eps) V, at the end;
// the volume that appeared with inserted particles and vanished inside the domain; and the
// balance (in - out) + change of particle_volume - (inserted - vanished), zero when the
// discrete continuity closes (to the pressure solver's tolerance; the void floor breaks it).
inline constexpr const char* kInflowVolume = "inflow_volume";
inline constexpr const char* kOutflowVolume = "outflow_volume";
inline constexpr const char* kParticleVolume = "particle_volume";
inline constexpr const char* kVolumeInserted = "volume_inserted";
inline constexpr const char* kVolumeVanished = "volume_vanished";
inline constexpr const char* kVolumeBalance = "volume_balance";
inline constexpr const char* kGhostParticles = "ghost_particles";  // departed, kernel still inside
}  // namespace fluid_keys

// ---------------------------------------------------------------- capabilities
// Hello.capabilities a service may advertise.
inline constexpr const char* kCapabilitySnapshot = "snapshot";  // answers Snapshot
inline constexpr const char* kCapabilityContacts = "contacts";  // particle snapshots hold the contact network

}  // namespace cfddem::protocol::schema
