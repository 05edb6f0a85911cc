// Each contact sub-model (dem_service/models/contact/) as a pure function against its
// closed form, no particle system around it (style.md lesson 5). The pair constants are
// the study's lignin pair (docs/case.md) made by ContactLaw::makePair.
#include <gtest/gtest.h>

#include <cmath>

#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/ContactLaw.hpp"

using namespace cfddem::dem;
using namespace cfddem::dem::contact;

namespace {

const MaterialProps kLignin{1451.0, 2e7, 0.25};
const double kR = 0.5e-6;
const InteractionProps kPair{0.1, 2.0, 1.2, 0.6, 0.3};

/// The pair constants of a law with the hysteretic JKR and both limits on F_crit (the
/// pull-off offset load), the law the slot tests below were written for.
PairParams pairFor(const char* normal, const char* damping, const char* tangential, const char* rolling,
                   bool fixedPartner = false) {
  ContactLaw law;
  law.init(normal, damping, tangential, rolling);
  law.setOptions("pulloff_offset", "pulloff_offset", "hysteretic");
  return law.makePair(kLignin, kR, kLignin, kR, fixedPartner, kPair);
}

double relErr(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

}  // namespace

// ------------------------------------------------------------------ normal slot

TEST(NormalHertz, ForceAndContactRadiusAreTheClosedForm) {
  // docs/physics.md §1: F = 4/3 E* sqrt(R*) delta^3/2, a = sqrt(R* delta).
  const PairParams p = pairFor("hertz", "none", "none", "none");
  for (double delta : {1e-10, 1e-9, 2e-8}) {
    double u = 0, fe = 0;
    ASSERT_TRUE(hertzNormal(p, delta, u, fe));
    EXPECT_LT(relErr(fe, 4.0 / 3.0 * p.Es * std::sqrt(p.Rs) * std::pow(delta, 1.5)), 1e-14);
    EXPECT_LT(relErr(u * u, std::sqrt(p.Rs * delta)), 1e-14);
  }
  double u = 0, fe = 0;
  EXPECT_FALSE(hertzNormal(p, 0.0, u, fe));
  EXPECT_FALSE(hertzNormal(p, -1e-10, u, fe));
  EXPECT_EQ(p.pulloff, 0.0) << "hertz is not cohesive";
  EXPECT_EQ(p.reach, 2 * kR) << "hertz acts only in contact";
}

TEST(NormalJkr, ForceOnTheStableBranchIsTheStudysEquation6) {
  // The study's eq. 6: F(a) = 4 E* a^3/(3 R*) - 4 sqrt(pi gamma E*) a^3/2 at the a of delta(a).
  const PairParams p = pairFor("jkr", "none", "none", "none");
  const double ac = kernels::jkrCriticalRadius(p.Es, p.Rs, p.gamma);
  ContactHistory alive;
  alive.alive = 1.0;
  for (double f : {1.05, 1.5, 3.0, 10.0}) {
    const double a = f * ac;
    const double delta = kernels::jkrOverlap(a, p.Es, p.Rs, p.gamma);
    double u = 0, fe = 0;
    ASSERT_TRUE(jkrNormal(p, delta, alive, u, fe)) << f;
    EXPECT_LT(relErr(u * u, a), 1e-9) << f;
    EXPECT_LT(relErr(fe, kernels::jkrForce(a, p.Es, p.Rs, p.gamma)), 1e-8) << f;
    // The Newton warm start from a nearby history gives the same root.
    ContactHistory warm = alive;
    warm.sqrtRadius = std::sqrt(1.01 * a);
    double uw = 0, few = 0;
    ASSERT_TRUE(jkrNormal(p, delta, warm, uw, few));
    EXPECT_LT(relErr(uw, u), 1e-12) << f;
  }
}

TEST(NormalJkr, HysteresisFormsOnTouchingAndBreaksAtTheCriticalOverlap) {
  // docs/physics.md §1: no contact at negative overlap unless alive; alive down to delta_c.
  const PairParams p = pairFor("jkr", "none", "none", "none");
  const double dc = kernels::jkrCriticalOverlap(p.Es, p.Rs, p.gamma);
  EXPECT_EQ(p.deltaBreak, dc);
  EXPECT_EQ(p.reach, 2 * kR - dc) << "jkr acts beyond contact: the reach includes |delta_c|";
  EXPECT_NEAR(p.pulloff, 3.0 * M_PI * p.gamma * p.Rs, 1e-18) << "pull-off 3 pi gamma R*";
  ContactHistory fresh, alive;
  alive.alive = 1.0;
  double u = 0, fe = 0;
  EXPECT_FALSE(jkrNormal(p, 0.5 * dc, fresh, u, fe)) << "does not form at negative overlap";
  ASSERT_TRUE(jkrNormal(p, 0.5 * dc, alive, u, fe)) << "an alive neck holds in tension";
  EXPECT_LT(fe, 0.0);
  EXPECT_FALSE(jkrNormal(p, 1.001 * dc, alive, u, fe)) << "breaks beyond delta_c";
}

// ------------------------------------------------------------------ damping slot

TEST(DampingHertzMindlin, CoefficientsAreTheClosedForms) {
  // docs/physics.md §1: eta_n = -2 sqrt(5/6) beta sqrt(2 E* a m*), eta_t = -2 sqrt(5/6) beta sqrt(8 G* sqrt(R* delta) m*).
  const PairParams p = pairFor("hertz", "hertz_mindlin", "mindlin", "none");
  const double beta = kernels::dampingRatio(0.1);
  const double delta = 1e-9, a = std::sqrt(p.Rs * delta), vn = 0.3;
  const double etaN = kernels::normalDampingCoefficient(beta, p.Es, a, p.ms);
  EXPECT_GT(etaN, 0.0);
  EXPECT_LT(relErr(hertzMindlinNormalDamping(p, std::sqrt(a), vn), etaN * vn), 1e-13);
  const double etaT = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8.0 * p.Gs * a * p.ms);
  EXPECT_LT(relErr(hertzMindlinTangentialDamping(p, a), etaT), 1e-13);
  // Elastic pair (e = 1): no damping.
  ContactLaw law;
  law.init("hertz", "hertz_mindlin", "none", "none");
  const PairParams el = law.makePair(kLignin, kR, kLignin, kR, false, {1.0, 0, 0, 0, 0});
  EXPECT_EQ(hertzMindlinNormalDamping(el, std::sqrt(a), vn), 0.0);
}

