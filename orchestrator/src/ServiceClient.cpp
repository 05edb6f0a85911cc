#include "ServiceClient.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/Version.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;
using protocol::ProtocolError;

ServiceClient::ServiceClient(std::string name, pb::ServiceKind kind, ServiceLaunch launch, SupervisionSettings s,
                             std::string logDir, std::string socketDir, std::string exeDir)
    : name_(std::move(name)), kind_(kind), launch_(std::move(launch)), settings_(s), logDir_(std::move(logDir)),
      socketDir_(std::move(socketDir)), exeDir_(std::move(exeDir)) {}

ServiceClient::~ServiceClient() { kill(); }

void ServiceClient::fail(ServiceFailure::Kind kind, const std::string& what, bool retryable) {
  throw ServiceFailure(name_, kind, name_ + " service: " + what, retryable);
}

std::string ServiceClient::resolveCommand() const {
  const std::string& cmd = launch_.command.front();
  if (cmd.find('/') != std::string::npos) return cmd;
  // A bare name is looked up beside the orchestrator first, then in PATH.
  const fs::path beside = fs::path(exeDir_) / cmd;
  if (!exeDir_.empty() && fs::exists(beside)) return beside.string();
  return cmd;
}

std::string ServiceClient::endpointFor(int attempt) const {
  if (launch_.endpoint == "ipc") return "ipc://" + socketDir_ + "/" + name_ + "-" + std::to_string(attempt) + ".sock";
  if (launch_.endpoint == "tcp") return "tcp://" + (launch_.bind.empty() ? std::string("127.0.0.1") : launch_.bind) + ":*";
  return launch_.endpoint;
}

