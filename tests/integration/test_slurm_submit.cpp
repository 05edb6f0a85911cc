// `orchestrator sweep --engine slurm` against stand-ins for sbatch and squeue on PATH (the
// real Slurm is in test_cluster): a missing sbatch and a refused submission are named and
// leave nothing submitted or recorded; an accepted one records the job id; a directory whose
// job is still queued is not submitted twice; status and collect read the directory.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>

#include "TestSupport.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string tinyCase() { return test::sourceDir() + "/tests/integration/cases/study_tiny.yaml"; }

std::string writeSweep(const test::TempDir& dir, const std::string& engine = "  throttle: 1\n  time_limit: \"10\"\n") {
  const std::string f = dir / "sweep.yaml";
  writeFile(f, "sweep:\n  name: tiny\n  base: " + tinyCase() +
                   "\n  mu_r_pp: [0.1, 3.0]\n  mu_r_pm: [1.0]\n  overrides: {run.end_time: 2.0e-5}\n"
                   "engine:\n" +
                   engine);
  return f;
}

/// An executable shell script `name` in `binDir`.
void fakeTool(const std::string& binDir, const std::string& name, const std::string& body) {
  fs::create_directories(binDir);
  const std::string f = binDir + "/" + name;
  writeFile(f, "#!/bin/sh\n" + body);
  ::chmod(f.c_str(), 0755);
}

test::ProcessResult sweep(const std::string& path, std::vector<std::string> args) {
  std::vector<std::string> argv{"/usr/bin/env", "PATH=" + path, test::bin("orchestrator"), "sweep"};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::runProcess(argv, 60s);
}
}  // namespace

TEST(SlurmSubmit, MissingSbatchIsNamedAndNothingIsSubmitted) {
  test::TempDir dir("slurm-nosbatch");
  const std::string out = dir / "out";
  fs::create_directories(dir / "emptybin");
  auto r = sweep(dir / "emptybin", {writeSweep(dir), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(test::contains(r.output, "'sbatch' is not in PATH")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "nothing was submitted")) << r.output;
  EXPECT_FALSE(fs::exists(out + "/slurm/job_id"));
  EXPECT_FALSE(fs::exists(out + "/slurm/sweep.sbatch"));
}

TEST(SlurmSubmit, RefusedSubmissionIsNamedAndNothingIsRecorded) {
  test::TempDir dir("slurm-refused");
  const std::string out = dir / "out", bin = dir / "bin";
  fakeTool(bin, "sbatch",
           "echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2\nexit 1\n");
  auto r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(test::contains(r.output, "sbatch refused the job (exit status 1)")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "Invalid partition name specified")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "nothing was submitted")) << r.output;
  EXPECT_FALSE(fs::exists(out + "/slurm/job_id"));
  EXPECT_FALSE(fs::exists(out + "/slurm/sweep.sbatch"));
  // sbatch printing something that is not a job id: said, and not recorded either.
  fakeTool(bin, "sbatch", "echo 'Submitted batch job'\n");
  r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(test::contains(r.output, "not a job id")) << r.output;
  EXPECT_FALSE(fs::exists(out + "/slurm/job_id"));
}

TEST(SlurmSubmit, AcceptedSubmissionIsRecordedOnceWhileQueued) {
  test::TempDir dir("slurm-accepted");
  const std::string out = dir / "out", bin = dir / "bin";
  // The stand-in keeps its arguments and the script it was given.
  fakeTool(bin, "sbatch",
           "echo \"$@\" > " + dir / "sbatch.args" + "\n/bin/cp \"$2\" " + dir / "submitted.sbatch" +
               "\necho '4242;cluster'\n");
  auto r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm"});
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "submitted Slurm job 4242, 2 task(s) (array 0-1%1)")) << r.output;
  EXPECT_EQ(test::slurp(out + "/slurm/job_id"), "4242\n");
  EXPECT_TRUE(test::contains(test::slurp(out + "/slurm/submissions.log"), "4242 array=0-1%1 "));
  EXPECT_TRUE(test::contains(test::slurp(dir / "sbatch.args"), "--parsable " + out + "/slurm/sweep.sbatch"));
  const std::string script = test::slurp(dir / "submitted.sbatch");
  EXPECT_TRUE(test::contains(script, "#SBATCH --array=0-1%1\n")) << script;
  EXPECT_TRUE(test::contains(script, "#SBATCH --signal=B:TERM@120\n")) << script;
  EXPECT_TRUE(test::contains(script, "#SBATCH --time=10\n")) << script;
  EXPECT_TRUE(fs::exists(out + "/cases/pp0.1_pm1.yaml"));
  EXPECT_TRUE(fs::exists(out + "/cases/pp3_pm1.yaml"));
  EXPECT_TRUE(fs::exists(out + "/sweep.yaml"));
  // Queued still: a second submission is refused, the record unchanged.
  fakeTool(bin, "squeue", "echo '4242_0 R'\necho '4242_1 PD'\n");
  fakeTool(bin, "sbatch", "echo 9999\n");
  r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 2) << r.output;  // in use, as a locked run directory
  EXPECT_TRUE(test::contains(r.output, "job 4242 of " + out + " still has 2 task(s) in the queue")) << r.output;
  EXPECT_EQ(test::slurp(out + "/slurm/job_id"), "4242\n");
  // Status from the queue and the run directories.
  r = sweep(bin, {"status", out});
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "pp0.1_pm1            running")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "pp3_pm1              pending")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "0 done, 1 running, 1 pending, 0 failed")) << r.output;
  // Gone from the queue without completing: failed, with the end of its log.
  fakeTool(bin, "squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1\n");
  fs::create_directories(out + "/cases/pp3_pm1");
  writeFile(out + "/cases/pp3_pm1.log", "line one\nerror: dem service died\n");
  r = sweep(bin, {"status", out});
  EXPECT_TRUE(test::contains(r.output, "pp3_pm1              failed")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "| error: dem service died")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "pp0.1_pm1            not started")) << r.output;
  // Collect writes the tables from whatever is there (nothing complete here).
  r = sweep(bin, {"collect", out});
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "0 of 2 cases complete")) << r.output;
  EXPECT_TRUE(test::contains(test::slurp(out + "/sweep_results.csv"), "0.1,1,missing"));
  // No longer queued: submitting again is accepted and recorded.
  r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(test::slurp(out + "/slurm/job_id"), "9999\n");
}

