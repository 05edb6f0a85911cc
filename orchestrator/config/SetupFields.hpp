#pragma once
// What the config factories (RunConfig, DemSetupFactory, FluidSetupFactory) share: the
// proto Vec3 of a YAML triple, and the largest integers a case may give.
#include <array>
#include <cstdint>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

inline constexpr int64_t kMaxThreads = 256;
inline constexpr int64_t kMaxCells = 4096;               // per grid axis
inline constexpr int64_t kMaxInt = int64_t{1} << 53;     // exact in a double

inline ::cfddem::v1::Vec3 toVec3(const std::array<double, 3>& a) {
  ::cfddem::v1::Vec3 v;
  v.set_x(a[0]);
  v.set_y(a[1]);
  v.set_z(a[2]);
  return v;
}

}  // namespace cfddem::orch
