// Checkpoint directories: atomic commit, checksum verification, pruning; the diagnostics
// time series: append, reopen, truncate on resume.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "CheckpointStore.hpp"
#include "DiagnosticsSeries.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Sha256.hpp"
#include "cfddem/protocol/Messages.hpp"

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

TEST(Sha256, KnownVector) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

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

TEST(DiagnosticsSeries, AppendReopenTruncate) {
  test::TempDir d("diag");
  const std::string path = d / "diagnostics.h5";
  {
    DiagnosticsSeries s(path);
    for (uint64_t w = 1; w <= 5; ++w) {
      v1::Diagnostics f, m;
      protocol::addScalar(f, "pressure_drop", 10.0 * w);
      protocol::addScalar(m, "generated", w);
      if (w >= 3) protocol::addScalar(m, "late", 1.0);
      s.append(w, w * 1e-8, 0.1 * w, f, m);
    }
  }
  {
    DiagnosticsSeries s(path);
    EXPECT_EQ(s.rows(), 5u);
    s.truncateAfter(3);
    EXPECT_EQ(s.rows(), 3u);
  }
  auto cols = readDiagnostics(path);
  ASSERT_EQ(cols["window"].size(), 3u);
  EXPECT_DOUBLE_EQ(cols["fluid/pressure_drop"][2], 30.0);
  EXPECT_TRUE(std::isnan(cols["dem/late"][0]));
  EXPECT_DOUBLE_EQ(cols["dem/late"][2], 1.0);
}

TEST(Hdf5File, RoundTripAndTypedErrors) {
  test::TempDir d("h5");
  const std::string path = d / "x.h5";
  {
    Hdf5File f(path, Hdf5File::Mode::Create);
    f.write<double>("/a/b/values", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, {2, 3});
    f.write<uint64_t>("/ids", {7, 8});
    f.setAttribute("/", "name", std::string("hello"));
    f.setAttribute("/a", "count", int64_t{42});
  }
  Hdf5File f(path, Hdf5File::Mode::ReadOnly);
  EXPECT_EQ(f.shape("/a/b/values"), (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(f.read<double>("/a/b/values")[4], 5.0);
  EXPECT_EQ(f.read<uint64_t>("/ids")[1], 8u);
  EXPECT_EQ(f.stringAttribute("/", "name"), "hello");
  EXPECT_EQ(f.intAttribute("/a", "count"), 42);
  EXPECT_EQ(f.typeName("/ids"), "uint64");
  EXPECT_FALSE(f.exists("/nope/deeper"));
  try {
    f.readExact<double>("/a/b/values", 5);
    FAIL();
  } catch (const Hdf5Error& e) {
    EXPECT_NE(std::string(e.what()).find("has 6 values, expected 5"), std::string::npos);
  }
  EXPECT_THROW(f.read<double>("/missing"), Hdf5Error);
  EXPECT_THROW(Hdf5File(d / "absent.h5", Hdf5File::Mode::ReadOnly), Hdf5Error);
}
