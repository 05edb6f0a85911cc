#pragma once
#include <stdexcept>
#include <string>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::protocol {

namespace pb = ::cfddem::v1;

/// A fault at the channel boundary: malformed bytes, unexpected or out-of-order messages,
/// version mismatch, transport failure (style.md lesson 12: the third error tier).
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(pb::ErrorCode code, const std::string& what) : std::runtime_error(what), code_(code) {}
  pb::ErrorCode code() const { return code_; }

 private:
  pb::ErrorCode code_;
};

/// Raised by a service handler to answer a request with a typed Error.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(pb::ErrorCode code, const std::string& what) : std::runtime_error(what), code_(code) {}
  pb::ErrorCode code() const { return code_; }

 private:
  pb::ErrorCode code_;
};

/// Short name of an error code, e.g. "malformed".
const char* errorCodeName(pb::ErrorCode code);

}  // namespace cfddem::protocol
