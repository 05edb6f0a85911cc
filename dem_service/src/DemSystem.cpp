#include "DemSystem.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "cfddem/common/SpinBarrier.hpp"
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
  inertia_ = 0.4 * mass_ * radius_ * radius_;  // I = 2/5 m R^2 (docs/physics.md §1)
  gravity_ = toVec(d.gravity());
  fluidForces_ = d.fluid_forces();
  if (d.drag_integration() == "implicit") dragMode_ = DragIntegration::Implicit;
  else if (d.drag_integration() == "exponential") dragMode_ = DragIntegration::Exponential;
  else throw SetupError("drag_integration: unknown '" + d.drag_integration() + "'; expected exponential|implicit");

  if (!d.contact().cohesion().empty())
    throw SetupError("dem.contact.cohesion: '" + d.contact().cohesion() +
                     "' is not a dem_service model (LIGGGHTS' SJKR cohesion: run it with services.dem.command: "
                     "[dem_liggghts]; dem_service's adhesion is normal jkr)");

  try {
    const auto& c = d.contact();
    law_.init(c.normal(), c.damping(), c.tangential(), c.rolling());
    law_.restThreshold = c.rolling_rest_threshold();
    law_.setOptions(c.rolling_load(), c.sliding_load(), c.jkr_variant());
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

  // ---- time step against the Rayleigh time (docs/physics.md §5)
  const double tR = kernels::rayleighTimeStep(radius_, pm.density, pm.G, pm.nu);
  const double frac = d.rayleigh_fraction_warn();
  if (dt_ > frac * tR)
    warnings_.push_back(strformat("dt_dem = %s s exceeds %s of the Rayleigh time step %s s", formatDouble(dt_).c_str(),
                                  formatDouble(frac).c_str(), formatDouble(tR).c_str()));

  // ---- neighbour lists
  const double skin = d.neighbor_skin();
  std::vector<double> reachPS;
  for (const auto& p : ps_) reachPS.push_back(p.reach);
  nl_.configure(box_, pp_.reach, reachPS, skin);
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
  insertion_ = Insertion(d.insertion(), dt_, radius_, box_, cfg_.seed() ^ 0x5deece66dull);
}

// ------------------------------------------------------------------ particles

uint64_t DemSystem::addParticle(const Vec3& x, const Vec3& v, const Vec3& w) {
  const uint64_t id = nextId_++;
  parts_.append(id, x, v, w);
  nl_.invalidate();
  forcesValid_ = false;
  return id;
}

// ------------------------------------------------------------------ time stepping

void DemSystem::halfKick(size_t begin, size_t end, double h) {
  const double m = mass_, invI = 1.0 / inertia_;
  for (size_t i = begin; i < end; ++i) {
    const Vec3 F = parts_.f[i];
    Vec3 v = parts_.v[i];
    const double b = parts_.beta[i];
    Vec3 vn;
    if (b > 0) {
      if (dragMode_ == DragIntegration::Exponential) {
        // Exact solution of m dv/dt = F + beta (u - v) over h with F, u, beta held (docs/physics.md §2).
        const double z = b * h / m;
        const double e1 = -std::expm1(-z);
        const double phi = z > 1e-12 ? e1 / z : 1.0 - 0.5 * z;
        vn = v + e1 * (parts_.uf[i] - v) + (h / m * phi) * F;
      } else {
        // Implicit Euler: v' = (v + h/m (F + beta u)) / (1 + h beta / m) (docs/physics.md §2).
        vn = (1.0 / (1.0 + h * b / m)) * (v + (h / m) * (F + b * parts_.uf[i]));
      }
      parts_.dragImpulse[i] += m * (vn - v) - h * F;
    } else {
      vn = v + (h / m) * F;
    }
    parts_.v[i] = vn;
    // Rotation: contact torques, then the per-body CDT rolling resistance as a friction
    // impulse that can stop the rotation but never reverse it (no chatter at rest).
    Vec3 w = parts_.w[i] + (h * invI) * parts_.t[i];
    const double r = parts_.roll[i];
    if (r > 0) {
      const double wn = norm(w);
      const double dw = h * r * invI;
      if (wn <= dw || wn < law_.restThreshold) w = Vec3{};
      else w = (1.0 - dw / wn) * w;
    }
    parts_.w[i] = w;
  }
}

