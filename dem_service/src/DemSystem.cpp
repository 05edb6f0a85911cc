#include "DemSystem.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "Deposited.hpp"
#include "SpinBarrier.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

namespace {

Vec3 toVec(const pb::Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// A material through the registry's ranges (the same table the config factory checks).
MaterialProps materialFrom(const pb::Material& m, const std::string& field) {
  const double values[3] = {m.density(), m.shear_modulus(), m.poisson_ratio()};
  const char* keys[3] = {"density", "shear_modulus", "poisson_ratio"};
  for (int k = 0; k < 3; ++k) {
    const std::string problem = rangeProblem(materialParameter(keys[k]), values[k], field + "." + keys[k]);
    if (!problem.empty()) throw SetupError(problem);
  }
  return {m.density(), m.shear_modulus(), m.poisson_ratio()};
}

/// The interaction parameters the chosen sub-models take, checked against their registry
/// ranges (values a model does not take are carried but unused).
InteractionProps interactionFrom(const pb::InteractionParams& p, const ContactChoice& choice, const std::string& field) {
  const InteractionProps ip{p.restitution(), p.sliding_friction(), p.rolling_friction(), p.surface_energy(),
                            p.rolling_damping()};
  const std::pair<const char*, double> values[] = {{"restitution", ip.restitution},
                                                   {"sliding_friction", ip.slidingFriction},
                                                   {"rolling_friction", ip.rollingFriction},
                                                   {"surface_energy", ip.surfaceEnergy},
                                                   {"rolling_damping", ip.rollingDamping}};
  for (const ParamSpec* spec : contactParameters()) {
    if (spec->scope != ParamScope::Interaction || !choice.takes(spec->key)) continue;
    for (const auto& [key, value] : values)
      if (std::string(key) == spec->key) {
        const std::string problem = rangeProblem(*spec, value, field + "." + key);
        if (!problem.empty()) throw SetupError(problem);
      }
  }
  return ip;
}

/// Per-thread slot, padded to its own cache line.
struct alignas(64) ThreadSlot {
  double maxDisp2 = 0;
  int outside = 0;
};

}  // namespace

DemSystem::DemSystem(const pb::Configure& configure) : cfg_(configure) {
  if (!cfg_.has_dem()) throw SetupError("configure: no dem setup");
  const pb::DemSetup& d = cfg_.dem();
  dt_ = cfg_.dt_dem();
  if (!(dt_ > 0)) throw SetupError("dt_dem: expected > 0, got " + formatDouble(dt_));
  if (!(d.particle_diameter() > 0))
    throw SetupError("particle_diameter: expected > 0, got " + formatDouble(d.particle_diameter()));
  // What would crash or hang the process is refused here; every other range is the
  // config factory's (through the same registry where the contact law is concerned).
  if (d.threads() < 1) throw SetupError("dem.threads: expected >= 1, got 0");
  threads_ = static_cast<int>(d.threads());
  if (!(d.neighbor_skin() > 0))
    throw SetupError("dem.neighbor_skin: expected > 0, got " + formatDouble(d.neighbor_skin()));
  radius_ = 0.5 * d.particle_diameter();
  const MaterialProps pm = materialFrom(d.particle_material(), "dem.particle_material");
  const MaterialProps gm = materialFrom(d.obstacle_material(), "dem.obstacle_material");
  const MaterialProps wm = materialFrom(d.wall_material(), "dem.wall_material");
  volume_ = 4.0 / 3.0 * M_PI * radius_ * radius_ * radius_;
  mass_ = pm.density * volume_;
  inertia_ = 0.4 * mass_ * radius_ * radius_;  // I = 2/5 m R^2 (physics.md 1)
  gravity_ = toVec(d.gravity());
  fluidForces_ = d.fluid_forces();
  if (d.drag_integration() == "implicit") dragMode_ = DragIntegration::Implicit;
  else if (d.drag_integration() == "exponential") dragMode_ = DragIntegration::Exponential;
  else throw SetupError("drag_integration: unknown '" + d.drag_integration() + "'; expected exponential|implicit");

  try {
    const auto& c = d.contact();
    law_.init(c.normal(), c.damping(), c.tangential(), c.rolling());
    law_.restThreshold = c.rolling_rest_threshold();
  } catch (const std::invalid_argument& e) {
    throw SetupError(e.what());
  }
  const InteractionProps ipp = interactionFrom(d.particle_particle(), law_.choice(), "dem.particle_particle");
  const InteractionProps ipg = interactionFrom(d.particle_obstacle(), law_.choice(), "dem.particle_obstacle");
  const InteractionProps ipw = interactionFrom(d.particle_wall(), law_.choice(), "dem.particle_wall");
  pp_ = law_.makePair(pm, radius_, pm, radius_, false, ipp);
  // Values for parameters no chosen sub-model takes have no effect: say so.
  for (const auto& [field, ip] : {std::pair{"dem.particle_particle", ipp}, std::pair{"dem.particle_obstacle", ipg}})
    if (!law_.choice().takes("surface_energy") && ip.surfaceEnergy > 0)
      warnings_.push_back(std::string(field) + ".surface_energy is ignored: contact law " + law_.describe() +
                          " takes none (use normal jkr for adhesion)");

  // ---- domain
  if (d.domain().particle_boundary_size() != 6) throw SetupError("domain.particle_boundary: expected 6 faces");
  box_.lo = toVec(d.domain().lo());
  box_.hi = toVec(d.domain().hi());
  for (int a = 0; a < 3; ++a)
    if (!(box_.hi[a] > box_.lo[a])) throw SetupError("domain: hi must exceed lo on every axis");
  for (int f = 0; f < 6; ++f) faceKind_[f] = d.domain().particle_boundary(f);
  for (int a = 0; a < 3; ++a) {
    const bool p0 = faceKind_[2 * a] == pb::BOUNDARY_KIND_PERIODIC, p1 = faceKind_[2 * a + 1] == pb::BOUNDARY_KIND_PERIODIC;
    if (p0 != p1) throw SetupError(strformat("domain.particle_boundary: axis %c is periodic on one face only", "xyz"[a]));
    box_.periodic[a] = p0;
  }

  // ---- static partners: grains then planes
  const auto& ob = d.obstacles();
  for (int k = 0; k < ob.radius_size(); ++k) {
    if (!(ob.radius(k) > 0)) throw SetupError(strformat("obstacles.radius[%d]: expected > 0", k));
    StaticPartner s;
    s.centre = {ob.centre(3 * k), ob.centre(3 * k + 1), ob.centre(3 * k + 2)};
    s.radius = ob.radius(k);
    statics_.push_back(s);
    ps_.push_back(law_.makePair(pm, radius_, gm, s.radius, true, ipg));
  }
  for (double z : d.wall_planes_z()) {
    StaticPartner s;
    s.plane = true;
    s.z0 = z;
    statics_.push_back(s);
    ps_.push_back(law_.makePair(pm, radius_, wm, 0.0, true, ipw));
  }

  // ---- time step against the Rayleigh time (physics.md 5)
  const double tR = kernels::rayleighTimeStep(radius_, pm.density, pm.G, pm.nu);
  const double frac = d.rayleigh_fraction_warn();
  if (dt_ > frac * tR)
    warnings_.push_back(strformat("dt_dem = %s s exceeds %s of the Rayleigh time step %s s", formatDouble(dt_).c_str(),
                                  formatDouble(frac).c_str(), formatDouble(tR).c_str()));

  // ---- neighbour lists
  const double skin = d.neighbor_skin();
  std::vector<double> reachPS;
  for (const auto& p : ps_) reachPS.push_back(p.reach);
  nl_.configure(box_, pp_.reach, reachPS, skin, threads_);
  // Positions beyond these need the serial boundary pass (wrap, reflect, remove).
  for (int a = 0; a < 3; ++a) {
    if (box_.periodic[a]) {
      lowLimit_[a] = box_.lo[a];
      highLimit_[a] = box_.hi[a];
      continue;
    }
    lowLimit_[a] = faceKind_[2 * a] == pb::BOUNDARY_KIND_OUTLET ? box_.lo[a] : box_.lo[a] + radius_;
    highLimit_[a] = faceKind_[2 * a + 1] == pb::BOUNDARY_KIND_OUTLET ? box_.hi[a] : box_.hi[a] - radius_;
  }
  rng_.reseed(cfg_.seed() ^ 0x5deece66dull);
}

// ------------------------------------------------------------------ particles

void DemSystem::resizeParticleArrays() {
  const size_t n = x_.size();
  f_.resize(n);
  t_.resize(n);
  roll_.resize(n, 0.0);
  beta_.resize(n, 0.0);
  uf_.resize(n);
  fp_.resize(n);
  dragImpulse_.resize(n);
  displacement_.resize(n);
}

uint64_t DemSystem::addParticle(const Vec3& x, const Vec3& v, const Vec3& w) {
  const uint64_t id = nextId_++;
  id_.push_back(id);
  x_.push_back(x);
  v_.push_back(v);
  w_.push_back(w);
  resizeParticleArrays();
  nl_.invalidate();
  forcesValid_ = false;
  return id;
}

double DemSystem::insertionTarget(uint64_t step) const {
  const auto& in = cfg_.dem().insertion();
  const double t = std::min(static_cast<double>(step + 1) * dt_, in.end_time());
  if (t < in.start_time()) return 0;
  return std::min(static_cast<double>(in.total()), std::floor(in.rate() * (t - in.start_time()) + 1e-9));
}

bool DemSystem::tryInsertOne() {
  const auto& in = cfg_.dem().insertion();
  const double margin = std::max(in.margin(), radius_);
  const double minDist = 2.0 * radius_ + in.min_gap();
  const uint32_t attempts = in.max_attempts();
  for (uint32_t k = 0; k < attempts; ++k) {
    const Vec3 p{rng_.uniform(box_.lo.x + margin, box_.hi.x - margin), rng_.uniform(box_.lo.y + margin, box_.hi.y - margin),
                 in.plane_z()};
    bool ok = true;
    for (size_t i = 0; i < x_.size() && ok; ++i)
      if (norm2(box_.minimumImage(x_[i] - p)) < minDist * minDist) ok = false;
    for (const auto& s : statics_) {
      if (!ok) break;
      if (s.plane) ok = std::fabs(p.z - s.z0) > radius_ + in.min_gap();
      else ok = norm(box_.minimumImage(s.centre - p)) > s.radius + radius_ + in.min_gap();
    }
    if (!ok) continue;
    addParticle(p, toVec(in.velocity()));
    ++generated_;
    return true;
  }
  return false;
}

void DemSystem::insert(uint64_t step) {
  const double target = insertionTarget(step);
  while (static_cast<double>(generated_) < target) {
    if (!tryInsertOne()) {
      ++deferred_;  // the plane is crowded: try again at the next step
      break;
    }
  }
}

// ------------------------------------------------------------------ fluid data

void DemSystem::setFluidSamples(const pb::FluidSamples& s) {
  std::fill(beta_.begin(), beta_.end(), 0.0);
  std::fill(uf_.begin(), uf_.end(), Vec3{});
  std::fill(fp_.begin(), fp_.end(), Vec3{});
  if (!fluidForces_ || s.id_size() == 0) return;
  uint64_t maxId = 0;
  for (auto id : id_) maxId = std::max(maxId, id);
  std::vector<int64_t> index(maxId + 1, -1);
  for (size_t i = 0; i < id_.size(); ++i) index[id_[i]] = static_cast<int64_t>(i);
  for (int k = 0; k < s.id_size(); ++k) {
    const uint64_t id = s.id(k);
    if (id > maxId || index[id] < 0) continue;  // left the domain meanwhile
    const size_t i = static_cast<size_t>(index[id]);
    const double b = s.drag_coefficient(k);
    const double eps = s.void_fraction(k);
    const Vec3 u{s.velocity(3 * k), s.velocity(3 * k + 1), s.velocity(3 * k + 2)};
    const Vec3 g{s.pressure_gradient(3 * k), s.pressure_gradient(3 * k + 1), s.pressure_gradient(3 * k + 2)};
    if (!(b >= 0) || !std::isfinite(b) || !isFinite(u) || !isFinite(g) || !(eps > 0 && eps <= 1.0 + 1e-12))
      throw std::invalid_argument(strformat("fluid sample for particle %llu is not usable (drag coefficient %s, void "
                                            "fraction %s, finite velocity %d, finite pressure gradient %d)",
                                            static_cast<unsigned long long>(id), formatDouble(b).c_str(),
                                            formatDouble(eps).c_str(), isFinite(u), isFinite(g)));
    beta_[i] = b;
    uf_[i] = u;
    fp_[i] = (-volume_) * g;  // pressure-gradient force -V_p grad p (physics.md 2, model A)
  }
}

void DemSystem::setUniformFluid(double beta, const Vec3& u, const Vec3& gradP) {
  std::fill(beta_.begin(), beta_.end(), beta);
  std::fill(uf_.begin(), uf_.end(), u);
  std::fill(fp_.begin(), fp_.end(), (-volume_) * gradP);
}

void DemSystem::resetDragAccumulators() {
  std::fill(dragImpulse_.begin(), dragImpulse_.end(), Vec3{});
  std::fill(displacement_.begin(), displacement_.end(), Vec3{});
}

// ------------------------------------------------------------------ time stepping

void DemSystem::halfKick(size_t begin, size_t end, double h) {
  const double m = mass_, invI = 1.0 / inertia_;
  for (size_t i = begin; i < end; ++i) {
    const Vec3 F = f_[i];
    Vec3 v = v_[i];
    const double b = beta_[i];
    Vec3 vn;
    if (b > 0) {
      if (dragMode_ == DragIntegration::Exponential) {
        // Exact solution of m dv/dt = F + beta (u - v) over h with F, u, beta held (physics.md 2).
        const double z = b * h / m;
        const double e1 = -std::expm1(-z);
        const double phi = z > 1e-12 ? e1 / z : 1.0 - 0.5 * z;
        vn = v + e1 * (uf_[i] - v) + (h / m * phi) * F;
      } else {
        // Implicit Euler: v' = (v + h/m (F + beta u)) / (1 + h beta / m) (physics.md 2).
        vn = (1.0 / (1.0 + h * b / m)) * (v + (h / m) * (F + b * uf_[i]));
      }
      dragImpulse_[i] += m * (vn - v) - h * F;
    } else {
      vn = v + (h / m) * F;
    }
    v_[i] = vn;
    // Rotation: contact torques, then the per-body CDT rolling resistance as a friction
    // impulse that can stop the rotation but never reverse it (no chatter at rest).
    Vec3 w = w_[i] + (h * invI) * t_[i];
    const double r = roll_[i];
    if (r > 0) {
      const double wn = norm(w);
      const double dw = h * r * invI;
      if (wn <= dw || wn < law_.restThreshold) w = Vec3{};
      else w = (1.0 - dw / wn) * w;
    }
    w_[i] = w;
  }
}

void DemSystem::boundaries() {
  // Periodic wrap, reflection, outlet removal (serial: it may compact the arrays).
  bool removed = false;
  size_t w = 0;
  for (size_t i = 0; i < x_.size(); ++i) {
    Vec3& x = x_[i];
    Vec3& v = v_[i];
    bool gone = false;
    for (int a = 0; a < 3; ++a) {
      const double lo = box_.lo[a], hi = box_.hi[a];
      if (box_.periodic[a]) {
        const double L = hi - lo;
        if (x[a] < lo) x[a] += L;
        else if (x[a] >= hi) x[a] -= L;
        continue;
      }
      if (faceKind_[2 * a + 1] == pb::BOUNDARY_KIND_OUTLET && x[a] > hi) {
        gone = true;
        break;
      }
      // Reflecting faces: the sphere bounces when its surface reaches the face.
      if (faceKind_[2 * a] != pb::BOUNDARY_KIND_OUTLET && x[a] < lo + radius_) {
        x[a] = 2.0 * (lo + radius_) - x[a];
        if (v[a] < 0) v[a] = -v[a];
      }
      if (faceKind_[2 * a + 1] != pb::BOUNDARY_KIND_OUTLET && x[a] > hi - radius_) {
        x[a] = 2.0 * (hi - radius_) - x[a];
        if (v[a] > 0) v[a] = -v[a];
      }
    }
    if (gone) {
      ++penetrated_;
      removed = true;
      continue;
    }
    if (w != i) {
      id_[w] = id_[i];
      x_[w] = x_[i];
      v_[w] = v_[i];
      w_[w] = w_[i];
      f_[w] = f_[i];
      t_[w] = t_[i];
      roll_[w] = roll_[i];
      beta_[w] = beta_[i];
      uf_[w] = uf_[i];
      fp_[w] = fp_[i];
      dragImpulse_[w] = dragImpulse_[i];
      displacement_[w] = displacement_[i];
    }
    ++w;
  }
  if (removed) {
    id_.resize(w);
    x_.resize(w);
    v_.resize(w);
    w_.resize(w);
    resizeParticleArrays();
    f_.resize(w);
    nl_.invalidate();
  }
}

void DemSystem::ensureNeighbors() {
  if (!nl_.needsRebuild(x_)) return;
  // Space-filling-curve order before each build, so that each thread's contiguous range of
  // particles is a compact region and few contacts cross between threads.
  const std::vector<uint32_t> order = nl_.spatialOrder(x_, id_);
  bool identity = true;
  for (size_t i = 0; i < order.size() && identity; ++i) identity = order[i] == i;
  if (!identity) {
    auto permute = [&](auto& v) {
      auto copy = v;
      for (size_t i = 0; i < order.size(); ++i) v[i] = copy[order[i]];
    };
    permute(id_);
    permute(x_);
    permute(v_);
    permute(w_);
    permute(f_);
    permute(t_);
    permute(roll_);
    permute(beta_);
    permute(uf_);
    permute(fp_);
    permute(dragImpulse_);
    permute(displacement_);
  }
  nl_.build(x_, id_, statics_);
}

void DemSystem::computeForces(int tid) {
  // Thread tid owns the particles [b, e): it writes their forces directly and queues its
  // contributions to particles of other threads, which those apply after the barrier
  // (applyRemote), in thread order: deterministic for a given thread count.
  const size_t b = nl_.chunk_[tid], e = nl_.chunk_[tid + 1];
  auto& remote = remote_[static_cast<size_t>(tid)].items;
  remote.clear();
  const Vec3 mg = mass_ * gravity_;
  for (size_t i = b; i < e; ++i) {
    f_[i] = mg + fp_[i];
    t_[i] = Vec3{};
    roll_[i] = 0.0;
  }
  const double touch2 = (2.0 * radius_) * (2.0 * radius_);
  const double reach2 = pp_.reach * pp_.reach;
  ContactResult out;
  const Vec3 zero{};
  for (size_t i = b; i < e; ++i) {
    const Vec3 xi = x_[i], vi = v_[i], wi = w_[i];
    // Contributions from earlier owners of this range are already in f_[i].
    Vec3 fi = f_[i], ti = t_[i];
    double ri = roll_[i];
    for (uint32_t k = nl_.start_[i]; k < nl_.start_[i + 1]; ++k) {
      const uint32_t j = nl_.partner_[k];
      ContactHistory& h = nl_.history_[k];
      const Vec3 r = box_.minimumImage(x_[j] - xi);
      const double r2 = norm2(r);
      // Cheap rejection before the square root: not touching and not held by adhesion.
      if (r2 >= (h.alive != 0.0 ? reach2 : touch2)) {
        if (h.alive != 0.0) h = ContactHistory{};
        continue;
      }
      const double dist = std::sqrt(r2);
      if (!law_.evaluate(pp_, r, dist, vi - v_[j], wi, w_[j], dt_, h, out)) continue;
      fi += out.force;
      ti += out.torqueI;
      ri += out.rollI;
      if (j >= b && j < e) {
        f_[j] -= out.force;
        t_[j] += out.torqueJ;
        roll_[j] += out.rollJ;
      } else {
        remote.push_back({j, -out.force, out.torqueJ, out.rollJ});
      }
    }
    for (uint32_t k = nl_.sstart_[i]; k < nl_.sstart_[i + 1]; ++k) {
      const uint32_t sidx = nl_.spartner_[k];
      const StaticPartner& sp = statics_[sidx];
      const PairParams& p = ps_[sidx];
      ContactHistory& h = nl_.shistory_[k];
      Vec3 r;
      if (sp.plane) r = Vec3{0.0, 0.0, sp.z0 - xi.z};
      else r = box_.minimumImage(sp.centre - xi);
      const double r2 = norm2(r);
      const double touch = p.Ri + p.Rj;
      if (r2 >= (h.alive != 0.0 ? p.reach * p.reach : touch * touch)) {
        if (h.alive != 0.0) h = ContactHistory{};
        continue;
      }
      const double dist = std::sqrt(r2);
      if (!law_.evaluate(p, r, dist, vi, wi, zero, dt_, h, out)) continue;
      fi += out.force;
      ti += out.torqueI;
      ri += out.rollI;
    }
    f_[i] = fi;
    t_[i] = ti;
    roll_[i] = ri;
  }
}

void DemSystem::applyRemote(int tid, int nthreads) {
  const size_t b = nl_.chunk_[tid], e = nl_.chunk_[tid + 1];
  for (int u = 0; u < nthreads; ++u) {
    if (u == tid) continue;
    for (const RemoteContribution& c : remote_[static_cast<size_t>(u)].items) {
      if (c.j < b || c.j >= e) continue;
      f_[c.j] += c.force;
      t_[c.j] += c.torque;
      roll_[c.j] += c.roll;
    }
  }
}

void DemSystem::run(uint64_t steps) {
  if (steps == 0) return;
  const int nt = threads_;
  if (remote_.size() != static_cast<size_t>(nt)) remote_.assign(static_cast<size_t>(nt), {});
  if (!forcesValid_) {
    ensureNeighbors();
    for (int t = 0; t < nt; ++t) computeForces(t);
    for (int t = 0; t < nt; ++t) applyRemote(t, nt);
    forcesValid_ = true;
  }
  std::vector<ThreadSlot> slots(static_cast<size_t>(nt));
  SpinBarrier barrier(nt);
  const uint64_t first = step_;
  // Velocity Verlet in leapfrog form inside a run: the closing half-kick of a step and the
  // opening half-kick of the next use the same forces and are done as one kick; the run
  // starts and ends with a half-kick, so velocities are synchronous at run boundaries
  // (the coupling windows). With the drag integrated exactly the two forms coincide.
#pragma omp parallel num_threads(nt)
  {
    const int tid = omp_get_thread_num();
    int sense = 0;
    for (uint64_t s = 0; s < steps; ++s) {
      const size_t b = nl_.chunk_[tid], e = nl_.chunk_[tid + 1];
      if (s > 0) applyRemote(tid, nt);
      // Kick and drift in one pass; note whether the serial part must run.
      const auto [md, outside] = kickDrift(b, e, s == 0 ? 0.5 * dt_ : dt_);
      slots[static_cast<size_t>(tid)].maxDisp2 = md;
      slots[static_cast<size_t>(tid)].outside = outside;
      barrier.wait(sense);
      bool serial = !nl_.valid() || static_cast<double>(generated_) < insertionTarget(first + s);
      double mdAll = 0;
      for (const auto& sl : slots) {
        if (sl.outside) serial = true;
        mdAll = std::max(mdAll, sl.maxDisp2);
      }
      if (mdAll > 0.25 * nl_.skin() * nl_.skin()) serial = true;
      if (serial) {
        // Every thread reached the same decision from the same slots.
        if (tid == 0) {
          boundaries();
          insert(first + s);
          ensureNeighbors();
        }
        barrier.wait(sense);
      }
      computeForces(tid);
      barrier.wait(sense);
    }
    const size_t b = nl_.chunk_[tid], e = nl_.chunk_[tid + 1];
    applyRemote(tid, nt);
    halfKick(b, e, 0.5 * dt_);
  }
  step_ = first + steps;
}

std::pair<double, int> DemSystem::kickDrift(size_t b, size_t e, double h) {
  halfKick(b, e, h);
  double md = 0;
  int outside = 0;
  const bool haveRef = nl_.xref_.size() == x_.size();
  for (size_t i = b; i < e; ++i) {
    const Vec3 dx = dt_ * v_[i];
    Vec3& x = x_[i];
    x += dx;
    displacement_[i] += dx;
    for (int a = 0; a < 3; ++a)
      if (x[a] < lowLimit_[a] || x[a] > highLimit_[a]) outside = 1;
    if (haveRef) md = std::max(md, norm2(box_.minimumImage(x - nl_.xref_[i])));
  }
  return {md, outside};
}

// ------------------------------------------------------------------ checks and diagnostics

void DemSystem::checkState() const {
  for (size_t i = 0; i < x_.size(); ++i) {
    const auto id = static_cast<unsigned long long>(id_[i]);
    if (!isFinite(x_[i]) || !isFinite(v_[i]) || !isFinite(w_[i]))
      throw PhysicsError(strformat("particle %llu has a non-finite state: x = (%g, %g, %g), v = (%g, %g, %g)", id,
                                   x_[i].x, x_[i].y, x_[i].z, v_[i].x, v_[i].y, v_[i].z));
    for (int a = 0; a < 3; ++a) {
      if (box_.periodic[a]) continue;
      if (x_[i][a] < box_.lo[a] - radius_ || x_[i][a] > box_.hi[a] + radius_)
        throw PhysicsError(strformat("particle %llu is outside the domain: %c = %s m (domain %s .. %s)", id, "xyz"[a],
                                     formatDouble(x_[i][a]).c_str(), formatDouble(box_.lo[a]).c_str(),
                                     formatDouble(box_.hi[a]).c_str()));
    }
  }
}

std::vector<ContactRecord> DemSystem::contacts() const {
  std::vector<ContactRecord> out;
  for (size_t i = 0; i + 1 < nl_.start_.size() && i < x_.size(); ++i) {
    for (uint32_t k = nl_.start_[i]; k < nl_.start_[i + 1]; ++k) {
      const auto& h = nl_.history_[k];
      if (h.alive == 0.0) continue;
      const uint32_t j = nl_.partner_[k];
      const double dist = norm(box_.minimumImage(x_[j] - x_[i]));
      out.push_back({id_[i], id_[j], -1, 2.0 * radius_ - dist, h.radius()});
    }
    for (uint32_t k = nl_.sstart_[i]; k < nl_.sstart_[i + 1]; ++k) {
      const auto& h = nl_.shistory_[k];
      if (h.alive == 0.0) continue;
      const auto& sp = statics_[nl_.spartner_[k]];
      const double dist = sp.plane ? std::fabs(x_[i].z - sp.z0) : norm(box_.minimumImage(sp.centre - x_[i]));
      out.push_back({id_[i], 0, static_cast<int32_t>(nl_.spartner_[k]), radius_ + (sp.plane ? 0.0 : sp.radius) - dist,
                     h.radius()});
    }
  }
  return out;
}

std::vector<char> DemSystem::depositedFlags() const {
  // The alive contacts as a graph: particle pairs, and the particles on a grain (planes
  // do not count, the definition of Deposited.hpp).
  const size_t n = x_.size();
  if (nl_.start_.size() != n + 1) return std::vector<char>(n, 0);
  std::vector<std::pair<uint32_t, uint32_t>> pp;
  std::vector<uint32_t> onGrain;
  for (size_t i = 0; i < n; ++i) {
    for (uint32_t k = nl_.start_[i]; k < nl_.start_[i + 1]; ++k)
      if (nl_.history_[k].alive != 0.0) pp.emplace_back(static_cast<uint32_t>(i), nl_.partner_[k]);
    for (uint32_t k = nl_.sstart_[i]; k < nl_.sstart_[i + 1]; ++k)
      if (nl_.shistory_[k].alive != 0.0 && !statics_[nl_.spartner_[k]].plane) onGrain.push_back(static_cast<uint32_t>(i));
  }
  return dem::depositedFlags(n, pp, onGrain);
}

DemDiagnostics DemSystem::diagnostics() const {
  DemDiagnostics d;
  d.generated = generated_;
  d.inDomain = x_.size();
  d.penetrated = penetrated_;
  d.insertionDeferred = deferred_;
  d.neighborBuilds = nl_.builds;
  for (const auto& c : contacts()) {
    if (c.partner < 0) ++d.contactsPP;
    else if (statics_[static_cast<size_t>(c.partner)].plane) ++d.contactsPW;
    else ++d.contactsPG;
    d.maxOverlapRatio = std::max(d.maxOverlapRatio, c.overlap / (2.0 * radius_));
  }
  for (size_t i = 0; i < x_.size(); ++i) {
    d.kineticEnergy += 0.5 * mass_ * norm2(v_[i]);
    d.rotationalEnergy += 0.5 * inertia_ * norm2(w_[i]);
  }
  for (char c : depositedFlags()) d.deposited += c ? 1 : 0;
  return d;
}

double DemSystem::elasticEnergy() const {
  if (law_.normal != NormalKind::Hertz) return 0.0;
  // Hertz potential 8/15 E* sqrt(R*) delta^(5/2) per contact.
  double e = 0;
  for (const auto& c : contacts()) {
    const PairParams& p = c.partner < 0 ? pp_ : ps_[static_cast<size_t>(c.partner)];
    if (c.overlap > 0) e += 8.0 / 15.0 * p.Es * std::sqrt(p.Rs) * std::pow(c.overlap, 2.5);
  }
  return e;
}

// ------------------------------------------------------------------ state

namespace {
std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& a : v) out.insert(out.end(), {a.x, a.y, a.z});
  return out;
}
std::vector<Vec3> unflatten(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}
std::vector<double> flattenHistory(const std::vector<ContactHistory>& h) {
  std::vector<double> out(8 * h.size());
  if (!h.empty()) std::memcpy(out.data(), h.data(), out.size() * sizeof(double));
  return out;
}
std::vector<ContactHistory> unflattenHistory(const std::vector<double>& v) {
  std::vector<ContactHistory> out(v.size() / 8);
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), v.data(), v.size() * sizeof(double));
  return out;
}
std::vector<uint64_t> widen(const std::vector<uint32_t>& v) { return std::vector<uint64_t>(v.begin(), v.end()); }
std::vector<uint32_t> narrow(const std::vector<uint64_t>& v) {
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = static_cast<uint32_t>(v[i]);
  return out;
}
}  // namespace

