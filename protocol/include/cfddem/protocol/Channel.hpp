#pragma once
// One end of a point-to-point message channel (ZeroMQ DEALER underneath, kept private).
// Every receive takes a timeout; undecodable bytes surface as ProtocolError(MALFORMED).
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

class Channel {
 public:
  enum class Mode { Bind, Connect };

  /// `endpoint`: a ZeroMQ address: ipc://PATH, tcp://HOST:PORT (tcp://127.0.0.1:* picks a
  /// free port), or inproc://NAME for in-process tests.
  Channel(Mode mode, const std::string& endpoint);
  ~Channel();
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  /// The address peers connect to (the resolved one for a wildcard port).
  std::string endpoint() const;

  /// Sends one envelope; throws ProtocolError(INTERNAL) if the transport cannot take it
  /// within the send timeout.
  void send(const pb::Envelope& env);
  void sendBytes(const std::string& bytes);

  /// Next envelope, or nullopt after `timeout`. Throws ProtocolError for bytes that are
  /// not a valid envelope (the message is consumed, the channel stays usable).
  std::optional<pb::Envelope> receive(std::chrono::milliseconds timeout);
  std::optional<std::string> receiveBytes(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfddem::protocol
