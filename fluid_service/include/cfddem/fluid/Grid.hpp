#pragma once
// Structured Cartesian grid, uniform or stretched per axis, with the boundary kind of each
// face. Cell (i,j,k) spans [x_i, x_{i+1}] x [y_j, y_{j+1}] x [z_k, z_{k+1}].
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cfddem::fluid {

enum class Face { Symmetry, Periodic, Inlet, Outlet, Wall };

struct Axis {
  std::vector<double> node;    // n + 1 face positions
  std::vector<double> centre;  // n cell centres
  std::vector<double> width;   // n cell widths
  bool periodic = false;
  int n() const { return static_cast<int>(width.size()); }
  double length() const { return node.back() - node.front(); }
  /// Distance between the centres of cells i-1 and i (wrapping for periodic axes); for
  /// i = 0 or n on a non-periodic axis, the half cell to the boundary face.
  double centreDistance(int i) const;
};

/// How cell sizes vary along an axis (the proto's StretchKind).
enum class Stretch { Uniform, Geometric, Centre };

/// Node positions for `cells` cells over [lo, hi]: uniform when ratio == 1 or kind is
/// Uniform; Geometric: sizes grow by a constant factor from lo to hi with largest/smallest =
/// ratio; Centre: smallest at the middle, growing geometrically towards both ends.
Axis makeAxis(double lo, double hi, int cells, double ratio, Stretch kind, bool periodic);

struct Grid {
  Axis ax[3];
  Face face[6] = {Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Inlet, Face::Outlet};
  int nx() const { return ax[0].n(); }
  int ny() const { return ax[1].n(); }
  int nz() const { return ax[2].n(); }
  size_t cells() const { return static_cast<size_t>(nx()) * ny() * nz(); }
  size_t cell(int i, int j, int k) const { return (static_cast<size_t>(k) * ny() + j) * nx() + i; }
  double cellVolume(int i, int j, int k) const { return ax[0].width[i] * ax[1].width[j] * ax[2].width[k]; }
  double cellVolume(size_t c) const {
    const size_t nxy = static_cast<size_t>(nx()) * ny();
    return cellVolume(static_cast<int>(c % nx()), static_cast<int>((c / nx()) % ny()), static_cast<int>(c / nxy));
  }
  std::array<double, 3> centre(int i, int j, int k) const {
    return {ax[0].centre[i], ax[1].centre[j], ax[2].centre[k]};
  }
};

}  // namespace cfddem::fluid
