// DEM verification (label physics), each against a stated analytic value. The setups start
// from cases/dem_base.yaml (the study's materials) and change what each test needs.
#include <gtest/gtest.h>

#include <cmath>

#include "ContactKernels.hpp"
#include "DemService.hpp"
#include "DemSystem.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"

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
  // the study's eq. 6 along the loading and unloading branches.
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "none", "none", "none");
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
  // law's pull-off force) and the contact breaks at delta_c = -3 a_c^2 / R*.
  pb::Configure c = baseSetup();
  setContact(c, "jkr", "none", "none", "none");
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
void relaxation(double viscosity, const char* mode, double tolerance) {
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

TEST(DemPhysics, ParticleRelaxesToTheFlowWithTheAnalyticExponential) {
  relaxation(1.467e-3, "exponential", 1e-12);  // tau = 5.5e-8 s >> dt
}

TEST(DemPhysics, RelaxationIsExactAlsoBelowTheTimeStep) {
  // Printed viscosity 1.467 Pa s: tau = rho d^2/(18 mu) = 5.5e-11 s < dt_dem = 1e-10 s.
  relaxation(1.467, "exponential", 1e-12);
}

TEST(DemPhysics, ImplicitDragIsStableBelowTheTimeStep) {
  pb::Configure c = baseSetup();
  setContact(c, "none", "none", "none", "none");
  c.mutable_dem()->set_drag_integration("implicit");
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
