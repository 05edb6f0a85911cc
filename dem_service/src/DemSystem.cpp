#include "cfddem/dem/DemSystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cfddem/common/Strings.hpp"
#include "cfddem/models/EngineSupport.hpp"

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
  sched_.setThreads(threads_);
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
  dragMode_ = protocol::readDragIntegration(d);

  {
    // What this engine implements (EngineSupport.cpp).
    const EngineSupport& self = *findEngine("dem_service");
    const auto& c = d.contact();
    const std::pair<const char*, std::string> chosen[] = {{"normal", c.normal()},
                                                          {"damping", c.damping()},
                                                          {"tangential", c.tangential()},
                                                          {"rolling", c.rolling()},
                                                          {"rolling_adhesion", c.rolling_adhesion()},
                                                          {"lubrication", c.lubrication()},
                                                          {"cohesion", c.cohesion().empty() ? "none" : c.cohesion()}};
    for (const auto& [key, value] : chosen) {
      const std::string problem = supportProblem(self, key, value);
      if (!problem.empty()) throw SetupError(std::string("dem.contact.") + key + ": " + problem);
    }
  }

  try {
    const auto& c = d.contact();
    law_.init(c.normal(), c.damping(), c.tangential(), c.rolling(), c.rolling_adhesion(), c.lubrication());
    law_.restThreshold = c.rolling_rest_threshold();
    law_.criticalRollingDisplacement = c.critical_rolling_displacement();
    law_.lubricationMinGap = c.lubrication_min_gap();
    law_.lubricationMaxGap = c.lubrication_max_gap();
    law_.lubricationViscosity = c.lubrication_viscosity();
    // What would divide by zero in the film force; the ranges are the config factory's.
    if (law_.lubrication != LubricationKind::None &&
        !(law_.lubricationViscosity > 0 && law_.lubricationMinGap > 0 && law_.lubricationMaxGap > law_.lubricationMinGap))
      throw SetupError(strformat("dem.contact.lubrication: needs viscosity > 0 and 0 < lubrication_min_gap < "
                                 "lubrication_max_gap; got %s Pa s, %s m, %s m",
                                 formatDouble(law_.lubricationViscosity).c_str(),
                                 formatDouble(law_.lubricationMinGap).c_str(),
                                 formatDouble(law_.lubricationMaxGap).c_str()));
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

  // ---- domain and static partners: grains then planes
  protocol::DemGeometry geo = protocol::readDemGeometry(d);
  box_ = geo.box;
  faces_ = geo.faces;
  statics_ = std::move(geo.statics);
  for (const StaticPartner& s : statics_) {
    if (s.plane) ps_.push_back(law_.makePair(pm, radius_, wm, 0.0, true, ipw));
    else ps_.push_back(law_.makePair(pm, radius_, gm, s.radius, true, ipg));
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
  for (const auto& p : ps_) reachPS.push_back(std::max(p.reach, p.lubReach));
  nl_.configure(box_, std::max(pp_.reach, pp_.lubReach), reachPS, skin);
  // Positions beyond these need the serial boundary pass (wrap, reflect, remove).
  for (int a = 0; a < 3; ++a) {
    if (box_.periodic[a]) {
      lowLimit_[a] = box_.lo[a];
      highLimit_[a] = box_.hi[a];
      continue;
    }
    lowLimit_[a] = faces_.outlet(2 * a) ? box_.lo[a] : box_.lo[a] + radius_;
    highLimit_[a] = faces_.outlet(2 * a + 1) ? box_.hi[a] : box_.hi[a] - radius_;
  }
  insertion_ = Insertion(protocol::readInsertion(d.insertion()), dt_, radius_, box_, cfg_.seed() ^ 0x5deece66dull);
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
    const Vec3 v = parts_.v[i];
    const double b = parts_.beta[i];
    Vec3 vn;
    if (b > 0) {
      vn = dragRelaxation(dragMode_, v, F, parts_.uf[i], b, m, h);
      parts_.dragImpulse[i] += dragImpulse(v, vn, F, m, h);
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

void DemSystem::applyLubrication(double h, double drift) {
  // The squeeze film, implicit in each pair's normal relative velocity (LubricationReynolds.hpp):
  // after the kick, v_n -> v_n / (1 + h beta / m*) by an equal and opposite impulse; the drift
  // that used the kicked velocity is corrected by the same change times `drift`. One pass, pairs
  // in a fixed order (a pair sees the velocities its predecessors in the pass left).
  const double m = mass_;
  for (const std::vector<FilmPair>& chunk : films_)
    for (const FilmPair& c : chunk) {
      const bool fixed = c.j == kFixedPartner;
      const double vn = dot(fixed ? parts_.v[c.i] : parts_.v[c.i] - parts_.v[c.j], c.n);
      const double mStar = fixed ? m : 0.5 * m;
      const double J = contact::lubricationImpulse(mStar, c.beta, vn, h);
      const Vec3 dv = (J / m) * c.n;
      parts_.v[c.i] += dv;
      parts_.x[c.i] += drift * dv;
      if (!fixed) {
        parts_.v[c.j] -= dv;
        parts_.x[c.j] -= drift * dv;
      }
    }
}

void DemSystem::boundaries() {
  // Periodic wrap, reflection, outlet removal (the faces, Geometry.hpp; serial: it may
  // compact the arrays).
  bool removed = false;
  size_t w = 0;
  for (size_t i = 0; i < parts_.x.size(); ++i) {
    const bool gone = applyFaces(box_, faces_, radius_, true, parts_.x[i], parts_.v[i]);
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
    sched_.invalidate();
  }
  if (sched_.stale()) indexCrossPairs();
}

void DemSystem::indexCrossPairs() {
  sched_.index(nl_, parts_);
  rolling_.resize(chunkCount());
  films_.resize(chunkCount());
}

void DemSystem::computeChunk(size_t c) {
  // The forces on chunk c's particles from its own pairs (a pair is listed under one of its
  // particles); the reaction on a partner in another chunk goes to the pair's slot.
  const size_t b = chunkBegin(c), e = chunkEnd(c);
  // The contacts' rolling limits are kept only for cdt_relative (applyRelativeRolling).
  std::vector<RollingPair>* rollingPairs = law_.rolling == RollingKind::CdtRelative ? &rolling_[c] : nullptr;
  if (rollingPairs) rollingPairs->clear();
  // The pairs across a lubricating film (empty without lubrication).
  std::vector<FilmPair>& lubricated = films_[c];
  lubricated.clear();
  const Vec3 mg = mass_ * gravity_;
  for (size_t i = b; i < e; ++i) {
    parts_.f[i] = mg + parts_.fp[i];
    parts_.t[i] = Vec3{};
    parts_.roll[i] = 0.0;
  }
  // A new contact forms from the overlap deltaForm (0, or EDEM JKR's delta_c < 0).
  const double touch2 = (2.0 * radius_ - pp_.deltaForm) * (2.0 * radius_ - pp_.deltaForm);
  const double reach2 = pp_.reach * pp_.reach;
  const double lubReach2 = pp_.lubReach * pp_.lubReach;  // 0 without lubrication
  ContactResult out;
  const Vec3 zero{};
  // A partner of another home is read from its ghost (the same values).
  const bool ghosts = sched_.hasGhosts();
  for (size_t i = b; i < e; ++i) {
    const Vec3 xi = parts_.x[i], vi = parts_.v[i], wi = parts_.w[i];
    // Reactions from earlier particles of this chunk are already in parts_.f[i].
    Vec3 fi = parts_.f[i], ti = parts_.t[i];
    double ri = parts_.roll[i];
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k) {
      const uint32_t j = nl_.partner(k);
      const uint32_t slot = sched_.slot(k);
      if (slot != ChunkSchedule::kNoSlot) sched_.reaction(slot).on = 0;
      const uint32_t g = ghosts ? sched_.pairGhost(k) : ChunkSchedule::kNoSlot;
      const Vec3& xj = g == ChunkSchedule::kNoSlot ? parts_.x[j] : sched_.ghost(g).x;
      ContactHistory& h = nl_.history(k);
      const Vec3 r = box_.minimumImage(xj - xi);
      const double r2 = norm2(r);
      // Cheap rejection before the square root: not within forming range, not held by
      // adhesion, and not within the lubrication film's reach.
      const bool contactRange = r2 < (h.alive != 0.0 ? reach2 : touch2);
      if (!contactRange) {
        if (h.alive != 0.0) h = ContactHistory{};
        if (r2 >= lubReach2) continue;
      }
      const double dist = std::sqrt(r2);
      const Vec3& vj = g == ChunkSchedule::kNoSlot ? parts_.v[j] : sched_.ghost(g).v;
      const Vec3& wj = g == ChunkSchedule::kNoSlot ? parts_.w[j] : sched_.ghost(g).w;
      if (contactRange && law_.evaluate(pp_, r, dist, vi - vj, wi, wj, dt_, h, out)) {
        if (rollingPairs && out.rollLimit > 0)
          rollingPairs->push_back({static_cast<uint32_t>(i), j, out.normal, out.rollLimit, pp_.Ii, pp_.Ij});
        fi += out.force;
        ti += out.torqueI;
        ri += out.rollI;
        // The impact speed: the approach of the first touching contact (overlap >= 0); the
        // partner's across chunks travels in the slot (a float: a read-out, not state).
        const bool touching = out.overlap >= 0;
        if (touching && parts_.impactSpeed[i] < 0) parts_.impactSpeed[i] = std::fabs(out.approach);
        if (slot == ChunkSchedule::kNoSlot) {
          parts_.f[j] -= out.force;
          parts_.t[j] += out.torqueJ;
          parts_.roll[j] += out.rollJ;
          if (touching && parts_.impactSpeed[j] < 0) parts_.impactSpeed[j] = std::fabs(out.approach);
        } else {
          ChunkSchedule::Reaction& q = sched_.reaction(slot);
          q.force = -out.force;
          q.torque = out.torqueJ;
          q.roll = out.rollJ;
          q.on = 1;
          q.approach = touching ? static_cast<float>(std::fabs(out.approach)) : -1.0f;
        }
      }
      if (r2 < lubReach2) {
        // The squeeze film across the gap (LubricationReynolds.hpp), applied after the kick.
        const double beta = contact::lubricationCoefficient(pp_, dist - 2.0 * radius_);
        if (beta > 0) lubricated.push_back({static_cast<uint32_t>(i), j, (1.0 / dist) * r, beta});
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
      const bool contactRange = r2 < (h.alive != 0.0 ? p.reach * p.reach : touch * touch);
      if (!contactRange) {
        if (h.alive != 0.0) h = ContactHistory{};
        if (r2 >= p.lubReach * p.lubReach) continue;
      }
      const double dist = std::sqrt(r2);
      if (contactRange && law_.evaluate(p, r, dist, vi, wi, zero, dt_, h, out)) {
        if (rollingPairs && out.rollLimit > 0)
          rollingPairs->push_back({static_cast<uint32_t>(i), kFixedPartner, out.normal, out.rollLimit, p.Ii, 0.0});
        fi += out.force;
        ti += out.torqueI;
        ri += out.rollI;
        if (out.overlap >= 0 && parts_.impactSpeed[i] < 0) parts_.impactSpeed[i] = std::fabs(out.approach);
      }
      if (r2 < p.lubReach * p.lubReach) {
        const double beta = contact::lubricationCoefficient(p, dist - p.Ri - p.Rj);
        if (beta > 0) lubricated.push_back({static_cast<uint32_t>(i), kFixedPartner, (1.0 / dist) * r, beta});
      }
    }
    parts_.f[i] = fi;
    parts_.t[i] = ti;
    parts_.roll[i] = ri;
  }
}

void DemSystem::gatherChunk(size_t c) {
  sched_.forEachReceiver(c, [&](uint32_t j, uint32_t first, uint32_t last) {
    Vec3 f = parts_.f[j], t = parts_.t[j];
    double r = parts_.roll[j];
    for (uint32_t q = first; q < last; ++q) {
      const ChunkSchedule::Reaction& in = sched_.inReaction(q);
      if (!in.on) continue;
      f += in.force;
      t += in.torque;
      r += in.roll;
      if (in.approach >= 0 && parts_.impactSpeed[j] < 0) parts_.impactSpeed[j] = in.approach;
    }
    parts_.f[j] = f;
    parts_.t[j] = t;
    parts_.roll[j] = r;
  });
}

/// What the schedule's lock-step loop calls (ChunkSchedule::run): velocity Verlet in leapfrog
/// form inside a run. The closing half-kick of a step and the opening half-kick of the next
/// use the same forces and are done as one kick; the run starts and ends with a half-kick, so
/// velocities are synchronous at run boundaries (the coupling windows). With the drag
/// integrated exactly the two forms coincide.
struct DemSystem::StepWork {
  DemSystem& d;
  uint64_t first;  // the run's first global step
  bool relativeRolling;

  /// Gathers the last forces' reactions, kicks and drifts.
  std::pair<double, int> kick(size_t c, uint64_t s) {
    if (s > 0) d.gatherChunk(c);
    return d.kickDrift(d.chunkBegin(c), d.chunkEnd(c), s == 0 ? 0.5 * d.dt_ : d.dt_);
  }
  bool serialDue(uint64_t s) const { return !d.nl_.valid() || d.insertion_.due(first + s); }
  bool moved(double maxDisp2) const { return maxDisp2 > 0.25 * d.nl_.skin() * d.nl_.skin(); }
  bool lubricated;
  bool everyStep() const { return relativeRolling || lubricated; }
  void serial(uint64_t s, bool due) {
    // The cdt_relative and the film impulses belong to this kick: before the next forces, and
    // before boundaries() may renumber the particles the contacts name.
    if (relativeRolling) d.applyRelativeRolling(s == 0 ? 0.5 * d.dt_ : d.dt_);
    if (lubricated) d.applyLubrication(s == 0 ? 0.5 * d.dt_ : d.dt_, d.dt_);
    if (!due) return;
    d.boundaries();
    d.insertion_.insert(first + s, d.parts_.x, d.statics_, [this](const Vec3& x, const Vec3& v) { d.addParticle(x, v); });
    d.ensureNeighbors();
    d.sched_.ensureHomes(d.nl_, d.parts_);
  }
  void force(size_t c) { d.computeChunk(c); }
  void finish(size_t c) {
    d.gatherChunk(c);
    d.halfKick(d.chunkBegin(c), d.chunkEnd(c), 0.5 * d.dt_);
  }
};

void DemSystem::run(uint64_t steps) {
  if (steps == 0) return;
  const size_t nt = static_cast<size_t>(threads_);
  if ((sched_.stale() || sched_.homes().size() != nt + 1) && nl_.valid() && nl_.particles() == parts_.size())
    indexCrossPairs();
  sched_.ensureHomes(nl_, parts_);
  // The particles may have been set between runs (a restore, a test): the ghosts from them.
  sched_.exportGhosts(parts_, 0, chunkCount());
  if (!forcesValid_) {
    ensureNeighbors();
    sched_.ensureHomes(nl_, parts_);
    for (size_t c = 0; c < chunkCount(); ++c) computeChunk(c);
    for (size_t c = 0; c < chunkCount(); ++c) gatherChunk(c);
    forcesValid_ = true;
  }
  const uint64_t first = step_;
  const bool relativeRolling = law_.rolling == RollingKind::CdtRelative;
  const bool lubricated = law_.lubrication != LubricationKind::None;
  StepWork work{*this, first, relativeRolling, lubricated};
  sched_.run(steps, parts_, work);
  if (relativeRolling) applyRelativeRolling(0.5 * dt_);
  if (lubricated) applyLubrication(0.5 * dt_, 0.0);  // the closing half-kick: no drift after it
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
