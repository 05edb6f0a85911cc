#pragma once
// Volume-averaged incompressible Navier-Stokes on a staggered (MAC) Cartesian grid
// (docs/physics.md §3, the study's eqs. 1-3), "model A" pairing: the fluid carries
// -eps grad p and the particles -V_p grad p (docs/physics.md §2), so a fixed bed obeys Ergun.
//
//   d(rho eps)/dt + div(rho eps u) = 0
//   d(rho eps u)/dt + div(rho eps u u) = -eps grad p + div(mu eps grad u) - S + rho eps g
//
// Time: implicit Euler; convection explicit (central, conservative); viscous term implicit;
// the particle source semi-implicit, S = S_dem + K (u^{n+1} - u^n) with K the kernel-spread
// drag coefficients: the explicit part is exactly the mean drag the DEM reports (momentum
// conserved to round-off at steady state), the implicit part keeps the step stable when
// K >> rho/dt (printed viscosity). Pressure-velocity coupling: PISO (Issa 1986) with
// nCorrectors correctors and optional outer (PIMPLE) iterations; the pressure equation
// includes the void-fraction rate, sum_f eps_f A_f u_f = -(eps^{n+1} - eps^n) V / dt.
//
// Grains: fixed no-slip spheres. A velocity unknown whose location lies inside a sphere is
// zero; a fluid unknown whose stencil arm crosses a sphere surface gets the wall distance
// theta*h on that arm (Shortley-Weller), so the velocity converges at second order and
// the drag with refinement (checked against Zick & Homsy 1982 in tests/physics).
//
// The class is defined by job across files: FluidSolver.cpp (set-up, state files),
// StaggeredUnknowns.cpp (unknowns per component, boundary kinds, Shortley-Weller arms
// through the ImmersedGrains, stencil data),
// MomentumAssembly.cpp (face eps, fluxes, momentum equation), Piso.cpp (the time step:
// predictor and pressure correctors), ParticleCoupling.cpp (kernel spreading of particle
// volume and drag, sampling at the particles) and FluidDiagnostics.cpp (cell fields and
// the diagnostics below).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cfddem/models/drag/DragRegistry.hpp"
#include "cfddem/fluid/Grid.hpp"
#include "cfddem/fluid/ImmersedGrains.hpp"
#include "cfddem/fluid/Kernel.hpp"
#include "cfddem/fluid/MacInterpolation.hpp"
#include "cfddem/fluid/PressureSolver.hpp"
#include "cfddem/fluid/Stencil7.hpp"

namespace cfddem {
class Hdf5File;
}

namespace cfddem::fluid {

// Every value comes from the Configure message (FluidService.cpp); the defaults live in the
// orchestrator's config factory (orchestrator/config/FluidSetupFactory.cpp), none here.
struct FluidParams {
  double rho = 0, mu = 0;
  double inletVelocity = 0;       // uniform w at the inlet face (m/s)
  double outletPressure = 0;      // Pa
  double initialVelocity = 0;     // initial uniform w
  std::array<double, 3> gravity{};
  std::array<double, 3> meanPressureGradient{};  // imposed dP/dx for periodic axes (Pa/m)
  int correctors = 0, outerIterations = 0;
  double pressureTolerance = 0, pressureRelTolerance = 0, momentumTolerance = 0;
  int maxIterations = 0;                // linear solver iteration limit
  int momentumFallbackIterations = 0;   // momentum solves run up to max(maxIterations, this)
  // Initial guess of the final PISO corrector's pressure (FluidSetup pressure_guess_order):
  // 0 the previous corrector's pressure; 1 or 2 the final pressures of the last two or three
  // steps extrapolated in time (linear or quadratic), when that many steps of the same dt
  // are known.
  int pressureGuessOrder = 0;
  double kernelSigma = 0, kernelCutoff = 0, voidFloor = 0;
  // How sample() gets the fluid velocity at a particle (KernelSetup.sampling): the kernel
  // mean of the cell-centre velocities, or the resolved MAC velocity interpolated at the
  // particle centre (MacInterpolation.hpp). Spreading is by the kernel either way.
  enum class Sampling { Kernel, Interpolate } sampling = Sampling::Kernel;
  // Model A's viscous force V_p div tau on the particles beside -V_p grad p (FluidSetup
  // particle_forces; docs/physics.md §2): sample() then also returns div tau.
  bool viscousParticleForce = false;
  std::string dragLaw;                  // a key of the drag registry (drag/DragRegistry.hpp)
  drag::Params drag;                    // rho, mu, d and the law's parameters in registry order
  double minCutFraction = 0;      // smallest Shortley-Weller wall distance, in arm lengths
  int threads = 1;                // fluid.solver.threads (Team.hpp: the same bits for every count)
};

struct StepStats {
  int momentumIterations = 0;     // summed over components and outer iterations
  int pressureIterations = 0;     // summed over correctors
  double continuityResidual = 0;  // max |sum_f flux + d(eps)/dt V| dt / V over cells
  // Volume flow (m^3/s) entering through the open faces on the low side of an axis (the
  // inlet) and leaving through those on the high side (the outlet), final fluxes eps A u.
  double inflow = 0, outflow = 0;
  // Wall time per phase (s): momentum assembly, momentum solves, pressure assembly, pressure solves.
  double tAssemble = 0, tMomentum = 0, tPressureBuild = 0, tPressureSolve = 0;
};

/// Result of FluidSolver::spinUp.
struct SpinUpStats {
  int steps = 0;             // steps taken
  bool converged = false;    // change fell below the tolerance within the step limit
  double change = 0;         // max|u^{n+1} - u^n| / max|u^{n+1}| of the last step
  double seconds = 0;        // wall time
};

class FluidSolver {
 public:
  void setup(const Grid& grid, const std::vector<Sphere>& grains, const FluidParams& params);

