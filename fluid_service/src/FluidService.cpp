#include "cfddem/fluid/FluidService.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Choices.hpp"
#include "cfddem/protocol/Completeness.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/SchemaFile.hpp"
#include "cfddem/protocol/StateFile.hpp"

namespace cfddem::fluid {
using protocol::ServiceError;
namespace schema = protocol::schema;

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

Face toFace(pb::BoundaryKind k, int face) {
  switch (k) {
    case pb::BOUNDARY_KIND_SYMMETRY: return Face::Symmetry;
    case pb::BOUNDARY_KIND_PERIODIC: return Face::Periodic;
    case pb::BOUNDARY_KIND_INLET: return Face::Inlet;
    case pb::BOUNDARY_KIND_OUTLET: return Face::Outlet;
    case pb::BOUNDARY_KIND_WALL: return Face::Wall;
    default: break;
  }
  throw std::invalid_argument(strformat("fluid.domain.fluid_boundary[%d]: unspecified boundary kind", face));
}

bool finite(const google::protobuf::RepeatedField<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

Stretch toStretch(pb::StretchKind k, const char* axis) {
  switch (protocol::requireChoice(k, strformat("fluid.%s.stretch_kind", axis))) {
    case pb::STRETCH_KIND_UNIFORM: return Stretch::Uniform;
    case pb::STRETCH_KIND_GEOMETRIC: return Stretch::Geometric;
    default: return Stretch::Centre;
  }
}
}  // namespace

void readFluidParams(const pb::FluidSetup& f, FluidParams& prm) {
  // Every value as sent (the config factory sets them all and checks their ranges); only
  // what would crash or hang the solver is refused here.
  require(f.density() > 0, "fluid.density: expected > 0");
  require(f.viscosity() > 0, "fluid.viscosity: expected > 0");
  prm.rho = f.density();
  prm.mu = f.viscosity();
  prm.inletVelocity = f.inlet_velocity();
  prm.outletPressure = f.outlet_pressure();
  prm.initialVelocity = f.initial_velocity();
  prm.gravity = {f.gravity().x(), f.gravity().y(), f.gravity().z()};
  prm.meanPressureGradient = {f.mean_pressure_gradient().x(), f.mean_pressure_gradient().y(),
                              f.mean_pressure_gradient().z()};
  protocol::requireChoice(f.algorithm(), "fluid.solver.algorithm");  // PISO, the only one
  prm.correctors = static_cast<int>(f.correctors());
  prm.outerIterations = static_cast<int>(f.outer_iterations());
  prm.pressureTolerance = f.pressure_tolerance();
  prm.pressureRelTolerance = f.pressure_rel_tolerance();
  prm.momentumTolerance = f.momentum_tolerance();
  require(f.pressure_guess_order() <= 2,
          "fluid.solver.pressure_guess_order: expected 0, 1 or 2, got " + std::to_string(f.pressure_guess_order()));
  prm.pressureGuessOrder = static_cast<int>(f.pressure_guess_order());
  prm.maxIterations = static_cast<int>(f.max_linear_iterations());
  prm.momentumFallbackIterations = static_cast<int>(f.momentum_fallback_iterations());
  require(f.min_cut_fraction() > 0 && f.min_cut_fraction() <= 1, "fluid.solver.min_cut_fraction: expected in (0, 1]");
  prm.minCutFraction = f.min_cut_fraction();
  // A swapped-in orchestrator may send any count: refuse what the team cannot hold rather
  // than run on fewer threads than asked (0: unset, one thread).
  require(f.threads() <= static_cast<uint32_t>(Team::kMaxThreads),
          "fluid.solver.threads: expected 1.." + std::to_string(Team::kMaxThreads) + ", got " +
              std::to_string(f.threads()));
  prm.threads = static_cast<int>(std::max<uint32_t>(1, f.threads()));
  const auto& k = f.kernel();
  require(k.bandwidth() > 0, "fluid.kernel.bandwidth: expected > 0");
  require(k.void_floor() > 0 && k.void_floor() < 1, "fluid.kernel.void_floor: expected in (0, 1)");
  prm.kernelSigma = k.bandwidth();
  prm.kernelCutoff = k.cutoff_sigmas();
  prm.voidFloor = k.void_floor();
  prm.sampling = protocol::requireChoice(k.sampling(), "fluid.kernel.sampling") == pb::SAMPLING_KIND_INTERPOLATE
                     ? FluidParams::Sampling::Interpolate
                     : FluidParams::Sampling::Kernel;
  prm.viscousParticleForce = protocol::requireChoice(f.particle_forces(), "fluid.particle_forces") ==
                             pb::PARTICLE_FORCES_PRESSURE_AND_VISCOUS;
  // The law and its parameters by name, in the registry row's order (which fixes Params::k).
  const drag::LawSpec& law = drag::lawByKey(f.drag().law());
  prm.dragLaw = law.key;
  const auto& given = f.drag().parameters();
  bool sameNames = static_cast<size_t>(given.size()) == law.parameters.size();
  for (size_t i = 0; sameNames && i < law.parameters.size(); ++i)
    sameNames = given[static_cast<int>(i)].name() == law.parameters[i].name;
  if (!sameNames) {
    std::vector<std::string> names;
    for (const auto& g : given) names.push_back(g.name());
    const std::string expected =
        law.parameters.empty() ? "no parameters" : "[" + drag::parameterNames(law) + "] in this order";
    throw std::invalid_argument(strformat("fluid.drag.parameters: got [%s] for law %s; expected %s",
                                          join(names, ", ").c_str(), law.key.c_str(), expected.c_str()));
  }
  prm.drag.rho = prm.rho;
  prm.drag.mu = prm.mu;
  prm.drag.d = f.particle_diameter();
  for (int i = 0; i < given.size(); ++i) prm.drag.k[static_cast<size_t>(i)] = given[i].value();
}

void buildFromSetup(const pb::Configure& c, Grid& grid, std::vector<Sphere>& grains, FluidParams& prm) {
  require(c.has_fluid(), "configure without a fluid setup");
  const pb::FluidSetup& f = c.fluid();
  const auto& dom = f.domain();
  const double lo[3] = {dom.lo().x(), dom.lo().y(), dom.lo().z()};
  const double hi[3] = {dom.hi().x(), dom.hi().y(), dom.hi().z()};
  require(dom.fluid_boundary_size() == 6, "fluid.domain.fluid_boundary: expected 6 faces (x-, x+, y-, y+, z-, z+)");
  for (int q = 0; q < 6; ++q) grid.face[q] = toFace(dom.fluid_boundary(q), q);
  const pb::GridAxis* axes[3] = {&f.grid_x(), &f.grid_y(), &f.grid_z()};
  for (int a = 0; a < 3; ++a) {
    const char* name = a == 0 ? "grid_x" : (a == 1 ? "grid_y" : "grid_z");
    require(hi[a] > lo[a], strformat("fluid.domain: hi must exceed lo along %c", "xyz"[a]));
    require(axes[a]->cells() >= 1, strformat("fluid.%s.cells: expected >= 1", name));
    const bool pl = grid.face[2 * a] == Face::Periodic, ph = grid.face[2 * a + 1] == Face::Periodic;
    require(pl == ph, strformat("fluid.domain.fluid_boundary: periodic on one %c face only", "xyz"[a]));
    grid.ax[a] = makeAxis(lo[a], hi[a], static_cast<int>(axes[a]->cells()), axes[a]->stretch(),
                          toStretch(axes[a]->stretch_kind(), name), pl);
  }
  require(c.dt_fluid() > 0, "dt_fluid: expected > 0");
  readFluidParams(f, prm);
  protocol::requireChoice(f.void_fraction_time(), "fluid.solver.void_fraction_time");  // Euler, the only one
  if (protocol::requireChoice(f.coupling_mode(), "fluid.coupling_mode") == pb::COUPLING_MODE_ONE_WAY_FROZEN) {
    require(f.spinup_tolerance() > 0 && f.spinup_tolerance() < 1, "fluid.spinup.tolerance: expected in (0, 1)");
    require(f.spinup_max_steps() >= 1, "fluid.spinup.max_steps: expected >= 1");
    require(f.spinup_dt() > 0, "fluid.spinup.dt: expected > 0");
  }
  const auto& ob = f.obstacles();
  require(ob.centre_size() == 3 * ob.radius_size(), "fluid.obstacles: centre must hold 3 numbers per radius");
  grains.clear();
  for (int i = 0; i < ob.radius_size(); ++i) {
    require(ob.radius(i) > 0, strformat("fluid.obstacles.radius[%d]: expected > 0", i));
    grains.push_back({{ob.centre(3 * i), ob.centre(3 * i + 1), ob.centre(3 * i + 2)}, ob.radius(i)});
  }
}

void FluidService::configure(const pb::Configure& request, pb::ConfigureDone& done) { setUp(request, done, true); }

void FluidService::setUp(const pb::Configure& request, pb::ConfigureDone& done, bool spinUp) {
  protocol::requireComplete(request);
  Grid grid;
  std::vector<Sphere> grains;
  FluidParams prm;
  try {
    buildFromSetup(request, grid, grains, prm);
  } catch (const std::invalid_argument& e) {
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, std::string("fluid setup: ") + e.what());
  }
  cfg_ = request;
  solver_ = std::make_unique<FluidSolver>();
  solver_->setup(grid, grains, prm);
  window_ = 0;
  impulse_[0] = impulse_[1] = impulse_[2] = 0;
  particleVolume_ = 0;
  size_t solid = 0;
  for (auto s : solver_->solidCells()) solid += s;
  done.add_notes(strformat("fluid_service: %dx%dx%d cells (%zu inside grains), drag law %s, kernel sigma %s m",
                              grid.nx(), grid.ny(), grid.nz(), solid, prm.dragLaw.c_str(),
                              formatDouble(prm.kernelSigma).c_str()));
  // The clean-bed flow spun up here (pseudo-time, not simulated time), when asked for: one-way
  // frozen always (the windows then only sample it), two-way with fluid.spinup (the coupled
  // run starts from it). A restart reads the fluid state from the checkpoint instead.
  const pb::FluidSetup& f = request.fluid();
  frozen_ = f.coupling_mode() == pb::COUPLING_MODE_ONE_WAY_FROZEN;
  spin_ = SpinUpStats{};
  if (spinUp && f.spinup_max_steps() > 0) {
    spin_ = solver_->spinUp(f.spinup_dt(), f.spinup_tolerance(), static_cast<int>(f.spinup_max_steps()));
    if (!std::isfinite(spin_.change) || !std::isfinite(solver_->pressureDrop()))
      throw ServiceError(pb::ERROR_CODE_PHYSICS, strformat("fluid.spinup: the clean-bed spin-up diverged after %d "
                                                           "steps of %s s (fluid.spinup.dt)", spin_.steps,
                                                           formatDouble(f.spinup_dt()).c_str()));
    // A converged spin-up is information; one that hit the step limit is a warning.
    const std::string spinLine = strformat(
        "fluid_service: %s: clean-bed spin-up %s after %d steps of %s s (pseudo-time %s s, not simulated "
        "time): max|du|/max|u| = %s %s tolerance %s; pressure drop %s Pa; %.2f s wall. %s",
        frozen_ ? "one_way_frozen" : "two_way", spin_.converged ? "steady" : "NOT steady (step limit fluid.spinup.max_steps reached)", spin_.steps,
        formatDouble(f.spinup_dt()).c_str(), formatDouble(spin_.steps * f.spinup_dt()).c_str(),
        formatDouble(spin_.change).c_str(), spin_.converged ? "<" : ">=", formatDouble(f.spinup_tolerance()).c_str(),
        formatDouble(solver_->pressureDrop()).c_str(), spin_.seconds,
        frozen_ ? "The windows sample this frozen field: no particle feedback, no fluid step"
                : "The coupled run starts at t = 0 from this developed flow");
    if (spin_.converged) done.add_notes(spinLine);
    else done.add_warnings(spinLine);
    auto* d = done.mutable_diagnostics();
    namespace K = schema::spinup_keys;
    protocol::addScalar(*d, K::kSteps.wire, spin_.steps);
    protocol::addScalar(*d, K::kChange.wire, spin_.change);
    protocol::addScalar(*d, K::kSeconds.wire, spin_.seconds);
    protocol::addScalar(*d, K::kConverged.wire, spin_.converged ? 1.0 : 0.0);
    protocol::addScalar(*d, K::kPressureDrop.wire, solver_->pressureDrop());
  }
}

