#pragma once
// Gaussian kernel coupling (docs/physics.md §4): each particle's volume and force are spread
// over nearby cells with weights w_c = integral over cell c of a Gaussian of standard
// deviation sigma (separable: a product of erf differences per axis), truncated at
// cutoff*sigma, reflected at symmetry and wall faces (image particle across the plane),
// wrapped on periodic axes, zero in cells whose centre lies in a grain, and normalised on
// the discrete grid so that sum_c w_c = 1 exactly (to round-off). The same weights sample
// u, grad p and eps back at the particle.
// Open faces (inlet, outlet) are not folded back: the part of the kernel beyond such a face
// is outside the domain (counted in the normalisation as particle-free fluid), so a
// particle straddling the outlet spreads only its inside fraction of volume and force and
// leaves the domain smoothly (issue 10; docs/physics.md §4). Sampling renormalises over the
// inside part (insideFraction()).
#include <cstdint>
#include <limits>
#include <vector>

#include "cfddem/fluid/Grid.hpp"

namespace cfddem::fluid {

class Kernel {
 public:
  void setup(const Grid& grid, const std::vector<uint8_t>& solidCell, double sigma, double cutoffSigmas);
  /// Computes the weights of n particles at positions x (3n, interleaved).
  void map(size_t n, const double* x);
  size_t particles() const { return norm_.size(); }
  /// False when no fluid cell receives weight (particle outside the grid or inside a grain).
  bool mapped(size_t p) const { return inside_[p] > 0; }
  /// Share of particle p's kernel inside the domain (1 unless it straddles an open face);
  /// the weights of forEach sum to it. Sampling divides by it.
  double insideFraction(size_t p) const { return inside_[p] > 0 ? inside_[p] / norm_[p] : 0.0; }
  double sigma() const { return sigma_; }

  /// Calls f(cell, weight) for every cell with a non-zero weight of particle p, in a fixed
  /// order (z, then y, then x ascending), so that every reduction is reproducible.
  template <class F>
  void forEach(size_t p, F&& f) const {
    forEachInPlanes(p, 0, std::numeric_limits<int>::max(), f);
  }
  /// The same for the cells of planes k0 <= k < k1 only (a thread's share of a scatter: each
  /// cell still receives the particles in their order).
  template <class F>
  void forEachInPlanes(size_t p, int k0, int k1, F&& f) const {
    if (!(inside_[p] > 0)) return;
    const Span& sx = span_[3 * p], &sy = span_[3 * p + 1], &sz = span_[3 * p + 2];
    const double inv = 1.0 / norm_[p];
    for (uint32_t c = 0; c < sz.count; ++c) {
      const int k = idx_[sz.offset + c];
      if (k < k0 || k >= k1) continue;
      const double wz = w_[sz.offset + c] * inv;
      for (uint32_t b = 0; b < sy.count; ++b) {
        const int j = idx_[sy.offset + b];
        const double wyz = w_[sy.offset + b] * wz;
        const size_t row = (static_cast<size_t>(k) * ny_ + j) * nx_;
        for (uint32_t a = 0; a < sx.count; ++a) {
          const size_t cell = row + static_cast<size_t>(idx_[sx.offset + a]);
          if (solid_[cell]) continue;
          f(cell, w_[sx.offset + a] * wyz);
        }
      }
    }
  }

 private:
  struct Span {
    uint32_t offset = 0, count = 0;
  };
  /// Weights of one axis into idx_/w_; returns the Gaussian mass beyond open faces (inside
  /// the cutoff), which has no cell.
  double axisWeights(int axis, double x, Span& span);

  const Grid* grid_ = nullptr;
  std::vector<uint8_t> solid_;
  double sigma_ = 0, cutoff_ = 0;  // set by setup()
  int nx_ = 0, ny_ = 0;
  std::vector<Span> span_;
  std::vector<int> idx_;
  std::vector<double> w_;
  std::vector<double> norm_;    // whole kernel: fluid cells inside plus the part beyond open faces
  std::vector<double> inside_;  // fluid cells inside only
  std::vector<double> scratch_[3];
  std::vector<int> touched_;
};

}  // namespace cfddem::fluid
