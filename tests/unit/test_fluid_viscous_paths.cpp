// Model A's viscous force per velocity unknown has two paths (fluid_service/src/ViscousStress.cpp):
// after a step, from the assembled momentum matrix (its arms and the self term it keeps);
// before one, recomputed from the geometry and eps. They must give the same bits, and the
// matrix path must be the one taken after a step (it is what makes the per-window sample
// cheap, issue 11).
#include <gtest/gtest.h>

#include "FluidCase.hpp"
#include "ParticleCloud.hpp"
#include "TestSupport.hpp"

using namespace cfddem;
using namespace cfddem::fluid;

TEST(FluidViscousPaths, MatrixAndGeometryPathsGiveTheSameBitsWithCutsWallsAndParticles) {
  // The study's box with its grain (Shortley-Weller cuts), the inlet beside the x and y
  // unknowns of the first plane (the tangential wall term) and a cloud of particles in eps.
  const protocol::pb::Configure c = test::fluidConfigure(test::sourceDir() + "/configs/study.yaml", 2);
  FluidSolver s;
  test::setUpFluid(s, c);
  test::ParticleCloud cloud(300, 3);
  const double dt = c.dt_fluid();
  for (int step = 0; step < 4; ++step) {
    s.setParticles(cloud.size(), cloud.ids.data(), cloud.x.data(), cloud.v.data(), cloud.r.data(), cloud.drag.data(),
                   dt);
    s.step(dt);
    cloud.move(20.0 * dt);
  }
  size_t nonzero = 0;
  for (int d = 0; d < 3; ++d) {
    std::vector<double> fromMatrix, fromGeometry;
    s.viscousForces(d, fromMatrix);
    s.viscousForcesFromGeometry(d, fromGeometry);
    ASSERT_EQ(fromMatrix.size(), fromGeometry.size());
    for (size_t q = 0; q < fromMatrix.size(); ++q) {
      ASSERT_EQ(fromMatrix[q], fromGeometry[q]) << "component " << d << ", unknown " << q;
      nonzero += fromMatrix[q] != 0.0;
    }
  }
  EXPECT_GT(nonzero, 1000u);
  // With the particles moved (eps changed, no step yet) the matrix is stale: viscousForces
  // must take the geometry path, whose result then differs from the stale matrix's.
  std::vector<double> stale[3];
  for (int d = 0; d < 3; ++d) s.viscousForces(d, stale[d]);
  cloud.move(200.0 * dt);
  s.setParticles(cloud.size(), cloud.ids.data(), cloud.x.data(), cloud.v.data(), cloud.r.data(), cloud.drag.data(), dt);
  size_t changed = 0;
  for (int d = 0; d < 3; ++d) {
    std::vector<double> dispatched, fromGeometry;
    s.viscousForces(d, dispatched);
    s.viscousForcesFromGeometry(d, fromGeometry);
    for (size_t q = 0; q < dispatched.size(); ++q) {
      ASSERT_EQ(dispatched[q], fromGeometry[q]) << d << " " << q;
      changed += dispatched[q] != stale[d][q];
    }
  }
  EXPECT_GT(changed, 100u) << "eps should have changed the viscous force";
}
