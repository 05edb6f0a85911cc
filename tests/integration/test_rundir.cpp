// Run-directory reliability (issue 13): a full disk, early failures, the directory lock, a
// checkpoint that verifies but does not restore, what summary.json reports, bad --out.
// The real orchestrator with the mock peers, each test in its own temporary directory;
// case: cases/mock_base.yaml (600 windows, checkpoints every 200) with overrides.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Sha256.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Overrides = std::vector<std::pair<std::string, std::string>>;

namespace {

test::ProcessResult runOrchestrator(const std::string& caseFile, const std::string& out,
                                    std::vector<std::string> extra = {}, bool quiet = true) {
  std::vector<std::string> argv{test::bin("orchestrator"), "run", caseFile, "--out", out};
  if (quiet) argv.push_back("--quiet");
  argv.insert(argv.end(), extra.begin(), extra.end());
  return test::runProcess(argv, 90s);
}

std::string logOf(const std::string& out) { return test::slurp(out + "/orchestrator.log"); }

/// An uninterrupted run of the base case with these overrides, in its own directory.
struct Reference {
  explicit Reference(const Overrides& o) : dir("rundir-reference") {
    const std::string file = test::writeMockCase(dir, o);
    result = runOrchestrator(file, dir / "out");
  }
  std::string out() const { return dir / "out"; }
  test::TempDir dir;
  test::ProcessResult result;
};

void expectSameFinalState(const std::string& outA, const std::string& outB) {
  for (const char* f : {"dem.h5", "fluid.h5", "orchestrator.h5"}) {
    const std::string a = outA + "/final/" + f, b = outB + "/final/" + f;
    ASSERT_TRUE(fs::exists(a)) << a;
    ASSERT_TRUE(fs::exists(b)) << b;
    EXPECT_EQ(sha256File(a), sha256File(b)) << f << " bytes differ";
  }
}

/// The diagnostics series of a complete base-case run: windows 10, 20, ..., 600, each once.
void expectWholeDiagnosticsSeries(const std::string& out) {
  Hdf5File f(out + "/diagnostics.h5", Hdf5File::Mode::ReadOnly);
  const auto w = f.read<double>("/window");
  ASSERT_EQ(w.size(), 60u);
  for (size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i], 10.0 * static_cast<double>(i + 1)) << "row " << i;
}

nlohmann::json summaryOf(const std::string& out) { return nlohmann::json::parse(test::slurp(out + "/summary.json")); }

/// A tmpfs mounted on `dir` for the test's lifetime (root only; `error` says why not).
class TmpfsMount {
 public:
  TmpfsMount(const std::string& dir, const std::string& options) : dir_(dir) {
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", options.find("ro") == 0 ? MS_RDONLY : 0, options.c_str()) == 0)
      mounted_ = true;
    else
      error_ = std::strerror(errno);
  }
  ~TmpfsMount() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  bool mounted_ = false;
  std::string error_;
};

/// Fills the filesystem of `dir` with `file` until only about `leaveBytes` are free.
void fillLeaving(const std::string& file, uintmax_t leaveBytes) {
  const auto space = fs::space(fs::path(file).parent_path());
  const uintmax_t n = space.available > leaveBytes ? space.available - leaveBytes : 0;
  std::ofstream f(file, std::ios::binary);
  const std::string block(4096, 'x');
  for (uintmax_t w = 0; w + block.size() <= n; w += block.size()) f << block;
}

}  // namespace

