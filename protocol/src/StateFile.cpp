#include "cfddem/protocol/StateFile.hpp"

namespace cfddem::protocol {

void writeStateHeader(Hdf5File& f, const std::string& implementation, uint64_t nextWindow, const pb::Configure& setup) {
  f.setAttribute("/", "implementation", implementation);
  f.setAttribute("/", "window", static_cast<int64_t>(nextWindow));
  std::string bytes;
  setup.SerializeToString(&bytes);
  f.writeBytes("/setup", bytes);
}

pb::Configure readStateSetup(const Hdf5File& f, const std::string& file) {
  pb::Configure stored;
  if (!stored.ParseFromString(f.readBytes("/setup")))
    throw ServiceError(pb::ERROR_CODE_STATE_IO, file + ": unreadable /setup");
  return stored;
}

uint64_t readStateWindow(const Hdf5File& f) { return static_cast<uint64_t>(f.intAttribute("/", "window")); }

}  // namespace cfddem::protocol
