// Protocol round trips and error paths: codec, channel, and the service runtime's state
// machine driven in-process over inproc:// channels.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "cfddem/protocol/Channel.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"
#include "cfddem/protocol/Version.hpp"

using namespace cfddem::protocol;
using namespace std::chrono_literals;

namespace {

pb::Envelope sampleAdvanceDone(int n) {
  auto env = makeEnvelope(42);
  auto* d = env.mutable_advance_done();
  d->set_window(7);
  auto* p = d->mutable_particles();
  for (int i = 0; i < n; ++i) {
    p->add_id(1000 + i);
    for (int c = 0; c < 3; ++c) {
      p->add_position(1e-6 * (i + c));
      p->add_velocity(-0.5 * c + i);
      p->add_mean_drag(1e-12 * (i - c));
    }
    p->add_radius(5e-7);
  }
  addScalar(*d->mutable_diagnostics(), "generated", n);
  return env;
}

}  // namespace

TEST(Codec, RoundTripKeepsEveryField) {
  const auto env = sampleAdvanceDone(50);
  const std::string bytes = encode(env);
  const auto back = decode(bytes.data(), bytes.size());
  EXPECT_EQ(back.SerializeAsString(), env.SerializeAsString());
  EXPECT_EQ(back.advance_done().particles().id(49), 1049u);
  EXPECT_DOUBLE_EQ(back.advance_done().particles().mean_drag(3 * 49 + 2), 1e-12 * 47);
  EXPECT_EQ(bodyName(back), "advance_done");
  EXPECT_DOUBLE_EQ(scalar(back.advance_done().diagnostics(), "generated"), 50.0);
}

TEST(Codec, RoundTripOfEveryControlMessage) {
  std::vector<pb::Envelope> msgs;
  auto add = [&](auto setter) {
    auto e = makeEnvelope(msgs.size() + 1);
    setter(e);
    msgs.push_back(e);
  };
  add([](pb::Envelope& e) { e.mutable_hello()->set_implementation("x"); e.mutable_hello()->add_capabilities("checkpoint"); });
  add([](pb::Envelope& e) { e.mutable_hello_ack()->set_orchestrator("o"); });
  add([](pb::Envelope& e) { e.mutable_configure()->mutable_dem()->set_particle_diameter(1e-6); });
  add([](pb::Envelope& e) { e.mutable_configure()->mutable_fluid()->set_viscosity(1e-3); });
  add([](pb::Envelope& e) { e.mutable_configure_done()->add_warnings("w"); });
  add([](pb::Envelope& e) { e.mutable_advance()->set_window(3); });
  add([](pb::Envelope& e) { e.mutable_checkpoint()->set_directory("/d"); });
  add([](pb::Envelope& e) { e.mutable_checkpoint_done()->add_files("dem.h5"); });
  add([](pb::Envelope& e) { e.mutable_restore()->set_window(9); });
  add([](pb::Envelope& e) { e.mutable_restore_done()->set_window(9); });
  add([](pb::Envelope& e) { e.mutable_snapshot()->set_stem("s"); });
  add([](pb::Envelope& e) { e.mutable_snapshot_done()->set_topology("polyvertex"); });
  add([](pb::Envelope& e) { e.mutable_heartbeat()->set_nonce(5); });
  add([](pb::Envelope& e) { e.mutable_heartbeat_ack()->set_nonce(5); });
  add([](pb::Envelope& e) { e.mutable_shutdown()->set_reason("r"); });
  add([](pb::Envelope& e) { e.mutable_shutdown_ack(); });
  add([](pb::Envelope& e) { e.mutable_error()->set_code(pb::ERROR_CODE_PHYSICS); });
  for (const auto& m : msgs) {
    const std::string b = encode(m);
    const auto back = decode(b.data(), b.size());
    EXPECT_EQ(back.body_case(), m.body_case()) << bodyName(m);
    EXPECT_EQ(back.SerializeAsString(), m.SerializeAsString()) << bodyName(m);
  }
  EXPECT_EQ(msgs.size(), 17u);
}

TEST(Codec, GarbageIsMalformed) {
  const std::string junk = "\xff\x01\x02 this is not protobuf";
  try {
    decode(junk.data(), junk.size());
    FAIL() << "garbage decoded";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), pb::ERROR_CODE_MALFORMED);
    EXPECT_NE(std::string(e.what()).find("do not parse"), std::string::npos);
  }
}

