#pragma once
// The data the contact sub-models work on: per-contact state (ContactHistory, kept by the
// neighbour list keyed by the particle pair) apart from the constants of a material pair
// (PairParams), style.md lesson 6. No particle system here.
#include <cmath>

#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

/// Per-contact state, 8 doubles (one cache line): the law's alive flag, then one field per
/// slot that keeps state. historyCapacity() states how many doubles each slot may use;
/// ContactLaw::init() checks every chosen sub-model's historySize against it.
struct ContactHistory {
  double alive = 0;
  Vec3 tangential;        // tangential slot: the Mindlin spring (3)
  Vec3 rolling;           // rolling slot: the epsd spring torque (3)
  double sqrtRadius = 0;  // normal slot: sqrt of the contact radius (JKR Newton warm start) (1)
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
  double deltaForm = 0;      // overlap from which a new contact forms (0; edem JKR: delta_c < 0)
  double Ii = 0, Ij = 0;     // moments of inertia (Ij = 0: fixed partner)
  double mi = 0, mj = 0;     // masses (mj = 0: fixed partner)
  double reach = 0;          // largest centre distance at which the pair's contact acts
  double rollAdhesion = 0;   // the adhesive contact's rolling resistance 2 F_pulloff xi_crit (N m; 0 without)
  double lubCoeff = 0;       // squeeze film 6 pi mu R*^2 (N s; 0 without lubrication)
  double lubMinGap = 0, lubMaxGap = 0;  // h_min, h_max (m)
  double lubReach = 0;       // largest centre distance of the film force, Ri + Rj + h_max (0 without)
  // Derived constants of the hot loop (set by ContactLaw::makePair).
  double jkrC = 0;           // 2 R* sqrt(pi gamma / E*): u^4 - c u - R* delta = 0, u = sqrt(a)
  double fourEOver3R = 0;    // 4 E* / (3 R*)
  double fourSqrtPiGammaE = 0;  // 4 sqrt(pi gamma E*)
  double etaNPerU = 0;       // eta_n = etaNPerU sqrt(a): -2 sqrt(5/6) beta sqrt(2 E* m*)
  double etaTPerQ = 0;       // eta_t = etaTPerQ (R* delta)^(1/4): -2 sqrt(5/6) beta sqrt(8 G* m*)
};

struct MaterialProps {
  double density = 0, G = 0, nu = 0;
  double E() const { return kernels::youngsModulus(G, nu); }
};

struct InteractionProps {
  double restitution = 0, slidingFriction = 0, rollingFriction = 0, surfaceEnergy = 0, rollingDamping = 0;
};

/// Rotates a history vector into the current tangent plane (docs/physics.md §1): removes the
/// normal component and restores the length.
inline Vec3 projectKeepingLength(const Vec3& v, const Vec3& n) {
  const double len2 = norm2(v);
  if (len2 == 0.0) return v;
  Vec3 t = v - dot(v, n) * n;
  const double t2 = norm2(t);
  if (t2 == 0.0) return Vec3{};
  return std::sqrt(len2 / t2) * t;
}

/// The relative rolling spin: (w_i - w_j) in the tangent plane of normal n.
inline Vec3 relativeRollingSpin(const Vec3& wi, const Vec3& wj, const Vec3& n) {
  const Vec3 w = wi - wj;
  return w - dot(w, n) * n;
}

}  // namespace cfddem::dem
