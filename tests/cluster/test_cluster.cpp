// The sweep on a real Slurm (label cluster): a single-node cluster from Debian's slurmctld,
// slurmd and munge, started by the fixture with its own slurm.conf, munge key and state in a
// temporary directory and stopped by the daemons' PIDs at the end. Needs root (the daemons
// run as SlurmUser=root here) and the packages of scripts/install_deps.sh; skips otherwise.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>

#include "TestSupport.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string tinyCase() { return test::sourceDir() + "/tests/integration/cases/study_tiny.yaml"; }

std::string findTool(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find(':', start);
    if (end == std::string::npos) end = path.size();
    const std::string f = path.substr(start, end - start) + "/" + name;
    if (end > start && ::access(f.c_str(), X_OK) == 0) return f;
    start = end + 1;
  }
  return {};
}

int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  socklen_t len = sizeof a;
  int port = -1;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

/// Runs argv to completion; a bare command name is looked up in PATH and the sbin dirs.
test::ProcessResult run(std::vector<std::string> argv, std::chrono::milliseconds timeout = 30s) {
  if (argv[0].find('/') == std::string::npos) {
    const std::string found = findTool(argv[0]);
    if (!found.empty()) argv[0] = found;
  }
  return test::runProcess(argv, timeout);
}

/// A two-case (or one-case) sweep of the tiny coupled study case, a few seconds each.
std::string writeSweep(const test::TempDir& dir, const std::string& name, const std::string& pp,
                       const std::string& endTime) {
  const std::string f = dir / (name + ".yaml");
  writeFile(f, "sweep:\n  name: " + name + "\n  base: " + tinyCase() + "\n  mu_r_pp: " + pp +
                   "\n  mu_r_pm: [1.0]\n"
                   "  overrides: {run.end_time: " +
                   endTime +
                   ", output.plots: false, checkpoint.every_windows: 500}\n"
                   "  calibration: {porosity: porosity_geometric, band: [0.0, 1.0], min_coordination: 0.5}\n"
                   "engine:\n  time_limit: \"10:00\"\n  cpus_per_task: 1\n  throttle: 2\n  signal_seconds: 60\n");
  return f;
}

bool finalStatesEqual(const std::string& a, const std::string& b, std::string* why) {
  for (const char* f : {"/final/fluid.h5", "/final/dem.h5"}) {
    std::string report;
    if (!test::h5Identical(a + f, b + f, &report)) {
      *why = a + f + " vs " + b + f + ": " + report;
      return false;
    }
  }
  return true;
}

class SlurmCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root: slurmctld and slurmd run here as SlurmUser=root";
    std::vector<std::string> missing;
    for (const char* t : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel", "sinfo"})
      if (findTool(t).empty()) missing.push_back(t);
    if (!missing.empty())
      GTEST_SKIP() << "Slurm is not installed (missing " << join(missing, ", ")
                   << "); scripts/install_deps.sh installs slurmctld slurmd munge slurm-client";
    dir_ = std::make_unique<test::TempDir>("slurm");
    const std::string d = dir_->path();
    for (const char* sub : {"munge", "state", "spool"}) fs::create_directories(d + "/" + sub);
    ::chmod((d + "/munge").c_str(), 0711);
    ::chmod(d.c_str(), 0755);
    {
      // munged wants a key of at least 32 bytes, readable by its user only.
      std::ifstream rnd("/dev/urandom", std::ios::binary);
      std::string key(1024, '\0');
      rnd.read(key.data(), static_cast<std::streamsize>(key.size()));
      writeFile(d + "/munge/munge.key", key);
      ::chmod((d + "/munge/munge.key").c_str(), 0400);
    }
    const std::string sock = d + "/munge/munge.sock";
    munged_ = std::make_unique<test::BackgroundProcess>(
        std::vector<std::string>{findTool("munged"), "-F", "--force", "--socket=" + sock,
                                 "--key-file=" + d + "/munge/munge.key", "--log-file=" + d + "/munge/munged.log",
                                 "--pid-file=" + d + "/munge/munged.pid", "--seed-file=" + d + "/munge/munged.seed"},
        d + "/munged.out");
    if (!test::waitFor([&] { return fs::exists(sock) || !munged_->running(); }, 10s) || !fs::exists(sock))
      GTEST_SKIP() << "munged did not start: " << test::slurp(d + "/munged.out");

    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    std::string h = host;
    h = h.substr(0, h.find('.'));
    // The node as slurmd sees it (CPUs, sockets, memory), so that it is not drained.
    auto probe = run({findTool("slurmd"), "-C"});
    std::string node = probe.output.substr(0, probe.output.find('\n'));
    if (probe.exitCode != 0 || node.rfind("NodeName=", 0) != 0)
      GTEST_SKIP() << "slurmd -C did not describe this node: " << probe.output;
    conf_ = d + "/slurm.conf";
    writeFile(conf_, "ClusterName=cfddemtest\nSlurmctldHost=" + h + "\nSlurmUser=root\nSlurmdUser=root\n" +
                         strformat("SlurmctldPort=%d\nSlurmdPort=%d\n", freePort(), freePort()) +
                         "AuthType=auth/munge\nAuthInfo=socket=" + sock + "\nCredType=cred/munge\n" +
                         "StateSaveLocation=" + d + "/state\nSlurmdSpoolDir=" + d + "/spool\n" +
                         "SlurmctldPidFile=" + d + "/slurmctld.pid\nSlurmdPidFile=" + d + "/slurmd.pid\n" +
                         "SlurmctldLogFile=" + d + "/slurmctld.log\nSlurmdLogFile=" + d + "/slurmd.log\n" +
                         "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                         "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
                         "SchedulerType=sched/builtin\nSchedulerParameters=sched_interval=2\n"
                         "MpiDefault=none\nReturnToService=2\nMailProg=/bin/true\n"
                         "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
                         "JobCompType=jobcomp/none\nMinJobAge=600\nKillWait=10\n" +
                         node + " State=UNKNOWN\nPartitionName=test Nodes=" + h +
                         " Default=YES MaxTime=INFINITE State=UP\n");
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
    ctld_ = std::make_unique<test::BackgroundProcess>(
        std::vector<std::string>{findTool("slurmctld"), "-D", "-f", conf_}, d + "/slurmctld.out");
    slurmd_ = std::make_unique<test::BackgroundProcess>(std::vector<std::string>{findTool("slurmd"), "-D", "-f", conf_},
                                                        d + "/slurmd.out");
    const bool idle = test::waitFor(
        [&] {
          if (!ctld_->running() || !slurmd_->running()) return true;
          return test::contains(run({"sinfo", "-h", "-o", "%T"}).output, "idle");
        },
        60s);
    if (!idle || !ctld_->running() || !slurmd_->running())
      GTEST_SKIP() << "the single-node Slurm did not come up (node not idle within 60 s). slurmctld: "
                   << tailFile(d + "/slurmctld.log", 5) << "\nsinfo: " << run({"sinfo"}).output
                   << "\nslurmd: " << tailFile(d + "/slurmd.log", 5) << test::slurp(d + "/slurmd.out");
    up_ = true;
  }

  void TearDown() override {
    if (up_) {
      // Jobs first (their slurmstepd outlive slurmd), then the daemons, by their PIDs.
      run({"scancel", "--full", "--partition=test"});
      test::waitFor(
          [&] {
            return trimmed(run({"squeue", "-h", "-t", "running,completing", "-o", "%i"}).output).empty();
          },
          30s);
    }
    for (auto* p : {slurmd_.get(), ctld_.get(), munged_.get()})
      if (p && p->running()) {
        p->signal(SIGTERM);
        p->wait(15s);
      }
    ::unsetenv("SLURM_CONF");
  }

  std::string squeueState(const std::string& task) {
    return trimmed(run({"squeue", "-h", "-j", task, "-o", "%t"}).output);
  }
  bool queueEmpty(const std::string& job) {
    auto r = run({"squeue", "-h", "-j", job, "-o", "%i"});
    return r.exitCode == 0 && trimmed(r.output).empty();
  }
  /// Slurm holds a requeued batch job about two minutes before it is eligible again; the
  /// tests make it eligible at once instead. Not within the second of the requeue, though:
  /// slurmd refuses a job credential created in or before the second its previous one was
  /// revoked (slurm_cred.c: ctime <= revoked), and the job then ends "non-startable"
  /// instead of running again. `requeuedBy` is a time at or after the requeue.
  void makeEligibleNow(const std::string& task, std::time_t requeuedBy) {
    ASSERT_TRUE(test::waitFor([&] { return squeueState(task) == "PD"; }, 30s)) << squeueState(task);
    ASSERT_TRUE(test::waitFor([&] { return std::time(nullptr) > requeuedBy; }, 5s));
    auto r = run({"scontrol", "update", "JobId=" + task, "StartTime=now"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }

  std::unique_ptr<test::TempDir> dir_;
  std::unique_ptr<test::BackgroundProcess> munged_, ctld_, slurmd_;
  std::string conf_;
  bool up_ = false;
};

}  // namespace