TEST(Codec, EmptyMessageHasNoVersion) {
  try {
    decode("", 0);
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), pb::ERROR_CODE_MALFORMED);
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos);
  }
}

TEST(Codec, MissingBodyIsMalformed) {
  const auto env = makeEnvelope(1);
  const auto b = encode(env);
  try {
    decode(b.data(), b.size());
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), pb::ERROR_CODE_MALFORMED);
    EXPECT_NE(std::string(e.what()).find("without a body"), std::string::npos);
  }
}

TEST(Codec, MajorVersionMismatchNamesBothVersions) {
  auto env = makeEnvelope(1);
  env.mutable_heartbeat();
  env.mutable_version()->set_major(kMajor + 1);
  env.mutable_version()->set_minor(4);
  const auto b = encode(env);
  try {
    decode(b.data(), b.size());
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), pb::ERROR_CODE_VERSION_MISMATCH);
    const std::string w = e.what();
    EXPECT_NE(w.find(std::to_string(kMajor) + "." + std::to_string(kMinor)), std::string::npos) << w;
    EXPECT_NE(w.find(std::to_string(kMajor + 1) + ".4"), std::string::npos) << w;
  }
}

TEST(Codec, MinorVersionDifferenceIsAccepted) {
  auto env = makeEnvelope(1);
  env.mutable_heartbeat();
  env.mutable_version()->set_minor(kMinor + 3);
  const auto b = encode(env);
  EXPECT_NO_THROW(decode(b.data(), b.size()));
}

TEST(Codec, InconsistentArrayLengthsAreMalformed) {
  auto env = sampleAdvanceDone(4);
  env.mutable_advance_done()->mutable_particles()->add_position(1.0);
  const auto b = encode(env);
  try {
    decode(b.data(), b.size());
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), pb::ERROR_CODE_MALFORMED);
    EXPECT_NE(std::string(e.what()).find("particles.position has 13 entries, expected 12"), std::string::npos)
        << e.what();
  }
  auto s = makeEnvelope(2);
  auto* smp = s.mutable_advance()->mutable_samples();
  smp->add_id(1);
  smp->add_velocity(0);  // 1 of 3
  const auto b2 = encode(s);
  EXPECT_THROW(decode(b2.data(), b2.size()), ProtocolError);
}

TEST(Channel, SendReceiveAndTimeout) {
  Channel server(Channel::Mode::Bind, "inproc://test-channel-1", 5s);
  Channel client(Channel::Mode::Connect, "inproc://test-channel-1", 5s);
  EXPECT_FALSE(server.receive(10ms).has_value());
  client.send(sampleAdvanceDone(3));
  auto got = server.receive(1000ms);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->advance_done().particles().id_size(), 3);
  // Garbage bytes surface as a typed error; the channel stays usable.
  client.sendBytes(std::string("\xff\xfe garbage", 10));
  EXPECT_THROW(server.receive(1000ms), ProtocolError);
  client.send(sampleAdvanceDone(1));
  got = server.receive(1000ms);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->advance_done().particles().id_size(), 1);
}

TEST(Channel, TcpWildcardPortResolves) {
  Channel server(Channel::Mode::Bind, "tcp://127.0.0.1:*", 5s);
  const std::string ep = server.endpoint();
  EXPECT_EQ(ep.rfind("tcp://127.0.0.1:", 0), 0u) << ep;
  EXPECT_EQ(ep.find('*'), std::string::npos);
  Channel client(Channel::Mode::Connect, ep, 5s);
  client.send(sampleAdvanceDone(2));
  auto got = server.receive(2000ms);
  ASSERT_TRUE(got.has_value());
}