void DemSystem::applyRelativeRolling(double h) {
  // cdt_relative (docs/physics.md §1): after the kick, each contact's limit acts on the
  // pair's relative rolling spin as a friction impulse of at most h mu_r F_load R*, which
  // stops that spin but never reverses it. One pass, contacts in a fixed order (a contact
  // sees the spins its predecessors in the pass left).
  for (const std::vector<RollingPair>& chunk : rolling_)
    for (const RollingPair& c : chunk) {
      const bool fixed = c.j == kFixedPartner;
      const Vec3 wj = fixed ? Vec3{} : parts_.w[c.j];
      const Vec3 wr = relativeRollingSpin(parts_.w[c.i], wj, c.n);
      const double wn = norm(wr);
      if (!(wn > 0)) continue;
      const double Ired = fixed ? c.Ii : c.Ii * c.Ij / (c.Ii + c.Ij);
      const double L = contact::cdtRelativeImpulse(c.limit, Ired, wn, h, law_.restThreshold);
      const Vec3 dir = (1.0 / wn) * wr;
      parts_.w[c.i] -= (L / c.Ii) * dir;
      if (!fixed) parts_.w[c.j] += (L / c.Ij) * dir;
    }
}

void DemSystem::boundaries() {
  // Periodic wrap, reflection, outlet removal (serial: it may compact the arrays).
  bool removed = false;
  size_t w = 0;
  for (size_t i = 0; i < parts_.x.size(); ++i) {
    Vec3& x = parts_.x[i];
    Vec3& v = parts_.v[i];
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
    if (w != i) parts_.move(i, w);
    ++w;
  }
  if (removed) {
    parts_.resize(w);
    nl_.invalidate();
  }
}

void DemSystem::ensureNeighbors() {
  if (nl_.needsRebuild(parts_.x)) {
    // Space-filling-curve order before each build, so that a chunk of consecutive particles
    // is a compact region and few contacts cross between chunks.
    const std::vector<uint32_t> order = nl_.spatialOrder(parts_.x, parts_.id);
    bool identity = true;
    for (size_t i = 0; i < order.size() && identity; ++i) identity = order[i] == i;
    if (!identity) parts_.permute(order);
    nl_.build(parts_.x, parts_.id, statics_);
    crossStale_ = true;
  }
  if (crossStale_) indexCrossPairs();
}

