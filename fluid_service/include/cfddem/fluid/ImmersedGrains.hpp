#pragma once
// The fixed grains of the fluid domain: no-slip spheres immersed in the Cartesian grid
// (FluidSolver.hpp). A point strictly inside a sphere is solid; a stencil arm from a fluid
// point towards a solid one crosses the nearest sphere surface at a fraction theta of its
// length, the Shortley-Weller wall distance theta h.
#include <array>
#include <utility>
#include <vector>

namespace cfddem::fluid {

struct Sphere {
  std::array<double, 3> c{};
  double r = 0;
};

class ImmersedGrains {
 public:
  ImmersedGrains() = default;
  explicit ImmersedGrains(std::vector<Sphere> spheres) : spheres_(std::move(spheres)) {}

  /// True when x lies strictly inside a sphere.
  bool inside(const std::array<double, 3>& x) const;
  /// Smallest t in (0, 1] where the segment a + t (b - a) enters a sphere (a outside);
  /// 1 when it enters none.
  double entryFraction(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
  const std::vector<Sphere>& spheres() const { return spheres_; }

 private:
  std::vector<Sphere> spheres_;
};

}  // namespace cfddem::fluid