// A send with no peer to take it (the peer died) waits in slices: it gives up after the
// channel's send timeout, and a watch that throws ends it within a slice (issue 13, item 4).
TEST(Channel, SendWithoutPeerIsBoundedAndWatched) {
  Channel lonely(Channel::Mode::Bind, "inproc://test-channel-lonely", 300ms);
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(lonely.send(sampleAdvanceDone(1)), ProtocolError);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.29);
  EXPECT_LT(waited, 3.0);
  struct PeerGone {};
  int calls = 0;
  Channel watched(Channel::Mode::Bind, "inproc://test-channel-watched", 60s);
  watched.watchSends([&] {
    if (++calls == 3) throw PeerGone{};
  });
  t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(watched.send(sampleAdvanceDone(1)), PeerGone);
  EXPECT_EQ(calls, 3);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10 * 0.02 + 2.0);
  // With a peer the watch is not needed: the send goes through at once.
  Channel peer(Channel::Mode::Connect, "inproc://test-channel-watched", 5s);
  calls = 0;
  ASSERT_TRUE(peer.receive(10ms) == std::nullopt);
  watched.watchSends([&] { ++calls; });
  // inproc connects synchronously, so the pipe exists now.
  watched.send(sampleAdvanceDone(2));
  auto got = peer.receive(2000ms);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->advance_done().particles().id_size(), 2);
}

TEST(Channel, BadEndpointIsATypedError) {
  EXPECT_THROW(Channel(Channel::Mode::Bind, "nonsense://x", 5s), ProtocolError);
}

// ------------------------------------------------------------- service runtime
namespace {

class CountingHandler : public ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_DEM; }
  std::string implementation() const override { return "test handler"; }
  void configure(const pb::Configure&, pb::ConfigureDone&) override { configured = true; }
  void advance(const pb::Advance& a, pb::AdvanceDone& d) override {
    if (a.window() == 13) throw ServiceError(pb::ERROR_CODE_PHYSICS, "particle 7 left the domain");
    addScalar(*d.mutable_diagnostics(), "window", static_cast<double>(a.window()));
  }
  std::vector<std::string> writeState(const std::string&, uint64_t) override { return {"x.h5"}; }
  uint64_t readState(const std::string&, const std::vector<std::string>&) override { return 10; }
  std::atomic<bool> configured{false};
};

/// The orchestrator's side of an in-process conversation with a service thread.
class RuntimeFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    endpoint_ = "inproc://runtime-" + std::to_string(++counter);
    orch_ = std::make_unique<Channel>(Channel::Mode::Bind, endpoint_, 5s);
    ServiceOptions o;
    o.endpoint = endpoint_;
    o.handshakeTimeout = 5000ms;
    o.idleTimeout = 20000ms;
    thread_ = std::thread([this, o] { exitCode_ = runService(handler_, o); });
    auto hello = orch_->receive(5000ms);
    ASSERT_TRUE(hello && hello->has_hello());
    EXPECT_EQ(hello->hello().kind(), pb::SERVICE_KIND_DEM);
    auto ack = makeReply(*hello);
    ack.mutable_hello_ack()->set_orchestrator("test");
    orch_->send(ack);
  }
  void TearDown() override {
    auto env = makeEnvelope(++seq_);
    env.mutable_shutdown()->set_reason("test over");
    orch_->send(env);
    auto rep = orch_->receive(5000ms);
    EXPECT_TRUE(rep && rep->has_shutdown_ack());
    thread_.join();
    EXPECT_EQ(exitCode_, 0);
  }
  pb::Envelope call(pb::Envelope env) {
    env.set_sequence(++seq_);
    orch_->send(env);
    auto rep = orch_->receive(5000ms);
    EXPECT_TRUE(rep.has_value());
    return rep ? *rep : pb::Envelope();
  }
  pb::Envelope advance(uint64_t w) {
    auto env = makeEnvelope(0);
    env.mutable_advance()->set_window(w);
    return call(env);
  }
  pb::Envelope configure() {
    auto env = makeEnvelope(0);
    env.mutable_configure()->mutable_dem();
    return call(env);
  }

  std::string endpoint_;
  std::unique_ptr<Channel> orch_;
  CountingHandler handler_;
  std::thread thread_;
  int exitCode_ = -1;
  uint64_t seq_ = 0;
};

}  // namespace

TEST_F(RuntimeFixture, AdvanceBeforeConfigureIsUnexpected) {
  auto rep = advance(0);
  ASSERT_TRUE(rep.has_error());
  EXPECT_EQ(rep.error().code(), pb::ERROR_CODE_UNEXPECTED);
  EXPECT_EQ(rep.reply_to(), seq_);
}