// ------------------------------------------------------------------ tangential slot

TEST(TangentialMindlin, ElasticStepIsTheSpringForceAndSlipIsCappedAtCoulomb) {
  // docs/physics.md §1: F_t = -S_t s - eta_t v_t with S_t = 8 G* sqrt(R* delta), s += dt v_t;
  // |F_t| <= mu_s F_crit.
  const PairParams p = pairFor("hertz", "none", "mindlin", "none");
  const Vec3 n{0, 0, 1};
  const double delta = 1e-9, dt = 1e-10, fcrit = kernels::hertzForce(delta, p.Es, p.Rs);
  const double st = kernels::tangentialStiffness(p.Gs, p.Rs, delta);
  Vec3 spring{};
  const Vec3 vt{1e-4, 0, 0};
  const Vec3 ft = mindlinTangential(p, n, vt, delta, dt, fcrit, false, spring);
  EXPECT_LT(relErr(ft.x, -st * dt * vt.x), 1e-13);
  EXPECT_LT(relErr(spring.x, dt * vt.x), 1e-13);
  EXPECT_LT(std::fabs(ft.x), p.muS * fcrit) << "small step: below the cap";
  // A large slip: the force is the Coulomb limit, opposite to the motion, and the spring
  // is reset to the one that gives it.
  Vec3 s2{};
  const Vec3 fast{1e4, 0, 0};
  const Vec3 fc = mindlinTangential(p, n, fast, delta, dt, fcrit, false, s2);
  EXPECT_LT(relErr(norm(fc), p.muS * fcrit), 1e-13);
  EXPECT_LT(fc.x, 0.0);
  EXPECT_LT(relErr(-st * s2.x, fc.x), 1e-13);
}

