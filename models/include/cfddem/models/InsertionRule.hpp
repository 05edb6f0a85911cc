#pragma once
// The insertion's placement rule and schedule (docs/case.md), as pure functions: the DEM's
// Insertion places particles by them, and the config factory bounds dem.insertion.total
// with them, so the check cannot drift from what the DEM does.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cfddem::dem {

struct InsertionRule {
  double margin = 0;       // centres keep this far from the side faces
  double minDistance = 0;  // between two inserted centres (and the reference for partners)
};

/// Centres lie at least max(margin, r) inside the side faces and 2 r + min_gap apart.
inline InsertionRule insertionRule(double margin, double minGap, double radius) {
  return {std::max(margin, radius), 2.0 * radius + minGap};
}

/// Particles due by time t: rate (t - start) floored, capped at total; t is clipped to end.
inline double insertionSchedule(double rate, double start, double end, double total, double t) {
  t = std::min(t, end);
  if (t < start) return 0;
  return std::min(total, std::floor(rate * (t - start) + 1e-9));
}

/// An upper bound on the centres the plane holds at once under the rule, on a side face
/// of lx by ly: discs of diameter minDistance around the centres do not overlap and lie in
/// (lx - 2 margin + d) by (ly - 2 margin + d), and no disc packing is denser than the
/// hexagonal one, pi / (2 sqrt 3) (Thue).
inline uint64_t insertionPlaneCapacity(const InsertionRule& r, double lx, double ly) {
  const double w = std::max(0.0, lx - 2 * r.margin), h = std::max(0.0, ly - 2 * r.margin);
  const double d = r.minDistance;
  if (!(d > 0)) return UINT64_MAX;
  const double n = std::floor((w + d) * (h + d) * 2.0 / (std::sqrt(3.0) * d * d));
  return n >= 1.8e19 ? UINT64_MAX : static_cast<uint64_t>(std::max(1.0, n));
}

}  // namespace cfddem::dem
