// DEM verification (label physics), each against a stated analytic value. The setups start
// from cases/dem_base.yaml (the study's materials) and change what each test needs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/dem/DemService.hpp"
#include "cfddem/dem/DemSystem.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/DemExchange.hpp"
#include "cfddem/protocol/Messages.hpp"

using namespace cfddem;
using namespace cfddem::dem;

namespace {

pb::Configure baseSetup() {
  static const orch::RunConfig rc =
      orch::loadRunConfig(test::sourceDir() + "/tests/physics/cases/dem_base.yaml");
  pb::Configure c = rc.demConfigure;
  // Fully periodic box: nothing but the particles themselves.
  for (int f = 0; f < 6; ++f) c.mutable_dem()->mutable_domain()->set_particle_boundary(f, pb::BOUNDARY_KIND_PERIODIC);
  return c;
}

void setContact(pb::Configure& c, const char* normal, const char* damping, const char* tangential, const char* rolling) {
  auto* m = c.mutable_dem()->mutable_contact();
  m->set_normal(normal);
  m->set_damping(damping);
  m->set_tangential(tangential);
  m->set_rolling(rolling);
}

/// The named options of the law (docs/physics.md §1): load measures per limit, JKR variant.
void setOptions(pb::Configure& c, const char* rollingLoad, const char* slidingLoad, const char* jkrVariant) {
  auto* m = c.mutable_dem()->mutable_contact();
  m->set_rolling_load(rollingLoad);
  m->set_sliding_load(slidingLoad);
  m->set_jkr_variant(jkrVariant);
}

/// Head-on collision of two equal spheres; returns (restitution, contact time).
std::pair<double, double> binaryCollision(pb::Configure c, double v0) {
  DemSystem s(c);
  const double R = s.radius();
  const Vec3 centre{10e-6, 10e-6, 10e-6};
  s.addParticle(centre - Vec3{R + 1e-9, 0, 0}, {0.5 * v0, 0, 0});
  s.addParticle(centre + Vec3{R + 1e-9, 0, 0}, {-0.5 * v0, 0, 0});
  bool inContact = false;
  uint64_t begin = 0, end = 0;
  for (int k = 0; k < 200000; ++k) {
    s.run(1);
    const double gap = norm(s.positions()[1] - s.positions()[0]) - 2 * R;
    if (!inContact && gap < 0) {
      inContact = true;
      begin = s.stepCount();
    }
    if (inContact && gap >= 0) {
      end = s.stepCount();
      break;
    }
  }
  const double vrel = s.velocities()[1].x - s.velocities()[0].x;
  return {vrel / v0, static_cast<double>(end - begin) * s.dt()};
}

}  // namespace

TEST(DemPhysics, HertzCollisionReturnsTheInputRestitution) {
  // docs/physics.md §1: with the unclamped Hertz-Mindlin damping the coefficient of restitution
  // of a binary collision equals the input e.
  for (double e : {0.1, 0.5, 0.9}) {
    pb::Configure c = baseSetup();
    setContact(c, "hertz", "hertz_mindlin", "none", "none");
    c.mutable_dem()->mutable_particle_particle()->set_restitution(e);
    const auto [cor, tc] = binaryCollision(c, 0.1);
    EXPECT_NEAR(cor, e, 1e-3) << "e = " << e;
  }
}

TEST(DemPhysics, TheImpactSpeedIsTheApproachWhenAParticleFirstTouches) {
  // ParticleStore::impactSpeed: the normal approach speed of the contact points when the
  // particle first touches another body. 70 head-on pairs closing at v0, spread along y so
  // that after the spatial ordering some pairs lie in two chunks of 64 (the partner's record
  // then travels in the reaction slot): every particle records v0 (to the float of the slot).
  pb::Configure c = baseSetup();
  setContact(c, "hertz", "none", "none", "none");
  DemSystem s(c);
  const double R = s.radius(), v0 = 0.3;
  for (int k = 0; k < 70; ++k) {
    const Vec3 centre{10e-6, 1.5e-6 * (1 + k % 10), 1.5e-6 * (1 + k / 10)};
    s.addParticle(centre - Vec3{R + 2e-9, 0, 0}, {0.5 * v0, 0, 0});
    s.addParticle(centre + Vec3{R + 2e-9, 0, 0}, {-0.5 * v0, 0, 0});
  }
  for (const double x : s.impactSpeeds()) EXPECT_EQ(x, -1.0) << "no contact yet";
  s.run(200);  // the gaps close in 2e-9 / 0.3 s = 67 steps
  ASSERT_EQ(s.impactSpeeds().size(), 140u);
  for (size_t i = 0; i < 140; ++i) EXPECT_NEAR(s.impactSpeeds()[i], v0, 1e-6 * v0) << "particle " << s.ids()[i];
}

TEST(DemPhysics, HertzContactTimeMatchesTheClosedForm) {
  // Elastic Hertz impact, t_c = 2.868 (m*^2/(R* E*^2 v))^(1/5) (Johnson 1985, sec. 11.2).
  pb::Configure c = baseSetup();
  setContact(c, "hertz", "none", "none", "none");
  const double v0 = 0.1;
  const auto [cor, tc] = binaryCollision(c, v0);
  DemSystem s(c);
  const auto& p = s.pairParticle();
  const double expected = kernels::hertzContactTime(p.ms, p.Rs, p.Es, v0);
  EXPECT_NEAR(tc, expected, 0.02 * expected);
  EXPECT_NEAR(cor, 1.0, 1e-6);
}

