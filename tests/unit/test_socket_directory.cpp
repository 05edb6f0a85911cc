// The private socket directories of the orchestrators: one left behind by a killed
// orchestrator (kill -9 runs no destructor) is removed by the next one, and nothing else
// is (issue 13, item 9).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "SocketDirectory.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;
namespace fs = std::filesystem;

namespace {

/// The PID of a process that has ended (a child, reaped).
long deadPid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  int status = 0;
  ::waitpid(p, &status, 0);
  return p;
}

std::string makeDir(const test::TempDir& root, const std::string& name, const std::string& owner) {
  const std::string d = root / name;
  fs::create_directories(d);
  writeFile(d + "/fluid-0.sock", "");
  if (!owner.empty()) writeFile(d + "/owner", owner + "\n");
  return d;
}

}  // namespace

TEST(SocketDirectory, ProcessIdentityIsPidAndStartTime) {
  const std::string me = orch::processIdentity(::getpid());
  ASSERT_FALSE(me.empty());
  EXPECT_EQ(me.rfind(std::to_string(::getpid()) + " ", 0), 0u) << me;
  EXPECT_EQ(me, orch::processIdentity(::getpid())) << "stable";
  EXPECT_EQ(orch::processIdentity(deadPid()), "");
}

TEST(SocketDirectory, OnlyDirectoriesOfDeadOrchestratorsAreRemoved) {
  test::TempDir root("socket-dirs");
  const long dead = deadPid();
  const std::string stale = makeDir(root, "cfddem-dead01", std::to_string(dead) + " 12345");
  // The PID lives but belongs to another process now (other start time): stale too.
  const std::string reused = makeDir(root, "cfddem-reuse1", std::to_string(::getpid()) + " 1");
  const std::string live = makeDir(root, "cfddem-live01", orch::processIdentity(::getpid()));
  const std::string parent = makeDir(root, "cfddem-live02", orch::processIdentity(::getppid()));
  const std::string unowned = makeDir(root, "cfddem-noown1", "");
  const std::string garbled = makeDir(root, "cfddem-garbl1", "not a pid");
  const std::string other = makeDir(root, "other-dead01", std::to_string(dead) + " 12345");
  const std::string target = makeDir(root, "elsewhere", std::to_string(dead) + " 12345");
  fs::create_directory_symlink(target, root / "cfddem-link01");

  const auto removed = orch::removeStaleSocketDirectories(root.path());
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(reused));
  for (const auto& kept : {live, parent, unowned, garbled, other, target}) EXPECT_TRUE(fs::exists(kept)) << kept;
  EXPECT_TRUE(fs::is_symlink(root / "cfddem-link01"));
  EXPECT_TRUE(fs::exists(target + "/owner")) << "a link is not followed";
}

TEST(SocketDirectory, NewDirectoryCleansStaleOnesAndRecordsItsOwner) {
  test::TempDir root("socket-dir-new");
  const std::string stale = makeDir(root, "cfddem-dead02", std::to_string(deadPid()) + " 777");
  std::string path;
  {
    orch::SocketDirectory dir(root.path());
    path = dir.path();
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_EQ(fs::path(path).filename().string().rfind("cfddem-", 0), 0u) << path;
    EXPECT_EQ(readFile(path + "/owner"), orch::processIdentity(::getpid()) + "\n");
    EXPECT_EQ(fs::status(path).permissions() & fs::perms::all, fs::perms::owner_all);
    // A second orchestrator beside it leaves it alone: its owner is alive.
    orch::SocketDirectory second(root.path());
    EXPECT_TRUE(fs::exists(path));
  }
  EXPECT_FALSE(fs::exists(path));
}
