// dem_liggghts, the LIGGGHTS-backed DEM service, cross-validated against dem_service
// (issue 12). Every test skips with a message where LIGGGHTS is not installed
// (scripts/install_deps.sh installs it, so CI runs them).
//  - a binary Hertz collision: restitution and contact time within 2 % of dem_service's;
//  - a dilute suspension carried through the domain by mock_fluid: the same penetrated count
//    and mean outlet time within the statistical tolerance stated at the test;
//  - the coupled quick case through fluid_service: pressure drops within 2 % while no
//    particle has deposited;
//  - a relaxation time far shorter than the DEM step integrates stably (to the fluid velocity);
//  - JKR is refused at configure naming dem.contact.normal; LIGGGHTS' own errors come back
//    as protocol errors with its message;
//  - a checkpoint restart (LIGGGHTS restart bytes in dem.h5) ends bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

#ifdef CFDDEM_HAVE_LIGGGHTS
#include "cfddem/dem/DemService.hpp"
#include "cfddem/liggghts/LiggghtsService.hpp"
#include "RunConfig.hpp"
#include "cfddem/protocol/ProtocolError.hpp"
#endif

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

#define REQUIRE_LIGGGHTS()                                                                                       \
  if (!fs::exists(test::bin("dem_liggghts")))                                                                    \
  GTEST_SKIP() << "dem_liggghts is not built: LIGGGHTS (libliggghts-dev, libopenmpi-dev) was not found at "     \
                  "configure time; scripts/install_deps.sh installs it"

std::string hertzCase() { return test::sourceDir() + "/tests/integration/cases/liggghts_hertz.yaml"; }

