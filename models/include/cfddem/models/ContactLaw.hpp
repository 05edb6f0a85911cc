#pragma once
// The contact law as a composition of sub-models, one per slot (normal, damping,
// tangential, rolling), each picked by keyword from the registry (ContactRegistry.hpp,
// style.md lessons 3-4). Each sub-model's formula is an inline pure function in
// models/contact/; evaluate() only composes them, one switch per slot. The normal model's
// load measure of each limit (rolling_load, sliding_load) feeds it explicitly (docs/physics.md §1).
//
// Per-contact state (history) lives in ContactHistory, kept by the neighbour list keyed by
// the particle pair; material-pair constants live in PairParams (style.md lesson 6).
#include <string>

#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/ContactRegistry.hpp"
#include "cfddem/models/ContactTypes.hpp"
#include "cfddem/models/Vec3.hpp"
#include "cfddem/models/contact/DampingHertzMindlin.hpp"
#include "cfddem/models/contact/LoadMeasure.hpp"
#include "cfddem/models/contact/LubricationReynolds.hpp"
#include "cfddem/models/contact/NormalHertz.hpp"
#include "cfddem/models/contact/NormalJkr.hpp"
#include "cfddem/models/contact/RollingCdt.hpp"
#include "cfddem/models/contact/RollingCdtRelative.hpp"
#include "cfddem/models/contact/RollingEpsd.hpp"
#include "cfddem/models/contact/RollingEpsd2.hpp"
#include "cfddem/models/contact/TangentialMindlin.hpp"

namespace cfddem::dem {

/// Output of one contact evaluation, as seen from particle i.
struct ContactResult {
  Vec3 force;      // on i (on j: minus this)
  Vec3 torqueI;    // contact torques (tangential + rolling spring/relative)
  Vec3 torqueJ;
  double rollI = 0, rollJ = 0;  // CDT per-body rolling resistance magnitudes (N m)
  double rollLimit = 0;         // cdt_relative: limit mu_r F_load R* (N m), applied after the kick
  Vec3 normal;                  // unit normal from i to j (for cdt_relative's tangent plane)
  double overlap = 0;
  double approach = 0;          // normal relative velocity of the contact points (> 0 approaching)
};

class ContactLaw {
 public:
  NormalKind normal = NormalKind::None;
  DampingKind damping = DampingKind::None;
  TangentialKind tangential = TangentialKind::None;
  RollingKind rolling = RollingKind::None;
  RollingAdhesionKind rollingAdhesion = RollingAdhesionKind::None;
  LubricationKind lubrication = LubricationKind::None;
  // The law's parameters (dem.contact, set before makePair).
  double restThreshold = 0;                // |w| below which a CDT-rolling body is brought to rest
  double criticalRollingDisplacement = 0;  // xi_crit of rolling_adhesion (m)
  double lubricationMinGap = 0, lubricationMaxGap = 0;  // h_min, h_max of lubrication (m)
  double lubricationViscosity = 0;         // the fluid's, mu (Pa s)
  // The named options: init() sets the registry's defaults (contactOptions()), setOptions
  // the Configure message's values.
  LoadMeasure rollingLoad = LoadMeasure::Net;         // F_load of the rolling limit
  LoadMeasure slidingLoad = LoadMeasure::Repulsive;   // F_load of the Coulomb cap
  JkrVariant jkrVariant = JkrVariant::Edem;

  /// Builds the law from the four keys through the registry; throws std::invalid_argument
  /// for unknown keys or a combination that does not work (combinationProblems: a slot
  /// needed but 'none', a history larger than its slot's ContactHistory field).
  void init(const std::string& normalKey, const std::string& dampingKey, const std::string& tangentialKey,
            const std::string& rollingKey, const std::string& rollingAdhesionKey = "none",
            const std::string& lubricationKey = "none");
  /// The named options by their registry keys (contactOptions()); throws
  /// std::invalid_argument naming the option and the allowed values.
  void setOptions(const std::string& rollingLoadKey, const std::string& slidingLoadKey, const std::string& jkrVariantKey);
  std::string describe() const { return choice_.rows[0] ? choice_.describe() : std::string("uninitialised"); }
  /// The chosen registry rows.
  const ContactChoice& choice() const { return choice_; }
  /// The normal model produces tension (registry row).
  bool cohesive() const { return choice_.rows[0] && choice_.normal().cohesive; }

  /// Pair constants with the mixing rules of docs/physics.md §1. `Rj <= 0` and `mj <= 0` mean a
  /// plane / fixed partner. The reach includes the break overlap when the normal model
  /// acts beyond contact (registry row).
  PairParams makePair(const MaterialProps& mi, double Ri, const MaterialProps& mj, double Rj, bool fixedPartner,
                      const InteractionProps& ip) const;

