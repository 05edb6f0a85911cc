#include "cfddem/models/EngineSupport.hpp"

#include <algorithm>

#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

const std::vector<EngineSupport>& engineSupport() {
  static const std::vector<EngineSupport> table = {
      // Every model of the registry; LIGGGHTS' cohesion models are not its own (its adhesion
      // is normal jkr).
      {"dem_service",
       {{"cohesion", {"none"}}},
       {{"cohesion", "dem_service's adhesion is normal jkr; LIGGGHTS' SJKR runs with services.dem.command: "
                     "[dem_liggghts]"}},
       {}},
      // LIGGGHTS 3.8 through dem_liggghts/src/InputScript.cpp (docs/physics.md §1 for both sides).
      {"dem_liggghts",
       {{"normal", {"hertz"}},
        {"damping", {"hertz_mindlin", "none"}},
        {"tangential", {"mindlin"}},
        {"rolling", {"none", "cdt", "epsd", "epsd2"}},
        {"rolling_adhesion", {"none"}},
        {"lubrication", {"none"}},
        {"cohesion", {"none", "sjkr", "sjkr2"}}},
       {{"normal", "for adhesion use normal hertz with dem.contact.cohesion sjkr|sjkr2, or run dem_service for jkr"},
        {"tangential", "LIGGGHTS' pair gran always has a tangential model: mindlin maps to tangential history"},
        {"rolling", "cdt_relative has no LIGGGHTS counterpart; LIGGGHTS' own cdt acts on the relative spin"},
        {"rolling_adhesion", "LIGGGHTS 3.8 has no adhesive rolling resistance"},
        {"lubrication", "LIGGGHTS 3.8's pair gran has no lubrication; run dem_service for it"}},
       {{"rolling_load", "LIGGGHTS' rolling cdt is mu_r k_n delta R* on the relative spin, not mu_r F_load R_i on "
                         "each body's spin (docs/physics.md §1)"},
        {"sliding_load", "LIGGGHTS' Coulomb cap is its own (mu_s times its normal force)"}}},
  };
  return table;
}

const EngineSupport* findEngine(const std::string& executable) {
  const std::string name = executable.substr(executable.find_last_of('/') + 1);
  for (const auto& e : engineSupport())
    if (name == e.engine) return &e;
  return nullptr;
}

std::string supportProblem(const EngineSupport& engine, const std::string& key, const std::string& value) {
  for (const auto& [k, values] : engine.implements) {
    if (k != key) continue;
    if (std::find(values.begin(), values.end(), value) != values.end()) return "";
    std::string hint;
    for (const auto& [hk, text] : engine.hints)
      if (hk == key) hint = "; " + text;
    return strformat("'%s' is not implemented by %s (it implements %s%s)", value.c_str(), engine.engine,
                     join(values, "|").c_str(), hint.c_str());
  }
  return "";
}

}  // namespace cfddem::dem
