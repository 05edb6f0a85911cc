#include "cfddem/protocol/Channel.hpp"

#include <zmq.hpp>

#include <algorithm>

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

struct Channel::Impl {
  zmq::socket_t socket;
  std::string endpoint;
  Impl() : socket(context(), zmq::socket_type::dealer) {}
};

Channel::Channel(Mode mode, const std::string& endpoint) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->socket.set(zmq::sockopt::linger, 200);
    impl_->socket.set(zmq::sockopt::sndtimeo, 30000);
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

void Channel::send(const pb::Envelope& env) {
  const size_t size = env.ByteSizeLong();
  zmq::message_t msg(size);
  if (!env.SerializeWithCachedSizesToArray(static_cast<uint8_t*>(msg.data())) && size > 0)
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, "cannot serialise envelope (" + bodyName(env) + ")");
  try {
    if (!impl_->socket.send(msg, zmq::send_flags::none))
      throw ProtocolError(pb::ERROR_CODE_INTERNAL,
                          strformat("send of %s to '%s' timed out", bodyName(env).c_str(), impl_->endpoint.c_str()));
  } catch (const zmq::error_t& e) {
    throw ProtocolError(pb::ERROR_CODE_INTERNAL, strformat("send to '%s' failed: %s", impl_->endpoint.c_str(), e.what()));
  }
}

void Channel::sendBytes(const std::string& bytes) {
  try {
    if (!impl_->socket.send(zmq::buffer(bytes), zmq::send_flags::none))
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
  zmq::message_t msg;
  if (!receiveMessage(impl_->socket, msg, timeout)) return std::nullopt;
  return decode(msg.data(), msg.size());
}

std::optional<std::string> Channel::receiveBytes(std::chrono::milliseconds timeout) {
  zmq::message_t msg;
  if (!receiveMessage(impl_->socket, msg, timeout)) return std::nullopt;
  return msg.to_string();
}

}  // namespace cfddem::protocol