test::ProcessResult orchestrate(const std::string& caseFile, const std::string& out, std::vector<std::string> extra = {},
                                std::chrono::seconds timeout = 300s) {
  std::vector<std::string> argv{test::bin("orchestrator"), "run", caseFile, "--out", out, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return test::runProcess(argv, timeout);
}

struct Series {
  std::vector<double> t, penetrated, deposited, generated, pressureDrop;
};

Series readSeries(const std::string& run) {
  Hdf5File f(run + "/diagnostics.h5", Hdf5File::Mode::ReadOnly);
  Series s;
  s.t = f.read<double>("/time");
  s.penetrated = f.read<double>("/dem/penetrated");
  s.deposited = f.read<double>("/dem/deposited");
  s.generated = f.read<double>("/dem/generated");
  if (f.exists("/fluid/pressure_drop")) s.pressureDrop = f.read<double>("/fluid/pressure_drop");
  return s;
}

/// Outlet times (one per penetrated particle) from the cumulative count's steps.
std::vector<double> outletTimes(const Series& s) {
  std::vector<double> out;
  double prev = 0;
  for (size_t i = 0; i < s.t.size(); ++i) {
    for (double k = prev; k < s.penetrated[i]; k += 1) out.push_back(s.t[i]);
    prev = std::max(prev, s.penetrated[i]);
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- in-process

#ifdef CFDDEM_HAVE_LIGGGHTS
namespace {

v1::Configure hertzConfigure() {
  static const orch::RunConfig rc = orch::loadRunConfig(hertzCase());
  v1::Configure c = rc.demConfigure;
  c.mutable_dem()->mutable_insertion()->set_total(0);  // the tests place their own particles
  return c;
}

struct Collision {
  double restitution = 0;
  int contactSteps = 0;
};

/// Two spheres approaching head-on along x at 0.5 m/s each, stepped one DEM step at a time.
template <class AddFn, class RunFn, class StateFn>
Collision collide(AddFn add, RunFn step, StateFn state) {
  const dem::Vec3 c{10e-6, 10e-6, 10e-6};
  add(c + dem::Vec3{-0.6e-6, 0, 0}, dem::Vec3{0.5, 0, 0});
  add(c + dem::Vec3{0.6e-6, 0, 0}, dem::Vec3{-0.5, 0, 0});
  Collision out;
  bool touched = false;
  for (int s = 0; s < 4000; ++s) {
    step();
    const auto [x0, x1, v0, v1] = state();
    const bool touching = x1 - x0 < 1e-6;
    if (touching) ++out.contactSteps;
    touched = touched || touching;
    if (touched && !touching) {
      out.restitution = (v1 - v0) / 1.0;  // approach speed 1 m/s
      break;
    }
  }
  return out;
}

}  // namespace

TEST(DemLiggghts, BinaryHertzCollisionMatchesDemServiceWithin2Percent) {
  REQUIRE_LIGGGHTS();
  const v1::Configure c = hertzConfigure();
  v1::ConfigureDone done;
  dem::DemService ours;
  ours.configure(c, done);
  dem::DemSystem& s = *ours.system();
  const Collision a = collide([&](const dem::Vec3& x, const dem::Vec3& v) { s.addParticle(x, v); },
                              [&] { s.run(1); },
                              [&] {
                                return std::array<double, 4>{s.positions()[0].x, s.positions()[1].x,
                                                             s.velocities()[0].x, s.velocities()[1].x};
                              });
  lig::LiggghtsService theirs;
  theirs.configure(c, done);
  const Collision b = collide([&](const dem::Vec3& x, const dem::Vec3& v) { theirs.addParticle(x, v); },
                              [&] { theirs.run(1); },
                              [&] {
                                const auto p = theirs.particles();
                                return std::array<double, 4>{p[0].x.x, p[1].x.x, p[0].v.x, p[1].v.x};
                              });
  ASSERT_GT(a.contactSteps, 100);
  ASSERT_GT(b.contactSteps, 100);
  EXPECT_NEAR(a.restitution, 0.5, 0.01) << "dem_service";
  EXPECT_NEAR(b.restitution / a.restitution, 1.0, 0.02) << "dem_service " << a.restitution << ", dem_liggghts "
                                                        << b.restitution;
  EXPECT_NEAR(static_cast<double>(b.contactSteps) / a.contactSteps, 1.0, 0.02)
      << "contact steps: dem_service " << a.contactSteps << ", dem_liggghts " << b.contactSteps;
  std::printf("binary Hertz collision: restitution %.5f / %.5f, contact time %d / %d steps (dem_service / dem_liggghts)\n",
              a.restitution, b.restitution, a.contactSteps, b.contactSteps);
}

TEST(DemLiggghts, RelaxationTimeFarBelowTheStepIntegratesStably) {
  // dem_liggghts integrates the drag exactly over each step through fix external (the same
  // exponential formula as dem_service): with m / beta = dt / 100 the particle takes the
  // fluid velocity in a step and stays there, where an explicit force would diverge.
  REQUIRE_LIGGGHTS();
  const v1::Configure c = hertzConfigure();
  v1::ConfigureDone done;
  lig::LiggghtsService svc;
  svc.configure(c, done);
  svc.addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
  const double r = 0.5e-6, m = 1451.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double beta = 100.0 * m / c.dt_dem();
  const dem::Vec3 u{0.1, -0.2, 0.3};
  svc.setUniformFluid(beta, u, {0, 0, 0});
  svc.run(50);
  const auto p = svc.particles();
  ASSERT_EQ(p.size(), 1u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[0].v[k], u[k], 1e-9) << "component " << k;

  dem::DemService ours;
  ours.configure(c, done);
  ours.system()->addParticle({10e-6, 10e-6, 10e-6}, {0, 0, 0});
  ours.system()->setUniformFluid(beta, u, {0, 0, 0});
  ours.system()->run(50);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p[0].x[k], ours.system()->positions()[0][k], 1e-3 * std::fabs(u[k]) * 50 * c.dt_dem())
        << "position, component " << k;
}

TEST(DemLiggghts, LiggghtsOwnErrorComesBackAsAProtocolErrorWithItsMessage) {
  REQUIRE_LIGGGHTS();
  // A value the config factory lets through but LIGGGHTS refuses at its init.
  v1::Configure c = hertzConfigure();
  c.mutable_dem()->mutable_particle_particle()->set_restitution(0.0);
  lig::LiggghtsService svc;
  v1::ConfigureDone done;
  try {
    svc.configure(c, done);
    FAIL() << "restitution 0 accepted";
  } catch (const protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("liggghts: "), std::string::npos) << e.what();
  }
  // The service configures again after LIGGGHTS failed (a fresh instance).
  EXPECT_NO_THROW(svc.configure(hertzConfigure(), done));
}
TEST(DemLiggghts, ModelsLiggghtsLacksAreRefusedAtConfigureNamingTheKey) {
  REQUIRE_LIGGGHTS();
  struct Case {
    const char* slot;
    const char* value;
    const char* expected;
  };
  const Case cases[] = {
      {"normal", "jkr", "dem.contact.normal: 'jkr' is not implemented by dem_liggghts (it implements hertz;"},
      {"tangential", "none", "dem.contact.tangential: 'none' is not implemented by dem_liggghts (it implements mindlin;"},
      {"rolling", "cdt_relative",
       "dem.contact.rolling: 'cdt_relative' is not implemented by dem_liggghts (it implements none|cdt|epsd|epsd2;"},
      {"cohesion", "easo", "dem.contact.cohesion: 'easo' is not implemented by dem_liggghts (it implements none|sjkr|sjkr2)"}};
  for (const Case& k : cases) {
    v1::Configure c = hertzConfigure();
    auto* m = c.mutable_dem()->mutable_contact();
    const std::string slot = k.slot;
    if (slot == "normal") m->set_normal(k.value);
    else if (slot == "tangential") m->set_tangential(k.value);
    else if (slot == "rolling") m->set_rolling(k.value);
    else m->set_cohesion(k.value);
    lig::LiggghtsService svc;
    v1::ConfigureDone done;
    try {
      svc.configure(c, done);
      ADD_FAILURE() << k.slot << " " << k.value << " accepted";
    } catch (const protocol::ServiceError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find(k.expected), std::string::npos) << e.what();
    }
  }
}

