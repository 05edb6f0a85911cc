#include "cfddem/models/drag/DragRegistry.hpp"

#include <stdexcept>

#include "cfddem/models/drag/Beetstra.hpp"
#include "cfddem/models/drag/DiFelice.hpp"
#include "cfddem/models/drag/Gidaspow.hpp"
#include "cfddem/models/drag/SchillerNaumann.hpp"
#include "cfddem/models/drag/Stokes.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::fluid::drag {

namespace {
constexpr Range kNonNegative = Range::nonNegative();
constexpr Range kPositive = Range::positive();
constexpr Range kOpenUnit = Range::open(0.0, 1.0);
}  // namespace

const std::vector<LawSpec>& registry() {
  static const std::vector<LawSpec> table = {
      {"stokes", &stokes, {}, "Stokes (1851), Trans. Camb. Phil. Soc. 9, 8"},
      {"schiller_naumann",
       &schillerNaumann,
       {{"coefficient", 0.15, kNonNegative, "1", "Schiller & Naumann (1933); docs/physics.md §2"},
        {"exponent", 0.687, kPositive, "1", "Schiller & Naumann (1933); docs/physics.md §2"}},
       "Schiller & Naumann (1933), Z. Ver. Dtsch. Ing. 77, 318; the study's eqs. 10-11"},
      {"gidaspow",
       &gidaspow,
       {{"switch", 0.8, kOpenUnit, "1", "Gidaspow (1994): Ergun below eps = 0.8, Wen & Yu above"},
        {"wen_yu_coefficient", 0.15, kNonNegative, "1", "Wen & Yu (1966), after Schiller & Naumann (1933)"},
        {"wen_yu_exponent", 0.687, kPositive, "1", "Wen & Yu (1966), after Schiller & Naumann (1933)"}},
       "Gidaspow (1994), Multiphase Flow and Fluidization; Ergun (1952); Wen & Yu (1966)"},
      {"di_felice", &diFelice, {}, "Di Felice (1994), Int. J. Multiphase Flow 20, 153"},
      {"beetstra", &beetstra, {}, "Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53, 489"},
  };
  return table;
}

std::string lawKeys() {
  std::vector<std::string> keys;
  for (const auto& l : registry()) keys.push_back(l.key);
  return join(keys, "|");
}

const LawSpec* findLaw(const std::string& key) {
  for (const auto& l : registry())
    if (l.key == key) return &l;
  return nullptr;
}

const LawSpec& lawByKey(const std::string& key) {
  if (const LawSpec* l = findLaw(key)) return *l;
  throw std::invalid_argument("fluid.drag.law: unknown '" + key + "'; expected " + lawKeys());
}

std::string parameterNames(const LawSpec& law) {
  if (law.parameters.empty()) return "none";
  std::vector<std::string> names;
  for (const auto& p : law.parameters) names.push_back(p.name);
  return join(names, ", ");
}

}  // namespace cfddem::fluid::drag