TEST_F(SlurmCluster, QuickSweepOnSlurmCompletesCollectsAndEqualsLocal) {
  test::TempDir dir("slurm-sweep");
  const std::string file = writeSweep(dir, "pair", "[0.1, 3.0]", "2.0e-5");
  const std::string out = dir / "slurm", local = dir / "local";
  auto sub = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(sub.exitCode, 0) << sub.output;
  const std::string job = trimmed(test::slurp(out + "/slurm/job_id"));
  ASSERT_FALSE(job.empty());
  EXPECT_TRUE(test::contains(sub.output, "submitted Slurm job " + job + ", 2 task(s)")) << sub.output;
  // The same sweep on this machine meanwhile (the reference).
  auto loc = run({test::bin("orchestrator"), "sweep", file, "--out", local, "--jobs", "1", "--quiet"}, 300s);
  ASSERT_EQ(loc.exitCode, 0) << loc.output;
  ASSERT_TRUE(test::waitFor([&] { return queueEmpty(job); }, 240s))
      << run({"squeue", "-j", job}).output << test::slurp(out + "/slurm/logs/task-0.out");
  auto st = run({test::bin("orchestrator"), "sweep", "status", out});
  EXPECT_TRUE(test::contains(st.output, "2 done, 0 running, 0 pending, 0 failed")) << st.output;
  for (int i : {0, 1})
    EXPECT_TRUE(test::contains(test::slurp(out + strformat("/slurm/logs/task-%d.out", i)), ": complete"))
        << test::slurp(out + strformat("/slurm/logs/task-%d.out", i));
  auto col = run({test::bin("orchestrator"), "sweep", "collect", out});
  ASSERT_EQ(col.exitCode, 0) << col.output;
  EXPECT_TRUE(test::contains(col.output, "2 of 2 cases complete")) << col.output;
  const std::string csv = test::slurp(out + "/sweep_results.csv");
  EXPECT_TRUE(test::contains(csv, "0.1,1,complete")) << csv;
  EXPECT_TRUE(test::contains(csv, "3,1,complete")) << csv;
  EXPECT_TRUE(fs::exists(out + "/calibration.md"));
  EXPECT_EQ(csv, test::slurp(local + "/sweep_results.csv"));
  for (const char* c : {"pp0.1_pm1", "pp3_pm1"}) {
    std::string why;
    EXPECT_TRUE(finalStatesEqual(out + "/cases/" + c, local + "/cases/" + c, &why)) << why;
  }
  // Submitting the complete sweep again submits nothing.
  auto again = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  EXPECT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(test::contains(again.output, "nothing to submit")) << again.output;
  EXPECT_EQ(trimmed(test::slurp(out + "/slurm/job_id")), job);
}

