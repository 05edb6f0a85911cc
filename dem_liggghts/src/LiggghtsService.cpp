#include "cfddem/liggghts/LiggghtsService.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "InputScript.hpp"
#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/SetupError.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Completeness.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/SchemaFile.hpp"
#include "cfddem/protocol/StateFile.hpp"

namespace cfddem::lig {

using dem::SetupError;
using protocol::ServiceError;
namespace schema = protocol::schema;

namespace {

Vec3 toVec(const pb::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The grains are frozen atoms (not integrated) of this density times the particles': the
// particle-grain reduced mass m* = m_p m_g / (m_p + m_g) is then m_p to 1e-12, dem_service's
// infinite grain mass.
constexpr double kGrainDensityFactor = 1e12;

void trampoline(void* self, int64_t, int nlocal, int* tags, double**, double** fext) {
  static_cast<LiggghtsService*>(self)->fluidForce(nlocal, tags, fext);
}

ServiceError ligError(const LiggghtsError& e) { return ServiceError(pb::ERROR_CODE_INTERNAL, e.what()); }

}  // namespace

// ------------------------------------------------------------------ setup

void LiggghtsService::build(const pb::Configure& request, const std::string& restartFile,
                            std::vector<std::string>& warnings) {
  if (!request.has_dem()) throw SetupError("configure: no dem setup");
  const pb::DemSetup& d = request.dem();
  cfg_ = request;
  dt_ = request.dt_dem();
  if (!(dt_ > 0)) throw SetupError("dt_dem: expected > 0, got " + formatDouble(dt_));
  if (!(d.particle_diameter() > 0))
    throw SetupError("dem.particle_diameter: expected > 0, got " + formatDouble(d.particle_diameter()));
  if (!(d.neighbor_skin() > 0))
    throw SetupError("dem.neighbor_skin: expected > 0, got " + formatDouble(d.neighbor_skin()));
  radius_ = 0.5 * d.particle_diameter();
  volume_ = 4.0 / 3.0 * M_PI * radius_ * radius_ * radius_;
  const double rho = d.particle_material().density();
  if (!(rho > 0)) throw SetupError("materials.particle.density: expected > 0, got " + formatDouble(rho));
  mass_ = rho * volume_;
  inertia_ = 0.4 * mass_ * radius_ * radius_;
  gravity_ = toVec(d.gravity());
  fluidForces_ = d.fluid_forces();
  dragMode_ = protocol::readDragIntegration(d);
  if (d.threads() > 1)
    warnings.push_back(strformat("dem.threads = %u: dem_liggghts runs LIGGGHTS on one MPI rank, one thread", d.threads()));
  const ModelScript ms = mapContactModel(d);
  for (const auto& w : ms.warnings) warnings.push_back(w);

  // ---- domain and static partners: grains then planes
  for (int f = 0; f < d.domain().particle_boundary_size(); ++f)
    if (d.domain().particle_boundary(f) == pb::BOUNDARY_KIND_WALL)
      throw SetupError(strformat("domain.particle_boundary[%d]: wall faces are not mapped (use dem.walls_z planes)", f));
  protocol::DemGeometry geo = protocol::readDemGeometry(d);
  box_ = geo.box;
  faces_ = geo.faces;
  if (box_.periodic[0] && box_.periodic[1] && box_.periodic[2])
    throw SetupError("domain.particle_boundary: periodic on every axis is not mapped (dem_liggghts parks LIGGGHTS' "
                     "type-1 placeholder atom beyond a non-periodic face)");
  statics_ = std::move(geo.statics);
  grains_ = static_cast<int>(geo.grains);
  const double tR = dem::kernels::rayleighTimeStep(radius_, rho, d.particle_material().shear_modulus(),
                                                   d.particle_material().poisson_ratio());
  if (dt_ > d.rayleigh_fraction_warn() * tR)
    warnings.push_back(strformat("dt_dem = %s s exceeds %s of the Rayleigh time step %s s", formatDouble(dt_).c_str(),
                                 formatDouble(d.rayleigh_fraction_warn()).c_str(), formatDouble(tR).c_str()));

  // ---- the LIGGGHTS instance and its input
  if (engine_ && engine_->poisoned()) abandoned_.push_back(std::move(engine_));
  engine_.reset();
  engine_ = std::make_unique<LiggghtsEngine>();
  LiggghtsEngine& e = *engine_;
  std::string bounds;
  for (int a = 0; a < 3; ++a) bounds += box_.periodic[a] ? " p" : " f";
  e.commands({"units si", "atom_style granular", "atom_modify map array sort 0 0", "boundary" + bounds, "newton off",
              "communicate single vel yes", "processors 1 1 1"});
  if (!restartFile.empty()) {
    e.command("read_restart " + restartFile);
  } else {
    // The LIGGGHTS box reaches 20 radii beyond every non-periodic face: beyond an outlet a
    // particle is removed at the window's end (counted as penetrated); at reflecting faces
    // particles never get there (mirrored at lo + r). LIGGGHTS needs an atom of type 1 at
    // all times ("Atom types must start from 1"), so a parked particle, never integrated and
    // out of every partner's reach, sits 10 radii beyond the first non-periodic face.
    const double ext = 20.0 * radius_;
    std::string region = "region dom block";
    for (int a = 0; a < 3; ++a) {
      const double lo = box_.lo[a] - (box_.periodic[a] ? 0.0 : ext);
      const double hi = box_.hi[a] + (box_.periodic[a] ? 0.0 : ext);
      region += " " + num(lo) + " " + num(hi);
    }
    e.commands({region + " units box", "create_box 3 dom"});
  }
  // hard_particles: LIGGGHTS refuses Young's moduli above 1e9 Pa in SI units unless told.
  e.commands({"neighbor " + num(d.neighbor_skin()) + " bin", "neigh_modify delay 0", "hard_particles yes"});
  e.commands(ms.properties);
  e.commands({"pair_style gran " + ms.pairModel, "pair_coeff * *", "timestep " + num(dt_)});
  for (size_t k = 0; k < statics_.size(); ++k)
    if (statics_[k].plane)
      e.command(strformat("fix wall%zu all wall/gran %s primitive type 3 zplane %s", k, ms.pairModel.c_str(),
                          num(statics_[k].z0).c_str()));
  if (restartFile.empty()) e.command("group mobile type 3");  // empty: type 3 are the wall planes, never atoms
  e.command("fix integr mobile nve/sphere");
  e.command("fix ext all external pf/callback 1 1");
  e.command("thermo_modify lost ignore");
  e.setCallback("ext", &trampoline, this);
  if (restartFile.empty()) {
    int a = 0;
    while (box_.periodic[a]) ++a;
    Vec3 park = 0.5 * (box_.lo + box_.hi);
    park[a] = box_.lo[a] - 10.0 * radius_;
    for (int k = 0; k < grains_; ++k) {
      const auto& s = statics_[static_cast<size_t>(k)];
      e.command("create_atoms 2 single " + num(s.centre.x) + " " + num(s.centre.y) + " " + num(s.centre.z) + " units box");
      e.command(strformat("set atom %d diameter %s density %s", k + 1, num(2.0 * s.radius).c_str(),
                          num(kGrainDensityFactor * rho).c_str()));
    }
    e.command("create_atoms 1 single " + num(park.x) + " " + num(park.y) + " " + num(park.z) + " units box");
    e.command(strformat("set atom %d diameter %s density %s", grains_ + 1, num(2.0 * radius_).c_str(), num(rho).c_str()));
  }
  // A zero-step run: LIGGGHTS checks the models and materials at its init, so what it
  // refuses is refused here, at configure, not in the first window.
  e.command("run 0 pre yes post no");
  insertion_ = dem::Insertion(protocol::readInsertion(d.insertion()), dt_, radius_, box_, request.seed() ^ 0x5deece66dull);
  step_ = 0;
  penetrated_ = 0;
  nextId_ = 1;
  neighborBuilds_ = 0;
  idOfTag_.assign(static_cast<size_t>(grains_) + 2, 0);
  fluid_.assign(idOfTag_.size(), dem::FluidAction{});
  impulse_.assign(idOfTag_.size(), Vec3{});
}

void LiggghtsService::configure(const pb::Configure& request, pb::ConfigureDone& done) {
  protocol::requireComplete(request);
  protocol::requireSubsteps(request);
  std::vector<std::string> warnings;
  try {
    build(request, "", warnings);
  } catch (const SetupError& e) {
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, std::string("dem setup: ") + e.what());
  } catch (const LiggghtsError& e) {
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, std::string("dem setup: ") + e.what());
  }
  for (const auto& w : warnings) done.add_warnings(w);
  done.add_notes("dem_liggghts: pair_style gran " + mapContactModel(request.dem()).pairModel);
}

