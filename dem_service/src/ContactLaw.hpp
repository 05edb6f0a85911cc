#pragma once
// The contact law as a composition of sub-models, one per slot (normal, damping,
// tangential, rolling), each picked by keyword from one registry table with a real
// `none` (style.md lessons 3-4, after LAMMPS granular). Sub-models declare what they are
// (cohesive, acting beyond contact, history size); ContactLaw::init() checks the
// combination once. The normal model's critical load feeds the friction and rolling
// limits explicitly (F_crit, physics.md 1).
//
// Per-contact state (history) lives in ContactHistory, kept by the neighbour list keyed by
// the particle pair; material-pair constants live in PairParams (style.md lesson 6).
#include <string>
#include <vector>

#include "ContactKernels.hpp"
#include "Vec3.hpp"

namespace cfddem::dem {

enum class NormalKind { None, Hertz, Jkr };
enum class DampingKind { None, HertzMindlin };
enum class TangentialKind { None, Mindlin };
enum class RollingKind { None, Cdt, CdtRelative, Epsd, Epsd2 };

/// One row of the sub-model registry.
struct SubModelInfo {
  const char* slot;
  const char* key;
  int kind;              // the enum value of its slot
  bool cohesive;         // produces tension
  bool beyondContact;    // acts at negative overlap (JKR neck)
  int historySize;       // doubles of per-contact state it needs
  const char* needs;     // slot that must not be 'none', or ""
  const char* reference; // the equation it implements
};

/// The registry: adding a model is a file pair, a row here and a case in the kernel.
const std::vector<SubModelInfo>& subModelRegistry();
/// Looks up slot/key; throws std::invalid_argument listing the known keys.
const SubModelInfo& findSubModel(const std::string& slot, const std::string& key);

/// Per-contact state, 8 doubles (one cache line): alive flag, tangential spring (3),
/// rolling spring torque (3), sqrt of the contact radius (JKR Newton warm start).
struct ContactHistory {
  double alive = 0;
  Vec3 tangential;
  Vec3 rolling;
  double sqrtRadius = 0;
  double radius() const { return sqrtRadius * sqrtRadius; }
};
static_assert(sizeof(ContactHistory) == 8 * sizeof(double));

/// Constants of one material pair with its radii (particle i against partner j).
struct PairParams {
  double Es = 0, Gs = 0, Rs = 0, ms = 0;
  double Ri = 0, Rj = 0;     // Rj = 0 for a plane
  double beta = 0;           // damping ratio from restitution (<= 0)
  double muS = 0, muR = 0;   // sliding and rolling friction
  double gamma = 0;          // surface energy (JKR)
  double rollDamping = 0;    // epsd viscous damping ratio
  double pulloff = 0;        // |largest tension| of the normal law (0 for Hertz)
  double deltaBreak = 0;     // overlap below which an alive contact breaks (<= 0)
  double Ii = 0, Ij = 0;     // moments of inertia (Ij = 0: fixed partner)
  double mi = 0, mj = 0;     // masses (mj = 0: fixed partner)
  double reach = 0;          // largest centre distance at which the pair interacts
  // Derived constants of the hot loop (set by ContactLaw::makePair).
  double jkrC = 0;           // 2 R* sqrt(pi gamma / E*): u^4 - c u - R* delta = 0, u = sqrt(a)
  double fourEOver3R = 0;    // 4 E* / (3 R*)
  double fourSqrtPiGammaE = 0;  // 4 sqrt(pi gamma E*)
  double etaNPerU = 0;       // eta_n = etaNPerU sqrt(a): -2 sqrt(5/6) beta sqrt(2 E* m*)
  double etaTPerQ = 0;       // eta_t = etaTPerQ (R* delta)^(1/4): -2 sqrt(5/6) beta sqrt(8 G* m*)
};

/// sqrt of the JKR contact radius for overlap delta: Newton on u^4 - c u - R* delta = 0
/// from the previous value `u0` (the contact's history), falling back to the closed form
/// of kernels::jkrContactRadius. Returns a negative value beyond delta_c.
inline double jkrSqrtRadius(const PairParams& p, double delta, double u0) {
  const double P = p.Rs * delta;
  if (u0 > 0) {
    double u = u0;
    for (int it = 0; it < 4; ++it) {
      const double u3 = u * u * u;
      const double gp = 4.0 * u3 - p.jkrC;
      if (!(gp > 0.05 * 4.0 * u3)) break;  // near the turning point: use the closed form
      const double du = (u3 * u - p.jkrC * u - P) / gp;
      u -= du;
      if (std::fabs(du) < 1e-7 * u) return u;  // quadratic convergence: error ~1e-14 u
    }
  }
  const double a = kernels::jkrContactRadius(delta, p.Es, p.Rs, p.gamma);
  return a < 0 ? -1.0 : std::sqrt(a);
}

struct MaterialProps {
  double density = 0, G = 0, nu = 0;
  double E() const { return kernels::youngsModulus(G, nu); }
};

struct InteractionProps {
  double restitution = 1, slidingFriction = 0, rollingFriction = 0, surfaceEnergy = 0, rollingDamping = 0;
};

/// Output of one contact evaluation, as seen from particle i.
struct ContactResult {
  Vec3 force;      // on i (on j: minus this)
  Vec3 torqueI;    // contact torques (tangential + rolling spring/relative)
  Vec3 torqueJ;
  double rollI = 0, rollJ = 0;  // CDT per-body rolling resistance magnitudes (N m)
  double overlap = 0;
};

class ContactLaw {
 public:
  NormalKind normal = NormalKind::Jkr;
  DampingKind damping = DampingKind::HertzMindlin;
  TangentialKind tangential = TangentialKind::Mindlin;
  RollingKind rolling = RollingKind::Cdt;
  double restThreshold = 0;  // |w| below which a CDT-rolling body is brought to rest