void DemSystem::writeState(Hdf5File& f) const {
  const size_t n = x_.size();
  f.write<uint64_t>("/particles/id", id_);
  f.write<double>("/particles/position", flatten(x_), {n, 3});
  f.write<double>("/particles/velocity", flatten(v_), {n, 3});
  f.write<double>("/particles/angular_velocity", flatten(w_), {n, 3});
  f.write<double>("/particles/force", flatten(f_), {n, 3});
  f.write<double>("/particles/torque", flatten(t_), {n, 3});
  f.write<double>("/particles/rolling_resistance", roll_);
  f.write<uint64_t>("/neighbors/start", widen(nl_.start_));
  f.write<uint64_t>("/neighbors/partner", widen(nl_.partner_));
  f.write<double>("/neighbors/history", flattenHistory(nl_.history_), {nl_.history_.size(), 8});
  f.write<uint64_t>("/neighbors/static_start", widen(nl_.sstart_));
  f.write<uint64_t>("/neighbors/static_partner", widen(nl_.spartner_));
  f.write<double>("/neighbors/static_history", flattenHistory(nl_.shistory_), {nl_.shistory_.size(), 8});
  f.write<uint64_t>("/neighbors/chunk", widen(nl_.chunk_));
  f.write<double>("/neighbors/reference_position", flatten(nl_.xref_), {nl_.xref_.size(), 3});
  f.write<uint64_t>("/neighbors/ids", nl_.ids_);
  f.write<uint64_t>("/neighbors/valid_builds", {nl_.valid() ? 1ull : 0ull, nl_.builds});
  const auto& s = rng_.state();
  f.write<uint64_t>("/rng", {s[0], s[1], s[2], s[3]});
  f.write<uint64_t>("/counters", {step_, generated_, penetrated_, deferred_, nextId_, forcesValid_ ? 1ull : 0ull});
}