// ------------------------------------------------------------------ rolling slot

TEST(RollingCdt, MagnitudeIsMuRFcritRi) {
  // The study's eq. 16: |M_i| = mu_r F_crit R_i (R_i the centre-to-contact distance).
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "cdt");
  const double fcrit = 3.7e-7;
  EXPECT_DOUBLE_EQ(cdtRollingResistance(p, fcrit, kR), 1.2 * fcrit * kR);
  EXPECT_EQ(cdtRollingResistance(p, 0.0, kR), 0.0);
}

TEST(RollingCdtRelative, LimitMuRFloadRstarAppliedAsAnImpulseThatStopsButNeverReverses) {
  // M = -mu_r F_load R* w_r/|w_r| (docs/physics.md §1), applied after the kick as an angular
  // impulse of at most h |M|: the whole relative spin is stopped when that takes less.
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "cdt_relative");
  const double load = 3.7e-7, h = 1e-10;
  const double limit = cdtRelativeLimit(p, load);
  EXPECT_LT(relErr(limit, 1.2 * load * p.Rs), 1e-14);
  const double Ired = p.Ii * p.Ij / (p.Ii + p.Ij);
  // Fast relative spin: the constant torque for the whole kick.
  EXPECT_LT(relErr(cdtRelativeImpulse(limit, Ired, 1e6, h, 0.0), h * limit), 1e-14);
  // Slow spin: exactly what stops it, no more (no reversal).
  const double slow = 0.5 * h * limit / Ired;
  EXPECT_LT(relErr(cdtRelativeImpulse(limit, Ired, slow, h, 0.0), Ired * slow), 1e-14);
  // A spin the limit would bring below the rest threshold is stopped.
  const double wn = 2.0 * h * limit / Ired;
  EXPECT_LT(relErr(cdtRelativeImpulse(limit, Ired, wn, h, 0.0), h * limit), 1e-14);
  EXPECT_LT(relErr(cdtRelativeImpulse(limit, Ired, wn, h, 1.01 * h * limit / Ired), Ired * wn), 1e-14);
  // Only the spin in the tangent plane counts.
  EXPECT_EQ(norm(relativeRollingSpin({0, 0, 5}, {0, 0, 1}, {0, 0, 1})), 0.0);
}

TEST(RollingEpsd, SpringAccumulatesBelowTheCapAndIsCappedAtMuRRstarFcrit) {
  // Ai et al. 2011: M_k = M_(k-1) - k_r dt w_r, |M| <= mu_r R* F_crit,
  // k_r = 2.25 k_n mu_r^2 R*^2, k_n = 2 E* a.
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "epsd");
  const double a = 1e-8, dt = 1e-10, fcrit = 3.7e-7;
  const double kr = epsdRollingStiffness(p, a);
  EXPECT_LT(relErr(kr, 2.25 * (2.0 * p.Es * a) * 1.2 * 1.2 * p.Rs * p.Rs), 1e-14);
  const double limit = 1.2 * p.Rs * fcrit;
  const Vec3 n{0, 0, 1}, wr{1.0, 0, 0};
  Vec3 m{};
  bool plastic = true;
  for (int k = 1; k <= 5; ++k) {
    m = epsdSpringTorque(m, n, wr, kr, dt, limit, plastic);
    ASSERT_FALSE(plastic) << "step " << k << " must stay elastic for the check";
    EXPECT_LT(relErr(m.x, -k * kr * dt * wr.x), 1e-12) << k;
  }
  // Far beyond: capped at the limit, opposite to the spin.
  const Vec3 fast{1e12, 0, 0};
  m = epsdSpringTorque(m, n, fast, kr, dt, limit, plastic);
  EXPECT_TRUE(plastic);
  EXPECT_LT(relErr(norm(m), limit), 1e-14);
  EXPECT_LT(m.x, 0.0);
  // A spring torque from a tilted normal is rotated into the new tangent plane, length kept.
  const Vec3 tilted = epsdSpringTorque({3e-20, 0, 1e-20}, n, Vec3{}, kr, dt, limit, plastic);
  EXPECT_EQ(tilted.z, 0.0);
  EXPECT_LT(relErr(norm(tilted), std::sqrt(1e-39)), 1e-14);
}