  /// Particles for the coming step: positions, velocities, radii (n each, vectors 3n) and
  /// the drag the DEM applied to each over the window (force on the particle, may be null).
  /// Maps the kernel, forms eps^{n+1}, the source S_dem and the implicit coefficient K.
  /// ids (n, may be null: then particles are matched by position in the list) identify
  /// particles that appeared (inserted) or vanished (left through the outlet) since the last
  /// call: their volume is taken as present in eps^n too, so that appearing in or leaving the
  /// grid does not act as a volume source in the continuity equation (the volume came in
  /// with, or leaves with, the flow). An appearing particle is placed in eps^n where it was
  /// one step before, x - v dtComing (the coming step's dt; 0 places it at x): it came in
  /// with the flow, so eps^{n+1} - eps^n is its advection, which the unchanged u^n carries.
  /// Placing it at x instead leaves eps^n u^n out of balance around it: the first corrector
  /// projects that away with a pressure impulse, +65 Pa on the pressure drop at the insertion
  /// window and -52 Pa at the next on the study_quick grid (issue 10).
  /// A vanishing particle whose kernel straddles an open face (it left through the outlet)
  /// stays in eps as a ghost, moved on by v dtComing per call, until its kernel is wholly
  /// outside: its volume then leaves the domain as the flow carries it, not at once (the
  /// kernel is not folded back at open faces, Kernel.hpp). Removing it at once was a dip of
  /// about 16 Pa per particle on the study_quick grid (issue 10).
  /// A particle that vanishes inside the domain leaves eps^n as well (no volume source).
  void setParticles(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r,
                    const double* meanDrag, double dtComing = 0.0);
  /// One time step of dt.
  StepStats step(double dt);
  /// The clean-bed flow for the one-way frozen mode: steps of dt without particles until the
  /// largest change of a velocity unknown over a step is below tol times the largest
  /// velocity (or maxSteps). Pseudo-time: the steady field of the discrete equations does
  /// not depend on dt.
  SpinUpStats spinUp(double dt, double tol, int maxSteps);
  /// One-way frozen mode: the particles for sample() only (positions, velocities, radii),
  /// mapped by the kernel; the fluid state (velocity, pressure, void fraction, sources) is
  /// left as it is, so the particles do not act on the fluid.
  void setParticlesFrozen(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r);
  /// Samples at the current particles: u (3n), grad p (3n), eps (n), beta (n) and, when
  /// stressDivergence is given, div tau (3n, Pa/m), with the same kernel weights as grad p.
  void sample(std::vector<double>& u, std::vector<double>& gradp, std::vector<double>& eps,
              std::vector<double>& beta, std::vector<double>* stressDivergence = nullptr) const;
  /// Switches how sample() gets the velocity (studies of the sampling on one frozen field).
  void setSampling(FluidParams::Sampling s) { prm_.sampling = s; }
  FluidParams::Sampling sampling() const { return prm_.sampling; }

