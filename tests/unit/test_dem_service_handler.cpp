// The DEM service's Configure handler: a Configure that lacks values, or carries one the
// DEM cannot work with, is a typed error naming the field (the service keeps no defaults).
#include <gtest/gtest.h>

#include "cfddem/dem/DemService.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/protocol/ProtocolError.hpp"

namespace {

/// The complete Configure of tests/physics/cases/dem_base.yaml, through the config factory.
cfddem::v1::Configure baseConfigure() {
  static const cfddem::orch::RunConfig rc =
      cfddem::orch::loadRunConfig(cfddem::test::sourceDir() + "/tests/physics/cases/dem_base.yaml");
  return rc.demConfigure;
}

}  // namespace

TEST(DemServiceHandler, IncompleteSetupIsATypedErrorNamingTheFields) {
  cfddem::dem::DemService svc;
  cfddem::v1::Configure c;
  c.set_dt_dem(1e-10);
  c.set_dt_fluid(1e-8);
  c.set_substeps(100);
  c.mutable_dem()->set_particle_diameter(1e-6);
  c.mutable_dem()->mutable_particle_material()->set_density(1451);
  c.mutable_dem()->mutable_particle_material()->set_shear_modulus(2e7);
  c.mutable_dem()->mutable_particle_material()->set_poisson_ratio(0.7);  // out of range
  cfddem::v1::ConfigureDone done;
  try {
    svc.configure(c, done);
    FAIL();
  } catch (const cfddem::protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), cfddem::v1::ERROR_CODE_INVALID_ARGUMENT);
    const std::string what = e.what();
    EXPECT_NE(what.find("dem.insertion"), std::string::npos) << what;
    EXPECT_NE(what.find("dem.particle_material.name"), std::string::npos) << what;
    EXPECT_EQ(what.find("dem.particle_material.density"), std::string::npos) << what;  // given
  }
}

TEST(DemServiceHandler, CompleteSetupIsAccepted) {
  cfddem::dem::DemService svc;
  cfddem::v1::ConfigureDone done;
  ASSERT_NO_THROW(svc.configure(baseConfigure(), done));
  bool named = false;
  for (const auto& w : done.notes()) named = named || w.find("normal=jkr") != std::string::npos;
  EXPECT_TRUE(named) << "the service reports the contact law it built";
  // ... as information: its start-up lines are no warnings in orchestrator.log.
  for (const auto& w : done.warnings()) EXPECT_EQ(w.find("dem_service: contact law"), std::string::npos) << w;
}

TEST(DemServiceHandler, CompleteSetupWithAnImpossibleValueIsRefusedNamingTheField) {
  // Complete, so requireComplete passes; nu = 0.7 makes E* negative (docs/physics.md §1), which
  // the DEM refuses through the registry's range for poisson_ratio.
  cfddem::v1::Configure c = baseConfigure();
  c.mutable_dem()->mutable_particle_material()->set_poisson_ratio(0.7);
  cfddem::dem::DemService svc;
  cfddem::v1::ConfigureDone done;
  try {
    svc.configure(c, done);
    FAIL() << "accepted poisson_ratio 0.7";
  } catch (const cfddem::protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), cfddem::v1::ERROR_CODE_INVALID_ARGUMENT);
    const std::string what = e.what();
    EXPECT_NE(what.find("dem.particle_material.poisson_ratio: 0.7 is out of range"), std::string::npos) << what;
    EXPECT_EQ(what.find("missing"), std::string::npos) << "complete: nothing may be reported missing\n" << what;
  }
}

TEST(DemServiceHandler, UnknownContactKeyIsRefusedListingTheKnownOnes) {
  cfddem::v1::Configure c = baseConfigure();
  c.mutable_dem()->mutable_contact()->set_rolling("cdtt");
  cfddem::dem::DemService svc;
  cfddem::v1::ConfigureDone done;
  try {
    svc.configure(c, done);
    FAIL();
  } catch (const cfddem::protocol::ServiceError& e) {
    EXPECT_NE(std::string(e.what()).find("expected none|cdt|cdt_relative|epsd|epsd2"), std::string::npos) << e.what();
  }
}

TEST(DemServiceHandler, CohesionModelIsRefusedNamingTheKey) {
  // SJKR cohesion is LIGGGHTS' (dem_liggghts); dem_service refuses it at configure.
  cfddem::v1::Configure c = baseConfigure();
  c.mutable_dem()->mutable_contact()->set_normal("hertz");
  c.mutable_dem()->mutable_contact()->set_cohesion("sjkr");
  cfddem::dem::DemService svc;
  cfddem::v1::ConfigureDone done;
  try {
    svc.configure(c, done);
    FAIL() << "cohesion sjkr accepted";
  } catch (const cfddem::protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), cfddem::v1::ERROR_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("dem.contact.cohesion: 'sjkr' is not implemented by dem_service (it implements none; dem_service's adhesion is normal jkr"), std::string::npos)
        << e.what();
  }
}

// A restart runs on the thread count of the configuration it is started with, not the
// checkpoint's (a state continues bit for bit with any count: test_dem_threads); restored
// without a configure first, the service takes the checkpoint's.
TEST(DemServiceHandler, ARestoredStateRunsOnTheConfiguredThreadCount) {
  auto written = baseConfigure();
  written.mutable_dem()->set_threads(2);
  cfddem::test::TempDir dir("dem-threads-state");
  std::vector<std::string> files;
  {
    cfddem::dem::DemService svc;
    cfddem::v1::ConfigureDone done;
    svc.configure(written, done);
    files = svc.writeState(dir.path(), 0);
  }
  auto now = written;
  now.mutable_dem()->set_threads(1);
  cfddem::dem::DemService back;
  cfddem::v1::ConfigureDone done;
  back.configure(now, done);
  back.readState(dir.path(), files);
  EXPECT_EQ(back.system()->configure().dem().threads(), 1u) << "the running configuration's count";
  cfddem::dem::DemService cold;
  cold.readState(dir.path(), files);
  EXPECT_EQ(cold.system()->configure().dem().threads(), 2u) << "no configure: the checkpoint's count";
}
