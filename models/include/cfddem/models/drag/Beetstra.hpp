#pragma once
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

/// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53, 489-501, from lattice-Boltzmann
/// simulations of random arrays of monodisperse spheres. With phi = 1 - eps and the
/// superficial-slip Reynolds number Re = rho eps d |u-v| / mu, the normalised drag
///   F = F_d / (3 pi mu d eps |u-v|)
///     = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
///       + 0.413 Re / (24 eps^2) [1/eps + 3 phi eps + 8.4 Re^-0.343] / [1 + 10^(3 phi) Re^-(1 + 4 phi)/2],
/// so beta = F_d / |u-v| = 3 pi mu d eps F. No parameters.
double beetstra(const Params& p, double eps, double slip);

}  // namespace cfddem::fluid::drag
