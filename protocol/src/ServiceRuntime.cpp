#include "cfddem/protocol/ServiceRuntime.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <exception>

#include "cfddem/common/Allocator.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/Version.hpp"

namespace cfddem::protocol {

void ServiceHandler::writeSnapshot(const pb::Snapshot&, pb::SnapshotDone&) {
  throw ServiceError(pb::ERROR_CODE_UNEXPECTED, implementation() + " does not write snapshots");
}

namespace {

enum class Phase { Unconfigured, Ready, Failed };

// SIGTERM (ServiceRuntime.hpp, runService): noted here, acted on by the loop.
volatile std::sig_atomic_t gTermReceived = 0;
void onTerm(int) { gTermReceived = 1; }
constexpr std::chrono::seconds kTermGrace{30};
constexpr std::chrono::milliseconds kReceiveSlice{200};
constexpr int kExitTerminated = 128 + SIGTERM;

class Loop {
 public:
  Loop(ServiceHandler& h, const ServiceOptions& o, FaultInjector* f)
      : handler_(h), options_(o), faults_(f), channel_(Channel::Mode::Connect, o.endpoint, o.handshakeTimeout, o.curve ? &*o.curve : nullptr) {}

  int run() {
    if (!handshake()) return 3;
    using Clock = std::chrono::steady_clock;
    auto lastMessage = Clock::now();
    std::optional<Clock::time_point> termDeadline;
    while (true) {
      const auto now = Clock::now();
      if (gTermReceived && !termDeadline) {
        termDeadline = now + kTermGrace;
        log::warn(strformat("SIGTERM: serving the orchestrator until it shuts this service down (it finishes the "
                            "window and writes a checkpoint first), for at most %lld s",
                            static_cast<long long>(kTermGrace.count())));
      }
      if (termDeadline && now >= *termDeadline) {
        log::error(strformat("SIGTERM %lld s ago and no shutdown from the orchestrator; exiting",
                             static_cast<long long>(kTermGrace.count())));
        return kExitTerminated;
      }
      if (now - lastMessage >= options_.idleTimeout) {
        log::error(strformat("no message from the orchestrator for %lld s; exiting",
                             static_cast<long long>(options_.idleTimeout.count() / 1000)));
        return 4;
      }
      // In slices, so that a SIGTERM is seen while the orchestrator is silent.
      auto slice = std::min<Clock::duration>(kReceiveSlice, options_.idleTimeout - (now - lastMessage));
      if (termDeadline) slice = std::min<Clock::duration>(slice, *termDeadline - now);
      std::optional<pb::Envelope> req;
      try {
        req = channel_.receive(std::chrono::ceil<std::chrono::milliseconds>(slice));
      } catch (const ProtocolError& e) {
        log::error(std::string("rejected a message: ") + e.what());
        sendSafely(makeError(nullptr, e.code(), e.what()));
        lastMessage = Clock::now();
        continue;
      }
      if (!req) continue;
      lastMessage = Clock::now();
      if (!dispatch(*req)) return exitCode_;
    }
  }

 private:
  bool handshake() {
    pb::Envelope hello = makeEnvelope(1);
    auto* h = hello.mutable_hello();
    h->set_kind(handler_.kind());
    h->set_implementation(handler_.implementation());
    for (const auto& c : handler_.capabilities()) h->add_capabilities(c);
    h->set_pid(static_cast<uint32_t>(::getpid()));
    if (faults_) faults_->adjustHello(hello);
    channel_.send(hello);
    const auto deadline = std::chrono::steady_clock::now() + options_.handshakeTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::optional<pb::Envelope> reply;
      try {
        reply = channel_.receive(std::chrono::milliseconds(200));
      } catch (const ProtocolError& e) {
        log::error(std::string("handshake failed: ") + e.what());
        sendSafely(makeError(nullptr, e.code(), e.what()));
        return false;
      }
      if (!reply) continue;
      if (reply->has_error()) {
        log::error(strformat("orchestrator refused the handshake (%s): %s", errorCodeName(reply->error().code()),
                             reply->error().message().c_str()));
        return false;
      }
      if (!reply->has_hello_ack()) {
        log::error("expected hello_ack during the handshake, got " + bodyName(*reply));
        return false;
      }
      log::info(strformat("connected to %s over %s", reply->hello_ack().orchestrator().c_str(),
                          options_.endpoint.c_str()));
      return true;
    }
    log::error(strformat("no handshake reply on %s within %lld ms", options_.endpoint.c_str(),
                         static_cast<long long>(options_.handshakeTimeout.count())));
    return false;
  }

