#include "cfddem/protocol/Messages.hpp"

#include "cfddem/protocol/Version.hpp"

namespace cfddem::protocol {

pb::Envelope makeEnvelope(uint64_t sequence) {
  pb::Envelope env;
  env.mutable_version()->set_major(kMajor);
  env.mutable_version()->set_minor(kMinor);
  env.set_sequence(sequence);
  return env;
}

pb::Envelope makeReply(const pb::Envelope& request) {
  pb::Envelope env = makeEnvelope(0);
  env.set_reply_to(request.sequence());
  return env;
}

pb::Envelope makeError(const pb::Envelope* request, pb::ErrorCode code, const std::string& message) {
  pb::Envelope env = request ? makeReply(*request) : makeEnvelope(0);
  env.mutable_error()->set_code(code);
  env.mutable_error()->set_message(message);
  return env;
}

void addScalar(pb::Diagnostics& d, const std::string& name, double value) {
  auto* s = d.add_scalars();
  s->set_name(name);
  s->set_value(value);
}

double scalar(const pb::Diagnostics& d, const std::string& name, double fallback) {
  for (const auto& s : d.scalars())
    if (s.name() == name) return s.value();
  return fallback;
}

const char* serviceKindName(pb::ServiceKind kind) {
  switch (kind) {
    case pb::SERVICE_KIND_FLUID: return "fluid";
    case pb::SERVICE_KIND_DEM: return "dem";
    default: return "unknown";
  }
}

void addDataset(pb::SnapshotDone& done, const std::string& file, const std::string& path,
                const std::vector<uint64_t>& shape, const std::string& type, const std::string& attribute,
                const std::string& center) {
  auto* d = done.add_datasets();
  d->set_file(file);
  d->set_path(path);
  for (uint64_t x : shape) d->add_shape(x);
  d->set_type(type);
  d->set_center(center);
  d->set_attribute(attribute);
}

}  // namespace cfddem::protocol
