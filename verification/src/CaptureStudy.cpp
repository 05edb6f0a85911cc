#include "cfddem/verification/CaptureStudy.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "CaseOverrides.hpp"
#include "cfddem/dem/DemSystem.hpp"

namespace cfddem::capture {

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
bool onRing(const fluid::StartPlane& p, int i, int j) { return i == 0 || j == 0 || i == p.nx - 1 || j == p.ny - 1; }
}  // namespace

orch::RunConfig loadCase(const std::string& caseFile, const Overrides& overrides, const std::string& workFile) {
  orch::writeCaseWithOverrides(caseFile, overrides, workFile);
  return orch::loadRunConfig(workFile);
}

FrozenFlow::FrozenFlow(const orch::RunConfig& rc) : rc_(rc) {
  pb::ConfigureDone done;
  svc_.configure(rc_.fluidConfigure, done);
  if (!svc_.frozen()) throw std::runtime_error("capture case: fluid.coupling_mode must be one_way_frozen");
  if (!svc_.spinUp().converged) throw std::runtime_error("capture case: the clean-bed spin-up did not converge");
}

fluid::StartPlane StartSquare::plane(double cx, double cy) const {
  fluid::StartPlane p;
  p.z = z;
  p.lo = {cx - halfWidth, cy - halfWidth};
  p.hi = {cx + halfWidth, cy + halfWidth};
  p.nx = p.ny = nPerSide;
  return p;
}

Capture streamlines(FrozenFlow& flow, const StartSquare& sq, double particleRadius, double stepFraction) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto grains = flow.grains();
  const fluid::StartPlane plane = sq.plane(grains.at(0).c[0], grains.at(0).c[1]);
  const fluid::MacInterpolation u = flow.solver().velocityInterpolation();
  double hmin = 1e300;
  for (int a = 0; a < 3; ++a)
    for (double w : flow.solver().grid().ax[a].width) hmin = std::min(hmin, w);
  fluid::TraceOptions opt;
  opt.step = stepFraction * std::min(hmin, particleRadius);
  const fluid::CaptureCount c = fluid::streamlineCapture(u, grains, plane, particleRadius, flow.outletZ(), opt);
  Capture out;
  out.starts = c.starts;
  out.captured = c.captured;
  out.unfinished = c.unfinished;
  for (int j = 0; j < plane.ny; ++j)
    for (int i = 0; i < plane.nx; ++i)
      if (c.capturedAt[static_cast<size_t>(j) * plane.nx + i] && onRing(plane, i, j)) ++out.ringCaptured;
  const double cell = (plane.hi[0] - plane.lo[0]) / plane.nx * (plane.hi[1] - plane.lo[1]) / plane.ny;
  out.fraction = static_cast<double>(c.captured) * cell / flow.crossSection();
  out.seconds = secondsSince(t0);
  return out;
}