TEST(RollingEpsd, DamperIsTwoEtaSqrtIrKr) {
  // Ai et al. 2011: C_r = eta_r 2 sqrt(I_r k_r), I_r from I + m d^2 of each body.
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "epsd");
  const double kr = epsdRollingStiffness(p, 1e-8), d = 0.99 * kR;
  const double A = p.Ii + p.mi * d * d;
  EXPECT_LT(relErr(epsdDamperCoefficient(p, d, d, kr), 0.3 * 2.0 * std::sqrt(0.5 * A * kr)), 1e-14);
  const PairParams pf = pairFor("jkr", "hertz_mindlin", "mindlin", "epsd", true);
  EXPECT_LT(relErr(epsdDamperCoefficient(pf, d, 0.0, kr), 0.3 * 2.0 * std::sqrt(A * kr)), 1e-14)
      << "a fixed partner: the body's own inertia about the contact";
}

TEST(RollingEpsd2, StiffnessIsKtRstarSquared) {
  // LIGGGHTS epsd2: k_r = k_t R*^2, k_t = 8 G* sqrt(R* delta).
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "epsd2");
  for (double delta : {1e-10, 1e-9}) {
    EXPECT_LT(relErr(epsd2RollingStiffness(p, delta), 8.0 * p.Gs * std::sqrt(p.Rs * delta) * p.Rs * p.Rs), 1e-14);
  }
  EXPECT_EQ(epsd2RollingStiffness(p, -1e-10), 0.0) << "no stiffness in tension";
}

// ------------------------------------------------------------------ load measures

namespace {
PairParams pairWith(const char* normal, const char* rolling, const char* rollingLoad, const char* slidingLoad,
                    const char* variant, ContactLaw& law, bool fixedPartner = false) {
  law.init(normal, "hertz_mindlin", "mindlin", rolling);
  law.setOptions(rollingLoad, slidingLoad, variant);
  return law.makePair(kLignin, kR, kLignin, kR, fixedPartner, kPair);
}
}  // namespace

TEST(LoadMeasure, EachMeasureIsItsClosedForm) {
  // docs/physics.md §1: net |F_n| (elastic + damping), repulsive 4 E* a^3/(3 R*),
  // pulloff_offset |F_JKR + 2 F_pulloff| with F_pulloff = 3 pi gamma R*.
  const PairParams p = pairFor("jkr", "hertz_mindlin", "mindlin", "cdt");
  const double a = 1.3 * kernels::jkrCriticalRadius(p.Es, p.Rs, p.gamma);
  const double fe = kernels::jkrForce(a, p.Es, p.Rs, p.gamma), fn = fe - 2.5e-8;
  EXPECT_EQ(contactLoad(LoadMeasure::Net, p, fe, fn, a), std::fabs(fn));
  EXPECT_LT(relErr(contactLoad(LoadMeasure::Repulsive, p, fe, fn, a),
                   fe + 4.0 * std::sqrt(M_PI * p.gamma * p.Es) * std::pow(a, 1.5)),
            1e-12)
      << "the repulsive part is F_JKR plus the adhesive term";
  EXPECT_LT(relErr(contactLoad(LoadMeasure::PulloffOffset, p, fe, fn, a), std::fabs(fe + 6.0 * M_PI * p.gamma * p.Rs)),
            1e-14);
  // Hertz: the repulsive part is the Hertz force, and pulloff_offset is |F_e|.
  const PairParams h = pairFor("hertz", "hertz_mindlin", "mindlin", "cdt");
  const double delta = 2e-9, ah = std::sqrt(h.Rs * delta), fh = kernels::hertzForce(delta, h.Es, h.Rs);
  EXPECT_LT(relErr(contactLoad(LoadMeasure::Repulsive, h, fh, fh, ah), fh), 1e-12);
  EXPECT_EQ(contactLoad(LoadMeasure::PulloffOffset, h, fh, fh + 1e-9, ah), fh);
  EXPECT_EQ(contactLoad(LoadMeasure::Net, h, fh, fh + 1e-9, ah), fh + 1e-9);
}

