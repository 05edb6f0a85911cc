#include "cfddem/protocol/Channel.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Codec.hpp"

namespace cfddem::protocol {
namespace {
zmq::context_t& context() {
  static zmq::context_t ctx(1);
  return ctx;
}
constexpr int64_t kMaxMessageBytes = int64_t{1} << 31;
}  // namespace

bool CurveKeys::available() { return zmq_has("curve") != 0; }

CurveKeys CurveKeys::generate() {
  if (!available()) throw ProtocolError(pb::ERROR_CODE_INTERNAL, "this libzmq has no CURVE security");
  CurveKeys k;
  char pub[41], sec[41];
  for (auto* pair : {&k.serverPublic, &k.clientPublic}) {
    if (zmq_curve_keypair(pub, sec) != 0)
      throw ProtocolError(pb::ERROR_CODE_INTERNAL, std::string("cannot make a CURVE key pair: ") + zmq_strerror(errno));
    *pair = pub;
    (pair == &k.serverPublic ? k.serverSecret : k.clientSecret) = sec;
  }
  std::memset(sec, 0, sizeof sec);
  return k;
}

void CurveKeys::writeServiceFile(const std::string& path) const {
  ::unlink(path.c_str());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0)
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot create the key file " + path + ": " + std::strerror(errno));
  const std::string text = "server_public " + serverPublic + "\nclient_public " + clientPublic + "\nclient_secret " +
                           clientSecret + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot write the key file " + path);
}

CurveKeys CurveKeys::readServiceFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot read the key file " + path + ": " + std::strerror(errno));
  if ((st.st_mode & 077) != 0)
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "the key file " + path + " is readable by others; expected mode 0600");
  std::string text;
  try {
    text = readFile(path);
  } catch (const std::exception& e) {
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, e.what());
  }
  CurveKeys k;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    const size_t sp = line.find(' ');
    if (sp == std::string::npos) continue;
    const std::string key = line.substr(0, sp), value = line.substr(sp + 1);
    if (key == "server_public") k.serverPublic = value;
    else if (key == "client_public") k.clientPublic = value;
    else if (key == "client_secret") k.clientSecret = value;
  }
  for (const std::string* v : {&k.serverPublic, &k.clientPublic, &k.clientSecret})
    if (v->size() != 40) throw ProtocolError(pb::ERROR_CODE_INTERNAL, "the key file " + path + " is incomplete");
  return k;
}

struct Channel::Impl {
  zmq::socket_t socket;
  std::string endpoint;
  std::chrono::milliseconds sendTimeout{0};
  SendWatch watch;
  // Handshake failures on a CURVE server socket, from its monitor (strangers).
  std::unique_ptr<zmq::socket_t> monitor;
  uint64_t dropped = 0;
  Impl() : socket(context(), zmq::socket_type::dealer) {}

  void startMonitor() {
    static std::atomic<uint64_t> counter{0};
    const std::string addr = strformat("inproc://cfddem-monitor-%d-%llu", static_cast<int>(::getpid()),
                                       static_cast<unsigned long long>(counter++));
    if (zmq_socket_monitor(socket.handle(), addr.c_str(),
                           ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                               ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) != 0)
      throw zmq::error_t();
    monitor = std::make_unique<zmq::socket_t>(context(), zmq::socket_type::pair);
    monitor->connect(addr);
  }

  /// Logs the strangers dropped since the last look (the first ten, then every hundredth).
  void drainMonitor() {
    if (!monitor) return;
    while (true) {
      zmq::message_t event, address;
      if (!monitor->recv(event, zmq::recv_flags::dontwait)) return;
      if (event.more()) (void)monitor->recv(address, zmq::recv_flags::dontwait);
      if (event.size() < 6) continue;
      uint16_t id = 0;
      uint32_t value = 0;
      std::memcpy(&id, event.data(), 2);
      std::memcpy(&value, static_cast<const char*>(event.data()) + 2, 4);
      ++dropped;
      if (dropped <= 10 || dropped % 100 == 0)
        log::warn(strformat("dropped a connection to %s that failed the CURVE handshake (%s, code 0x%x): not the "
                            "launched service; %llu dropped so far",
                            endpoint.c_str(),
                            id == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH       ? "authentication"
                            : id == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL ? "protocol error"
                                                                        : "no detail",
                            value, static_cast<unsigned long long>(dropped)));
    }
  }

  /// Non-blocking sends, and between them a poll for writability in slices, with the watch
  /// called after each: a dead peer is noticed within a slice, not after the timeout.
  /// Returns false after the send timeout.
  bool sendMessage(zmq::message_t& msg) {
    const auto deadline = std::chrono::steady_clock::now() + sendTimeout;
    while (true) {
      if (socket.send(msg, zmq::send_flags::dontwait)) return true;
      drainMonitor();
      if (watch) watch();
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLOUT, 0};
      try {
        zmq::poll(&item, 1, std::min(left, kSendSlice));
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
    }
  }
};

