#pragma once
#include <cstdint>

namespace cfddem::protocol {

/// Wire protocol version (protocol/proto/cfddem/v1/cfddem.proto). A different major is refused.
inline constexpr uint32_t kMajor = 2;
inline constexpr uint32_t kMinor = 0;  // 2.0: enums for the setup choices; no per-window dt / substeps; configure_done.notes

}  // namespace cfddem::protocol
