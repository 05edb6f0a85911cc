// Fluid verification (label physics), each against a stated analytic or published value.
// The solver is driven in-process through fluid_core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "cfddem/fluid/FluidService.hpp"
#include "FluidSetupFactory.hpp"
#include "cfddem/fluid/FluidSolver.hpp"
#include "cfddem/common/Hdf5File.hpp"

using namespace cfddem;
using namespace cfddem::fluid;

namespace {

/// The config factory's defaults (orchestrator/config/FluidSetupFactory.cpp) for every value
/// a test does not set, with the given drag law and its registry defaults; the fluid
/// service keeps none of its own.
FluidParams factoryDefaults(const std::string& law = "gidaspow") {
  auto ctx = std::make_shared<orch::ConfigContext>();
  protocol::pb::FluidSetup fl;
  {
    orch::ConfigNode f(YAML::Load("{density: 1, viscosity: 1, inlet_velocity: 0, grid: {nx: 2, ny: 2, nz: 2}, "
                                  "drag: {law: " + law + "}}"),
                       "fluid", ctx);
    orch::readFluidSetup(f, 1e-6, 1e-8, fl);
  }
  EXPECT_TRUE(ctx->problems.empty()) << ctx->problems.front();
  fl.set_particle_diameter(1e-6);
  FluidParams p;
  readFluidParams(fl, p);
  return p;
}

Grid makeGrid(const std::array<double, 3>& L, const std::array<int, 3>& n, const std::array<Face, 6>& faces,
              const std::array<double, 3>& stretch = {1, 1, 1}) {
  Grid g;
  for (int f = 0; f < 6; ++f) g.face[f] = faces[f];
  for (int a = 0; a < 3; ++a) g.ax[a] = makeAxis(0.0, L[a], n[a], stretch[a], Stretch::Centre, faces[2 * a] == Face::Periodic);
  return g;
}

/// Runs steps of dt until the relative change of the superficial velocity along d per step
/// falls below tol; returns the number of steps.
int runToSteady(FluidSolver& s, double dt, int d, double tol, int maxSteps) {
  double prev = s.superficialVelocity(d);
  for (int n = 1; n <= maxSteps; ++n) {
    s.step(dt);
    const double u = s.superficialVelocity(d);
    if (std::fabs(u - prev) <= tol * std::fabs(u)) return n;
    prev = u;
  }
  return maxSteps;
}

// Plane Poiseuille flow between no-slip walls at y = 0 and y = H, driven by a mean pressure
// gradient G along z (periodic x, z): w(y) = G / (2 mu) y (H - y) (exact solution of the
// steady Navier-Stokes equations). Returns the largest error relative to the centre speed.
double poiseuilleError(int ny, double stretch) {
  const double H = 1.0, G = 1.0, mu = 1.0;
  Grid g = makeGrid({0.25, H, 0.25}, {2, ny, 2},
                    {Face::Periodic, Face::Periodic, Face::Wall, Face::Wall, Face::Periodic, Face::Periodic},
                    {1, stretch, 1});
  FluidParams p = factoryDefaults();
  p.rho = 1.0;
  p.mu = mu;
  p.meanPressureGradient = {0, 0, -G};
  p.momentumTolerance = 1e-13;
  p.pressureTolerance = 1e-13;
  p.maxIterations = 2000;
  FluidSolver s;
  s.setup(g, {}, p);
  runToSteady(s, 0.05, 2, 1e-13, 20000);
  const double wmax = G * H * H / (8 * mu);
  double err = 0;
  const auto shape = s.componentShape(2);
  for (int j = 0; j < shape[1]; ++j) {
    const double y = g.ax[1].centre[j];
    const double exact = G / (2 * mu) * y * (H - y);
    const double w = s.velocity(2)[(static_cast<size_t>(0) * shape[1] + j) * shape[0]];
    err = std::max(err, std::fabs(w - exact) / wmax);
  }
  return err;
}

}  // namespace

TEST(FluidPhysics, PlanePoiseuilleWithinOnePercentAndSecondOrder) {
  const double e8 = poiseuilleError(8, 1.0), e16 = poiseuilleError(16, 1.0), e32 = poiseuilleError(32, 1.0);
  std::printf("Poiseuille max error / w_max: ny=8 %.3e  ny=16 %.3e  ny=32 %.3e  orders %.2f %.2f\n", e8, e16, e32,
              std::log2(e8 / e16), std::log2(e16 / e32));
  EXPECT_LT(e16, 0.01);
  EXPECT_LT(e32, 0.01);
  EXPECT_GT(std::log2(e8 / e16), 1.8);
  EXPECT_GT(std::log2(e16 / e32), 1.8);
  // A stretched grid (cells refined at the centre, ratio 3) converges as well.
  const double s16 = poiseuilleError(16, 3.0), s32 = poiseuilleError(32, 3.0);
  std::printf("Poiseuille stretched (ratio 3): ny=16 %.3e  ny=32 %.3e  order %.2f\n", s16, s32, std::log2(s16 / s32));
  EXPECT_LT(s32, 0.01);
  EXPECT_GT(std::log2(s16 / s32), 1.5);
}

