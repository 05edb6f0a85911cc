// Capture on the grain against filtration theory (issue 15; label physics).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "cfddem/verification/CaptureStudy.hpp"
#include "cfddem/dem/DemSystem.hpp"
#include "cfddem/verification/FiltrationTheory.hpp"
#include "TestSupport.hpp"

using namespace cfddem;
using namespace cfddem::fluid;

TEST(FiltrationTheory, HappelStreamFunctionIsTheClosedFormAndInterceptionIsOneAndAHalfAsRSquared) {
  for (double alpha : {0.0654, 0.2, 0.4}) {
    const double p = std::cbrt(alpha), p5 = std::pow(p, 5), w = 2 - 3 * p + 3 * p5 - 2 * p5 * p;
    const auto K = theory::cellStreamFunction(theory::CellModel::Happel, alpha);
    const double closed[4] = {1 / w, -(3 + 2 * p5) / w, (2 + 3 * p5) / w, -p5 / w};
    for (int q = 0; q < 4; ++q) EXPECT_NEAR(K[q], closed[q], 1e-12 * std::fabs(closed[q])) << alpha << " K" << q + 1;
    for (auto m : {theory::CellModel::Happel, theory::CellModel::Kuwabara}) {
      const auto k = theory::cellStreamFunction(m, alpha);
      EXPECT_NEAR(theory::cellF(k, 1.0), 0.0, 1e-12);
      const double b = 1 / p;
      EXPECT_NEAR(theory::cellF(k, b), b * b, 1e-10);
      const double small = theory::interceptionEfficiency(m, alpha, 1e-3);
      EXPECT_NEAR(small / theory::interceptionEfficiencySmallR(m, alpha, 1e-3), 1.0, 1e-2);
    }
    EXPECT_NEAR(theory::interceptionEfficiencySmallR(theory::CellModel::Happel, alpha, 0.1),
                1.5 * theory::happelAs(alpha) * 0.01, 1e-12);
  }
}

namespace {
std::string captureCase() { return test::sourceDir() + "/verification/cases/capture.yaml"; }

/// Impaction efficiency of point particles (Stokes drag, St = tau U / a) on a sphere in
/// potential flow, from trajectories: phi = U z (1 + a^3 / (2 r^3)), a = U = 1; particles
/// start 8 radii upstream with the local fluid velocity; bisection for the largest offset b
/// that still hits the sphere, eta = b^2. RK4 with a step of St / 50 (and at most 0.01).
/// R > 0: a particle of radius R a is captured when its centre comes within (1 + R) a
/// (interception and impaction together; eta can then exceed 1, up to (1 + R)^2).
double potentialFlowImpaction(double St, double R = 0.0) {
  auto u = [](const std::array<double, 3>& x) {
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2], r5 = r2 * r2 * std::sqrt(r2);
    const double r3 = r2 * std::sqrt(r2);
    return std::array<double, 3>{-1.5 * x[2] * x[0] / r5, -1.5 * x[2] * x[1] / r5,
                                 1.0 + 0.5 / r3 - 1.5 * x[2] * x[2] / r5};
  };
  auto hits = [&](double b) {
    std::array<double, 6> s{b, 0, -8, 0, 0, 0};
    const auto u0 = u({b, 0, -8});
    s[3] = u0[0], s[4] = u0[1], s[5] = u0[2];
    const double h = std::min(0.01, St / 50);
    auto f = [&](const std::array<double, 6>& y) {
      const auto uf = u({y[0], y[1], y[2]});
      return std::array<double, 6>{y[3], y[4], y[5], (uf[0] - y[3]) / St, (uf[1] - y[4]) / St, (uf[2] - y[5]) / St};
    };
    for (int n = 0; n < 200000 && s[2] < 2.0; ++n) {
      auto k1 = f(s), y = s;
      for (int q = 0; q < 6; ++q) y[q] = s[q] + 0.5 * h * k1[q];
      auto k2 = f(y);
      for (int q = 0; q < 6; ++q) y[q] = s[q] + 0.5 * h * k2[q];
      auto k3 = f(y);
      for (int q = 0; q < 6; ++q) y[q] = s[q] + h * k3[q];
      auto k4 = f(y);
      for (int q = 0; q < 6; ++q) s[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
      if (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] <= (1.0 + R) * (1.0 + R)) return true;
    }
    return false;
  };
  if (!hits(1e-4)) return 0.0;
  double lo = 1e-4, hi = 1.0 + R;
  for (int it = 0; it < 30; ++it) (hits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo * lo;
}
}  // namespace