  // Diagnostics.
  double pressureDrop() const;  // area-averaged inlet pressure - outlet pressure (or G.L periodic)
  double superficialVelocity(int d) const;  // volume average of u_d over the whole box
  double minVoidFraction() const;
  /// Particle volume the fluid sees, sum over fluid cells of (1 - eps) V (m^3): the
  /// particles' volume inside the domain, after the void floor.
  double particleVolume() const;
  /// Particle volume that appeared in (inserted) and vanished from (removed inside the
  /// domain) eps at the last setParticles, m^3: sources of the continuity balance.
  double volumeAppeared() const { return volumeAppeared_; }
  double volumeVanished() const { return volumeVanished_; }
  double courant(double dt) const;
  /// Total force the particles exert on the fluid (= -sum of the DEM drags spread), N.
  std::array<double, 3> sourceForce() const { return sourceTotal_; }
  /// Part of the spread force that landed only on fixed velocities (lost to solids), N.
  std::array<double, 3> sourceLost() const { return sourceLost_; }
  size_t unmappedParticles() const { return unmapped_; }
  /// Departed particles still leaving through an open face (in eps only).
  size_t ghostParticles() const { return ghostR_.size(); }

  // Access for tests and output.
  const Grid& grid() const { return grid_; }
  const Kernel& kernel() const { return kernel_; }
  const ImmersedGrains& grains() const { return grains_; }
  /// Trilinear interpolation of the resolved MAC velocity (MacInterpolation.hpp); refers to
  /// this solver's arrays, valid while it lives unchanged.
  MacInterpolation velocityInterpolation() const;
  const std::vector<double>& pressure() const { return p_; }
  const std::vector<double>& voidFraction() const { return eps_; }
  const std::vector<double>& velocity(int d) const { return comp_[d].u; }
  const std::vector<uint8_t>& solidCells() const { return solidCell_; }
  /// Cell-centre velocity (mean of the two faces per component), 3 per cell.
  const std::vector<double>& cellVelocities() const;
  /// Cell-centre pressure gradient (mean over the cell's non-fixed faces of the face
  /// gradient, plus the imposed mean gradient), 3 per cell.
  const std::vector<double>& cellPressureGradients() const;
  /// Cell-centre divergence of the viscous stress, div tau (Pa/m, 3 per cell): per velocity
  /// unknown the net viscous force of the momentum equation's own operator (its arms, the
  /// Shortley-Weller cuts at the grains, the walls) over eps V, averaged over the cell's two
  /// non-fixed faces per component (docs/physics.md §2, model A's V_p div tau).
  const std::vector<double>& cellStressDivergence() const;
  /// The net viscous force on each velocity unknown of component d (N; 0 on fixed ones), from
  /// the current velocity and void fraction: sum_f mu eps_f A_f (u_nb - u_c) / l_f with the
  /// cut and wall arms of assembleMomentum (tests compare it with the assembled matrix).
  /// Net viscous force per unknown of component d (ViscousStress.cpp); with need, only at
  /// the unknowns it flags (the others 0).
  void viscousForces(int d, std::vector<double>& f, const std::vector<uint8_t>* need = nullptr) const;
  /// The same, always recomputed from the geometry and eps (the path taken before a step);
  /// bit-identical to the matrix path after one (tests).
  void viscousForcesFromGeometry(int d, std::vector<double>& f, const std::vector<uint8_t>* need = nullptr) const;
  /// The assembled momentum matrix of component d (after a step), for tests.
  const Stencil7& momentumMatrix(int d) const { return comp_[d].m; }
  /// Spread implicit drag coefficient K per unknown of component d (kg/s), for tests.
  const std::vector<double>& spreadDragCoefficient(int d) const { return comp_[d].kimp; }
  const FluidParams& params() const { return prm_; }
  /// Face-array shape of component d.
  std::array<int, 3> componentShape(int d) const { return {comp_[d].n[0], comp_[d].n[1], comp_[d].n[2]}; }
  /// Position of velocity unknown (i,j,k) of component d.
  std::array<double, 3> unknownPosition(int d, int i, int j, int k) const;

  void writeState(Hdf5File& f) const;
  void readState(Hdf5File& f);