namespace {
// Stokes flow through a simple cubic array of spheres (periodic unit cell with one sphere
// at its centre), driven by a mean pressure gradient G. At steady state the total force per
// sphere, including the mean pressure-gradient part, is F = G L^3; U is the superficial
// velocity. K = F / (6 pi mu a U).
double cubicArrayK(double solidFraction, int n) {
  const double L = 1.0, mu = 1.0, G = 1.0;
  const double a = std::cbrt(3.0 * solidFraction / (4.0 * M_PI)) * L;
  Grid g = makeGrid({L, L, L}, {n, n, n},
                    {Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic});
  FluidParams p = factoryDefaults();
  p.rho = 1.0;  // U ~ 0.02: Re = rho U a / mu < 0.01, inertia changes K by < 1e-4
  p.mu = mu;
  p.meanPressureGradient = {0, 0, -G};
  p.momentumTolerance = 1e-10;
  p.pressureTolerance = 1e-10;
  p.pressureRelTolerance = 0;
  p.maxIterations = 3000;
  FluidSolver s;
  s.setup(g, {Sphere{{0.5 * L, 0.5 * L, 0.5 * L}, a}}, p);
  // The steady state does not depend on dt (checked: dt = h^2, 10 h^2, 100 h^2 give the same
  // K to 6 digits); 10 h^2 reaches it in the fewest steps.
  const double h = L / n;
  runToSteady(s, 10 * h * h * p.rho / mu, 2, 1e-9, 5000);
  const double U = s.superficialVelocity(2);
  return G * L * L * L / (6 * M_PI * mu * a * U);
}
}  // namespace

TEST(FluidPhysics, StokesFlowThroughSimpleCubicArrayMatchesZickHomsy) {
  // Zick & Homsy (1982), J. Fluid Mech. 115, 13-26, table 2 (simple cubic).
  const double phi[3] = {0.027, 0.064, 0.125};
  const double ref[3] = {2.008, 2.810, 4.292};
  const int res[3] = {16, 24, 32};
  for (int c = 0; c < 3; ++c) {
    double K[3], err[3];
    for (int r = 0; r < 3; ++r) {
      K[r] = cubicArrayK(phi[c], res[r]);
      err[r] = std::fabs(K[r] / ref[c] - 1.0);
    }
    std::printf("phi %.3f: K(16^3) %.4f  K(24^3) %.4f  K(32^3) %.4f  (Zick-Homsy %.3f; errors %.2f%% %.2f%% %.2f%%)\n",
                phi[c], K[0], K[1], K[2], ref[c], 100 * err[0], 100 * err[1], 100 * err[2]);
    EXPECT_LT(err[2], 0.05) << "phi " << phi[c];
    EXPECT_LT(err[2], err[0]) << "no convergence with refinement at phi " << phi[c];
  }
}

namespace {
/// Samples grad p and div tau at the given points (frozen particles of radius r).
void sampleForces(const FluidSolver& cs, const std::vector<std::array<double, 3>>& pts, double r,
                  std::vector<double>& g, std::vector<double>& t) {
  FluidSolver& s = const_cast<FluidSolver&>(cs);
  std::vector<uint64_t> ids;
  std::vector<double> x, v, rad, u, e, b;
  for (size_t i = 0; i < pts.size(); ++i) {
    ids.push_back(i + 1);
    rad.push_back(r);
    for (int q = 0; q < 3; ++q) {
      x.push_back(pts[i][q]);
      v.push_back(0.0);
    }
  }
  s.setParticlesFrozen(pts.size(), ids.data(), x.data(), v.data(), rad.data());
  s.sample(u, g, e, b, &t);
}
}  // namespace