// The impaction fits against known answers: Langmuir's potential-flow fit (St / (St + 1/2))^2
// against trajectories in the potential flow past a sphere (the critical Stokes number of a
// sphere in potential flow is 1/12: no impaction below it); Slinn's term at Re = rho U a / mu
// = 1.7 (our grain) against values worked by hand from Seinfeld & Pandis eqs. 20.53-20.54.
TEST(FiltrationTheory, ImpactionFitsMatchPotentialFlowTrajectoriesAndSlinnsFormula) {
  EXPECT_EQ(potentialFlowImpaction(0.07), 0.0) << "below St = 1/12";
  EXPECT_GT(potentialFlowImpaction(0.1), 0.0) << "above St = 1/12";
  for (double St : {0.5, 1.0, 2.0, 5.0}) {
    const double traj = potentialFlowImpaction(St), fit = theory::impactionPotentialFlow(St);
    std::printf("potential flow St %.1f: trajectories %.4f, Langmuir fit %.4f\n", St, traj, fit);
    EXPECT_NEAR(fit, traj, 0.03) << "St " << St;  // the fit's stated accuracy: a few hundredths
  }
  EXPECT_EQ(theory::impactionSlinn(0.6, 1.7), 0.0);               // below S* = 0.6436
  EXPECT_NEAR(theory::impactionSlinn(1.0, 1.7), 0.2056, 5e-4);    // ((0.3564)/(1.0231))^1.5
  EXPECT_NEAR(theory::impactionSlinn(2.0, 1.7), 0.5490, 5e-4);
  EXPECT_NEAR(theory::impactionSlinn(5.0, 1.7), 0.8077, 5e-4);
}

namespace {
/// The capture case's frozen clean-bed flow on the study_quick grid (16 x 16 x 48, 1.25 um
/// cells), spun up once for the tests below.
capture::FrozenFlow& quickFlow() {
  static test::TempDir dir("capture-physics");
  static capture::FrozenFlow flow(capture::loadCase(captureCase(), {}, dir / "capture.yaml"));
  return flow;
}
pb::Configure demCase(const capture::Overrides& o) {
  static test::TempDir dir("capture-physics-dem");
  return capture::loadCase(captureCase(), o, dir / "dem.yaml").demConfigure;
}
}  // namespace

// The interpolation reads the MAC unknowns: at an unknown's position it is that unknown,
// half-way between two unknowns of a component along an axis their mean, inside the grain 0.
TEST(MacInterpolation, ReturnsTheUnknownsAtTheirPositionsAndZeroInsideTheGrain) {
  FluidSolver& s = quickFlow().solver();
  const MacInterpolation u = s.velocityInterpolation();
  for (int d = 0; d < 3; ++d) {
    const auto n = s.componentShape(d);
    const auto& v = s.velocity(d);
    const auto at = [&](int i, int j, int k) { return v[(static_cast<size_t>(k) * n[1] + j) * n[0] + i]; };
    for (const auto& q : std::vector<std::array<int, 3>>{{3, 5, 7}, {8, 8, 20}, {1, 14, 30}, {10, 6, 40}}) {
      const auto x = s.unknownPosition(d, q[0], q[1], q[2]);
      if (s.grains().inside(x)) continue;
      EXPECT_NEAR(u.component(d, x), at(q[0], q[1], q[2]), 1e-14) << "component " << d;
      auto y = s.unknownPosition(d, q[0], q[1], q[2] + 1);
      if (s.grains().inside(y)) continue;
      const std::array<double, 3> mid{x[0], x[1], 0.5 * (x[2] + y[2])};
      EXPECT_NEAR(u.component(d, mid), 0.5 * (at(q[0], q[1], q[2]) + at(q[0], q[1], q[2] + 1)), 1e-14);
    }
  }
  const auto g = s.grains().spheres().at(0);
  EXPECT_EQ(u.component(2, {g.c[0] + 0.9 * g.r, g.c[1], g.c[2]}), 0.0);
  const double beside = u.component(2, {g.c[0] + 1.3 * g.r, g.c[1], g.c[2]});
  EXPECT_GT(beside, 0.1) << "the flow passes beside the grain";
  EXPECT_LT(u.component(2, {g.c[0] + 1.02 * g.r, g.c[1], g.c[2]}), beside) << "slower towards the no-slip surface";
}

