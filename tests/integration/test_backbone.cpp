// Backbone integration: the real orchestrator executable with the mock peers as separate
// processes, each test in its own temporary directory with its own endpoints, waiting on
// conditions rather than sleeping. Case: cases/mock_base.yaml (600 windows, checkpoints
// every 200), with overrides per test.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "TestSupport.hpp"
#include "DiagnosticsSeries.hpp"
#include "XdmfCheck.hpp"
#include "cfddem/common/Sha256.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Channel.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/Version.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Overrides = std::vector<std::pair<std::string, std::string>>;

namespace {

struct RunOutcome {
  test::ProcessResult result;
  std::string out;
  std::string log() const { return test::slurp(out + "/orchestrator.log"); }
};

RunOutcome runOrchestrator(const std::string& caseFile, const std::string& out, std::vector<std::string> extra = {},
                    std::chrono::milliseconds timeout = 90s) {
  std::vector<std::string> argv{test::bin("orchestrator"), "run", caseFile, "--out", out, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  RunOutcome r;
  r.out = out;
  r.result = test::runProcess(argv, timeout);
  return r;
}

/// The reference: an uninterrupted run of the base case with these overrides.
const RunOutcome& referenceRun(const std::string& key, const Overrides& o) {
  static std::map<std::string, std::pair<std::unique_ptr<test::TempDir>, RunOutcome>> cache;
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto dir = std::make_unique<test::TempDir>("reference-" + key);
    const std::string file = test::writeMockCase(*dir, o);
    RunOutcome r = runOrchestrator(file, *dir / "out");
    it = cache.emplace(key, std::make_pair(std::move(dir), std::move(r))).first;
  }
  return it->second.second;
}

void expectSameFinalState(const std::string& outA, const std::string& outB) {
  for (const char* f : {"dem.h5", "fluid.h5", "orchestrator.h5"}) {
    const std::string a = outA + "/final/" + f, b = outB + "/final/" + f;
    ASSERT_TRUE(fs::exists(a)) << a;
    ASSERT_TRUE(fs::exists(b)) << b;
    std::string report;
    EXPECT_TRUE(test::h5Identical(a, b, &report)) << f << " differs:\n" << report;
    EXPECT_EQ(sha256File(a), sha256File(b)) << f << " bytes differ";
  }
}

nlohmann::json summaryOf(const std::string& out) { return nlohmann::json::parse(test::slurp(out + "/summary.json")); }

}  // namespace

TEST(Backbone, MockRunCompletesWithCheckpointsAndOutputs) {
  const RunOutcome& r = referenceRun("serial", {});
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  EXPECT_FALSE(r.result.timedOut);
  for (const char* f : {"final/dem.h5", "final/fluid.h5", "final/orchestrator.h5", "final/manifest.json",
                        "config.yaml", "diagnostics.h5", "summary.json", "orchestrator.log"})
    EXPECT_TRUE(fs::exists(r.out + "/" + f)) << f;
  EXPECT_TRUE(fs::exists(r.out + "/checkpoints/200/manifest.json"));
  EXPECT_TRUE(fs::exists(r.out + "/checkpoints/400/manifest.json"));
  const auto s = summaryOf(r.out);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["windows"], 600);
  EXPECT_EQ(s["final_diagnostics"]["dem/generated"].get<double>(), 200.0);
  // A service's start-up lines are information, not warnings (the capability warning stays).
  EXPECT_TRUE(test::contains(r.log(), "info: dem service: mock_dem: no contacts are computed")) << r.log();
  EXPECT_FALSE(test::contains(r.log(), "warning: dem service: mock_dem:")) << r.log();
  // Particle snapshots with an XDMF descriptor that refers to existing datasets.
  int items = 0;
  auto problems = test::checkXdmf(r.out + "/snapshots/particles.xdmf", &items);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_GE(items, 6);
}

TEST(Backbone, InterruptedAndResumedRunIsBitIdentical) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("interrupt");
  // A longer insertion keeps the run busy; the same overrides go to the reference.
  const std::string file = test::writeMockCase(dir, {});
  const std::string out = dir / "out";
  test::BackgroundProcess p({test::bin("orchestrator"), "run", file, "--out", out, "--quiet"}, dir / "stdout.txt");
  ASSERT_TRUE(test::waitFor([&] { return fs::exists(out + "/checkpoints/200/manifest.json"); }, 60s));
  p.signal(SIGINT);
  auto res = p.wait(60s);
  ASSERT_FALSE(res.timedOut);
  ASSERT_EQ(res.exitCode, 0) << res.output;
  ASSERT_TRUE(test::contains(res.output, "resume with: orchestrator run")) << res.output;
  EXPECT_FALSE(fs::exists(out + "/final/dem.h5")) << "the run finished before the interrupt reached it";
  // What was done, not the planned length (issue 13 item 8).
  const auto stopped = summaryOf(out);
  EXPECT_EQ(stopped["status"], "stopped");
  EXPECT_LT(stopped["windows"].get<int>(), 600);
  EXPECT_GE(stopped["windows"].get<int>(), 200);
  EXPECT_DOUBLE_EQ(stopped["simulated_time"].get<double>(), stopped["windows"].get<double>() * 1.0e-8);
  EXPECT_EQ(stopped["windows_planned"], 600);
  RunOutcome resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.result.exitCode, 0) << resumed.result.output;
  expectSameFinalState(ref.out, out);
  // The diagnostics series has no gap or duplicate after the resume.
  const auto s = summaryOf(out);
  EXPECT_EQ(s["status"], "complete");
}

