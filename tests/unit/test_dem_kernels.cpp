// The contact formulas (ContactKernels) as pure functions against closed forms (style.md
// lesson 5) and the random generator. The sub-models: test_contact_models.cpp; the
// registry: test_contact_registry.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/Rng.hpp"

using namespace cfddem::dem;
using namespace cfddem::dem::kernels;

namespace {
// The study's lignin pair (docs/case.md): G = 2e7, nu = 0.25, d = 1e-6, gamma = 0.6.
const double kE = youngsModulus(2e7, 0.25);
const double kEs = effectiveModulus(kE, 0.25, kE, 0.25);
const double kRs = effectiveRadius(0.5e-6, 0.5e-6);
const double kGamma = 0.6;
}  // namespace

TEST(Kernels, EffectiveProperties) {
  EXPECT_DOUBLE_EQ(kE, 5e7);
  EXPECT_NEAR(kEs, 5e7 / (2 * (1 - 0.0625)), 1e-6);
  EXPECT_DOUBLE_EQ(kRs, 0.25e-6);
  EXPECT_DOUBLE_EQ(effectiveRadius(0.5e-6, 0.0), 0.5e-6);  // plane
  EXPECT_DOUBLE_EQ(effectiveMass(2.0, 0.0), 2.0);           // fixed partner
  // 1/G* = 2(2-nu)(1+nu)/E per side.
  EXPECT_NEAR(effectiveShearModulus(kE, 0.25, kE, 0.25), 1.0 / (4 * 1.75 * 1.25 / 5e7), 1e-6);
}

TEST(Kernels, HertzForceClosedForm) {
  const double d = 1e-8;
  EXPECT_NEAR(hertzForce(d, kEs, kRs), 4.0 / 3.0 * kEs * std::sqrt(kRs) * std::pow(d, 1.5), 1e-20);
  EXPECT_EQ(hertzForce(-1e-9, kEs, kRs), 0.0);
}

TEST(Kernels, DampingRatio) {
  EXPECT_EQ(dampingRatio(1.0), 0.0);
  EXPECT_NEAR(dampingRatio(0.1), std::log(0.1) / std::sqrt(std::log(0.1) * std::log(0.1) + M_PI * M_PI), 1e-15);
  EXPECT_LT(dampingRatio(0.5), 0.0);
}

TEST(Kernels, JkrContactRadiusInvertsTheForwardRelation) {
  const double ac = jkrCriticalRadius(kEs, kRs, kGamma);
  double worst = 0;
  for (int k = 0; k <= 400; ++k) {
    const double a = ac * (1.0 + 1e-6 + 0.05 * k);  // the stable branch a > a_c
    const double delta = jkrOverlap(a, kEs, kRs, kGamma);
    const double back = jkrContactRadius(delta, kEs, kRs, kGamma);
    worst = std::max(worst, std::fabs(back - a) / a);
  }
  EXPECT_LT(worst, 1e-9) << "worst relative error of a(delta(a))";
}

TEST(Kernels, JkrCriticalOverlapIsTheTurningPoint) {
  const double ac = jkrCriticalRadius(kEs, kRs, kGamma);
  const double dc = jkrCriticalOverlap(kEs, kRs, kGamma);
  EXPECT_NEAR(dc, jkrOverlap(ac, kEs, kRs, kGamma), 1e-12 * std::fabs(dc));
  // delta(a) has its minimum at a_c: neighbours on both sides lie higher.
  EXPECT_GT(jkrOverlap(1.01 * ac, kEs, kRs, kGamma), dc);
  EXPECT_GT(jkrOverlap(0.99 * ac, kEs, kRs, kGamma), dc);
  EXPECT_LT(jkrContactRadius(dc * (1 + 1e-6), kEs, kRs, kGamma), 0.0) << "no contact beyond delta_c";
  EXPECT_NEAR(jkrContactRadius(dc * (1 - 1e-9), kEs, kRs, kGamma), ac, 1e-3 * ac);
}

TEST(Kernels, JkrPulloffIsTheLargestTensionOfTheLaw) {
  // Scan F(a) on the stable branch and compare its minimum with 3 pi gamma R*.
  const double ac = jkrCriticalRadius(kEs, kRs, kGamma);
  double fmin = 0;
  for (int k = 0; k < 200000; ++k) {
    const double a = ac * (1.0 + 3.0 * k / 200000.0);
    fmin = std::min(fmin, jkrForce(a, kEs, kRs, kGamma));
  }
  EXPECT_NEAR(-fmin, jkrPulloffForce(kRs, kGamma), 1e-6 * jkrPulloffForce(kRs, kGamma));
  EXPECT_NEAR(jkrPulloffForce(kRs, kGamma), 3.0 * M_PI * 0.6 * 0.25e-6, 1e-18);
}

TEST(Kernels, JkrWithoutSurfaceEnergyIsHertz) {
  for (double d : {1e-10, 1e-9, 1e-8, 5e-8}) {
    const double a = jkrContactRadius(d, kEs, kRs, 0.0);
    EXPECT_DOUBLE_EQ(a, std::sqrt(kRs * d));
    EXPECT_NEAR(jkrForce(a, kEs, kRs, 0.0), hertzForce(d, kEs, kRs), 1e-12 * hertzForce(d, kEs, kRs));
  }
}

TEST(Kernels, JkrForceAtZeroOverlapIsTheSnapInTension) {
  // At delta = 0, u^3 = c gives F = -8/3 pi gamma R* (JKR snap-in).
  const double a0 = jkrContactRadius(0.0, kEs, kRs, kGamma);
  EXPECT_NEAR(jkrForce(a0, kEs, kRs, kGamma), -8.0 / 3.0 * M_PI * kGamma * kRs, 1e-9 * M_PI * kGamma * kRs);
}

TEST(Kernels, RayleighTimeOfTheStudyParticle) {
  // pi R sqrt(rho/G) / (0.1631 nu + 0.8766) with R = 0.5e-6, rho = 1451, G = 2e7, nu = 0.25.
  const double t = rayleighTimeStep(0.5e-6, 1451.0, 2e7, 0.25);
  EXPECT_NEAR(t, M_PI * 0.5e-6 * std::sqrt(1451.0 / 2e7) / (0.1631 * 0.25 + 0.8766), 1e-20);
  EXPECT_GT(t, 100 * 1e-10);  // the study's dt_dem is well below it
}

TEST(Rng, StateRoundTripAndRange) {
  Rng a(42);
  for (int i = 0; i < 10; ++i) a.next();
  Rng b(1);
  b.setState(a.state());
  for (int i = 0; i < 100; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}
