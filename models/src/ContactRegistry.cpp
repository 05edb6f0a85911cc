#include "cfddem/models/ContactRegistry.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Each parameter once; the rows that take it point here, so its default, range and unit
// cannot differ between models.
const ParamSpec kRestitution{"restitution", ParamScope::Interaction, true, 1.0, Range{0.0, 1.0, true, false}, "1",
                             "coefficient of restitution e, gives beta = ln e / sqrt(ln^2 e + pi^2) (docs/physics.md §1)"};
const ParamSpec kSlidingFriction{"sliding_friction", ParamScope::Interaction, true, 0.0, Range{0.0, kInf, false, false}, "1",
                                 "sliding friction coefficient mu_s (docs/physics.md §1)"};
const ParamSpec kRollingFriction{"rolling_friction", ParamScope::Interaction, true, 0.0, Range{0.0, kInf, false, false}, "1",
                                 "rolling friction coefficient mu_r (docs/physics.md §1)"};
const ParamSpec kSurfaceEnergy{"surface_energy", ParamScope::Interaction, false, 0.0, Range{0.0, kInf, false, false}, "J/m^2",
                               "surface energy gamma of the pair, the study's eq. 6 (docs/physics.md §1)"};
const ParamSpec kRollingDamping{"rolling_damping", ParamScope::Interaction, false, 0.3, Range{0.0, kInf, false, false}, "1",
                                "viscous damping ratio eta_r of the epsd rolling damper (Ai et al. 2011)"};
const ParamSpec kCriticalRollingDisplacement{
    "critical_rolling_displacement", ParamScope::Contact, true, 1.0e-9, Range{0.0, kInf, true, false}, "m",
    "xi_crit, the rolling displacement at which an adhesive contact yields (0.2-3 nm measured, Heim et al. 1999)"};
const ParamSpec kLubricationMinGap{"lubrication_min_gap", ParamScope::Contact, true, 1.0e-9, Range{0.0, kInf, true, false},
                                   "m", "h_min, the surface roughness at which the film force is regularised"};
const ParamSpec kLubricationMaxGap{"lubrication_max_gap", ParamScope::Contact, true, 1.0e-7, Range{0.0, kInf, true, false},
                                   "m", "h_max, the gap beyond which the film force is the unresolved drag's, not added"};
const ParamSpec kRestThreshold{"rolling_rest_threshold", ParamScope::Contact, false, 0.0, Range{0.0, kInf, false, false},
                               "rad/s", "|w| below which a body under cdt rolling resistance is brought to rest"};

}  // namespace

int historyCapacity(const std::string& slot) {
  if (slot == "normal") return 1;      // ContactHistory::sqrtRadius
  if (slot == "tangential") return 3;  // ContactHistory::tangential
  if (slot == "rolling") return 3;     // ContactHistory::rolling
  return 0;
}

bool SubModelInfo::takes(const std::string& parameter) const {
  for (const ParamSpec* p : parameters)
    if (parameter == p->key) return true;
  return false;
}

const std::vector<SubModelInfo>& subModelRegistry() {
  static const std::vector<SubModelInfo> table = {
      // slot, key, kind, cohesive, beyondContact, historySize, needs, parameters, reference
      {"normal", "none", static_cast<int>(NormalKind::None), false, false, 0, "", {}, "no normal force"},
      {"normal", "hertz", static_cast<int>(NormalKind::Hertz), false, false, 0, "", {},
       "F = 4/3 E* sqrt(R*) delta^3/2 (docs/physics.md §1)"},
      {"normal", "jkr", static_cast<int>(NormalKind::Jkr), true, true, 1, "", {&kSurfaceEnergy},
       "JKR, the study's eq. 6; jkr_variant hysteretic (breaks at the instability) or edem (attracts from delta_c) (docs/physics.md §1)"},
      {"damping", "none", static_cast<int>(DampingKind::None), false, false, 0, "", {}, "no damping"},
      {"damping", "hertz_mindlin", static_cast<int>(DampingKind::HertzMindlin), false, false, 0, "normal",
       {&kRestitution}, "-2 sqrt(5/6) beta sqrt(S_n m*) v_n, S_n = 2 E* a (docs/physics.md §1)"},
      {"tangential", "none", static_cast<int>(TangentialKind::None), false, false, 0, "", {}, "no tangential force"},
      {"tangential", "mindlin", static_cast<int>(TangentialKind::Mindlin), false, false, 3, "normal",
       {&kSlidingFriction},
       "Mindlin no-slip spring S_t = 8 G* sqrt(R* delta+), damped, Coulomb cap mu_s F_load, F_load per sliding_load (docs/physics.md §1)"},
      {"rolling", "none", static_cast<int>(RollingKind::None), false, false, 0, "", {}, "no rolling resistance"},
      {"rolling", "cdt", static_cast<int>(RollingKind::Cdt), false, false, 0, "normal",
       {&kRollingFriction, &kRestThreshold},
       "per-body directional constant torque -mu_r F_load R_i w_i/|w_i|, F_load per rolling_load (the study's eq. 16, EDEM)"},
      {"rolling", "cdt_relative", static_cast<int>(RollingKind::CdtRelative), false, false, 0, "normal",
       {&kRollingFriction}, "constant torque on the relative rolling spin with R* (docs/physics.md §1)"},
      {"rolling", "epsd", static_cast<int>(RollingKind::Epsd), false, false, 3, "normal",
       {&kRollingFriction, &kRollingDamping},
       "elastic-plastic spring-dashpot, k_r = 2.25 k_n mu_r^2 R*^2 (Ai et al. 2011)"},
      {"rolling", "epsd2", static_cast<int>(RollingKind::Epsd2), false, false, 3, "tangential", {&kRollingFriction},
       "LIGGGHTS epsd2, k_r = k_t R*^2, no damper"},
      {"rolling_adhesion", "none", static_cast<int>(RollingAdhesionKind::None), false, false, 0, "", {},
       "no adhesive rolling resistance"},
      {"rolling_adhesion", "dominik_tielens", static_cast<int>(RollingAdhesionKind::DominikTielens), false, false, 0,
       "rolling", {&kCriticalRollingDisplacement},
       "the rolling resistance of the adhesive contact itself, M = 6 pi gamma R* xi_crit = 2 F_pulloff xi_crit, added "
       "to the rolling limit (Dominik & Tielens 1995; Marshall 2009; docs/physics.md §1)"},
      {"lubrication", "none", static_cast<int>(LubricationKind::None), false, false, 0, "", {},
       "no lubrication: the approach before contact feels the unresolved drag only"},
      {"lubrication", "reynolds", static_cast<int>(LubricationKind::Reynolds), false, false, 0, "",
       {&kLubricationMinGap, &kLubricationMaxGap},
       "squeeze film F = -6 pi mu R*^2 v_n / max(h, h_min) for 0 < h <= h_max (Brenner 1961, leading order), "
       "integrated as the exact relaxation of the normal relative velocity over a step (docs/physics.md §1)"},
  };
  return table;
}

