#pragma once
// Capture of non-inertial point particles by interception, from the streamlines of the
// resolved flow (issue 15): massless points start on a uniform grid over a plane z = const,
// move with the trilinearly interpolated MAC velocity (MacInterpolation.hpp) integrated by
// classical fourth-order Runge-Kutta with a fixed path step, and a start counts as captured
// when its path comes within one particle radius of a grain surface, i.e. the distance to
// the grain centre falls below R_g + d_p / 2 (checked on every step's chord, so that the
// closest approach between two steps is not missed). A path ends captured, past every grain
// (z beyond the last grain's downstream capture distance), out through the outlet, or
// unfinished (stalled: speed below 1e-9 of the start speed, or out of steps).
// Captured fraction = captured starts / all starts: with a uniform inflow, a uniform grid on
// the start plane is flux-weighted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cfddem/fluid/ImmersedGrains.hpp"
#include "cfddem/fluid/MacInterpolation.hpp"

namespace cfddem::fluid {

/// Uniform grid of start points at the centres of nx x ny equal rectangles over
/// [lo, hi] (x, y) on the plane z.
struct StartPlane {
  double z = 0;
  std::array<double, 2> lo{}, hi{};
  int nx = 0, ny = 0;
  std::array<double, 3> point(int i, int j) const {
    return {lo[0] + (i + 0.5) * (hi[0] - lo[0]) / nx, lo[1] + (j + 0.5) * (hi[1] - lo[1]) / ny, z};
  }
};

struct TraceOptions {
  double step = 0;        // path length per RK4 step (m)
  long maxSteps = 1000000;
};

struct CaptureCount {
  size_t starts = 0, captured = 0, unfinished = 0;
  std::vector<uint8_t> capturedAt;  // per start, index j * nx + i
  double fraction() const { return starts ? static_cast<double>(captured) / static_cast<double>(starts) : 0.0; }
};

/// Traces every start of `plane` through the field `u`; captures on `grains` for particles
/// of radius `particleRadius`. zEnd: the outlet position (a path beyond it has left).
CaptureCount streamlineCapture(const MacInterpolation& u, const std::vector<Sphere>& grains, const StartPlane& plane,
                               double particleRadius, double zEnd, const TraceOptions& opt);

/// True when the segment a-b comes within distance `reach` of the point c.
bool segmentWithin(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
                   double reach);

}  // namespace cfddem::fluid
