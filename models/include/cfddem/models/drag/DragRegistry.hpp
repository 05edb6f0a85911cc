#pragma once
// The drag-law registry (docs/physics.md §2): the one table of the laws a case may choose,
// the parameters each takes (name, default, range, unit, citation) and its reference.
// The orchestrator's config factory validates a case through it and sends the parameters
// by name in the row's order; the fluid service maps them back through it.
#include <string>
#include <vector>

#include "cfddem/models/Range.hpp"
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

struct Parameter {
  std::string name;      // config key under fluid.drag and NamedParameter.name
  double defaultValue;   // the published value
  Range range;
  std::string unit;      // "1" for dimensionless
  std::string citation;  // where the default comes from
};

struct LawSpec {
  std::string key;                   // fluid.drag.law
  Law function;
  std::vector<Parameter> parameters;  // in this order in DragSetup.parameters and Params::k
  std::string reference;
};

/// Every law, in a fixed order.
const std::vector<LawSpec>& registry();
/// The keys joined by '|', e.g. "stokes|schiller_naumann|...".
std::string lawKeys();
/// The row for `key`, nullptr when unknown.
const LawSpec* findLaw(const std::string& key);
/// The row for `key`; throws std::invalid_argument listing the keys when unknown.
const LawSpec& lawByKey(const std::string& key);
/// The parameter names of a row joined by ", " ("none" when it takes none).
std::string parameterNames(const LawSpec& law);

}  // namespace cfddem::fluid::drag