// Model A's viscous force on a particle, V_p div tau (docs/physics.md §2; Zhou et al. 2010,
// JFM 661), sampled with the weights of grad p. In steady Stokes flow the momentum balance
// is grad p = mu lap u = div tau (Stokes equations), so the undisturbed-flow force
// V_p (-grad p + div tau) on a small particle vanishes; -V_p grad p alone does not.
// (1) Plane Poiseuille flow (periodic x, z; walls at y = 0, H; driving gradient -G): at every
// height, the wall cells included, div tau_z = grad p_z = -G.
// (2) Stokes flow through a simple cubic array (phi 0.064, 16^3, Re ~ 1e-5) round the
// sphere, where grad p reaches several G: |div tau - grad p| stays a small fraction of
// |grad p| on a shell half a cell off the surface (the cut cells) and through the cell.
TEST(FluidPhysics, ViscousStressDivergenceBalancesThePressureGradientInSteadyStokesFlow) {
  {
    const double H = 1.0, G = 1.0;
    Grid g = makeGrid({0.25, H, 0.25}, {2, 16, 2},
                      {Face::Periodic, Face::Periodic, Face::Wall, Face::Wall, Face::Periodic, Face::Periodic});
    FluidParams p = factoryDefaults();
    p.rho = 1.0;
    p.mu = 1.0;
    p.meanPressureGradient = {0, 0, -G};
    p.momentumTolerance = 1e-13;
    p.pressureTolerance = 1e-13;
    p.maxIterations = 2000;
    p.kernelSigma = 0.5 * H / 16;
    FluidSolver s;
    s.setup(g, {}, p);
    runToSteady(s, 0.05, 2, 1e-13, 20000);
    std::vector<std::array<double, 3>> pts;
    for (int j = 0; j < 16; ++j) pts.push_back({0.1, (j + 0.5) * H / 16, 0.1});
    std::vector<double> gp, tau;
    sampleForces(s, pts, 0.25 * H / 16, gp, tau);
    double worst = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      EXPECT_NEAR(gp[3 * i + 2], -G, 1e-12);
      worst = std::max(worst, std::fabs(tau[3 * i + 2] - gp[3 * i + 2]));
      EXPECT_NEAR(tau[3 * i], 0.0, 1e-9);
      EXPECT_NEAR(tau[3 * i + 1], 0.0, 1e-9);
    }
    std::printf("Poiseuille: max |div tau_z - grad p_z| / G = %.2e over 16 heights (wall cells included)\n", worst / G);
    EXPECT_LT(worst, 1e-6 * G);
  }
  {
    const double L = 1.0, mu = 1.0, G = 1.0, phi = 0.064;
    const int n = 16;
    const double a = std::cbrt(3.0 * phi / (4.0 * M_PI)) * L, h = L / n;
    Grid g = makeGrid({L, L, L}, {n, n, n},
                      {Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic, Face::Periodic});
    FluidParams p = factoryDefaults();
    p.rho = 1e-3;
    p.mu = mu;
    p.meanPressureGradient = {0, 0, -G};
    p.momentumTolerance = 1e-11;
    p.pressureTolerance = 1e-11;
    p.pressureRelTolerance = 0;
    p.maxIterations = 3000;
    p.kernelSigma = 0.5 * h;
    FluidSolver s;
    s.setup(g, {Sphere{{0.5 * L, 0.5 * L, 0.5 * L}, a}}, p);
    runToSteady(s, 10 * h * h * p.rho / mu, 2, 1e-11, 20000);
    std::vector<std::array<double, 3>> pts;
    for (int it = 0; it < 9; ++it)      // polar angle
      for (int ip = 0; ip < 8; ++ip) {  // azimuth
        const double th = M_PI * (it + 0.5) / 9, ph = 2 * M_PI * ip / 8, rr = a + 0.5 * h;
        pts.push_back({0.5 * L + rr * std::sin(th) * std::cos(ph), 0.5 * L + rr * std::sin(th) * std::sin(ph),
                       0.5 * L + rr * std::cos(th)});
      }
    for (int q = 0; q < 40; ++q) pts.push_back({0.03 + 0.0234 * q, 0.1 + 0.02 * q, 0.97 - 0.0237 * q});
    std::vector<double> gp, tau;
    sampleForces(s, pts, 0.25 * h, gp, tau);
    double worst = 0, gmax = 0, sumRel = 0;
    size_t inFluid = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      double d2 = 0, g2 = 0;
      for (int q = 0; q < 3; ++q) {
        d2 += std::pow(tau[3 * i + q] - gp[3 * i + q], 2);
        g2 += gp[3 * i + q] * gp[3 * i + q];
      }
      worst = std::max(worst, std::sqrt(d2));
      gmax = std::max(gmax, std::sqrt(g2));
      if (g2 > 0) {  // points inside the sphere are not sampled
        sumRel += std::sqrt(d2 / g2);
        ++inFluid;
      }
    }
    std::printf("cubic array: |grad p| up to %.2f G; max |div tau - grad p| = %.2e G, mean relative %.2e (%zu points)\n",
                gmax / G, worst / G, sumRel / inFluid, inFluid);
    EXPECT_GT(gmax, 2.0 * G) << "the shell should see the sphere's pressure field";
    EXPECT_GT(inFluid, 100u);
    EXPECT_LT(worst, 1e-3 * gmax);
  }
}

