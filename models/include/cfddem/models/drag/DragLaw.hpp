#pragma once
// What every drag law is (docs/physics.md §2): a pure function returning the per-particle
// drag coefficient beta_i (kg/s), F_d = beta_i (u - v), from the fluid and particle
// properties, the law's own parameters (in its registry row's order, DragRegistry.cpp),
// the fluid volume fraction eps at the particle and the slip |u - v|.
#include <array>
#include <cstddef>

namespace cfddem::fluid::drag {

/// Most parameters any registry row takes (checked by the registry's unit test).
constexpr std::size_t kMaxParameters = 4;

struct Params {
  double rho = 0, mu = 0, d = 0;          // fluid density, viscosity, particle diameter
  std::array<double, kMaxParameters> k{};  // the law's parameters, registry order
};

using Law = double (*)(const Params&, double eps, double slip);

/// Smallest particle Reynolds number the laws evaluate (the Stokes limit below it).
constexpr double kTinyRe = 1e-12;

}  // namespace cfddem::fluid::drag
