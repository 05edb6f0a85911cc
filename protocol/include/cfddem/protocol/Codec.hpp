#pragma once
// Encoding and validating Envelopes. decode() is the single entry point for bytes from a
// peer: it never crashes on any input and throws ProtocolError(MALFORMED) with a reason.
#include <cstddef>
#include <string>

#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

std::string encode(const pb::Envelope& env);
/// Parses and validates; throws ProtocolError (MALFORMED or VERSION_MISMATCH).
pb::Envelope decode(const void* data, size_t size);
/// Structural checks on a parsed envelope (body present, array lengths consistent).
void validate(const pb::Envelope& env);
/// Name of the body, e.g. "advance_done"; "empty" if none.
std::string bodyName(const pb::Envelope& env);

}  // namespace cfddem::protocol
