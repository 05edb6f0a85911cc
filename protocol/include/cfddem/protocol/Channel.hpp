#pragma once
// One end of a point-to-point message channel (ZeroMQ DEALER underneath, kept private).
// Every receive takes a timeout; undecodable bytes surface as ProtocolError(MALFORMED).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {

/// Keys of an authenticated, encrypted channel (ZeroMQ CURVE; Z85 text, 40 characters
/// each). The orchestrator makes a fresh set for each launch of a service over tcp and
/// hands the service its part (the server's public key and the service's own pair) in a
/// 0600 file; nobody else has them, so a stranger on the port cannot complete the
/// handshake and libzmq drops it before any of its bytes reach the protocol.
struct CurveKeys {
  std::string serverPublic, serverSecret;  // the bound side (orchestrator)
  std::string clientPublic, clientSecret;  // the connecting side (service)

  /// libzmq was built with CURVE (zmq_has("curve")).
  static bool available();
  /// Two fresh key pairs; throws ProtocolError when CURVE is unavailable.
  static CurveKeys generate();
  /// The service's part, written to `path` with mode 0600 (replacing any file there).
  void writeServiceFile(const std::string& path) const;
  /// Reads a file written by writeServiceFile; throws ProtocolError naming what is wrong.
  static CurveKeys readServiceFile(const std::string& path);
};

class Channel {
 public:
  enum class Mode { Bind, Connect };

  /// Called between the slices of a send that waits for its peer; throws to abandon the
  /// send (the orchestrator's check that the service process is still alive).
  using SendWatch = std::function<void()>;
  /// How long a waiting send sleeps between two calls of the watch.
  static constexpr std::chrono::milliseconds kSendSlice{20};

  /// `endpoint`: a ZeroMQ address: ipc://PATH, tcp://HOST:PORT (tcp://127.0.0.1:* picks a
  /// free port), or inproc://NAME for in-process tests. A send gives up after
  /// `sendTimeout` without a peer to take the message (the orchestrator: the configured
  /// reply timeout; a service: its handshake timeout).
  /// With `curve`, the channel speaks CURVE (Bind: as the server, Connect: as the client)
  /// and a bound channel logs each peer it drops for failing the handshake.
  Channel(Mode mode, const std::string& endpoint, std::chrono::milliseconds sendTimeout,
          const CurveKeys* curve = nullptr);
  ~Channel();
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  /// The address peers connect to (the resolved one for a wildcard port).
  std::string endpoint() const;
  /// Connections dropped so far for failing the CURVE handshake (strangers).
  uint64_t droppedPeers() const;

  /// Installs the watch called while a send waits (none by default).
  void watchSends(SendWatch watch);

  /// Sends one envelope; throws ProtocolError(INTERNAL) if the transport cannot take it
  /// within the send timeout. While it waits (no peer connected: a peer that died), it
  /// calls the watch every kSendSlice, whose exception ends the send.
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