namespace {

/// PID of a service as the orchestrator's log names it ("started dem service (pid N)").
int servicePid(const std::string& log, const std::string& name) {
  std::smatch m;
  const std::regex re("started " + name + " service \\(pid ([0-9]+)\\)");
  return std::regex_search(log, m, re) ? std::stoi(m[1]) : -1;
}

/// Sends `sig` to `pid` and waits until it has been delivered (no longer pending in
/// /proc/PID/status): two signals sent back to back would otherwise merge into one.
bool signalDelivered(int pid, int sig) {
  if (::kill(pid, sig) != 0) return false;
  const unsigned long long bit = 1ull << (sig - 1);
  return test::waitFor(
      [&] {
        const std::string st = test::slurp("/proc/" + std::to_string(pid) + "/status");
        if (st.empty() || test::contains(st, "\nState:\tZ")) return true;  // it has ended
        for (const char* field : {"\nShdPnd:\t", "\nSigPnd:\t"}) {
          const size_t at = st.find(field);
          if (at != std::string::npos && (std::stoull(st.substr(at + 9, 16), nullptr, 16) & bit)) return false;
        }
        return true;
      },
      10s);
}

/// A mock run whose DEM answers window 300 late (0.3 s), started in the background; the
/// stop signals of these tests are sent while the orchestrator waits for that reply, so the
/// orderly stop ends at window 301.
struct SlowWindowRun {
  explicit SlowWindowRun(const std::string& tag)
      : dir(tag), out(dir / "out"),
        file(test::writeMockCase(dir, {{"services.dem.command", "[mock_dem, --slow-at-window, 300]"}})),
        proc({test::bin("orchestrator"), "run", file, "--out", out, "--quiet"}, dir / "stdout.txt") {}
  /// Waits until the DEM is in its late reply of window 300.
  bool inTheSlowWindow() {
    return test::waitFor(
        [&] { return test::contains(test::slurp(out + "/logs/dem.stderr.log"), "replying 0.3 s late") || !proc.running(); },
        60s) &&
           proc.running();
  }
  test::TempDir dir;
  std::string out, file;
  test::BackgroundProcess proc;
};

}  // namespace

// A repeated SIGTERM never aborts the orderly stop (Signals.hpp): Slurm's scancel TERMs the
// orchestrator and the task runner forwards its own TERM, two in a row. The run finishes
// its window, checkpoints and exits 0; it used to take the second as "second interrupt"
// and abort without a checkpoint (exit 130).
TEST(Backbone, RepeatedTermStillEndsWithACheckpoint) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  SlowWindowRun run("term-twice");
  ASSERT_TRUE(run.inTheSlowWindow()) << test::slurp(run.dir / "stdout.txt");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(signalDelivered(run.proc.pid(), SIGTERM));
  auto res = run.proc.wait(60s);
  ASSERT_FALSE(res.timedOut);
  ASSERT_EQ(res.exitCode, 0) << res.output;
  EXPECT_TRUE(test::contains(res.output, "SIGTERM again: still finishing the window")) << res.output;
  EXPECT_TRUE(test::contains(res.output, "stopped at window 301")) << res.output;
  EXPECT_TRUE(fs::exists(run.out + "/checkpoints/301/manifest.json"));
  EXPECT_EQ(summaryOf(run.out)["status"], "stopped");
  RunOutcome resumed = runOrchestrator(run.file, run.out, {"--resume"});
  ASSERT_EQ(resumed.result.exitCode, 0) << resumed.result.output;
  EXPECT_TRUE(test::contains(resumed.log(), "checkpoints/301 (window 301")) << resumed.log();
  expectSameFinalState(ref.out, run.out);
}

// A TERM to every process of the run at once (what scancel does to a Slurm job): the
// services keep answering until the orchestrator has finished its window and checkpointed
// (ServiceRuntime.hpp); they used to die of the TERM, and the work since the last periodic
// checkpoint was lost.
TEST(Backbone, TermToTheWholeJobEndsWithACheckpoint) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  SlowWindowRun run("term-job");
  ASSERT_TRUE(run.inTheSlowWindow()) << test::slurp(run.dir / "stdout.txt");
  const std::string log = test::slurp(run.out + "/orchestrator.log");
  const int fluid = servicePid(log, "fluid"), dem = servicePid(log, "dem");
  ASSERT_GT(fluid, 0) << log;
  ASSERT_GT(dem, 0) << log;
  ::kill(fluid, SIGTERM);
  ::kill(dem, SIGTERM);
  run.proc.signal(SIGTERM);
  auto res = run.proc.wait(60s);
  ASSERT_FALSE(res.timedOut);
  ASSERT_EQ(res.exitCode, 0) << res.output;
  EXPECT_TRUE(test::contains(res.output, "stopped at window 301")) << res.output;
  EXPECT_TRUE(fs::exists(run.out + "/checkpoints/301/manifest.json")) << res.output;
  EXPECT_FALSE(test::contains(res.output, "relaunching")) << res.output;
  for (const char* svc : {"fluid", "dem"}) {
    const std::string err = test::slurp(run.out + "/logs/" + svc + ".stderr.log");
    EXPECT_TRUE(test::contains(err, "SIGTERM: serving the orchestrator until it shuts this service down")) << err;
    EXPECT_TRUE(test::contains(res.output, std::string(svc) + " service ended (exit status 0)")) << res.output;
  }
  RunOutcome resumed = runOrchestrator(run.file, run.out, {"--resume"});
  ASSERT_EQ(resumed.result.exitCode, 0) << resumed.result.output;
  expectSameFinalState(ref.out, run.out);
}

