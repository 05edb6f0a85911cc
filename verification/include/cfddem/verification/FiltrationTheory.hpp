#pragma once
// Filtration theory for the capture checks of issue 15: pure formulas, no solver.
//
// Cell models of a bed of spheres of solid fraction alpha: the sphere (radius a) sits in a
// concentric fluid shell of radius b = a alpha^{-1/3}; Stokes flow with the axisymmetric
// stream function psi = (U a^2 / 2) sin^2(theta) f(r/a), f(r) = K1/r + K2 r + K3 r^2 + K4 r^4,
// no slip at r = 1 (f = f' = 0) and at r = b/a the radial velocity of the uniform flow
// (f = (b/a)^2) plus
//   Happel (1958, AIChE J. 4, 197): zero shear stress, r^2 f'' - 2 r f' + 2 f = 0;
//   Kuwabara (1959, J. Phys. Soc. Japan 14, 527): zero vorticity, -2 K2 / r + 10 K4 r = 0.
// The Happel constants are the closed form K1 = 1/w, K2 = -(3 + 2p^5)/w, K3 = (2 + 3p^5)/w,
// K4 = -p^5/w with p = alpha^{1/3}, w = 2 - 3p + 3p^5 - 2p^6 (Tien & Ramarao, Granular
// Filtration of Aerosols and Hydrosols, 2nd ed. 2007, ch. 3).
//
// Interception (non-inertial point particles of radius a_p = R a captured when their centre
// passes within a + a_p of the centre): the flux through the ring r <= 1 + R at theta = 90
// deg over the flux through the collector's projected area, eta_I = f(1 + R) (exact for the
// model's flow); to lowest order eta_I = (f''(1)/2) R^2, for Happel 1.5 A_s R^2 with
// A_s = 2 (1 - p^5) / w (Rajagopalan & Tien 1976, AIChE J. 22, 523, the interception term
// without the London group).
//
// Inertial impaction of point particles on an isolated sphere, St = tau U / a on the
// collector RADIUS a (tau = rho_p d_p^2 / (18 mu); Langmuir & Blodgett's K, 1946):
//   potential flow (Re -> infinity), Langmuir's fit eta = (St / (St + 1/2))^2, i.e.
//     (St_D / (St_D + 1/4))^2 with St_D = St / 2 on the collector diameter (Langmuir 1948,
//     J. Meteorol. 5, 175); tests check it against trajectories in the potential flow
//     (no capture below St = 1/12; 0.45 at St = 1);
//   intermediate Re, Slinn's impaction term (Slinn 1983, "Precipitation scavenging", ch. 11
//     of Atmospheric Sciences and Power Production, US DOE; Seinfeld & Pandis 2006, eqs.
//     20.53-20.54): eta = ((St - S*) / (St - S* + 2/3))^{3/2} for St > S*, else 0, with
//     S* = (1.2 + ln(1 + Re) / 12) / (1 + ln(1 + Re)) and Re = rho U a / mu on the RADIUS;
//     a fit to drop-collector data and numerical results (Beard & Grover 1974, Wang &
//     Pruppacher 1977) for Re from about 1 to a few hundred; without its atmospheric
//     (rho_w / rho_p)^{1/2} factor.
// (A previous version quoted (St/(St + 1/4))^2 in this St, which is the diameter-based form,
// and Landahl & Herrmann's fit, which is for cylinders at Re = 10; both were wrong here.)
#include <array>

namespace cfddem::fluid::theory {

enum class CellModel { Happel, Kuwabara };

/// K1..K4 of the cell model's stream function for solid fraction alpha in (0, 1).
std::array<double, 4> cellStreamFunction(CellModel m, double alpha);
/// f(r) of the stream function, r = distance / grain radius.
double cellF(const std::array<double, 4>& K, double r);
/// Happel's A_s = 2 (1 - p^5) / w.
double happelAs(double alpha);
/// Single-collector interception efficiency eta_I = f(1 + R) (flux captured / U pi a^2).
double interceptionEfficiency(CellModel m, double alpha, double R);
/// Lowest order, (f''(1)/2) R^2 (Happel: 1.5 A_s R^2).
double interceptionEfficiencySmallR(CellModel m, double alpha, double R);
/// Impaction fits for an isolated sphere (see above), St = tau U / a, Re = rho U a / mu.
double impactionPotentialFlow(double St);
double impactionSlinn(double St, double reynoldsOnRadius);

}  // namespace cfddem::fluid::theory
