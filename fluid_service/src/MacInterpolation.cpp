#include "cfddem/fluid/MacInterpolation.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid {

MacInterpolation::MacInterpolation(const Grid& grid, const ImmersedGrains& grains,
                                   std::array<const std::vector<double>*, 3> u, std::array<std::array<int, 3>, 3> shape)
    : grid_(grid), grains_(grains), u_(u), shape_(shape) {
  for (int a = 0; a < 3; ++a)
    for (double w : grid_.ax[a].width) hmax_ = std::max(hmax_, w);
}

MacInterpolation::Bracket MacInterpolation::bracket(int d, int a, double x) const {
  const Axis& A = grid_.ax[a];
  // Positions of component d's unknowns along axis a: faces along d, centres otherwise.
  const std::vector<double>& pos = a == d ? A.node : A.centre;
  const int count = shape_[d][a];
  Bracket b;
  if (count <= 1) return b;
  if (A.periodic) {
    const double lo = A.node.front(), L = A.length();
    double y = std::fmod(x - lo, L);
    if (y < 0) y += L;
    y += lo;
    const double first = pos[0], last = pos[static_cast<size_t>(count - 1)];
    if (y < first || y >= last) {  // between the last unknown and the first one's image
      const double x0 = last, x1 = first + L;
      const double yy = y < first ? y + L : y;
      b.i0 = count - 1;
      b.i1 = 0;
      b.t = (yy - x0) / (x1 - x0);
      return b;
    }
    x = y;
  } else {
    if (x <= pos[0]) return b;
    if (x >= pos[static_cast<size_t>(count - 1)]) {
      b.i0 = b.i1 = count - 1;
      return b;
    }
  }
  const auto it = std::upper_bound(pos.begin(), pos.begin() + count, x);
  b.i1 = static_cast<int>(it - pos.begin());
  b.i0 = b.i1 - 1;
  b.t = (x - pos[static_cast<size_t>(b.i0)]) / (pos[static_cast<size_t>(b.i1)] - pos[static_cast<size_t>(b.i0)]);
  return b;
}

double MacInterpolation::plain(int d, const std::array<double, 3>& x) const {
  const Bracket bx = bracket(d, 0, x[0]), by = bracket(d, 1, x[1]), bz = bracket(d, 2, x[2]);
  const auto& s = shape_[d];
  const std::vector<double>& u = *u_[d];
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    const int i = (c & 1) ? bx.i1 : bx.i0, j = (c & 2) ? by.i1 : by.i0, k = (c & 4) ? bz.i1 : bz.i0;
    const double w = ((c & 1) ? bx.t : 1 - bx.t) * ((c & 2) ? by.t : 1 - by.t) * ((c & 4) ? bz.t : 1 - bz.t);
    if (w != 0.0) v += w * u[(static_cast<size_t>(k) * s[1] + j) * s[0] + i];
  }
  return v;
}

double MacInterpolation::ghost(int d, const std::array<double, 3>& y, const Sphere& g) const {
  std::array<double, 3> n{y[0] - g.c[0], y[1] - g.c[1], y[2] - g.c[2]};
  const double dist = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(dist > 0)) return 0.0;
  for (double& q : n) q /= dist;
  const double delta = g.r - dist, L = std::max(delta, 2.0 * hmax_);
  const std::array<double, 3> image{g.c[0] + (g.r + L) * n[0], g.c[1] + (g.r + L) * n[1], g.c[2] + (g.r + L) * n[2]};
  return -(delta / L) * plain(d, image);
}

double MacInterpolation::component(int d, const std::array<double, 3>& x) const {
  if (grains_.inside(x)) return 0.0;
  const Bracket bx = bracket(d, 0, x[0]), by = bracket(d, 1, x[1]), bz = bracket(d, 2, x[2]);
  const auto& s = shape_[d];
  const std::vector<double>& u = *u_[d];
  const Axis& A0 = grid_.ax[0];
  const Axis& A1 = grid_.ax[1];
  const Axis& A2 = grid_.ax[2];
  const auto coord = [&](const Axis& A, int a, int i) { return a == d ? A.node[static_cast<size_t>(i)] : A.centre[static_cast<size_t>(i)]; };
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    const int i = (c & 1) ? bx.i1 : bx.i0, j = (c & 2) ? by.i1 : by.i0, k = (c & 4) ? bz.i1 : bz.i0;
    const double w = ((c & 1) ? bx.t : 1 - bx.t) * ((c & 2) ? by.t : 1 - by.t) * ((c & 4) ? bz.t : 1 - bz.t);
    if (w == 0.0) continue;
    const std::array<double, 3> y{coord(A0, 0, i), coord(A1, 1, j), coord(A2, 2, k)};
    const Sphere* in = nullptr;
    for (const Sphere& g : grains_.spheres()) {
      const double dx = y[0] - g.c[0], dy = y[1] - g.c[1], dz = y[2] - g.c[2];
      if (dx * dx + dy * dy + dz * dz < g.r * g.r) in = &g;
    }
    v += w * (in ? ghost(d, y, *in) : u[(static_cast<size_t>(k) * s[1] + j) * s[0] + i]);
  }
  return v;
}

std::array<double, 3> MacInterpolation::velocity(const std::array<double, 3>& x) const {
  return {component(0, x), component(1, x), component(2, x)};
}

}  // namespace cfddem::fluid
