#pragma once
// The fluid half of the config factory: the YAML `fluid` section read, validated and
// turned into a FluidSetup with every field set, defaults included (the fluid service keeps
// none). The drag law and its parameters are validated through the drag registry
// (fluid_service/src/drag/DragRegistry.hpp), the one table of laws.
#include "ConfigNode.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

/// Fills the fluid-only fields of `out` from the `fluid` node (domain, gravity, obstacles and
/// particle_diameter are shared with the DEM and filled by RunConfig). `particleDiameter`
/// is the default kernel bandwidth, `dtFluid` the default spin-up step of the one-way
/// frozen mode. Problems are reported through the node.
void readFluidSetup(ConfigNode& fluid, double particleDiameter, double dtFluid, ::cfddem::v1::FluidSetup& out);

}  // namespace cfddem::orch