TEST(DemPhysics, JkrForceOverlapMatchesTheClosedForm) {
  // Two particles held at given separations: the contact force equals F(a(delta)) of
  // the study's eq. 6 along the loading and unloading branches (the hysteretic variant).
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "none", "none", "none");
  setOptions(c, "pulloff_offset", "pulloff_offset", "hysteretic");
  DemSystem s(c);
  const auto& p = s.pairParticle();
  const double R = s.radius();
  s.addParticle({5e-6, 10e-6, 10e-6}, {});
  s.addParticle({5e-6 + 2 * R, 10e-6, 10e-6}, {});  // touching: the contact forms
  s.run(1);
  for (double delta : {0.0, 2e-8, 1e-7, 1.5e-7, 5e-8, -2e-8, -6e-8, 0.9 * p.deltaBreak}) {
    s.mutablePositions()[0] = {5e-6, 10e-6, 10e-6};
    s.mutablePositions()[1] = {5e-6 + 2 * R - delta, 10e-6, 10e-6};
    s.mutableVelocities()[0] = s.mutableVelocities()[1] = Vec3{};
    s.run(1);
    // After one step the particles moved by O(F dt^2 / m); compare at the actual overlap.
    const double d = 2 * R - norm(s.positions()[1] - s.positions()[0]);
    const double a = kernels::jkrContactRadius(d, p.Es, p.Rs, p.gamma);
    const double expected = kernels::jkrForce(a, p.Es, p.Rs, p.gamma);
    EXPECT_NEAR(-s.force(0).x, expected, 1e-9 * p.pulloff) << "delta = " << delta;
  }
}

TEST(DemPhysics, JkrPullOffForceAndBreakageOverlap) {
  // Displacement-controlled separation: the largest tension equals 3 pi gamma R* (the
  // law's pull-off force) and the contact breaks at delta_c = -3 a_c^2 / R* (hysteretic).
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "none", "none", "none");
  setOptions(c, "pulloff_offset", "pulloff_offset", "hysteretic");
  DemSystem s(c);
  const auto& p = s.pairParticle();
  const double R = s.radius();
  s.addParticle({5e-6, 10e-6, 10e-6}, {});
  s.addParticle({5e-6 + 2 * R - 1e-7, 10e-6, 10e-6}, {});
  double maxTension = 0, lastAlive = 1, firstBroken = 0;
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double delta = 1e-7 + (1.3 * p.deltaBreak - 1e-7) * k / n;  // from compression to beyond breakage
    s.mutablePositions()[0] = {5e-6, 10e-6, 10e-6};
    s.mutablePositions()[1] = {5e-6 + 2 * R - delta, 10e-6, 10e-6};
    s.mutableVelocities()[0] = s.mutableVelocities()[1] = Vec3{};
    s.run(1);
    const double f = -s.force(0).x;  // positive repulsive
    const bool alive = s.diagnostics().contactsPP == 1;
    if (alive) {
      maxTension = std::max(maxTension, -f);
      lastAlive = delta;
    } else if (firstBroken == 0) {
      firstBroken = delta;
    }
  }
  EXPECT_NEAR(maxTension, p.pulloff, 0.01 * p.pulloff);
  const double step = std::fabs(1.3 * p.deltaBreak - 1e-7) / n;
  EXPECT_NEAR(lastAlive, p.deltaBreak, 2 * step) << "breaks at delta_c = " << p.deltaBreak;
  EXPECT_LT(firstBroken, p.deltaBreak + step);
  EXPECT_NEAR(p.deltaBreak, kernels::jkrCriticalOverlap(p.Es, p.Rs, p.gamma), 1e-20);
}

namespace {

/// A sphere on the plane z = 0 under gravity g, resting at its equilibrium overlap.
DemSystem sphereOnPlane(pb::Configure c, double g) {
  auto* d = c.mutable_dem();
  d->add_wall_planes_z(0.0);
  d->mutable_gravity()->set_z(-g);
  d->mutable_domain()->set_particle_boundary(4, pb::BOUNDARY_KIND_SYMMETRY);
  d->mutable_domain()->set_particle_boundary(5, pb::BOUNDARY_KIND_SYMMETRY);
  d->mutable_domain()->mutable_lo()->set_z(-10e-6);  // the plane, not the box face, holds it
  DemSystem s(c);
  const auto& p = s.pairStatic(0);
  // Hertz equilibrium m g = 4/3 E* sqrt(R*) delta^(3/2).
  const double delta = std::pow(s.mass() * g / (4.0 / 3.0 * p.Es * std::sqrt(p.Rs)), 2.0 / 3.0);
  s.addParticle({10e-6, 10e-6, s.radius() - delta}, {});
  return s;
}

}  // namespace

TEST(DemPhysics, CdtRollingSphereDeceleratesAtTheAnalyticRate) {
  // Rolling without slip under the per-body CDT torque M = mu_r F_n r_c (the study's eq.
  // 16): (I + m r_c^2) dw/dt = -M, so dv/dt = -mu_r m g r_c^2 / (I + m r_c^2) ~ -5/7 mu_r g.
  pb::Configure c = baseSetup();
  setContact(c, "hertz", "hertz_mindlin", "mindlin", "cdt");
  c.mutable_dem()->mutable_particle_wall()->set_rolling_friction(0.05);
  c.mutable_dem()->mutable_particle_wall()->set_sliding_friction(1.0);
  c.mutable_dem()->mutable_particle_wall()->set_restitution(0.5);
  const double g = 1e5;
  DemSystem s = sphereOnPlane(c, g);
  s.run(20000);  // settle on the plane
  const double rc = s.positions()[0].z;
  const double v0 = 0.02;
  s.mutableVelocities()[0] = {v0, 0, 0};
  s.mutableAngularVelocities()[0] = {0, v0 / rc, 0};
  s.run(2000);
  const double va = s.velocities()[0].x;
  const uint64_t steps = 20000;
  s.run(steps);
  const double vb = s.velocities()[0].x;
  const double measured = (vb - va) / (steps * s.dt());
  const double m = s.mass(), I = s.inertia();
  const double expected = -0.05 * m * g * rc * rc / (I + m * rc * rc);
  EXPECT_NEAR(measured, expected, 0.01 * std::fabs(expected));
  EXPECT_GT(vb, 0.0);
}