void FluidService::advance(const pb::Advance& a, pb::AdvanceDone& done) {
  const auto t0 = std::chrono::steady_clock::now();
  // The window index and the array lengths were checked by the runtime and the decoder; the
  // window's dt is dt_fluid (Configure). The values are checked here, once.
  if (!solver_) throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "advance before configure");
  const double dt = cfg_.dt_fluid();
  const auto& ps = a.particles();
  const int n = ps.id_size();
  if (!finite(ps.position()) || !finite(ps.velocity()) || !finite(ps.radius()) || !finite(ps.mean_drag()))
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, "particles: non-finite position, velocity, radius or drag");
  for (int i = 0; i < n; ++i)
    if (!(ps.radius(i) > 0)) throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, strformat("particles: radius[%d] <= 0", i));
  FluidSolver& s = *solver_;
  StepStats st;
  if (frozen_) {
    // One-way frozen: sample the spun-up clean-bed field; no particle feedback, no step.
    s.setParticlesFrozen(static_cast<size_t>(n), ps.id().data(), ps.position().data(), ps.velocity().data(),
                         ps.radius().data());
  } else {
    s.setParticles(static_cast<size_t>(n), ps.id().data(), ps.position().data(), ps.velocity().data(),
                   ps.radius().data(), ps.mean_drag_size() ? ps.mean_drag().data() : nullptr, dt);
    st = s.step(dt);
  }
  const auto force = s.sourceForce();
  for (int q = 0; q < 3; ++q) impulse_[q] += force[q] * dt;
  std::vector<double> u, g, e, beta, tau;
  s.sample(u, g, e, beta, s.params().viscousParticleForce ? &tau : nullptr);
  for (double x : u)
    if (!std::isfinite(x))
      throw ServiceError(pb::ERROR_CODE_PHYSICS, strformat("non-finite fluid velocity after window %llu",
                                                           static_cast<unsigned long long>(a.window())));
  const double dp = s.pressureDrop();
  if (!std::isfinite(dp))
    throw ServiceError(pb::ERROR_CODE_PHYSICS, "non-finite pressure after window " + std::to_string(a.window()));
  auto* out = done.mutable_samples();
  out->mutable_id()->CopyFrom(ps.id());
  out->mutable_velocity()->Add(u.begin(), u.end());
  out->mutable_pressure_gradient()->Add(g.begin(), g.end());
  out->mutable_void_fraction()->Add(e.begin(), e.end());
  out->mutable_drag_coefficient()->Add(beta.begin(), beta.end());
  out->mutable_stress_divergence()->Add(tau.begin(), tau.end());
  ++window_;
  auto* d = done.mutable_diagnostics();
  protocol::addScalar(*d, schema::fluid_keys::kPressureDrop, dp);
  protocol::addScalar(*d, schema::fluid_keys::kContinuityResidual, st.continuityResidual);
  protocol::addScalar(*d, schema::fluid_keys::kDragForceZ, force[2]);
  protocol::addScalar(*d, schema::fluid_keys::kMomentumExchangedX, impulse_[0]);
  protocol::addScalar(*d, schema::fluid_keys::kMomentumExchangedY, impulse_[1]);
  protocol::addScalar(*d, schema::fluid_keys::kMomentumExchangedZ, impulse_[2]);
  protocol::addScalar(*d, schema::fluid_keys::kForceLostToSolidsZ, s.sourceLost()[2]);
  protocol::addScalar(*d, schema::fluid_keys::kMinVoidFraction, s.minVoidFraction());
  protocol::addScalar(*d, schema::fluid_keys::kCourant, s.courant(dt));
  protocol::addScalar(*d, schema::fluid_keys::kSuperficialVelocityZ, s.superficialVelocity(2));
  protocol::addScalar(*d, schema::fluid_keys::kPressureIterations, st.pressureIterations);
  protocol::addScalar(*d, schema::fluid_keys::kMomentumIterations, st.momentumIterations);
  protocol::addScalar(*d, schema::fluid_keys::kParticles, n);
  protocol::addScalar(*d, schema::fluid_keys::kUnmappedParticles, static_cast<double>(s.unmappedParticles()));
  // Continuity bookkeeping of the window (DataSchema.hpp): the fluid's volume change,
  // inflow - outflow, equals the particle volume it gave way to, minus what came in with
  // inserted particles, plus what vanished inside the domain; the balance is what is left.
  const double pv = frozen_ ? 0.0 : s.particleVolume();
  const double volIn = st.inflow * dt, volOut = st.outflow * dt;
  const double added = frozen_ ? 0.0 : s.volumeAppeared(), vanished = frozen_ ? 0.0 : s.volumeVanished();
  protocol::addScalar(*d, schema::fluid_keys::kInflowVolume, volIn);
  protocol::addScalar(*d, schema::fluid_keys::kOutflowVolume, volOut);
  protocol::addScalar(*d, schema::fluid_keys::kParticleVolume, pv);
  protocol::addScalar(*d, schema::fluid_keys::kVolumeInserted, added);
  protocol::addScalar(*d, schema::fluid_keys::kVolumeVanished, vanished);
  protocol::addScalar(*d, schema::fluid_keys::kVolumeBalance, (volIn - volOut) + (pv - particleVolume_) - (added - vanished));
  protocol::addScalar(*d, schema::fluid_keys::kGhostParticles, static_cast<double>(s.ghostParticles()));
  particleVolume_ = pv;
  protocol::addScalar(*d, schema::kComputeSeconds,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

std::vector<std::string> FluidService::writeState(const std::string& dir, uint64_t nextWindow) {
  if (!solver_) throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "checkpoint before configure");
  PartialFile partial(dir + "/fluid.h5");  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    protocol::writeStateHeader(f, implementation(), nextWindow, cfg_);
    solver_->writeState(f);
    f.write<double>("/momentum_exchanged", {impulse_[0], impulse_[1], impulse_[2]});
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  return {"fluid.h5"};
}

