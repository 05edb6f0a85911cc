#include "cfddem/fluid/Kernel.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid {

void Kernel::setup(const Grid& grid, const std::vector<uint8_t>& solidCell, double sigma, double cutoffSigmas) {
  grid_ = &grid;
  solid_ = solidCell;
  sigma_ = sigma;
  cutoff_ = cutoffSigmas;
  nx_ = grid.nx();
  ny_ = grid.ny();
  for (int a = 0; a < 3; ++a) scratch_[a].assign(static_cast<size_t>(grid.ax[a].n()), 0.0);
}

// Gaussian mass of [lo, hi] for a centre at m: 0.5 (erf((hi-m)/(sqrt2 s)) - erf((lo-m)/(sqrt2 s))).
double Kernel::axisWeights(int axis, double x, Span& span) {
  const Axis& A = grid_->ax[axis];
  const int n = A.n();
  const double L = A.length();
  const double lo = A.node.front(), hi = A.node.back();
  const double rc = cutoff_ * sigma_;
  const double s2 = 1.0 / (std::sqrt(2.0) * sigma_);
  std::vector<double>& acc = scratch_[axis];
  touched_.clear();
  // Sources: the particle, and its images (reflections across symmetry/wall faces,
  // translations on periodic axes). Inlet/outlet faces: the part beyond is outside the
  // domain; its mass is returned for the normalisation.
  double centres[3] = {x, 0, 0};
  int nc = 1;
  double beyond = 0;
  if (A.periodic) {
    centres[nc++] = x - L;
    centres[nc++] = x + L;
  } else {
    const Face fl = grid_->face[2 * axis], fh = grid_->face[2 * axis + 1];
    if (fl == Face::Symmetry || fl == Face::Wall) centres[nc++] = 2 * lo - x;
    if (fh == Face::Symmetry || fh == Face::Wall) centres[nc++] = 2 * hi - x;
    const bool openLo = fl == Face::Inlet || fl == Face::Outlet, openHi = fh == Face::Inlet || fh == Face::Outlet;
    if (openLo && x - rc < lo) beyond += 0.5 * (std::erf((std::min(lo, x + rc) - x) * s2) - std::erf(-rc * s2));
    if (openHi && x + rc > hi) beyond += 0.5 * (std::erf(rc * s2) - std::erf((std::max(hi, x - rc) - x) * s2));
  }
  for (int s = 0; s < nc; ++s) {
    const double m = centres[s];
    const double a = std::max(lo, m - rc), b = std::min(hi, m + rc);
    if (!(b > a)) continue;
    int i0 = static_cast<int>(std::upper_bound(A.node.begin(), A.node.end(), a) - A.node.begin()) - 1;
    i0 = std::clamp(i0, 0, n - 1);
    for (int i = i0; i < n && A.node[i] < b; ++i) {
      const double c0 = std::max(A.node[i], m - rc), c1 = std::min(A.node[i + 1], m + rc);
      if (!(c1 > c0)) continue;
      const double w = 0.5 * (std::erf((c1 - m) * s2) - std::erf((c0 - m) * s2));
      if (acc[i] == 0.0) touched_.push_back(i);
      acc[i] += w;
    }
  }
  std::sort(touched_.begin(), touched_.end());
  span.offset = static_cast<uint32_t>(idx_.size());
  span.count = 0;
  for (int i : touched_) {
    if (acc[i] > 0) {
      idx_.push_back(i);
      w_.push_back(acc[i]);
      ++span.count;
    }
    acc[i] = 0.0;
  }
  return beyond;
}

void Kernel::map(size_t n, const double* x) {
  span_.assign(3 * n, Span{});
  norm_.assign(n, 0.0);
  inside_.assign(n, 0.0);
  idx_.clear();
  w_.clear();
  for (size_t p = 0; p < n; ++p) {
    double beyond[3], within[3];
    for (int a = 0; a < 3; ++a) {
      beyond[a] = axisWeights(a, x[3 * p + a], span_[3 * p + a]);
      within[a] = 0;
      const Span& s = span_[3 * p + a];
      for (uint32_t c = 0; c < s.count; ++c) within[a] += w_[s.offset + c];
    }
    // Normalisation over fluid cells only (solid cells get no volume and no force).
    double sum = 0;
    const Span& sx = span_[3 * p], &sy = span_[3 * p + 1], &sz = span_[3 * p + 2];
    for (uint32_t c = 0; c < sz.count; ++c)
      for (uint32_t b = 0; b < sy.count; ++b) {
        const size_t row = (static_cast<size_t>(idx_[sz.offset + c]) * ny_ + idx_[sy.offset + b]) * nx_;
        const double wyz = w_[sy.offset + b] * w_[sz.offset + c];
        for (uint32_t a = 0; a < sx.count; ++a)
          if (!solid_[row + idx_[sx.offset + a]]) sum += w_[sx.offset + a] * wyz;
      }
    inside_[p] = sum;
    // The whole kernel: the fluid cells inside, plus the box beyond open faces taken as
    // particle-free fluid (the product over axes with and without the part beyond).
    const double outside = (within[0] + beyond[0]) * (within[1] + beyond[1]) * (within[2] + beyond[2]) -
                           within[0] * within[1] * within[2];
    norm_[p] = sum > 0 ? sum + outside : 0.0;
  }
}

}  // namespace cfddem::fluid