const std::vector<const ParamSpec*>& contactParameters() {
  static const std::vector<const ParamSpec*> all = [] {
    std::vector<const ParamSpec*> out;
    for (const auto& m : subModelRegistry())
      for (const ParamSpec* p : m.parameters) {
        bool seen = false;
        for (const ParamSpec* q : out) seen = seen || q == p;
        if (!seen) out.push_back(p);
      }
    return out;
  }();
  return all;
}

std::vector<std::string> subModelKeys(const std::string& slot) {
  std::vector<std::string> keys;
  for (const auto& m : subModelRegistry())
    if (slot == m.slot) keys.push_back(m.key);
  return keys;
}

const SubModelInfo& findSubModel(const std::string& slot, const std::string& key) {
  for (const auto& m : subModelRegistry())
    if (slot == m.slot && key == m.key) return m;
  const auto known = subModelKeys(slot);
  if (known.empty())
    throw std::invalid_argument("contact: unknown slot '" + slot + "'; expected " + join(contactSlots(), "|"));
  throw std::invalid_argument("contact." + slot + ": unknown model '" + key + "'; expected " + join(known, "|"));
}

ContactChoice ContactChoice::resolve(const std::string& normal, const std::string& damping,
                                     const std::string& tangential, const std::string& rolling,
                                     const std::string& rollingAdhesion, const std::string& lubrication) {
  ContactChoice c;
  const std::string* keys[kContactSlots] = {&normal, &damping, &tangential, &rolling, &rollingAdhesion, &lubrication};
  for (size_t s = 0; s < kContactSlots; ++s) c.rows[s] = &findSubModel(contactSlots()[s], *keys[s]);
  return c;
}

bool ContactChoice::takes(const std::string& parameter) const {
  for (const auto* m : rows)
    if (m->takes(parameter)) return true;
  return false;
}

std::string ContactChoice::describe() const {
  std::string s;
  for (size_t k = 0; k < kContactSlots; ++k) {
    const SubModelInfo* m = rows[k];
    if (k >= 4 && std::string(m->key) == "none") continue;  // the later slots only when chosen
    s += (s.empty() ? "" : ", ") + std::string(m->slot) + "=" + m->key;
  }
  return s;
}

std::vector<ContactProblem> combinationProblems(const ContactChoice& c) {
  std::vector<ContactProblem> problems;
  for (const auto* m : c.rows) {
    const std::string needs = m->needs;
    if (!needs.empty()) {
      const SubModelInfo* other = nullptr;
      for (const auto* o : c.rows)
        if (needs == o->slot) other = o;
      if (other == nullptr)
        problems.push_back({m->slot, strformat("'%s' needs the unknown slot '%s'", m->key, needs.c_str())});
      else if (std::string(other->key) == "none")
        problems.push_back({m->slot, strformat("'%s' needs a %s model, but contact.%s is 'none'", m->key,
                                               needs.c_str(), needs.c_str())});
    }
    // The adhesive rolling resistance is the adhesive contact's: it takes the normal model's
    // pull-off force.
    if (std::string(m->slot) == "rolling_adhesion" && std::string(m->key) != "none" && !c.rows[0]->cohesive)
      problems.push_back({m->slot, strformat("'%s' needs a cohesive normal model (its pull-off force): normal jkr, "
                                             "not '%s'", m->key, c.rows[0]->key)});
    if (m->historySize > historyCapacity(m->slot))
      problems.push_back({m->slot, strformat("'%s' keeps %d doubles of contact history, the %s slot holds %d", m->key,
                                             m->historySize, m->slot, historyCapacity(m->slot))});
  }
  return problems;
}