void DemSystem::indexCrossPairs() {
  const size_t n = parts_.size();
  const size_t chunks = chunkCount();
  const uint32_t pairs = n > 0 ? nl_.pairEnd(n - 1) : 0;
  // The home ranges, balanced by each chunk's particles and pairs.
  const size_t nt = static_cast<size_t>(std::max(threads_, 1));
  home_.assign(nt + 1, 0);
  if (nt > 1 && chunks > 0) {
    std::vector<uint64_t> cum(chunks + 1, 0);
    for (size_t c = 0; c < chunks; ++c) {
      const size_t b = chunkBegin(c), e = chunkEnd(c);
      cum[c + 1] = cum[c] + 2 * (e - b) + (nl_.pairEnd(e - 1) - nl_.pairBegin(b)) +
                   (nl_.staticEnd(e - 1) - nl_.staticBegin(b));
    }
    for (size_t t = 1; t < nt; ++t) {
      const uint64_t target = cum[chunks] * t / nt;
      const size_t c = static_cast<size_t>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
      home_[t] = static_cast<uint32_t>(std::clamp(c, static_cast<size_t>(home_[t - 1]), chunks));
    }
  }
  home_[nt] = static_cast<uint32_t>(chunks);
  std::vector<uint32_t> homeOfChunk(chunks, 0);
  for (size_t t = 0; t < nt; ++t)
    for (uint32_t c = home_[t]; c < home_[t + 1]; ++c) homeOfChunk[c] = static_cast<uint32_t>(t);
  auto homeOf = [&](size_t particle) { return homeOfChunk[particle / kChunkParticles]; };
  // Slots of the cross-chunk pairs: those within one home first, then those whose partner
  // lies in another home, grouped by the partner's home (the range its thread gathers from
  // and prefetches), each group in pair order.
  crossSlot_.assign(pairs, kNoSlot);
  inStart_.assign(n + 1, 0);
  std::vector<uint32_t> perHome(nt + 1, 0);
  // A pair across homes is also across chunks; its partner gets a ghost (numbered below).
  std::vector<uint32_t> ghostIndex(nt > 1 ? n : 0, kNoSlot);
  uint32_t slots = 0;
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k) {
      const uint32_t j = nl_.partner(k);
      if (i / kChunkParticles == j / kChunkParticles) continue;
      ++slots;
      ++inStart_[j + 1];
      if (homeOf(j) != homeOf(i)) {
        ++perHome[homeOf(j) + 1];
        ghostIndex[j] = 0;
      }
    }
  crossHomeStart_.assign(nt + 1, 0);
  uint32_t next = slots;
  for (size_t t = nt; t-- > 0;) next -= perHome[t + 1];
  for (size_t t = 0; t < nt; ++t) {
    crossHomeStart_[t] = next;
    next += perHome[t + 1];
  }
  crossHomeStart_[nt] = next;
  std::vector<uint32_t> fillHome(crossHomeStart_.begin(), crossHomeStart_.end() - 1);
  uint32_t within = 0;
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k) {
      const uint32_t j = nl_.partner(k);
      if (i / kChunkParticles == j / kChunkParticles) continue;
      crossSlot_[k] = homeOf(j) == homeOf(i) ? within++ : fillHome[homeOf(j)]++;
    }
  for (size_t j = 0; j < n; ++j) inStart_[j + 1] += inStart_[j];
  inSlot_.resize(slots);
  std::vector<uint32_t> fill(inStart_.begin(), inStart_.end() - 1);
  // Each particle's slots in pair order: the order gatherChunk adds them (the same for every
  // thread count, whatever numbers the slots have).
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k)
      if (crossSlot_[k] != kNoSlot) inSlot_[fill[nl_.partner(k)]++] = crossSlot_[k];
  // Per chunk, the particles that receive any slot (gatherChunk visits only these).
  recvStart_.assign(chunks + 1, 0);
  receivers_.clear();
  for (size_t c = 0; c < chunks; ++c) {
    for (size_t j = chunkBegin(c); j < chunkEnd(c); ++j)
      if (inStart_[j + 1] > inStart_[j]) receivers_.push_back(static_cast<uint32_t>(j));
    recvStart_[c + 1] = static_cast<uint32_t>(receivers_.size());
  }
  cross_.assign(slots, Reaction{});
  rolling_.resize(chunks);
  // The ghosts: the particles that a pair of another home reads, in index order.
  pairGhost_.assign(nt > 1 ? pairs : 0, kNoSlot);
  ghostOf_.clear();
  ghostStart_.assign(chunks + 1, 0);
  for (size_t j = 0; j < ghostIndex.size(); ++j)
    if (ghostIndex[j] != kNoSlot) {
      ghostIndex[j] = static_cast<uint32_t>(ghostOf_.size());
      ghostOf_.push_back(static_cast<uint32_t>(j));
      ++ghostStart_[j / kChunkParticles + 1];
    }
  for (size_t c = 0; c < chunks; ++c) ghostStart_[c + 1] += ghostStart_[c];
  // The pairs across homes hold the last slots (crossSlot_ >= crossHomeStart_[0]).
  if (nt > 1)
    for (uint32_t k = 0; k < pairs; ++k)
      if (crossSlot_[k] != kNoSlot && crossSlot_[k] >= crossHomeStart_.front()) pairGhost_[k] = ghostIndex[nl_.partner(k)];
  ghost_.resize(ghostOf_.size());
  exportGhosts(0, chunks);
  crossStale_ = false;
}

