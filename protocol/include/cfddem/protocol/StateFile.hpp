#pragma once
// The head every service's state file (checkpoint or final) shares: its implementation,
// the next window, and the Configure message it was set up with, so that a restore goes
// through the same configure path as a fresh start.
#include <cstdint>
#include <string>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

void writeStateHeader(Hdf5File& f, const std::string& implementation, uint64_t nextWindow, const pb::Configure& setup);
/// The stored Configure; throws ServiceError(STATE_IO) naming `file` when it does not parse.
pb::Configure readStateSetup(const Hdf5File& f, const std::string& file);
uint64_t readStateWindow(const Hdf5File& f);

}  // namespace cfddem::protocol