void ServiceClient::start(int attempt) {
  if (child_) kill();
  nextSequence_ = 1;
  greeted_ = false;
  const std::string bindAt = endpointFor(attempt);
  // Over tcp, any local process can reach the port: CURVE with keys made for this launch
  // lets only the launched service in (the keys go to it in a 0600 file in the private
  // socket directory). ipc sockets sit in that 0700 directory already.
  std::optional<protocol::CurveKeys> curve;
  removeKeyFile();
  if (bindAt.rfind("tcp://", 0) == 0) {
    if (protocol::CurveKeys::available()) {
      try {
        curve = protocol::CurveKeys::generate();
        // A launcher may run the service on another host: its key file goes beside the
        // run's logs (the run directory is shared with the compute nodes on a cluster) and
        // is removed once the service has said hello.
        keyFile_ = (launch_.launcher.empty() ? socketDir_ : logDir_) + "/" + name_ + "-" + std::to_string(attempt) +
                  ".keys";
        curve->writeServiceFile(keyFile_);
      } catch (const ProtocolError& e) {
        fail(ServiceFailure::Kind::Launch, e.what(), false);
      }
    } else if (attempt == 0) {
      log::warn(strformat("%s service: this libzmq has no CURVE security; its tcp endpoint accepts any local "
                          "process (use endpoint: ipc)",
                          name_.c_str()));
    }
  }
  try {
    // Sends are bounded by the reply timeout too; the watch installed below ends them early
    // when the process has died (a dead peer leaves a send nothing to hand the message to).
    channel_ = std::make_unique<protocol::Channel>(
        protocol::Channel::Mode::Bind, bindAt,
        std::chrono::milliseconds(static_cast<long long>(std::ceil(settings_.replyTimeout * 1000.0))),
        curve ? &*curve : nullptr);
  } catch (const ProtocolError& e) {
    fail(ServiceFailure::Kind::Launch, e.what(), false);
  }
  std::string connectTo = channel_->endpoint();
  // A wildcard bind reports 0.0.0.0; a local service connects through loopback.
  if (connectTo.rfind("tcp://0.0.0.0:", 0) == 0) connectTo = "tcp://127.0.0.1:" + connectTo.substr(14);
  std::vector<std::string> argv = launch_.launcher;
  argv.insert(argv.end(), launch_.command.begin(), launch_.command.end());
  argv[launch_.launcher.size()] = resolveCommand();
  argv.push_back("--endpoint");
  argv.push_back(connectTo);
  stderrPath_ = logDir_ + "/" + name_ + ".stderr.log";
  const std::string outPath = logDir_ + "/" + name_ + ".stdout.log";
  try {
    // Mark where this launch starts in the shared stderr log.
    const int fd = openForWriting(stderrPath_, true);
    const std::string mark = strformat("----- launch %d: %s\n", attempt, join(argv, " ").c_str());
    (void)!::write(fd, mark.data(), mark.size());
    ::close(fd);
  } catch (const std::exception&) {
    // The launch below names the problem with the log file.
  }
  child_ = std::make_unique<ChildProcess>();
  try {
    std::vector<std::string> env{"CFDDEM_LAUNCH=" + std::to_string(attempt), "CFDDEM_SERVICE=" + name_};
    if (curve) env.push_back("CFDDEM_CURVE_KEYS=" + keyFile_);
    child_->start(argv, env, outPath, stderrPath_);
  } catch (const std::exception& e) {
    child_.reset();
    fail(ServiceFailure::Kind::Launch, std::string("cannot start: ") + e.what(), false);
  }
  log::info(strformat("started %s service (pid %d): %s", name_.c_str(), child_->pid(), join(argv, " ").c_str()));
  channel_->watchSends([this] {
    if (auto st = child_->exitDescription())
      fail(ServiceFailure::Kind::Died, strformat("died during %s, while the orchestrator sent it the request (%s); last "
                                                 "lines of its stderr:\n%s",
                                                 sending_.c_str(), st->c_str(), stderrTail().c_str()));
  });

  // Handshake: the service speaks first.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(settings_.startupTimeout);
  while (true) {
    if (auto st = child_->exitDescription())
      fail(ServiceFailure::Kind::Died, "exited during start-up (" + *st + ")\n" + stderrTail());
    if (std::chrono::steady_clock::now() > deadline)
      fail(ServiceFailure::Kind::Timeout,
           strformat("no hello within the start-up timeout of %s s", formatDouble(settings_.startupTimeout).c_str()));
    std::optional<protocol::pb::Envelope> msg;
    try {
      msg = channel_->receive(std::chrono::milliseconds(50));
    } catch (const ProtocolError& e) {
      try {
        channel_->send(protocol::makeError(nullptr, e.code(), e.what()));
      } catch (...) {
      }
      if (e.code() == pb::ERROR_CODE_VERSION_MISMATCH) fail(ServiceFailure::Kind::Version, e.what(), false);
      fail(ServiceFailure::Kind::Protocol, std::string("sent a bad hello: ") + e.what());
    }
    if (!msg) continue;
    if (!msg->has_hello()) {
      channel_->send(protocol::makeError(&*msg, pb::ERROR_CODE_UNEXPECTED, "expected hello first"));
      fail(ServiceFailure::Kind::Protocol, "sent " + protocol::bodyName(*msg) + " before hello");
    }
    const auto& h = msg->hello();
    if (h.kind() != kind_) {
      const std::string what = strformat("is a '%s' service, expected '%s'", protocol::serviceKindName(h.kind()),
                                         protocol::serviceKindName(kind_));
      channel_->send(protocol::makeError(&*msg, pb::ERROR_CODE_INVALID_ARGUMENT, what));
      fail(ServiceFailure::Kind::Protocol, what, false);
    }
    implementation_ = h.implementation();
    capabilities_.assign(h.capabilities().begin(), h.capabilities().end());
    auto ack = protocol::makeReply(*msg);
    ack.mutable_hello_ack()->set_orchestrator(strformat("cfddem orchestrator (protocol %u.%u)", protocol::kMajor,
                                                        protocol::kMinor));
    channel_->send(ack);
    greeted_ = true;
    removeKeyFile();  // read by the service at start-up
    log::info(strformat("%s service is '%s' [%s]", name_.c_str(), implementation_.c_str(),
                        join(capabilities_, ", ").c_str()));
    return;
  }
}

bool ServiceClient::hasCapability(const std::string& c) const {
  return std::find(capabilities_.begin(), capabilities_.end(), c) != capabilities_.end();
}

uint64_t ServiceClient::send(protocol::pb::Envelope env) {
  const uint64_t seq = nextSequence_++;
  env.set_sequence(seq);
  sending_ = env.has_advance() ? "advance of window " + std::to_string(env.advance().window()) : protocol::bodyName(env);
  try {
    channel_->send(env);
  } catch (const ProtocolError& e) {
    if (auto st = child_->exitDescription())
      fail(ServiceFailure::Kind::Died, strformat("died during %s (%s); last lines of its stderr:\n%s", sending_.c_str(),
                                                 st->c_str(), stderrTail().c_str()));
    fail(ServiceFailure::Kind::Timeout,
         strformat("did not take %s within the reply timeout of %s s (pid %d is %s): %s", sending_.c_str(),
                   formatDouble(settings_.replyTimeout).c_str(), child_->pid(),
                   child_->running() ? "still running: not reading?" : "gone", e.what()));
  }
  return seq;
}