// ------------------------------------------------------------------ particles

size_t LiggghtsService::slot(int tag) {
  const size_t t = static_cast<size_t>(tag);
  if (t >= idOfTag_.size()) {
    idOfTag_.resize(t + 1, 0);
    fluid_.resize(t + 1);
    impulse_.resize(t + 1);
  }
  return t;
}

uint64_t LiggghtsService::addParticle(const Vec3& x, const Vec3& v) {
  LiggghtsEngine& e = *engine_;
  e.command("create_atoms 1 single " + num(x.x) + " " + num(x.y) + " " + num(x.z) + " units box");
  int tag = 0, idx = -1;
  for (int i = 0; i < e.nlocal(); ++i)
    if (e.tag()[i] > tag) {
      tag = e.tag()[i];
      idx = i;
    }
  if (idx < 0 || e.type()[idx] != 1) throw LiggghtsError("liggghts: create_atoms made no particle");
  e.command(strformat("set atom %d diameter %s density %s", tag, num(2.0 * radius_).c_str(),
                      num(cfg_.dem().particle_material().density()).c_str()));
  e.command(strformat("group mobile id %d", tag));
  for (int c = 0; c < 3; ++c) {
    e.x()[idx][c] = x[c];
    e.v()[idx][c] = v[c];
    e.omega()[idx][c] = 0.0;
  }
  const size_t s = slot(tag);
  const uint64_t id = nextId_++;
  idOfTag_[s] = id;
  fluid_[s] = dem::FluidAction{};
  impulse_[s] = Vec3{};
  return id;
}