  /// Evaluates one contact. `r` is x_j - x_i (minimum image), `vij` = v_i - v_j,
  /// `wi`, `wj` the angular velocities (zero for fixed partners). Updates `h`; returns
  /// false when the pair is not in contact (h is reset then).
  [[gnu::always_inline]] inline bool evaluate(const PairParams& p, const Vec3& r, double dist, const Vec3& vij,
                                              const Vec3& wi, const Vec3& wj, double dt, ContactHistory& h,
                                              ContactResult& out) const;

 private:
  ContactChoice choice_;
};

// ---------------------------------------------------------------- implementation

inline bool ContactLaw::evaluate(const PairParams& p, const Vec3& r, double dist, const Vec3& vij, const Vec3& wi,
                                 const Vec3& wj, double dt, ContactHistory& h, ContactResult& out) const {
  const double delta = p.Ri + p.Rj - dist;  // Rj = 0 for a plane: dist is the distance to it
  // ---- normal slot: elastic force fe and u = sqrt(a), a the contact radius
  double u = 0, fe = 0;
  bool touching = false;
  switch (normal) {
    case NormalKind::None: break;
    case NormalKind::Hertz: touching = contact::hertzNormal(p, delta, u, fe); break;
    case NormalKind::Jkr: touching = contact::jkrNormal(p, delta, h, u, fe); break;
  }
  if (!touching) {
    h = ContactHistory{};
    return false;
  }
  h.alive = 1.0;
  h.sqrtRadius = u;
  const double a = u * u;
  const Vec3 n = (1.0 / dist) * r;  // unit vector from i to j
  // Distances from the centres to the contact point, split in proportion to the radii.
  const double di = p.Rj > 0 ? dist * p.Ri / (p.Ri + p.Rj) : dist;
  const double dj = p.Rj > 0 ? dist - di : 0.0;
  // Relative velocity of the material points at the contact: (v_i - v_j) + (di w_i + dj w_j) x n.
  const Vec3 vrel = vij + cross(di * wi + dj * wj, n);
  const double vn = dot(vrel, n);  // > 0 when approaching
  double fn = fe;
  // ---- damping slot
  const bool damped = damping == DampingKind::HertzMindlin;
  if (damped) fn += contact::hertzMindlinNormalDamping(p, u, vn);
  // The loads of the two limits, each by its named measure (docs/physics.md §1).
  const double slideLoad = contact::contactLoad(slidingLoad, p, fe, fn, a);
  const double rollLoad = contact::contactLoad(rollingLoad, p, fe, fn, a);
  Vec3 force = (-fn) * n;
  Vec3 ti{}, tj{};
  // ---- tangential slot
  if (tangential == TangentialKind::Mindlin) {
    const Vec3 vt = vrel - vn * n;
    const Vec3 ft = contact::mindlinTangential(p, n, vt, delta, dt, slideLoad, damped, h.tangential);
    force += ft;
    ti += cross(di * n, ft);
    tj += cross(dj * n, ft);
  }
  // ---- rolling slot
  out.rollI = out.rollJ = out.rollLimit = 0;
  switch (rolling) {
    case RollingKind::None:
      break;
    case RollingKind::Cdt:
      // Magnitudes only: the integrator applies them against each body's spin; the adhesive
      // contact's own resistance (rolling_adhesion, 0 without) adds to each.
      out.rollI = contact::cdtRollingResistance(p, rollLoad, di) + p.rollAdhesion;
      out.rollJ = contact::cdtRollingResistance(p, rollLoad, dj) + p.rollAdhesion;
      break;
    case RollingKind::CdtRelative:
      // The limit only: the integrator applies it against the pair's relative spin.
      out.rollLimit = contact::cdtRelativeLimit(p, rollLoad) + p.rollAdhesion;
      out.normal = n;
      break;
    case RollingKind::Epsd:
    case RollingKind::Epsd2: {
      const Vec3 wr = relativeRollingSpin(wi, wj, n);
      const double kr =
          rolling == RollingKind::Epsd ? contact::epsdRollingStiffness(p, a) : contact::epsd2RollingStiffness(p, delta);
      bool plastic = false;
      const Vec3 m = contact::epsdSpringTorque(h.rolling, n, wr, kr, dt, p.muR * p.Rs * rollLoad + p.rollAdhesion, plastic);
      h.rolling = m;
      Vec3 total = m;
      if (rolling == RollingKind::Epsd && !plastic) total -= contact::epsdDamperCoefficient(p, di, dj, kr) * wr;
      ti += total;
      tj -= total;
      break;
    }
  }
  out.force = force;
  out.torqueI = ti;
  out.torqueJ = tj;
  out.overlap = delta;
  out.approach = vn;
  return true;
}

}  // namespace cfddem::dem