// Issue 15, item 1, reduced: interception by the grain from the streamlines of the resolved
// clean-bed flow on the study_quick grid, d_p = 1 um (R = 0.1), against the cell models at
// the solid fraction of a cubic array of 20 um (0.0654), fraction = eta pi a^2 / L^2.
// Validity of the theory here: creeping flow (our Re = rho U d_g / mu = 3.4) in a bed of
// spheres (ours is one layer of a square array, the symmetry images, 20 um apart); the cell
// models differ from each other by a factor 1.6 at this solid fraction. The full table
// (d_p 0.25-2 um, two grids) is in bench/capture_bench.cpp's output (issue 15 note).
// Stated factor: the streamline capture lies within a factor 3 of Happel's and between
// 0.5 and 2 times Kuwabara's; it increases with R at least as R^1 (theory R^2: on this grid
// the discrete flow crosses the true sphere surface with a finite flux, so the capture tends
// to a finite value as R -> 0, 0.6 % here, 0.44 % on the study grid; issue 15 note).
TEST(CapturePhysics, StreamlineInterceptionIsWithinTheCellModelsBand) {
  capture::FrozenFlow& flow = quickFlow();
  const auto g = flow.grains().at(0);
  const double alpha = 4.0 / 3.0 * M_PI * g.r * g.r * g.r / (20e-6 * 20e-6 * 20e-6);
  const double proj = M_PI * g.r * g.r / flow.crossSection();
  capture::StartSquare sq;
  sq.halfWidth = 3e-6;
  sq.nPerSide = 30;
  const capture::Capture c1 = capture::streamlines(flow, sq, 0.5e-6, 0.05);
  const capture::Capture c2 = capture::streamlines(flow, sq, 1.0e-6, 0.05);
  const double h1 = proj * theory::interceptionEfficiency(theory::CellModel::Happel, alpha, 0.1);
  const double k1 = proj * theory::interceptionEfficiency(theory::CellModel::Kuwabara, alpha, 0.1);
  std::printf("streamlines R=0.1: %.5f (Happel %.5f, Kuwabara %.5f; ratios %.2f %.2f); R=0.2: %.5f; %.1f s\n",
              c1.fraction, h1, k1, c1.fraction / h1, c1.fraction / k1, c2.fraction, c1.seconds + c2.seconds);
  EXPECT_EQ(c1.ringCaptured, 0u) << "the start square must enclose every captured start";
  EXPECT_EQ(c2.ringCaptured, 0u);
  EXPECT_EQ(c1.unfinished + c2.unfinished, 0u);
  EXPECT_GT(c1.fraction, h1 / 3);
  EXPECT_LT(c1.fraction, h1 * 3);
  EXPECT_GT(c1.fraction, 0.5 * k1);
  EXPECT_LT(c1.fraction, 2.0 * k1);
  EXPECT_GT(c2.fraction / c1.fraction, 2.0);
}

