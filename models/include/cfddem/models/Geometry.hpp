#pragma once
// The DEM's domain and fixed partners, and what the domain's faces do to a particle
// (docs/physics.md §1 and docs/case.md: reflecting or periodic sides, removal at the outlet).
// Both DEM engines (dem_service, dem_liggghts) use these, so the faces act the same in both.
#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

struct Box {
  Vec3 lo, hi;
  bool periodic[3] = {false, false, false};
  Vec3 length() const { return hi - lo; }
  /// Minimum-image separation along periodic axes, for |d| < 1.5 L (positions are
  /// wrapped into the box every step).
  Vec3 minimumImage(Vec3 d) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) {
        const double L = hi[a] - lo[a];
        if (d[a] > 0.5 * L) d[a] -= L;
        else if (d[a] < -0.5 * L) d[a] += L;
      }
    return d;
  }
};

/// A fixed contact partner: a sphere (radius > 0) or a plane z = z0 (radius 0).
struct StaticPartner {
  Vec3 centre;
  double radius = 0;
  bool plane = false;
  double z0 = 0;
};

/// What a face of the domain does to a particle: mirror it (symmetry planes, the inlet,
/// walls), let it wrap to the opposite face, or remove it (counted as penetrated).
enum class FaceKind { Reflecting, Periodic, Outlet };

/// The six faces x-, x+, y-, y+, z-, z+ of a box.
struct Faces {
  FaceKind kind[6] = {FaceKind::Reflecting, FaceKind::Reflecting, FaceKind::Reflecting,
                      FaceKind::Reflecting, FaceKind::Reflecting, FaceKind::Reflecting};
  bool outlet(int face) const { return kind[face] == FaceKind::Outlet; }
};

/// The centre x lies beyond an outlet face: the particle has left the domain.
inline bool beyondOutlet(const Box& box, const Faces& faces, const Vec3& x) {
  for (int a = 0; a < 3; ++a)
    if ((faces.outlet(2 * a) && x[a] < box.lo[a]) || (faces.outlet(2 * a + 1) && x[a] > box.hi[a])) return true;
  return false;
}

/// Applies the faces to one particle of radius r at x with velocity v: a centre beyond a
/// periodic face wraps (when `wrapPeriodic`), a sphere whose surface crosses a reflecting face
/// is mirrored at lo + r (hi - r) with its normal velocity turned inwards. Returns true when
/// the centre lies beyond an outlet face: the particle leaves the domain.
inline bool applyFaces(const Box& box, const Faces& faces, double r, bool wrapPeriodic, Vec3& x, Vec3& v) {
  bool gone = false;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.lo[a], hi = box.hi[a];
    if (box.periodic[a]) {
      if (!wrapPeriodic) continue;
      const double L = hi - lo;
      if (x[a] < lo) x[a] += L;
      else if (x[a] >= hi) x[a] -= L;
      continue;
    }
    if ((faces.outlet(2 * a) && x[a] < lo) || (faces.outlet(2 * a + 1) && x[a] > hi)) {
      gone = true;
      continue;
    }
    if (!faces.outlet(2 * a) && x[a] < lo + r) {
      x[a] = 2.0 * (lo + r) - x[a];
      if (v[a] < 0) v[a] = -v[a];
    }
    if (!faces.outlet(2 * a + 1) && x[a] > hi - r) {
      x[a] = 2.0 * (hi - r) - x[a];
      if (v[a] > 0) v[a] = -v[a];
    }
  }
  return gone;
}

}  // namespace cfddem::dem
