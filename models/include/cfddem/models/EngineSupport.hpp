#pragma once
// Which entries of the contact registry each DEM engine implements: the one place that says
// so. dem_service refuses the rest at configure, dem_liggghts likewise (and maps what it
// implements to LIGGGHTS' input), and the config factory refuses them at `check` when the
// case's DEM command names one of these engines.
#include <string>
#include <utility>
#include <vector>

namespace cfddem::dem {

struct EngineSupport {
  const char* engine;  // the executable's name, as in services.dem.command
  /// Per slot or option of dem.contact (normal, damping, tangential, rolling, cohesion, ...):
  /// the registry keys / values the engine implements; a key not listed takes every value.
  std::vector<std::pair<std::string, std::vector<std::string>>> implements;
  /// What to do instead, said with a refusal of that slot or option.
  std::vector<std::pair<std::string, std::string>> hints;
  /// Options the engine computes its own way, whatever their value (said at configure).
  std::vector<std::pair<std::string, std::string>> ownWay;
};

/// The engines, dem_service first.
const std::vector<EngineSupport>& engineSupport();
/// The engine named `executable` (a path's last component counts), or nullptr.
const EngineSupport* findEngine(const std::string& executable);
/// "" when `engine` implements dem.contact.<key> = value, else what is wrong, for the key's
/// path to prefix: "'jkr' is not implemented by dem_liggghts (it implements hertz; HINT)".
std::string supportProblem(const EngineSupport& engine, const std::string& key, const std::string& value);

}  // namespace cfddem::dem