bool LiggghtsService::isParticle(int i) const {
  const LiggghtsEngine& e = *engine_;
  const size_t t = static_cast<size_t>(e.tag()[i]);
  return e.type()[i] == 1 && t < idOfTag_.size() && idOfTag_[t] != 0;
}

std::vector<LiggghtsService::Particle> LiggghtsService::particles() const {
  const LiggghtsEngine& e = *engine_;
  std::vector<Particle> out;
  for (int i = 0; i < e.nlocal(); ++i) {
    if (!isParticle(i)) continue;
    Particle p;
    p.id = idOfTag_[static_cast<size_t>(e.tag()[i])];
    for (int c = 0; c < 3; ++c) {
      double xc = e.x()[i][c];
      if (box_.periodic[c]) {
        const double L = box_.hi[c] - box_.lo[c];
        if (xc < box_.lo[c]) xc += L;
        else if (xc >= box_.hi[c]) xc -= L;
      }
      p.x[c] = xc;
      p.v[c] = e.v()[i][c];
      p.w[c] = e.omega()[i][c];
    }
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const Particle& a, const Particle& b) { return a.id < b.id; });
  return out;
}

std::vector<Vec3> LiggghtsService::particlePositions() const {
  std::vector<Vec3> x;
  for (const auto& p : particles()) x.push_back(p.x);
  return x;
}

const std::vector<std::string>& LiggghtsService::script() const { return engine_->history(); }

// ------------------------------------------------------------------ fluid forces

