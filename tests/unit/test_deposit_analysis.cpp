// Deposit analysis on constructed packings with known answers (issue: the study end to end).
#include <gtest/gtest.h>

#include <cmath>

#include "DepositAnalysis.hpp"

using namespace cfddem::orch;

namespace {
constexpr double r = 0.5e-6;

/// n x n x n touching spheres on a simple cubic lattice (spacing 2r) with its bottom layer
/// resting on a grain (contacts given as data).
Packing cubicLattice(int n) {
  Packing p;
  auto id = [n](int i, int j, int k) { return static_cast<uint32_t>((k * n + j) * n + i); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        p.position.push_back({(2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r});
        p.radius.push_back(r);
        if (i + 1 < n) p.ppContacts.emplace_back(id(i, j, k), id(i + 1, j, k));
        if (j + 1 < n) p.ppContacts.emplace_back(id(i, j, k), id(i, j + 1, k));
        if (k + 1 < n) p.ppContacts.emplace_back(id(i, j, k), id(i, j, k + 1));
        if (k == 0) p.pgContacts.emplace_back(id(i, j, k), 0);
      }
  // A grain below the block, touching the plane z = 0 at one point only.
  p.grainCentre.push_back({n * r, n * r, -1e-3});
  p.grainRadius.push_back(1e-3);
  return p;
}
}  // namespace

TEST(DepositAnalysis, SimpleCubicLattice) {
  const int n = 4;
  DepositOptions o;
  o.voxel = 2 * r / 40;
  const DepositStats s = analyseDeposit(cubicLattice(n), o);
  EXPECT_EQ(s.deposited, 64u);
  // 3 n^2 (n-1) = 144 bonds; each counts for both ends: Q_pp = 288 / 64.
  EXPECT_EQ(s.contactsPP, 144u);
  EXPECT_EQ(s.contactsPG, 16u);
  EXPECT_DOUBLE_EQ(s.meanCoordinationPP, 4.5);
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, (288.0 + 16.0) / 64.0);
  EXPECT_DOUBLE_EQ(s.pmContactShare, 16.0 / 160.0);
  // Histogram: particle-particle coordination is 3 + (number of axes along which the site is
  // interior): 8 sites with 3, 24 with 4, 24 with 5, 8 with 6; the 16 bottom sites (4 with
  // 3, 8 with 4, 4 with 5) add their grain contact.
  EXPECT_EQ(s.histogramPP, (std::vector<size_t>{0, 0, 0, 8, 24, 24, 8}));
  EXPECT_EQ(s.histogramAll, (std::vector<size_t>{0, 0, 0, 4, 20, 28, 12}));
  // The deposit region is exactly the lattice block: porosity 1 - pi/6 (voxelisation error
  // below 0.5 % at d/40).
  EXPECT_NEAR(s.porosityGeometric, 1.0 - M_PI / 6.0, 0.005);
}

TEST(DepositAnalysis, ChainFromAGrainAndAFloatingPair) {
  Packing p;
  for (int i = 0; i < 5; ++i) {
    p.position.push_back({(2 * i + 1) * r, 0, 0});
    p.radius.push_back(r);
    if (i) p.ppContacts.emplace_back(i - 1, i);
  }
  p.pgContacts.emplace_back(0, 0);
  p.grainCentre.push_back({-5e-6, 0, 0});
  p.grainRadius.push_back(5e-6);
  // A pair touching each other but not connected to a grain: suspended.
  p.position.push_back({0, 20e-6, 0});
  p.position.push_back({2 * r, 20e-6, 0});
  p.radius.insert(p.radius.end(), {r, r});
  p.ppContacts.emplace_back(5, 6);
  const DepositStats s = analyseDeposit(p, DepositOptions{});
  EXPECT_EQ(s.deposited, 5u);
  EXPECT_FALSE(s.isDeposited[5]);
  EXPECT_FALSE(s.isDeposited[6]);
  EXPECT_DOUBLE_EQ(s.meanCoordinationPP, 8.0 / 5.0);   // 1 + 2 + 2 + 2 + 1
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, 9.0 / 5.0);  // plus the grain contact
  EXPECT_EQ(s.contactsPP, 4u);                          // the pair's contact is not in the deposit
  EXPECT_DOUBLE_EQ(s.pmContactShare, 1.0 / 5.0);
  // Q < Q0 = 2.02: both porosity correlations are undefined.
  EXPECT_TRUE(std::isnan(s.porosityEq17));
  EXPECT_TRUE(std::isnan(s.porosityYang));
  // A straight chain of touching spheres fills the row of cubes: porosity 1 - pi/6.
  EXPECT_NEAR(s.porosityGeometric, 1.0 - M_PI / 6.0, 0.01) << s.porosityGeometric;  // default voxel d/25
}

