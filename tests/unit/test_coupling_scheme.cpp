// The coupling schemes and the checkpoint fan-out against in-process fake peers
// (style.md lesson 1): order of the calls, which data each side receives in which window,
// the parallel scheme's one-window lag, and checkpoint requests. The fakes answer an
// Advance of window k with data tagged k: the DEM's particle ids are {1000 + k}, the
// fluid's sample ids {2000 + k}, so each test can read off where a message came from.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include "CouplingScheme.hpp"
#include "StateRequests.hpp"
#include "TestSupport.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"

using namespace cfddem;
using namespace cfddem::orch;
namespace pb = cfddem::v1;

namespace {

class FakePeer final : public CouplingPeer {
 public:
  using Responder = std::function<pb::Envelope(const pb::Envelope&)>;
  FakePeer(std::string name, std::vector<std::string>& events, Responder r)
      : name_(std::move(name)), events_(events), respond_(std::move(r)) {}
  const std::string& name() const override { return name_; }
  uint64_t send(pb::Envelope env) override {
    const uint64_t seq = next_++;
    env.set_sequence(seq);
    events_.push_back(name_ + ".send " + protocol::bodyName(env));
    requests_[seq] = env;
    received.push_back(env);
    return seq;
  }
  pb::Envelope await(uint64_t seq, const std::string& what, double) override {
    events_.push_back(name_ + ".await " + what);
    auto it = requests_.find(seq);
    if (it == requests_.end()) throw std::logic_error("await of a sequence never sent");
    auto rep = respond_(it->second);
    rep.set_reply_to(seq);
    requests_.erase(it);
    return rep;
  }
  std::vector<pb::Envelope> received;

 private:
  std::string name_;
  std::vector<std::string>& events_;
  Responder respond_;
  uint64_t next_ = 1;
  std::map<uint64_t, pb::Envelope> requests_;
};

pb::Envelope demAdvance(const pb::Envelope& req) {
  auto rep = protocol::makeReply(req);
  const uint64_t k = req.advance().window();
  auto* d = rep.mutable_advance_done();
  d->set_window(k);
  d->mutable_particles()->add_id(1000 + k);
  d->mutable_particles()->add_radius(1e-6);
  protocol::addScalar(*d->mutable_diagnostics(), "dem_window", static_cast<double>(k));
  return rep;
}

pb::Envelope fluidAdvance(const pb::Envelope& req) {
  auto rep = protocol::makeReply(req);
  const uint64_t k = req.advance().window();
  auto* d = rep.mutable_advance_done();
  d->set_window(k);
  d->mutable_samples()->add_id(2000 + k);
  protocol::addScalar(*d->mutable_diagnostics(), "fluid_window", static_cast<double>(k));
  return rep;
}

// Ids in what a side received in its request of window k.
std::vector<uint64_t> samplesIn(const pb::Envelope& e) {
  return {e.advance().samples().id().begin(), e.advance().samples().id().end()};
}
std::vector<uint64_t> particlesIn(const pb::Envelope& e) {
  return {e.advance().particles().id().begin(), e.advance().particles().id().end()};
}
using Ids = std::vector<uint64_t>;

}  // namespace

TEST(CouplingScheme, FactoryKnowsBothSchemesAndRefusesOthers) {
  EXPECT_EQ(makeCouplingScheme("serial", 1e-8)->name(), "serial");
  EXPECT_EQ(makeCouplingScheme("parallel", 1e-8)->name(), "parallel");
  EXPECT_THROW(makeCouplingScheme("implicit", 1e-8), std::invalid_argument);
}