TEST(RunDirectory, FullDiskIsNamedNotRelaunchedAndTheRunResumesOnceSpaceIsFree) {
  const Reference ref({});
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  // ~100 KB left: the disk fills before the first checkpoint (diagnostics, a snapshot);
  // ~250 KB: during a later checkpoint, which a service reports as an HDF5 error.
  for (const uintmax_t leave : {100u * 1024u, 250u * 1024u}) {
    SCOPED_TRACE("free space left: " + std::to_string(leave / 1024) + " KiB");
    test::TempDir dir("diskfull");
    const std::string file = test::writeMockCase(dir, {});
    const std::string mnt = dir / "M";
    TmpfsMount m(mnt, "size=3m");
    if (!m.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << m.error() << "); the full-disk test needs root";
    fillLeaving(mnt + "/filler", leave);
    const std::string out = mnt + "/run";
    const auto full = runOrchestrator(file, out);
    EXPECT_EQ(full.signal, 0) << full.output;
    EXPECT_EQ(full.exitCode, 3) << full.output;
    EXPECT_TRUE(test::contains(full.output, "No space left on device: ")) << full.output;
    EXPECT_TRUE(test::contains(full.output, "--resume")) << full.output;
    EXPECT_FALSE(test::contains(full.output, "relaunching")) << full.output;
    // summary.json: written (and then whole) or absent, never empty.
    if (fs::exists(out + "/summary.json")) {
      const auto s = summaryOf(out);
      EXPECT_EQ(s["status"], "failed");
      EXPECT_LT(s["windows"].get<int>(), 600);
    }
    fs::remove(mnt + "/filler");
    const auto resumed = runOrchestrator(file, out, {"--resume"});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
    expectSameFinalState(ref.out(), out);
    EXPECT_EQ(summaryOf(out)["status"], "complete");
    EXPECT_EQ(summaryOf(out)["windows"], 600);
    expectWholeDiagnosticsSeries(out);
  }
}

// A full disk at any point of the run (free space from 60 to 300 KiB, the disk filling in
// a snapshot, a checkpoint or the diagnostics): no service crashes on its way out (mock_dem
// used to die of SIGSEGV in HDF5's exit handler, H5F__close_cb, after a snapshot or state
// file that could not be closed; the real services too), and no partial snapshot stays in
// snapshots/ (every HDF5 file there is one the snapshot index lists).
TEST(RunDirectory, FullDiskNeverCrashesAServiceAndLeavesNoPartialSnapshot) {
  test::TempDir dir("diskfull-services");
  const std::string file = test::writeMockCase(dir, {{"output.snapshot_every_windows", "100"}});
  const std::string mnt = dir / "M";
  TmpfsMount m(mnt, "size=3m");
  if (!m.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << m.error() << "); the full-disk test needs root";
  int full = 0;
  for (uintmax_t leave = 60; leave <= 300; leave += 20) {
    SCOPED_TRACE("free space left: " + std::to_string(leave) + " KiB");
    const std::string out = mnt + "/run" + std::to_string(leave);
    fillLeaving(mnt + "/filler", leave * 1024);
    const auto r = runOrchestrator(file, out);
    fs::remove(mnt + "/filler");
    const std::string log = logOf(out);
    EXPECT_TRUE(r.exitCode == 3 || r.exitCode == 0) << r.output;
    full += r.exitCode == 3;
    EXPECT_FALSE(test::contains(log, "killed by signal")) << log;
    std::set<std::string> indexed;
    for (const char* svc : {"dem", "fluid"}) {
      const std::string index = out + "/snapshots/" + svc + "_index.json";
      if (!fs::exists(index)) continue;
      for (const auto& rec : nlohmann::json::parse(test::slurp(index)))
        for (const auto& f : rec["files"]) indexed.insert(f.get<std::string>());
    }
    if (fs::exists(out + "/snapshots"))
      for (const auto& e : fs::directory_iterator(out + "/snapshots"))
        if (e.path().extension() == ".h5")
          EXPECT_TRUE(indexed.count(e.path().filename().string())) << "partial snapshot left: " << e.path();
    fs::remove_all(out);
  }
  EXPECT_GT(full, 5) << "the disk should have filled in most of these runs";
}

TEST(RunDirectory, KilledBeforeTheFirstCheckpointResumesFromWindowZero) {
  const Reference ref({});
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("early-kill");
  // The fluid hangs at window 100, long before the first checkpoint (200).
  const std::string hanging = test::writeMockCase(
      dir, {{"services.fluid.command", "[mock_fluid, --hang-at-window, 100]"}, {"supervision.reply_timeout", "60"}},
      "hang.yaml");
  const std::string file = test::writeMockCase(dir, {});
  const std::string out = dir / "out";
  {
    test::BackgroundProcess p({test::bin("orchestrator"), "run", hanging, "--out", out, "--quiet"},
                              dir / "first.txt");
    ASSERT_TRUE(test::waitFor([&] { return test::contains(logOf(out), "dem service is"); }, 30s));
    p.signal(SIGKILL);
    p.wait(30s);
  }
  ASSERT_FALSE(fs::exists(out + "/checkpoints/200"));
  const auto fresh = runOrchestrator(file, out);
  EXPECT_EQ(fresh.exitCode, 2) << "a usage refusal (README: exit status)";
  EXPECT_TRUE(test::contains(fresh.output, "ended before its first complete checkpoint; continue it with --resume"))
      << fresh.output;
  const auto resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  EXPECT_TRUE(test::contains(logOf(out), "no complete checkpoint")) << logOf(out);
  EXPECT_TRUE(test::contains(logOf(out), "starting again from window 0")) << logOf(out);
  expectSameFinalState(ref.out(), out);
  expectWholeDiagnosticsSeries(out);
}

TEST(RunDirectory, MissingServiceCommandLeavesADirectoryThatResumes) {
  const Reference ref({});
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("bad-command");
  const std::string bad = test::writeMockCase(dir, {{"services.dem.command", "[no_such_dem_service_cfddem]"}}, "bad.yaml");
  const std::string file = test::writeMockCase(dir, {});
  const std::string out = dir / "out";
  const auto failed = runOrchestrator(bad, out);
  ASSERT_EQ(failed.exitCode, 1) << failed.output;
  EXPECT_EQ(summaryOf(out)["status"], "failed");
  EXPECT_EQ(summaryOf(out)["windows"], 0);
  const auto fresh = runOrchestrator(file, out);
  EXPECT_EQ(fresh.exitCode, 2) << "a usage refusal (README: exit status)";
  EXPECT_TRUE(test::contains(fresh.output, "continue it with --resume (it starts again from window 0)"))
      << fresh.output;
  const auto resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  expectSameFinalState(ref.out(), out);
  // The mock's snapshots lack only the contact network it announced at launch: no
  // warning from the report (issue 13 item 9).
  EXPECT_FALSE(test::contains(logOf(out), "warning: report")) << logOf(out);
  EXPECT_FALSE(test::contains(logOf(out), "lacks /radius")) << logOf(out);
}

TEST(RunDirectory, SecondRunOnALockedDirectoryIsRefusedAndAKilledHolderDoesNotBlock) {
  const Reference ref({});
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("lock");
  const std::string hanging = test::writeMockCase(
      dir, {{"services.fluid.command", "[mock_fluid, --hang-at-window, 300]"}, {"supervision.reply_timeout", "60"}},
      "hang.yaml");
  const std::string file = test::writeMockCase(dir, {});
  const std::string out = dir / "out";
  // HDF5's own locking is what NFS/Lustre users switch off; the run lock must not rely on it.
  ::setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  test::BackgroundProcess holder({test::bin("orchestrator"), "run", hanging, "--out", out, "--quiet"},
                                 dir / "holder.txt");
  const std::string pid = std::to_string(holder.pid());
  ASSERT_TRUE(test::waitFor([&] { return fs::exists(out + "/checkpoints/200/manifest.json"); }, 30s));
  EXPECT_EQ(test::slurp(out + "/run.lock"), pid + "\n");
  const std::string diagBefore = sha256File(out + "/checkpoints/200/diagnostics.h5");
  const auto second = runOrchestrator(file, out, {"--resume"});
  EXPECT_EQ(second.exitCode, 2) << second.output;
  EXPECT_TRUE(test::contains(second.output, "is in use by another orchestrator (pid " + pid)) << second.output;
  const auto report = test::runProcess({test::bin("orchestrator"), "report", out}, 30s);
  EXPECT_EQ(report.exitCode, 2) << report.output;
  EXPECT_TRUE(test::contains(report.output, "(pid " + pid)) << report.output;
  EXPECT_EQ(sha256File(out + "/checkpoints/200/diagnostics.h5"), diagBefore);
  holder.signal(SIGKILL);
  holder.wait(30s);
  ::unsetenv("HDF5_USE_FILE_LOCKING");
  // The stale lock file (the dead holder's PID inside) does not block; the diagnostics the
  // killed writer left are not trusted (here: garbage), the series is rebuilt from the
  // checkpoint's copy.
  ASSERT_EQ(test::slurp(out + "/run.lock"), pid + "\n");
  std::ofstream(out + "/diagnostics.h5", std::ios::trunc) << "a crashed writer's half-written file";
  const auto resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  expectSameFinalState(ref.out(), out);
  expectWholeDiagnosticsSeries(out);
}

TEST(RunDirectory, CheckpointThatVerifiesButDoesNotRestoreFallsBackToAnOlderOne) {
  const Overrides o{{"checkpoint.every_windows", "100"}, {"checkpoint.keep", "5"}};
  const Reference ref(o);
  ASSERT_EQ(ref.result.exitCode, 0) << ref.result.output;
  test::TempDir dir("unrestorable");
  const std::string file = test::writeMockCase(dir, o);
  Overrides shortRun = o;
  shortRun.push_back({"run.end_time", "4.1e-6"});
  const std::string shortCase = test::writeMockCase(dir, shortRun, "short.yaml");
  const std::string out = dir / "out";
  const auto first = runOrchestrator(shortCase, out);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  fs::remove_all(out + "/final");
  // 400: the manifest's window edited (the files stay at 400; checksums still match).
  {
    const std::string mp = out + "/checkpoints/400/manifest.json";
    auto m = nlohmann::json::parse(test::slurp(mp));
    m["window"] = 399;
    std::ofstream(mp) << m.dump(2);
  }
  // 300: dem.h5 truncated and its checksum rewritten to match.
  {
    const std::string dp = out + "/checkpoints/300/dem.h5";
    fs::resize_file(dp, fs::file_size(dp) / 2);
    const std::string mp = out + "/checkpoints/300/manifest.json";
    auto m = nlohmann::json::parse(test::slurp(mp));
    m["files"]["dem.h5"] = sha256File(dp);
    std::ofstream(mp) << m.dump(2);
  }
  const auto resumed = runOrchestrator(file, out, {"--resume"});
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  EXPECT_TRUE(test::contains(resumed.output, "checkpoint '" + out + "/checkpoints/400' verified but did not restore"))
      << resumed.output;
  EXPECT_TRUE(test::contains(resumed.output, "checkpoint '" + out + "/checkpoints/300' verified but did not restore"))
      << resumed.output;
  EXPECT_TRUE(test::contains(logOf(out), "restored both services from " + out + "/checkpoints/200")) << logOf(out);
  EXPECT_FALSE(test::contains(logOf(out), "consecutive failures")) << logOf(out);
  expectSameFinalState(ref.out(), out);
}

TEST(RunDirectory, SummaryOfAFailedRunReportsWhatWasDone) {
  test::TempDir dir("failed-summary");
  const std::string file = test::writeMockCase(
      dir, {{"services.dem.command", "[mock_dem, --crash-at-window, 300]"}, {"supervision.max_consecutive_failures", "1"}});
  const std::string out = dir / "out";
  const auto r = runOrchestrator(file, out);
  ASSERT_EQ(r.exitCode, 1) << r.output;
  const auto s = summaryOf(out);
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["windows"], 300);  // windows 0..299 advanced; the one of index 300 crashed
  EXPECT_DOUBLE_EQ(s["simulated_time"].get<double>(), 300 * 1.0e-8);
  EXPECT_EQ(s["windows_planned"], 600);
  EXPECT_TRUE(test::contains(s.value("reason", ""), "killed by signal 9")) << s.dump(2);
}

TEST(RunDirectory, EtaAfterARelaunchUsesThisProcessRate) {
  test::TempDir dir("eta");
  const std::string file = test::writeMockCase(dir, {{"services.dem.command", "[mock_dem, --crash-at-window, 390]"},
                                             {"output.progress_interval", "0.001"}});
  const std::string out = dir / "out";
  const auto r = runOrchestrator(file, out, {}, false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const size_t restart = r.output.find("restarting from the checkpoint at window 200");
  ASSERT_NE(restart, std::string::npos) << r.output;
  // The run takes seconds: every ETA after the relaunch must say seconds, not hours.
  const std::string after = r.output.substr(restart);
  std::regex eta("window (\\d+)/600 .* ETA ([^|]*)\\|");
  size_t lines = 0;
  for (auto it = std::sregex_iterator(after.begin(), after.end(), eta); it != std::sregex_iterator(); ++it) {
    ++lines;
    const std::string e = (*it)[2];
    EXPECT_FALSE(test::contains(e, " h ") || test::contains(e, "min")) << "window " << (*it)[1] << ": ETA " << e;
  }
  EXPECT_GT(lines, 0u) << r.output;
}

// A symbolic link where a session writes one of its files (ln -s victim DIR/run.lock) is
// never followed: the run is refused before anything is written, naming the link, and the
// link's target is left as it was (the lock used to write its PID into it, the log and the
// services' logs and snapshots to append or write through theirs). A dangling link is not
// followed either (nothing is created at its target).
TEST(RunDirectory, SymbolicLinksInTheRunDirectoryAreNeverFollowed) {
  test::TempDir dir("symlinks");
  const std::string file = test::writeMockCase(dir, {{"run.end_time", "2.0e-6"}});
  const std::string precious = "precious contents\n";
  int n = 0;
  for (const std::string entry : {"run.lock", "orchestrator.log", "config.yaml", "logs/fluid.stderr.log",
                                  "logs/dem.stdout.log", "snapshots/particles_000000000200.h5",
                                  "plots/pressure_drop.png", "logs", "snapshots"}) {
    SCOPED_TRACE(entry);
    const std::string out = dir / ("out" + std::to_string(n)), victim = dir / ("victim" + std::to_string(n));
    ++n;
    const bool isDir = entry == "logs" || entry == "snapshots";
    if (isDir) fs::create_directories(victim);
    else std::ofstream(victim) << precious;
    fs::create_directories(fs::path(out + "/" + entry).parent_path());
    fs::create_symlink(victim, out + "/" + entry);
    const auto r = runOrchestrator(file, out);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(test::contains(r.output, out + "/" + entry + "' is a symbolic link")) << r.output;
    EXPECT_TRUE(test::contains(r.output, "nothing was changed")) << r.output;
    if (isDir) EXPECT_TRUE(fs::is_empty(victim)) << "written into the linked directory";
    else EXPECT_EQ(test::slurp(victim), precious) << "written through the link";
    EXPECT_FALSE(fs::exists(out + "/summary.json"));
  }
  // A dangling link: its target must not come into existence.
  const std::string out = dir / "dangling", target = dir / "created-through-the-link";
  fs::create_directories(out);
  fs::create_symlink(target, out + "/orchestrator.log");
  const auto r = runOrchestrator(file, out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_FALSE(fs::exists(target));
  // The same directory runs once the link is gone.
  fs::remove(out + "/orchestrator.log");
  EXPECT_EQ(runOrchestrator(file, out).exitCode, 0);
}

// The first progress line does not extrapolate from the start-up (here a DEM whose
// launcher takes 2 s to start it; for the real fluid, its spin-up at configure): every ETA
// of a run of seconds says seconds or '?'. The first one used to be the start-up time times
// the windows left (about 20 min here; 55-67 h for the study's spin-up).
TEST(RunDirectory, FirstEtaDoesNotExtrapolateFromTheStartUp) {
  test::TempDir dir("eta-start");
  const std::string file = test::writeMockCase(
      dir, {{"services.dem.launcher", "[/bin/sh, -c, 'sleep 2; exec \"$@\"', launcher]"},
            {"output.progress_interval", "0.001"}});
  const auto r = runOrchestrator(file, dir / "out", {}, false);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::regex eta("window (\\d+)/600 .* ETA ([^|]*)\\|");
  size_t lines = 0;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), eta); it != std::sregex_iterator(); ++it) {
    ++lines;
    const std::string e = (*it)[2];
    EXPECT_FALSE(test::contains(e, " h ") || test::contains(e, "min")) << "window " << (*it)[1] << ": ETA " << e;
    if (lines == 1) EXPECT_EQ(e, "? ") << "the first line (window " << (*it)[1] << ") has no rate to go by yet";
  }
  EXPECT_GT(lines, 2u) << r.output;
}

