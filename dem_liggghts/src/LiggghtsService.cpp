#include "LiggghtsService.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ContactKernels.hpp"
#include "DemSystem.hpp"
#include "InputScript.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Completeness.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Deposited.hpp"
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
  if (d.drag_integration() == "implicit") implicitDrag_ = true;
  else if (d.drag_integration() == "exponential") implicitDrag_ = false;
  else throw SetupError("dem.drag_integration: unknown '" + d.drag_integration() + "'; expected exponential|implicit");
  if (d.threads() > 1)
    warnings.push_back(strformat("dem.threads = %u: dem_liggghts runs LIGGGHTS on one MPI rank, one thread", d.threads()));
  const ModelScript ms = mapContactModel(d);
  for (const auto& w : ms.warnings) warnings.push_back(w);

  // ---- domain
  if (d.domain().particle_boundary_size() != 6) throw SetupError("domain.particle_boundary: expected 6 faces");
  box_ = dem::Box{};
  box_.lo = toVec(d.domain().lo());
  box_.hi = toVec(d.domain().hi());
  for (int a = 0; a < 3; ++a)
    if (!(box_.hi[a] > box_.lo[a])) throw SetupError("domain: hi must exceed lo on every axis");
  for (int f = 0; f < 6; ++f) {
    faceKind_[f] = d.domain().particle_boundary(f);
    if (faceKind_[f] == pb::BOUNDARY_KIND_WALL)
      throw SetupError(strformat("domain.particle_boundary[%d]: wall faces are not mapped (use dem.walls_z planes)", f));
  }
  for (int a = 0; a < 3; ++a) {
    const bool p0 = faceKind_[2 * a] == pb::BOUNDARY_KIND_PERIODIC, p1 = faceKind_[2 * a + 1] == pb::BOUNDARY_KIND_PERIODIC;
    if (p0 != p1) throw SetupError(strformat("domain.particle_boundary: axis %c is periodic on one face only", "xyz"[a]));
    box_.periodic[a] = p0;
  }
  if (box_.periodic[0] && box_.periodic[1] && box_.periodic[2])
    throw SetupError("domain.particle_boundary: periodic on every axis is not mapped (dem_liggghts parks LIGGGHTS' "
                     "type-1 placeholder atom beyond a non-periodic face)");
  statics_.clear();
  const auto& ob = d.obstacles();
  for (int k = 0; k < ob.radius_size(); ++k) {
    if (!(ob.radius(k) > 0)) throw SetupError(strformat("obstacles.radius[%d]: expected > 0", k));
    dem::StaticPartner s;
    s.centre = {ob.centre(3 * k), ob.centre(3 * k + 1), ob.centre(3 * k + 2)};
    s.radius = ob.radius(k);
    statics_.push_back(s);
  }
  grains_ = ob.radius_size();
  for (double z : d.wall_planes_z()) {
    dem::StaticPartner s;
    s.plane = true;
    s.z0 = z;
    statics_.push_back(s);
  }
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
  insertion_ = dem::Insertion(d.insertion(), dt_, radius_, box_, request.seed() ^ 0x5deece66dull);
  step_ = 0;
  penetrated_ = 0;
  nextId_ = 1;
  neighborBuilds_ = 0;
  idOfTag_.assign(static_cast<size_t>(grains_) + 2, 0);
  fluid_.assign(idOfTag_.size(), Fluid{});
  impulse_.assign(idOfTag_.size(), Vec3{});
}