TEST(DemPhysics, SphereAtRestStaysAtRestUnderCdt) {
  // No chatter: a constant rolling torque must not flip sign step after step.
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "hertz_mindlin", "mindlin", "cdt");
  DemSystem s = sphereOnPlane(c, 1e5);
  s.run(30000);  // settle (JKR pulls it to its adhesive equilibrium)
  s.mutableAngularVelocities()[0] = {0, 1e-3, 0};  // a tiny disturbance
  s.run(10);
  int flips = 0;
  double prev = s.angularVelocities()[0].y;
  double maxW = 0, maxV = 0;
  for (int k = 0; k < 5000; ++k) {
    s.run(1);
    const double w = s.angularVelocities()[0].y;
    if (w * prev < 0) ++flips;
    prev = w;
    maxW = std::max(maxW, norm(s.angularVelocities()[0]));
    maxV = std::max(maxV, std::hypot(s.velocities()[0].x, s.velocities()[0].y));
  }
  EXPECT_EQ(flips, 0);
  EXPECT_EQ(norm(s.angularVelocities()[0]), 0.0);
  EXPECT_LT(maxV, 1e-9);
}

TEST(DemPhysics, CoulombSlidingThenRolling) {
  // A sphere launched sliding (w = 0) decelerates at mu_s g while it slips and rolls on at
  // 5/7 of its initial speed (classical result for I = 2/5 m R^2).
  pb::Configure c = baseSetup();
  setContact(c, "hertz", "hertz_mindlin", "mindlin", "none");
  c.mutable_dem()->mutable_particle_wall()->set_sliding_friction(0.3);
  c.mutable_dem()->mutable_particle_wall()->set_restitution(0.5);
  const double g = 1e5, mu = 0.3;
  DemSystem s = sphereOnPlane(c, g);
  s.run(20000);
  const double v0 = 0.05;
  s.mutableVelocities()[0] = {v0, 0, 0};
  s.run(200);
  const double va = s.velocities()[0].x;
  s.run(2000);
  const double vb = s.velocities()[0].x;
  EXPECT_NEAR((vb - va) / (2000 * s.dt()), -mu * g, 0.01 * mu * g);
  s.run(200000);
  EXPECT_NEAR(s.velocities()[0].x, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
}

namespace {
/// One particle relaxing in a uniform flow u with the Stokes drag coefficient 3 pi mu d.
void relaxation(double viscosity, pb::DragIntegration mode, double tolerance) {
  pb::Configure c = baseSetup();
  setContact(c, "none", "none", "none", "none");
  c.mutable_dem()->set_drag_integration(mode);
  DemSystem s(c);
  s.addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
  const double beta = 3 * M_PI * viscosity * 2 * s.radius();
  const Vec3 u{0.1, -0.2, 0.5};
  s.setUniformFluid(beta, u, {});
  const double tau = s.mass() / beta;
  for (int k = 1; k <= 10; ++k) {
    s.run(1);
    const double t = k * s.dt();
    for (int a = 0; a < 3; ++a) {
      const double expected = u[a] * (1.0 - std::exp(-t / tau));  // v(t) = u + (v0 - u) e^(-t/tau)
      EXPECT_NEAR(s.velocities()[0][a], expected, tolerance * std::fabs(u[a])) << "t/tau = " << t / tau;
    }
  }
}
}  // namespace

// Model A's fluid forces beside the drag (docs/physics.md §2; Zhou et al. 2010, JFM 661):
// F = -V_p grad p + V_p div tau, from the samples. A free particle (no drag, no contact)
// then gains exactly F t / m over the gravity-only reference: -V_p grad p alone without a
// stress divergence, nothing when div tau = grad p (creeping flow), and a malformed stress
// array is refused naming it.
TEST(DemPhysics, ModelAForcesFromThePressureGradientAndTheStressDivergence) {
  pb::Configure c = baseSetup();
  setContact(c, "none", "none", "none", "none");
  const Vec3 g{2e6, -1e6, -3e7};  // Pa/m
  auto velocityAfter = [&](int mode, double tauShare) {
    DemSystem s(c);
    s.addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
    if (mode > 0) {
      pb::FluidSamples smp;
      smp.add_id(s.ids()[0]);
      smp.add_drag_coefficient(0.0);
      smp.add_void_fraction(1.0);
      for (int q = 0; q < 3; ++q) {
        smp.add_velocity(0.0);
        smp.add_pressure_gradient(g[q]);
        if (mode == 2) smp.add_stress_divergence(tauShare * g[q]);
      }
      s.setFluid(protocol::readFluidSamples(smp, s.volume()));
    }
    s.run(100);
    return std::make_pair(s.velocities()[0], 100 * s.dt() / s.mass() * (4.0 / 3.0 * M_PI * std::pow(s.radius(), 3)));
  };
  const auto [v0, tOverM] = velocityAfter(0, 0.0);  // gravity only: tOverM = t V_p / m
  const auto vp = velocityAfter(1, 0.0).first;       // -V_p grad p
  const auto vn = velocityAfter(2, 1.0).first;       // div tau = grad p: no net force
  const auto vq = velocityAfter(2, 0.25).first;      // div tau = grad p / 4
  for (int q = 0; q < 3; ++q) {
    const double scale = std::fabs(g[q]) * tOverM;
    EXPECT_NEAR(vp[q] - v0[q], -g[q] * tOverM, 1e-12 * scale) << q;
    EXPECT_NEAR(vn[q] - v0[q], 0.0, 1e-12 * scale) << q;
    EXPECT_NEAR(vq[q] - v0[q], -0.75 * g[q] * tOverM, 1e-12 * scale) << q;
  }
  DemSystem s(c);
  s.addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
  pb::FluidSamples bad;
  bad.add_id(s.ids()[0]);
  bad.add_drag_coefficient(0.0);
  bad.add_void_fraction(1.0);
  for (int q = 0; q < 3; ++q) {
    bad.add_velocity(0.0);
    bad.add_pressure_gradient(0.0);
  }
  bad.add_stress_divergence(1.0);
  // The decoder refuses the lengths before any service sees them.
  pb::Envelope env = protocol::makeEnvelope(1);
  *env.mutable_advance()->mutable_samples() = bad;
  try {
    protocol::validate(env);
    ADD_FAILURE() << "a 1-value stress divergence for one particle was accepted";
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("stress_divergence"), std::string::npos) << e.what();
  }
}

