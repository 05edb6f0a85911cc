// Drag laws as pure functions against values computed by hand from the published formulas
// (docs/physics.md §2), and the drag registry the config factory and the fluid service share.
// Every case: water-like fluid rho = 1000 kg/m^3, mu = 1e-3 Pa s, particle d = 100 um, so
// Re = rho eps d |u-v| / mu = 100 eps |u-v| (the Wen-Yu branch of Gidaspow: 100 |u-v|).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "cfddem/models/drag/Beetstra.hpp"
#include "cfddem/models/drag/DiFelice.hpp"
#include "cfddem/models/drag/DragRegistry.hpp"
#include "cfddem/models/drag/Gidaspow.hpp"
#include "cfddem/models/drag/SchillerNaumann.hpp"
#include "cfddem/models/drag/Stokes.hpp"

using namespace cfddem::fluid::drag;

namespace {

/// The fluid above with the registry defaults of `law`.
Params water(const std::string& law) {
  Params p;
  p.rho = 1000;
  p.mu = 1e-3;
  p.d = 1e-4;
  const LawSpec& spec = lawByKey(law);
  for (size_t i = 0; i < spec.parameters.size(); ++i) p.k[i] = spec.parameters[i].defaultValue;
  return p;
}

constexpr double kRel = 1e-9;  // the hand values carry 12+ digits; the laws differ in rounding only

void expectRel(double got, double want) { EXPECT_NEAR(got, want, kRel * std::fabs(want)) << "want " << want; }

}  // namespace

// Stokes (1851): beta = 3 pi mu d = 3 pi 1e-3 1e-4 = 9.42477796077e-7 kg/s, whatever eps and slip.
TEST(DragLaws, StokesIsThreePiMuD) {
  const Params p = water("stokes");
  expectRel(stokes(p, 1.0, 0.0), 9.42477796076938e-07);
  expectRel(stokes(p, 0.5, 3.0), 9.42477796076938e-07);
}

// Schiller & Naumann (1933), the study's eqs. 10-11 at eps = 1: beta = 1/2 C_D rho (pi d^2/4) |u-v|.
TEST(DragLaws, SchillerNaumannAtRe1Re100AndNewtonRegime) {
  const Params p = water("schiller_naumann");
  // Re = 1 (|u-v| = 0.01): C_D = 24 (1 + 0.15) = 27.6; beta = 0.5 27.6 1000 7.853982e-9 0.01 = 1.08385e-6
  // (= 1.15 times Stokes).
  expectRel(schillerNaumann(p, 1.0, 0.01), 1.0838494654884785e-06);
  // Re = 100 (|u-v| = 1): 100^0.687 = 23.6487, C_D = 0.24 (1 + 3.54731) = 1.09173; beta = 4.28722e-6.
  expectRel(schillerNaumann(p, 1.0, 1.0), 4.287217969349028e-06);
  // Re = 2000 > 1000 (|u-v| = 20): C_D = 0.44; beta = 0.5 0.44 1000 7.853982e-9 20 = 3.45575e-5.
  expectRel(schillerNaumann(p, 1.0, 20.0), 3.455751918948772e-05);
  // Re -> 0: the Stokes limit 3 pi mu d / eps.
  expectRel(schillerNaumann(p, 0.5, 0.0), 2 * 9.42477796076938e-07);
}

// Gidaspow (1994), Ergun branch at eps = 0.5 < 0.8, |u-v| = 0.01:
// K = 150 0.25 1e-3 / (0.5 1e-8) + 1.75 0.5 1000 0.01 / 1e-4 = 7.5e6 + 8.75e4 = 7.5875e6 kg/(m^3 s);
// beta = K V_p / (1 - eps) = 7.5875e6 5.235988e-13 / 0.5 = 7.94561e-6 kg/s.
TEST(DragLaws, GidaspowErgunBranchAtEpsHalf) {
  expectRel(gidaspow(water("gidaspow"), 0.5, 0.01), 7.945611419704186e-06);
}

// Gidaspow (1994), Wen & Yu branch at eps = 0.9 >= 0.8, |u-v| = 0.01: Re = 1, eps Re = 0.9,
// C_D = 24/0.9 (1 + 0.15 0.9^0.687) = 26.6667 1.13954 = 30.3874;
// K = 3/4 30.3874 0.9 0.1 1000 0.01 0.9^-2.65 / 1e-4 = 2.71178e5; beta = K V_p / 0.1 = 1.41988e-6.
TEST(DragLaws, GidaspowWenYuBranchAtEpsPointNine) {
  expectRel(gidaspow(water("gidaspow"), 0.9, 0.01), 1.419883799960818e-06);
}

// The switch is a parameter: with it above eps, the Ergun branch applies at eps = 0.9.
TEST(DragLaws, GidaspowSwitchIsTheParameter) {
  Params p = water("gidaspow");
  p.k[0] = 0.95;
  const double solid = 0.1, vp = M_PI / 6 * 1e-12;
  const double ergun = 150 * solid * solid * 1e-3 / (0.9 * 1e-8) + 1.75 * solid * 1000 * 0.01 / 1e-4;
  expectRel(gidaspow(p, 0.9, 0.01), ergun * vp / solid);
}