namespace {
/// A resting JKR contact between two lignin spheres along x with the second one spinning
/// fast and sliding fast (both limits reached), evaluated once; the loads of that contact.
struct Evaluated {
  ContactResult out;
  ContactHistory h;
  PairParams p;
  double fe, fn, a, delta, di;
};
void evaluateSlidingSpinning(Evaluated& e, const char* rolling, const char* rollingLoad, const char* slidingLoad) {
  ContactLaw law;
  e.p = pairWith("jkr", rolling, rollingLoad, slidingLoad, "hysteretic", law);
  e.a = 3.0 * kernels::jkrCriticalRadius(e.p.Es, e.p.Rs, e.p.gamma);  // delta > 0: a tangential spring
  e.delta = kernels::jkrOverlap(e.a, e.p.Es, e.p.Rs, e.p.gamma);
  e.fe = kernels::jkrForce(e.a, e.p.Es, e.p.Rs, e.p.gamma);
  e.fn = e.fe;  // no normal velocity: no damping
  const double dist = 2 * kR - e.delta;
  e.di = 0.5 * dist;
  e.h.alive = 1.0;
  e.h.sqrtRadius = std::sqrt(e.a);
  // i spins about y: the relative spin is in the tangent plane; i slides along z at 1 m/s.
  // Repeated, so that the epsd/epsd2 spring torques reach their cap.
  for (int k = 0; k < 1000; ++k)
    ASSERT_TRUE(law.evaluate(e.p, {dist, 0, 0}, dist, {0, 0, 1.0}, {0, 1e9, 0}, {}, 1e-10, e.h, e.out)) << k;
}
}  // namespace

TEST(LoadMeasure, EveryRollingModelAndTheCoulombCapUseTheirChosenLoad) {
  // The rolling limit is mu_r F_load R_i (cdt), mu_r F_load R* (cdt_relative, epsd, epsd2 at
  // their cap); the Coulomb cap mu_s F_load (docs/physics.md §1), each F_load by its measure.
  const char* measures[] = {"net", "repulsive", "pulloff_offset"};
  const LoadMeasure kinds[] = {LoadMeasure::Net, LoadMeasure::Repulsive, LoadMeasure::PulloffOffset};
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s)
      for (const char* rolling : {"cdt", "cdt_relative", "epsd", "epsd2"}) {
        Evaluated e;
        evaluateSlidingSpinning(e, rolling, measures[r], measures[s]);
        const double rollLoad = contactLoad(kinds[r], e.p, e.fe, e.fn, e.a);
        const double slideLoad = contactLoad(kinds[s], e.p, e.fe, e.fn, e.a);
        const std::string what = std::string(rolling) + " rolling_load " + measures[r] + " sliding_load " + measures[s];
        // Coulomb: the tangential force (along z) is mu_s F_load.
        EXPECT_LT(relErr(std::fabs(e.out.force.z), 2.0 * slideLoad), 1e-9) << what;
        if (std::string(rolling) == "cdt") {
          EXPECT_LT(relErr(e.out.rollI, 1.2 * rollLoad * e.di), 1e-12) << what;
        } else if (std::string(rolling) == "cdt_relative") {
          EXPECT_LT(relErr(e.out.rollLimit, 1.2 * rollLoad * e.p.Rs), 1e-12) << what;
        } else {
          // Torque on i: the friction torque d_i n x F_t plus the rolling torque along -y.
          const Vec3 friction = cross(e.di * Vec3{1, 0, 0}, Vec3{0, 0, e.out.force.z});
          const double rollingTorque = std::fabs((e.out.torqueI - friction).y);
          EXPECT_LT(relErr(rollingTorque, 1.2 * rollLoad * e.p.Rs), 1e-9) << what;
        }
      }
}