TEST(DemPhysics, ParticleRelaxesToTheFlowWithTheAnalyticExponential) {
  relaxation(1.467e-3, pb::DRAG_INTEGRATION_EXPONENTIAL, 1e-12);  // tau = 5.5e-8 s >> dt
}

TEST(DemPhysics, RelaxationIsExactAlsoBelowTheTimeStep) {
  // Printed viscosity 1.467 Pa s: tau = rho d^2/(18 mu) = 5.5e-11 s < dt_dem = 1e-10 s.
  relaxation(1.467, pb::DRAG_INTEGRATION_EXPONENTIAL, 1e-12);
}

TEST(DemPhysics, ImplicitDragIsStableBelowTheTimeStep) {
  pb::Configure c = baseSetup();
  setContact(c, "none", "none", "none", "none");
  c.mutable_dem()->set_drag_integration(pb::DRAG_INTEGRATION_IMPLICIT);
  DemSystem s(c);
  s.addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
  s.setUniformFluid(3 * M_PI * 1.467 * 1e-6, {0, 0, 0.5}, {});
  double prev = 0.5;
  for (int k = 0; k < 20; ++k) {
    s.run(1);
    const double gap = 0.5 - s.velocities()[0].z;
    EXPECT_GE(gap, 0.0);
    EXPECT_LT(gap, prev);  // monotone, no overshoot
    prev = gap;
  }
  EXPECT_LT(prev, 1e-6);
}

TEST(DemPhysics, EnergyIsConservedWithoutDampingOrFriction) {
  // Elastic Hertz spheres in a periodic box of 5 um (solid fraction 0.27): kinetic +
  // elastic energy constant to 1e-6 relative over 1e5 steps, with hundreds of collisions.
  // Velocity Verlet has no drift here; what remains is its O(dt^2) fluctuation during
  // contacts (measured 6e-7 at these speeds, 1.1e-6 with twice the speeds).
  pb::Configure c = baseSetup();
  setContact(c, "hertz", "none", "none", "none");
  auto* hi = c.mutable_dem()->mutable_domain()->mutable_hi();
  hi->set_x(5e-6);
  hi->set_y(5e-6);
  hi->set_z(5e-6);
  DemSystem s(c);
  Rng rng(7);
  const double vmax = 0.5;  // m/s, the case's inlet speed
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        s.addParticle({(i + 0.5) * 1.25e-6, (j + 0.5) * 1.25e-6, (k + 0.5) * 1.25e-6},
                      {vmax * rng.uniform(-1, 1), vmax * rng.uniform(-1, 1), vmax * rng.uniform(-1, 1)});
  auto energy = [&] {
    const auto d = s.diagnostics();
    return d.kineticEnergy + d.rotationalEnergy + s.elasticEnergy();
  };
  const double e0 = energy();
  uint64_t contactSamples = 0;
  double worst = 0;
  for (int chunk = 0; chunk < 1000; ++chunk) {
    s.run(100);
    contactSamples += s.diagnostics().contactsPP;
    worst = std::max(worst, std::fabs(energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(contactSamples, 500u) << "too few collisions: the test would say little";
}

TEST(DemPhysics, StateRoundTripContinuesBitIdentically) {
  pb::Configure c = baseSetup();
  c.mutable_dem()->mutable_gravity()->set_z(-1e6);
  c.mutable_dem()->add_wall_planes_z(0.0);
  c.mutable_dem()->mutable_domain()->set_particle_boundary(4, pb::BOUNDARY_KIND_SYMMETRY);
  c.mutable_dem()->mutable_domain()->set_particle_boundary(5, pb::BOUNDARY_KIND_SYMMETRY);
  c.mutable_dem()->mutable_domain()->mutable_lo()->set_z(-10e-6);
  auto* ins = c.mutable_dem()->mutable_insertion();
  ins->set_total(60);
  ins->set_rate(3e7);
  ins->set_end_time(1e-5);
  ins->set_plane_z(5e-6);
  ins->mutable_velocity()->set_z(-0.5);
  DemSystem a(c);
  a.run(30000);  // particles inserted, falling, sticking
  test::TempDir dir("dem-state");
  {
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::Create);
    a.writeState(f);
  }
  DemSystem b(c);
  {
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::ReadOnly);
    b.readState(f);
  }
  a.run(20000);
  b.run(20000);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 30u);
  EXPECT_GT(a.diagnostics().contactsPP + a.diagnostics().contactsPW, 10u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.ids()[i], b.ids()[i]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.positions()[i][k], b.positions()[i][k]);
      EXPECT_EQ(a.velocities()[i][k], b.velocities()[i][k]);
      EXPECT_EQ(a.angularVelocities()[i][k], b.angularVelocities()[i][k]);
    }
  }
}

