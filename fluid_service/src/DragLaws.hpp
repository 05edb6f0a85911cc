#pragma once
// Drag laws as pure functions (spec/physics.md 2). Each returns the per-particle drag
// coefficient beta_i (kg/s): F_d = beta_i (u - v). eps is the fluid volume fraction at the
// particle, slip = |u - v|.
#include <string>

namespace cfddem::fluid::drag {

struct Params {
  double rho = 0, mu = 0, d = 0;
  double schillerCoefficient = 0.15, schillerExponent = 0.687;
  double gidaspowSwitch = 0.8;
};

/// Stokes: beta = 3 pi mu d.
double stokes(const Params& p, double eps, double slip);
/// Schiller-Naumann (the study's eqs. 10-11): F = 1/2 C_D rho A |u-v| (u-v), A = pi d^2/4,
/// Re = rho eps d |u-v| / mu, C_D = 24/Re (1 + 0.15 Re^0.687) for Re <= 1000, 0.44 above.
double schillerNaumann(const Params& p, double eps, double slip);
/// Gidaspow (1994): Ergun for eps < 0.8, Wen & Yu above; the volumetric exchange
/// coefficient K converted per particle, beta = K V_p / (1 - eps).
/// Ergun: K = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u-v| / d.
/// Wen-Yu: K = 3/4 C_D eps (1-eps) rho |u-v| eps^-2.65 / d, C_D = 24/(eps Re)(1 + 0.15
/// (eps Re)^0.687) (0.44 above eps Re = 1000), Re = rho d |u-v| / mu.
double gidaspow(const Params& p, double eps, double slip);
/// Di Felice (1994): F = 1/8 C_D rho pi d^2 eps^2 |u-v| (u-v) eps^-chi,
/// C_D = (0.63 + 4.8/sqrt(Re))^2, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
/// Re = rho eps d |u-v| / mu.
double diFelice(const Params& p, double eps, double slip);

using Law = double (*)(const Params&, double, double);
/// Law by config key: stokes | schiller_naumann | gidaspow | di_felice.
Law byName(const std::string& name);

}  // namespace cfddem::fluid::drag