TEST_F(RuntimeFixture, WindowsMustComeInOrder) {
  EXPECT_TRUE(configure().has_configure_done());
  EXPECT_TRUE(advance(0).has_advance_done());
  auto rep = advance(5);
  ASSERT_TRUE(rep.has_error());
  EXPECT_EQ(rep.error().code(), pb::ERROR_CODE_OUT_OF_ORDER);
  EXPECT_NE(rep.error().message().find("expected window 1"), std::string::npos);
  EXPECT_TRUE(advance(1).has_advance_done());
}

TEST_F(RuntimeFixture, StaleSequenceNumberIsOutOfOrder) {
  EXPECT_TRUE(configure().has_configure_done());
  auto env = makeEnvelope(seq_);  // reuses the last sequence number
  env.mutable_heartbeat()->set_nonce(1);
  orch_->send(env);
  auto rep = orch_->receive(5000ms);
  ASSERT_TRUE(rep && rep->has_error());
  EXPECT_EQ(rep->error().code(), pb::ERROR_CODE_OUT_OF_ORDER);
}

TEST_F(RuntimeFixture, GarbageIsAnsweredWithAnErrorAndTheServiceLivesOn) {
  Channel& ch = *orch_;
  ch.sendBytes(std::string("\xff\x00\x13garbage", 10));
  auto rep = ch.receive(5000ms);
  ASSERT_TRUE(rep && rep->has_error());
  EXPECT_EQ(rep->error().code(), pb::ERROR_CODE_MALFORMED);
  auto hb = makeEnvelope(0);
  hb.mutable_heartbeat()->set_nonce(77);
  auto ack = call(hb);
  ASSERT_TRUE(ack.has_heartbeat_ack());
  EXPECT_EQ(ack.heartbeat_ack().nonce(), 77u);
}

TEST_F(RuntimeFixture, WrongVersionIsRefusedNamingBoth) {
  auto env = makeEnvelope(++seq_);
  env.mutable_heartbeat();
  env.mutable_version()->set_major(kMajor + 5);
  orch_->send(env);
  auto rep = orch_->receive(5000ms);
  ASSERT_TRUE(rep && rep->has_error());
  EXPECT_EQ(rep->error().code(), pb::ERROR_CODE_VERSION_MISMATCH);
  EXPECT_NE(rep->error().message().find(std::to_string(kMajor + 5) + "." + std::to_string(kMinor)), std::string::npos);
}

TEST_F(RuntimeFixture, HandlerErrorsAreTypedAndBlockUntilRestore) {
  EXPECT_TRUE(configure().has_configure_done());
  for (uint64_t w = 0; w < 13; ++w) ASSERT_TRUE(advance(w).has_advance_done());
  auto rep = advance(13);
  ASSERT_TRUE(rep.has_error());
  EXPECT_EQ(rep.error().code(), pb::ERROR_CODE_PHYSICS);
  EXPECT_NE(rep.error().message().find("particle 7"), std::string::npos);
  rep = advance(13);
  ASSERT_TRUE(rep.has_error());
  EXPECT_EQ(rep.error().code(), pb::ERROR_CODE_UNEXPECTED);
  auto r = makeEnvelope(0);
  r.mutable_restore()->set_window(10);
  EXPECT_TRUE(call(r).has_restore_done());
  EXPECT_TRUE(advance(10).has_advance_done());
}

TEST_F(RuntimeFixture, RestoreMustMatchTheStoredWindow) {
  EXPECT_TRUE(configure().has_configure_done());
  auto r = makeEnvelope(0);
  r.mutable_restore()->set_window(11);  // the handler's state is at window 10
  auto rep = call(r);
  ASSERT_TRUE(rep.has_error());
  EXPECT_EQ(rep.error().code(), pb::ERROR_CODE_STATE_IO);
}

TEST_F(RuntimeFixture, RepliesAreNotAcceptedAsRequests) {
  auto env = makeEnvelope(++seq_);
  env.set_reply_to(3);
  env.mutable_advance_done();
  orch_->send(env);
  auto rep = orch_->receive(5000ms);
  ASSERT_TRUE(rep && rep->has_error());
  EXPECT_EQ(rep->error().code(), pb::ERROR_CODE_UNEXPECTED);
}
