#pragma once
// Contact formulas as pure functions (style.md lesson 5), unit-tested against closed forms
// with no particle system around them. Symbols as in docs/physics.md §1: overlap
// delta (> 0 in compression), effective modulus E*, radius R*, shear modulus G*, mass m*,
// surface energy gamma; forces positive when repulsive.
#include <cmath>

namespace cfddem::dem::kernels {

/// Young's modulus from shear modulus and Poisson ratio: E = 2 G (1 + nu).
inline double youngsModulus(double G, double nu) { return 2.0 * G * (1.0 + nu); }

/// 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j (docs/physics.md §1).
inline double effectiveModulus(double Ei, double nui, double Ej, double nuj) {
  return 1.0 / ((1.0 - nui * nui) / Ei + (1.0 - nuj * nuj) / Ej);
}

/// 1/G* = 2(2 - nu_i)(1 + nu_i)/E_i + 2(2 - nu_j)(1 + nu_j)/E_j (docs/physics.md §1).
inline double effectiveShearModulus(double Ei, double nui, double Ej, double nuj) {
  return 1.0 / (2.0 * (2.0 - nui) * (1.0 + nui) / Ei + 2.0 * (2.0 - nuj) * (1.0 + nuj) / Ej);
}

/// 1/R* = 1/R_i + 1/R_j; pass Rj <= 0 for a plane (1/R_j = 0).
inline double effectiveRadius(double Ri, double Rj) { return Rj > 0 ? Ri * Rj / (Ri + Rj) : Ri; }
/// 1/m* = 1/m_i + 1/m_j; pass mj <= 0 for a fixed partner of infinite mass.
inline double effectiveMass(double mi, double mj) { return mj > 0 ? mi * mj / (mi + mj) : mi; }

/// Hertz elastic force F = 4/3 E* sqrt(R*) delta^(3/2) (docs/physics.md §1).
inline double hertzForce(double delta, double Es, double Rs) {
  return delta > 0 ? 4.0 / 3.0 * Es * std::sqrt(Rs) * delta * std::sqrt(delta) : 0.0;
}

/// Damping ratio from restitution: beta = ln e / sqrt(ln^2 e + pi^2) (docs/physics.md §1); <= 0.
inline double dampingRatio(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

/// Normal damping coefficient: F_nd = -eta v_n with eta = -2 sqrt(5/6) beta sqrt(S_n m*),
/// S_n = 2 E* a (docs/physics.md §1, Hertz-Mindlin). Returns eta >= 0.
inline double normalDampingCoefficient(double beta, double Es, double a, double ms) {
  return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * Es * a * ms);
}

/// Tangential stiffness S_t = 8 G* sqrt(R* delta_+) (docs/physics.md §1, Mindlin no-slip).
inline double tangentialStiffness(double Gs, double Rs, double delta) {
  return delta > 0 ? 8.0 * Gs * std::sqrt(Rs * delta) : 0.0;
}

// ------------------------------------------------------------------ JKR
// Convention (docs/physics.md §1, the study's eq. 6): gamma is the surface energy of the pair;
// delta(a) = a^2/R* - 2 sqrt(pi gamma a / E*),
// F(a)     = 4 E* a^3/(3 R*) - 4 sqrt(pi gamma E*) a^(3/2).
// With this law the largest tension (pull-off under force control) is 3 pi gamma R*
// (documentation that quotes 1.5 pi gamma R* calls gamma the work of adhesion, 2x ours).

/// Overlap from contact radius (the forward relation).
inline double jkrOverlap(double a, double Es, double Rs, double gamma) {
  return a * a / Rs - 2.0 * std::sqrt(M_PI * gamma * a / Es);
}

/// JKR force from contact radius, positive = repulsive.
inline double jkrForce(double a, double Es, double Rs, double gamma) {
  return 4.0 * Es * a * a * a / (3.0 * Rs) - 4.0 * std::sqrt(M_PI * gamma * Es) * a * std::sqrt(a);
}

/// Magnitude of the largest tension of the law: 3 pi gamma R*.
inline double jkrPulloffForce(double Rs, double gamma) { return 3.0 * M_PI * gamma * Rs; }

/// Contact radius where d(delta)/da = 0: a_c = (pi gamma R*^2 / (4 E*))^(1/3).
inline double jkrCriticalRadius(double Es, double Rs, double gamma) {
  return std::cbrt(M_PI * gamma * Rs * Rs / (4.0 * Es));
}

/// The displacement-controlled instability: delta_c = -3 a_c^2 / R* (< 0), where the neck
/// breaks, a and F drop to zero.
inline double jkrCriticalOverlap(double Es, double Rs, double gamma) {
  const double ac = jkrCriticalRadius(Es, Rs, gamma);
  return -3.0 * ac * ac / Rs;
}

/// EDEM's critical contact radius a_c = [9 pi gamma R*^2 / (2 E*) (3/4 - 1/sqrt 2)]^(1/3)
/// (EDEM 2020 Hertz-Mindlin with JKR; docs/physics.md §1). It lies on the unstable branch
/// (a_c < the turning point (pi gamma R*^2/(4 E*))^(1/3)), where F(a_c) = -1.5 pi gamma R*.
inline double jkrEdemCriticalRadius(double Es, double Rs, double gamma) {
  return std::cbrt(9.0 * M_PI * gamma * Rs * Rs / (2.0 * Es) * (0.75 - 1.0 / std::sqrt(2.0)));
}

/// EDEM's largest gap with a non-zero force: delta_c = a_c^2/R* - sqrt(4 pi gamma a_c / E*)
/// (< 0; docs/physics.md §1), just above the hysteretic break overlap -3 a_t^2/R*.
inline double jkrEdemCriticalOverlap(double Es, double Rs, double gamma) {
  const double ac = jkrEdemCriticalRadius(Es, Rs, gamma);
  return ac * ac / Rs - std::sqrt(4.0 * M_PI * gamma * ac / Es);
}

/// Contact radius on the stable branch (a >= a_c) for overlap delta >= delta_c, in closed
/// form: with u = sqrt(a) the relation is the quartic u^4 - c u - R* delta = 0,
/// c = 2 R* sqrt(pi gamma / E*); Ferrari's resolvent y^3 + R* delta y - c^2/8 = 0 is solved
/// by Cardano (trigonometric form for three real roots) and polished by Newton, then the
/// largest root u = (sqrt(2y) + sqrt(2c/sqrt(2y) - 2y)) / 2 is polished once more.
/// Returns a negative value when delta < delta_c (no contact possible). gamma = 0 gives
/// the Hertz radius sqrt(R* delta).
double jkrContactRadius(double delta, double Es, double Rs, double gamma);

// ------------------------------------------------------------------ time scales

/// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (docs/physics.md §5).
inline double rayleighTimeStep(double R, double rho, double G, double nu) {
  return M_PI * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

/// Duration of an elastic Hertz impact: 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985, 11.2).
inline double hertzContactTime(double ms, double Rs, double Es, double v) {
  return 2.868 * std::pow(ms * ms / (Rs * Es * Es * v), 0.2);
}

}  // namespace cfddem::dem::kernels
