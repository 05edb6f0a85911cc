// The Slurm engine's pure parts: the sweep file's engine: block (validation, every bad
// value named), Slurm time limits, the --array list and the generated batch script.
#include <gtest/gtest.h>

#include <string>

#include "ConfigNode.hpp"
#include "SlurmEngine.hpp"
#include "Sweep.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;

namespace {
std::string tinyCase() { return test::sourceDir() + "/tests/integration/cases/study_tiny.yaml"; }

/// A two-case sweep file with the given engine block (YAML text, indented by two).
std::string sweepFile(const test::TempDir& dir, const std::string& engine) {
  const std::string f = dir / "sweep.yaml";
  writeFile(f, "sweep:\n  name: tiny\n  base: " + tinyCase() + "\n  mu_r_pp: [0.1, 3.0]\n  mu_r_pm: [1.0]\n" +
                   (engine.empty() ? "" : "engine:\n" + engine));
  return f;
}

std::string loadError(const std::string& file) {
  try {
    orch::loadSweepConfig(file);
  } catch (const orch::ConfigError& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST(SlurmEngine, TimeLimitsInEverySlurmFormat) {
  EXPECT_EQ(orch::parseSlurmTimeLimit("30"), 30 * 60);
  EXPECT_EQ(orch::parseSlurmTimeLimit("30:15"), 30 * 60 + 15);
  EXPECT_EQ(orch::parseSlurmTimeLimit("02:00:05"), 2 * 3600 + 5);
  EXPECT_EQ(orch::parseSlurmTimeLimit("1-12"), 86400 + 12 * 3600);
  EXPECT_EQ(orch::parseSlurmTimeLimit("1-12:30"), 86400 + 12 * 3600 + 30 * 60);
  EXPECT_EQ(orch::parseSlurmTimeLimit("2-00:00:10"), 2 * 86400 + 10);
  for (const char* bad : {"", "1h", "1:2:3:4", "-5", "1-", "a-10", "10:xx", "1-2:3:4:5"})
    EXPECT_EQ(orch::parseSlurmTimeLimit(bad), -1) << bad;
}

// A field after the leading one stays within its clock range: "25:99:99" used to be taken
// as 25 h 100 min 39 s. The leading field is free (90 minutes, 48 hours).
TEST(SlurmEngine, TimeLimitFieldsAfterTheFirstAreInRange) {
  for (const char* bad : {"25:99:99", "02:60:00", "02:00:60", "30:60", "1-24", "1-23:60", "1-00:00:60"})
    EXPECT_EQ(orch::parseSlurmTimeLimit(bad), -1) << bad;
  EXPECT_EQ(orch::parseSlurmTimeLimit("90:00"), 90 * 60);
  EXPECT_EQ(orch::parseSlurmTimeLimit("48:00:00"), 48 * 3600);
  EXPECT_EQ(orch::parseSlurmTimeLimit("1-23:59:59"), 86400 + 23 * 3600 + 59 * 60 + 59);
  EXPECT_EQ(orch::parseSlurmTimeLimit("600"), 600 * 60);
  test::TempDir dir("slurm-time");
  const std::string msg = loadError(sweepFile(dir, "  time_limit: \"25:99:99\"\n"));
  EXPECT_TRUE(test::contains(msg, "engine.time_limit: '25:99:99' is not a Slurm time limit")) << msg;
}

TEST(SlurmEngine, ArraySpecCompressesRunsAndAddsTheThrottle) {
  EXPECT_EQ(orch::slurmArraySpec({0, 1, 2, 3, 5, 7, 8}, 2), "0-3,5,7-8%2");
  EXPECT_EQ(orch::slurmArraySpec({4}, 0), "4");
  EXPECT_EQ(orch::slurmArraySpec({3, 1, 2, 2}, 0), "1-3");
}

TEST(SlurmEngine, EngineBlockIsReadWithDefaults) {
  test::TempDir dir("slurm-engine");
  const auto c = orch::loadSweepConfig(sweepFile(dir, ""));
  EXPECT_EQ(c.slurm.timeLimit, "01:00:00");
  EXPECT_EQ(c.slurm.cpusPerTask, 2);
  EXPECT_EQ(c.slurm.throttle, 0);
  EXPECT_EQ(c.slurm.signalSeconds, 120);
  const auto d = orch::loadSweepConfig(
      sweepFile(dir,
                "  partition: short\n  time_limit: \"0-02:00\"\n  cpus_per_task: 4\n  account: proj42\n"
                "  throttle: 6\n  signal_seconds: 300\n  extra_options: [\"--mem=4G\", \"--qos=normal\"]\n"));
  EXPECT_EQ(d.slurm.partition, "short");
  EXPECT_EQ(d.slurm.timeLimitSeconds, 7200);
  EXPECT_EQ(d.slurm.cpusPerTask, 4);
  EXPECT_EQ(d.slurm.account, "proj42");
  EXPECT_EQ(d.slurm.throttle, 6);
  EXPECT_EQ(d.slurm.signalSeconds, 300);
  ASSERT_EQ(d.slurm.extraOptions.size(), 2u);
  EXPECT_EQ(d.slurm.extraOptions[1], "--qos=normal");
}

TEST(SlurmEngine, BadEngineBlockNamesEveryProblem) {
  test::TempDir dir("slurm-engine-bad");
  const std::string unknown = loadError(sweepFile(dir, "  partiton: short\n"));
  EXPECT_TRUE(test::contains(unknown, "engine.partiton: unknown key")) << unknown;
  EXPECT_TRUE(test::contains(unknown, "did you mean 'partition'")) << unknown;
  EXPECT_TRUE(test::contains(unknown, "sweep.yaml")) << unknown;

  const std::string bad = loadError(sweepFile(
      dir, "  time_limit: 2h\n  cpus_per_task: 0\n  partition: \"a b\"\n  extra_options: [\"--array=1-3\", mem]\n"));
  EXPECT_TRUE(test::contains(bad, "engine.time_limit: '2h' is not a Slurm time limit")) << bad;
  EXPECT_TRUE(test::contains(bad, "engine.cpus_per_task")) << bad;
  EXPECT_TRUE(test::contains(bad, "engine.partition: 'a b'")) << bad;
  EXPECT_TRUE(test::contains(bad, "'--array=1-3': the sweep sets --array itself")) << bad;
  EXPECT_TRUE(test::contains(bad, "[1] 'mem': expected one sbatch option")) << bad;

  const std::string late = loadError(sweepFile(dir, "  time_limit: \"05:00\"\n  signal_seconds: 300\n"));
  EXPECT_TRUE(test::contains(late, "engine.signal_seconds: 300 s is not before the end of time_limit 05:00")) << late;
}

TEST(SlurmEngine, BatchScriptIsOneArrayOfResumableTasks) {
  test::TempDir dir("slurm-script");
  const auto c = orch::loadSweepConfig(
      sweepFile(dir,
                "  partition: short\n  time_limit: \"04:00:00\"\n  cpus_per_task: 3\n  account: proj42\n"
                "  throttle: 2\n  signal_seconds: 600\n  extra_options: [\"--mem=8G\"]\n"));
  const std::string s = orch::slurmBatchScript(c, {"/scratch/sw", "/opt/cfddem/bin/orchestrator", {0, 1}});
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line : {"#SBATCH --array=0-1%2\n", "#SBATCH --time=04:00:00\n", "#SBATCH --cpus-per-task=3\n",
                           "#SBATCH --partition=short\n", "#SBATCH --account=proj42\n", "#SBATCH --requeue\n",
                           "#SBATCH --signal=B:TERM@600\n", "#SBATCH --open-mode=append\n",
                           "#SBATCH --output=/scratch/sw/slurm/logs/task-%a.out\n", "#SBATCH --chdir=/scratch/sw\n",
                           "#SBATCH --mem=8G\n", "#SBATCH --job-name=tiny\n", "#   0 pp0.1_pm1\n", "#   1 pp3_pm1\n"})
    EXPECT_TRUE(test::contains(s, line)) << line << "\n" << s;
  // The batch shell becomes the task runner, so B:TERM reaches it.
  EXPECT_TRUE(test::contains(s,
                             "\nexec '/opt/cfddem/bin/orchestrator' sweep task '/scratch/sw' "
                             "\"${SLURM_ARRAY_TASK_ID:?"))
      << s;
  // #SBATCH lines stop at the first command: every one comes before the exec.
  EXPECT_LT(s.rfind("#SBATCH"), s.find("\nexec "));
  // Only the cases asked for; no partition/account lines when none is configured.
  const auto d = orch::loadSweepConfig(sweepFile(dir, ""));
  const std::string t = orch::slurmBatchScript(d, {"/w", "/o", {1}});
  EXPECT_TRUE(test::contains(t, "#SBATCH --array=1\n")) << t;
  EXPECT_FALSE(test::contains(t, "--partition")) << t;
  EXPECT_FALSE(test::contains(t, "--account")) << t;
  EXPECT_FALSE(test::contains(t, "#   0 ")) << t;
}

// Each grid value is one case directory (named by the value at 6 significant digits): a
// value given twice, or two that name the same case, would share one directory (one run
// refused by the other's lock, yet both listed as complete). Refused, naming both.
TEST(SweepGrid, RepeatedValuesAreRefusedNamingBoth) {
  test::TempDir dir("sweep-grid");
  auto grid = [&](const std::string& pp, const std::string& pm) {
    const std::string f = dir / "grid.yaml";
    writeFile(f, "sweep:\n  name: g\n  base: " + tinyCase() + "\n  mu_r_pp: " + pp + "\n  mu_r_pm: " + pm + "\n");
    return loadError(f);
  };
  const std::string same = grid("[0.5, 0.5]", "[1.0]");
  EXPECT_TRUE(test::contains(same, "grid.yaml:4:")) << same;
  EXPECT_TRUE(test::contains(same, "sweep.mu_r_pp: [1] 0.5 repeats [0] 0.5; each value of the grid must be distinct"))
      << same;
  const std::string named = grid("[0.1, 0.3]", "[1.0, 2.0, 1.0000001]");
  EXPECT_TRUE(test::contains(named, "sweep.mu_r_pm: [2] 1.0000001 repeats [0] 1 at the 6 significant digits that "
                                    "name the case ('1')"))
      << named;
  EXPECT_EQ(grid("[0.1, 0.3, 3.0]", "[1.0, 2.0]"), "");
}
