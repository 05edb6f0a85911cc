#include "MockFaults.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "cfddem/common/Log.hpp"
#include "cfddem/protocol/Messages.hpp"

namespace cfddem::mocks {

namespace {
long parseWindow(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long w = std::strtol(v.c_str(), &end, 10);
  if (end == v.c_str() || *end || w < 0) throw std::invalid_argument(flag + ": expected a window index, got '" + v + "'");
  return w;
}
}  // namespace

void MockFaults::parse(std::vector<std::string>& args) {
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
      return args[++i];
    };
    if (a == "--crash-at-window") crashAt_ = parseWindow(a, next());
    else if (a == "--hang-at-window") hangAt_ = parseWindow(a, next());
    else if (a == "--garbage-at-window") garbageAt_ = parseWindow(a, next());
    else if (a == "--out-of-order-at-window") outOfOrderAt_ = parseWindow(a, next());
    else if (a == "--error-at-window") errorAt_ = parseWindow(a, next());
    else if (a == "--die-after-reply-at-window") dieAfterReplyAt_ = parseWindow(a, next());
    else if (a == "--slow-at-window") slowAt_ = parseWindow(a, next());
    else if (a == "--wrong-version") wrongVersion_ = true;
    else if (a == "--fault-always") always_ = true;
    else rest.push_back(a);
  }
  args = rest;
}

bool MockFaults::armed() const {
  if (always_) return true;
  const char* launch = std::getenv("CFDDEM_LAUNCH");
  return !launch || std::string(launch) == "0";
}

void MockFaults::adjustHello(protocol::pb::Envelope& hello) {
  if (wrongVersion_ && armed()) {
    hello.mutable_version()->set_major(99);
    log::warn("fault injection: announcing protocol version 99.0");
  }
}

bool MockFaults::interceptReply(const protocol::pb::Envelope& request, protocol::pb::Envelope& reply,
                                protocol::Channel& channel) {
  if (!request.has_advance() || !armed()) return false;
  const long w = static_cast<long>(request.advance().window());
  if (w == crashAt_) {
    log::warn("fault injection: crashing at window " + std::to_string(w));
    ::kill(::getpid(), SIGKILL);
  }
  if (w == hangAt_) {
    log::warn("fault injection: hanging at window " + std::to_string(w));
    while (true) ::pause();
  }
  if (w == slowAt_) {
    log::warn("fault injection: replying 0.3 s late at window " + std::to_string(w));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  if (w == dieAfterReplyAt_) {
    log::warn("fault injection: dying after the reply at window " + std::to_string(w));
    channel.send(reply);
    // Linger until the reply has left (a killed process takes its queue with it), then die.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::kill(::getpid(), SIGKILL);
  }
  if (w == garbageAt_) {
    log::warn("fault injection: sending garbage at window " + std::to_string(w));
    std::string junk;
    uint32_t x = 0x9e3779b9u;
    for (int i = 0; i < 257; ++i) {
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      junk.push_back(static_cast<char>(x & 0xff));
    }
    junk[0] = static_cast<char>(0xff);  // an invalid wire type: never a valid Envelope
    channel.sendBytes(junk);
    return true;
  }
  if (w == outOfOrderAt_) {
    log::warn("fault injection: replying out of order at window " + std::to_string(w));
    reply.set_reply_to(request.sequence() + 7);
    channel.send(reply);
    return true;
  }
  if (w == errorAt_) {
    log::warn("fault injection: answering with an error at window " + std::to_string(w));
    channel.send(protocol::makeError(&request, protocol::pb::ERROR_CODE_PHYSICS, "injected physics error"));
    return true;
  }
  return false;
}

}  // namespace cfddem::mocks