void DemSystem::prefetchShared(int tid, bool kickPhase) const {
  // The lines another core wrote since this core last read them, requested all at once
  // (instead of one miss after another where the loop meets them): at the kick, the reactions
  // other homes left for this home's particles and, for writing, this home's ghosts; at the
  // forces, the ghosts of other homes and, for writing, the slots this home's pairs fill for
  // other homes.
  if (ghost_.empty()) return;
  const size_t t = static_cast<size_t>(tid);
  auto lines = [](const void* begin, const void* end, bool write) {
    for (const char* p = static_cast<const char*>(begin); p < static_cast<const char*>(end); p += 64) {
      if (write) __builtin_prefetch(p, 1, 3);
      else __builtin_prefetch(p, 0, 3);
    }
  };
  const Reaction* r = cross_.data();
  const Kinematics* g = ghost_.data();
  const uint32_t g0 = ghostStart_[home_[t]], g1 = ghostStart_[home_[t + 1]];
  if (kickPhase) {
    lines(r + crossHomeStart_[t], r + crossHomeStart_[t + 1], false);
    lines(g + g0, g + g1, true);  // this home's ghosts, which the kick rewrites
    return;
  }
  lines(g, g + g0, false);
  lines(g + g1, g + ghost_.size(), false);
  lines(r + crossHomeStart_.front(), r + crossHomeStart_[t], true);
  lines(r + crossHomeStart_[t + 1], r + crossHomeStart_.back(), true);
}

void DemSystem::ensureHomes() {
  const size_t chunks = chunkCount(), nt = static_cast<size_t>(std::max(threads_, 1));
  const bool indexed = !crossStale_ && nl_.valid() && nl_.particles() == parts_.size();
  if (indexed && home_.size() == nt + 1 && home_.back() == chunks) return;
  // Not indexed for these particles (no valid neighbour list yet): uniform shares and no
  // ghosts (the force pass runs only after a build, which indexes the pairs).
  home_.assign(nt + 1, 0);
  for (size_t t = 0; t <= nt; ++t) home_[t] = static_cast<uint32_t>(chunks * t / nt);
  pairGhost_.clear();
  ghostOf_.clear();
  ghostStart_.assign(chunks + 1, 0);
  ghost_.clear();
  crossHomeStart_.clear();
}

void DemSystem::exportGhosts(size_t c0, size_t c1) {
  if (ghost_.empty()) return;
  c1 = std::min(c1, ghostStart_.size() - 1);
  for (size_t c = c0; c < c1; ++c)
    for (uint32_t g = ghostStart_[c]; g < ghostStart_[c + 1]; ++g) {
      const uint32_t j = ghostOf_[g];
      ghost_[g] = Kinematics{parts_.x[j], parts_.v[j], parts_.w[j]};
    }
}