Channel::Channel(Mode mode, const std::string& endpoint, std::chrono::milliseconds sendTimeout,
                 const CurveKeys* curve)
    : impl_(std::make_unique<Impl>()) {
  impl_->sendTimeout = sendTimeout;
  try {
    if (curve && mode == Mode::Bind) {
      impl_->socket.set(zmq::sockopt::curve_server, true);
      impl_->socket.set(zmq::sockopt::curve_secretkey, curve->serverSecret);
      impl_->startMonitor();
    } else if (curve) {
      impl_->socket.set(zmq::sockopt::curve_serverkey, curve->serverPublic);
      impl_->socket.set(zmq::sockopt::curve_publickey, curve->clientPublic);
      impl_->socket.set(zmq::sockopt::curve_secretkey, curve->clientSecret);
    }
    impl_->socket.set(zmq::sockopt::linger, 200);
    impl_->socket.set(zmq::sockopt::maxmsgsize, kMaxMessageBytes - 1);
    impl_->socket.set(zmq::sockopt::sndhwm, 0);
    impl_->socket.set(zmq::sockopt::rcvhwm, 0);
    if (mode == Mode::Bind) {
      impl_->socket.bind(endpoint);
      impl_->endpoint = impl_->socket.get(zmq::sockopt::last_endpoint);
    } else {
      impl_->socket.connect(endpoint);
      impl_->endpoint = endpoint;
    }
  } catch (const zmq::error_t& e) {
    throw ProtocolError(pb::ERROR_CODE_INTERNAL,
                        strformat("cannot %s '%s': %s", mode == Mode::Bind ? "bind" : "connect", endpoint.c_str(),
                                  e.what()));
  }
}

Channel::~Channel() = default;

std::string Channel::endpoint() const { return impl_->endpoint; }

void Channel::watchSends(SendWatch watch) { impl_->watch = std::move(watch); }

uint64_t Channel::droppedPeers() const {
  impl_->drainMonitor();
  return impl_->dropped;
}

void Channel::send(const pb::Envelope& env) {
  const size_t size = env.ByteSizeLong();
  zmq::message_t msg(size);
  if (!env.SerializeWithCachedSizesToArray(static_cast<uint8_t*>(msg.data())) && size > 0)
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot serialise envelope (" + bodyName(env) + ")");
  try {
    if (!impl_->sendMessage(msg))
      throw ProtocolError(pb::ERROR_CODE_INTERNAL,
                          strformat("send of %s to '%s' timed out after %s s: no peer took it", bodyName(env).c_str(),
                                    impl_->endpoint.c_str(), formatDouble(impl_->sendTimeout.count() / 1000.0).c_str()));
  } catch (const zmq::error_t& e) {
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, strformat("send to '%s' failed: %s", impl_->endpoint.c_str(), e.what()));
  }
}

void Channel::sendBytes(const std::string& bytes) {
  zmq::message_t msg(bytes.data(), bytes.size());
  try {
    if (!impl_->sendMessage(msg))
      throw ProtocolError(pb::ERROR_CODE_INTERNAL, strformat("send to '%s' timed out", impl_->endpoint.c_str()));
  } catch (const zmq::error_t& e) {
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, strformat("send to '%s' failed: %s", impl_->endpoint.c_str(), e.what()));
  }
}

namespace {
/// Blocking receive with ZMQ_RCVTIMEO (one wait inside libzmq, as a plain zmq_recv has),
/// rather than poll-then-recv, which costs an extra system call per message.
bool receiveMessage(zmq::socket_t& socket, zmq::message_t& msg, std::chrono::milliseconds timeout) {
  try {
    const long long ms = timeout.count();
    socket.set(zmq::sockopt::rcvtimeo, static_cast<int>(std::min<long long>(ms, 0x7fffffff)));
    auto got = socket.recv(msg, zmq::recv_flags::none);
    if (!got) return false;
    // A multi-part message is not part of the protocol: drain the rest and flag it.
    if (msg.more()) {
      zmq::message_t rest;
      while (socket.recv(rest, zmq::recv_flags::dontwait) && rest.more()) {
      }
      throw ProtocolError(pb::ERROR_CODE_MALFORMED, "multi-part message (the protocol uses single frames)");
    }
    return true;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, std::string("receive failed: ") + e.what());
  }
}
}  // namespace

std::optional<pb::Envelope> Channel::receive(std::chrono::milliseconds timeout) {
  impl_->drainMonitor();
  zmq::message_t msg;
  if (!receiveMessage(impl_->socket, msg, timeout)) return std::nullopt;
  return decode(msg.data(), msg.size());
}

std::optional<std::string> Channel::receiveBytes(std::chrono::milliseconds timeout) {
  impl_->drainMonitor();
  zmq::message_t msg;
  if (!receiveMessage(impl_->socket, msg, timeout)) return std::nullopt;
  return msg.to_string();
}

}  // namespace cfddem::protocol
