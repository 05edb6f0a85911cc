// Checkpoint directories: atomic commit, checksum verification, pruning.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "CheckpointStore.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Sha256.hpp"

using namespace cfddem;
using namespace cfddem::orch;
namespace fs = std::filesystem;

namespace {
std::string makeCheckpoint(CheckpointStore& store, uint64_t window, const std::string& payload) {
  const std::string tmp = store.beginTemp(window);
  {
    std::ofstream(tmp + "/dem.h5") << payload;
  }
  nlohmann::json m;
  m["format"] = "cfddem-checkpoint";
  m["window"] = window;
  store.commit(tmp, store.pathFor(window), m, {"dem.h5"});
  return store.pathFor(window);
}
}  // namespace

TEST(CheckpointStore, CommitIsCompleteAndVerifies) {
  test::TempDir d("ckpt");
  CheckpointStore store(d / "checkpoints");
  const auto p = makeCheckpoint(store, 100, "state at 100");
  EXPECT_TRUE(fs::exists(p + "/manifest.json"));
  auto info = CheckpointStore::verify(p);
  EXPECT_EQ(info.window, 100u);
  EXPECT_EQ(info.manifest["files"]["dem.h5"].get<std::string>(), sha256Hex("state at 100"));
  // No temporary left behind.
  for (const auto& e : fs::directory_iterator(store.root())) EXPECT_EQ(e.path().filename().string(), "100");
}

TEST(CheckpointStore, CorruptCheckpointIsSkippedForThePreviousOne) {
  test::TempDir d("ckpt-corrupt");
  CheckpointStore store(d / "checkpoints");
  makeCheckpoint(store, 100, "a");
  const auto p2 = makeCheckpoint(store, 200, "b");
  {
    std::ofstream(p2 + "/dem.h5") << "flipped bits";
  }
  std::vector<std::string> warnings;
  auto info = store.newestValid(warnings);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->window, 100u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("checksum of 'dem.h5'"), std::string::npos) << warnings[0];
}

TEST(CheckpointStore, DirectoryWithoutManifestIsIncomplete) {
  test::TempDir d("ckpt-incomplete");
  CheckpointStore store(d / "checkpoints");
  makeCheckpoint(store, 100, "a");
  fs::create_directories(store.pathFor(300));
  std::vector<std::string> warnings;
  auto info = store.newestValid(warnings);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->window, 100u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no manifest.json"), std::string::npos);
}

TEST(CheckpointStore, MissingListedFileIsReported) {
  test::TempDir d("ckpt-missing");
  CheckpointStore store(d / "checkpoints");
  const auto p = makeCheckpoint(store, 5, "a");
  fs::remove(p + "/dem.h5");
  EXPECT_THROW(CheckpointStore::verify(p), CheckpointError);
}

TEST(CheckpointStore, PruneKeepsTheNewest) {
  test::TempDir d("ckpt-prune");
  CheckpointStore store(d / "checkpoints");
  for (uint64_t w : {10, 20, 30, 40, 50}) makeCheckpoint(store, w, std::to_string(w));
  store.prune(2);
  EXPECT_EQ(store.windows(), (std::vector<uint64_t>{40, 50}));
}
