#pragma once
// What the config factories (RunConfig, DemSetupFactory, FluidSetupFactory) share: the
// proto Vec3 of a YAML triple, and the largest integers a case may give.
#include <array>
#include <cstdint>
#include <string>

#include "ConfigNode.hpp"
#include "cfddem/protocol/Choices.hpp"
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

/// A setup choice by its spelling in the case (protocol/Choices.hpp): the proto enum's values
/// are the allowed ones; `fallback` when the key is absent (or unknown, which is a problem).
template <class E>
E readChoice(ConfigNode& node, const std::string& key, E fallback) {
  const auto* d = google::protobuf::GetEnumDescriptor<E>();
  const std::string v = node.choice(key, protocol::choiceSpelling(d, fallback), protocol::choiceSpellings(d));
  const int k = protocol::choiceValue(d, v);
  return k < 0 ? fallback : static_cast<E>(k);
}

}  // namespace cfddem::orch