TEST(CouplingScheme, SerialRunsDemThenFluidWithThisWindowsParticles) {
  std::vector<std::string> ev;
  FakePeer dem("dem", ev, demAdvance), fluid("fluid", ev, fluidAdvance);
  SerialScheme s(2e-8);
  ExchangeState ex;
  for (uint64_t k = 0; k < 3; ++k) {
    WindowTiming t;
    const auto r = s.advance(k, fluid, dem, ex, t);
    EXPECT_EQ(protocol::scalar(r.dem, "dem_window", -1), static_cast<double>(k));
    EXPECT_EQ(protocol::scalar(r.fluid, "fluid_window", -1), static_cast<double>(k));
    EXPECT_EQ(r.particles, 1u);
  }
  // DEM first, awaited before the fluid is asked: Gauss-Seidel.
  const std::vector<std::string> one{"dem.send advance", "dem.await advance of window 0", "fluid.send advance",
                                     "fluid.await advance of window 0"};
  ASSERT_EQ(ev.size(), 12u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(ev[i], one[i]);
  // Window k: the DEM gets the fluid samples of window k - 1 (none in window 0), the fluid
  // the DEM particles of window k itself.
  ASSERT_EQ(dem.received.size(), 3u);
  EXPECT_EQ(samplesIn(dem.received[0]), Ids{});
  EXPECT_EQ(samplesIn(dem.received[1]), Ids{2000});
  EXPECT_EQ(samplesIn(dem.received[2]), Ids{2001});
  EXPECT_EQ(particlesIn(fluid.received[0]), Ids{1000});
  EXPECT_EQ(particlesIn(fluid.received[2]), Ids{1002});
  EXPECT_TRUE(particlesIn(dem.received[1]).empty()) << "the DEM is sent no particles";
  EXPECT_TRUE(samplesIn(fluid.received[1]).empty()) << "the fluid is sent no samples";
  // Carried to the next window (the checkpointed exchange state): the last fluid samples.
  EXPECT_EQ(Ids(ex.samplesForDem.id().begin(), ex.samplesForDem.id().end()), Ids{2002});
  EXPECT_EQ(ex.particlesForFluid.id_size(), 0);
  // The window's time is derived from its integer number.
  const auto& a = fluid.received[2].advance();
  EXPECT_EQ(a.window(), 2u);
  EXPECT_EQ(a.time(), 2.0 * 2e-8);
}

TEST(CouplingScheme, ParallelSendsBothBeforeAwaitingAndLagsTheParticlesOneWindow) {
  std::vector<std::string> ev;
  FakePeer dem("dem", ev, demAdvance), fluid("fluid", ev, fluidAdvance);
  ParallelScheme s(1e-8);
  ExchangeState ex;
  for (uint64_t k = 0; k < 3; ++k) {
    WindowTiming t;
    const auto r = s.advance(k, fluid, dem, ex, t);
    EXPECT_EQ(protocol::scalar(r.dem, "dem_window", -1), static_cast<double>(k));
    EXPECT_EQ(r.particles, 1u);
  }
  // Both requests go out before either reply is awaited: the services compute at once.
  const std::vector<std::string> one{"dem.send advance", "fluid.send advance", "dem.await advance of window 0",
                                     "fluid.await advance of window 0"};
  ASSERT_EQ(ev.size(), 12u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(ev[i], one[i]);
  // Jacobi: both sides use the other's data of window k - 1.
  EXPECT_EQ(particlesIn(fluid.received[0]), Ids{});
  EXPECT_EQ(particlesIn(fluid.received[1]), Ids{1000});
  EXPECT_EQ(particlesIn(fluid.received[2]), Ids{1001});
  EXPECT_EQ(samplesIn(dem.received[0]), Ids{});
  EXPECT_EQ(samplesIn(dem.received[2]), Ids{2001});
  // Both lagged data sets are exchange state (written to the checkpoint).
  EXPECT_EQ(Ids(ex.particlesForFluid.id().begin(), ex.particlesForFluid.id().end()), Ids{1002});
  EXPECT_EQ(Ids(ex.samplesForDem.id().begin(), ex.samplesForDem.id().end()), Ids{2002});
}

TEST(CouplingScheme, ParallelResumesFromRestoredExchangeState) {
  // After a restore the exchange state read from the checkpoint is what window k receives.
  std::vector<std::string> ev;
  FakePeer dem("dem", ev, demAdvance), fluid("fluid", ev, fluidAdvance);
  ParallelScheme s(1e-8);
  ExchangeState ex;
  ex.particlesForFluid.add_id(1006);
  ex.samplesForDem.add_id(2006);
  WindowTiming t;
  s.advance(7, fluid, dem, ex, t);
  EXPECT_EQ(particlesIn(fluid.received[0]), Ids{1006});
  EXPECT_EQ(samplesIn(dem.received[0]), Ids{2006});
}

namespace {
FakePeer::Responder checkpointWriter(const std::string& file) {
  return [file](const pb::Envelope& req) {
    auto rep = protocol::makeReply(req);
    if (!req.has_checkpoint()) return protocol::makeError(&req, pb::ERROR_CODE_UNEXPECTED, "not a checkpoint");
    const std::string path = req.checkpoint().directory() + "/" + file;
    FILE* f = std::fopen(path.c_str(), "w");
    if (f) std::fclose(f);
    rep.mutable_checkpoint_done()->set_window(req.checkpoint().window());
    rep.mutable_checkpoint_done()->add_files(file);
    return rep;
  };
}
}  // namespace

TEST(CheckpointRequests, BothPeersAreAskedBeforeEitherReplyIsAwaited) {
  test::TempDir dir("ckpt-req");
  std::vector<std::string> ev;
  FakePeer fluid("fluid", ev, checkpointWriter("fluid.h5")), dem("dem", ev, checkpointWriter("dem.h5"));
  const auto files = requestCheckpoint({&fluid, &dem}, 42, dir.path());
  const std::vector<std::string> want{"fluid.send checkpoint", "dem.send checkpoint",
                                      "fluid.await checkpoint at window 42", "dem.await checkpoint at window 42"};
  EXPECT_EQ(ev, want);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], std::vector<std::string>{"fluid.h5"});
  EXPECT_EQ(files[1], std::vector<std::string>{"dem.h5"});
  EXPECT_EQ(fluid.received[0].checkpoint().window(), 42u);
  EXPECT_EQ(dem.received[0].checkpoint().directory(), dir.path());
}