void DemSystem::computeChunk(size_t c) {
  // The forces on chunk c's particles from its own pairs (a pair is listed under one of its
  // particles); the reaction on a partner in another chunk goes to the pair's slot.
  const size_t b = chunkBegin(c), e = chunkEnd(c);
  // The contacts' rolling limits are kept only for cdt_relative (applyRelativeRolling).
  std::vector<RollingPair>* rollingPairs = law_.rolling == RollingKind::CdtRelative ? &rolling_[c] : nullptr;
  if (rollingPairs) rollingPairs->clear();
  const Vec3 mg = mass_ * gravity_;
  for (size_t i = b; i < e; ++i) {
    parts_.f[i] = mg + parts_.fp[i];
    parts_.t[i] = Vec3{};
    parts_.roll[i] = 0.0;
  }
  // A new contact forms from the overlap deltaForm (0, or EDEM JKR's delta_c < 0).
  const double touch2 = (2.0 * radius_ - pp_.deltaForm) * (2.0 * radius_ - pp_.deltaForm);
  const double reach2 = pp_.reach * pp_.reach;
  ContactResult out;
  const Vec3 zero{};
  // A partner of another home is read from its ghost (the same values).
  const bool ghosts = !pairGhost_.empty();
  for (size_t i = b; i < e; ++i) {
    const Vec3 xi = parts_.x[i], vi = parts_.v[i], wi = parts_.w[i];
    // Reactions from earlier particles of this chunk are already in parts_.f[i].
    Vec3 fi = parts_.f[i], ti = parts_.t[i];
    double ri = parts_.roll[i];
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k) {
      const uint32_t j = nl_.partner(k);
      const uint32_t slot = crossSlot_[k];
      if (slot != kNoSlot) cross_[slot].on = 0;
      const uint32_t g = ghosts ? pairGhost_[k] : kNoSlot;
      const Vec3& xj = g == kNoSlot ? parts_.x[j] : ghost_[g].x;
      ContactHistory& h = nl_.history(k);
      const Vec3 r = box_.minimumImage(xj - xi);
      const double r2 = norm2(r);
      // Cheap rejection before the square root: not within forming range, not held by adhesion.
      if (r2 >= (h.alive != 0.0 ? reach2 : touch2)) {
        if (h.alive != 0.0) h = ContactHistory{};
        continue;
      }
      const double dist = std::sqrt(r2);
      const Vec3& vj = g == kNoSlot ? parts_.v[j] : ghost_[g].v;
      const Vec3& wj = g == kNoSlot ? parts_.w[j] : ghost_[g].w;
      if (!law_.evaluate(pp_, r, dist, vi - vj, wi, wj, dt_, h, out)) continue;
      if (rollingPairs && out.rollLimit > 0)
        rollingPairs->push_back({static_cast<uint32_t>(i), j, out.normal, out.rollLimit, pp_.Ii, pp_.Ij});
      fi += out.force;
      ti += out.torqueI;
      ri += out.rollI;
      if (slot == kNoSlot) {
        parts_.f[j] -= out.force;
        parts_.t[j] += out.torqueJ;
        parts_.roll[j] += out.rollJ;
      } else {
        Reaction& q = cross_[slot];
        q.force = -out.force;
        q.torque = out.torqueJ;
        q.roll = out.rollJ;
        q.on = 1;
      }
    }
    for (uint32_t k = nl_.staticBegin(i); k < nl_.staticEnd(i); ++k) {
      const uint32_t sidx = nl_.staticPartner(k);
      const StaticPartner& sp = statics_[sidx];
      const PairParams& p = ps_[sidx];
      ContactHistory& h = nl_.staticHistory(k);
      Vec3 r;
      if (sp.plane) r = Vec3{0.0, 0.0, sp.z0 - xi.z};
      else r = box_.minimumImage(sp.centre - xi);
      const double r2 = norm2(r);
      const double touch = p.Ri + p.Rj - p.deltaForm;
      if (r2 >= (h.alive != 0.0 ? p.reach * p.reach : touch * touch)) {
        if (h.alive != 0.0) h = ContactHistory{};
        continue;
      }
      const double dist = std::sqrt(r2);
      if (!law_.evaluate(p, r, dist, vi, wi, zero, dt_, h, out)) continue;
      if (rollingPairs && out.rollLimit > 0)
        rollingPairs->push_back({static_cast<uint32_t>(i), kFixedPartner, out.normal, out.rollLimit, p.Ii, 0.0});
      fi += out.force;
      ti += out.torqueI;
      ri += out.rollI;
    }
    parts_.f[i] = fi;
    parts_.t[i] = ti;
    parts_.roll[i] = ri;
  }
}

void DemSystem::gatherChunk(size_t c) {
  for (uint32_t q0 = recvStart_[c]; q0 < recvStart_[c + 1]; ++q0) {
    const uint32_t j = receivers_[q0];
    Vec3 f = parts_.f[j], t = parts_.t[j];
    double r = parts_.roll[j];
    for (uint32_t q = inStart_[j]; q < inStart_[j + 1]; ++q) {
      const Reaction& in = cross_[inSlot_[q]];
      if (!in.on) continue;
      f += in.force;
      t += in.torque;
      r += in.roll;
    }
    parts_.f[j] = f;
    parts_.t[j] = t;
    parts_.roll[j] = r;
  }
}