void DemSystem::readState(const Hdf5File& f) {
  id_ = f.read<uint64_t>("/particles/id");
  const size_t n = id_.size();
  x_ = unflatten(f.readExact<double>("/particles/position", 3 * n));
  v_ = unflatten(f.readExact<double>("/particles/velocity", 3 * n));
  w_ = unflatten(f.readExact<double>("/particles/angular_velocity", 3 * n));
  resizeParticleArrays();
  f_ = unflatten(f.readExact<double>("/particles/force", 3 * n));
  t_ = unflatten(f.readExact<double>("/particles/torque", 3 * n));
  roll_ = f.readExact<double>("/particles/rolling_resistance", n);
  nl_.start_ = narrow(f.read<uint64_t>("/neighbors/start"));
  nl_.partner_ = narrow(f.read<uint64_t>("/neighbors/partner"));
  nl_.history_ = unflattenHistory(f.readExact<double>("/neighbors/history", 8 * nl_.partner_.size()));
  nl_.sstart_ = narrow(f.read<uint64_t>("/neighbors/static_start"));
  nl_.spartner_ = narrow(f.read<uint64_t>("/neighbors/static_partner"));
  nl_.shistory_ = unflattenHistory(f.readExact<double>("/neighbors/static_history", 8 * nl_.spartner_.size()));
  nl_.chunk_ = narrow(f.read<uint64_t>("/neighbors/chunk"));
  nl_.xref_ = unflatten(f.read<double>("/neighbors/reference_position"));
  nl_.ids_ = f.read<uint64_t>("/neighbors/ids");
  const auto vb = f.readExact<uint64_t>("/neighbors/valid_builds", 2);
  nl_.builds = vb[1];
  if (vb[0]) nl_.markValid();
  else nl_.invalidate();
  if (nl_.chunk_.size() != static_cast<size_t>(threads_) + 1 && nl_.valid())
    throw SetupError(strformat("state was written with %zu threads, this service runs %d; the partition of the pair "
                               "list (and so the last bits of the sums) would differ",
                               nl_.chunk_.size() - 1, threads_));
  const auto r = f.readExact<uint64_t>("/rng", 4);
  rng_.setState({r[0], r[1], r[2], r[3]});
  const auto c = f.readExact<uint64_t>("/counters", 6);
  step_ = c[0];
  generated_ = c[1];
  penetrated_ = c[2];
  deferred_ = c[3];
  nextId_ = c[4];
  forcesValid_ = c[5] != 0;
}

}  // namespace cfddem::dem