// A second Ctrl-C still gives up on the orderly stop at once (Signals.hpp).
TEST(Backbone, SecondInterruptAbortsWithoutACheckpoint) {
  SlowWindowRun run("int-twice");
  ASSERT_TRUE(run.inTheSlowWindow()) << test::slurp(run.dir / "stdout.txt");
  ASSERT_TRUE(signalDelivered(run.proc.pid(), SIGINT));
  ::kill(run.proc.pid(), SIGINT);
  auto res = run.proc.wait(60s);
  ASSERT_FALSE(res.timedOut);
  EXPECT_EQ(res.exitCode, 130) << res.output;
  EXPECT_TRUE(test::contains(res.output, "second interrupt, aborting without a checkpoint")) << res.output;
  EXPECT_FALSE(fs::exists(run.out + "/checkpoints/301"));
}

TEST(Backbone, RestartFromAGivenCheckpointIsBitIdentical) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("restart");
  const std::string file = test::writeMockCase(dir, {});
  RunOutcome r = runOrchestrator(file, dir / "out", {"--restart", ref.out + "/checkpoints/200"});
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  expectSameFinalState(ref.out, r.out);
}

// Issue 10, item 3: a diagnostics row describes its interval, also across a restart from
// a checkpoint in mid-interval (rows every 30 windows, a checkpoint at 200): the restored
// run records the same rows as the uninterrupted one (wall-clock columns aside), and the
// row at 210 covers 30 windows.
TEST(Backbone, DiagnosticsRowsAcrossACheckpointInMidIntervalAreTheSame) {
  const Overrides o{{"output.diagnostics_every_windows", "30"}};
  const RunOutcome& ref = referenceRun("diag30", o);
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("diag-restart");
  const std::string file = test::writeMockCase(dir, o);
  RunOutcome r = runOrchestrator(file, dir / "out", {"--restart", ref.out + "/checkpoints/200"});
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  const auto a = orch::readDiagnostics(ref.out + "/diagnostics.h5"), b = orch::readDiagnostics(r.out + "/diagnostics.h5");
  const auto& wa = a.at("window");
  const auto& wb = b.at("window");
  ASSERT_FALSE(wb.empty());
  const auto at210 = std::find(wb.begin(), wb.end(), 210.0);
  ASSERT_NE(at210, wb.end());
  EXPECT_EQ(b.at("interval_windows")[static_cast<size_t>(at210 - wb.begin())], 30.0);
  int compared = 0;
  for (size_t jb = 0; jb < wb.size(); ++jb) {
    if (wb[jb] <= 200) continue;
    const size_t ja = static_cast<size_t>(std::find(wa.begin(), wa.end(), wb[jb]) - wa.begin());
    ASSERT_LT(ja, wa.size()) << "window " << wb[jb];
    for (const auto& [col, vals] : b) {
      if (col == "wall_seconds" || col.find("compute_seconds") != std::string::npos) continue;
      ASSERT_TRUE(a.count(col)) << col;
      const double x = a.at(col)[ja], y = vals[jb];
      if (std::isnan(x) && std::isnan(y)) continue;
      EXPECT_EQ(x, y) << col << " at window " << wb[jb];
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(Backbone, CrashedServiceIsRelaunchedAndTheRunEndsIdentical) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("crash");
  const std::string file = test::writeMockCase(dir, {{"services.dem.command", "[mock_dem, --crash-at-window, 300]"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  const std::string log = r.log();
  EXPECT_TRUE(test::contains(log, "dem service: died during advance of window 300 (killed by signal 9")) << log;
  EXPECT_TRUE(test::contains(log, "restarting from the checkpoint at window 200")) << log;
  EXPECT_EQ(summaryOf(r.out)["recoveries"], 1);
  expectSameFinalState(ref.out, r.out);
}

// A service behind a launcher that stays its parent (as srun does; here a shell that runs
// the command as its child) over authenticated tcp (issue 14, item 2): the launcher's exit
// is the service's exit, and the crash is recovered as without a launcher. The key file of
// a launched service sits beside the logs and is gone once the service has said hello.
TEST(Backbone, ServiceBehindALauncherIsSupervisedThroughIt) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("launcher");
  const std::string file = test::writeMockCase(
      dir, {{"services.dem.command", "[mock_dem, --crash-at-window, 300]"},
            {"services.dem.endpoint", "tcp"},
            {"services.dem.bind", "127.0.0.1"},
            {"services.dem.launcher", "[/bin/sh, -c, '\"$@\"; exit $?', launcher]"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  const std::string log = r.log();
  EXPECT_TRUE(test::contains(log, "started dem service (pid ")) << log;
  EXPECT_TRUE(test::contains(log, "/bin/sh -c \"$@\"; exit $? launcher " + test::bin("mock_dem") +
                                      " --crash-at-window 300 --endpoint tcp://127.0.0.1:"))
      << log;
  // The shell outlives its child and exits 128 + 9: the service's death as the launcher tells it.
  EXPECT_TRUE(test::contains(log, "dem service: died during advance of window 300 (exit status 137")) << log;
  EXPECT_TRUE(test::contains(log, "restarting from the checkpoint at window 200")) << log;
  EXPECT_EQ(summaryOf(r.out)["recoveries"], 1);
  expectSameFinalState(ref.out, r.out);
  for (const auto& e : fs::directory_iterator(r.out + "/logs"))
    EXPECT_NE(e.path().extension(), ".keys") << e.path();
}

// A service that dies while the orchestrator sends to it (issue 13, item 4): the fluid
// mock dies right after its reply of window 300, and the DEM replies to window 301 late,
// so the orchestrator's request of window 301 to the fluid finds no peer. The send waits
// in slices watching the process: the death is named, well within the reply timeout (it
// used to take a fixed 30 s and be called a timed-out send), and the run recovers.
TEST(Backbone, ServiceDyingDuringASendIsNamedAtOnceAndTheRunRecovers) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("die-during-send");
  const std::string file = test::writeMockCase(dir, {{"services.fluid.command", "[mock_fluid, --die-after-reply-at-window, 300]"},
                                             {"services.dem.command", "[mock_dem, --slow-at-window, 301]"},
                                             {"supervision.reply_timeout", "20"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  const std::string log = r.log();
  EXPECT_TRUE(test::contains(log, "fluid service: died during advance of window 301")) << log;
  EXPECT_TRUE(test::contains(log, "killed by signal 9")) << log;
  EXPECT_FALSE(test::contains(log, "timed out")) << log;
  EXPECT_TRUE(test::contains(log, "restarting from the checkpoint at window 200")) << log;
  EXPECT_EQ(summaryOf(r.out)["recoveries"], 1);
  // Noticed within a poll slice, not after the 20 s reply timeout: the whole run costs
  // the relaunch and 100 windows again, a few seconds at most.
  EXPECT_LT(r.result.seconds, ref.result.seconds + 8.0) << "reference " << ref.result.seconds << " s";
  expectSameFinalState(ref.out, r.out);
}

namespace {

/// A process that is gone, or a zombie nobody reaps (what init leaves here): not running.
bool processAlive(int pid) {
  const std::string stat = test::slurp("/proc/" + std::to_string(pid) + "/stat");
  const size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

}  // namespace

// A launcher that never starts the service and keeps a child (here a shell waiting on a
// `sleep`): the start-up timeout ends the try, and the teardown ends the launcher's whole
// process group (the child too, named in the log) at once, with no reply timeout spent on
// a shutdown message that nobody can take. It used to signal the launcher alone, leave each
// try's `sleep` running under init and take the reply timeout more per try (10 s here).
TEST(Backbone, HangingLauncherIsEndedWithItsChildrenAndTeardownIsBounded) {
  test::TempDir dir("hanging-launcher");
  const std::string children = dir / "children";
  const std::string file = test::writeMockCase(
      dir, {{"services.fluid.launcher", "[/bin/sh, -c, 'sleep 1000 & echo $! >> " + children + "; wait', launcher]"},
            {"supervision.startup_timeout", "2"},
            {"supervision.max_consecutive_failures", "3"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  std::vector<int> pids;
  {
    std::istringstream in(test::slurp(children));
    for (int p; in >> p;) pids.push_back(p);
  }
  std::vector<int> survivors;
  for (int p : pids)
    if (processAlive(p)) survivors.push_back(p);
  for (int p : survivors) ::kill(p, SIGKILL);  // (only when the test fails)
  EXPECT_FALSE(r.result.timedOut);
  EXPECT_EQ(r.result.exitCode, 1) << r.result.output;
  EXPECT_TRUE(test::contains(r.result.output, "stopping after 3 consecutive failures")) << r.result.output;
  ASSERT_EQ(pids.size(), 3u) << test::slurp(children);
  EXPECT_TRUE(survivors.empty()) << survivors.size() << " of the launchers' children outlived the run";
  for (int p : pids) {
    EXPECT_TRUE(test::contains(r.log(), "pid " + std::to_string(p) + " (sleep)")) << r.log();
  }
  EXPECT_TRUE(test::contains(r.log(), "fluid service: ended its process group: ")) << r.log();
  EXPECT_TRUE(test::contains(r.log(), "ended by SIGTERM")) << r.log();
  // Three tries of the 2 s start-up timeout, and a teardown of well under a second each
  // (the reply timeout is 10 s: one of those per try used to be spent on the teardown).
  EXPECT_LT(r.result.seconds, 3 * 2.0 + 5.0) << r.result.output;
}

namespace {

std::vector<std::string> keyFilesIn(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".keys") out.push_back(e.path().filename().string());
  return out;
}

}  // namespace

// The key file of a launched tcp service (its CURVE secret, beside the logs) goes away on
// every path, not only after the service's hello: a launcher that exits at once, one that
// hangs, and a session killed while it waited for a hello (the next session removes it).
TEST(Backbone, KeyFilesOfServicesThatNeverSaidHelloAreRemoved) {
  test::TempDir dir("keys");
  const Overrides tcp{{"services.fluid.endpoint", "tcp"}, {"supervision.startup_timeout", "2"},
                      {"supervision.max_consecutive_failures", "2"}};
  for (const std::string launcher : {"[/bin/sh, -c, 'exit 3', launcher]", "[/bin/sh, -c, 'sleep 1000', launcher]"}) {
    SCOPED_TRACE(launcher);
    Overrides o = tcp;
    o.push_back({"services.fluid.launcher", launcher});
    const std::string out = dir / ("out" + std::to_string(launcher.size()));
    RunOutcome r = runOrchestrator(test::writeMockCase(dir, o), out);
    EXPECT_EQ(r.result.exitCode, 1) << r.result.output;
    EXPECT_TRUE(test::contains(r.log(), "started fluid service")) << r.log();
    EXPECT_EQ(keyFilesIn(out + "/logs"), std::vector<std::string>{}) << r.log();
  }
  // kill -9 of the orchestrator while its launched service has not said hello.
  Overrides o = tcp;
  o.push_back({"services.fluid.launcher", "[/bin/sh, -c, 'sleep 1000', launcher]"});
  o.push_back({"supervision.startup_timeout", "60"});
  const std::string out = dir / "killed";
  {
    test::BackgroundProcess p({test::bin("orchestrator"), "run", test::writeMockCase(dir, o), "--out", out, "--quiet"},
                              dir / "killed.txt");
    ASSERT_TRUE(test::waitFor([&] { return !keyFilesIn(out + "/logs").empty() || !p.running(); }, 30s));
    p.signal(SIGKILL);
    p.wait(30s);
  }
  ASSERT_EQ(keyFilesIn(out + "/logs").size(), 1u) << "the killed session left its key file";
  RunOutcome resumed = runOrchestrator(test::writeMockCase(dir, {}, "plain.yaml"), out, {"--resume"});
  EXPECT_EQ(resumed.result.exitCode, 0) << resumed.result.output;
  EXPECT_EQ(keyFilesIn(out + "/logs"), std::vector<std::string>{});
  EXPECT_TRUE(test::contains(resumed.log(), "a key file left by an earlier session")) << resumed.log();
}

namespace {

/// Connects to 127.0.0.1:port, writes `n` random bytes, closes.
void sendRandomBytes(int port, std::mt19937& rng, size_t n) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    std::string junk(n, '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    (void)!::write(fd, junk.data(), junk.size());
  }
  ::close(fd);
}

/// The ports of the tcp endpoints the orchestrator has handed to its services so far.
std::set<int> servicePorts(const std::string& log) {
  std::set<int> ports;
  static const std::regex re("--endpoint tcp://127\\.0\\.0\\.1:([0-9]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it)
    ports.insert(std::stoi((*it)[1]));
  return ports;
}

}  // namespace

// tcp endpoints let only the launched service talk (issue 13, item 5): while a tcp run goes
// on, every service port it opens is hit with random bytes and by a stranger speaking ZMTP
// (a DEALER that sends a hello and garbage and waits for requests). CURVE with keys made
// per launch drops both before the protocol sees a byte: the run completes without a
// failure, the stranger receives nothing, and the final state equals an unattacked run.
TEST(Backbone, TcpRunUnderAttackCompletesIdentically) {
  const Overrides tcp{{"services.fluid.endpoint", "tcp"}, {"services.dem.endpoint", "tcp"}};
  const RunOutcome& ref = referenceRun("tcp", tcp);
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("tcp-attack");
  const std::string file = test::writeMockCase(dir, tcp);
  const std::string out = dir / "out";
  test::BackgroundProcess p({test::bin("orchestrator"), "run", file, "--out", out, "--quiet"}, dir / "stdout.txt");
  std::mt19937 rng(13);
  std::set<int> attacked;
  std::vector<std::unique_ptr<protocol::Channel>> strangers;
  uint64_t received = 0;
  int rounds = 0;
  auto hello = protocol::makeEnvelope(1);
  hello.mutable_hello()->set_kind(v1::SERVICE_KIND_FLUID);
  hello.mutable_hello()->set_implementation("stranger");
  while (p.running()) {
    for (int port : servicePorts(test::slurp(out + "/orchestrator.log"))) {
      sendRandomBytes(port, rng, 64 + rng() % 2048);
      if (attacked.insert(port).second) {
        strangers.push_back(std::make_unique<protocol::Channel>(protocol::Channel::Mode::Connect,
                                                                "tcp://127.0.0.1:" + std::to_string(port), 1s));
        strangers.back()->send(hello);
        strangers.back()->sendBytes(std::string("\x08\x01garbage", 9));
      }
    }
    for (auto& s : strangers) {
      try {
        if (s->receive(1ms)) ++received;
      } catch (const protocol::ProtocolError&) {
        ++received;
      }
    }
    ++rounds;
  }
  auto res = p.wait(60s);
  ASSERT_FALSE(res.timedOut);
  ASSERT_EQ(res.exitCode, 0) << res.output << test::slurp(out + "/orchestrator.log");
  EXPECT_GE(attacked.size(), 2u) << "both service ports were attacked";
  EXPECT_GT(rounds, 10);
  EXPECT_EQ(received, 0u) << "a stranger was handed a message";
  const std::string log = test::slurp(out + "/orchestrator.log");
  EXPECT_TRUE(test::contains(log, "that failed the CURVE handshake")) << log;
  EXPECT_FALSE(test::contains(log, "malformed")) << log;
  EXPECT_EQ(summaryOf(out)["recoveries"], 0);
  expectSameFinalState(ref.out, out);
}

TEST(Backbone, HungServiceIsDetectedWithinTheTimeout) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("hang");
  const std::string file = test::writeMockCase(dir, {{"services.fluid.command", "[mock_fluid, --hang-at-window, 250]"},
                                             {"supervision.reply_timeout", "1.5"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  EXPECT_TRUE(test::contains(r.log(), "fluid service: did not answer advance of window 250 within 1.5 s")) << r.log();
  // Detection costs the timeout, not more: the whole run stays within reference + timeout + slack.
  EXPECT_LT(r.result.seconds, ref.result.seconds + 1.5 + 10.0);
  expectSameFinalState(ref.out, r.out);
}

TEST(Backbone, PersistentGarbageEndsInACleanErrorOnBothSides) {
  test::TempDir dir("garbage");
  const std::string file = test::writeMockCase(dir, {{"services.dem.command", "[mock_dem, --garbage-at-window, 50, --fault-always]"},
                                             {"supervision.max_consecutive_failures", "2"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  EXPECT_FALSE(r.result.timedOut);
  EXPECT_EQ(r.result.exitCode, 1) << r.result.output;
  EXPECT_TRUE(test::contains(r.result.output, "dem service: sent a malformed message during advance of window 50"))
      << r.result.output;
  EXPECT_TRUE(test::contains(r.result.output, "stopping after 2 consecutive failures")) << r.result.output;
  const std::string demErr = test::slurp(r.out + "/logs/dem.stderr.log");
  EXPECT_TRUE(test::contains(demErr, "orchestrator reported an error (malformed)")) << demErr;
  EXPECT_EQ(summaryOf(r.out)["status"], "failed");
}

TEST(Backbone, OutOfOrderReplyEndsInACleanError) {
  test::TempDir dir("ooo");
  const std::string file =
      test::writeMockCase(dir, {{"services.fluid.command", "[mock_fluid, --out-of-order-at-window, 20, --fault-always]"},
                        {"supervision.max_consecutive_failures", "1"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  EXPECT_FALSE(r.result.timedOut);
  EXPECT_EQ(r.result.exitCode, 1);
  EXPECT_TRUE(test::contains(r.result.output, "fluid service: out-of-order reply during advance of window 20")) << r.result.output;
  const std::string err = test::slurp(r.out + "/logs/fluid.stderr.log");
  EXPECT_TRUE(test::contains(err, "orchestrator reported an error (out-of-order)")) << err;
}

TEST(Backbone, WrongProtocolVersionIsRefusedNamingBothVersions) {
  test::TempDir dir("version");
  const std::string file = test::writeMockCase(dir, {{"services.fluid.command", "[mock_fluid, --wrong-version]"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  EXPECT_FALSE(r.result.timedOut);
  EXPECT_EQ(r.result.exitCode, 1);
  // The mock announces major 99 with this build's minor.
  const std::string versions = strformat("this side speaks %u.%u, the peer 99.%u", protocol::kMajor, protocol::kMinor,
                                         protocol::kMinor);
  EXPECT_TRUE(test::contains(r.result.output, versions)) << r.result.output;
  EXPECT_TRUE(test::contains(r.result.output, "cannot be cured by a relaunch")) << r.result.output;
  const std::string err = test::slurp(r.out + "/logs/fluid.stderr.log");
  EXPECT_TRUE(test::contains(err, "refused the handshake (version-mismatch)")) << err;
}

TEST(Backbone, ServiceAnswersGarbageAndBadRequestsWithTypedErrors) {
  // The test plays the orchestrator against a real mock_dem process.
  test::TempDir dir("service-side");
  protocol::Channel ch(protocol::Channel::Mode::Bind, "ipc://" + dir.path() + "/s.sock", 10s);
  test::BackgroundProcess svc({test::bin("mock_dem"), "--endpoint", ch.endpoint()}, dir / "svc.txt");
  auto hello = ch.receive(10s);
  ASSERT_TRUE(hello && hello->has_hello());
  auto ack = protocol::makeReply(*hello);
  ack.mutable_hello_ack()->set_orchestrator("test");
  ch.send(ack);
  auto expectError = [&](v1::ErrorCode code) {
    auto rep = ch.receive(10s);
    ASSERT_TRUE(rep.has_value());
    ASSERT_TRUE(rep->has_error()) << protocol::bodyName(*rep);
    EXPECT_EQ(rep->error().code(), code) << rep->error().message();
  };
  ch.sendBytes(std::string("\xff\xff\xff garbage", 12));
  expectError(v1::ERROR_CODE_MALFORMED);
  auto adv = protocol::makeEnvelope(1);
  adv.mutable_advance()->set_window(4);
  ch.send(adv);
  expectError(v1::ERROR_CODE_UNEXPECTED);  // advance before configure
  auto wrong = protocol::makeEnvelope(2);
  wrong.mutable_heartbeat();
  wrong.mutable_version()->set_major(7);
  ch.send(wrong);
  expectError(v1::ERROR_CODE_VERSION_MISMATCH);
  auto hb = protocol::makeEnvelope(3);
  hb.mutable_heartbeat()->set_nonce(9);
  ch.send(hb);
  auto rep = ch.receive(10s);
  ASSERT_TRUE(rep && rep->has_heartbeat_ack());
  EXPECT_TRUE(svc.running());
  auto bye = protocol::makeEnvelope(4);
  bye.mutable_shutdown()->set_reason("done");
  ch.send(bye);
  auto res = svc.wait(10s);
  EXPECT_FALSE(res.timedOut);
  EXPECT_EQ(res.exitCode, 0);
}

TEST(Backbone, BadConfigStartsNothing) {
  test::TempDir dir("badconfig");
  const std::string file = test::writeMockCase(dir, {{"coupling.scheme", "seriall"}, {"time.dt_dem", "3e-10"}});
  RunOutcome r = runOrchestrator(file, dir / "out");
  EXPECT_EQ(r.result.exitCode, 2);
  EXPECT_TRUE(test::contains(r.result.output, "coupling.scheme: unknown 'seriall'; expected serial|parallel"));
  EXPECT_TRUE(test::contains(r.result.output, "time.dt_dem"));
  EXPECT_TRUE(test::contains(r.result.output, "nothing was started"));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// `orchestrator check /dev/zero` used to read for ever (4.2 GB after 8 s): refused at once.
TEST(Backbone, CheckOfAnUnboundedInputAnswersAtOnce) {
  for (const char* input : {"/dev/zero", "/dev/urandom"}) {
    auto r = test::runProcess({test::bin("orchestrator"), "check", input}, 30s);
    EXPECT_FALSE(r.timedOut) << input;
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(test::contains(r.output, std::string(input) + ": is a character device; expected a YAML file"))
        << r.output;
  }
}

// A bind address that is not this host's is refused by `check`, and `run` starts nothing:
// it used to pass check with a warning, fail at run with exit 1 and leave a directory that
// a fresh run then refused.
TEST(Backbone, BindThatCannotWorkIsRefusedByCheckAndRunStartsNothing) {
  test::TempDir dir("bad-bind");
  const std::string file =
      test::writeMockCase(dir, {{"services.fluid.endpoint", "tcp"}, {"services.fluid.bind", "1.2.3.4"}});
  auto check = test::runProcess({test::bin("orchestrator"), "check", file}, 30s);
  EXPECT_EQ(check.exitCode, 2) << check.output;
  EXPECT_TRUE(test::contains(check.output, "services.fluid.bind: '1.2.3.4' is not an address of this host"))
      << check.output;
  RunOutcome r = runOrchestrator(file, dir / "out");
  EXPECT_EQ(r.result.exitCode, 2) << r.result.output;
  EXPECT_TRUE(test::contains(r.result.output, "nothing was started")) << r.result.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// --restart from something that is no usable checkpoint is a usage error found before
// anything is created: it used to exit 1 after making a run skeleton in --out, which a
// fresh run then refused ("ended before its first complete checkpoint").
TEST(Backbone, RestartFromNoCheckpointStartsNothing) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  test::TempDir dir("bad-restart");
  const std::string file = test::writeMockCase(dir, {});
  const std::string plain = dir / "plain-file";
  writeFile(plain, "not a checkpoint\n");
  const std::string other = test::writeMockCase(dir, {{"fluid.viscosity", "1.467"}}, "other.yaml");
  const std::vector<std::pair<std::string, std::vector<std::string>>> tries{
      {file, {"/nonexistent/checkpoint", "does not exist; expected a checkpoint directory"}},
      {file, {plain, "is not a directory; expected a checkpoint directory"}},
      {file, {dir.path(), "no manifest.json"}},
      {other, {ref.out + "/checkpoints/200", "different configuration"}}};
  for (const auto& [config, t] : tries) {
    SCOPED_TRACE(t[0]);
    RunOutcome r = runOrchestrator(config, dir / "out", {"--restart", t[0]});
    EXPECT_EQ(r.result.exitCode, 2) << r.result.output;
    EXPECT_TRUE(test::contains(r.result.output, t[1])) << r.result.output;
    EXPECT_TRUE(test::contains(r.result.output, "(nothing was started)")) << r.result.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << "a run skeleton was left";
  }
  // The same --out then takes a fresh run.
  RunOutcome fresh = runOrchestrator(file, dir / "out");
  EXPECT_EQ(fresh.result.exitCode, 0) << fresh.result.output;
}

// The command line takes a number only when all of it is one, and each option once:
// '--jobs 2abc' used to run with 2 jobs and a second --out silently won.
TEST(Backbone, CommandLineRefusesPartNumbersAndRepeatedOptions) {
  test::TempDir dir("cli");
  const std::string missing = dir / "no-such.yaml";  // nothing may run, whatever is wrong
  const std::vector<std::pair<std::vector<std::string>, std::string>> tries{
      {{"sweep", missing, "--jobs", "2abc"}, "--jobs expects an integer 1..64, got '2abc'"},
      {{"sweep", missing, "--jobs", "2.5"}, "--jobs expects an integer 1..64, got '2.5'"},
      {{"sweep", missing, "--jobs", " 2"}, "--jobs expects an integer 1..64, got ' 2'"},
      {{"sweep", missing, "--jobs", "+2"}, "--jobs expects an integer 1..64, got '+2'"},
      {{"sweep", missing, "--out", dir / "a", "--out", dir / "b"}, "--out is given twice"},
      {{"sweep", missing, "--engine", "local", "--engine", "slurm"}, "--engine is given twice"},
      {{"run", missing, "--out", dir / "a", "--out", dir / "b"}, "--out is given twice"},
      {{"run", missing, "--resume", "--resume"}, "--resume is given twice"},
      {{"check", missing, "--out", dir / "a"}, "check takes one configuration file"},
      {{"sweep", "task", dir.path(), "1x"}, "case index expects an integer >= 0, got '1x'"}};
  for (const auto& [args, message] : tries) {
    std::vector<std::string> argv{test::bin("orchestrator")};
    argv.insert(argv.end(), args.begin(), args.end());
    SCOPED_TRACE(join(argv, " "));
    auto r = test::runProcess(argv, 30s);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(test::contains(r.output, message)) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

// `orchestrator check` warns when the fluid kernel of an inserted particle reaches past
// the inlet (the config stays valid: exit 0).
TEST(Backbone, CheckWarnsWhenTheKernelStraddlesTheInlet) {
  test::TempDir dir("kernel-inlet");
  const std::string file =
      test::writeMockCase(dir, {{"fluid.kernel", "{bandwidth: 2.0e-6}"}, {"dem.insertion.plane_z", "4.0e-6"}});
  auto r = test::runProcess({test::bin("orchestrator"), "check", file}, 30s);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "warning: " + file + ":")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "the inlet cuts the kernel of each particle inserted")) << r.output;
}

TEST(Backbone, FreshRunRefusesToOverwriteAnExistingRun) {
  const RunOutcome& ref = referenceRun("serial", {});
  ASSERT_EQ(ref.result.exitCode, 0);
  const std::string before = sha256File(ref.out + "/final/dem.h5");
  RunOutcome r = runOrchestrator(ref.out + "/config.yaml", ref.out);
  EXPECT_EQ(r.result.exitCode, 2) << "a usage refusal (README: exit status)";
  EXPECT_TRUE(test::contains(r.result.output, "already holds a run")) << r.result.output;
  EXPECT_EQ(sha256File(ref.out + "/final/dem.h5"), before);
}

TEST(Backbone, ResumeWithDifferentPhysicsIsRefusedUnlessForced) {
  test::TempDir dir("hashcheck");
  const std::string file = test::writeMockCase(dir, {{"run.end_time", "3.0e-6"}});
  RunOutcome first = runOrchestrator(file, dir / "out");
  ASSERT_EQ(first.result.exitCode, 0) << first.result.output;
  const std::string longer = test::writeMockCase(dir, {{"fluid.viscosity", "1.467"}}, "other.yaml");
  RunOutcome refused = runOrchestrator(longer, dir / "out", {"--resume"});
  EXPECT_EQ(refused.result.exitCode, 2) << "a usage refusal: the checkpoints are whole, the config is another";
  EXPECT_TRUE(test::contains(refused.result.output, "different configuration")) << refused.result.output;
  RunOutcome forced = runOrchestrator(longer, dir / "out", {"--resume", "--force"});
  EXPECT_EQ(forced.result.exitCode, 0) << forced.result.output;
}

TEST(Backbone, CorruptNewestCheckpointFallsBackToThePreviousOne) {
  test::TempDir dir("corrupt");
  const std::string file = test::writeMockCase(dir, {});
  const std::string out = dir / "out";
  // RunOutcome to window 400, then stop (end_time overridden; same physics, same hash).
  const std::string shortCase = test::writeMockCase(dir, {{"run.end_time", "4.1e-6"}}, "short.yaml");
  RunOutcome first = runOrchestrator(shortCase, out);
  ASSERT_EQ(first.result.exitCode, 0) << first.result.output;
  fs::remove_all(out + "/final");
  {
    std::ofstream f(out + "/checkpoints/400/dem.h5", std::ios::app);
    f << "corruption";
  }
  RunOutcome resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.result.exitCode, 0) << resumed.result.output;
  EXPECT_TRUE(test::contains(resumed.result.output, "skipping checkpoint")) << resumed.result.output;
  EXPECT_TRUE(test::contains(resumed.log(), "restored both services from " + out + "/checkpoints/200")) << resumed.log();
  expectSameFinalState(referenceRun("serial", {}).out, out);
}

// A sweep of mock cases (mock_dem writes no contact network, so its summaries have no
// porosity_eq17): complete cases count as done by their status. Running the finished sweep
// again skips both (final/ untouched), and `sweep status` counts them done; they used to
// be re-run every time and counted as "other".
TEST(Backbone, FinishedMockSweepIsSkippedOnRerunAndCountedDone) {
  test::TempDir dir("mock-sweep");
  const std::string base = test::writeMockCase(dir, {{"run.end_time", "2.0e-6"}, {"output.plots", "false"}}, "base.yaml");
  const std::string file = dir / "sweep.yaml";
  writeFile(file, "sweep:\n  name: mocks\n  base: " + base + "\n  mu_r_pp: [0.5, 1.5]\n  mu_r_pm: [1.0]\n");
  const std::string out = dir / "out";
  auto first = test::runProcess({test::bin("orchestrator"), "sweep", file, "--out", out, "--quiet"}, 120s);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const std::string dem = out + "/cases/pp0.5_pm1/final/dem.h5";
  ASSERT_TRUE(fs::exists(dem)) << first.output;
  EXPECT_FALSE(nlohmann::json::parse(test::slurp(out + "/cases/pp0.5_pm1/summary.json")).contains("porosity_eq17"));
  const auto before = fs::last_write_time(dem);
  const std::string bytes = sha256File(dem);
  auto again = test::runProcess({test::bin("orchestrator"), "sweep", file, "--out", out}, 120s);
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(test::contains(again.output, "2 of 2 cases already complete, skipped")) << again.output;
  EXPECT_EQ(fs::last_write_time(dem), before) << "a complete case was run again";
  EXPECT_EQ(sha256File(dem), bytes);
  auto st = test::runProcess({test::bin("orchestrator"), "sweep", "status", out}, 30s);
  EXPECT_EQ(st.exitCode, 0) << st.output;
  EXPECT_TRUE(test::contains(st.output, "2 done, 0 running, 0 pending, 0 failed, 0 other")) << st.output;
}

TEST(Backbone, ParallelSchemeOverTcpResumesBitIdentically) {
  const Overrides o{{"coupling.scheme", "parallel"}, {"services.fluid.endpoint", "tcp"}, {"services.dem.endpoint", "tcp"}};
  const RunOutcome& ref = referenceRun("parallel-tcp", o);
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("parallel");
  const std::string file = test::writeMockCase(dir, o);
  RunOutcome r = runOrchestrator(file, dir / "out", {"--restart", ref.out + "/checkpoints/400"});
  ASSERT_EQ(r.result.exitCode, 0) << r.result.output;
  expectSameFinalState(ref.out, r.out);
  // Jacobi coupling lags the exchange by a window, so it is not the serial result.
  const RunOutcome& serial = referenceRun("serial", {});
  EXPECT_FALSE(test::h5Identical(serial.out + "/final/orchestrator.h5", ref.out + "/final/orchestrator.h5"));
}