namespace {
// Black liquor at the likelier viscosity (docs/case.md) with the given inlet speed, kernel
// bandwidth and drag law, for 1-um particles.
FluidParams liquor(double inlet, double sigma, const std::string& law) {
  FluidParams p = factoryDefaults(law);
  p.rho = 1004;
  p.mu = 1.467e-3;
  p.inletVelocity = inlet;
  p.initialVelocity = inlet;
  p.kernelSigma = sigma;
  p.kernelCutoff = 3;
  p.voidFloor = 0.2;
  p.dragLaw = law;
  p.drag.rho = p.rho;
  p.drag.mu = p.mu;
  p.drag.d = 1e-6;
  return p;
}

// A box L x L x Lz with symmetry sides and inlet/outlet along z.
Grid channel(double L, double Lz, int n, int nz) {
  return makeGrid({L, L, Lz}, {n, n, nz},
                  {Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Inlet, Face::Outlet});
}

// The study's box (20 x 20 x 60 um, symmetry sides, inlet/outlet along z) with its grain.
FluidSolver studyBox(int nx, int ny, int nz, double sigma, const std::string& law = "gidaspow", double inlet = 0.5) {
  Grid g = makeGrid({20e-6, 20e-6, 60e-6}, {nx, ny, nz},
                    {Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Symmetry, Face::Inlet, Face::Outlet});
  FluidSolver s;
  s.setup(g, {Sphere{{10e-6, 10e-6, 30e-6}, 5e-6}}, liquor(inlet, sigma, law));
  return s;
}

double relDiff(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }
}  // namespace

// Kernel weights sum to one over fluid cells, so the spread volume and the spread force
// equal the particle's to round-off, also next to symmetry planes, in corners and touching
// the grain (docs/physics.md §4). At the inlet and the outlet the part of the kernel beyond
// the face is outside the domain: the weights sum to the Gaussian mass inside,
// (Phi(d/sigma) - Phi(-3)) / (Phi(3) - Phi(-3)) for a centre at distance d from the face
// (the cutoff at 3 sigma), so that a particle leaves through the outlet smoothly (issue 10).
TEST(FluidPhysics, KernelConservesVolumeAndForceNextToWallsAndGrains) {
  FluidSolver s = studyBox(40, 40, 120, 1e-6);
  const double r = 0.5e-6, vp = 4.0 / 3.0 * M_PI * r * r * r;
  const std::vector<std::array<double, 3>> where = {
      {10e-6, 10e-6, 10e-6},       // free
      {0.3e-6, 10e-6, 10e-6},      // on a symmetry plane
      {0.2e-6, 19.8e-6, 12e-6},    // in a corner of two symmetry planes
      {10e-6, 10e-6, 0.6e-6},      // at the inlet
      {10e-6, 10e-6, 59.5e-6},     // at the outlet
      {15.55e-6, 10e-6, 30e-6},    // touching the grain
      {10e-6, 10e-6, 24.45e-6},    // touching the grain upstream
      {13.9e-6, 13.9e-6, 30e-6},   // grain, off-axis
  };
  const Grid& g = s.grid();
  const auto Phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
  for (const auto& x : where) {
    const double v[3] = {0, 0, 0}, F[3] = {1.5e-9, -2.5e-9, 4.0e-9};
    const double toFace = std::min(x[2], 60e-6 - x[2]) / 1e-6;  // in sigmas
    const double inside = toFace >= 3 ? 1.0 : (Phi(toFace) - Phi(-3)) / (Phi(3) - Phi(-3));
    s.setParticles(1, nullptr, x.data(), v, &r, F);
    double wsum = 0;
    s.kernel().forEach(0, [&](size_t cell, double w) {
      wsum += w;
      EXPECT_FALSE(s.solidCells()[cell]) << "weight inside the grain";
    });
    double spread = 0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i)
          spread += (1.0 - s.voidFraction()[g.cell(i, j, k)]) * g.cellVolume(i, j, k);
    EXPECT_LT(std::fabs(wsum - inside), 1e-12) << x[0] << " " << x[1] << " " << x[2];
    EXPECT_LT(relDiff(spread, inside * vp), 1e-12) << x[0] << " " << x[1] << " " << x[2];
    EXPECT_LT(std::fabs(s.kernel().insideFraction(0) - inside), 1e-12);
    const auto f = s.sourceForce();
    for (int q = 0; q < 3; ++q) EXPECT_LT(relDiff(-f[q], inside * F[q]), 1e-12) << "component " << q;
    for (int q = 0; q < 3; ++q) EXPECT_EQ(s.sourceLost()[q], 0.0);
  }
  // Mirroring: a particle at distance d from a symmetry plane gives the void fraction of a
  // particle and its mirror image in an unbounded box, i.e. the field is symmetric about
  // the plane when folded: the first two cell layers carry the Gaussian mass of
  // [-2h, 2h] - folded - which exceeds the truncated one.
  const double x0[3] = {0.25e-6, 10e-6, 10e-6}, v[3] = {0, 0, 0};
  s.setParticles(1, nullptr, x0, v, &r, nullptr);
  double layer0 = 0;
  s.kernel().forEach(0, [&](size_t cell, double w) {
    if (cell % static_cast<size_t>(g.nx()) == 0) layer0 += w;
  });
  // Gaussian (sigma 1 um) mass of [0, 0.5 um] plus its mirror [-0.5 um, 0], about x0 = 0.25 um:
  const double s2 = std::sqrt(2.0) * 1e-6;
  const double expected = 0.5 * (std::erf((0.5e-6 - 0.25e-6) / s2) - std::erf((-0.5e-6 - 0.25e-6) / s2));
  // (cutoff 3 sigma truncates a further 0.27 %, restored by the normalisation)
  EXPECT_NEAR(layer0, expected, 0.01 * expected);
}