TEST(SlurmSubmit, UnknownEngineKeyAndJobsAreUsageErrors) {
  test::TempDir dir("slurm-usage");
  const std::string out = dir / "out", bin = dir / "bin";
  fakeTool(bin, "sbatch", "echo 1\n");
  auto r = sweep(bin, {writeSweep(dir, "  time_limt: \"10\"\n"), "--out", out, "--engine", "slurm"});
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(test::contains(r.output, "engine.time_limt: unknown key; did you mean 'time_limit'?")) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "slurm", "--jobs", "2"});
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(test::contains(r.output, "--jobs is for --engine local")) << r.output;
  r = sweep(bin, {writeSweep(dir), "--out", out, "--engine", "pbs"});
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(test::contains(r.output, "--engine expects local or slurm, got 'pbs'")) << r.output;
  EXPECT_FALSE(fs::exists(out + "/slurm/job_id"));
}

// What each array task runs, outside Slurm: complete -> skipped; TERM -> checkpoint, exit 0;
// again -> resumes from the checkpoint and completes (identity of the result: test_cluster).
TEST(SlurmSubmit, TaskRunnerSkipsResumesOrStarts) {
  test::TempDir dir("slurm-task");
  const std::string out = dir / "out", bin = dir / "bin";
  fakeTool(bin, "sbatch", "echo 77\n");
  const std::string file = dir / "sweep.yaml";
  writeFile(file, "sweep:\n  name: tiny\n  base: " + tinyCase() +
                      "\n  mu_r_pp: [0.1, 3.0]\n  mu_r_pm: [1.0]\n"
                      "  overrides: {run.end_time: 2.0e-5, output.plots: false, checkpoint.every_windows: 200}\n");
  auto r = sweep(bin, {file, "--out", out, "--engine", "slurm"});
  ASSERT_EQ(r.exitCode, 0) << r.output;
  fs::remove_all(out + "/cases");  // the task writes its config if it is missing
  // Task 0 in one go.
  r = test::runProcess({test::bin("orchestrator"), "sweep", "task", out, "0"}, 300s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "case pp0.1_pm1 (task 0): starting")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "case pp0.1_pm1: complete")) << r.output;
  r = test::runProcess({test::bin("orchestrator"), "sweep", "task", out, "0"}, 60s);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "case pp0.1_pm1 (task 0): complete, skipped")) << r.output;
  // Task 1 with a TERM after its first checkpoint, then again.
  const std::string caseDir = out + "/cases/pp3_pm1";
  test::BackgroundProcess bg({test::bin("orchestrator"), "sweep", "task", out, "1"}, dir / "task1.out");
  ASSERT_TRUE(
      test::waitFor([&] { return fs::exists(caseDir + "/checkpoints/200/manifest.json") || !bg.running(); }, 120s));
  bg.signal(SIGTERM);
  r = bg.wait(120s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ASSERT_TRUE(test::contains(r.output, "stopped with a checkpoint; run the task again to resume")) << r.output;
  r = test::runProcess({test::bin("orchestrator"), "sweep", "task", out, "1"}, 300s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(test::contains(r.output, "case pp3_pm1 (task 1): resuming from its newest checkpoint")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "case pp3_pm1: complete")) << r.output;
  r = sweep(bin, {"status", out});
  EXPECT_TRUE(test::contains(r.output, "2 done, 0 running, 0 pending, 0 failed")) << r.output;
  // Bad task arguments.
  r = test::runProcess({test::bin("orchestrator"), "sweep", "task", out, "7"}, 60s);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(test::contains(r.output, "index 7 is not a case of")) << r.output;
  r = test::runProcess({test::bin("orchestrator"), "sweep", "task", out, "x"}, 60s);
  EXPECT_EQ(r.exitCode, 2) << r.output;
}