// Di Felice (1994) at eps = 0.7, |u-v| = 0.01: Re = 0.7, C_D = (0.63 + 4.8/sqrt 0.7)^2 = 40.5399,
// chi = 3.7 - 0.65 exp(-(1.5 - log10 0.7)^2 / 2) = 3.53472;
// beta = 1/8 C_D rho pi d^2 eps^2 |u-v| eps^-chi = 2.75217e-6.
TEST(DragLaws, DiFeliceAtEpsPointSeven) {
  expectRel(diFelice(water("di_felice"), 0.7, 0.01), 2.7521650924225975e-06);
}

// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53, 489, with phi = 1 - eps,
// Re = rho eps d |u-v| / mu and beta = 3 pi mu d eps F:
// eps = 0.6, |u-v| = 0.1: Re = 6; F = 10 0.4/0.36 + 0.36 (1 + 1.5 sqrt 0.4)
//   + 0.413 6/(24 0.36) (1/0.6 + 0.72 + 8.4 6^-0.343) / (1 + 10^1.2 6^-1.3)
//   = 11.1111 + 0.70153 + 0.28681 6.93008 / 2.54342 = 12.5942; beta = 7.12184e-6.
// eps = 0.9, |u-v| = 0.01: Re = 0.9, F = 2.49007; beta = 2.11215e-6.
TEST(DragLaws, BeetstraAgainstThePaperFormula) {
  const Params p = water("beetstra");
  expectRel(beetstra(p, 0.6, 0.1), 7.1218390780572855e-06);
  expectRel(beetstra(p, 0.9, 0.01), 2.1121531385533017e-06);
  // A single sphere at creeping flow (phi -> 0, Re -> 0): F -> 1, the Stokes drag.
  EXPECT_NEAR(beetstra(p, 1.0, 0.0), 9.42477796076938e-07, 1e-6 * 9.42477796076938e-07);
}

TEST(DragRegistry, UnknownLawListsTheKeys) {
  try {
    lawByKey("ergun");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fluid.drag.law: unknown 'ergun'"), std::string::npos) << m;
    for (const auto& law : registry()) EXPECT_NE(m.find(law.key), std::string::npos) << law.key << " in " << m;
  }
  EXPECT_EQ(findLaw("ergun"), nullptr);
  EXPECT_EQ(lawKeys(), "stokes|schiller_naumann|gidaspow|di_felice|beetstra");
}

TEST(DragRegistry, EveryRowIsWellFormedWithDefaultsInRange) {
  std::set<std::string> keys;
  for (const auto& law : registry()) {
    EXPECT_TRUE(keys.insert(law.key).second) << "duplicate key " << law.key;
    EXPECT_NE(law.function, nullptr) << law.key;
    EXPECT_FALSE(law.reference.empty()) << law.key;
    EXPECT_LE(law.parameters.size(), kMaxParameters) << law.key;
    std::set<std::string> names;
    for (const auto& p : law.parameters) {
      EXPECT_TRUE(names.insert(p.name).second) << law.key << "." << p.name;
      EXPECT_TRUE(p.range.contains(p.defaultValue)) << law.key << "." << p.name << " default " << p.defaultValue
                                                    << " outside " << p.range.describe();
      EXPECT_FALSE(p.unit.empty()) << law.key << "." << p.name;
      EXPECT_FALSE(p.citation.empty()) << law.key << "." << p.name;
    }
    // The law evaluates to a finite positive beta over the range a case meets, at zero slip too.
    const Params p = water(law.key);
    for (double eps : {0.2, 0.5, 0.79, 0.8, 0.95, 1.0})
      for (double slip : {0.0, 1e-6, 0.01, 1.0, 50.0}) {
        const double b = law.function(p, eps, slip);
        EXPECT_TRUE(std::isfinite(b) && b > 0) << law.key << " eps " << eps << " slip " << slip << " beta " << b;
      }
  }
}

// The published constants the laws had hard-coded are the registry defaults (results unchanged).
TEST(DragRegistry, DefaultsAreThePublishedConstants) {
  const LawSpec& g = lawByKey("gidaspow");
  ASSERT_EQ(parameterNames(g), "switch, wen_yu_coefficient, wen_yu_exponent");
  EXPECT_EQ(g.parameters[0].defaultValue, 0.8);
  EXPECT_EQ(g.parameters[1].defaultValue, 0.15);
  EXPECT_EQ(g.parameters[2].defaultValue, 0.687);
  const LawSpec& s = lawByKey("schiller_naumann");
  ASSERT_EQ(parameterNames(s), "coefficient, exponent");
  EXPECT_EQ(s.parameters[0].defaultValue, 0.15);
  EXPECT_EQ(s.parameters[1].defaultValue, 0.687);
  EXPECT_EQ(parameterNames(lawByKey("beetstra")), "none");
}