TEST(CheckpointRequests, AFileThePeerDidNotWriteIsAServiceFailure) {
  test::TempDir dir("ckpt-req");
  std::vector<std::string> ev;
  FakePeer fluid("fluid", ev, checkpointWriter("fluid.h5"));
  FakePeer liar("dem", ev, [](const pb::Envelope& req) {
    auto rep = protocol::makeReply(req);
    rep.mutable_checkpoint_done()->add_files("never_written.h5");
    return rep;
  });
  try {
    requestCheckpoint({&fluid, &liar}, 3, dir.path());
    FAIL() << "expected a ServiceFailure";
  } catch (const ServiceFailure& f) {
    EXPECT_EQ(f.service(), "dem");
    EXPECT_TRUE(f.retryable());
    EXPECT_NE(std::string(f.what()).find("never_written.h5"), std::string::npos) << f.what();
  }
}

TEST(CheckpointRequests, RestoreOfAnotherWindowIsAServiceFailure) {
  std::vector<std::string> ev;
  FakePeer dem("dem", ev, [](const pb::Envelope& req) {
    auto rep = protocol::makeReply(req);
    rep.mutable_restore_done()->set_window(req.restore().window() + 1);
    return rep;
  });
  EXPECT_THROW(requestRestore(dem, 10, "/nonexistent", {"dem.h5"}, 1.0), ServiceFailure);
  ASSERT_EQ(dem.received.size(), 1u);
  EXPECT_EQ(dem.received[0].restore().files(0), "dem.h5");
  EXPECT_EQ(dem.received[0].restore().window(), 10u);
}