void LiggghtsService::setUniformFluid(double beta, const Vec3& u, const Vec3& gradP) {
  for (size_t t = 0; t < fluid_.size(); ++t)
    fluid_[t] = idOfTag_[t] ? dem::FluidAction{beta, u, (-volume_) * gradP} : dem::FluidAction{};
}

void LiggghtsService::fluidForce(int nlocal, int* tags, double** fext) {
  // Called at post_force of every step (and in each run's setup, before the first
  // half-kick). Between two calls LIGGGHTS' velocity Verlet moves v by h/m (f + fext), with
  // h = dt inside a run (this step's closing half-kick and the next step's opening one) and
  // h = dt/2 at its ends (the setup call: the opening half-kick; the last step: the closing
  // one), v being the velocity the kick starts from. fext is chosen so that this move is the
  // exact solution of m dv/dt = F + beta (u - v) over h with F (contacts, gravity, pressure
  // gradient), u and beta held (docs/physics.md §2, dem_service's exponential drag with the
  // same kick structure): v' - v = (1 - e^-z)(u - v) + h/m phi(z) F, z = beta h / m,
  // phi = (1 - e^-z)/z; or implicit Euler. Both are stable for any relaxation time m/beta,
  // however short against dt: v' tends to u + F/beta. Mirror reflection at the side faces
  // happens here too (dem_service reflects the centre at lo + r, hi - r).
  LiggghtsEngine& e = *engine_;
  double** x = e.x();
  double** v = e.v();
  double** f = e.f();
  const int* type = e.type();
  const double h = e.inSetup() || e.timestep() == e.lastStep() ? 0.5 * dt_ : dt_;
  for (int i = 0; i < nlocal; ++i) {
    if (type[i] != 1 || !isParticle(i)) {
      fext[i][0] = fext[i][1] = fext[i][2] = 0.0;
      continue;
    }
    {
      Vec3 xi{x[i][0], x[i][1], x[i][2]}, vi{v[i][0], v[i][1], v[i][2]};
      dem::applyFaces(box_, faces_, radius_, false, xi, vi);  // LIGGGHTS wraps the periodic axes itself
      for (int c = 0; c < 3; ++c) {
        x[i][c] = xi[c];
        v[i][c] = vi[c];
      }
    }
    const size_t t = static_cast<size_t>(tags[i]);
    const dem::FluidAction fl = t < fluid_.size() ? fluid_[t] : dem::FluidAction{};
    const double m = mass_;
    const Vec3 fc{f[i][0], f[i][1], f[i][2]};
    const Vec3 body = m * gravity_ + fl.force;  // gravity and model A's force
    const Vec3 F = fc + body;
    Vec3 ext = body;
    if (fl.beta > 0) {
      const Vec3 vi{v[i][0], v[i][1], v[i][2]};
      const Vec3 vn = dem::dragKick(dragMode_, vi, F, fl.u, fl.beta, m, h);
      ext = (m / h) * (vn - vi) - fc;
      if (t < impulse_.size()) impulse_[t] += dem::dragImpulse(vi, vn, F, m, h);
    }
    for (int c = 0; c < 3; ++c) fext[i][c] = ext[c];
  }
}

// ------------------------------------------------------------------ time stepping

void LiggghtsService::runSteps(uint64_t steps) {
  if (steps == 0) return;
  // pre yes: every run starts with a neighbour build and the setup force pass, which calls
  // fix external (with pre no LIGGGHTS skips the fixes' setup and the first half-kick would
  // miss the fluid force).
  engine_->command(strformat("run %llu pre yes post no", static_cast<unsigned long long>(steps)));
  step_ += steps;
  neighborBuilds_ += 1 + static_cast<uint64_t>(engine_->neighborBuilds());  // the setup's build + the run's (reset per run)
}

