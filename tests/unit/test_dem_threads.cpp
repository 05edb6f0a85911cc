// The DEM's threaded force loop (issue 11, item 4): the force loop runs in fixed chunks of
// particles taken by whichever thread is free, with the cross-chunk reactions added in a
// fixed order (DemSystem.hpp), so a run gives the same bits with 1 or 2 threads, twice in a
// row, and a state written with 2 threads continues bit for bit with 1.
// The case (tests/tsan/threads.yaml) has sticky
// particles inserted fast, carried through the outlet, deposited on a grain, with
// cdt_relative rolling: every serial event of the loop happens often.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "cfddem/dem/DemSystem.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"

using namespace cfddem;

namespace {
struct Outcome {
  std::vector<uint64_t> id;
  std::vector<dem::Vec3> x, v, w;
  dem::DemCounters d;
};

std::unique_ptr<dem::DemSystem> makeSystem(unsigned threads, const char* rolling = nullptr) {
  orch::RunConfig rc = orch::loadRunConfig(test::sourceDir() + "/tests/tsan/threads.yaml");
  rc.demConfigure.mutable_dem()->set_threads(threads);
  if (rolling) rc.demConfigure.mutable_dem()->mutable_contact()->set_rolling(rolling);
  auto s = std::make_unique<dem::DemSystem>(rc.demConfigure);
  s->setUniformFluid(3.0 * 3.14159265358979 * 1.467e-3 * 1e-6, {0.0, 0.0, 40.0}, {0.0, 0.0, 0.0});
  return s;
}

void advance(dem::DemSystem& s, uint64_t windows) {
  const uint64_t substeps = orch::loadRunConfig(test::sourceDir() + "/tests/tsan/threads.yaml").demConfigure.substeps();
  for (uint64_t k = 0; k < windows; ++k) {
    s.resetDragAccumulators();
    s.run(substeps);
  }
}

Outcome outcomeOf(const dem::DemSystem& s) {
  Outcome o;
  o.id = s.ids();
  o.x = s.positions();
  o.v = s.velocities();
  for (size_t i = 0; i < s.size(); ++i) o.w.push_back(s.angularVelocities()[i]);
  o.d = s.diagnostics();
  return o;
}

Outcome runWith(unsigned threads, uint64_t windows, const char* rolling = nullptr) {
  auto s = makeSystem(threads, rolling);
  advance(*s, windows);
  return outcomeOf(*s);
}

// Runs `before` windows on `writer` threads, writes the state, restores it into a system of
// `reader` threads and runs `after` more windows there; *generatedAtWrite is the writer's
// generated count when it wrote.
Outcome restoredRun(unsigned writer, uint64_t before, unsigned reader, uint64_t after, const char* tag,
                    uint64_t* generatedAtWrite) {
  test::TempDir dir(tag);
  {
    auto a = makeSystem(writer);
    advance(*a, before);
    *generatedAtWrite = a->diagnostics().generated;
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::Create);
    a->writeState(f);
  }
  auto b = makeSystem(reader);
  {
    Hdf5File f(dir / "s.h5", Hdf5File::Mode::ReadOnly);
    b->readState(f);
  }
  advance(*b, after);
  return outcomeOf(*b);
}

bool sameBits(const std::vector<dem::Vec3>& a, const std::vector<dem::Vec3>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(dem::Vec3)) == 0);
}
}  // namespace

TEST(DemThreads, RunsGiveTheSameBitsForEveryThreadCount) {
  const Outcome one = runWith(1, 60);
  ASSERT_GT(one.d.generated, 50u);
  ASSERT_GT(one.d.penetrated, 0u);
  ASSERT_GT(one.d.contactsPP + one.d.contactsPG, 0u);
  ASSERT_GT(one.d.neighborBuilds, 10u);
  // More than one chunk (64 particles each), so that reactions cross between chunks.
  ASSERT_GT(one.id.size(), 128u);
  for (unsigned t : {2u}) {  // not more threads than this machine has cores: the barrier spins
    const Outcome a = runWith(t, 60), b = runWith(t, 60);
    for (const Outcome* o : {&a, &b}) {
      EXPECT_EQ(o->id, one.id) << t << " threads";
      EXPECT_TRUE(sameBits(o->x, one.x)) << t << " threads: positions differ from 1 thread's";
      EXPECT_TRUE(sameBits(o->v, one.v)) << t << " threads: velocities differ from 1 thread's";
      EXPECT_TRUE(sameBits(o->w, one.w)) << t << " threads: angular velocities differ from 1 thread's";
      EXPECT_EQ(o->d.generated, one.d.generated) << t << " threads";
      EXPECT_EQ(o->d.penetrated, one.d.penetrated) << t << " threads";
      EXPECT_EQ(o->d.contactsPP, one.d.contactsPP) << t << " threads";
      EXPECT_EQ(o->d.contactsPG, one.d.contactsPG) << t << " threads";
    }
  }
}

TEST(DemThreads, TheStudysRollingLawGivesTheSameBitsOnTwoThreads) {
  // cdt (configs/study.yaml): no serial part each step, so a partner of the other thread's
  // home is read from the ghost its home thread wrote after the kick (DemSystem.hpp), not
  // from a copy the serial part makes. After the last insertion (window 80 of 120) the
  // serial part runs only at neighbour rebuilds.
  const Outcome one = runWith(1, 120, "cdt");
  ASSERT_GT(one.id.size(), 128u);
  ASSERT_GT(one.d.contactsPP, 0u);
  const Outcome two = runWith(2, 120, "cdt");
  EXPECT_EQ(two.id, one.id);
  EXPECT_TRUE(sameBits(two.x, one.x)) << "positions differ from 1 thread's";
  EXPECT_TRUE(sameBits(two.v, one.v)) << "velocities differ from 1 thread's";
  EXPECT_TRUE(sameBits(two.w, one.w)) << "angular velocities differ from 1 thread's";
  EXPECT_EQ(two.d.contactsPP, one.d.contactsPP);
  EXPECT_EQ(two.d.contactsPG, one.d.contactsPG);
}

TEST(DemThreads, AStateWrittenWithTwoThreadsContinuesBitForBitWithOne) {
  const Outcome straight = runWith(2, 60);
  uint64_t generated = 0;
  const Outcome resumed = restoredRun(2, 30, 1, 30, "dem-threads-state", &generated);
  EXPECT_EQ(resumed.id, straight.id);
  EXPECT_TRUE(sameBits(resumed.x, straight.x)) << "positions differ after the restore with 1 thread";
  EXPECT_TRUE(sameBits(resumed.v, straight.v)) << "velocities differ after the restore with 1 thread";
  EXPECT_TRUE(sameBits(resumed.w, straight.w)) << "angular velocities differ after the restore with 1 thread";
  EXPECT_EQ(resumed.d.generated, straight.d.generated);
}

TEST(DemThreads, ARestoreAfterTheLastInsertionContinuesBitForBit) {
  // After the last insertion the forces stay valid across windows, so a restored run starts
  // from the stored forces: the cdt_relative contacts of the last force pass must come back.
  const Outcome straight = runWith(1, 90);
  uint64_t generated = 0;
  const Outcome resumed = restoredRun(1, 80, 1, 10, "dem-threads-state-late", &generated);
  ASSERT_EQ(generated, 400u);  // the state is written after the last insertion
  EXPECT_EQ(resumed.id, straight.id);
  EXPECT_TRUE(sameBits(resumed.x, straight.x)) << "positions differ after the restore";
  EXPECT_TRUE(sameBits(resumed.w, straight.w)) << "angular velocities differ after the restore";
}
