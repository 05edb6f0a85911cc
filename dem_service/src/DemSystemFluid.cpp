// DemSystem: the fluid data of a coupling window (drag coefficient, fluid velocity and
// model A's force per particle, FluidForces.hpp) and the window's drag integral.
#include <algorithm>

#include "cfddem/dem/DemSystem.hpp"

namespace cfddem::dem {

// ------------------------------------------------------------------ fluid data

void DemSystem::setFluid(const std::vector<std::pair<uint64_t, FluidAction>>& samples) {
  std::fill(parts_.beta.begin(), parts_.beta.end(), 0.0);
  std::fill(parts_.uf.begin(), parts_.uf.end(), Vec3{});
  std::fill(parts_.fp.begin(), parts_.fp.end(), Vec3{});
  if (!fluidForces_ || samples.empty()) return;
  uint64_t maxId = 0;
  for (auto id : parts_.id) maxId = std::max(maxId, id);
  std::vector<int64_t> index(maxId + 1, -1);
  for (size_t i = 0; i < parts_.id.size(); ++i) index[parts_.id[i]] = static_cast<int64_t>(i);
  for (const auto& [id, a] : samples) {
    if (id > maxId || index[id] < 0) continue;  // left the domain meanwhile
    const size_t i = static_cast<size_t>(index[id]);
    parts_.beta[i] = a.beta;
    parts_.uf[i] = a.u;
    parts_.fp[i] = a.force;
  }
}

void DemSystem::setUniformFluid(double beta, const Vec3& u, const Vec3& gradP) {
  std::fill(parts_.beta.begin(), parts_.beta.end(), beta);
  std::fill(parts_.uf.begin(), parts_.uf.end(), u);
  std::fill(parts_.fp.begin(), parts_.fp.end(), (-volume_) * gradP);
}

void DemSystem::resetDragAccumulators() {
  std::fill(parts_.dragImpulse.begin(), parts_.dragImpulse.end(), Vec3{});
}

}  // namespace cfddem::dem