TEST(RunDirectory, OutOnAFileOrAReadOnlyFilesystemIsAUsageError) {
  test::TempDir dir("bad-out");
  const std::string file = test::writeMockCase(dir, {});
  const std::string plain = dir / "plain-file";
  std::ofstream(plain) << "not a directory\n";
  const auto onFile = runOrchestrator(file, plain);
  EXPECT_EQ(onFile.exitCode, 2) << onFile.output;
  EXPECT_TRUE(test::contains(onFile.output, "--out '" + plain + "' is a file, not a directory")) << onFile.output;
  EXPECT_FALSE(test::contains(onFile.output, "unexpected error")) << onFile.output;
  const std::string below = plain + "/run";
  const auto belowFile = runOrchestrator(file, below);
  EXPECT_EQ(belowFile.exitCode, 2) << belowFile.output;
  EXPECT_TRUE(test::contains(belowFile.output, "cannot create the directory")) << belowFile.output;
  const std::string mnt = dir / "RO";
  TmpfsMount m(mnt, "ro,size=1m");
  if (!m.mounted()) GTEST_SKIP() << "cannot mount a read-only tmpfs here (" << m.error() << "); needs root";
  const auto ro = runOrchestrator(file, mnt + "/run");
  EXPECT_EQ(ro.exitCode, 2) << ro.output;
  EXPECT_TRUE(test::contains(ro.output, "Read-only file system")) << ro.output;
  EXPECT_FALSE(test::contains(ro.output, "unexpected error")) << ro.output;
}
