// fluid_service as a separate process through the protocol against mock_dem: a run
// completes with particles coupled to the flow, diagnostics and field snapshots are written,
// a restart from a checkpoint ends bit-identical to the straight run, and bad input is
// answered with an error naming what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "cfddem/fluid/FluidService.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "XdmfCheck.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Sha256.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string caseFile() { return test::sourceDir() + "/tests/integration/cases/fluid_with_mock_dem.yaml"; }

test::ProcessResult run(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{test::bin("orchestrator"), "run", caseFile(), "--out", out, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return test::runProcess(argv, 240s);
}
}  // namespace

TEST(FluidService, RunsAgainstTheMockDemAndRestartsBitIdentically) {
  test::TempDir dir("fluid-service");
  const std::string a = dir / "straight";
  auto r = run(a);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto s = nlohmann::json::parse(test::slurp(a + "/summary.json"));
  const auto& d = s["final_diagnostics"];
  EXPECT_EQ(d["dem/generated"].get<double>(), 40.0);
  const double dp = d["fluid/pressure_drop"].get<double>();
  // Clean-bed pressure drop of this geometry on the 12 x 12 x 36 grid is a few hundred Pa
  // (939.9 Pa on the benchmark's 29 x 29 x 86 grid); particles add a little.
  EXPECT_GT(dp, 100.0);
  EXPECT_LT(dp, 3000.0);
  EXPECT_LT(d["fluid/continuity_residual"].get<double>(), 1e-6);
  EXPECT_GT(d["fluid/particles"].get<double>(), 0.0);
  EXPECT_LT(d["fluid/min_void_fraction"].get<double>(), 1.0);  // particles are in the fluid
  EXPECT_GT(d["fluid/min_void_fraction"].get<double>(), 0.2);
  const double impulse = d["fluid/momentum_exchanged_z"].get<double>();
  EXPECT_TRUE(std::isfinite(impulse) && impulse != 0.0) << impulse;  // two-way coupling happened
  int items = 0;
  auto problems = test::checkXdmf(a + "/snapshots/fluid.xdmf", &items);
  EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems.front());
  EXPECT_GT(items, 0);

  const std::string b = dir / "restarted";
  auto r2 = run(b, {"--restart", a + "/checkpoints/200"});
  ASSERT_EQ(r2.exitCode, 0) << r2.output;
  std::string report;
  EXPECT_TRUE(test::h5Identical(a + "/final/fluid.h5", b + "/final/fluid.h5", &report)) << report;
  EXPECT_EQ(sha256File(a + "/final/fluid.h5"), sha256File(b + "/final/fluid.h5"));
}

TEST(FluidService, MalformedParticleArraysAreRefusedBeforeTheServiceAndLoseNothing) {
  // The decoder checks the array lengths of every message (Codec.cpp), so a service sees
  // only consistent arrays; a refused window changes nothing in the service.
  const auto rc = orch::loadRunConfig(caseFile()).fluidConfigure;
  fluid::FluidService svc;
  protocol::pb::ConfigureDone done;
  svc.configure(rc, done);
  protocol::pb::Envelope env = protocol::makeEnvelope(1);
  auto* p = env.mutable_advance()->mutable_particles();
  p->add_id(1);
  p->add_position(1e-6);  // one coordinate instead of three
  p->add_radius(0.5e-6);
  try {
    const std::string bytes = protocol::encode(env);
    protocol::decode(bytes.data(), bytes.size());
    FAIL() << "decoded a particle with one coordinate";
  } catch (const protocol::ProtocolError& e) {
    EXPECT_EQ(e.code(), protocol::pb::ERROR_CODE_MALFORMED);
    EXPECT_NE(std::string(e.what()).find("particles.position has 1 entries, expected 3"), std::string::npos) << e.what();
  }
  // A non-finite value passes the decoder and is the service's to refuse, naming it.
  protocol::pb::Advance a;
  a.set_window(0);
  auto* q = a.mutable_particles();
  q->add_id(1);
  for (double x : {1e-5, 1e-5, std::nan("")}) q->add_position(x);
  for (int c = 0; c < 3; ++c) q->add_velocity(0.0);
  q->add_radius(0.5e-6);
  protocol::pb::AdvanceDone out;
  try {
    svc.advance(a, out);
    FAIL() << "accepted a particle at a non-finite position";
  } catch (const protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), protocol::pb::ERROR_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("non-finite position"), std::string::npos) << e.what();
  }
  // Nothing was lost: the next, well-formed window is accepted.
  protocol::pb::Advance ok;
  ok.set_window(0);
  EXPECT_NO_THROW(svc.advance(ok, out));
}

