#include "cfddem/verification/StreamlineCapture.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid {

namespace {
using V3 = std::array<double, 3>;
V3 axpy(const V3& x, double a, const V3& y) { return {x[0] + a * y[0], x[1] + a * y[1], x[2] + a * y[2]}; }
double norm(const V3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

bool segmentWithin(const V3& a, const V3& b, const V3& c, double reach) {
  const V3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ac{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double L2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = L2 > 0 ? (ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2]) / L2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const V3 p = axpy(a, t, ab);
  const V3 d{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach;
}

CaptureCount streamlineCapture(const MacInterpolation& u, const std::vector<Sphere>& grains, const StartPlane& plane,
                               double particleRadius, double zEnd, const TraceOptions& opt) {
  CaptureCount out;
  out.starts = static_cast<size_t>(plane.nx) * static_cast<size_t>(plane.ny);
  out.capturedAt.assign(out.starts, 0);
  double zPast = -1e300;
  for (const Sphere& g : grains) zPast = std::max(zPast, g.c[2] + g.r + particleRadius);
  zPast = std::min(zPast, zEnd);
  for (int j = 0; j < plane.ny; ++j)
    for (int i = 0; i < plane.nx; ++i) {
      V3 x = plane.point(i, j);
      const double u0 = norm(u.velocity(x));
      bool captured = false, done = false;
      for (long n = 0; n < opt.maxSteps && !done; ++n) {
        const V3 k1 = u.velocity(x);
        const double speed = norm(k1);
        if (!(speed > 1e-9 * u0)) break;  // stalled
        const double h = opt.step / speed;
        const V3 k2 = u.velocity(axpy(x, 0.5 * h, k1));
        const V3 k3 = u.velocity(axpy(x, 0.5 * h, k2));
        const V3 k4 = u.velocity(axpy(x, h, k3));
        V3 next = x;
        for (int q = 0; q < 3; ++q) next[q] += h / 6.0 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
        for (const Sphere& g : grains)
          if (segmentWithin(x, next, g.c, g.r + particleRadius)) captured = true;
        x = next;
        done = captured || x[2] > zPast;
      }
      if (captured) {
        ++out.captured;
        out.capturedAt[static_cast<size_t>(j) * plane.nx + i] = 1;
      } else if (!done) {
        ++out.unfinished;
      }
    }
  return out;
}

}  // namespace cfddem::fluid