TEST_F(SlurmCluster, TermedTaskCheckpointsIsRequeuedAndResumesIdentical) {
  test::TempDir dir("slurm-term");
  const std::string file = writeSweep(dir, "one", "[0.6]", "4.0e-5");
  const std::string out = dir / "slurm", local = dir / "local";
  const std::string caseDir = out + "/cases/pp0.6_pm1", taskLog = out + "/slurm/logs/task-0.out";
  auto sub = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(sub.exitCode, 0) << sub.output;
  const std::string job = trimmed(test::slurp(out + "/slurm/job_id"));
  const std::string task = job + "_0";
  // Once the run has passed its first periodic checkpoint, the TERM that Slurm sends
  // signal_seconds before the limit (here by hand): to the batch shell only, as B: does.
  ASSERT_TRUE(test::waitFor(
      [&] { return fs::exists(caseDir + "/checkpoints/500/manifest.json") || fs::exists(caseDir + "/summary.json"); },
      120s))
      << test::slurp(taskLog);
  ASSERT_FALSE(fs::exists(caseDir + "/summary.json")) << "the run ended before the TERM";
  auto sc = run({"scancel", "--signal=TERM", "--batch", task});
  ASSERT_EQ(sc.exitCode, 0) << sc.output;
  ASSERT_TRUE(test::waitFor([&] { return test::contains(test::slurp(taskLog), "task requeued"); }, 60s))
      << test::slurp(taskLog) << test::slurp(out + "/cases/pp0.6_pm1.log");
  const std::time_t requeued = std::time(nullptr);
  EXPECT_TRUE(test::contains(test::slurp(out + "/cases/pp0.6_pm1.log"), "interrupted; checkpoint written at window"));
  const auto stopped = nlohmann::json::parse(test::slurp(caseDir + "/summary.json"));
  EXPECT_EQ(stopped["status"], "stopped");
  auto st = run({test::bin("orchestrator"), "sweep", "status", out});
  EXPECT_TRUE(test::contains(st.output, "pending") || test::contains(st.output, "running")) << st.output;
  ASSERT_NO_FATAL_FAILURE(makeEligibleNow(task, requeued));
  // Meanwhile the uninterrupted reference.
  auto loc = run({test::bin("orchestrator"), "sweep", file, "--out", local, "--quiet"}, 300s);
  ASSERT_EQ(loc.exitCode, 0) << loc.output;
  ASSERT_TRUE(test::waitFor([&] { return queueEmpty(job); }, 240s)) << test::slurp(taskLog);
  const std::string log = test::slurp(taskLog);
  EXPECT_TRUE(test::contains(log, "case pp0.6_pm1 (task 0): resuming from its newest checkpoint")) << log;
  EXPECT_TRUE(test::contains(log, "case pp0.6_pm1: complete")) << log;
  const auto done = nlohmann::json::parse(test::slurp(caseDir + "/summary.json"));
  EXPECT_EQ(done["status"], "complete");
  std::string why;
  EXPECT_TRUE(finalStatesEqual(caseDir, local + "/cases/pp0.6_pm1", &why)) << why;
}