// Issue 15, item 2, reduced: coupled DEM particles (Hertz, no cohesion, 1 kg/m^3) in the
// frozen flow, started at the streamlines' start points, captured at first contact. With
// the velocity interpolated at the particle (fluid.kernel.sampling: interpolate):
// - drag alone: they follow the streamlines, the same capture within 5 %;
// - model A in full, drag + V_p (-grad p + div tau) (fluid.particle_forces:
//   pressure_and_viscous, the default; docs/physics.md §2, Zhou et al. 2010): within the
//   issue's 20 % of the streamlines (in the slow flow at the grain the two forces nearly
//   cancel: Stokes, grad p = mu lap u);
// - -V_p grad p alone (particle_forces: pressure, the spec's literal §2): about 25 % fewer
//   captures (measured 0.73-0.80), the viscous flow's grad p at the grain's front pushing
//   the particles off the surface; asserted in [0.65, 1) to keep the contrast visible.
// With the kernel mean of the cell velocities (sampling: kernel, sigma = d_p = 1 um) they
// are captured about twice as often: the kernel average near the grain does not turn the
// particles around it as the resolved flow does (the excess of issue 15).
TEST(CapturePhysics, CoupledParticlesMatchTheStreamlinesAtRTenthWithInterpolatedSampling) {
  capture::FrozenFlow& flow = quickFlow();
  capture::StartSquare sq;
  sq.halfWidth = 2.5e-6;
  sq.nPerSide = 20;  // spacing 0.25 um: about 130 captured starts
  const capture::Capture s = capture::streamlines(flow, sq, 0.5e-6, 0.05);
  const pb::Configure dem = demCase({});
  FluidSolver& fs = flow.solver();
  fs.setSampling(FluidParams::Sampling::Interpolate);
  using capture::FluidForces;
  const capture::Capture ci = capture::coupled(flow, dem, sq, 2e-4, FluidForces::PressureAndViscous);
  const capture::Capture cp = capture::coupled(flow, dem, sq, 2e-4, FluidForces::Pressure);
  const capture::Capture cd = capture::coupled(flow, dem, sq, 2e-4, FluidForces::DragOnly);
  fs.setSampling(FluidParams::Sampling::Kernel);
  capture::StartSquare wide = sq;  // the kernel's capture reaches further out
  wide.halfWidth = 4e-6;
  wide.nPerSide = 14;
  const capture::Capture ck = capture::coupled(flow, dem, wide);
  fs.setSampling(flow.config().fluidConfigure.fluid().kernel().sampling() == cfddem::v1::SAMPLING_KIND_KERNEL ? FluidParams::Sampling::Kernel
                                                                                        : FluidParams::Sampling::Interpolate);
  std::printf("R=0.1: coupled (kernel, sigma 1 um) %.5f, ratio to streamlines %.3f; %.1f s\n", ck.fraction,
              ck.fraction / s.fraction, ck.seconds);
  EXPECT_EQ(ck.ringCaptured, 0u);
  EXPECT_GT(ck.fraction / s.fraction, 1.5) << "kernel sampling over-captures (issue 15)";
  std::printf("R=0.1: streamlines %.5f; coupled (interpolate): drag only %.5f, ratio %.3f; with -V_p grad p %.5f, "
              "ratio %.3f; with V_p (-grad p + div tau) %.5f, ratio %.3f (%zu met another particle); %.1f s\n",
              s.fraction, cd.fraction, cd.fraction / s.fraction, cp.fraction, cp.fraction / s.fraction, ci.fraction,
              ci.fraction / s.fraction, ci.particleContacts, ci.seconds + cp.seconds + cd.seconds);
  EXPECT_EQ(ci.unfinished + cp.unfinished + cd.unfinished, 0u);
  EXPECT_EQ(ci.ringCaptured + cp.ringCaptured + cd.ringCaptured, 0u);
  EXPECT_LT(std::fabs(cd.fraction / s.fraction - 1.0), 0.05);
  EXPECT_LT(std::fabs(ci.fraction / s.fraction - 1.0), 0.20) << "model A in full against the streamlines (issue 15)";
  EXPECT_GT(cp.fraction / s.fraction, 0.65);
  EXPECT_LT(cp.fraction / s.fraction, 1.0);
}

// Issue 15, item 2, reduced: inertia. Coupled particles of d_p = 1 um (R = 0.1) made heavy
// enough for St = tau U / a = 0.5 and 2 (rho_p = St 18 mu a / (d_p^2 U)) in the same frozen
// flow, captured at first contact; eta = captured fraction / (pi a^2 / L^2). The capture must
// rise with St from the interception value, and at each St lie between two references:
// - below: Slinn's impaction fit for a sphere at our Re = rho U a / mu = 1.7 (Slinn 1983;
//   Seinfeld & Pandis eqs. 20.53-20.54) added to the measured interception (Slinn's sum);
// - above: point-particle trajectories in potential flow (the Re -> infinity limit, the
//   thinnest deflecting layer) with capture at (1 + R) a, interception included.
// Neither reference is the array of grains (ours: one grain per 20 um square, symmetry
// sides), and the flow at Re 3.4 (on the diameter) is between the two, so we expect between.
TEST(CapturePhysics, InertialCaptureRisesWithStokesBetweenSlinnAndPotentialFlow) {
  capture::FrozenFlow& flow = quickFlow();
  const auto g = flow.grains().at(0);
  const double proj = M_PI * g.r * g.r / flow.crossSection();
  const auto& fl = flow.config().fluidConfigure.fluid();
  const double mu = fl.viscosity(), U = fl.inlet_velocity(), rhoF = fl.density(), dp = 1e-6;
  const double ReA = rhoF * U * g.r / mu;
  capture::StartSquare sq;
  sq.halfWidth = 5.5e-6;  // inertial capture reaches out to about a
  sq.nPerSide = 22;       // 0.5 um spacing
  const double eta0 = capture::coupled(flow, demCase({}), sq).fraction / proj;
  double previous = eta0;
  for (double St : {0.5, 2.0}) {
    const double rho = St * 18 * mu * g.r / (dp * dp * U);
    const capture::Capture c = capture::coupled(flow, demCase({{"materials.particle.density", std::to_string(rho)}}), sq);
    const double eta = c.fraction / proj;
    const double lower = eta0 + theory::impactionSlinn(St, ReA);
    const double upper = potentialFlowImpaction(St, dp / (2 * g.r));
    std::printf("St %.1f (rho_p %.3g): eta %.4f (interception alone %.4f); Slinn + interception %.4f, potential flow "
                "with R %.4f; %zu of %zu starts captured, %zu unfinished, %.1f s\n",
                St, rho, eta, eta0, lower, upper, c.captured, static_cast<size_t>(sq.nPerSide) * sq.nPerSide,
                c.unfinished, c.seconds);
    EXPECT_EQ(c.unfinished, 0u);
    EXPECT_EQ(c.ringCaptured, 0u) << "the start square must enclose every captured start";
    EXPECT_GT(eta, previous) << "capture rises with St";
    EXPECT_GE(eta, lower) << "St " << St;
    EXPECT_LE(eta, upper) << "St " << St;
    previous = eta;
  }
}

