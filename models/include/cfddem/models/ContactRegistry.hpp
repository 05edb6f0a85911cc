#pragma once
// The registry of contact sub-models: the ONE table of model keys per slot (normal,
// damping, tangential, rolling; each with a real `none`), what each model is (cohesive,
// acting beyond contact, per-contact history it keeps), the slot it needs, the parameters
// it takes (key, default, range, unit) and the equation it implements (style.md lessons
// 3-4, after LAMMPS granular). Both the DEM's ContactLaw and the config factory
// (orchestrator/config/DemSetupFactory) read it: no second list of keys anywhere.
//
// Adding a model: its formula in contact/<Slot><Name>.hpp, one row in ContactRegistry.cpp
// (with its enum value below) and its case in ContactLaw::evaluate.
#include <string>
#include <vector>

#include "cfddem/models/Range.hpp"

namespace cfddem::dem {

enum class NormalKind { None, Hertz, Jkr };
enum class DampingKind { None, HertzMindlin };
enum class TangentialKind { None, Mindlin };
enum class RollingKind { None, Cdt, CdtRelative, Epsd, Epsd2 };
enum class RollingAdhesionKind { None, DominikTielens };
enum class LubricationKind { None, Reynolds };
/// The load that multiplies mu_r (rolling limit) or mu_s (Coulomb cap): docs/physics.md §1,
/// "Load measure in the friction and rolling limits".
enum class LoadMeasure { Net, Repulsive, PulloffOffset };
/// The JKR force-overlap law: hysteretic (forms on touching, breaks at the instability) or
/// as EDEM applies it (one curve both ways, attraction from the gap delta_c).
enum class JkrVariant { Hysteretic, Edem };
/// Cohesion added to the normal model: LIGGGHTS' SJKR models (dem_liggghts); none elsewhere.
enum class CohesionKind { None, Sjkr, Sjkr2 };

/// The slots of a contact law, in the order they compose: the contact's own four, the
/// adhesive rolling resistance added to the rolling limit, and the lubrication of the fluid
/// film before contact.
inline constexpr size_t kContactSlots = 6;
inline const std::vector<std::string>& contactSlots() {
  static const std::vector<std::string> slots = {"normal",  "damping",          "tangential",
                                                 "rolling", "rolling_adhesion", "lubrication"};
  return slots;
}

/// Doubles of ContactHistory a sub-model of this slot may keep (ContactTypes.hpp).
int historyCapacity(const std::string& slot);

/// Where a parameter is given: per material pair (dem.particle_particle, dem.particle_grain,
/// dem.particle_wall) or once for the contact law (dem.contact).
enum class ParamScope { Interaction, Contact };

/// A parameter a sub-model takes. `required`: no default, a case that chooses a model
/// taking it must give it.
struct ParamSpec {
  const char* key;
  ParamScope scope;
  bool required;
  double defaultValue;  // the default; for a required parameter, the (neutral) value the
                        // factory writes when no chosen model takes it
  Range range;          // the accepted values
  const char* unit;     // "1" for a dimensionless parameter
  const char* meaning;
  bool contains(double v) const { return range.contains(v); }
};

/// One row of the registry.
struct SubModelInfo {
  const char* slot;
  const char* key;
  int kind;                                  // the enum value of its slot
  bool cohesive;                             // produces tension (a pull-off force)
  bool beyondContact;                        // acts at negative overlap: the pair reach includes the break overlap
  int historySize;                           // doubles of per-contact state it keeps in its slot's field
  const char* needs;                         // slot that must not be 'none', or ""
  std::vector<const ParamSpec*> parameters;  // the parameters it takes
  const char* reference;                     // the equation it implements
  bool takes(const std::string& parameter) const;
};

/// The table, slot by slot in contactSlots() order.
const std::vector<SubModelInfo>& subModelRegistry();
/// Every parameter any sub-model takes, once each (each a single ParamSpec shared by the
/// rows that take it).
const std::vector<const ParamSpec*>& contactParameters();
/// The keys of one slot, in table order ("none" first).
std::vector<std::string> subModelKeys(const std::string& slot);
/// Looks up slot/key; throws std::invalid_argument listing the known keys.
const SubModelInfo& findSubModel(const std::string& slot, const std::string& key);

/// The chosen sub-models of a law, one per slot in contactSlots() order.
struct ContactChoice {
  const SubModelInfo* rows[kContactSlots] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  const SubModelInfo& normal() const { return *rows[0]; }
  /// Resolves the keys; throws std::invalid_argument for an unknown one.
  static ContactChoice resolve(const std::string& normal, const std::string& damping, const std::string& tangential,
                               const std::string& rolling, const std::string& rollingAdhesion = "none",
                               const std::string& lubrication = "none");
  /// Does any chosen sub-model take this parameter?
  bool takes(const std::string& parameter) const;
  /// "normal=jkr, damping=hertz_mindlin, tangential=mindlin, rolling=cdt" and the later slots
  /// where they are not none.
  std::string describe() const;
};

/// A combination problem: the slot it concerns and the message.
struct ContactProblem {
  std::string slot;
  std::string message;
};
/// Combination check: every sub-model that needs another slot gets a model there; every
/// history fits its slot's capacity. Empty when the law works.
std::vector<ContactProblem> combinationProblems(const ContactChoice& c);

// ---------------------------------------------------------------- contact options
/// One allowed value of a named contact option (dem.contact.<option>).
struct OptionValue {
  const char* key;
  int kind;             // the enum value (LoadMeasure, JkrVariant)
  const char* meaning;  // what it computes and who uses it
};

/// A named choice of the contact law that is not a slot: the load measures of the rolling
/// and sliding limits, the JKR variant. Taken when the law's `slot` holds `model` (or, with
/// model "", any model but none).
struct OptionSpec {
  const char* key;
  const char* defaultValue;
  const char* slot;
  const char* model;
  std::vector<OptionValue> values;
  const char* meaning;
  std::vector<std::string> keys() const;
  /// The enum value of `value`; throws std::invalid_argument "contact.<key>: unknown 'v';
  /// expected a|b|c".
  int kindOf(const std::string& value) const;
  bool takenBy(const ContactChoice& c) const;
};

/// The table of contact options (rolling_load, sliding_load, jkr_variant).
const std::vector<OptionSpec>& contactOptions();
/// One option by key; throws std::invalid_argument.
const OptionSpec& contactOption(const std::string& key);

// ---------------------------------------------------------------- materials
/// The parameters of a material (dem materials.particle, .grain, .wall). The ranges are
/// what the DEM can work with (E = 2 G (1 + nu) > 0, E* finite needs nu in (-1, 0.5)).
const std::vector<ParamSpec>& materialParameters();
/// The spec of one material parameter by key; throws std::invalid_argument.
const ParamSpec& materialParameter(const std::string& key);

/// "path: value is out of range; expected RANGE" or "" when `value` lies in the spec's range.
std::string rangeProblem(const ParamSpec& spec, double value, const std::string& path);

}  // namespace cfddem::dem