// A TERMed array task requeues itself and only itself. The task whose SLURM_JOB_ID is the
// array's own id is the one that used to requeue the whole array (scontrol requeue of that
// id), cancelling the other task "DUE TO JOB REQUEUE" in mid-run: it is the one TERMed here,
// while the other runs on.
TEST_F(SlurmCluster, TermedArrayTaskRequeuesOnlyItselfAndTheOtherRunsOn) {
  test::TempDir dir("slurm-array-term");
  const std::string file = writeSweep(dir, "two", "[0.1, 3.0]", "4.0e-5");
  const std::string out = dir / "slurm";
  auto sub = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(sub.exitCode, 0) << sub.output;
  const std::string job = trimmed(test::slurp(out + "/slurm/job_id"));
  const std::vector<std::string> names{"pp0.1_pm1", "pp3_pm1"};
  auto caseDir = [&](int i) { return out + "/cases/" + names[static_cast<size_t>(i)]; };
  auto taskLog = [&](int i) { return out + strformat("/slurm/logs/task-%d.out", i); };
  // Both tasks past their first periodic checkpoint, both still running.
  ASSERT_TRUE(test::waitFor(
      [&] {
        return fs::exists(caseDir(0) + "/checkpoints/500/manifest.json") &&
               fs::exists(caseDir(1) + "/checkpoints/500/manifest.json");
      },
      180s))
      << run({"squeue", "-j", job}).output << test::slurp(taskLog(0)) << test::slurp(taskLog(1));
  ASSERT_FALSE(fs::exists(caseDir(0) + "/summary.json") || fs::exists(caseDir(1) + "/summary.json"))
      << "a case ended before the TERM";
  // squeue: "JOBID JOB_TASK" per task; the target is the task that carries the array's id.
  int target = -1;
  const std::string listing = run({"squeue", "-h", "-r", "-j", job, "-o", "%A %i"}).output;
  for (int i : {0, 1})
    if (test::contains(listing, job + " " + job + "_" + std::to_string(i))) target = i;
  ASSERT_GE(target, 0) << "no task with the array's own job id:\n" << listing;
  const int other = 1 - target;
  const std::string targetTask = job + "_" + std::to_string(target);
  auto sc = run({"scancel", "--signal=TERM", "--batch", targetTask});
  ASSERT_EQ(sc.exitCode, 0) << sc.output;
  ASSERT_TRUE(test::waitFor([&] { return test::contains(test::slurp(taskLog(target)), "task requeued"); }, 60s))
      << test::slurp(taskLog(target));
  const std::time_t requeued = std::time(nullptr);
  EXPECT_TRUE(test::contains(test::slurp(taskLog(target)), "task requeued (" + targetTask + ")"))
      << test::slurp(taskLog(target));
  // The other task was not touched: it runs to its end in its first allocation.
  ASSERT_TRUE(test::waitFor([&] { return fs::exists(caseDir(other) + "/summary.json"); }, 240s))
      << test::slurp(taskLog(other));
  const std::string otherLog = test::slurp(taskLog(other));
  EXPECT_EQ(nlohmann::json::parse(test::slurp(caseDir(other) + "/summary.json"))["status"], "complete") << otherLog;
  EXPECT_FALSE(test::contains(otherLog, "DUE TO JOB REQUEUE")) << otherLog;
  EXPECT_FALSE(test::contains(otherLog, "TERM received")) << otherLog;
  EXPECT_FALSE(test::contains(otherLog, "resuming")) << otherLog;
  // The TERMed one resumes from its checkpoint and completes.
  ASSERT_NO_FATAL_FAILURE(makeEligibleNow(targetTask, requeued));
  ASSERT_TRUE(test::waitFor([&] { return queueEmpty(job); }, 240s)) << test::slurp(taskLog(target));
  const std::string targetLog = test::slurp(taskLog(target));
  EXPECT_TRUE(test::contains(targetLog, "resuming from its newest checkpoint")) << targetLog;
  EXPECT_EQ(nlohmann::json::parse(test::slurp(caseDir(target) + "/summary.json"))["status"], "complete") << targetLog;
  auto st = run({test::bin("orchestrator"), "sweep", "status", out});
  EXPECT_TRUE(test::contains(st.output, "2 done, 0 running, 0 pending, 0 failed")) << st.output;
}

