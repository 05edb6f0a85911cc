#pragma once
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

/// Di Felice (1994): F = 1/8 C_D rho pi d^2 eps^2 |u-v| (u-v) eps^-chi,
/// C_D = (0.63 + 4.8/sqrt(Re))^2, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
/// Re = rho eps d |u-v| / mu. No parameters.
double diFelice(const Params& p, double eps, double slip);

}  // namespace cfddem::fluid::drag