namespace {
/// The chunks [lo, hi) not yet taken in one segment of a phase, packed in one word so that
/// two threads can take from its two ends; on its own cache line.
struct alignas(64) Segment {
  std::atomic<uint64_t> range{0};
  void reset(size_t lo, size_t hi) { range.store((static_cast<uint64_t>(hi) << 32) | lo, std::memory_order_relaxed); }
};

/// The force phase's chunks, in one segment per pair of threads (a lone last thread has its
/// own): the home ranges of threads 2p and 2p + 1. The even thread takes chunks upward from
/// the segment's start and the odd one downward from its end until they meet, each first
/// taking its whole home range at once: a thread computes its own chunks (their particles
/// stay in its core's cache), and one that comes free early takes its partner's last ones,
/// one at a time, instead of waiting. Which thread runs a chunk changes no bit.
class Phase {
 public:
  Phase(int threads, const std::vector<uint32_t>& home)
      : nt_(threads), home_(home), seg_(static_cast<size_t>((threads + 1) / 2)) {}
  /// By the segment's even thread, while no thread takes from this phase.
  void reset(int tid) {
    if (tid % 2 != 0) return;
    const auto [lo, hi] = bounds(tid);
    seg_[static_cast<size_t>(tid / 2)].reset(lo, hi);
  }
  void resetAll() {
    for (int t = 0; t < nt_; t += 2) reset(t);
  }
  /// The chunks of tid's segment, its own end first.
  template <class Work>
  void take(int tid, Work&& work) {
    std::atomic<uint64_t>& r = seg_[static_cast<size_t>(tid / 2)].range;
    const bool up = tid % 2 == 0;
    const size_t homeEnd = home_[static_cast<size_t>(tid) + (up ? 1 : 0)];  // the home bound inside the segment
    uint64_t cur = r.load(std::memory_order_relaxed);
    bool first = true;
    for (;;) {
      const uint64_t lo = cur & 0xffffffffu, hi = cur >> 32;
      if (lo >= hi) return;
      uint64_t n = 1;
      if (first) n = std::max<uint64_t>(1, up ? (homeEnd > lo ? homeEnd - lo : 0) : (hi > homeEnd ? hi - homeEnd : 0));
      n = std::min<uint64_t>(n, hi - lo);
      const uint64_t next = up ? (hi << 32) | (lo + n) : ((hi - n) << 32) | lo;
      if (!r.compare_exchange_weak(cur, next, std::memory_order_relaxed)) continue;
      first = false;
      if (up) {
        for (uint64_t c = lo; c < lo + n; ++c) work(static_cast<size_t>(c));
      } else {
        for (uint64_t c = hi; c-- > hi - n;) work(static_cast<size_t>(c));
      }
      cur = r.load(std::memory_order_relaxed);
    }
  }

 private:
  /// The chunks of tid's segment: the home ranges of threads 2p and 2p + 1 (p = tid / 2).
  std::pair<size_t, size_t> bounds(int tid) const {
    const size_t first = static_cast<size_t>(tid / 2 * 2), nt = static_cast<size_t>(nt_);
    return {home_[first], home_[std::min(first + 2, nt)]};
  }
  int nt_;
  const std::vector<uint32_t>& home_;
  std::vector<Segment> seg_;
};
}  // namespace