// Pressure drop through a fixed bed of kernel particles with the Gidaspow/Ergun drag at
// eps ~ 0.62 against Ergun (1952): -dp/dz = 150 (1-eps)^2 mu U / (eps^3 d^2)
// + 1.75 (1-eps) rho U^2 / (eps^3 d), U superficial. With model A (-eps grad p in the fluid)
// the fluid's balance eps dp/dz = K u (u = U/eps) is exactly Ergun. The particles are held
// (v = 0); the drag on each is beta (u_p - 0) from the previous samples, as the DEM would
// report it; the fluid's momentum source equals minus their sum to round-off.
TEST(FluidPhysics, FixedBedPressureDropMatchesErgun) {
  const double Lx = 10e-6, Lz = 40e-6, d = 1e-6, U = 0.02;
  Grid g = channel(Lx, Lz, 20, 80);
  FluidParams p = liquor(U, 1e-6, "gidaspow");
  p.drag.d = d;
  p.pressureTolerance = 1e-10;
  p.pressureRelTolerance = 0;
  p.momentumTolerance = 1e-10;
  FluidSolver s;
  s.setup(g, {}, p);
  // Bed 10..30 um: a 9 x 9 x 18 lattice, jittered by a fixed pattern.
  std::vector<double> x, v, r;
  const int nl = 9, nzl = 18;
  const double sx = Lx / nl, sz = 20e-6 / nzl;
  for (int k = 0; k < nzl; ++k)
    for (int j = 0; j < nl; ++j)
      for (int i = 0; i < nl; ++i) {
        const double jit = 0.1 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
        x.insert(x.end(), {(i + 0.5 + jit) * sx, (j + 0.5 - jit) * sx, 10e-6 + (k + 0.5 + 0.5 * jit) * sz});
        v.insert(v.end(), {0, 0, 0});
        r.push_back(0.5 * d);
      }
  const size_t n = r.size();
  std::vector<double> drag(3 * n, 0.0), us, gs, es, beta;
  double dropPrev = 0;
  int steps = 0;
  for (; steps < 400; ++steps) {
    s.setParticles(n, nullptr, x.data(), v.data(), r.data(), drag.data());
    double total[3] = {0, 0, 0};
    for (size_t i = 0; i < n; ++i)
      for (int q = 0; q < 3; ++q) total[q] += drag[3 * i + q];
    const auto src = s.sourceForce();
    for (int q = 0; q < 3; ++q) EXPECT_LE(std::fabs(src[q] + total[q]), 1e-12 * (std::fabs(total[2]) + 1e-300));
    s.step(1e-8);
    s.sample(us, gs, es, beta);
    for (size_t i = 0; i < n; ++i)
      for (int q = 0; q < 3; ++q) drag[3 * i + q] = beta[i] * (us[3 * i + q] - v[3 * i + q]);
    const double drop = s.pressureDrop();
    if (steps > 20 && std::fabs(drop - dropPrev) < 1e-9 * std::fabs(drop)) break;
    dropPrev = drop;
  }
  // Gradient and void fraction over the middle of the bed, 15..25 um.
  auto layerMean = [&](const std::vector<double>& f, int k) {
    double sum = 0;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) sum += f[g.cell(i, j, k)];
    return sum / (g.nx() * g.ny());
  };
  const int k0 = 30, k1 = 49;  // cell centres 15.25 and 24.75 um
  const double grad = (layerMean(s.pressure(), k0) - layerMean(s.pressure(), k1)) / (g.ax[2].centre[k1] - g.ax[2].centre[k0]);
  double eps = 0;
  for (int k = k0; k <= k1; ++k) eps += layerMean(s.voidFraction(), k);
  eps /= (k1 - k0 + 1);
  const double ergun = 150 * (1 - eps) * (1 - eps) * p.mu * U / (eps * eps * eps * d * d) +
                       1.75 * (1 - eps) * p.rho * U * U / (eps * eps * eps * d);
  std::printf("fixed bed: eps %.4f, -dp/dz %.5e Pa/m, Ergun %.5e Pa/m (%.2f%%), %d steps\n", eps, grad, ergun,
              100 * (grad / ergun - 1), steps);
  EXPECT_GT(eps, 0.55);
  EXPECT_LT(eps, 0.7);
  EXPECT_LT(relDiff(grad, ergun), 0.05);
}

