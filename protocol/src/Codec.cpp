#include "cfddem/protocol/Codec.hpp"

#include <google/protobuf/stubs/logging.h>

#include <limits>
#include <mutex>

#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Version.hpp"

namespace cfddem::protocol {
namespace {

void routeProtobufLogs() {
  static std::once_flag once;
  std::call_once(once, [] {
    google::protobuf::SetLogHandler([](google::protobuf::LogLevel, const char*, int, const std::string& msg) {
      log::debug("protobuf: " + msg);
    });
  });
}

void checkLength(size_t got, size_t want, const char* what, const char* field) {
  if (got != want)
    throw ProtocolError(pb::ERROR_CODE_MALFORMED,
                        strformat("%s.%s has %zu entries, expected %zu", what, field, got, want));
}

void checkOptionalLength(size_t got, size_t want, const char* what, const char* field) {
  if (got != 0) checkLength(got, want, what, field);
}

void validateStates(const pb::ParticleStates& s) {
  const size_t n = static_cast<size_t>(s.id_size());
  checkLength(s.position_size(), 3 * n, "particles", "position");
  checkLength(s.velocity_size(), 3 * n, "particles", "velocity");
  checkLength(s.radius_size(), n, "particles", "radius");
  checkOptionalLength(s.mean_drag_size(), 3 * n, "particles", "mean_drag");
}

void validateSamples(const pb::FluidSamples& s) {
  const size_t n = static_cast<size_t>(s.id_size());
  checkLength(s.velocity_size(), 3 * n, "samples", "velocity");
  checkLength(s.pressure_gradient_size(), 3 * n, "samples", "pressure_gradient");
  checkLength(s.void_fraction_size(), n, "samples", "void_fraction");
  checkLength(s.drag_coefficient_size(), n, "samples", "drag_coefficient");
  checkOptionalLength(s.stress_divergence_size(), 3 * n, "samples", "stress_divergence");
}

void validateObstacles(const pb::Obstacles& o) {
  checkLength(o.centre_size(), 3 * static_cast<size_t>(o.radius_size()), "obstacles", "centre");
}

void validateDomain(const pb::Domain& d) {
  checkOptionalLength(d.fluid_boundary_size(), 6, "domain", "fluid_boundary");
  checkOptionalLength(d.particle_boundary_size(), 6, "domain", "particle_boundary");
}

}  // namespace

std::string encode(const pb::Envelope& env) {
  std::string out;
  if (!env.SerializeToString(&out))
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot serialise envelope (" + bodyName(env) + ")");
  return out;
}

pb::Envelope decode(const void* data, size_t size) {
  routeProtobufLogs();
  pb::Envelope env;
  if (size > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw ProtocolError(pb::ERROR_CODE_MALFORMED, strformat("message of %zu bytes is too large", size));
  if (!env.ParseFromArray(data, static_cast<int>(size)))
    throw ProtocolError(pb::ERROR_CODE_MALFORMED,
                        strformat("%zu bytes that do not parse as a cfddem.v1.Envelope", size));
  validate(env);
  return env;
}

void validate(const pb::Envelope& env) {
  if (!env.has_version())
    throw ProtocolError(pb::ERROR_CODE_MALFORMED, "envelope without a protocol version");
  if (env.version().major() != kMajor)
    throw ProtocolError(pb::ERROR_CODE_VERSION_MISMATCH,
                        strformat("protocol major version mismatch: this side speaks %u.%u, the peer %u.%u", kMajor,
                                  kMinor, env.version().major(), env.version().minor()));
  switch (env.body_case()) {
    case pb::Envelope::BODY_NOT_SET:
      throw ProtocolError(pb::ERROR_CODE_MALFORMED, "envelope without a body");
    case pb::Envelope::kAdvance:
      validateSamples(env.advance().samples());
      validateStates(env.advance().particles());
      break;
    case pb::Envelope::kAdvanceDone:
      validateSamples(env.advance_done().samples());
      validateStates(env.advance_done().particles());
      break;
    case pb::Envelope::kConfigure: {
      const auto& c = env.configure();
      if (c.has_fluid()) {
        validateObstacles(c.fluid().obstacles());
        validateDomain(c.fluid().domain());
      }
      if (c.has_dem()) {
        validateObstacles(c.dem().obstacles());
        validateDomain(c.dem().domain());
      }
      break;
    }
    default:
      break;
  }
}

std::string bodyName(const pb::Envelope& env) {
  const auto* field = pb::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(env.body_case()));
  return field ? field->name() : "empty";
}

const char* errorCodeName(pb::ErrorCode code) {
  switch (code) {
    case pb::ERROR_CODE_MALFORMED: return "malformed";
    case pb::ERROR_CODE_UNEXPECTED: return "unexpected";
    case pb::ERROR_CODE_OUT_OF_ORDER: return "out-of-order";
    case pb::ERROR_CODE_VERSION_MISMATCH: return "version-mismatch";
    case pb::ERROR_CODE_INVALID_ARGUMENT: return "invalid-argument";
    case pb::ERROR_CODE_STATE_IO: return "state-io";
    case pb::ERROR_CODE_PHYSICS: return "physics";
    case pb::ERROR_CODE_INTERNAL: return "internal";
    case pb::ERROR_CODE_DISK_FULL: return "disk-full";
    default: return "unspecified";
  }
}

}  // namespace cfddem::protocol