 private:
  /// Keeps the particles' ids, positions, velocities and radii, maps them onto the kernel
  /// and counts the unmapped ones (shared by the two-way and the frozen path).
  void storeParticles(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r);
  enum Kind : uint8_t { Free = 0, Fixed = 1, Outlet = 2 };
  struct Cut {
    uint32_t index;
    uint8_t arm;  // 0..5: -x,+x,-y,+y,-z,+z
    double theta;
  };
  struct Comp {
    int n[3] = {0, 0, 0};
    bool per[3] = {false, false, false};
    std::vector<uint8_t> kind;
    std::vector<double> fixed;                 // value of Fixed unknowns
    std::vector<uint8_t> inflow;               // 1 on the inlet face: particle-free fluid enters
    std::vector<double> u, uOld, flux;         // velocity, previous-step velocity, eps A u
    std::vector<double> epsF;                  // face void fraction (new), old
    std::vector<double> epsFOld;
    std::vector<double> src, kimp;             // spread source force (N) and K (kg/s) per unknown
    std::vector<double> cvw[3], dPlus[3], dMinus[3];  // control-volume widths, arm lengths
    std::vector<double> invPlus[3], invMinus[3];      // 1 / arm length (0 when absent)
    std::vector<Cut> cuts;
    std::vector<uint8_t> cutArms;              // per unknown: bit 2a+s set when that arm is cut
    // The viscous operator's self term beyond its arms, mu eps_f (tangential walls) + the
    // cuts' coef / theta, as the last assembly left it (MomentumAssembly.cpp; ViscousStress.cpp).
    std::vector<double> viscSelf;
    std::vector<double> hbya, rAU;             // PISO: H/a_P and 1/a_P
    std::vector<double> cond;                  // PISO: conductance (eps A)^2 / a_P (0 when Fixed)
    std::vector<double> kf;                    // PISO: eps A / a_P, the velocity correction's factor (0 when Fixed)
    std::vector<double> bNoP;                  // b without the pressure term
    Stencil7 m;
    // Static data per unknown for the passes after the assembly (which recomputes its
    // geometry from the axis arrays): face area, centre distance across the face,
    // neighbour per arm (-x,+x,-y,+y,-z,+z; itself when absent), the cells below/above
    // the face along d (-1 when absent), index into the pressure solver's face arrays
    // (-1 for fixed and outlet faces).
    std::vector<double> area, gdist;
    std::vector<int32_t> nb[6];
    std::vector<int32_t> cellLo, cellHi, pface;
    // Outlet unknowns, and the open faces (inlet or outlet) in index order (setup()).
    std::vector<int32_t> outlets, openFaces;
    size_t index(int i, int j, int k) const { return (static_cast<size_t>(k) * n[1] + j) * n[0] + i; }
    size_t size() const { return kind.size(); }
  };

  // StaggeredUnknowns.cpp
  void buildComponent(int d);
  void buildStencils(int d);
  double faceArea(int d, int i, int j, int k) const;
  // MomentumAssembly.cpp
  void computeFaceEps(const std::vector<double>& eps, int d, std::vector<double>& out) const;
  void computeFluxes();
  void assembleMomentum(int d, double dt);
  void addPressureToB(int d);
  // Piso.cpp
  void correctorStage(bool first, bool final, StepStats& st);
  /// cell(i, q) along row (j, k): q the flux C.flux out of the cell minus the flux into it.
  template <class Cell>
  void netOutflowRow(int j, int k, Cell&& cell) const;