// A particle crossing the grid at constant speed, pushing the fluid with a constant force:
// the pressure drop must settle to F/A (momentum balance of the box, no shear on symmetry
// planes) and stay smooth while the particle crosses cell after cell (docs/physics.md §3).
// A kernel narrower than a cell (sigma = h/10, nearly "dump into the containing cell")
// shows the oscillation the default kernel removes, so the measure can fail.
namespace {
struct DriftResult {
  double meanDrop, roughness;
};
DriftResult driftingParticle(double sigma) {
  const double L = 10e-6, Lz = 30e-6;
  Grid g = channel(L, Lz, 20, 60);
  FluidParams p = liquor(0.0, sigma, "stokes");
  p.pressureTolerance = 1e-10;
  p.pressureRelTolerance = 0;
  p.momentumTolerance = 1e-10;
  FluidSolver s;
  s.setup(g, {}, p);
  const double vz = 2.0, r = 0.5e-6;
  const double F[3] = {0, 0, -3 * M_PI * p.mu * 1e-6 * vz};  // Stokes drag on the particle
  const double v[3] = {0, 0, vz};
  std::vector<double> drop;
  const double dt = 1e-8;
  for (int n = 0; n < 800; ++n) {
    const double x[3] = {5.1e-6, 4.9e-6, 8e-6 + vz * dt * n};
    s.setParticles(1, nullptr, x, v, &r, F);
    s.step(dt);
    drop.push_back(s.pressureDrop());
  }
  // Over the second half (the flow set up): mean and the largest second difference.
  double mean = 0, rough = 0;
  const size_t a = drop.size() / 2;
  for (size_t i = a; i < drop.size(); ++i) mean += drop[i];
  mean /= static_cast<double>(drop.size() - a);
  for (size_t i = a + 1; i + 1 < drop.size(); ++i)
    rough = std::max(rough, std::fabs(drop[i] - 0.5 * (drop[i - 1] + drop[i + 1])));
  return {mean, rough / std::fabs(mean)};
}
}  // namespace

TEST(FluidPhysics, DriftingParticleGivesSmoothPressureHistory) {
  const double L = 10e-6;
  const double expected = 3 * M_PI * 1.467e-3 * 1e-6 * 2.0 / (L * L);  // |F| / A
  const DriftResult wide = driftingParticle(1e-6), narrow = driftingParticle(0.05e-6);
  std::printf("drifting particle: sigma 1 um: mean drop %.5e Pa (F/A %.5e), roughness %.2e; sigma 0.05 um: "
              "roughness %.2e\n",
              wide.meanDrop, expected, wide.roughness, narrow.roughness);
  EXPECT_LT(relDiff(-wide.meanDrop, expected), 0.02);  // the fluid is pushed downstream: p_in < p_out
  EXPECT_LT(wide.roughness, 1e-3);
  EXPECT_GT(narrow.roughness, 10 * wide.roughness);
}