Capture coupled(FrozenFlow& flow, const pb::Configure& dc, const StartSquare& sq, double maxTime,
                FluidForces forces) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto grains = flow.grains();
  const fluid::StartPlane plane = sq.plane(grains.at(0).c[0], grains.at(0).c[1]);
  fluid::FluidSolver& fs = flow.solver();
  const fluid::MacInterpolation uRes = fs.velocityInterpolation();
  dem::DemSystem dem(dc);
  const double rp = dem.radius(), dtWindow = flow.config().fluidConfigure.dt_fluid();
  const uint64_t stepsPerWindow = static_cast<uint64_t>(std::llround(dtWindow / dem.dt()));
  // Batches: a sub-lattice of the starts with a stride of at least 3 d_p; the next batch
  // enters when the previous one is 8 d_p downstream of the plane at the inlet speed (the
  // flow slows in front of the grain: a later batch closes in on an earlier one there).
  const double spacing = (plane.hi[0] - plane.lo[0]) / plane.nx;
  const int stride = std::max(1, static_cast<int>(std::ceil(6.0 * rp / spacing)));
  const double uIn = flow.config().fluidConfigure.fluid().inlet_velocity();
  const uint64_t windowsPerBatch = static_cast<uint64_t>(std::ceil(16.0 * rp / uIn / dtWindow));
  std::vector<std::pair<int, int>> order;
  for (int bj = 0; bj < stride; ++bj)
    for (int bi = 0; bi < stride; ++bi)
      for (int j = bj; j < plane.ny; j += stride)
        for (int i = bi; i < plane.nx; i += stride) order.emplace_back(i, j);
  const size_t batches = static_cast<size_t>(stride) * stride;
  double zPast = 0;
  for (const auto& g : grains) zPast = std::max(zPast, g.c[2] + g.r + rp);
  std::vector<int64_t> startOf;  // by particle id
  std::vector<uint8_t> capturedAt(order.size(), 0), metParticle(order.size(), 0);
  Capture out;
  out.starts = order.size();
  size_t next = 0, batch = 0;
  std::vector<uint64_t> ids;
  std::vector<double> x, v, r;
  std::vector<double> us, gs, es, bs, ts;
  const uint64_t lastWindow = (batches - 1) * windowsPerBatch + static_cast<uint64_t>(std::ceil(maxTime / dtWindow));
  for (uint64_t w = 0; w <= lastWindow; ++w) {
    // Insert the next batch: every start of sub-lattice `batch`, with the resolved fluid
    // velocity there (the particles start at rest relative to the flow).
    if (batch < batches && w == batch * windowsPerBatch) {
      const int bi = static_cast<int>(batch % stride), bj = static_cast<int>(batch / stride);
      for (; next < order.size() && order[next].first % stride == bi && order[next].second % stride == bj; ++next) {
        const auto p = plane.point(order[next].first, order[next].second);
        const auto u = uRes.velocity(p);
        const uint64_t id = dem.addParticle({p[0], p[1], p[2]}, {u[0], u[1], u[2]});
        if (startOf.size() <= id) startOf.resize(id + 1, -1);
        startOf[id] = static_cast<int64_t>(next);
      }
      ++batch;
    }
    if (dem.size() == 0) {
      if (batch >= batches) break;
      continue;
    }
    // The window's samples of the frozen field at the particles.
    const size_t n = dem.size();
    ids.assign(dem.ids().begin(), dem.ids().end());
    x.resize(3 * n);
    v.resize(3 * n);
    r.assign(n, rp);
    for (size_t i = 0; i < n; ++i)
      for (int q = 0; q < 3; ++q) {
        x[3 * i + q] = dem.positions()[i][q];
        v[3 * i + q] = dem.velocities()[i][q];
      }
    fs.setParticlesFrozen(n, ids.data(), x.data(), v.data(), r.data());
    const bool viscous = forces == FluidForces::PressureAndViscous;
    fs.sample(us, gs, es, bs, viscous ? &ts : nullptr);
    pb::FluidSamples s;
    for (size_t i = 0; i < n; ++i) {
      s.add_id(ids[i]);
      s.add_drag_coefficient(bs[i]);
      s.add_void_fraction(es[i]);
      for (int q = 0; q < 3; ++q) {
        s.add_velocity(us[3 * i + q]);
        s.add_pressure_gradient(forces != FluidForces::DragOnly ? gs[3 * i + q] : 0.0);
        if (viscous) s.add_stress_divergence(ts[3 * i + q]);
      }
    }
    dem.setFluid(protocol::readFluidSamples(s, dem.volume()));
    for (uint64_t k = 0; k < stepsPerWindow && dem.size() > 0; ++k) {
      dem.run(1);
      // First contact with a grain: captured, taken out (moved past the outlet, removed by
      // the DEM at its next step); past the grain: taken out as well.
      auto& pos = dem.mutablePositions();
      for (size_t i = 0; i < dem.size(); ++i) {
        if (pos[i].z > flow.outletZ()) continue;  // already taken out
        bool touched = false;
        for (const auto& g : grains) {
          const double dx = pos[i].x - g.c[0], dy = pos[i].y - g.c[1], dz = pos[i].z - g.c[2];
          touched = touched || dx * dx + dy * dy + dz * dz < (g.r + rp) * (g.r + rp);
        }
        if (touched) {
          const int64_t st = startOf[dem.ids()[i]];
          capturedAt[static_cast<size_t>(st)] = 1;
          ++out.captured;
        }
        if (touched || pos[i].z > zPast) pos[i].z = flow.outletZ() + 1e-6;
      }
    }
    // Particles that met another particle (outside the taken-out ones past the outlet).
    const auto& pos = dem.positions();
    std::vector<int64_t> indexOf(startOf.size(), -1);
    for (size_t i = 0; i < dem.size(); ++i) indexOf[dem.ids()[i]] = static_cast<int64_t>(i);
    for (const auto& c : dem.contacts()) {
      if (c.partner >= 0 || c.overlap <= 0) continue;
      for (uint64_t id : {c.idI, c.idJ}) {
        const int64_t i = id < indexOf.size() ? indexOf[id] : -1;
        if (i >= 0 && pos[static_cast<size_t>(i)].z < flow.outletZ() && !metParticle[static_cast<size_t>(startOf[id])]) {
          metParticle[static_cast<size_t>(startOf[id])] = 1;
          ++out.particleContacts;
        }
      }
    }
  }
  out.unfinished = dem.size() + (order.size() - next);
  for (size_t q = 0; q < order.size(); ++q)
    if (capturedAt[q] && onRing(plane, order[q].first, order[q].second)) ++out.ringCaptured;
  const double cell = spacing * spacing;
  out.fraction = static_cast<double>(out.captured) * cell / flow.crossSection();
  out.seconds = secondsSince(t0);
  return out;
}

}  // namespace cfddem::capture
