// The contact sub-model registry (dem_service/models/ContactRegistry.hpp): every row is
// resolvable and consistent, unknown keys list the known ones, combinations ("needs",
// history capacity) are checked, and ContactLaw takes its flags from the rows.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "cfddem/models/ContactLaw.hpp"
#include "cfddem/models/ContactRegistry.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem::dem;
using cfddem::join;

TEST(ContactRegistry, EveryRowIsResolvableAndConsistent) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& m : subModelRegistry()) {
    EXPECT_TRUE(seen.insert({m.slot, m.key}).second) << "duplicate row " << m.slot << "." << m.key;
    EXPECT_EQ(&findSubModel(m.slot, m.key), &m);
    EXPECT_LE(m.historySize, historyCapacity(m.slot)) << m.key;
    EXPECT_GT(std::string(m.reference).size(), 0u) << m.key << " cites nothing";
    const std::string needs = m.needs;
    if (!needs.empty()) EXPECT_FALSE(subModelKeys(needs).empty()) << m.key << " needs an unknown slot";
    for (const ParamSpec* p : m.parameters) {
      EXPECT_TRUE(m.takes(p->key));
      EXPECT_TRUE(p->contains(p->defaultValue)) << p->key << ": default outside its range";
    }
  }
  // Every slot has a real 'none', first, that takes nothing and needs nothing.
  for (const auto& slot : contactSlots()) {
    ASSERT_FALSE(subModelKeys(slot).empty()) << slot;
    EXPECT_EQ(subModelKeys(slot).front(), "none");
    const auto& none = findSubModel(slot, "none");
    EXPECT_TRUE(none.parameters.empty());
    EXPECT_STREQ(none.needs, "");
  }
  // Parameters are listed once, and the ones rows share are the same spec.
  std::set<std::string> keys;
  for (const ParamSpec* p : contactParameters()) EXPECT_TRUE(keys.insert(p->key).second) << p->key;
}

TEST(ContactRegistry, UnknownKeyListsTheKnownOnes) {
  try {
    findSubModel("rolling", "cdtt");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact.rolling: unknown model 'cdtt'; expected none|cdt|cdt_relative|epsd|epsd2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(findSubModel("spin", "none"), std::invalid_argument);
}

TEST(ContactRegistry, NeedsAreChecked) {
  auto problems = [](const char* n, const char* d, const char* t, const char* r) {
    return combinationProblems(ContactChoice::resolve(n, d, t, r));
  };
  EXPECT_TRUE(problems("jkr", "hertz_mindlin", "mindlin", "cdt").empty());
  EXPECT_TRUE(problems("none", "none", "none", "none").empty());
  const auto p1 = problems("none", "hertz_mindlin", "none", "none");
  ASSERT_EQ(p1.size(), 1u);
  EXPECT_EQ(p1[0].slot, "damping");
  EXPECT_EQ(p1[0].message, "'hertz_mindlin' needs a normal model, but contact.normal is 'none'");
  const auto p2 = problems("hertz", "none", "none", "epsd2");  // k_r = k_t R*^2 needs the tangential spring
  ASSERT_EQ(p2.size(), 1u);
  EXPECT_EQ(p2[0].slot, "rolling");
  EXPECT_NE(p2[0].message.find("needs a tangential model"), std::string::npos);
  EXPECT_EQ(problems("none", "hertz_mindlin", "mindlin", "cdt").size(), 3u) << "each needing slot reports";
}

TEST(ContactRegistry, ParametersBelongToTheModelsThatTakeThem) {
  const auto c = ContactChoice::resolve("jkr", "hertz_mindlin", "mindlin", "cdt");
  for (const char* k : {"surface_energy", "restitution", "sliding_friction", "rolling_friction", "rolling_rest_threshold"})
    EXPECT_TRUE(c.takes(k)) << k;
  EXPECT_FALSE(c.takes("rolling_damping")) << "only epsd has a rolling damper";
  const auto h = ContactChoice::resolve("hertz", "none", "none", "epsd");
  EXPECT_FALSE(h.takes("surface_energy"));
  EXPECT_FALSE(h.takes("restitution"));
  EXPECT_TRUE(h.takes("rolling_damping"));
  EXPECT_EQ(h.describe(), "normal=hertz, damping=none, tangential=none, rolling=epsd");
}

TEST(ContactRegistry, ParameterRangesNameThePathAndTheRange) {
  const ParamSpec& nu = materialParameter("poisson_ratio");
  EXPECT_EQ(rangeProblem(nu, 0.25, "x.poisson_ratio"), "");
  EXPECT_EQ(rangeProblem(nu, 0.7, "x.poisson_ratio"), "x.poisson_ratio: 0.7 is out of range; expected a number in (-1, 0.5)");
  EXPECT_NE(rangeProblem(materialParameter("density"), 0.0, "d"), "");
  EXPECT_THROW(materialParameter("colour"), std::invalid_argument);
}

TEST(ContactLaw, TakesItsFlagsFromTheRows) {
  ContactLaw law;
  EXPECT_THROW(law.init("none", "hertz_mindlin", "none", "none"), std::invalid_argument);
  EXPECT_THROW(law.init("hertz", "none", "none", "epsd2"), std::invalid_argument);
  EXPECT_THROW(law.init("hertzz", "none", "none", "none"), std::invalid_argument);
  ASSERT_NO_THROW(law.init("jkr", "hertz_mindlin", "mindlin", "cdt"));
  EXPECT_EQ(law.describe(), "normal=jkr, damping=hertz_mindlin, tangential=mindlin, rolling=cdt");
  EXPECT_EQ(law.cohesive(), findSubModel("normal", "jkr").cohesive);
  EXPECT_TRUE(law.cohesive());
  ASSERT_NO_THROW(law.init("hertz", "hertz_mindlin", "mindlin", "epsd2"));
  EXPECT_FALSE(law.cohesive());
  EXPECT_EQ(law.rolling, RollingKind::Epsd2);
}

TEST(ContactRegistry, OptionsListTheirValuesAndRefuseUnknownOnes) {
  // One table of the named options (load measures per limit, JKR variant), defaults among
  // the values; an unknown value names the option and the allowed values.
  for (const auto& o : contactOptions()) {
    EXPECT_NO_THROW(o.kindOf(o.defaultValue)) << o.key;
    EXPECT_NO_THROW(findSubModel(o.slot, *o.model ? o.model : "none")) << o.key << " names a known slot/model";
  }
  EXPECT_EQ(join(contactOption("rolling_load").keys(), "|"), "net|repulsive|pulloff_offset");
  EXPECT_EQ(join(contactOption("sliding_load").keys(), "|"), "net|repulsive|pulloff_offset");
  EXPECT_EQ(join(contactOption("jkr_variant").keys(), "|"), "hysteretic|edem");
  EXPECT_EQ(contactOption("rolling_load").kindOf("pulloff_offset"), static_cast<int>(LoadMeasure::PulloffOffset));
  try {
    contactOption("jkr_variant").kindOf("dmt");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "contact.jkr_variant: unknown 'dmt'; expected hysteretic|edem");
  }
  const ContactChoice hertz = ContactChoice::resolve("hertz", "none", "none", "cdt");
  EXPECT_FALSE(contactOption("jkr_variant").takenBy(hertz));
  EXPECT_FALSE(contactOption("sliding_load").takenBy(hertz));
  EXPECT_TRUE(contactOption("rolling_load").takenBy(hertz));
  ContactLaw law;
  law.init("jkr", "none", "mindlin", "none");
  EXPECT_THROW(law.setOptions("net", "repulsive", "jkr"), std::invalid_argument);
}