  void sendSafely(const pb::Envelope& env) {
    try {
      channel_.send(env);
    } catch (const std::exception& e) {
      log::error(std::string("cannot send reply: ") + e.what());
    }
  }

  void reply(const pb::Envelope& req, pb::Envelope& rep) {
    if (faults_ && faults_->interceptReply(req, rep, channel_)) return;
    sendSafely(rep);
  }

  void replyError(const pb::Envelope& req, pb::ErrorCode code, const std::string& msg) {
    log::error(strformat("%s request %llu: %s (%s)", bodyName(req).c_str(),
                         static_cast<unsigned long long>(req.sequence()), msg.c_str(), errorCodeName(code)));
    pb::Envelope e = makeError(&req, code, msg);
    reply(req, e);
  }

  /// Returns false when the loop should end.
  bool dispatch(const pb::Envelope& req) {
    if (req.reply_to() != 0 && !req.has_error()) {
      replyError(req, pb::ERROR_CODE_UNEXPECTED, "a service takes requests, not replies (" + bodyName(req) + ")");
      return true;
    }
    if (req.sequence() <= lastSequence_ && !req.has_error()) {
      replyError(req, pb::ERROR_CODE_OUT_OF_ORDER,
                 strformat("sequence %llu after %llu", static_cast<unsigned long long>(req.sequence()),
                           static_cast<unsigned long long>(lastSequence_)));
      return true;
    }
    if (!req.has_error()) lastSequence_ = req.sequence();
    pb::Envelope rep = makeReply(req);
    try {
      switch (req.body_case()) {
        case pb::Envelope::kConfigure: {
          phase_ = Phase::Failed;
          handler_.configure(req.configure(), *rep.mutable_configure_done());
          phase_ = Phase::Ready;
          nextWindow_ = 0;
          break;
        }
        case pb::Envelope::kAdvance: {
          requireReady(req);
          const uint64_t w = req.advance().window();
          if (w != nextWindow_)
            throw ServiceError(pb::ERROR_CODE_OUT_OF_ORDER,
                               strformat("advance for window %llu, expected window %llu",
                                         static_cast<unsigned long long>(w),
                                         static_cast<unsigned long long>(nextWindow_)));
          phase_ = Phase::Failed;
          handler_.advance(req.advance(), *rep.mutable_advance_done());
          rep.mutable_advance_done()->set_window(w);
          phase_ = Phase::Ready;
          nextWindow_ = w + 1;
          break;
        }
        case pb::Envelope::kCheckpoint: {
          requireReady(req);
          if (req.checkpoint().window() != nextWindow_)
            throw ServiceError(pb::ERROR_CODE_OUT_OF_ORDER,
                               strformat("checkpoint at window %llu, but the service is at window %llu",
                                         static_cast<unsigned long long>(req.checkpoint().window()),
                                         static_cast<unsigned long long>(nextWindow_)));
          auto files = handler_.writeState(req.checkpoint().directory(), nextWindow_);
          auto* done = rep.mutable_checkpoint_done();
          done->set_window(nextWindow_);
          for (auto& f : files) done->add_files(f);
          break;
        }
        case pb::Envelope::kRestore: {
          if (phase_ == Phase::Unconfigured)
            throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "restore before configure");
          std::vector<std::string> files(req.restore().files().begin(), req.restore().files().end());
          phase_ = Phase::Failed;
          const uint64_t w = handler_.readState(req.restore().directory(), files);
          if (w != req.restore().window())
            throw ServiceError(pb::ERROR_CODE_STATE_IO,
                               strformat("state in '%s' is at window %llu, the restore asked for %llu",
                                         req.restore().directory().c_str(), static_cast<unsigned long long>(w),
                                         static_cast<unsigned long long>(req.restore().window())));
          phase_ = Phase::Ready;
          nextWindow_ = w;
          rep.mutable_restore_done()->set_window(w);
          break;
        }
        case pb::Envelope::kSnapshot:
          requireReady(req);
          handler_.writeSnapshot(req.snapshot(), *rep.mutable_snapshot_done());
          break;
        case pb::Envelope::kHeartbeat:
          rep.mutable_heartbeat_ack()->set_nonce(req.heartbeat().nonce());
          rep.mutable_heartbeat_ack()->set_window(nextWindow_);
          break;
        case pb::Envelope::kShutdown:
          log::info("shutdown: " + req.shutdown().reason());
          rep.mutable_shutdown_ack();
          reply(req, rep);
          exitCode_ = 0;
          return false;
        case pb::Envelope::kError:
          // The orchestrator tells us it rejected something we sent; nothing to answer.
          log::error(strformat("orchestrator reported an error (%s): %s", errorCodeName(req.error().code()),
                               req.error().message().c_str()));
          return true;
        default:
          throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "a service does not accept " + bodyName(req));
      }
    } catch (const ServiceError& e) {
      replyError(req, e.code(), e.what());
      return true;
    } catch (const ProtocolError& e) {
      replyError(req, e.code(), e.what());
      return true;
    } catch (const DiskFullError& e) {
      // A state or snapshot write that failed for want of space (cfddem/common/DiskFull.hpp).
      replyError(req, pb::ERROR_CODE_DISK_FULL, e.what());
      return true;
    } catch (const std::exception& e) {
      replyError(req, pb::ERROR_CODE_INTERNAL, e.what());
      return true;
    }
    reply(req, rep);
    return true;
  }

  void requireReady(const pb::Envelope& req) {
    if (phase_ == Phase::Unconfigured)
      throw ServiceError(pb::ERROR_CODE_UNEXPECTED, bodyName(req) + " before configure");
    if (phase_ == Phase::Failed)
      throw ServiceError(pb::ERROR_CODE_UNEXPECTED,
                         bodyName(req) + " after a failed request; configure or restore first");
  }

  ServiceHandler& handler_;
  ServiceOptions options_;
  FaultInjector* faults_;
  Channel channel_;
  Phase phase_ = Phase::Unconfigured;
  uint64_t nextWindow_ = 0;
  uint64_t lastSequence_ = 0;
  int exitCode_ = 0;
};