// ------------------------------------------------------------------ load measures (issue 9)

namespace {

enum class Partner { Grain, FixedSphere };
const char* name(Partner p) { return p == Partner::Grain ? "grain" : "fixed sphere"; }
const Vec3 kPartnerCentre{10e-6, 10e-6, 6e-6};

/// A sphere on a fixed partner: the grain (ceramic, R_g = 4 um, dem.particle_grain values) or
/// a fixed lignin sphere of the particle's radius (dem.particle_particle values).
pb::Configure partnerSetup(Partner partner, const char* rollingLoad, const char* slidingLoad, double muS,
                           double muR, const char* rolling = "cdt") {
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "hertz_mindlin", "mindlin", rolling);
  setOptions(c, rollingLoad, slidingLoad, "edem");
  auto* d = c.mutable_dem();
  if (partner == Partner::FixedSphere) {
    *d->mutable_obstacle_material() = d->particle_material();
    *d->mutable_particle_obstacle() = d->particle_particle();
  }
  auto* ob = d->mutable_obstacles();
  for (int k = 0; k < 3; ++k) ob->add_centre(kPartnerCentre[k]);
  ob->add_radius(partner == Partner::Grain ? 4e-6 : 0.5 * d->particle_diameter());
  d->mutable_particle_obstacle()->set_sliding_friction(muS);
  d->mutable_particle_obstacle()->set_rolling_friction(muR);
  return c;
}

