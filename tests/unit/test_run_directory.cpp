// The run directory's lock (RunLock) and atomic file writes (AtomicFile), in-process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "AtomicFile.hpp"
#include "RunError.hpp"
#include "RunLock.hpp"
#include "TestSupport.hpp"

using namespace cfddem;
namespace fs = std::filesystem;

TEST(RunLock, SecondLockIsRefusedNamingTheHolderAndReleasedAtDestruction) {
  test::TempDir dir("runlock");
  const std::string me = std::to_string(::getpid());
  {
    orch::RunLock first(dir.path());
    EXPECT_EQ(test::slurp(dir / "run.lock"), me + "\n");
    // flock belongs to the open file: a second open in the same process is refused too.
    try {
      orch::RunLock second(dir.path(), "report");
      FAIL() << "second lock taken";
    } catch (const orch::RunError& e) {
      EXPECT_TRUE(test::contains(e.what(), "in use by another orchestrator (pid " + me + " holds")) << e.what();
      EXPECT_TRUE(test::contains(e.what(), "then report again")) << e.what();
    }
  }
  EXPECT_NO_THROW(orch::RunLock again(dir.path()));
}

TEST(RunLock, StaleLockFileOfADeadHolderDoesNotBlock) {
  test::TempDir dir("runlock-stale");
  std::ofstream(dir / "run.lock") << "999999\n";
  orch::RunLock lock(dir.path());
  EXPECT_EQ(test::slurp(dir / "run.lock"), std::to_string(::getpid()) + "\n");
}

TEST(AtomicFile, ReplacesWholeOrLeavesTheOldFileAndNoTemporary) {
  test::TempDir dir("atomic");
  const std::string p = dir / "summary.json";
  orch::writeFileAtomically(p, "{\"a\": 1}\n");
  EXPECT_EQ(test::slurp(p), "{\"a\": 1}\n");
  orch::writeFileAtomically(p, "{\"a\": 2}\n");
  EXPECT_EQ(test::slurp(p), "{\"a\": 2}\n");
  const std::string missing = dir / "no-such-dir/summary.json";
  try {
    orch::writeFileAtomically(missing, "x");
    FAIL() << "wrote into a missing directory";
  } catch (const orch::WriteError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(e.error(), ENOENT);
  }
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u);  // summary.json only, no temporary left
}