double parsePositive(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !(d > 0))
    throw std::invalid_argument(flag + ": expected a positive number of seconds, got '" + v + "'");
  return d;
}

}  // namespace

int runService(ServiceHandler& handler, const ServiceOptions& options, FaultInjector* faults) {
  tuneAllocatorForMessages();
  disableHdf5ExitCleanup();  // a file that could not be closed (a full disk) must not crash the exit
  // The orchestrator handles Ctrl-C and tells us to checkpoint and stop.
  std::signal(SIGINT, SIG_IGN);
  // A TERM sent to the whole job (Slurm's scancel, a process manager) reaches us together
  // with the orchestrator, which then finishes its window and checkpoints: we keep serving
  // it until its shutdown, at most kTermGrace. SA_RESTART: the computation's own system
  // calls go on; the loop's receive returns and sees the flag.
  struct sigaction sa {};
  sa.sa_handler = onTerm;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  try {
    Loop loop(handler, options, faults);
    return loop.run();
  } catch (const std::exception& e) {
    log::error(std::string("service loop failed: ") + e.what());
    return 5;
  }
}

ServiceOptions parseServiceOptions(int argc, char** argv, std::vector<std::string>& rest) {
  ServiceOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + ": missing value");
      return argv[++i];
    };
    if (a == "--endpoint") {
      o.endpoint = value("--endpoint");
    } else if (a == "--handshake-timeout") {
      o.handshakeTimeout = std::chrono::milliseconds(
          static_cast<long long>(1000 * parsePositive(a, value("--handshake-timeout"))));
    } else if (a == "--idle-timeout") {
      o.idleTimeout =
          std::chrono::milliseconds(static_cast<long long>(1000 * parsePositive(a, value("--idle-timeout"))));
    } else if (a == "--log-level") {
      const std::string l = value("--log-level");
      if (l == "debug") log::setLevel(log::Level::Debug);
      else if (l == "info") log::setLevel(log::Level::Info);
      else if (l == "warning") log::setLevel(log::Level::Warn);
      else if (l == "error") log::setLevel(log::Level::Error);
      else throw std::invalid_argument("--log-level: unknown '" + l + "'; expected debug|info|warning|error");
    } else {
      rest.push_back(a);
    }
  }
  if (o.endpoint.empty()) throw std::invalid_argument("--endpoint ADDRESS is required");
  if (const char* keys = std::getenv("CFDDEM_CURVE_KEYS"); keys && *keys) {
    try {
      o.curve = CurveKeys::readServiceFile(keys);
    } catch (const ProtocolError& e) {
      throw std::invalid_argument(std::string("CFDDEM_CURVE_KEYS: ") + e.what());
    }
    ::unlink(keys);  // the secret now lives in this process only
  }
  return o;
}

int serviceMain(int argc, char** argv, ServiceHandler& handler, FaultInjector* faults) {
  log::setComponent(serviceKindName(handler.kind()));
  std::vector<std::string> rest;
  ServiceOptions options;
  try {
    options = parseServiceOptions(argc, argv, rest);
    if (!rest.empty()) throw std::invalid_argument("unknown argument '" + rest.front() + "'");
  } catch (const std::exception& e) {
    log::error(e.what());
    return 2;
  }
  return runService(handler, options, faults);
}

}  // namespace cfddem::protocol