TEST(DepositAnalysis, ParticleTouchingAGrainOnly) {
  Packing p;
  p.position.push_back({5.5e-6, 0, 0});
  p.radius.push_back(r);
  p.pgContacts.emplace_back(0, 0);
  p.grainCentre.push_back({0, 0, 0});
  p.grainRadius.push_back(5e-6);
  const DepositStats s = analyseDeposit(p, DepositOptions{});
  EXPECT_EQ(s.deposited, 1u);
  EXPECT_DOUBLE_EQ(s.meanCoordinationPP, 0.0);
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, 1.0);
  EXPECT_DOUBLE_EQ(s.pmContactShare, 1.0);
  ASSERT_EQ(s.histogramAll.size(), 2u);
  EXPECT_EQ(s.histogramAll[1], 1u);
  ASSERT_EQ(s.histogramPP.size(), 1u);
  EXPECT_EQ(s.histogramPP[0], 1u);
}

TEST(DepositAnalysis, PorosityCorrelations) {
  // Yang, Zou & Yu (2000): Q = Q0 (1 + m (1-e)^4) / (1 + n (1-e)^4); its inverse returns e.
  for (double e : {0.4, 0.5, 0.61, 0.65, 0.71, 0.8}) {
    const double s4 = std::pow(1 - e, 4);
    const double q = 2.02 * (1 + 87.38 * s4) / (1 + 25.81 * s4);
    EXPECT_NEAR(porosityYang(q), e, 1e-12) << e;
    // The study's eq. 17 as printed: 1 - [(Q/Q0 - 1)/(m - n)]^(1/4) (not the inverse).
    EXPECT_NEAR(porosityEq17(q), 1 - std::pow((q / 2.02 - 1) / (87.38 - 25.81), 0.25), 1e-15);
    if (e < 0.79) {
      EXPECT_GT(std::fabs(porosityEq17(q) - e), 1e-3) << "eq. 17 is not the inverse";
    }
  }
  EXPECT_DOUBLE_EQ(porosityEq17(2.02), 1.0);
  EXPECT_TRUE(std::isnan(porosityEq17(2.0)));
  EXPECT_TRUE(std::isnan(porosityYang(2.02 * 87.38 / 25.81 + 0.1)));
}

// output.contact_definition: a particle-particle pair at a small negative overlap (held by
// attraction across the gap, as EDEM's JKR within delta_c) counts as a contact under
// "interacting" and not under "touching"; deposited is the same under both (every live
// contact, protocol Deposited.hpp).
namespace {
/// Three particles in a row from a grain: 0 touches the grain (overlap +1 nm), 1 touches 0
/// (+2 nm), 2 is held by 1 across a 5 nm gap (overlap -5 nm).
Packing rowWithAGap() {
  Packing p;
  for (int i = 0; i < 3; ++i) {
    p.position.push_back({5e-6 + (2 * i + 1) * r, 0, 0});
    p.radius.push_back(r);
  }
  p.ppContacts = {{0, 1}, {1, 2}};
  p.ppOverlap = {2e-9, -5e-9};
  p.pgContacts = {{0, 0}};
  p.pgOverlap = {1e-9};
  p.grainCentre.push_back({0, 0, 0});
  p.grainRadius.push_back(5e-6);
  return p;
}
}  // namespace

TEST(DepositAnalysis, ContactDefinitionInteractingCountsAPairAcrossAGap) {
  DepositOptions o;
  o.contacts = ContactDefinition::Interacting;
  const DepositStats s = analyseDeposit(rowWithAGap(), o);
  EXPECT_EQ(s.deposited, 3u);
  EXPECT_EQ(s.coordinationPP, (std::vector<int>{1, 2, 1}));
  EXPECT_EQ(s.contactsPP, 2u);
  EXPECT_EQ(s.contactsPG, 1u);
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, 5.0 / 3.0);  // (2 + 2 + 1) / 3
  EXPECT_DOUBLE_EQ(s.pmContactShare, 1.0 / 3.0);
  EXPECT_EQ(s.histogramAll, (std::vector<size_t>{0, 1, 2}));
}

