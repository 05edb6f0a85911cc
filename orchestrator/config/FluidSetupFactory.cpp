#include "FluidSetupFactory.hpp"

#include "cfddem/models/drag/DragRegistry.hpp"
#include "SetupFields.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {
namespace pb = ::cfddem::v1;
namespace {

void readAxis(ConfigNode& grid, const char* cellsKey, const char* stretchKey, pb::StretchKind kind, pb::GridAxis& axis) {
  axis.set_cells(static_cast<uint32_t>(grid.integer(cellsKey, 2, kMaxCells)));
  axis.set_stretch(grid.number(stretchKey, 1.0, Range::closed(1.0, 100.0)));
  if (kind == pb::STRETCH_KIND_UNIFORM && axis.stretch() != 1.0)
    grid.problem(stretchKey, strformat("%s with stretch_kind uniform; expected 1 or stretch_kind geometric|centre",
                                       formatDouble(axis.stretch()).c_str()));
  axis.set_stretch_kind(axis.stretch() == 1.0 ? pb::STRETCH_KIND_UNIFORM : kind);
}

/// fluid.drag: the law by registry key, then each of its parameters (default from the
/// registry row, range checked against it), sent by name in the row's order.
void readDrag(ConfigNode& drag, pb::DragSetup& out) {
  std::vector<std::string> keys;
  for (const auto& law : fluid::drag::registry()) keys.push_back(law.key);
  out.set_law(drag.choice("law", "gidaspow", keys));
  const fluid::drag::LawSpec* law = fluid::drag::findLaw(out.law());
  if (law == nullptr) return;  // reported by choice()
  for (const auto& p : law->parameters) {
    const Range& r = p.range;
    auto* np = out.add_parameters();
    np->set_name(p.name);
    np->set_value(drag.number(p.name, p.defaultValue, r));
  }
  for (const auto& key : drag.keys()) {
    if (key == "law") continue;
    bool known = false;
    for (const auto& p : law->parameters) known = known || p.name == key;
    if (known) continue;
    drag.problem(key, strformat("not a parameter of drag law %s; it takes %s", law->key.c_str(),
                                fluid::drag::parameterNames(*law).c_str()));
    drag.markUsed(key);  // reported here, not again as an unknown key
  }
}

}  // namespace