TEST(DemLiggghts, AdvanceWithoutAUsableInstanceIsAnError) {
  REQUIRE_LIGGGHTS();
  lig::LiggghtsService svc;
  v1::Advance a;
  v1::AdvanceDone done;
  try {
    svc.advance(a, done);
    FAIL() << "advance before configure accepted";
  } catch (const protocol::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_UNEXPECTED);
  }
}
#else
TEST(DemLiggghts, InProcessTestsNeedLiggghts) {
  GTEST_SKIP() << "built without LIGGGHTS (libliggghts-dev, libopenmpi-dev not found at configure time; "
                  "scripts/install_deps.sh installs them)";
}
#endif

// ---------------------------------------------------------------- through the protocol

TEST(DemLiggghts, DiluteSuspensionPenetratesLikeDemService) {
  REQUIRE_LIGGGHTS();
  test::TempDir dir("dem-liggghts-dilute");
  std::vector<double> times[2];
  double penetrated[2] = {0, 0};
  const char* engines[2] = {"dem_service", "dem_liggghts"};
  for (int k = 0; k < 2; ++k) {
    const std::string file = dir / (std::string(engines[k]) + ".yaml");
    test::writeCase(hertzCase(), {{"services.dem.command", std::string("[") + engines[k] + "]"}}, file);
    const std::string out = dir / engines[k];
    const auto r = orchestrate(file, out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Series s = readSeries(out);
    ASSERT_FALSE(s.t.empty());
    penetrated[k] = s.penetrated.back();
    EXPECT_EQ(s.generated.back(), 40.0) << engines[k];
    times[k] = outletTimes(s);
  }
  // Nearly every particle leaves within the run.
  EXPECT_GE(penetrated[0], 36.0);
  // Tolerance. The two engines see the same insertion (same rule, seed and positions) and the
  // same fluid; they differ in the integration (LIGGGHTS' Verlet with the drag through fix
  // external, reflection and removal per window) and in the few collisions. Counts: within
  // 2 sqrt(N) (Poisson). Mean outlet time: the difference within 2 standard errors of a
  // difference of two means, sqrt(s0^2/n0 + s1^2/n1).
  EXPECT_LE(std::fabs(penetrated[0] - penetrated[1]), 2.0 * std::sqrt(penetrated[0]));
  double mean[2], var[2];
  for (int k = 0; k < 2; ++k) {
    ASSERT_FALSE(times[k].empty());
    double sum = 0, sum2 = 0;
    for (double t : times[k]) sum += t;
    mean[k] = sum / times[k].size();
    for (double t : times[k]) sum2 += (t - mean[k]) * (t - mean[k]);
    var[k] = sum2 / std::max<size_t>(1, times[k].size() - 1);
  }
  const double se = std::sqrt(var[0] / times[0].size() + var[1] / times[1].size());
  EXPECT_LE(std::fabs(mean[0] - mean[1]), 2.0 * se)
      << "mean outlet time " << mean[0] << " s (dem_service) vs " << mean[1] << " s (dem_liggghts), standard error " << se;
  std::printf("dilute suspension: penetrated %.0f / %.0f, mean outlet time %.6g / %.6g s (standard error of the "
              "difference %.3g s)\n",
              penetrated[0], penetrated[1], mean[0], mean[1], se);
}

TEST(DemLiggghts, CoupledQuickCasePressureDropsAgreeWithin2Percent) {
  // The quick study case through fluid_service with each engine, non-adhesive (Hertz: the
  // models both have), for 300 windows: particles have entered the bed, none has deposited.
  REQUIRE_LIGGGHTS();
  test::TempDir dir("dem-liggghts-coupled");
  const char* engines[2] = {"dem_service", "dem_liggghts"};
  std::vector<double> dp[2];
  for (int k = 0; k < 2; ++k) {
    const std::string file = dir / (std::string(engines[k]) + ".yaml");
    test::writeCase(test::sourceDir() + "/configs/study_quick.yaml",
                    {{"services.dem.command", std::string("[") + engines[k] + "]"},
                     {"run.end_time", "3.0e-6"},
                     {"output.diagnostics_every_windows", "10"},
                     {"checkpoint.every_windows", "1000"},
                     {"dem.insertion.rate", "2.0e7"},
                     {"dem.contact", "{normal: hertz, damping: hertz_mindlin, tangential: mindlin, rolling: none}"},
                     {"dem.particle_particle", "{restitution: 0.1, sliding_friction: 2.0}"},
                     {"dem.particle_grain", "{restitution: 0.1, sliding_friction: 2.0}"}},
                    file);
    const std::string out = dir / engines[k];
    const auto r = orchestrate(file, out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Series s = readSeries(out);
    ASSERT_FALSE(s.pressureDrop.empty());
    EXPECT_EQ(s.deposited.back(), 0.0) << engines[k];
    EXPECT_GT(s.generated.back(), 20.0) << engines[k];
    dp[k] = s.pressureDrop;
  }
  ASSERT_EQ(dp[0].size(), dp[1].size());
  for (size_t i = 0; i < dp[0].size(); ++i)
    EXPECT_NEAR(dp[1][i] / dp[0][i], 1.0, 0.02) << "row " << i << ": " << dp[0][i] << " vs " << dp[1][i] << " Pa";
  std::printf("coupled quick case: final pressure drop %.6g Pa (dem_service) / %.6g Pa (dem_liggghts)\n", dp[0].back(),
              dp[1].back());
}

TEST(DemLiggghts, JkrIsRefusedAtConfigureNamingTheKey) {
  REQUIRE_LIGGGHTS();
  test::TempDir dir("dem-liggghts-jkr");
  const std::string file = dir / "case.yaml";
  test::writeCase(test::sourceDir() + "/configs/study_quick.yaml",
                  {{"services.dem.command", "[dem_liggghts]"}, {"run.end_time", "1.0e-7"}}, file);
  const auto r = orchestrate(file, dir / "out", {}, 120s);
  EXPECT_NE(r.exitCode, 0);
  // Refused at the config check, before anything starts (EngineSupport.cpp), naming the key.
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(test::contains(r.output, "dem.contact.normal: 'jkr' is not implemented by dem_liggghts")) << r.output;
}

TEST(DemLiggghts, CheckpointRestartEndsBitIdentical) {
  // Collisions and contacts with the grain (contact histories in LIGGGHTS' restart data):
  // the run restarted from window 200 ends with the same snapshot bits as the straight run.
  REQUIRE_LIGGGHTS();
  test::TempDir dir("dem-liggghts-restart");
  const std::string file = dir / "case.yaml";
  test::writeCase(test::sourceDir() + "/tests/integration/cases/dem_with_mock_fluid.yaml",
                  {{"services.dem.command", "[dem_liggghts]"},
                   {"dem.contact", "{normal: hertz, damping: hertz_mindlin, tangential: mindlin, rolling: cdt, "
                                   "cohesion: sjkr}"},
                   {"dem.particle_particle", "{restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, "
                                             "cohesion_energy_density: 7.98e6}"},
                   {"dem.particle_grain", "{restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, "
                                          "cohesion_energy_density: 1.32e7}"},
                   {"output.snapshot_every_windows", "600"}},
                  file);
  const std::string a = dir / "straight";
  auto r = orchestrate(file, a);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto s = nlohmann::json::parse(test::slurp(a + "/summary.json"));
  EXPECT_GT(s["final_diagnostics"]["dem/contacts_pg"].get<double>(), 0.0) << "no particle reached the grain";
  const std::string b = dir / "restarted";
  auto r2 = orchestrate(file, b, {"--restart", a + "/checkpoints/200"});
  ASSERT_EQ(r2.exitCode, 0) << r2.output;
  std::string report;
  const std::string snap = "/snapshots/particles_000000000600.h5";
  ASSERT_TRUE(fs::exists(a + snap));
  EXPECT_TRUE(test::h5Identical(a + snap, b + snap, &report)) << report;
  EXPECT_TRUE(test::h5Identical(a + "/final/dem.h5", b + "/final/dem.h5", &report)) << report;

  // The snapshot holds every dataset of the data schema, so the report and the deposit
  // analysis read it unchanged.
  Hdf5File f(a + snap, Hdf5File::Mode::ReadOnly);
  namespace schema = protocol::schema;
  const auto problems = schema::checkDatasets(f, schema::particles::kAll, schema::particleExtents(f));
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_GT(schema::particleExtents(f).contacts, 0u);
  const auto rep = test::runProcess({test::bin("orchestrator"), "report", a}, 120s);
  EXPECT_EQ(rep.exitCode, 0) << rep.output;
  EXPECT_FALSE(test::contains(rep.output, "missing")) << rep.output;
}
