#pragma once
// Builders for envelopes and small helpers for the packed arrays.
#include <string>
#include <vector>

#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

/// Envelope stamped with this build's protocol version and the given sequence number.
pb::Envelope makeEnvelope(uint64_t sequence);
/// Reply to `request`: echoes its sequence in reply_to.
pb::Envelope makeReply(const pb::Envelope& request);
pb::Envelope makeError(const pb::Envelope* request, pb::ErrorCode code, const std::string& message);

void addScalar(pb::Diagnostics& d, const std::string& name, double value);
/// Value of a named scalar; `fallback` when absent.
double scalar(const pb::Diagnostics& d, const std::string& name, double fallback = 0.0);

const char* serviceKindName(pb::ServiceKind kind);

/// Declares one dataset of a snapshot file for the XDMF descriptor: HDF5 path, shape, type
/// (float64 | int64 | uint64 | int32), centring (Node | Cell) and attribute name.
void addDataset(pb::SnapshotDone& done, const std::string& file, const std::string& path,
                const std::vector<uint64_t>& shape, const std::string& type, const std::string& attribute,
                const std::string& center = "Node");

}  // namespace cfddem::protocol
