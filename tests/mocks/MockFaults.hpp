#pragma once
// Fault injection for the mock peers (style.md lesson 10): crash, hang, garbage bytes,
// out-of-order reply at a chosen window, or a wrong protocol version at the handshake;
// death right after a reply (the orchestrator's next request then goes to a dead peer) and
// a slow reply (to give it time to notice before it sends to that peer).
// Faults fire on the first launch only unless --fault-always is given, so a supervised
// run can be seen to recover.
#include <string>
#include <vector>

#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::mocks {

class MockFaults : public protocol::FaultInjector {
 public:
  /// Consumes the fault flags from `args`; throws std::invalid_argument on a bad value.
  void parse(std::vector<std::string>& args);
  void adjustHello(protocol::pb::Envelope& hello) override;
  bool interceptReply(const protocol::pb::Envelope& request, protocol::pb::Envelope& reply,
                      protocol::Channel& channel) override;

 private:
  bool armed() const;
  long crashAt_ = -1, hangAt_ = -1, garbageAt_ = -1, outOfOrderAt_ = -1, errorAt_ = -1;
  long dieAfterReplyAt_ = -1, slowAt_ = -1;
  bool wrongVersion_ = false;
  bool always_ = false;
};

}  // namespace cfddem::mocks
