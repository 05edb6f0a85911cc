// The DEM's deposited flags (dem_service/models/Deposited.hpp) on constructed contact
// graphs: the definition of the deposit analysis (physics.md 6), planes do not count.
#include <gtest/gtest.h>

#include <stdexcept>

#include "Deposited.hpp"

using cfddem::dem::depositedFlags;

TEST(Deposited, ConnectedToAGrainThroughParticleContacts) {
  // Chain 0-1-2 with 0 on a grain, pair 3-4 free, 5 alone.
  const auto dep = depositedFlags(6, {{0, 1}, {2, 1}, {3, 4}}, {0});
  EXPECT_EQ(dep, (std::vector<char>{1, 1, 1, 0, 0, 0}));
}

TEST(Deposited, NothingOnAGrainMeansNothingDeposited) {
  // A particle resting on a wall plane only: the caller passes no grain contact for it.
  EXPECT_EQ(depositedFlags(3, {{0, 1}, {1, 2}}, {}), (std::vector<char>(3, 0)));
}

TEST(Deposited, SeveralSeedsAndDuplicatesCountOnce) {
  const auto dep = depositedFlags(5, {{0, 1}, {3, 4}}, {1, 1, 4});
  EXPECT_EQ(dep, (std::vector<char>{1, 1, 0, 1, 1}));
}

TEST(Deposited, OutOfRangeIndicesAreRefused) {
  EXPECT_THROW(depositedFlags(2, {{0, 2}}, {}), std::invalid_argument);
  EXPECT_THROW(depositedFlags(2, {}, {5}), std::invalid_argument);
}