void readFluidSetup(ConfigNode& f, double particleDiameter, double dtFluid, pb::FluidSetup& fl) {
  fl.set_density(f.number("density", Range::positive()));
  fl.set_viscosity(f.number("viscosity", Range::positive()));
  fl.set_inlet_velocity(f.number("inlet_velocity", Range{}));
  fl.set_outlet_pressure(f.number("outlet_pressure", 0.0, Range{}));
  fl.set_initial_velocity(f.number("initial_velocity", fl.inlet_velocity(), Range{}));
  *fl.mutable_mean_pressure_gradient() = toVec3(f.vec3("mean_pressure_gradient", {0, 0, 0}, Range{}));
  ConfigNode grid = f.child("grid");
  const pb::StretchKind kind = readChoice(grid, "stretch_kind", pb::STRETCH_KIND_CENTRE);
  readAxis(grid, "nx", "stretch_x", kind, *fl.mutable_grid_x());
  readAxis(grid, "ny", "stretch_y", kind, *fl.mutable_grid_y());
  readAxis(grid, "nz", "stretch_z", kind, *fl.mutable_grid_z());
  ConfigNode solver = f.childOrEmpty("solver");
  fl.set_algorithm(readChoice(solver, "algorithm", pb::PRESSURE_VELOCITY_COUPLING_PISO));
  fl.set_correctors(static_cast<uint32_t>(solver.integer("correctors", 2, 1, 20)));
  fl.set_outer_iterations(static_cast<uint32_t>(solver.integer("outer_iterations", 1, 1, 1000)));
  fl.set_pressure_tolerance(solver.number("pressure_tolerance", 1e-6, Range::open(0.0, 1.0)));
  fl.set_pressure_rel_tolerance(solver.number("pressure_rel_tolerance", 0.05, Range::closed(0.0, 0.99)));
  // The final corrector's initial pressure (Piso.cpp): 0 (default), the previous corrector's,
  // as OpenFOAM; 1 or 2, the last steps' final pressures extrapolated in time (13 % fewer
  // pressure iterations in the study, the pressure field then only as close to a converged
  // solve as the tolerance asks: tests/unit/test_fluid_pressure_guess.cpp).
  fl.set_pressure_guess_order(static_cast<uint32_t>(solver.integer("pressure_guess_order", 0, 0, 2)));
  fl.set_momentum_tolerance(solver.number("momentum_tolerance", 1e-5, Range::open(0.0, 1.0)));
  fl.set_max_linear_iterations(static_cast<uint32_t>(solver.integer("max_iterations", 200, 1, 100000)));
  // Iteration limit of the momentum solves: max(max_iterations, this).
  fl.set_momentum_fallback_iterations(
      static_cast<uint32_t>(solver.integer("momentum_fallback_iterations", 1000, 1, 100000)));
  // Smallest Shortley-Weller wall distance, in arm lengths (keeps the coefficients bounded).
  fl.set_min_cut_fraction(solver.number("min_cut_fraction", 1e-3, Range::open(0.0, 1.0)));
  fl.set_threads(static_cast<uint32_t>(solver.integer("threads", 1, 1, kMaxThreads)));
  fl.set_void_fraction_time(readChoice(solver, "void_fraction_time", pb::VOID_FRACTION_TIME_EULER));
  ConfigNode kernel = f.childOrEmpty("kernel");
  auto* k = fl.mutable_kernel();
  k->set_bandwidth(kernel.number("bandwidth", particleDiameter, Range::positive()));
  k->set_cutoff_sigmas(kernel.number("cutoff", 3.0, Range::closed(1.0, 10.0)));
  k->set_void_floor(kernel.number("void_floor", 0.2, Range::open(0.0, 1.0)));
  // The fluid velocity a particle feels (docs/physics.md §4): the resolved velocity
  // interpolated at the particle (default: interception by the grain then matches the
  // streamlines of the resolved flow; the kernel mean doubles it at d_p = sigma = 1 um), or
  // the kernel mean of the cell velocities.
  k->set_sampling(readChoice(kernel, "sampling", pb::SAMPLING_KIND_INTERPOLATE));
  // Model A's fluid forces on a particle beside the drag (docs/physics.md §2): -V_p grad p and
  // the viscous V_p div tau (default: Zhou et al. 2010, JFM 661, model A in full; in the slow
  // flow at the grain the two nearly cancel, and -V_p grad p alone pushed particles off the
  // grain's front, 27 % fewer captures than the streamlines), or -V_p grad p only.
  fl.set_particle_forces(readChoice(f, "particle_forces", pb::PARTICLE_FORCES_PRESSURE_AND_VISCOUS));
  ConfigNode drag = f.childOrEmpty("drag");
  readDrag(drag, *fl.mutable_drag());
  // two_way: the coupled CFD-DEM (docs/physics.md §2-5). one_way_frozen: the fluid solves the
  // clean-bed flow once at configure (spin-up until steady, not simulated time) and then
  // only samples that frozen field at the particles: no particle feedback, no fluid step.
  fl.set_coupling_mode(readChoice(f, "coupling_mode", pb::COUPLING_MODE_TWO_WAY));
  const bool frozen = fl.coupling_mode() == pb::COUPLING_MODE_ONE_WAY_FROZEN;
  // The spin-up: the clean-bed flow solved at configure, before t = 0, in pseudo-time (not
  // simulated time). one_way_frozen always takes it (the field it freezes); two_way takes it
  // when fluid.spinup is given, so that the particle phase starts in the developed flow
  // instead of one started impulsively from the uniform inlet velocity (issue 10), and
  // otherwise none (spinup_max_steps 0 on the wire).
  if (!frozen && !f.has("spinup")) {
    fl.set_spinup_tolerance(0.0);
    fl.set_spinup_max_steps(0);
    fl.set_spinup_dt(0.0);
    return;
  }
  // Steady when the largest change of a velocity unknown over one spin-up step is below
  // tolerance times the largest velocity; max_steps is the limit (a warning if reached);
  // dt is the spin-up's pseudo-time step (the steady field does not depend on it).
  ConfigNode spin = f.childOrEmpty("spinup");
  fl.set_spinup_tolerance(spin.number("tolerance", 1e-7, Range::open(0.0, 1.0)));
  fl.set_spinup_max_steps(static_cast<uint32_t>(spin.integer("max_steps", 50000, 1, 10000000)));
  fl.set_spinup_dt(spin.number("dt", dtFluid, Range::positive()));
}

}  // namespace cfddem::orch
