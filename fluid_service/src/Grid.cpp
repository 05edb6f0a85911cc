#include "cfddem/fluid/Grid.hpp"

#include <cmath>
#include <stdexcept>

namespace cfddem::fluid {

double Axis::centreDistance(int i) const {
  const int m = n();
  if (i > 0 && i < m) return centre[i] - centre[i - 1];
  if (periodic) return 0.5 * (width[0] + width[m - 1]);
  return i == 0 ? 0.5 * width[0] : 0.5 * width[m - 1];
}

Axis makeAxis(double lo, double hi, int cells, double ratio, Stretch kind, bool periodic) {
  if (cells < 1 || !(hi > lo)) throw std::invalid_argument("grid axis: need cells >= 1 and hi > lo");
  Axis a;
  a.periodic = periodic;
  std::vector<double> w(static_cast<size_t>(cells), 1.0);
  if (ratio > 1.0 && cells > 1 && kind != Stretch::Uniform) {
    if (kind == Stretch::Geometric) {
      const double g = std::pow(ratio, 1.0 / (cells - 1));
      for (int i = 1; i < cells; ++i) w[i] = w[i - 1] * g;
    } else {
      const int half = cells / 2;
      const double g = half > 0 ? std::pow(ratio, 1.0 / std::max(1, half)) : 1.0;
      for (int i = 0; i < cells; ++i) {
        const double d = std::fabs(i + 0.5 - 0.5 * cells);  // distance from the middle, in cells
        w[i] = std::pow(g, d);
      }
    }
  }
  double sum = 0;
  for (double x : w) sum += x;
  a.node.resize(cells + 1);
  a.node[0] = lo;
  for (int i = 0; i < cells; ++i) a.node[i + 1] = a.node[i] + (hi - lo) * w[i] / sum;
  a.node[cells] = hi;
  a.width.resize(cells);
  a.centre.resize(cells);
  for (int i = 0; i < cells; ++i) {
    a.width[i] = a.node[i + 1] - a.node[i];
    a.centre[i] = 0.5 * (a.node[i] + a.node[i + 1]);
  }
  return a;
}

}  // namespace cfddem::fluid
