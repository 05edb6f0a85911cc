#pragma once
// What a coupling scheme and the state requests need of a service: send a request, await
// its reply (style.md lesson 1: the schemes take this interface, not the process handle).
// ServiceClient implements it over a channel to a supervised process; the unit tests use
// in-process fakes.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

namespace pb = ::cfddem::v1;

/// A service that failed: died, hung, broke the protocol or answered with an error.
class ServiceFailure : public std::runtime_error {
 public:
  enum class Kind { Died, Timeout, Protocol, PeerError, Version, Launch, DiskFull };
  ServiceFailure(std::string service, Kind kind, const std::string& what, bool retryable)
      : std::runtime_error(what), service_(std::move(service)), kind_(kind), retryable_(retryable) {}
  const std::string& service() const { return service_; }
  Kind kind() const { return kind_; }
  /// False for faults that a relaunch cannot cure (version mismatch, bad command).
  bool retryable() const { return retryable_; }

 private:
  std::string service_;
  Kind kind_;
  bool retryable_;
};

class CouplingPeer {
 public:
  virtual ~CouplingPeer() = default;
  /// "fluid" or "dem".
  virtual const std::string& name() const = 0;
  /// Sends a request, returns its sequence number.
  virtual uint64_t send(::cfddem::v1::Envelope env) = 0;
  /// Waits for the reply to `sequence` (timeout: the peer's reply timeout when <= 0);
  /// throws ServiceFailure.
  virtual ::cfddem::v1::Envelope await(uint64_t sequence, const std::string& what, double timeoutSeconds) = 0;

  ::cfddem::v1::Envelope await(uint64_t sequence, const std::string& what) { return await(sequence, what, -1); }
  ::cfddem::v1::Envelope call(::cfddem::v1::Envelope env, const std::string& what, double timeoutSeconds = -1) {
    return await(send(std::move(env)), what, timeoutSeconds);
  }
};

}  // namespace cfddem::orch