uint64_t FluidService::readState(const std::string& dir, const std::vector<std::string>&) {
  try {
    Hdf5File f(dir + "/fluid.h5", Hdf5File::Mode::ReadOnly);
    pb::ConfigureDone ignored;
    // The checkpoint's own setup; a frozen field is read below instead of spun up again.
    pb::Configure setup = protocol::readStateSetup(f, dir + "/fluid.h5");
    // The thread count is the running configuration's, not the checkpoint's: it is how the
    // run uses this machine (e.g. one thread each for two cases at once), and the state is
    // the same bits for every count (FluidThreads), so a restart on fewer threads continues
    // bit for bit. Without a configure first, the checkpoint's.
    if (solver_ && cfg_.has_fluid() && setup.has_fluid()) setup.mutable_fluid()->set_threads(cfg_.fluid().threads());
    setUp(setup, ignored, false);
    solver_->readState(f);
    const auto m = f.readExact<double>("/momentum_exchanged", 3);
    for (int q = 0; q < 3; ++q) impulse_[q] = m[q];
    particleVolume_ = solver_->particleVolume();
    window_ = protocol::readStateWindow(f);
    return window_;
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
}

void FluidService::writeSnapshot(const pb::Snapshot& req, pb::SnapshotDone& done) {
  if (!solver_) throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "snapshot before configure");
  const FluidSolver& s = *solver_;
  const Grid& g = s.grid();
  const std::vector<int32_t> solid(s.solidCells().begin(), s.solidCells().end());
  const std::string file = req.stem() + ".h5";
  const uint64_t nx = static_cast<uint64_t>(g.nx()), ny = static_cast<uint64_t>(g.ny()),
                 nz = static_cast<uint64_t>(g.nz());
  namespace F = protocol::schema::fluid;
  using protocol::schema::writeDataset;
  protocol::schema::Extents ext;
  ext.cells[0] = nx;
  ext.cells[1] = ny;
  ext.cells[2] = nz;
  PartialFile partial(req.directory() + "/" + file);  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    f.setAttribute("/", "time", req.time());
    f.setAttribute("/", "window", static_cast<int64_t>(req.window()));
    writeDataset(f, F::kXNodes, g.ax[0].node, ext, done, file);
    writeDataset(f, F::kYNodes, g.ax[1].node, ext, done, file);
    writeDataset(f, F::kZNodes, g.ax[2].node, ext, done, file);
    writeDataset(f, F::kPressure, s.pressure(), ext, done, file);
    writeDataset(f, F::kVoidFraction, s.voidFraction(), ext, done, file);
    writeDataset(f, F::kVelocity, s.cellVelocities(), ext, done, file);
    writeDataset(f, F::kPressureGradient, s.cellPressureGradients(), ext, done, file);
    writeDataset(f, F::kSolid, solid, ext, done, file);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  done.add_files(file);
  done.set_topology(F::kTopology);
}

}  // namespace cfddem::fluid