void LiggghtsService::run(uint64_t steps) {
  const uint64_t end = step_ + steps;
  while (step_ < end) {
    uint64_t g = step_;
    while (g < end && !insertion_.due(g)) ++g;
    if (g == end) {
      runSteps(end - step_);
      break;
    }
    runSteps(g + 1 - step_);
    // dem_service inserts what is due at step g after that step's drift, before its forces.
    insertion_.insert(g, particlePositions(), statics_, [this](const Vec3& x, const Vec3& v) { addParticle(x, v); });
  }
  removeAtOutlets();
}

void LiggghtsService::removeAtOutlets() {
  LiggghtsEngine& e = *engine_;
  std::string ids;
  uint64_t n = 0;
  for (int i = 0; i < e.nlocal(); ++i) {
    if (!isParticle(i)) continue;
    if (!dem::beyondOutlet(box_, faces_, Vec3{e.x()[i][0], e.x()[i][1], e.x()[i][2]})) continue;
    ids += " " + std::to_string(e.tag()[i]);
    idOfTag_[static_cast<size_t>(e.tag()[i])] = 0;
    ++n;
  }
  if (n == 0) return;
  e.commands({"group gone id" + ids, "delete_atoms group gone compress no", "group gone delete"});
  penetrated_ += n;
}

void LiggghtsService::checkState() const {
  for (const auto& p : particles()) {
    bool ok = std::isfinite(p.x.x) && std::isfinite(p.x.y) && std::isfinite(p.x.z) && std::isfinite(p.v.x) &&
              std::isfinite(p.v.y) && std::isfinite(p.v.z);
    for (int a = 0; a < 3 && ok; ++a)
      if (!box_.periodic[a]) ok = p.x[a] >= box_.lo[a] - 1e-9 * (box_.hi[a] - box_.lo[a]) && p.x[a] <= box_.hi[a] + 1e-9 * (box_.hi[a] - box_.lo[a]);
    if (!ok)
      throw ServiceError(pb::ERROR_CODE_PHYSICS,
                         strformat("particle %llu is not finite or left the domain: x = (%s, %s, %s), v = (%s, %s, %s)",
                                   static_cast<unsigned long long>(p.id), formatDouble(p.x.x).c_str(),
                                   formatDouble(p.x.y).c_str(), formatDouble(p.x.z).c_str(), formatDouble(p.v.x).c_str(),
                                   formatDouble(p.v.y).c_str(), formatDouble(p.v.z).c_str()));
  }
}

// ------------------------------------------------------------------ contacts (geometric)

std::vector<protocol::ContactRecord> LiggghtsService::contacts(const std::vector<Particle>& ps) const {
  // Touching pairs (overlap >= 0): LIGGGHTS' hertz and sjkr act only there. Cell lists of
  // one diameter over the particles; statics tested directly.
  std::vector<protocol::ContactRecord> out;
  const double d = 2.0 * radius_;
  for (size_t i = 0; i < ps.size(); ++i) {
    for (size_t j = i + 1; j < ps.size(); ++j) {
      const Vec3 r = box_.minimumImage(ps[j].x - ps[i].x);
      if (std::fabs(r.x) > d || std::fabs(r.y) > d || std::fabs(r.z) > d) continue;
      const double dist = norm(r);
      if (dist <= d) out.push_back({ps[i].id, ps[j].id, -1, d - dist, 0.0});
    }
    for (size_t k = 0; k < statics_.size(); ++k) {
      const auto& s = statics_[k];
      const double gap = s.plane ? std::fabs(ps[i].x.z - s.z0) - radius_
                                 : norm(box_.minimumImage(s.centre - ps[i].x)) - radius_ - s.radius;
      if (gap <= 0) out.push_back({ps[i].id, 0, static_cast<int32_t>(k), -gap, 0.0});
    }
  }
  return out;
}

// ------------------------------------------------------------------ window

void LiggghtsService::requireEngine(const char* what) const {
  if (!engine_ || engine_->poisoned())
    throw ServiceError(pb::ERROR_CODE_UNEXPECTED,
                       std::string(what) + " before a successful configure or restore (LIGGGHTS failed earlier)");
}