// Issue 10: particles that move with the fluid, inserted on a plane downstream of the inlet,
// change the pressure drop only by their drag: by the
// momentum balance of the box (docs/physics.md §3) dp - dp_clean = sum_p F_z,p / A, F the
// drag on the particles (here ~0: each moves with the velocity sampled at it). The clean bed
// is the same solver without particles, stepped in lockstep from the same spun-up flow (the
// study_quick grid and grain). Before the fix the inlet face took the first cell's eps (a
// particle there throttled the inflow) and an appearing particle entered eps^n at its own
// position (a momentum impulse): -1000 Pa at each insertion, +77 Pa while particles were
// near the inlet, +65/-52 Pa at the insertion window and the next. The plane lies beyond the
// kernel's reach (3 sigma) from the inlet face; a particle whose kernel straddles the inlet or
// the outlet face still disturbs the pressure drop by about 12-16 Pa (2-3 %) when it appears or
// leaves there (open in issue 10).
namespace {
struct ThroughTheBed {
  int inserted = 0, left = 0;
  double dpClean0 = 0;
  double worst = 0;      // max |dp - dp_clean - F_in/A| / dp_clean
  double worstPhys = 0;  // max |sum F_z / A| / dp_clean (all particles' drag)
  double worstIn = 0;    // max |F_in / A| / dp_clean (the part spread inside the domain)
  size_t ghostsLeft = 0;
};

/// Steps s (with particles) and clean (without) in lockstep from the same spun-up flow.
/// count particles of radius 0.5 um appear, one every `every` steps, at where(i), and move
/// with the fluid velocity sampled at them; a particle is removed once its centre is beyond
/// the outlet (z > 60 um), as the DEM does. Each step compares the pressure drop with the
/// clean bed's plus the physical part: the particles' drag spread inside the domain over the
/// cross-section, F_in/A (= sum F_z/A while no kernel straddles an open face).
ThroughTheBed particlesThroughTheBed(FluidSolver& s, FluidSolver& clean, int steps, int count, int every,
                                     const std::function<std::array<double, 3>(int)>& where) {
  const double dt = 1e-8, A = 20e-6 * 20e-6, r = 0.5e-6;
  ThroughTheBed out;
  std::vector<uint64_t> id;
  std::vector<double> x, v, rad, us, gs, es, beta, drag;
  uint64_t next = 1;
  for (int n = 0; n < steps; ++n) {
    if (n % every == 0 && out.inserted < count) {
      const auto w = where(out.inserted++);
      id.push_back(next++);
      x.insert(x.end(), w.begin(), w.end());
      v.insert(v.end(), {0, 0, 0});
      rad.push_back(r);
    }
    // The velocity of the fluid at each particle (sampled before this step), drag beta (u - v).
    s.setParticlesFrozen(id.size(), id.data(), x.data(), v.data(), rad.data());
    s.sample(us, gs, es, beta);
    drag.assign(3 * id.size(), 0.0);
    double fz = 0;
    for (size_t p = 0; p < id.size(); ++p) {
      for (int q = 0; q < 3; ++q) {
        v[3 * p + q] = us[3 * p + q];
        drag[3 * p + q] = beta[p] * (us[3 * p + q] - v[3 * p + q]);
      }
      fz += drag[3 * p + 2];
    }
    s.setParticles(id.size(), id.data(), x.data(), v.data(), rad.data(), drag.data(), dt);
    const double fIn = -(s.sourceForce()[2] + s.sourceLost()[2]);
    s.step(dt);
    clean.step(dt);
    const double dp = s.pressureDrop(), dpClean = clean.pressureDrop();
    if (n == 0) out.dpClean0 = dpClean;
    out.worst = std::max(out.worst, std::fabs(dp - dpClean - fIn / A) / dpClean);
    out.worstPhys = std::max(out.worstPhys, std::fabs(fz / A) / dpClean);
    out.worstIn = std::max(out.worstIn, std::fabs(fIn / A) / dpClean);
    // Move with the fluid; remove what crossed the outlet.
    size_t w = 0;
    for (size_t p = 0; p < id.size(); ++p) {
      for (int q = 0; q < 3; ++q) x[3 * p + q] += v[3 * p + q] * dt;
      if (x[3 * p + 2] > 60e-6) {
        ++out.left;
        continue;
      }
      id[w] = id[p];
      rad[w] = rad[p];
      for (int q = 0; q < 3; ++q) {
        x[3 * w + q] = x[3 * p + q];
        v[3 * w + q] = v[3 * p + q];
      }
      ++w;
    }
    id.resize(w);
    rad.resize(w);
    x.resize(3 * w);
    v.resize(3 * w);
  }
  out.ghostsLeft = s.ghostParticles();
  return out;
}
}  // namespace

// Issue 10, item 1: particles inserted with the local fluid velocity change the pressure
// drop by their drag only (sum F_z / A, the momentum balance of the box), within 1 % of the
// clean bed at every step. Before the fixes the insertion step read -977 Pa against 517 Pa.
TEST(FluidPhysics, InsertedParticlesChangeThePressureDropOnlyByTheirDrag) {
  const double zIns = 4e-6;
  FluidSolver s = studyBox(16, 16, 48, 1e-6);
  const SpinUpStats su = s.spinUp(2e-7, 1e-7, 20000);
  ASSERT_TRUE(su.converged);
  FluidSolver clean = s;
  const ThroughTheBed b = particlesThroughTheBed(s, clean, 420, 20, 20, [&](int i) {
    return std::array<double, 3>{2e-6 + 0.83e-6 * i, 17e-6 - 0.71e-6 * i, zIns};  // spread over the plane
  });
  std::printf("inserted %d at z = %g m; clean bed %.2f Pa; largest |dp - dp_clean - sum F_z/A| "
              "%.3e of the clean bed (physical part sum F_z/A at most %.3e of it)\n",
              b.inserted, zIns, b.dpClean0, b.worst, b.worstPhys);
  EXPECT_EQ(b.inserted, 20);
  EXPECT_EQ(b.left, 0);
  EXPECT_LT(b.worst, 0.01);
}