// Issue 15, item 3: with sampling: interpolate the velocity handed to the DEM is the
// resolved velocity at the particle (MacInterpolation), while volume and force are still
// spread by the kernel: in two-way windows the force the fluid receives is exactly minus
// the mean drag the DEM applied (to round-off), as with kernel sampling.
TEST(CapturePhysics, InterpolatedSamplingKeepsTheExchangedMomentumExact) {
  FluidSolver fs = quickFlow().solver();  // a copy, stepped two-way below
  fs.setSampling(FluidParams::Sampling::Interpolate);
  dem::DemSystem dem(demCase({{"materials.particle.density", "1451.0"}}));
  for (int i = 0; i < 12; ++i) {
    const dem::Vec3 x{4e-6 + 1.0e-6 * i, 16e-6 - 0.9e-6 * i, 20e-6 + 0.3e-6 * i};
    dem.addParticle(x, {0, 0, 0.3});
  }
  const double dt = 1e-8;
  const uint64_t steps = static_cast<uint64_t>(std::llround(dt / dem.dt()));
  std::vector<double> us, gs, es, bs;
  for (int w = 0; w < 5; ++w) {
    const size_t n = dem.size();
    std::vector<uint64_t> ids(dem.ids().begin(), dem.ids().end());
    std::vector<double> x(3 * n), v(3 * n), r(n, dem.radius()), drag(3 * n);
    for (size_t i = 0; i < n; ++i)
      for (int q = 0; q < 3; ++q) {
        x[3 * i + q] = dem.positions()[i][q];
        v[3 * i + q] = dem.velocities()[i][q];
      }
    fs.setParticlesFrozen(n, ids.data(), x.data(), v.data(), r.data());
    fs.sample(us, gs, es, bs);
    pb::FluidSamples smp;
    for (size_t i = 0; i < n; ++i) {
      const auto ui = fs.velocityInterpolation().velocity({x[3 * i], x[3 * i + 1], x[3 * i + 2]});
      for (int q = 0; q < 3; ++q) EXPECT_EQ(us[3 * i + q], ui[q]) << "the sample is the interpolated velocity";
      smp.add_id(ids[i]);
      smp.add_drag_coefficient(bs[i]);
      smp.add_void_fraction(es[i]);
      for (int q = 0; q < 3; ++q) {
        smp.add_velocity(us[3 * i + q]);
        smp.add_pressure_gradient(gs[3 * i + q]);
      }
    }
    dem.setFluid(protocol::readFluidSamples(smp, dem.volume()));
    dem.resetDragAccumulators();
    dem.run(steps);
    double sum[3] = {0, 0, 0}, mag = 0;
    for (size_t i = 0; i < n; ++i) {
      const dem::Vec3 d = dem.meanDrag(i, dt);
      for (int q = 0; q < 3; ++q) {
        drag[3 * i + q] = d[q];
        sum[q] += d[q];
        mag = std::max(mag, std::fabs(d[q]));
      }
    }
    fs.setParticles(n, ids.data(), x.data(), v.data(), r.data(), drag.data(), dt);
    const auto f = fs.sourceForce(), lost = fs.sourceLost();
    EXPECT_GT(mag, 0.0);
    for (int q = 0; q < 3; ++q)
      EXPECT_LT(std::fabs(f[q] + lost[q] + sum[q]), 1e-12 * n * mag) << "window " << w << " component " << q;
    fs.step(dt);
  }
}