protocol::pb::Envelope ServiceClient::await(uint64_t sequence, const std::string& what, double timeoutSeconds) {
  const double timeout = timeoutSeconds > 0 ? timeoutSeconds : settings_.replyTimeout;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (true) {
    std::optional<protocol::pb::Envelope> msg;
    try {
      msg = channel_->receive(std::chrono::milliseconds(50));
    } catch (const ProtocolError& e) {
      log::error(strformat("%s service sent a bad message while we waited for %s: %s", name_.c_str(), what.c_str(),
                           e.what()));
      try {
        channel_->send(protocol::makeError(nullptr, e.code(), std::string("orchestrator rejected your message: ") + e.what()));
      } catch (...) {
      }
      if (e.code() == pb::ERROR_CODE_VERSION_MISMATCH) fail(ServiceFailure::Kind::Version, e.what(), false);
      fail(ServiceFailure::Kind::Protocol, strformat("sent a malformed message during %s: %s", what.c_str(), e.what()));
    }
    if (msg) {
      if (msg->reply_to() != sequence) {
        const std::string detail =
            strformat("out-of-order reply during %s: %s answers request %llu, expected %llu", what.c_str(),
                      protocol::bodyName(*msg).c_str(), static_cast<unsigned long long>(msg->reply_to()),
                      static_cast<unsigned long long>(sequence));
        try {
          channel_->send(protocol::makeError(&*msg, pb::ERROR_CODE_OUT_OF_ORDER, detail));
        } catch (...) {
        }
        fail(ServiceFailure::Kind::Protocol, detail);
      }
      if (msg->has_error() && msg->error().code() == pb::ERROR_CODE_DISK_FULL)
        fail(ServiceFailure::Kind::DiskFull,
             strformat("answered %s: %s", what.c_str(), msg->error().message().c_str()), false);
      if (msg->has_error())
        fail(ServiceFailure::Kind::PeerError,
             strformat("answered %s with an error (%s): %s", what.c_str(), protocol::errorCodeName(msg->error().code()),
                       msg->error().message().c_str()),
             msg->error().code() != pb::ERROR_CODE_INVALID_ARGUMENT);
      return std::move(*msg);
    }
    if (auto st = child_->exitDescription())
      fail(ServiceFailure::Kind::Died, strformat("died during %s (%s); last lines of its stderr:\n%s", what.c_str(),
                                                 st->c_str(), stderrTail().c_str()));
    if (std::chrono::steady_clock::now() > deadline)
      fail(ServiceFailure::Kind::Timeout,
           strformat("did not answer %s within %s s (pid %d is %s)", what.c_str(), formatDouble(timeout).c_str(),
                     child_->pid(), child_->running() ? "still running: hung?" : "gone"));
  }
}

void ServiceClient::removeKeyFile() {
  if (!keyFile_.empty()) ::unlink(keyFile_.c_str());
  keyFile_.clear();
}

void ServiceClient::stop(const std::string& reason, double graceSeconds) {
  removeKeyFile();
  if (!child_) return;
  const double grace = graceSeconds > 0 ? graceSeconds : settings_.shutdownGrace;
  // A service that never said hello has no peer to take a shutdown message (the send
  // would wait out the reply timeout): its process group is ended at once.
  if (greeted_ && child_->running() && channel_) {
    try {
      auto env = protocol::makeEnvelope(0);
      env.mutable_shutdown()->set_reason(reason);
      call(env, "shutdown", grace);
    } catch (const std::exception& e) {
      log::warn(strformat("%s service did not acknowledge shutdown: %s", name_.c_str(), e.what()));
    }
  }
  if (greeted_) child_->waitExit(grace);
  // Whatever is left of its process group (the service, a launcher's children).
  const std::string ended = child_->stop(grace);
  if (auto st = child_->exitDescription()) log::info(strformat("%s service ended (%s)", name_.c_str(), st->c_str()));
  if (!ended.empty()) log::info(strformat("%s service: ended its process group: %s", name_.c_str(), ended.c_str()));
  child_.reset();
  channel_.reset();
}

void ServiceClient::kill() {
  removeKeyFile();
  if (child_) {
    const std::string ended = child_->kill();
    if (!ended.empty()) log::info(strformat("%s service: ended its process group: %s", name_.c_str(), ended.c_str()));
  }
  child_.reset();
  channel_.reset();
}

std::string ServiceClient::stderrTail(int lines) const { return tailFile(stderrPath_, lines); }

}  // namespace cfddem::orch