TEST(DepositAnalysis, ContactDefinitionTouchingSkipsAPairAcrossAGap) {
  DepositOptions o;
  o.contacts = ContactDefinition::Touching;
  const DepositStats s = analyseDeposit(rowWithAGap(), o);
  // Deposited does not follow the choice: particle 2 is held, so it is deposited.
  EXPECT_EQ(s.deposited, 3u);
  EXPECT_TRUE(s.isDeposited[2]);
  EXPECT_EQ(s.coordinationPP, (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(s.contactsPP, 1u);
  EXPECT_EQ(s.contactsPG, 1u);
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, 3.0 / 3.0);  // (2 + 1 + 0) / 3
  EXPECT_DOUBLE_EQ(s.pmContactShare, 1.0 / 2.0);
  EXPECT_EQ(s.histogramAll, (std::vector<size_t>{1, 1, 1}));  // particle 2 has no touching contact
}

TEST(DepositAnalysis, ContactDefinitionTouchingCountsExactContactAndGrainGap) {
  // overlap == 0 touches; a grain contact across a gap is not counted under touching, but
  // the particle stays deposited (it is held by the grain).
  Packing p = rowWithAGap();
  p.ppOverlap = {0.0, 0.0};
  p.pgOverlap = {-1e-9};
  DepositOptions o;
  o.contacts = ContactDefinition::Touching;
  const DepositStats s = analyseDeposit(p, o);
  EXPECT_EQ(s.deposited, 3u);
  EXPECT_EQ(s.contactsPP, 2u);
  EXPECT_EQ(s.contactsPG, 0u);
  EXPECT_DOUBLE_EQ(s.pmContactShare, 0.0);
  EXPECT_DOUBLE_EQ(s.meanCoordinationAll, 4.0 / 3.0);
  EXPECT_STREQ(contactDefinitionName(o.contacts), "touching");
  EXPECT_STREQ(contactDefinitionName(ContactDefinition::Interacting), "interacting");
}

TEST(DepositAnalysis, OverlapListOfTheWrongLengthIsRefused) {
  Packing p = rowWithAGap();
  p.ppOverlap.pop_back();
  EXPECT_THROW(analyseDeposit(p, DepositOptions{}), std::invalid_argument);
}

// The morphology measures (DepositAnalysis.hpp) on packings with known answers: a chain
// standing upstream on a grain (a dendrite) and the cubic lattice (an isotropic block).
TEST(DepositAnalysis, MorphologyOfAChainUpstreamOfAGrain) {
  const double R = 5e-6;
  Packing p;
  p.grainCentre.push_back({0, 0, 0});
  p.grainRadius.push_back(R);
  for (int k = 0; k < 4; ++k) {
    p.position.push_back({0, 0, -(R + r + 2 * r * k)});
    p.radius.push_back(r);
    if (k > 0) p.ppContacts.emplace_back(static_cast<uint32_t>(k - 1), static_cast<uint32_t>(k));
  }
  p.pgContacts.emplace_back(0, 0);
  const DepositStats s = analyseDeposit(p, DepositOptions{});
  ASSERT_EQ(s.deposited, 4u);
  // Heights r, 3r, 5r, 7r: mean 4r; 95th percentile at rank 0.95 x 3 = 2.85: 5r + 0.85 x 2r.
  EXPECT_NEAR(s.heightMean, 4 * r, 1e-15);
  EXPECT_NEAR(s.heightP95, 6.7 * r, 1e-15);
  EXPECT_DOUBLE_EQ(s.upstreamShare, 1.0);
  EXPECT_DOUBLE_EQ(s.depthMean, 2.5);
  EXPECT_EQ(s.depthMax, 4);
  // Every contact normal along z: F = diag(0, 0, 1).
  EXPECT_NEAR(s.fabricAnisotropy, 1.0, 1e-12);
  EXPECT_NEAR(s.fabricAxisZ, 1.0, 1e-12);
}

TEST(DepositAnalysis, MorphologyOfTheCubicLatticeIsIsotropicAndLayered) {
  const int n = 4;
  const DepositStats s = analyseDeposit(cubicLattice(n), DepositOptions{});
  // As many bonds along x, y and z: F = I / 3.
  EXPECT_NEAR(s.fabricAnisotropy, 0.0, 1e-12);
  // Layer k (z = (2k + 1) r) lies k + 1 contacts from the grain: depths 1..4, mean 2.5.
  EXPECT_DOUBLE_EQ(s.depthMean, 2.5);
  EXPECT_EQ(s.depthMax, n);
  // Heights above the wide grain (its top at z = 0) are the layers' z to within the grain's
  // curvature over the block, (4 r)^2 / (2 x 1 mm) = 2e-9 m: mean 4 r; none upstream.
  EXPECT_NEAR(s.heightMean, 4 * r, 0.01 * r);
  EXPECT_DOUBLE_EQ(s.upstreamShare, 0.0);
}