void LiggghtsService::advance(const pb::Advance& a, pb::AdvanceDone& done) {
  // The window index, its sub-steps and the array lengths were checked by the runtime and
  // the decoder; the samples' values are checked here, once.
  const auto t0 = std::chrono::steady_clock::now();
  requireEngine("advance");
  LiggghtsEngine& e = *engine_;
  // ---- the window's fluid data, by id
  std::fill(fluid_.begin(), fluid_.end(), dem::FluidAction{});
  const auto samples = protocol::readFluidSamples(a.samples(), volume_);
  if (fluidForces_ && !samples.empty()) {
    std::vector<int64_t> tagOf;
    for (size_t t = 0; t < idOfTag_.size(); ++t)
      if (idOfTag_[t]) {
        if (idOfTag_[t] >= tagOf.size()) tagOf.resize(idOfTag_[t] + 1, -1);
        tagOf[idOfTag_[t]] = static_cast<int64_t>(t);
      }
    for (const auto& [id, action] : samples)
      if (id < tagOf.size() && tagOf[id] >= 0) fluid_[static_cast<size_t>(tagOf[id])] = action;  // else: left meanwhile
  }
  std::fill(impulse_.begin(), impulse_.end(), Vec3{});
  const uint64_t generatedBefore = insertion_.generated(), penetratedBefore = penetrated_;
  try {
    run(cfg_.substeps());
  } catch (const LiggghtsError& err) {
    throw ligError(err);
  }
  checkState();
  const double window = cfg_.substeps() * dt_;
  const auto ps = particles();  // by id
  std::vector<uint64_t> ids;
  std::vector<Vec3> x, v, drag;
  for (const auto& p : ps) {
    ids.push_back(p.id);
    x.push_back(p.x);
    v.push_back(p.v);
  }
  {
    std::vector<std::pair<uint64_t, Vec3>> byId;
    for (int i = 0; i < e.nlocal(); ++i)
      if (isParticle(i)) {
        const size_t t = static_cast<size_t>(e.tag()[i]);
        byId.emplace_back(idOfTag_[t], (1.0 / window) * impulse_[t]);
      }
    std::sort(byId.begin(), byId.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
    for (const auto& [id, d] : byId) drag.push_back(d);
  }
  protocol::packParticleStates(ids, x, v, drag, radius_, *done.mutable_particles());
  // ---- diagnostics (contacts from the geometry)
  const protocol::ContactSummary cs = protocol::summarizeContacts(ids, contacts(ps), statics_, 2.0 * radius_);
  protocol::DemCounters c;
  c.generated = insertion_.generated();
  c.inDomain = ps.size();
  c.penetrated = penetrated_;
  c.deposited = cs.depositedCount;
  c.contactsPP = cs.particleParticle;
  c.contactsPG = cs.particleGrain;
  c.contactsPW = cs.particleWall;
  c.maxOverlapRatio = cs.maxOverlapRatio;
  for (const auto& p : ps) {
    c.kineticEnergy += 0.5 * mass_ * dem::norm2(p.v);
    c.rotationalEnergy += 0.5 * inertia_ * dem::norm2(p.w);
  }
  c.insertionDeferred = insertion_.deferred();
  c.neighborBuilds = neighborBuilds_;
  c.inserted = c.generated - generatedBefore;
  c.removed = c.penetrated - penetratedBefore;
  c.radius = radius_;
  auto* diag = done.mutable_diagnostics();
  protocol::addDemDiagnostics(c, cfg_.dem().overlap_warn(), overlapWarnings_, *diag);
  protocol::addScalar(*diag, schema::kComputeSeconds,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

// ------------------------------------------------------------------ state

std::vector<std::string> LiggghtsService::writeState(const std::string& dir, uint64_t nextWindow) {
  // LIGGGHTS' restart data (atoms, velocities, spins, contact histories) written by
  // write_restart to a temporary file, its bytes stored in dem.h5, with what the service
  // adds: the step, the insertion stream and counters, the tag -> id map.
  requireEngine("checkpoint");
  const std::string tmp = dir + "/.dem_liggghts.restart";
  std::string bytes;
  try {
    engine_->command("write_restart " + tmp);
    std::ifstream in(tmp, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
    std::filesystem::remove(tmp);
  } catch (const LiggghtsError& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  if (bytes.empty()) throw ServiceError(pb::ERROR_CODE_STATE_IO, "liggghts: write_restart wrote nothing to " + tmp);
  PartialFile partial(dir + "/dem.h5");  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    protocol::writeStateHeader(f, implementation(), nextWindow, cfg_);
    f.setAttribute("/", "contact_law", "pair_style gran " + mapContactModel(cfg_.dem()).pairModel);
    f.writeBytes("/liggghts/restart", bytes);
    const auto r = insertion_.rngState();
    f.write<uint64_t>("/rng", {r[0], r[1], r[2], r[3]});
    f.write<uint64_t>("/counters",
                      {step_, insertion_.generated(), penetrated_, insertion_.deferred(), nextId_, neighborBuilds_});
    f.write<uint64_t>("/id_of_tag", idOfTag_);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  return {"dem.h5"};
}

uint64_t LiggghtsService::readState(const std::string& dir, const std::vector<std::string>&) {
  const std::string file = dir + "/dem.h5";
  try {
    Hdf5File f(file, Hdf5File::Mode::ReadOnly);
    const pb::Configure setup = protocol::readStateSetup(f, file);
    protocol::requireComplete(setup);
    const std::string bytes = f.readBytes("/liggghts/restart");
    const auto r = f.readExact<uint64_t>("/rng", 4);
    const auto c = f.readExact<uint64_t>("/counters", 6);
    const auto ids = f.read<uint64_t>("/id_of_tag");
    // The restart bytes back into a file for read_restart (in a temporary directory: the
    // checkpoint directory may be read-only), then the same build as a fresh configure.
    const std::string tmp = (std::filesystem::temp_directory_path() /
                             ("dem_liggghts_restart_" + std::to_string(::getpid()))).string();
    {
      std::ofstream out(tmp, std::ios::binary);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!out) throw ServiceError(pb::ERROR_CODE_STATE_IO, "cannot write " + tmp);
    }
    std::vector<std::string> warnings;
    try {
      build(setup, tmp, warnings);
    } catch (...) {
      std::filesystem::remove(tmp);
      throw;
    }
    std::filesystem::remove(tmp);
    insertion_.restore(c[1], c[3], {r[0], r[1], r[2], r[3]});
    step_ = c[0];
    penetrated_ = c[2];
    nextId_ = c[4];
    neighborBuilds_ = c[5];
    idOfTag_ = ids;
    fluid_.assign(idOfTag_.size(), dem::FluidAction{});
    impulse_.assign(idOfTag_.size(), Vec3{});
    if (static_cast<uint64_t>(engine_->timestep()) != step_)
      throw ServiceError(pb::ERROR_CODE_STATE_IO,
                         strformat("%s: LIGGGHTS restart is at step %lld, the service state at step %llu", file.c_str(),
                                   static_cast<long long>(engine_->timestep()), static_cast<unsigned long long>(step_)));
    return protocol::readStateWindow(f);
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  } catch (const SetupError& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  } catch (const LiggghtsError& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
}

// ------------------------------------------------------------------ snapshot

void LiggghtsService::writeSnapshot(const pb::Snapshot& req, pb::SnapshotDone& done) {
  requireEngine("snapshot");
  const auto ps = particles();
  std::vector<uint64_t> ids;
  std::vector<Vec3> x, v, w;
  for (const auto& p : ps) {
    ids.push_back(p.id);
    x.push_back(p.x);
    v.push_back(p.v);
    w.push_back(p.w);
  }
  protocol::writeParticleSnapshot(ids, x, v, w, radius_, nullptr, contacts(ps), statics_, insertion_.generated(),
                                  penetrated_, req, done);
}

}  // namespace cfddem::lig