void LiggghtsService::configure(const pb::Configure& request, pb::ConfigureDone& done) {
  protocol::requireComplete(request);
  if (request.substeps() == 0 ||
      std::fabs(request.dt_fluid() - request.substeps() * request.dt_dem()) > 1e-9 * request.dt_fluid())
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                       strformat("dt_fluid %s is not substeps %u x dt_dem %s", formatDouble(request.dt_fluid()).c_str(),
                                 request.substeps(), formatDouble(request.dt_dem()).c_str()));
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
  fluid_[s] = Fluid{};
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
  for (size_t t = 0; t < fluid_.size(); ++t) fluid_[t] = idOfTag_[t] ? Fluid{beta, u, (-volume_) * gradP} : Fluid{};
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
    for (int a = 0; a < 3; ++a) {
      if (box_.periodic[a]) continue;
      if (faceKind_[2 * a] != pb::BOUNDARY_KIND_OUTLET && x[i][a] < box_.lo[a] + radius_) {
        x[i][a] = 2.0 * (box_.lo[a] + radius_) - x[i][a];
        if (v[i][a] < 0) v[i][a] = -v[i][a];
      }
      if (faceKind_[2 * a + 1] != pb::BOUNDARY_KIND_OUTLET && x[i][a] > box_.hi[a] - radius_) {
        x[i][a] = 2.0 * (box_.hi[a] - radius_) - x[i][a];
        if (v[i][a] > 0) v[i][a] = -v[i][a];
      }
    }
    const size_t t = static_cast<size_t>(tags[i]);
    const Fluid fl = t < fluid_.size() ? fluid_[t] : Fluid{};
    const double m = mass_;
    const Vec3 fc{f[i][0], f[i][1], f[i][2]};
    const Vec3 body = m * gravity_ + fl.fp;  // gravity and the pressure-gradient force
    const Vec3 F = fc + body;
    Vec3 ext = body;
    if (fl.beta > 0) {
      const Vec3 vi{v[i][0], v[i][1], v[i][2]};
      const double z = fl.beta * h / m;
      Vec3 dv;
      if (implicitDrag_) {
        dv = (1.0 / (1.0 + z)) * (vi + (h / m) * (F + fl.beta * fl.u)) - vi;
      } else {
        const double e1 = -std::expm1(-z);
        const double phi = z > 1e-12 ? e1 / z : 1.0 - 0.5 * z;
        dv = e1 * (fl.u - vi) + (h / m * phi) * F;
      }
      ext = (m / h) * dv - fc;
      if (t < impulse_.size()) impulse_[t] += h * (ext - body);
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
    bool gone = false;
    for (int a = 0; a < 3; ++a) {
      if (faceKind_[2 * a + 1] == pb::BOUNDARY_KIND_OUTLET && e.x()[i][a] > box_.hi[a]) gone = true;
      if (faceKind_[2 * a] == pb::BOUNDARY_KIND_OUTLET && e.x()[i][a] < box_.lo[a]) gone = true;
    }
    if (!gone) continue;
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

std::vector<LiggghtsService::Contact> LiggghtsService::contacts(const std::vector<Particle>& ps) const {
  // Touching pairs (overlap >= 0): LIGGGHTS' hertz and sjkr act only there. Cell lists of
  // one diameter over the particles; statics tested directly.
  std::vector<Contact> out;
  const double d = 2.0 * radius_;
  for (size_t i = 0; i < ps.size(); ++i) {
    for (size_t j = i + 1; j < ps.size(); ++j) {
      const Vec3 r = box_.minimumImage(ps[j].x - ps[i].x);
      if (std::fabs(r.x) > d || std::fabs(r.y) > d || std::fabs(r.z) > d) continue;
      const double dist = norm(r);
      if (dist <= d) out.push_back({ps[i].id, ps[j].id, -1, d - dist});
    }
    for (size_t k = 0; k < statics_.size(); ++k) {
      const auto& s = statics_[k];
      const double gap = s.plane ? std::fabs(ps[i].x.z - s.z0) - radius_
                                 : norm(box_.minimumImage(s.centre - ps[i].x)) - radius_ - s.radius;
      if (gap <= 0) out.push_back({ps[i].id, 0, static_cast<int64_t>(k), -gap});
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
  const auto t0 = std::chrono::steady_clock::now();
  requireEngine("advance");
  if (a.substeps() != cfg_.substeps())
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                       strformat("advance with %u sub-steps, configured with %u", a.substeps(), cfg_.substeps()));
  const uint64_t expected = a.window() * a.substeps();
  if (step_ != expected)
    throw ServiceError(pb::ERROR_CODE_OUT_OF_ORDER, strformat("window %llu starts at step %llu, the DEM is at step %llu",
                                                              static_cast<unsigned long long>(a.window()),
                                                              static_cast<unsigned long long>(expected),
                                                              static_cast<unsigned long long>(step_)));
  LiggghtsEngine& e = *engine_;
  // ---- the window's fluid data, by id
  std::fill(fluid_.begin(), fluid_.end(), Fluid{});
  const auto& s = a.samples();
  if (fluidForces_ && s.id_size() > 0) {
    std::vector<int64_t> tagOf;
    for (size_t t = 0; t < idOfTag_.size(); ++t)
      if (idOfTag_[t]) {
        if (idOfTag_[t] >= tagOf.size()) tagOf.resize(idOfTag_[t] + 1, -1);
        tagOf[idOfTag_[t]] = static_cast<int64_t>(t);
      }
    if (s.velocity_size() != 3 * s.id_size() || s.pressure_gradient_size() != 3 * s.id_size() ||
        s.void_fraction_size() != s.id_size() || s.drag_coefficient_size() != s.id_size() ||
        (s.stress_divergence_size() != 0 && s.stress_divergence_size() != 3 * s.id_size()))
      throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, "fluid samples: array lengths do not match the ids");
    for (int k = 0; k < s.id_size(); ++k) {
      const uint64_t id = s.id(k);
      if (id >= tagOf.size() || tagOf[id] < 0) continue;  // left the domain meanwhile
      const double b = s.drag_coefficient(k), eps = s.void_fraction(k);
      const Vec3 u{s.velocity(3 * k), s.velocity(3 * k + 1), s.velocity(3 * k + 2)};
      const Vec3 g{s.pressure_gradient(3 * k), s.pressure_gradient(3 * k + 1), s.pressure_gradient(3 * k + 2)};
      const Vec3 tau = s.stress_divergence_size() ? Vec3{s.stress_divergence(3 * k), s.stress_divergence(3 * k + 1),
                                                         s.stress_divergence(3 * k + 2)}
                                                  : Vec3{};
      if (!(b >= 0) || !std::isfinite(b) || !dem::isFinite(u) || !dem::isFinite(g) || !dem::isFinite(tau) ||
          !(eps > 0 && eps <= 1.0 + 1e-12))
        throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                           strformat("fluid sample for particle %llu is not usable (drag coefficient %s, void fraction %s)",
                                     static_cast<unsigned long long>(id), formatDouble(b).c_str(),
                                     formatDouble(eps).c_str()));
      // Model A (docs/physics.md §2; Zhou et al. 2010): -V_p grad p + V_p div tau.
      fluid_[static_cast<size_t>(tagOf[id])] = Fluid{b, u, (-volume_) * (g - tau)};
    }
  }
  std::fill(impulse_.begin(), impulse_.end(), Vec3{});
  try {
    run(a.substeps());
  } catch (const LiggghtsError& err) {
    throw ligError(err);
  }
  checkState();
  const double window = a.substeps() * dt_;
  std::vector<Vec3> drag;
  {
    std::vector<std::pair<uint64_t, Vec3>> byId;
    for (int i = 0; i < e.nlocal(); ++i)
      if (isParticle(i)) {
        const size_t t = static_cast<size_t>(e.tag()[i]);
        byId.emplace_back(idOfTag_[t], (1.0 / window) * impulse_[t]);
      }
    std::sort(byId.begin(), byId.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    drag.resize(byId.size());
    for (size_t k = 0; k < byId.size(); ++k) drag[k] = byId[k].second;
  }
  const auto ps = particles();
  auto* out = done.mutable_particles();
  for (size_t k = 0; k < ps.size(); ++k) {
    out->add_id(ps[k].id);
    out->add_radius(radius_);
    for (int c = 0; c < 3; ++c) {
      out->add_position(ps[k].x[c]);
      out->add_velocity(ps[k].v[c]);
      out->add_mean_drag(drag[k][c]);
    }
  }
  // ---- diagnostics (contacts from the geometry)
  const auto cs = contacts(ps);
  uint64_t pp = 0, pg = 0, pw = 0;
  double maxOverlap = 0;
  std::vector<std::pair<uint32_t, uint32_t>> ppPairs;
  std::vector<uint32_t> onGrain;
  auto indexOf = [&](uint64_t id) {
    return static_cast<uint32_t>(std::lower_bound(ps.begin(), ps.end(), id, [](const Particle& p, uint64_t v) { return p.id < v; }) - ps.begin());
  };
  for (const auto& c : cs) {
    maxOverlap = std::max(maxOverlap, c.overlap / (2.0 * radius_));
    if (c.partner < 0) {
      ++pp;
      ppPairs.emplace_back(indexOf(c.idI), indexOf(c.idJ));
    } else if (statics_[static_cast<size_t>(c.partner)].plane) {
      ++pw;
    } else {
      ++pg;
      onGrain.push_back(indexOf(c.idI));
    }
  }
  const auto dep = schema::depositedFlags(ps.size(), ppPairs, onGrain);
  uint64_t deposited = 0;
  double ke = 0, re = 0;
  for (size_t k = 0; k < ps.size(); ++k) {
    deposited += dep[k] ? 1 : 0;
    ke += 0.5 * mass_ * dem::norm2(ps[k].v);
    re += 0.5 * inertia_ * dem::norm2(ps[k].w);
  }
  auto* diag = done.mutable_diagnostics();
  namespace K = schema::dem_keys;
  protocol::addScalar(*diag, K::kGenerated, static_cast<double>(insertion_.generated()));
  protocol::addScalar(*diag, K::kInDomain, static_cast<double>(ps.size()));
  protocol::addScalar(*diag, K::kPenetrated, static_cast<double>(penetrated_));
  protocol::addScalar(*diag, K::kDeposited, static_cast<double>(deposited));
  protocol::addScalar(*diag, K::kContactsPP, static_cast<double>(pp));
  protocol::addScalar(*diag, K::kContactsPG, static_cast<double>(pg));
  protocol::addScalar(*diag, K::kContactsPW, static_cast<double>(pw));
  protocol::addScalar(*diag, K::kMaxOverlapRatio, maxOverlap);
  protocol::addScalar(*diag, K::kKineticEnergy, ke);
  protocol::addScalar(*diag, K::kRotationalEnergy, re);
  protocol::addScalar(*diag, K::kInsertionDeferred, static_cast<double>(insertion_.deferred()));
  protocol::addScalar(*diag, K::kNeighborBuilds, static_cast<double>(neighborBuilds_));
  const double bound = cfg_.dem().overlap_warn();
  if (maxOverlap > bound && overlapWarnings_++ % 1000 == 0)
    diag->add_warnings(strformat("largest overlap is %.3g of the diameter (bound %.3g)", maxOverlap, bound));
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
    fluid_.assign(idOfTag_.size(), Fluid{});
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
  const size_t n = ps.size();
  const std::string file = req.stem() + ".h5";
  std::vector<double> x, v, w;
  std::vector<uint64_t> ids;
  for (const auto& p : ps) {
    ids.push_back(p.id);
    for (int c = 0; c < 3; ++c) {
      x.push_back(p.x[c]);
      v.push_back(p.v[c]);
      w.push_back(p.w[c]);
    }
  }
  const auto cs = contacts(ps);
  std::vector<int32_t> coord(n, 0), grainContacts(n, 0), deposited(n, 0);
  std::vector<uint64_t> ci, cj;
  std::vector<int64_t> cpartner;
  std::vector<double> coverlap;
  std::vector<std::pair<uint32_t, uint32_t>> ppPairs;
  std::vector<uint32_t> onGrain;
  auto indexOf = [&](uint64_t id) {
    return static_cast<uint32_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };
  for (const auto& c : cs) {
    ci.push_back(c.idI);
    cj.push_back(c.idJ);
    cpartner.push_back(c.partner);
    coverlap.push_back(c.overlap);
    const uint32_t a = indexOf(c.idI);
    if (c.partner < 0) {
      const uint32_t b = indexOf(c.idJ);
      ++coord[a];
      ++coord[b];
      ppPairs.emplace_back(a, b);
    } else {
      ++grainContacts[a];
      if (!statics_[static_cast<size_t>(c.partner)].plane) onGrain.push_back(a);
    }
  }
  const auto dep = schema::depositedFlags(n, ppPairs, onGrain);
  uint64_t depCount = 0;
  for (size_t i = 0; i < n; ++i) {
    deposited[i] = dep[i];
    depCount += dep[i] ? 1 : 0;
  }
  std::vector<double> radius(n, radius_), gc, gr;
  std::vector<int32_t> gplane;
  for (const auto& st : statics_) {
    gc.insert(gc.end(), {st.centre.x, st.centre.y, st.plane ? st.z0 : st.centre.z});
    gr.push_back(st.radius);
    gplane.push_back(st.plane ? 1 : 0);
  }
  namespace P = schema::particles;
  using schema::writeDataset;
  schema::Extents ext;
  ext.particles = n;
  ext.contacts = ci.size();
  ext.statics = gr.size();
  PartialFile partial(req.directory() + "/" + file);  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    f.setAttribute("/", "time", req.time());
    f.setAttribute("/", "window", static_cast<int64_t>(req.window()));
    writeDataset(f, P::kPosition, x, ext, done, file);
    writeDataset(f, P::kVelocity, v, ext, done, file);
    writeDataset(f, P::kAngularVelocity, w, ext, done, file);
    writeDataset(f, P::kId, ids, ext, done, file);
    writeDataset(f, P::kRadius, radius, ext, done, file);
    writeDataset(f, P::kCoordination, coord, ext, done, file);
    writeDataset(f, P::kGrainContacts, grainContacts, ext, done, file);
    writeDataset(f, P::kDeposited, deposited, ext, done, file);
    writeDataset(f, P::kContactI, ci, ext, done, file);
    writeDataset(f, P::kContactJ, cj, ext, done, file);
    writeDataset(f, P::kContactStatic, cpartner, ext, done, file);
    writeDataset(f, P::kContactOverlap, coverlap, ext, done, file);
    writeDataset(f, P::kStaticCentre, gc, ext, done, file);
    writeDataset(f, P::kStaticRadius, gr, ext, done, file);
    writeDataset(f, P::kStaticPlane, gplane, ext, done, file);
    writeDataset(f, P::kCounters,
                 std::vector<double>{static_cast<double>(insertion_.generated()), static_cast<double>(penetrated_),
                                     static_cast<double>(n), static_cast<double>(depCount)},
                 ext, done, file);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  done.add_files(file);
  done.set_topology(P::kTopology);
}

}  // namespace cfddem::lig
