// The one definition of "deposited" (protocol/include/cfddem/protocol/Deposited.hpp,
// protocol/SCHEMA.md) on constructed contact graphs (docs/physics.md §6), planes do not count;
// and the DEM's deposited counter on a pair resting on a plane and on a grain.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cfddem/dem/DemSystem.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/protocol/Deposited.hpp"

using cfddem::protocol::schema::depositedFlags;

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

// ------------------------------------------------------------------ in the DEM

namespace {

cfddem::v1::Configure periodicBase() {
  static const cfddem::orch::RunConfig rc =
      cfddem::orch::loadRunConfig(cfddem::test::sourceDir() + "/tests/physics/cases/dem_base.yaml");
  cfddem::v1::Configure c = rc.demConfigure;
  c.mutable_dem()->clear_obstacles();
  c.mutable_dem()->mutable_obstacles()->set_material("ceramic");
  for (int f = 0; f < 6; ++f)
    c.mutable_dem()->mutable_domain()->set_particle_boundary(f, cfddem::v1::BOUNDARY_KIND_PERIODIC);
  c.mutable_dem()->mutable_gravity()->set_z(0.0);
  return c;
}

}  // namespace

TEST(Deposited, TheDemCountsGrainNetworksNotWallPlanes) {
  using cfddem::dem::DemSystem;
  // Two touching particles on a wall plane z = 5 um: in contact with the plane, not deposited.
  cfddem::v1::Configure c = periodicBase();
  c.mutable_dem()->add_wall_planes_z(5e-6);
  DemSystem onWall(c);
  const double R = onWall.radius();
  onWall.addParticle({10e-6, 10e-6, 5e-6 + 0.99 * R}, {});
  onWall.addParticle({10e-6 + 1.98 * R, 10e-6, 5e-6 + 0.99 * R}, {});
  onWall.run(1);
  EXPECT_EQ(onWall.diagnostics().contactsPW, 2u);
  EXPECT_EQ(onWall.diagnostics().contactsPP, 1u);
  EXPECT_EQ(onWall.diagnostics().deposited, 0u) << "a wall plane does not make a particle deposited";

  // The same pair with one particle on a grain instead: both deposited.
  cfddem::v1::Configure g = periodicBase();
  auto* ob = g.mutable_dem()->mutable_obstacles();
  for (double x : {10e-6, 10e-6, 5e-6 - 2e-6}) ob->add_centre(x);
  ob->add_radius(2e-6);
  DemSystem onGrain(g);
  onGrain.addParticle({10e-6, 10e-6, 5e-6 + 0.99 * R}, {});
  onGrain.addParticle({10e-6 + 1.98 * R, 10e-6, 5e-6 + 0.99 * R}, {});
  onGrain.run(1);
  EXPECT_EQ(onGrain.diagnostics().contactsPG, 1u);
  EXPECT_EQ(onGrain.diagnostics().deposited, 2u) << "on a grain, and connected to one through a particle contact";
}