// A plain scancel TERMs every process of the task at once: the orchestrator (twice: the
// task runner forwards its own TERM), both services and the runner. The run still finishes
// its window and checkpoints (Signals.hpp, ServiceRuntime.hpp); the task is not requeued
// (its owner cancelled it), and submitting the sweep again resumes it to the same end as an
// uninterrupted run. It used to abort on the second TERM ("second interrupt"), losing the
// work since the last periodic checkpoint.
TEST_F(SlurmCluster, PlainScancelCheckpointsAndResubmittingResumesIdentical) {
  test::TempDir dir("slurm-scancel");
  const std::string file = writeSweep(dir, "one", "[0.6]", "4.0e-5");
  const std::string out = dir / "slurm", local = dir / "local";
  const std::string caseDir = out + "/cases/pp0.6_pm1", taskLog = out + "/slurm/logs/task-0.out";
  const std::string caseLog = out + "/cases/pp0.6_pm1.log";
  auto sub = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(sub.exitCode, 0) << sub.output;
  const std::string job = trimmed(test::slurp(out + "/slurm/job_id"));
  ASSERT_TRUE(test::waitFor(
      [&] { return fs::exists(caseDir + "/checkpoints/500/manifest.json") || fs::exists(caseDir + "/summary.json"); },
      120s))
      << test::slurp(taskLog);
  ASSERT_FALSE(fs::exists(caseDir + "/summary.json")) << "the run ended before the scancel";
  auto sc = run({"scancel", job + "_0"});
  ASSERT_EQ(sc.exitCode, 0) << sc.output;
  ASSERT_TRUE(test::waitFor([&] { return queueEmpty(job); }, 120s)) << test::slurp(taskLog);
  const std::string tlog = test::slurp(taskLog), clog = test::slurp(caseLog);
  EXPECT_TRUE(test::contains(tlog, "stopped with a checkpoint; " + job + "_0 is")) << tlog;
  EXPECT_TRUE(test::contains(tlog, "so it is not requeued")) << tlog;
  EXPECT_FALSE(test::contains(clog, "aborting without a checkpoint")) << clog;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(clog, m, std::regex("interrupted; checkpoint written at window ([0-9]+)"))) << clog;
  const int stoppedAt = std::stoi(m[1]);
  EXPECT_GT(stoppedAt, 500) << "the work since the periodic checkpoint was kept";
  EXPECT_TRUE(fs::exists(caseDir + strformat("/checkpoints/%d/manifest.json", stoppedAt)));
  EXPECT_EQ(nlohmann::json::parse(test::slurp(caseDir + "/summary.json"))["status"], "stopped");
  auto st = run({test::bin("orchestrator"), "sweep", "status", out});
  EXPECT_TRUE(test::contains(st.output, "submit the sweep again to resume it")) << st.output;
  // Submitting again runs the case on from that checkpoint.
  auto again = run({test::bin("orchestrator"), "sweep", file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  const std::string job2 = trimmed(test::slurp(out + "/slurm/job_id"));
  ASSERT_NE(job2, job);
  auto loc = run({test::bin("orchestrator"), "sweep", file, "--out", local, "--quiet"}, 300s);
  ASSERT_EQ(loc.exitCode, 0) << loc.output;
  ASSERT_TRUE(test::waitFor([&] { return queueEmpty(job2); }, 240s)) << test::slurp(taskLog);
  const std::string tlog2 = test::slurp(taskLog);
  EXPECT_TRUE(test::contains(tlog2, "case pp0.6_pm1 (task 0): resuming from its newest checkpoint")) << tlog2;
  EXPECT_TRUE(test::contains(test::slurp(caseLog), strformat("checkpoints/%d (window %d", stoppedAt, stoppedAt)));
  EXPECT_EQ(nlohmann::json::parse(test::slurp(caseDir + "/summary.json"))["status"], "complete");
  std::string why;
  EXPECT_TRUE(finalStatesEqual(caseDir, local + "/cases/pp0.6_pm1", &why)) << why;
}

namespace {

/// Two network namespaces joined by a veth pair with an address at each end (a private
/// test link that exists only inside these namespaces), deleted at destruction.
class NetnsPair {
 public:
  NetnsPair() {
    const std::string tag = std::to_string(::getpid() % 100000);
    a_ = "cfdA" + tag;
    b_ = "cfdB" + tag;
    const std::string va = "cfdvA" + tag, vb = "cfdvB" + tag;
    const std::vector<std::vector<std::string>> steps{{"netns", "add", a_},
                                                      {"netns", "add", b_},
                                                      {"link", "add", va, "type", "veth", "peer", "name", vb},
                                                      {"link", "set", va, "netns", a_},
                                                      {"link", "set", vb, "netns", b_},
                                                      {"-n", a_, "addr", "add", std::string(kAddrA) + "/30", "dev", va},
                                                      {"-n", b_, "addr", "add", std::string(kAddrB) + "/30", "dev", vb},
                                                      {"-n", a_, "link", "set", "lo", "up"},
                                                      {"-n", b_, "link", "set", "lo", "up"},
                                                      {"-n", a_, "link", "set", va, "up"},
                                                      {"-n", b_, "link", "set", vb, "up"}};
    for (const auto& s : steps) {
      std::vector<std::string> argv{"ip"};
      argv.insert(argv.end(), s.begin(), s.end());
      auto r = run(argv);
      if (r.exitCode != 0) {
        error_ = "'" + join(argv, " ") + "' failed: " + trimmed(r.output);
        return;
      }
    }
  }
  ~NetnsPair() {
    // Deleting a namespace deletes the veth end inside it, and so the pair.
    for (const auto& n : {a_, b_}) run({"ip", "netns", "del", n});
  }
  const std::string& error() const { return error_; }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }
  std::vector<int> pidsIn(const std::string& ns) const {
    std::vector<int> out;
    const std::string text = run({"ip", "netns", "pids", ns}).output;
    size_t pos = 0;
    while (pos < text.size()) {
      size_t eol = text.find('\n', pos);
      if (eol == std::string::npos) eol = text.size();
      try {
        out.push_back(std::stoi(text.substr(pos, eol - pos)));
      } catch (...) {
      }
      pos = eol + 1;
    }
    return out;
  }
  static constexpr const char* kAddrA = "10.231.14.1";
  static constexpr const char* kAddrB = "10.231.14.2";

 private:
  std::string a_, b_, error_;
};

}  // namespace

