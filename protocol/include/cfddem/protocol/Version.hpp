#pragma once
#include <cstdint>

namespace cfddem::protocol {

/// Wire protocol version (protocol/proto/cfddem/v1/cfddem.proto). A different major is refused.
inline constexpr uint32_t kMajor = 1;
inline constexpr uint32_t kMinor = 5;  // 1.1: setup scalars carry presence (proto3 optional); 1.2: dem contact.cohesion and cohesion_energy_density (dem_liggghts); 1.3: samples.stress_divergence, fluid particle_forces; 1.4: fluid pressure_guess_order; 1.5: configure_done.notes

}  // namespace cfddem::protocol
