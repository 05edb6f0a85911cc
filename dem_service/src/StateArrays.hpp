#pragma once
// Conversions between the DEM's in-memory arrays and the flat datasets of its state file.
#include <cstdint>
#include <cstring>
#include <vector>

#include "cfddem/models/ContactTypes.hpp"
#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem::state {

inline std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& a : v) out.insert(out.end(), {a.x, a.y, a.z});
  return out;
}
inline std::vector<Vec3> unflatten(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}
inline std::vector<double> flattenHistory(const std::vector<ContactHistory>& h) {
  std::vector<double> out(8 * h.size());
  if (!h.empty()) std::memcpy(out.data(), h.data(), out.size() * sizeof(double));
  return out;
}
inline std::vector<ContactHistory> unflattenHistory(const std::vector<double>& v) {
  std::vector<ContactHistory> out(v.size() / 8);
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), v.data(), v.size() * sizeof(double));
  return out;
}
inline std::vector<uint64_t> widen(const std::vector<uint32_t>& v) { return std::vector<uint64_t>(v.begin(), v.end()); }
inline std::vector<uint32_t> narrow(const std::vector<uint64_t>& v) {
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = static_cast<uint32_t>(v[i]);
  return out;
}

}  // namespace cfddem::dem::state