TEST(Netns, FluidServiceInAnotherNamespaceOverTcpEqualsIpcAndSurvivesKill9) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add)";
  if (findTool("ip").empty()) GTEST_SKIP() << "'ip' (iproute2) is not installed; scripts/install_deps.sh installs it";
  NetnsPair ns;
  if (!ns.error().empty()) GTEST_SKIP() << "cannot make the test namespaces: " << ns.error();
  test::TempDir dir("netns");
  const std::vector<std::pair<std::string, std::string>> common{
      {"run.end_time", "2.0e-5"}, {"output.plots", "false"}, {"checkpoint.every_windows", "500"}};
  auto withCommon = [&](std::vector<std::pair<std::string, std::string>> extra) {
    extra.insert(extra.begin(), common.begin(), common.end());
    return extra;
  };
  const std::string ipcCfg = dir / "ipc.yaml", tcpCfg = dir / "remote.yaml";
  test::writeCase(tinyCase(), withCommon({}), ipcCfg);
  test::writeCase(tinyCase(),
                  withCommon({{"services.fluid.endpoint", "tcp"},
                              {"services.fluid.bind", NetnsPair::kAddrA},
                              {"services.fluid.launcher", "[ip, netns, exec, " + ns.b() + "]"}}),
                  tcpCfg);
  auto ref = run({test::bin("orchestrator"), "run", ipcCfg, "--out", dir / "ipc", "--quiet"}, 300s);
  ASSERT_EQ(ref.exitCode, 0) << ref.output;

  // The orchestrator in namespace A, the fluid service launched into B: their only link is
  // the veth pair, so the run's traffic crosses it.
  auto remote =
      run({"ip", "netns", "exec", ns.a(), test::bin("orchestrator"), "run", tcpCfg, "--out", dir / "remote"}, 300s);
  ASSERT_EQ(remote.exitCode, 0) << remote.output;
  EXPECT_TRUE(test::contains(remote.output, std::string("ip netns exec ") + ns.b() + " " + test::bin("fluid_service") +
                                                " --endpoint tcp://" + NetnsPair::kAddrA + ":"))
      << remote.output;
  std::string why;
  EXPECT_TRUE(finalStatesEqual(dir / "remote", dir / "ipc", &why)) << why;

  // kill -9 of the remote service: a failure like a crash, recovered from the newest checkpoint.
  test::BackgroundProcess bg(
      {findTool("ip"), "netns", "exec", ns.a(), test::bin("orchestrator"), "run", tcpCfg, "--out", dir / "killed"},
      dir / "killed.out");
  ASSERT_TRUE(
      test::waitFor([&] { return fs::exists(dir / "killed/checkpoints/500/manifest.json") || !bg.running(); }, 120s));
  std::vector<int> pids;
  ASSERT_TRUE(test::waitFor([&] { return !(pids = ns.pidsIn(ns.b())).empty() || !bg.running(); }, 10s));
  ASSERT_FALSE(pids.empty()) << "no process in " << ns.b() << "; " << test::slurp(dir / "killed.out");
  for (int p : pids) ::kill(p, SIGKILL);
  auto killed = bg.wait(300s);
  ASSERT_EQ(killed.exitCode, 0) << killed.output;
  EXPECT_TRUE(test::contains(killed.output, "relaunching both services and restarting from the checkpoint at window"))
      << killed.output;
  const auto s = nlohmann::json::parse(test::slurp(dir / "killed/summary.json"));
  EXPECT_EQ(s["status"], "complete");
  EXPECT_TRUE(finalStatesEqual(dir / "killed", dir / "ipc", &why)) << why;
}
