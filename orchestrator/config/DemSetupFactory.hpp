#pragma once
// The DEM half of the config factory: reads the `dem:` section and the DEM materials into
// the DemSetup message, setting every field (defaults included; the DEM keeps none).
// Contact models, their combinations and their parameters are validated through the DEM's
// registry (dem_service/models/ContactRegistry.hpp): the keys, defaults, ranges and "needs"
// come from there, not from a second list here. A parameter that none of the chosen
// sub-models takes is refused (naming the key, the chosen law and the models that take it),
// so a case never carries a number that silently does nothing.
#include <array>
#include <string>

#include "ConfigNode.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

namespace pb = ::cfddem::v1;

/// One material (materials.particle, .grain, .wall), ranges from the DEM registry.
void readDemMaterial(ConfigNode node, pb::Material& m, const std::string& fallbackName);

/// The `dem:` section: contact law and interaction parameters, insertion, neighbour list,
/// threads, drag integration, warnings. `lo`/`hi` are the domain (the insertion plane must
/// lie inside). Domain, obstacles, materials, gravity and seed come from the shared
/// sections (RunConfig). `engineExecutable`, the DEM command's executable: when it names an
/// engine of EngineSupport.hpp, what that engine does not implement is a problem too.
/// Problems go to the node's context.
void readDemSection(ConfigNode d, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                    const std::string& engineExecutable, pb::DemSetup& dem);

}  // namespace cfddem::orch