// Issue 10, item 1, the outlet: particles carried out through the outlet face change the
// pressure drop by the drag spread inside the domain only, within 1 % of the clean bed at
// every step, also while their kernels straddle the face and after the DEM removed them.
// Before the fix (kernel folded back at the outlet, a departed particle removed at once)
// each departure dipped the pressure drop by about 16 Pa (3 %).
TEST(FluidPhysics, ParticlesLeavingThroughTheOutletChangeThePressureDropOnlyByTheirDrag) {
  FluidSolver s = studyBox(16, 16, 48, 1e-6);
  const SpinUpStats su = s.spinUp(2e-7, 1e-7, 20000);
  ASSERT_TRUE(su.converged);
  FluidSolver clean = s;
  const ThroughTheBed b = particlesThroughTheBed(s, clean, 1700, 20, 10, [&](int i) {
    return std::array<double, 3>{2e-6 + 0.83e-6 * i, 17e-6 - 0.71e-6 * i, 55.5e-6};
  });
  std::printf("%d of %d left through the outlet, %zu kernels still inside; clean bed %.2f Pa; largest "
              "|dp - dp_clean - F_in/A| %.3e of the clean bed (F_in/A at most %.3e, sum F_z/A at most %.3e)\n",
              b.left, b.inserted, b.ghostsLeft, b.dpClean0, b.worst, b.worstIn, b.worstPhys);
  EXPECT_EQ(b.inserted, 20);
  EXPECT_EQ(b.left, 20);
  EXPECT_EQ(b.ghostsLeft, 0u);
  EXPECT_LT(b.worst, 0.01);
}

// A particle that changes its velocity pushes the fluid it displaces: the mixture's
// continuity (docs/physics.md §3, the void-fraction rate in the pressure equation) gives
// sum_faces eps A u = Q - V_p v_p through every cross-section the particle is in, so the
// fluid's momentum in the box, rho int eps u_z dV = rho (Q L - V_p v_z), changes by
// -rho V_p dv when the particle's velocity jumps by dv, and the box's momentum balance
// returns that change as a pressure impulse over the cross-section A:
// sum_n (dp_n - dp_clean,n - F_in,n / A) dt = -rho V_p dv / A (the drag F_in subtracted
// as in the tests above). This is the response seen in the study's pressure_drop.png at a
// JKR snap-in (a particle accelerated to ~10 m/s within one window): one-window excursions
// of -1400..+1500 Pa about 560 Pa. Here a particle upstream of the grain, moving with the
// fluid, is given dv = +2 m/s along z for 40 steps and then moves with the fluid again.
TEST(FluidPhysics, AJumpOfAParticlesVelocityGivesThePressureImpulseOfTheDisplacedFluid) {
  FluidSolver s = studyBox(16, 16, 48, 1e-6);
  const SpinUpStats su = s.spinUp(2e-7, 1e-7, 20000);
  ASSERT_TRUE(su.converged);
  FluidSolver clean = s;
  const double dt = 1e-8, A = 20e-6 * 20e-6, r = 0.5e-6, rho = 1004.0, dv = 2.0;
  const double vp = 4.0 / 3.0 * M_PI * r * r * r;
  const uint64_t id = 7;
  double x[3] = {6e-6, 14e-6, 8e-6}, v[3] = {0, 0, 0};
  std::vector<double> us, gs, es, beta, e;
  for (int n = 0; n < 160; ++n) {
    s.setParticlesFrozen(1, &id, x, v, &r);
    s.sample(us, gs, es, beta);
    const bool pulse = n >= 60 && n < 100;
    for (int q = 0; q < 3; ++q) v[q] = us[q] + (pulse && q == 2 ? dv : 0.0);
    double drag[3];
    for (int q = 0; q < 3; ++q) drag[q] = beta[0] * (us[q] - v[q]);
    s.setParticles(1, &id, x, v, &r, drag, dt);
    const double fIn = -(s.sourceForce()[2] + s.sourceLost()[2]);
    s.step(dt);
    clean.step(dt);
    e.push_back(s.pressureDrop() - clean.pressureDrop() - fIn / A);
    for (int q = 0; q < 3; ++q) x[q] += v[q] * dt;
  }
  // The jump's impulse arrives within one step (the incompressible fluid answers at once): the
  // velocity set at step 60 moves the particle during that step, and the fluid sees the moved
  // particle at step 61, as it sees the DEM's positions at the end of a window. So
  // e_61 dt = -rho V_p dv / A and e_101 dt = +rho V_p dv / A. Every other step
  // stays within 1 % of the clean bed (the bound of the momentum-balance tests above; what
  // remains there is the particle's disturbance of the inlet pressure while it slips).
  const double expected = rho * vp * dv / (A * dt);  // Pa
  double others = 0;
  for (int n = 0; n < 160; ++n)
    if (n != 61 && n != 101) others = std::max(others, std::fabs(e[static_cast<size_t>(n)]));
  const double dpClean = clean.pressureDrop();
  std::printf("jump: %.2f Pa, return: %.2f Pa (rho V_p dv / (A dt) = %.2f Pa); other steps at most %.3f Pa "
              "(clean bed %.1f Pa)\n",
              e[61], e[101], expected, others, dpClean);
  EXPECT_LT(relDiff(-e[61], expected), 0.01);
  EXPECT_LT(relDiff(e[101], expected), 0.01);
  EXPECT_LT(others, 0.01 * dpClean);
}
