#pragma once
// Deposit analysis (docs/physics.md §6, docs/case.md "What the user reads out of a run"),
// as pure functions over a particle packing so that it is tested on constructed packings.
//
// Definitions used throughout (written into summary.json next to the numbers):
// - deposited: held in the contact network connected to a grain, directly or through other
//   particles (breadth-first search from particles touching a grain);
// - deposited follows the live contact network whatever the contact definition below
//   (the one definition, protocol/include/cfddem/protocol/Deposited.hpp, which the DEM's
//   counter and the snapshot's /deposited flags use too): a particle held by attraction
//   across a gap (EDEM's JKR within delta_c) is captured, so it is deposited;
// - contact (what the coordination number, the histograms and pm_contact_share count), a
//   named choice, DepositOptions::contacts (output.contact_definition):
//   "interacting": every live contact the DEM reports (any pair with a live contact force,
//   which with EDEM's JKR includes pairs within the attraction gap, negative overlap);
//   "touching": only the live contacts with overlap >= 0 (the spheres touch or overlap);
// - coordination number of a particle: the number of its contacts (by that definition);
//   "particles_only" counts particle-particle contacts, "including_grains" adds
//   particle-grain contacts;
// - Q, the mean coordination number, is taken over deposited particles; the porosities
//   from Q use the including_grains variant (a particle resting on the membrane has a
//   contact there), the particles_only variant is reported beside it;
// - pm_contact_share: particle-grain contacts / all contacts of deposited particles;
// - porosity_eq17: the study's eq. 17, eps = 1 - [(Q/Q0 - 1)/(m - n)]^(1/4);
//   porosity_yang: the algebraic inverse of Yang, Zou & Yu (2000),
//   eps = 1 - [(Q/Q0 - 1)/(m - n Q/Q0)]^(1/4); Q0 = 2.02, m = 87.38, n = 25.81; both are
//   undefined (NaN, null in JSON) outside their range (Q < Q0, or Q/Q0 >= m/n for Yang);
// - porosity_geometric: 1 - (volume of deposited spheres) / (volume of the deposit region)
//   on a voxel grid; the region is the union, outside the grains, of the cubes of half-side
//   r + pad centred on deposited particles (for touching spheres on a simple cubic lattice
//   this is exactly the lattice block, porosity 1 - pi/6).
// - morphology (docs/results.md, "Morphology"), over deposited particles, the flow along +z:
//   height: the centre's distance from the surface of its nearest grain (a monolayer of
//   spheres of radius r on the grain: r), mean and 95th percentile;
//   upstream_share: the share whose centre lies upstream of (z below) its nearest grain's
//   centre;
//   depth: contact generations from the grain (1: touches a grain; k + 1: a contact away
//   from a particle of depth k; live contacts, as deposited), mean and largest;
//   fabric: the fabric tensor F = <n n> of the counted particle-particle contacts among
//   deposited particles (n the unit centre-to-centre vector); anisotropy = its largest
//   minus its smallest eigenvalue (0 isotropic, 1 all normals along one line), axis_z =
//   |z component| of the principal direction (1: chains along the flow).
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem::orch {

struct Packing {
  std::vector<std::array<double, 3>> position;
  std::vector<double> radius;
  std::vector<std::pair<uint32_t, uint32_t>> ppContacts;  // particle indices
  std::vector<std::pair<uint32_t, uint32_t>> pgContacts;  // (particle index, grain index)
  // Normal overlap of each contact (m, negative across a gap), parallel to ppContacts and
  // pgContacts; empty means every contact touches (overlap >= 0).
  std::vector<double> ppOverlap, pgOverlap;
  std::vector<std::array<double, 3>> grainCentre;
  std::vector<double> grainRadius;
  // Per particle, the normal approach speed when it first touched another body (m/s; -1:
  // not yet), where the snapshot has /impact_speed; empty otherwise.
  std::vector<double> impactSpeed;
};

/// What counts as a contact in the coordination number, histograms and pm share.
enum class ContactDefinition { Interacting, Touching };
/// The names in a case (output.contact_definition) and in summary.json.
const char* contactDefinitionName(ContactDefinition d);
/// One sentence defining `d`, written into summary.json next to the choice.
const char* contactDefinitionText(ContactDefinition d);

struct DepositOptions {
  ContactDefinition contacts = ContactDefinition::Interacting;
  double voxel = 0;      // voxel edge for the geometric porosity (0: diameter / 25)
  double regionPad = 0;  // added to the half-side of each particle's cube
};

struct DepositStats {
  size_t particles = 0, deposited = 0;
  std::vector<uint8_t> isDeposited;
  std::vector<int> coordinationPP, coordinationAll;
  double meanCoordinationPP = 0, meanCoordinationAll = 0;
  std::vector<size_t> histogramAll;  // deposited particles with 0, 1, 2, ... contacts (incl. grains)
  std::vector<size_t> histogramPP;   // same, particle-particle only
  size_t contactsPP = 0, contactsPG = 0;  // among deposited particles
  double pmContactShare = 0;
  double porosityEq17 = 0, porosityYang = 0, porosityEq17PP = 0, porosityYangPP = 0;
  double porosityGeometric = 0;
  // Morphology (see the header).
  double heightMean = 0, heightP95 = 0;
  double upstreamShare = 0;
  double depthMean = 0;
  int depthMax = 0;
  double fabricAnisotropy = 0, fabricAxisZ = 0;
};

double porosityEq17(double q);
double porosityYang(double q);
DepositStats analyseDeposit(const Packing& p, const DepositOptions& o);

/// A snapshot that lacks what the analysis needs (protocol/SCHEMA.md); names the datasets.
class MissingSnapshotData : public std::runtime_error {
 public:
  MissingSnapshotData(const std::string& what, bool contactNetworkOnly)
      : std::runtime_error(what), contactNetworkOnly_(contactNetworkOnly) {}
  /// True when only the contact network and statics are missing (/contacts/*, /statics/*):
  /// what a DEM service without the 'contacts' capability writes.
  bool contactNetworkOnly() const { return contactNetworkOnly_; }

 private:
  bool contactNetworkOnly_;
};

/// Reads a particle snapshot written to the data schema (protocol/DataSchema.hpp:
/// positions, radii, the contact network, statics) into a packing. Particle-wall plane
/// contacts are not grain contacts and are skipped (SCHEMA.md "deposited"). The contacts'
/// overlaps are read when the snapshot has /contacts/overlap (left empty otherwise). Throws
/// MissingSnapshotData listing every dataset of schema::particles::kForDeposit it lacks.
Packing readParticleSnapshot(const std::string& file);

}  // namespace cfddem::orch