  Grid grid_;
  ImmersedGrains grains_;
  FluidParams prm_;
  drag::Law law_ = nullptr;
  Comp comp_[3];
  std::vector<double> p_, eps_, epsOld_;
  // Final pressures of the previous steps for the final corrector's guess: pLag_[0] the
  // step before p_'s, pLag_[1] the one before that; pLags_ of them are valid, all from
  // steps of dt pLagDt_. pStart_: p_ at the start of the current step.
  std::vector<double> pLag_[2], pStart_;
  int pLags_ = 0;
  double pLagDt_ = 0;
  std::vector<uint8_t> solidCell_;
  PressureSolver psolver_;
  Team team_;
  std::vector<double> planeMax_;  // step(): continuity residual per plane
  mutable std::vector<double> diagPlane_;  // per-plane partial extremes of the diagnostics
  std::vector<double> pb_;
  Kernel kernel_;
  double dt_ = 0;
  // Particles of the coming step.
  std::vector<double> px_, pv_, pr_;
  std::vector<uint64_t> pid_;
  // Particles of the previous call (for appearing / vanishing particles).
  std::vector<uint64_t> prevIds_;
  std::vector<double> prevX_, prevV_, prevR_;
  // Departed particles whose kernel still reaches into the domain across an open face: in
  // eps only (no force, no sample), carried on with their last velocity until the kernel
  // has left (setParticles doc).
  std::vector<double> ghostX_, ghostV_, ghostR_;
  Kernel scratchKernel_;
  std::vector<double> solidVolScratch_, cellFScratch_, cellKScratch_;  // setParticles
  std::array<double, 3> sourceTotal_{}, sourceLost_{};
  double volumeAppeared_ = 0, volumeVanished_ = 0;
  size_t unmapped_ = 0;
  // FluidDiagnostics.cpp
  /// cellG_ (and, unless !withVelocity, cellU_) of the current state; the kernel's sample with
  /// the interpolated velocity (the default) reads no cell velocity.
  void updateCellFields(bool withVelocity = true) const;
  /// For each cell its two unknowns of component d (the faces below and above along d), by
  /// rows: body(cellRow, loRow, hiRow, j, k) for every grid row (j, k), the row's cells at
  /// cellRow + i, their lower unknowns at loRow + i and their upper ones at hiOf(d, loRow,
  /// hiRow, i) (hiRow + i, or loRow at the last cell of a periodic x axis); planes shared
  /// between the threads.
  template <class Body>
  void forCellFaceRows(int d, Body&& body) const {
    const Comp& C = comp_[d];
    const int ny = grid_.ny(), nz = grid_.nz();
    team_.each(nz, [&](int k) {
      for (int j = 0; j < ny; ++j) {
        int q[3] = {0, j, k};
        const size_t lo = C.index(0, j, k);
        q[d] = C.per[d] ? (q[d] + 1) % C.n[d] : q[d] + 1;
        const size_t hi = d == 0 ? lo + 1 : C.index(q[0], q[1], q[2]);
        body(grid_.cell(0, j, k), lo, hi, j, k);
      }
    });
  }
  /// Index of the upper unknown of cell i in a row of forCellFaceRows.
  size_t hiOf(int d, size_t loRow, size_t hiRow, int i) const {
    return d == 0 && comp_[0].per[0] && i == grid_.nx() - 1 ? loRow : hiRow + static_cast<size_t>(i);
  }
  /// value[c] of every unknown of component d, by rows: value(c, i, j, k) with (i, j, k) the
  /// unknown's own indices; planes shared between the threads.
  template <class Value>
  void forUnknownRows(int d, Value&& value) const {
    const Comp& C = comp_[d];
    team_.each(C.n[2], [&](int k) {
      for (int j = 0; j < C.n[1]; ++j) {
        const size_t row = C.index(0, j, k);
        for (int i = 0; i < C.n[0]; ++i) value(row + static_cast<size_t>(i), i, j, k);
      }
    });
  }
  mutable std::vector<double> faceScratch_;  // a value per unknown (updateCellFields, updateStressDivergence)
  mutable std::vector<uint8_t> faceOk_;      // per unknown: faceScratch_ counts (updateStressDivergence)
  mutable std::vector<double> viscF_;        // per unknown: the viscous force (updateStressDivergence)
  mutable std::vector<double> cellU_, cellG_, cellS_;
  mutable bool cellFieldsValid_ = false;    // cellG_ (and the stress's validity) of the current state
  mutable bool cellVelocityValid_ = false;  // cellU_ of that state
  // ViscousStress.cpp (computed on demand, only with the viscous particle force)
  void updateStressDivergence(const std::vector<uint8_t>* cells = nullptr) const;  // all cells, or those flagged
  void updateStressDivergenceAtParticles() const;  // the cells of the particles' kernels
  mutable std::vector<uint8_t> stressMask_, needUnknown_;
  mutable std::vector<int32_t> stressCells_;
  mutable bool stressValid_ = false;
  // The momentum matrix's arms and viscSelf hold the viscous operator of the current eps
  // (set by step(), cleared where eps changes: setup, readState, setParticles).
  bool viscousMatrixValid_ = false;
  mutable std::vector<double> selfScratch_;
};

}  // namespace cfddem::fluid
