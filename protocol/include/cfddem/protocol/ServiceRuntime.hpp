#pragma once
// The server loop every service shares: handshake, a state machine over the control
// messages, typed errors for anything malformed or out of order. A service implements
// ServiceHandler and calls serviceMain(); it never sees ZeroMQ.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/protocol/Channel.hpp"
#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

class ServiceHandler {
 public:
  virtual ~ServiceHandler() = default;
  virtual pb::ServiceKind kind() const = 0;
  virtual std::string implementation() const = 0;
  virtual std::vector<std::string> capabilities() const { return {"checkpoint"}; }

  /// Builds the models from the setup; replaces any previous state. Throws ServiceError.
  virtual void configure(const pb::Configure& request, pb::ConfigureDone& done) = 0;
  /// Advances one coupling window. A throw leaves the service "failed" until the next
  /// configure or restore.
  virtual void advance(const pb::Advance& request, pb::AdvanceDone& done) = 0;
  /// Writes the complete state into `directory`; returns the file names written.
  virtual std::vector<std::string> writeState(const std::string& directory, uint64_t nextWindow) = 0;
  /// Restores the complete state written by writeState; returns the next window index.
  virtual uint64_t readState(const std::string& directory, const std::vector<std::string>& files) = 0;
  /// Writes output for visualisation (not state). Default: not supported.
  virtual void writeSnapshot(const pb::Snapshot& request, pb::SnapshotDone& done);
};

/// Hook for test doubles that inject faults; the real services pass none.
class FaultInjector {
 public:
  virtual ~FaultInjector() = default;
  virtual void adjustHello(pb::Envelope& hello) {}
  /// Called with each reply before it is sent. Return true when the injector has taken
  /// care of sending (or deliberately not sending) something instead.
  virtual bool interceptReply(const pb::Envelope& request, pb::Envelope& reply, Channel& channel) { return false; }
};

struct ServiceOptions {
  std::string endpoint;
  /// Also bounds each send (the orchestrator, its peer, lives as long as the service).
  std::chrono::milliseconds handshakeTimeout{30000};
  /// CURVE keys of a tcp channel, from the file named by CFDDEM_CURVE_KEYS (written by the
  /// orchestrator, removed once read).
  std::optional<CurveKeys> curve;
  /// Exit when the orchestrator has been silent this long (it normally never is).
  std::chrono::milliseconds idleTimeout{std::chrono::hours(24)};
};

/// Runs the loop until Shutdown; returns the process exit code. Sets up the signals every
/// service shares: SIGINT is ignored (the orchestrator handles Ctrl-C and asks for a
/// checkpoint); after a SIGTERM the service goes on answering the orchestrator until its
/// Shutdown, for at most 30 s, then exits with status 143 (a TERM to the whole job reaches
/// the orchestrator too, which finishes its window and checkpoints first). HDF5's exit-time
/// cleanup is switched off (disableHdf5ExitCleanup): after a full disk it crashed.
int runService(ServiceHandler& handler, const ServiceOptions& options, FaultInjector* faults = nullptr);

/// Parses the common service flags (--endpoint ADDR, --handshake-timeout S, --idle-timeout S,
/// --log-level L); unknown flags are left in `rest` for the caller. Throws std::invalid_argument.
ServiceOptions parseServiceOptions(int argc, char** argv, std::vector<std::string>& rest);

/// main() body for a service: parses flags, sets up logging and signals, runs the loop.
int serviceMain(int argc, char** argv, ServiceHandler& handler, FaultInjector* faults = nullptr);

}  // namespace cfddem::protocol