// The drag parameters arrive by name in the registry's order; a Configure whose list does
// not match the law's row (or names an unknown law) is refused naming what was expected,
// and one that lacks the momentum iteration limit is incomplete (the service keeps no
// defaults).
TEST(FluidService, DragParametersMustMatchTheRegistryRow) {
  const auto good = orch::loadRunConfig(caseFile()).fluidConfigure;
  ASSERT_EQ(good.fluid().drag().law(), "gidaspow");
  auto expectRefused = [](const protocol::pb::Configure& c, const std::string& what) {
    fluid::FluidService svc;
    protocol::pb::ConfigureDone done;
    try {
      svc.configure(c, done);
      FAIL() << "accepted: " << what;
    } catch (const protocol::ServiceError& e) {
      EXPECT_EQ(e.code(), protocol::pb::ERROR_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto swapped = good;
  swapped.mutable_fluid()->mutable_drag()->mutable_parameters()->SwapElements(0, 2);
  expectRefused(swapped, "expected [switch, wen_yu_coefficient, wen_yu_exponent] in this order");
  auto otherLaw = good;
  otherLaw.mutable_fluid()->mutable_drag()->set_law("stokes");
  expectRefused(otherLaw, "for law stokes; expected no parameters");
  auto unknown = good;
  unknown.mutable_fluid()->mutable_drag()->set_law("ergun");
  expectRefused(unknown, "fluid.drag.law: unknown 'ergun'");
  auto guessOrder = good;
  guessOrder.mutable_fluid()->set_pressure_guess_order(3);
  expectRefused(guessOrder, "fluid.solver.pressure_guess_order: expected 0, 1 or 2, got 3");
  auto incomplete = good;
  incomplete.mutable_fluid()->clear_momentum_fallback_iterations();
  expectRefused(incomplete, "fluid.momentum_fallback_iterations");
  fluid::FluidService svc;
  protocol::pb::ConfigureDone done;
  EXPECT_NO_THROW(svc.configure(good, done));
}

// A state whose stored setup lacks a field (as one written by protocol 1.x lacks the setup
// enums) is refused naming the field, not guessed: such checkpoints need a rerun (README).
// Removing a field from a fresh state's /setup gives such a state.
TEST(FluidService, AStateWhoseStoredSetupLacksAFieldIsRefusedNamingIt) {
  const auto rc = orch::loadRunConfig(caseFile()).fluidConfigure;
  test::TempDir dir("fluid-old-state");
  fluid::FluidService svc;
  protocol::pb::ConfigureDone done;
  svc.configure(rc, done);
  const auto files = svc.writeState(dir.path(), 0);
  const std::string path = dir / "fluid.h5";
  {
    protocol::pb::Configure stored;
    {
      Hdf5File f(path, Hdf5File::Mode::ReadOnly);
      ASSERT_TRUE(stored.ParseFromString(f.readBytes("/setup")));
    }
    ASSERT_TRUE(stored.fluid().has_pressure_guess_order());
    stored.mutable_fluid()->clear_pressure_guess_order();
    const hid_t h = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(h, 0);
    ASSERT_GE(H5Ldelete(h, "/setup", H5P_DEFAULT), 0);
    H5Fclose(h);
    Hdf5File f(path, Hdf5File::Mode::ReadWrite);
    f.writeBytes("/setup", stored.SerializeAsString());
  }
  fluid::FluidService back;
  try {
    back.readState(dir.path(), files);
    FAIL() << "restored a state whose setup lacks pressure_guess_order";
  } catch (const protocol::ServiceError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.pressure_guess_order"), std::string::npos) << e.what();
  }
}

// A restart runs on the thread count of the configuration it is started with, not the one
// the checkpoint was written with (a sweep restarts a case on one thread to run two at once):
// the count is how the run uses the machine, and the state is the same bits for every count
// (FluidThreads). Restored without a configure first, the service takes the checkpoint's.
TEST(FluidService, ARestoredStateRunsOnTheConfiguredThreadCount) {
  auto written = orch::loadRunConfig(caseFile()).fluidConfigure;
  written.mutable_fluid()->set_threads(2);
  test::TempDir dir("fluid-threads-state");
  std::vector<std::string> files;
  {
    fluid::FluidService svc;
    protocol::pb::ConfigureDone done;
    svc.configure(written, done);
    ASSERT_EQ(svc.solver()->params().threads, 2);
    files = svc.writeState(dir.path(), 0);
  }
  auto now = written;
  now.mutable_fluid()->set_threads(1);
  fluid::FluidService back;
  protocol::pb::ConfigureDone done;
  back.configure(now, done);
  ASSERT_EQ(back.solver()->params().threads, 1);
  back.readState(dir.path(), files);
  EXPECT_EQ(back.solver()->params().threads, 1) << "the running configuration's count";
  fluid::FluidService cold;
  cold.readState(dir.path(), files);
  EXPECT_EQ(cold.solver()->params().threads, 2) << "no configure: the checkpoint's count";
}

// The same end to end: a run on two fluid threads, restarted from its checkpoint with the
// config changed to one thread, needs no --force (the thread count is not in the config
// hash) and ends with the same state, bit for bit (the stored setup aside, which records the
// count each run used).
TEST(FluidService, ARestartOnOneThreadContinuesATwoThreadRunBitIdentically) {
  test::TempDir dir("fluid-threads-restart");
  const std::string two = dir / "two.yaml", one = dir / "one.yaml";
  test::writeCase(caseFile(), {{"fluid.solver.threads", "2"}}, two);
  test::writeCase(caseFile(), {{"fluid.solver.threads", "1"}}, one);
  const std::string a = dir / "straight", b = dir / "restarted";
  auto r = test::runProcess({test::bin("orchestrator"), "run", two, "--out", a, "--quiet"}, 240s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto r2 = test::runProcess(
      {test::bin("orchestrator"), "run", one, "--out", b, "--quiet", "--restart", a + "/checkpoints/200"}, 240s);
  ASSERT_EQ(r2.exitCode, 0) << r2.output;
  EXPECT_FALSE(test::contains(r2.output, "different configuration")) << r2.output;
  auto d = test::runProcess({"/usr/bin/h5diff", "-r", "--exclude-path", "/setup", a + "/final/fluid.h5",
                             b + "/final/fluid.h5"},
                            60s);
  EXPECT_EQ(d.exitCode, 0) << d.output;
  protocol::pb::Configure stored;
  Hdf5File f(b + "/final/fluid.h5", Hdf5File::Mode::ReadOnly);
  ASSERT_TRUE(stored.ParseFromString(f.readBytes("/setup")));
  EXPECT_EQ(stored.fluid().threads(), 1u) << "the restarted run ran on the count it was given";
}
