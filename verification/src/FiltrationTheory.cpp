#include "cfddem/verification/FiltrationTheory.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace cfddem::fluid::theory {

namespace {
/// Solves the 4x4 system A x = b by Gaussian elimination with partial pivoting.
std::array<double, 4> solve4(std::array<std::array<double, 4>, 4> A, std::array<double, 4> b) {
  for (int c = 0; c < 4; ++c) {
    int piv = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[piv][c])) piv = r;
    std::swap(A[c], A[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < 4; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < 4; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  std::array<double, 4> x{};
  for (int r = 3; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < 4; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return x;
}
}  // namespace

std::array<double, 4> cellStreamFunction(CellModel m, double alpha) {
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("cell model: solid fraction must lie in (0, 1)");
  const double b = std::cbrt(1.0 / alpha);  // outer radius / grain radius
  // Rows: f(1) = 0, f'(1) = 0, f(b) = b^2, the model's outer condition.
  std::array<std::array<double, 4>, 4> A{};
  A[0] = {1, 1, 1, 1};
  A[1] = {-1, 1, 2, 4};
  A[2] = {1 / b, b, b * b, b * b * b * b};
  if (m == CellModel::Happel)
    A[3] = {6 / b, 0, 0, 6 * b * b * b * b};  // r^2 f'' - 2 r f' + 2 f = 6 K1 / r + 6 K4 r^4
  else
    A[3] = {0, -2 / b, 0, 10 * b};  // f'' - 2 f / r^2 = -2 K2 / r + 10 K4 r
  return solve4(A, {0, 0, b * b, 0});
}

double cellF(const std::array<double, 4>& K, double r) { return K[0] / r + K[1] * r + K[2] * r * r + K[3] * r * r * r * r; }

double happelAs(double alpha) {
  const double p = std::cbrt(alpha), p5 = std::pow(p, 5), w = 2 - 3 * p + 3 * p5 - 2 * p5 * p;
  return 2 * (1 - p5) / w;
}

double interceptionEfficiency(CellModel m, double alpha, double R) { return cellF(cellStreamFunction(m, alpha), 1 + R); }

double interceptionEfficiencySmallR(CellModel m, double alpha, double R) {
  const auto K = cellStreamFunction(m, alpha);
  const double f2 = 2 * K[0] + 2 * K[2] + 12 * K[3];  // f''(1)
  return 0.5 * f2 * R * R;
}

double impactionPotentialFlow(double St) {
  if (!(St > 0)) return 0.0;
  const double q = St / (St + 0.5);  // Langmuir (1948), radius-based St
  return q * q;
}

double impactionSlinn(double St, double Re) {
  const double l = std::log(1.0 + Re);
  const double sStar = (1.2 + l / 12.0) / (1.0 + l);  // Slinn (1983); Seinfeld & Pandis eq. 20.54
  if (!(St > sStar)) return 0.0;
  return std::pow((St - sStar) / (St - sStar + 2.0 / 3.0), 1.5);  // eq. 20.53
}

}  // namespace cfddem::fluid::theory