  /// Builds the law from the four keys; throws std::invalid_argument for unknown keys or a
  /// combination that does not work (e.g. damping without a normal model).
  void init(const std::string& normalKey, const std::string& dampingKey, const std::string& tangentialKey,
            const std::string& rollingKey);
  std::string describe() const;
  bool cohesive() const { return normal == NormalKind::Jkr; }

  /// Pair constants with the mixing rules of physics.md 1. `Rj <= 0` and `mj <= 0` mean a
  /// plane / fixed partner.
  PairParams makePair(const MaterialProps& mi, double Ri, const MaterialProps& mj, double Rj, bool fixedPartner,
                      const InteractionProps& ip) const;

  /// Evaluates one contact. `r` is x_j - x_i (minimum image), `vij` = v_i - v_j,
  /// `wi`, `wj` the angular velocities (zero for fixed partners). Updates `h`; returns
  /// false when the pair is not in contact (h is reset then).
  [[gnu::always_inline]] inline bool evaluate(const PairParams& p, const Vec3& r, double dist, const Vec3& vij,
                                              const Vec3& wi, const Vec3& wj, double dt, ContactHistory& h,
                                              ContactResult& out) const;
};

// ---------------------------------------------------------------- implementation

inline Vec3 projectKeepingLength(const Vec3& v, const Vec3& n) {
  // Rotates a history vector into the current tangent plane (physics.md 1): removes the
  // normal component and restores the length.
  const double len2 = norm2(v);
  if (len2 == 0.0) return v;
  Vec3 t = v - dot(v, n) * n;
  const double t2 = norm2(t);
  if (t2 == 0.0) return Vec3{};
  return std::sqrt(len2 / t2) * t;
}

inline bool ContactLaw::evaluate(const PairParams& p, const Vec3& r, double dist, const Vec3& vij, const Vec3& wi,
                                 const Vec3& wj, double dt, ContactHistory& h, ContactResult& out) const {
  const double delta = p.Ri + p.Rj - dist;  // Rj = 0 for a plane: dist is the distance to it
  // ---- normal slot
  double u = 0, fe = 0;  // u = sqrt(a), a the contact radius
  switch (normal) {
    case NormalKind::None:
      h = ContactHistory{};
      return false;
    case NormalKind::Hertz: {
      if (delta <= 0) {
        h = ContactHistory{};
        return false;
      }
      const double a = std::sqrt(p.Rs * delta);
      u = std::sqrt(a);
      fe = 4.0 / 3.0 * p.Es * a * delta;  // = 4/3 E* sqrt(R*) delta^(3/2), physics.md 1
      break;
    }
    case NormalKind::Jkr: {
      // Hysteresis: forms on touching, holds in tension down to delta_c (physics.md 1).
      if ((h.alive == 0.0 && delta < 0) || delta < p.deltaBreak) {
        h = ContactHistory{};
        return false;
      }
      u = p.gamma > 0 ? jkrSqrtRadius(p, delta, h.alive != 0.0 ? h.sqrtRadius : 0.0)
                      : std::sqrt(std::sqrt(p.Rs * std::max(delta, 0.0)));
      if (u < 0 || (p.gamma == 0 && delta <= 0)) {
        h = ContactHistory{};
        return false;
      }
      const double u3 = u * u * u;
      fe = p.fourEOver3R * u3 * u3 - p.fourSqrtPiGammaE * u3;  // the study's eq. 6, a = u^2
      break;
    }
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
  // F_crit: the load measured from the pull-off point (physics.md 1, as LAMMPS' JKR).
  const double fcrit = std::fabs(fe + 2.0 * p.pulloff);
  double fn = fe;
  // ---- damping slot: Hertz-Mindlin with S_n = 2 E* a (physics.md 1); never clamped.
  if (damping == DampingKind::HertzMindlin) fn += p.etaNPerU * u * vn;
  Vec3 force = (-fn) * n;
  Vec3 ti{}, tj{};
  // ---- tangential slot: Mindlin no-slip spring with Coulomb cap mu_s F_crit.
  if (tangential == TangentialKind::Mindlin) {
    const Vec3 vt = vrel - vn * n;
    Vec3 s = projectKeepingLength(h.tangential, n) + dt * vt;
    const double q2 = delta > 0 ? std::sqrt(p.Rs * delta) : 0.0;  // sqrt(R* delta+)
    const double st = 8.0 * p.Gs * q2;
    const double etat = damping == DampingKind::HertzMindlin ? p.etaTPerQ * std::sqrt(q2) : 0.0;
    Vec3 ft = (-st) * s - etat * vt;
    const double limit = p.muS * fcrit;
    const double ft2 = norm2(ft);
    if (ft2 > limit * limit) {
      ft = (limit / std::sqrt(ft2)) * ft;
      s = st > 0 ? (-1.0 / st) * (ft + etat * vt) : Vec3{};
    }
    h.tangential = s;
    force += ft;
    ti += cross(di * n, ft);
    tj += cross(dj * n, ft);
  }
  // ---- rolling slot
  out.rollI = out.rollJ = 0;
  switch (rolling) {
    case RollingKind::None:
      break;
    case RollingKind::Cdt:
      // EDEM's directional constant torque per body: M_i = -mu_r F_crit R_i w_i/|w_i|
      // (the study's eq. 16); applied by the integrator, which also keeps it from
      // reversing the rotation (no chatter at rest).
      out.rollI = p.muR * fcrit * di;
      out.rollJ = p.muR * fcrit * dj;
      break;
    case RollingKind::CdtRelative: {
      // Relative-spin variant: M = -mu_r F_crit R* w_r/|w_r|, w_r = (w_i - w_j) in the
      // tangent plane; capped at the torque that stops the relative rotation in one step.
      const Vec3 w = wi - wj;
      const Vec3 wr = w - dot(w, n) * n;
      const double wn = norm(wr);
      if (wn > 0) {
        const double Ired = p.Ij > 0 ? p.Ii * p.Ij / (p.Ii + p.Ij) : p.Ii;
        const double mag = std::min(p.muR * fcrit * p.Rs, Ired * wn / dt);
        const Vec3 m = (-mag / wn) * wr;
        ti += m;
        tj -= m;
      }
      break;
    }
    case RollingKind::Epsd:
    case RollingKind::Epsd2: {
      // Elastic-plastic spring-dashpot (Ai et al. 2011): incremental spring torque on the
      // relative rolling rotation, capped at mu_r R* F_crit; epsd adds a viscous damper,
      // epsd2 (LIGGGHTS) uses k_r = k_t R*^2 and no damper.
      const Vec3 w = wi - wj;
      const Vec3 wr = w - dot(w, n) * n;
      const double kn = 2.0 * p.Es * a;
      const double kr = rolling == RollingKind::Epsd
                            ? 2.25 * kn * p.muR * p.muR * p.Rs * p.Rs
                            : kernels::tangentialStiffness(p.Gs, p.Rs, delta) * p.Rs * p.Rs;
      Vec3 m = projectKeepingLength(h.rolling, n) - (kr * dt) * wr;
      const double limit = p.muR * p.Rs * fcrit;
      const double m2 = norm2(m);
      bool plastic = false;
      if (m2 > limit * limit) {
        m = (limit / std::sqrt(m2)) * m;
        plastic = true;
      }
      h.rolling = m;
      Vec3 total = m;
      if (rolling == RollingKind::Epsd && !plastic) {
        const double Ai = p.Ii + p.mi * di * di;
        const double Aj = p.Ij > 0 ? p.Ij + p.mj * dj * dj : 0.0;
        const double Ir = Aj > 0 ? Ai * Aj / (Ai + Aj) : Ai;
        const double cr = p.rollDamping * 2.0 * std::sqrt(Ir * kr);
        total -= cr * wr;
      }
      ti += total;
      tj -= total;
      break;
    }
  }
  out.force = force;
  out.torqueI = ti;
  out.torqueJ = tj;
  out.overlap = delta;
  return true;
}

}  // namespace cfddem::dem