// The load measures: one list, shared by the rolling and the sliding limit (docs/physics.md §1).
const std::vector<OptionValue>& loadMeasures() {
  static const std::vector<OptionValue> values = {
      {"net", static_cast<int>(LoadMeasure::Net),
       "|F_n|, the contact's total normal force (elastic JKR + damping); EDEM's standard rolling friction"},
      {"repulsive", static_cast<int>(LoadMeasure::Repulsive),
       "the elastic repulsive part 4 E* a^3 / (3 R*) (Hertz: the Hertz force); EDEM's JKR sliding friction, "
       "LIGGGHTS' cdt k_n delta_n"},
      {"pulloff_offset", static_cast<int>(LoadMeasure::PulloffOffset),
       "F_crit = |F_JKR + 2 F_pulloff| (Thornton; LAMMPS' granular JKR)"},
  };
  return values;
}

std::vector<std::string> OptionSpec::keys() const {
  std::vector<std::string> out;
  for (const auto& v : values) out.push_back(v.key);
  return out;
}

int OptionSpec::kindOf(const std::string& value) const {
  for (const auto& v : values)
    if (value == v.key) return v.kind;
  throw std::invalid_argument("contact." + std::string(key) + ": unknown '" + value + "'; expected " +
                              join(keys(), "|"));
}

bool OptionSpec::takenBy(const ContactChoice& c) const {
  for (const auto* m : c.rows)
    if (m != nullptr && std::string(slot) == m->slot)
      return std::string(model).empty() ? std::string(m->key) != "none" : std::string(model) == m->key;
  return false;
}

const std::vector<OptionSpec>& contactOptions() {
  // Defaults: the study software's (EDEM's) choices, since the default law is the study's.
  static const std::vector<OptionSpec> table = {
      {"rolling_load", "net", "rolling", "", loadMeasures(),
       "the load F_load of the rolling limit mu_r F_load (cdt, cdt_relative; epsd/epsd2 cap mu_r R* F_load)"},
      {"sliding_load", "repulsive", "tangential", "", loadMeasures(),
       "the load F_load of the Coulomb cap |F_t| <= mu_s F_load (mindlin)"},
      {"jkr_variant", "edem", "normal", "jkr",
       {{"hysteretic", static_cast<int>(JkrVariant::Hysteretic),
         "forms on touching (delta >= 0), holds in tension down to delta_min = -3 a_t^2/R*, where it breaks"},
        {"edem", static_cast<int>(JkrVariant::Edem),
         "EDEM 2020: the stable branch a(delta) both ways, force from the gap delta_c = a_c^2/R* - sqrt(4 pi gamma "
         "a_c/E*), zero beyond it"}},
       "the JKR force-overlap law (docs/physics.md §1, \"JKR as EDEM applies it\")"},
      {"cohesion", "none", "normal", "hertz",
       {{"none", static_cast<int>(CohesionKind::None), "no cohesion beside the normal model"},
        {"sjkr", static_cast<int>(CohesionKind::Sjkr),
         "LIGGGHTS' SJKR: F = k A, A the contact area, k = cohesion_energy_density (J/m^3)"},
        {"sjkr2", static_cast<int>(CohesionKind::Sjkr2), "LIGGGHTS' SJKR2, its second simplified JKR"}},
       "cohesion added to normal hertz (LIGGGHTS' models, dem_liggghts)"},
  };
  return table;
}

const OptionSpec& contactOption(const std::string& key) {
  for (const auto& o : contactOptions())
    if (key == o.key) return o;
  throw std::invalid_argument("unknown contact option '" + key + "'");
}

const std::vector<ParamSpec>& materialParameters() {
  static const std::vector<ParamSpec> table = {
      {"density", ParamScope::Interaction, true, 0.0, Range{0.0, kInf, true, false}, "kg/m^3", "material density"},
      {"shear_modulus", ParamScope::Interaction, true, 0.0, Range{0.0, kInf, true, false}, "Pa", "shear modulus G"},
      {"poisson_ratio", ParamScope::Interaction, true, 0.0, Range{-1.0, 0.5, true, true}, "1",
       "Poisson ratio nu; E = 2 G (1 + nu) (docs/physics.md §1)"},
  };
  return table;
}

const ParamSpec& materialParameter(const std::string& key) {
  for (const auto& p : materialParameters())
    if (key == p.key) return p;
  throw std::invalid_argument("unknown material parameter '" + key + "'");
}

std::string rangeProblem(const ParamSpec& spec, double value, const std::string& path) {
  if (spec.contains(value)) return "";
  return path + ": " + formatDouble(value) + " is out of range; expected " + spec.range.describe() +
         (std::string(spec.unit) == "1" ? "" : std::string(" ") + spec.unit);
}

}  // namespace cfddem::dem
