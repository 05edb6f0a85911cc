#pragma once
// The fluid's action on a particle over one coupling window and its integration in the DEM
// sub-steps (docs/physics.md §2): drag beta (u - v) with beta and u held for the window,
// integrated exactly or by implicit Euler so that a relaxation time m / beta far below the
// DEM step stays stable, beside the other fluid forces of model A. Both DEM engines kick
// their particles with these functions.
#include <cmath>

#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

enum class DragIntegration { Exponential, Implicit };

/// What the fluid sample of a window gives one particle.
struct FluidAction {
  double beta = 0;  // drag coefficient (kg/s): F_d = beta (u - v)
  Vec3 u;           // fluid velocity at the particle
  Vec3 force;       // the other fluid forces (model A), held for the window
};

/// Model A's particle force beside the drag: -V_p grad p + V_p div tau (docs/physics.md §2;
/// Zhou et al. 2010, JFM 661, model A); divTau zero when the fluid sends none.
inline Vec3 modelAForce(double volume, const Vec3& gradP, const Vec3& divTau) { return (-volume) * (gradP - divTau); }

/// The velocity after a kick of length h of m dv/dt = F + beta (u - v), with F, u and beta
/// held (docs/physics.md §2): the exact solution
///   v' = v + (1 - e^-z)(u - v) + h/m phi(z) F,  z = beta h / m,  phi = (1 - e^-z) / z,
/// or implicit Euler v' = (v + h/m (F + beta u)) / (1 + h beta / m). Both tend to u + F / beta
/// however short m / beta is against h. beta = 0: v + h/m F.
inline Vec3 dragKick(DragIntegration mode, const Vec3& v, const Vec3& F, const Vec3& u, double beta, double m, double h);

/// The same for beta > 0 (the caller has checked it).
inline Vec3 dragRelaxation(DragIntegration mode, const Vec3& v, const Vec3& F, const Vec3& u, double beta, double m,
                           double h) {
  if (mode == DragIntegration::Exponential) {
    const double z = beta * h / m;
    const double e1 = -std::expm1(-z);
    const double phi = z > 1e-12 ? e1 / z : 1.0 - 0.5 * z;
    return v + e1 * (u - v) + (h / m * phi) * F;
  }
  return (1.0 / (1.0 + h * beta / m)) * (v + (h / m) * (F + beta * u));
}

inline Vec3 dragKick(DragIntegration mode, const Vec3& v, const Vec3& F, const Vec3& u, double beta, double m, double h) {
  return beta > 0 ? dragRelaxation(mode, v, F, u, beta, m, h) : v + (h / m) * F;
}

/// The drag impulse of that kick: the momentum change less what the other forces gave.
inline Vec3 dragImpulse(const Vec3& vBefore, const Vec3& vAfter, const Vec3& F, double m, double h) {
  return m * (vAfter - vBefore) - h * F;
}

}  // namespace cfddem::dem