/// Contact radius on the stable JKR branch carrying the compressive load F > 0: F_JKR(a) = F
/// (the study's eq. 6), by bisection above a_0 = (9 pi gamma R*^2/E*)^(1/3), where F_JKR = 0
/// and from where it grows with a.
double jkrRadiusForLoad(const PairParams& p, double F) {
  double lo = std::cbrt(9.0 * M_PI * p.gamma * p.Rs * p.Rs / p.Es), hi = 2.0 * lo;
  while (kernels::jkrForce(hi, p.Es, p.Rs, p.gamma) < F) hi *= 2.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (kernels::jkrForce(mid, p.Es, p.Rs, p.gamma) < F ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// F_load of a resting contact under the normal load F_N (docs/physics.md §1): at rest the
/// contact's normal force is F_N (v_n = 0: no damping), so net = F_N; repulsive =
/// 4 E* a^3/(3 R*) with F_JKR(a) = F_N; pulloff_offset = F_N + 2 * 3 pi gamma R*.
double restingLoad(const PairParams& p, const std::string& measure, double FN) {
  if (measure == "net") return FN;
  if (measure == "repulsive") return 4.0 * p.Es * std::pow(jkrRadiusForLoad(p, FN), 3) / (3.0 * p.Rs);
  return FN + 2.0 * kernels::jkrPulloffForce(p.Rs, p.gamma);
}

struct PushOutcome {
  double maxSpin = 0;  // largest |w| while F_t is held (rad/s)
  double travel = 0;   // path length of the centre over the second half of the hold (m)
};

/// The sphere placed at its JKR equilibrium under F_N on top of the partner, then pressed with
/// F_N along the contact normal and pushed at its centre with F_t along the tangent (in the
/// xz-plane), both following the contact frame each step, so that at rest the contact's
/// normal force is F_N and its tangential force F_t exactly. F_t ramps up from 0 over `ramp`
/// steps (about 100 periods of the tangential spring: quasi-static), then is held `hold` steps.
/// The at-rest criteria are absolute: no spin at all (the CDT stops it exactly), and a travel
/// below 1e-3 R over the second half of the hold (the rolling or sliding case moves ~1 R).
PushOutcome push(const pb::Configure& c, double FN, double Ft, int ramp = 4000, int hold = 4000) {
  DemSystem s(c);
  const PairParams& p = s.pairStatic(0);
  const double delta = kernels::jkrOverlap(jkrRadiusForLoad(p, FN), p.Es, p.Rs, p.gamma);
  s.addParticle(kPartnerCentre + Vec3{0, 0, p.Ri + p.Rj - delta}, {});
  const double V = 4.0 / 3.0 * M_PI * std::pow(s.radius(), 3);
  auto step = [&](double ft) {
    const Vec3 r = s.positions()[0] - kPartnerCentre;
    const Vec3 n = (1.0 / norm(r)) * r;  // outward normal of the partner at the contact
    Vec3 t = Vec3{1, 0, 0} - n[0] * n;
    t = (1.0 / norm(t)) * t;
    s.setUniformFluid(0.0, {}, (-1.0 / V) * ((-FN) * n + ft * t));  // force -V grad p at the centre
    s.run(1);
  };
  for (int k = 0; k < 2000; ++k) step(0.0);
  for (int k = 1; k <= ramp; ++k) step(Ft * k / ramp);
  PushOutcome out;
  for (int k = 0; k < hold; ++k) {
    const Vec3 x0 = s.positions()[0];
    step(Ft);
    out.maxSpin = std::max(out.maxSpin, norm(s.angularVelocities()[0]));
    // Path length over the second half (the ramp's lag has decayed; a rolling sphere may
    // circle the partner, so the path, not the chord).
    if (k >= hold / 2) out.travel += norm(s.positions()[0] - x0);
  }
  return out;
}

}  // namespace

TEST(DemPhysics, CdtRollingThresholdFollowsTheRollingLoad) {
  // Static balance (docs/physics.md §1, the study's eq. 16 as EDEM applies it): at rest the
  // tangential contact force balances F_t, so its torque about the centre is d_i F_t (d_i the
  // centre-to-contact distance). cdt holds up to mu_r F_load d_i: the sphere rolls iff
  // F_t > F_t* = mu_r F_load, whatever d_i. cdt_relative holds up to mu_r F_load R*: it rolls
  // iff F_t > mu_r F_load R*/d_i. F_load of the resting contact: restingLoad().
  // Sliding is out of reach: mu_s = 2 on the repulsive load exceeds every F_t* here.
  // Checked at 0.98 F_t* (at rest: no spin, no travel) and 1.02 F_t* (rolls).
  for (const char* rolling : {"cdt", "cdt_relative"})
    for (Partner partner : {Partner::Grain, Partner::FixedSphere})
      for (const char* measure : {"net", "repulsive", "pulloff_offset"}) {
        const pb::Configure c = partnerSetup(partner, measure, "repulsive", 2.0, 1.0, rolling);
        const PairParams p = DemSystem(c).pairStatic(0);
        const double FN = kernels::jkrPulloffForce(p.Rs, p.gamma);  // a load of the adhesion's size
        double threshold = 1.0 * restingLoad(p, measure, FN);
        if (std::string(rolling) == "cdt_relative") {
          const double dist = p.Ri + p.Rj - kernels::jkrOverlap(jkrRadiusForLoad(p, FN), p.Es, p.Rs, p.gamma);
          threshold *= p.Rs / (dist * p.Ri / (p.Ri + p.Rj));
        }
        ASSERT_LT(threshold, 2.0 * restingLoad(p, "repulsive", FN)) << "sliding would come first";
        const PushOutcome below = push(c, FN, 0.98 * threshold), above = push(c, FN, 1.02 * threshold);
        const double R = 0.5e-6;
        std::printf("%-12s %-12s %-14s F_N %.4g N  F_t* %.4g N (%.3f F_N)  0.98: |w|max %.3g rad/s travel %.3g m"
                    "  1.02: |w|max %.3g rad/s travel %.3g m\n",
                    rolling, name(partner), measure, FN, threshold, threshold / FN, below.maxSpin, below.travel,
                    above.maxSpin, above.travel);
        const std::string what = std::string(rolling) + " " + name(partner) + " " + measure;
        EXPECT_LT(below.maxSpin, 1.0) << what << ": rolls below the threshold";
        EXPECT_LT(below.travel, 1e-3 * R) << what;
        EXPECT_GT(above.maxSpin, 1e4) << what << ": does not roll above the threshold";
        EXPECT_GT(above.travel, 1e-2 * R) << what;
      }
}

TEST(DemPhysics, AdhesiveRollingResistanceAddsToTheCdtThreshold) {
  // Dominik & Tielens (1995): the adhesive contact resists rolling by itself with
  // M_adh = 6 pi gamma R* xi_crit = 2 F_pulloff xi_crit (docs/physics.md §1; the law's pull-off
  // 3 pi gamma R*). With cdt on each body: at rest the tangential contact force balances F_t,
  // its torque about the centre is d_i F_t, and the sphere rolls iff
  // d_i F_t > mu_r F_load d_i + M_adh, i.e. F_t > F_t* = mu_r F_load + M_adh / d_i. Here
  // mu_r = 0.1 on the net load of a small normal load: both parts of F_t* are of one size.
  // Checked at 0.98 F_t* (at rest) and 1.02 F_t* (rolls).
  for (Partner partner : {Partner::Grain, Partner::FixedSphere}) {
    pb::Configure c = partnerSetup(partner, "net", "repulsive", 2.0, 0.1, "cdt");
    c.mutable_dem()->mutable_contact()->set_rolling_adhesion("dominik_tielens");
    c.mutable_dem()->mutable_contact()->set_critical_rolling_displacement(1e-9);
    const PairParams p = DemSystem(c).pairStatic(0);
    const double Fc = kernels::jkrPulloffForce(p.Rs, p.gamma);
    EXPECT_NEAR(p.rollAdhesion, 6.0 * M_PI * p.gamma * p.Rs * 1e-9, 1e-12 * p.rollAdhesion) << "6 pi gamma R* xi_crit";
    const double FN = 0.1 * Fc;
    const double dist = p.Ri + p.Rj - kernels::jkrOverlap(jkrRadiusForLoad(p, FN), p.Es, p.Rs, p.gamma);
    const double di = dist * p.Ri / (p.Ri + p.Rj);
    const double threshold = 0.1 * restingLoad(p, "net", FN) + p.rollAdhesion / di;
    ASSERT_LT(threshold, 2.0 * restingLoad(p, "repulsive", FN)) << "sliding would come first";
    const PushOutcome below = push(c, FN, 0.98 * threshold), above = push(c, FN, 1.02 * threshold);
    std::printf("adhesive cdt %-12s M_adh %.4g N m  F_t* %.4g N (mu_r F_load part %.3g N)  0.98: |w|max %.3g travel %.3g"
                "  1.02: |w|max %.3g travel %.3g\n",
                name(partner), p.rollAdhesion, threshold, 0.1 * FN, below.maxSpin, below.travel, above.maxSpin,
                above.travel);
    const double R = 0.5e-6;
    EXPECT_LT(below.maxSpin, 1.0) << name(partner) << ": rolls below the threshold";
    EXPECT_LT(below.travel, 1e-3 * R) << name(partner);
    EXPECT_GT(above.maxSpin, 1e4) << name(partner) << ": does not roll above the threshold";
    EXPECT_GT(above.travel, 1e-2 * R) << name(partner);
  }
}

TEST(DemPhysics, CoulombCapFollowsTheSlidingLoad) {
  // The Coulomb cap |F_t| <= mu_s F_load (docs/physics.md §1): at rest the tangential contact
  // force equals F_t, so the sphere slides iff F_t > mu_s F_load (restingLoad()). Rolling is
  // held: mu_r = 3 on the same measure gives a rolling threshold 10x the sliding one with
  // mu_s = 0.3. Checked at 0.98 and 1.02 of mu_s F_load.
  for (Partner partner : {Partner::Grain, Partner::FixedSphere})
    for (const char* measure : {"net", "repulsive", "pulloff_offset"}) {
      const pb::Configure c = partnerSetup(partner, measure, measure, 0.3, 3.0);
      const PairParams p = DemSystem(c).pairStatic(0);
      const double FN = kernels::jkrPulloffForce(p.Rs, p.gamma);
      const double threshold = 0.3 * restingLoad(p, measure, FN);
      const PushOutcome below = push(c, FN, 0.98 * threshold), above = push(c, FN, 1.02 * threshold);
      const double R = 0.5e-6;
      std::printf("sliding %-12s %-14s F_N %.4g N  mu_s F_load %.4g N  0.98: travel %.3g m |w|max %.3g"
                  "  1.02: travel %.3g m |w|max %.3g\n",
                  name(partner), measure, FN, threshold, below.travel, below.maxSpin, above.travel, above.maxSpin);
      EXPECT_LT(below.travel, 1e-3 * R) << name(partner) << " " << measure << ": slides below the cap";
      EXPECT_GT(above.travel, 1e-2 * R) << name(partner) << " " << measure << ": does not slide above the cap";
      EXPECT_LT(above.maxSpin, 1.0) << name(partner) << " " << measure << ": it should slide, not roll";
    }
}

// ------------------------------------------------------------------ EDEM's JKR (issue 9)

TEST(DemPhysics, EdemJkrForceOverlapIsOneCurveBothWaysZeroBeyondDeltaC) {
  // EDEM's Hertz-Mindlin with JKR (docs/physics.md §1): F = F_JKR(a(delta)) of the study's
  // eq. 6 on the stable branch for every delta >= delta_c = a_c^2/R* - sqrt(4 pi gamma a_c/E*),
  // a_c = [9 pi gamma R*^2/(2 E*) (3/4 - 1/sqrt 2)]^(1/3), on approach and on retreat alike;
  // zero for delta < delta_c (a jump there, from F(a_stable(delta_c)) = -1.83 pi gamma R*).
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "none", "none", "none");
  setOptions(c, "net", "repulsive", "edem");
  DemSystem s(c);
  const auto& p = s.pairParticle();
  const double R = s.radius();
  const double dc = kernels::jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma);
  ASSERT_EQ(p.deltaBreak, dc);
  s.addParticle({5e-6, 10e-6, 10e-6}, {});
  s.addParticle({5e-6 + 2 * R - 1.5 * dc, 10e-6, 10e-6}, {});  // apart, beyond |delta_c|
  const int n = 200;
  double worst = 0;
  int attractiveBeforeTouching = 0;
  for (int pass = 0; pass < 2; ++pass)  // 0: approach from 1.5 delta_c to 1e-7; 1: retreat
    for (int k = 0; k <= n; ++k) {
      const double f = pass == 0 ? double(k) / n : 1.0 - double(k) / n;
      const double delta = 1.5 * dc + (1e-7 - 1.5 * dc) * f;
      s.mutablePositions()[0] = {5e-6, 10e-6, 10e-6};
      s.mutablePositions()[1] = {5e-6 + 2 * R - delta, 10e-6, 10e-6};
      s.mutableVelocities()[0] = s.mutableVelocities()[1] = Vec3{};
      s.run(1);
      const double d = 2 * R - norm(s.positions()[1] - s.positions()[0]);
      const double force = -s.force(0).x;
      double expected = 0;
      if (d >= dc) expected = kernels::jkrForce(kernels::jkrContactRadius(d, p.Es, p.Rs, p.gamma), p.Es, p.Rs, p.gamma);
      worst = std::max(worst, std::fabs(force - expected) / p.pulloff);
      if (d < 0 && force < 0 && pass == 0) ++attractiveBeforeTouching;
      EXPECT_EQ(s.diagnostics().contactsPP, d >= dc ? 1u : 0u) << "delta = " << d;
    }
  std::printf("edem jkr: delta_c = %.4g m (hysteretic break %.4g m), worst |F - F_JKR| = %.2g pulloff, %d approach "
              "points attractive before touching\n",
              dc, kernels::jkrCriticalOverlap(p.Es, p.Rs, p.gamma), worst, attractiveBeforeTouching);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(attractiveBeforeTouching, 20) << "edem attracts before physical contact";
}

