#pragma once
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

/// Schiller & Naumann (1933), the study's eqs. 10-11: F = 1/2 C_D rho A |u-v| (u-v),
/// A = pi d^2/4, Re = rho eps d |u-v| / mu, C_D = 24/Re (1 + a Re^b) for Re <= 1000,
/// 0.44 above. Parameters: k[0] = a (coefficient, 0.15), k[1] = b (exponent, 0.687).
double schillerNaumann(const Params& p, double eps, double slip);

}  // namespace cfddem::fluid::drag
