#pragma once
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

/// Gidaspow (1994): Ergun for eps < s, Wen & Yu above; the volumetric exchange
/// coefficient K converted per particle, beta = K V_p / (1 - eps).
/// Ergun: K = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u-v| / d.
/// Wen-Yu: K = 3/4 C_D eps (1-eps) rho |u-v| eps^-2.65 / d, C_D = 24/(eps Re)(1 + a
/// (eps Re)^b) (0.44 above eps Re = 1000), Re = rho d |u-v| / mu.
/// Parameters: k[0] = s (switch, 0.8), k[1] = a (Wen-Yu coefficient, 0.15),
/// k[2] = b (Wen-Yu exponent, 0.687).
double gidaspow(const Params& p, double eps, double slip);

}  // namespace cfddem::fluid::drag