namespace {
/// A particle sent past the grain along x at speed v, its straight path missing the grain
/// surface by `gap`; returns its final distance from the grain surface and its final speed.
std::pair<double, double> passGrain(const char* variant, double gapOverDeltaC, double v) {
  pb::Configure c = partnerSetup(Partner::Grain, "net", "repulsive", 2.0, 1.0);
  setOptions(c, "net", "repulsive", variant);
  DemSystem s(c);
  const PairParams& p = s.pairStatic(0);
  const double dcEdem = kernels::jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma);
  const double L = p.Ri + p.Rj + gapOverDeltaC * std::fabs(dcEdem);
  const double x0 = 1.5e-6;  // outside reach: sqrt(x0^2 + L^2) - L > 1.5 |delta_c|
  s.addParticle(kPartnerCentre + Vec3{-x0, 0, L}, {v, 0, 0});
  s.run(static_cast<uint64_t>(2 * x0 / v / s.dt()));
  const double gapEnd = norm(s.positions()[0] - kPartnerCentre) - p.Ri - p.Rj;
  return {gapEnd, norm(s.velocities()[0])};
}
}  // namespace

// A pair that touched in flight and then landed, the leading particle on the grain: the
// leader is captured by the grain, the one behind it by the deposit. Counted by the first
// contact ever, both used to count as captured by a particle (and a run showed 11 "by grain"
// while 25 deposited particles touched the grain).
TEST(DemPhysics, AContactMadeInFlightDoesNotDecideWhoCaptured) {
  const pb::Configure c = partnerSetup(Partner::Grain, "net", "repulsive", 2.0, 1.0);
  DemSystem s(c);
  const PairParams& p = s.pairStatic(0);
  const double r = s.radius(), v = 0.05;
  // Below the grain, moving up at it: the leader 3 |delta_c| from its surface (beyond the
  // reach of its attraction), the follower touching the leader from below (overlap 1 nm).
  const double gap = 3 * std::fabs(kernels::jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma));
  const Vec3 leader = kPartnerCentre + Vec3{0, 0, -(p.Ri + p.Rj + gap)};
  s.addParticle(leader, {0, 0, v});
  s.addParticle(leader + Vec3{0, 0, -(2 * r - 1e-9)}, {0, 0, v});
  s.run(1);
  ASSERT_EQ(s.diagnostics().contactsPP, 1u) << "the pair touches in flight";
  ASSERT_EQ(s.diagnostics().deposited, 0u);
  s.run(static_cast<uint64_t>(gap / v / s.dt()) + 5000);
  s.countCaptures();
  const auto d = s.diagnostics();
  ASSERT_EQ(d.deposited, 2u) << "both held: the leader on the grain, the follower on the leader";
  EXPECT_EQ(d.contactsPG, 1u);
  EXPECT_EQ(s.capturedByGrain(), 1u);
  EXPECT_EQ(s.capturedByParticle(), 1u);
}

