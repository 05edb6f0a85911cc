#pragma once
// Which particles are deposited: the one definition of the data schema (protocol/SCHEMA.md),
// used by the DEM's counters and by the deposit analysis alike (docs/physics.md §6): a particle is
// deposited when it touches a grain, or is connected to one through particle-particle
// contacts. Wall planes (dem.walls_z) do not make a particle deposited. A pure function
// over the contact graph.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace cfddem::protocol::schema {

/// Flags for `n` particles: breadth-first search over `ppContacts` (pairs of particle
/// indices) from the particles in `onGrain` (indices of particles with a live grain
/// contact, duplicates allowed). Throws std::invalid_argument for an index >= n.
std::vector<char> depositedFlags(size_t n, const std::vector<std::pair<uint32_t, uint32_t>>& ppContacts,
                                 const std::vector<uint32_t>& onGrain);

}  // namespace cfddem::protocol::schema
