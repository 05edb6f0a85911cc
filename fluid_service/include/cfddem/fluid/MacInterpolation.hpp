#pragma once
// Trilinear interpolation of the resolved MAC velocity at a point (issue 15): each
// component on its own staggered grid (u_d at the faces normal to d, cell centres along the
// other axes), the eight surrounding unknowns of that component weighted by the trilinear
// weights. A point strictly inside a grain gets 0. An unknown of the eight that lies inside
// a grain (the solver holds 0 there) enters with a ghost value instead, so that the
// interpolated velocity vanishes at the grain surface rather than at the solid unknowns
// (which would let streamlines run into the grain with a finite flux even for R -> 0):
// the ghost-cell image method (Tseng & Ferziger 2003, J. Comput. Phys. 192, 593) for a
// Dirichlet zero, g = -(delta / L) u(x_s + L n), delta the unknown's depth below the
// surface, x_s the nearest surface point, n the outward normal, L = max(delta, 2 h) so that
// the image point's own eight unknowns are all outside the grain (h the largest cell width
// there), u there the plain trilinear value: linear through zero at the surface. Beyond the outermost unknowns of a non-periodic axis (the half cell
// next to a symmetry, wall, inlet or outlet face for the tangential components) the value
// of the outermost unknown is used (zero normal gradient, the symmetry plane's condition);
// periodic axes wrap. Pure read-out of a velocity field: nothing is changed.
#include <array>
#include <vector>

#include "cfddem/fluid/Grid.hpp"
#include "cfddem/fluid/ImmersedGrains.hpp"

namespace cfddem::fluid {

class MacInterpolation {
 public:
  /// u[d] is component d's unknown array with the shape shape[d] (FluidSolver::velocity,
  /// componentShape); the referenced data must outlive this object.
  MacInterpolation(const Grid& grid, const ImmersedGrains& grains, std::array<const std::vector<double>*, 3> u,
                   std::array<std::array<int, 3>, 3> shape);
  std::array<double, 3> velocity(const std::array<double, 3>& x) const;
  /// Component d only.
  double component(int d, const std::array<double, 3>& x) const;

 private:
  struct Bracket {
    int i0 = 0, i1 = 0;
    double t = 0;  // weight of i1
  };
  Bracket bracket(int d, int a, double x) const;
  /// Plain trilinear value of component d (unknowns inside grains as stored, 0).
  double plain(int d, const std::array<double, 3>& x) const;
  /// Ghost value of component d's unknown at y, inside grain g.
  double ghost(int d, const std::array<double, 3>& y, const Sphere& g) const;
  double hmax_ = 0;

  const Grid& grid_;
  const ImmersedGrains& grains_;
  std::array<const std::vector<double>*, 3> u_;
  std::array<std::array<int, 3>, 3> shape_;
};

}  // namespace cfddem::fluid
