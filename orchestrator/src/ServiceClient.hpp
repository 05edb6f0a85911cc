#pragma once
// The orchestrator's handle on one service: its process, its channel, and request/reply
// with supervision. Every wait is bounded and watches the process, so a crash, a hang,
// garbage bytes or an out-of-order reply all end in a ServiceFailure that names the
// service and what it did.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "ChildProcess.hpp"
#include "CouplingPeer.hpp"
#include "RunConfig.hpp"
#include "cfddem/protocol/Channel.hpp"

namespace cfddem::orch {

struct SupervisionSettings {
  double replyTimeout = 120;
  double startupTimeout = 30;
  double shutdownGrace = 5;
};

class ServiceClient final : public CouplingPeer {
 public:
  /// `name` is "fluid" or "dem"; logs go to `logDir`; ipc sockets live in `socketDir`.
  ServiceClient(std::string name, pb::ServiceKind kind, ServiceLaunch launch, SupervisionSettings s,
                std::string logDir, std::string socketDir, std::string exeDir);
  ~ServiceClient();

  const std::string& name() const override { return name_; }
  /// Launches the process and completes the handshake. `attempt` counts launches (0 first).
  void start(int attempt);
  /// Shutdown message (to a service that has said hello), then whatever is left of its
  /// process group gets SIGTERM and, after the grace period (default: the configured
  /// shutdown grace), SIGKILL; what was ended is logged.
  void stop(const std::string& reason, double graceSeconds = -1);
  /// Immediate SIGKILL to its process group (after a failure); what was ended is logged.
  void kill();
  bool started() const { return child_ != nullptr; }

  uint64_t send(protocol::pb::Envelope env) override;
  /// Timeout: the reply timeout when <= 0.
  protocol::pb::Envelope await(uint64_t sequence, const std::string& what, double timeoutSeconds) override;
  using CouplingPeer::await;

  const std::string& implementation() const { return implementation_; }
  bool hasCapability(const std::string& c) const;
  /// Last lines of the current process's stderr.
  std::string stderrTail(int lines = 15) const;
  pid_t pid() const { return child_ ? child_->pid() : -1; }

 private:
  [[noreturn]] void fail(ServiceFailure::Kind kind, const std::string& what, bool retryable = true);
  std::string resolveCommand() const;
  std::string endpointFor(int attempt) const;

  std::string name_;
  pb::ServiceKind kind_;
  ServiceLaunch launch_;
  SupervisionSettings settings_;
  std::string logDir_, socketDir_, exeDir_;
  std::unique_ptr<ChildProcess> child_;
  std::unique_ptr<protocol::Channel> channel_;
  uint64_t nextSequence_ = 1;
  std::string implementation_;
  std::vector<std::string> capabilities_;
  std::string stderrPath_;
  std::string sending_;  // what send() is sending, for the watch's message
  bool greeted_ = false;  // the handshake of the current launch is done
  /// The CURVE key file of the current launch (0600, the service's secret): removed once
  /// the service has said hello, and on every other way out (a failed start, stop, kill).
  std::string keyFile_;
  void removeKeyFile();
};

}  // namespace cfddem::orch