void DemSystem::run(uint64_t steps) {
  if (steps == 0) return;
  const int nt = threads_;
  if ((crossStale_ || home_.size() != static_cast<size_t>(nt) + 1) && nl_.valid() && nl_.particles() == parts_.size())
    indexCrossPairs();
  ensureHomes();
  // The particles may have been set between runs (a restore, a test): the ghosts from them.
  exportGhosts(0, chunkCount());
  if (!forcesValid_) {
    ensureNeighbors();
    ensureHomes();
    for (size_t c = 0; c < chunkCount(); ++c) computeChunk(c);
    for (size_t c = 0; c < chunkCount(); ++c) gatherChunk(c);
    forcesValid_ = true;
  }
  std::vector<ThreadSlot> slots(static_cast<size_t>(nt));
  SpinBarrier barrier(nt);
  // The chunks of the force phase (home ranges first, then whatever a free thread can take);
  // its segments are reset during the kick phase (between two barriers that no thread
  // crosses while it takes from them) and again after the serial part (which may change the
  // particle count and the homes). Each thread kicks its home range.
  Phase forcePhase(nt, home_);
  const uint64_t first = step_;
  const bool relativeRolling = law_.rolling == RollingKind::CdtRelative;
  // Velocity Verlet in leapfrog form inside a run: the closing half-kick of a step and the
  // opening half-kick of the next use the same forces and are done as one kick; the run
  // starts and ends with a half-kick, so velocities are synchronous at run boundaries
  // (the coupling windows). With the drag integrated exactly the two forms coincide.
#pragma omp parallel num_threads(nt)
  {
    const int tid = omp_get_thread_num();
    int sense = 0;
    for (uint64_t s = 0; s < steps; ++s) {
      forcePhase.reset(tid);
      // Gather the last forces' reactions, kick and drift, chunk by chunk, and write the
      // ghosts; note whether the serial part must run.
      double md = 0;
      int outside = 0;
      const size_t h0 = home_[static_cast<size_t>(tid)], h1 = home_[static_cast<size_t>(tid) + 1];
      if (s > 0) prefetchShared(tid, true);
      for (size_t c = h0; c < h1; ++c) {
        if (s > 0) gatherChunk(c);
        const auto [m, o] = kickDrift(chunkBegin(c), chunkEnd(c), s == 0 ? 0.5 * dt_ : dt_);
        exportGhosts(c, c + 1);
        md = std::max(md, m);
        outside |= o;
      }
      slots[static_cast<size_t>(tid)].maxDisp2 = md;
      slots[static_cast<size_t>(tid)].outside = outside;
      // Read before the barrier: after it, thread 0 may already be rebuilding the neighbour
      // list and inserting (the serial part below). A thread that read them after that would
      // take another decision, skip the serial part's barrier and compute forces during the
      // rebuild (issue 11; the ThreadSanitizer test tsan_dem_threads).
      bool serial = !nl_.valid() || insertion_.due(first + s);
      barrier.wait(sense, tid);
      double mdAll = 0;
      for (const auto& sl : slots) {
        if (sl.outside) serial = true;
        mdAll = std::max(mdAll, sl.maxDisp2);
      }
      if (mdAll > 0.25 * nl_.skin() * nl_.skin()) serial = true;
      if (serial || relativeRolling) {
        // Every thread reached the same decision from the same slots.
        if (tid == 0) {
          // The cdt_relative impulses belong to this kick: before the next forces, and before
          // boundaries() may renumber the particles the contacts name.
          if (relativeRolling) applyRelativeRolling(s == 0 ? 0.5 * dt_ : dt_);
          if (serial) {
            boundaries();
            insertion_.insert(first + s, parts_.x, statics_,
                              [this](const Vec3& x, const Vec3& v) { addParticle(x, v); });
            ensureNeighbors();
            ensureHomes();
            forcePhase.resetAll();
          }
          // Both may have changed particles after their kick: the ghosts again.
          exportGhosts(0, chunkCount());
        }
        barrier.wait(sense, tid);
      }
      prefetchShared(tid, false);
      forcePhase.take(tid, [&](size_t c) { computeChunk(c); });
      barrier.wait(sense, tid);
    }
    for (size_t c = home_[static_cast<size_t>(tid)]; c < home_[static_cast<size_t>(tid) + 1]; ++c) {
      gatherChunk(c);
      halfKick(chunkBegin(c), chunkEnd(c), 0.5 * dt_);
    }
  }
  if (relativeRolling) applyRelativeRolling(0.5 * dt_);
  // The last force pass saw every particle, those inserted during the run included (an
  // insertion clears the flag): the next run kicks with these forces, as after any other
  // window, instead of a second pass at the same positions that would advance the
  // tangential springs by one step twice.
  forcesValid_ = true;
  step_ = first + steps;
}

std::pair<double, int> DemSystem::kickDrift(size_t b, size_t e, double h) {
  halfKick(b, e, h);
  double md = 0;
  int outside = 0;
  const bool haveRef = nl_.hasReference(parts_.x.size());
  for (size_t i = b; i < e; ++i) {
    const Vec3 dx = dt_ * parts_.v[i];
    Vec3& x = parts_.x[i];
    x += dx;
    for (int a = 0; a < 3; ++a)
      if (x[a] < lowLimit_[a] || x[a] > highLimit_[a]) outside = 1;
    if (haveRef) md = std::max(md, norm2(box_.minimumImage(x - nl_.reference(i))));
  }
  return {md, outside};
}

}  // namespace cfddem::dem