TEST(DemPhysics, EdemJkrCapturesAParticlePassingWithinDeltaC) {
  // EDEM's JKR attracts from the gap |delta_c| (docs/physics.md §1): a slow particle whose
  // path passes the grain at half that gap is pulled in and held (it ends in contact, within
  // |delta_c|, slowed); one passing at 1.5 |delta_c| feels no force at all (its speed is
  // unchanged to round-off); the hysteretic law does not capture the first one either
  // (no force before touching).
  const double v = 0.05;
  const auto inside = passGrain("edem", 0.5, v), outside = passGrain("edem", 1.5, v),
             hysteretic = passGrain("hysteretic", 0.5, v);
  std::printf("edem pass at 0.5|delta_c|: final gap %.3g m speed %.3g m/s; at 1.5|delta_c|: gap %.3g m speed %.6g m/s;"
              " hysteretic at 0.5|delta_c|: gap %.3g m speed %.6g m/s\n",
              inside.first, inside.second, outside.first, outside.second, hysteretic.first, hysteretic.second);
  const PairParams p = DemSystem(partnerSetup(Partner::Grain, "net", "repulsive", 2.0, 1.0)).pairStatic(0);
  const double dc = std::fabs(kernels::jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma));
  EXPECT_LT(inside.first, dc) << "edem: not captured at 0.5 |delta_c|";
  EXPECT_LT(inside.second, 0.5 * v);
  EXPECT_GT(outside.first, dc) << "1.5 |delta_c|: it flew on";
  EXPECT_NEAR(outside.second, v, 1e-12 * v) << "no force beyond delta_c";
  EXPECT_GT(hysteretic.first, dc) << "hysteretic: no attraction before touching";
  EXPECT_NEAR(hysteretic.second, v, 1e-12 * v);
}

// The deposited particles are split by the contact that deposited them: one set down on
// the grain (by the grain), one set down on that one (by a particle), one free (not
// counted); counted once, and the counts and the per-particle capture contacts survive a
// state round trip.
TEST(DemPhysics, CapturesAreSplitByTheContactThatDepositedThem) {
  const pb::Configure c = partnerSetup(Partner::Grain, "net", "repulsive", 2.0, 1.0);
  DemSystem s(c);
  const double r = s.radius(), Rg = 4e-6;
  const Vec3 onGrain = kPartnerCentre + Vec3{0, 0, Rg + r - 1e-9};
  s.addParticle(onGrain, {});
  s.addParticle(kPartnerCentre + Vec3{0, 0, -Rg - 5 * r}, {});
  s.run(50);
  s.countCaptures();
  EXPECT_EQ(s.capturedByGrain(), 1u);
  EXPECT_EQ(s.capturedByParticle(), 0u);
  s.addParticle(onGrain + Vec3{0, 0, 2 * r - 1e-9}, {});  // on the deposited one
  s.run(50);
  s.countCaptures();
  EXPECT_EQ(s.capturedByGrain(), 1u);
  EXPECT_EQ(s.capturedByParticle(), 1u);
  s.run(50);
  s.countCaptures();
  EXPECT_EQ(s.capturedByGrain() + s.capturedByParticle(), 2u) << "a deposited particle is counted once";
  const auto d = s.diagnostics();
  EXPECT_EQ(d.capturedByGrain, 1u);
  EXPECT_EQ(d.capturedByParticle, 1u);
  EXPECT_EQ(d.deposited, 2u);
  test::TempDir dir("dem-first-contact");
  {
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::Create);
    s.writeState(f);
  }
  DemSystem b(c);
  {
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::ReadOnly);
    b.readState(f);
  }
  EXPECT_EQ(b.capturedByGrain(), 1u);
  EXPECT_EQ(b.capturedByParticle(), 1u);
  b.countCaptures();
  EXPECT_EQ(b.capturedByGrain() + b.capturedByParticle(), 2u) << "restored: not counted again";
}