// ------------------------------------------------------------------ EDEM's JKR

TEST(NormalJkrEdem, CriticalGapIsEdemsClosedForm) {
  // EDEM (docs/physics.md §1): a_c = [9 pi gamma R*^2/(2 E*) (3/4 - 1/sqrt 2)]^(1/3),
  // delta_c = a_c^2/R* - sqrt(4 pi gamma a_c/E*). Then F(a_c) = -1.5 pi gamma R* (solve
  // 4/3 x - 4 sqrt(x) = -3/2 for x = E* a^3/(pi gamma R*^2): sqrt(x) = (3/2)(1 - 1/sqrt 2),
  // x = (9/4)(3/2 - sqrt 2) = 9/2 (3/4 - 1/sqrt 2)), and delta_c lies between the hysteretic
  // break overlap -3 a_t^2/R* and 0, 0.35 % above the former.
  ContactLaw law;
  const PairParams p = pairWith("jkr", "cdt", "net", "repulsive", "edem", law);
  const double ac = kernels::jkrEdemCriticalRadius(p.Es, p.Rs, p.gamma);
  const double dc = kernels::jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma);
  EXPECT_LT(relErr(dc, ac * ac / p.Rs - std::sqrt(4 * M_PI * p.gamma * ac / p.Es)), 1e-15);
  EXPECT_LT(relErr(kernels::jkrOverlap(ac, p.Es, p.Rs, p.gamma), dc), 1e-12) << "on the law's delta(a)";
  EXPECT_LT(relErr(kernels::jkrForce(ac, p.Es, p.Rs, p.gamma), -1.5 * M_PI * p.gamma * p.Rs), 1e-12);
  const double dmin = kernels::jkrCriticalOverlap(p.Es, p.Rs, p.gamma);
  EXPECT_GT(dc, dmin);
  EXPECT_LT(dc, 0.0);
  EXPECT_NEAR(dc / dmin, 0.99654, 1e-4);
  EXPECT_EQ(p.deltaBreak, dc);
  EXPECT_EQ(p.deltaForm, dc) << "edem attracts from delta_c on approach";
  EXPECT_EQ(p.reach, 2 * kR - dc) << "the neighbour reach includes |delta_c|";
}

TEST(NormalJkrEdem, SameStableBranchBothWaysAndAJumpToZeroAtDeltaC) {
  // No history: a fresh pair and an alive one give the same force F(a_stable(delta)) for
  // every delta >= delta_c; below delta_c no force. At delta_c the force jumps from
  // F(a_stable(delta_c)) (-1.832 pi gamma R*: a = 1.084 a_t, just past the turning point a_t) to zero.
  ContactLaw law;
  const PairParams p = pairWith("jkr", "cdt", "net", "repulsive", "edem", law);
  const double dc = p.deltaBreak;
  ContactHistory fresh, alive;
  alive.alive = 1.0;
  for (double delta : {1e-7, 2e-8, 0.0, 0.5 * dc, 0.99 * dc, 0.99999 * dc}) {
    double u1 = 0, f1 = 0, u2 = 0, f2 = 0;
    ASSERT_TRUE(jkrNormal(p, delta, fresh, u1, f1)) << delta;
    ASSERT_TRUE(jkrNormal(p, delta, alive, u2, f2)) << delta;
    const double a = kernels::jkrContactRadius(delta, p.Es, p.Rs, p.gamma);
    EXPECT_LT(relErr(f1, kernels::jkrForce(a, p.Es, p.Rs, p.gamma)), 1e-6) << delta;
    EXPECT_EQ(f1, f2) << "the same curve on approach and retreat";
  }
  double u = 0, f = 0;
  EXPECT_FALSE(jkrNormal(p, 1.00001 * dc, fresh, u, f));
  EXPECT_FALSE(jkrNormal(p, 1.00001 * dc, alive, u, f));
  ASSERT_TRUE(jkrNormal(p, dc, fresh, u, f));
  EXPECT_NEAR(f / (M_PI * p.gamma * p.Rs), -1.832, 0.005) << "the jump at delta_c";
}
