// The study end to end through the real services (cases/study_tiny.yaml: the study's
// physics, particles inserted in the grain's shadow so that a deposit forms quickly):
// physical outcomes, bookkeeping, outputs that ParaView opens, `orchestrator report`, and a
// small resumable sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "Sweep.hpp"
#include "TestSupport.hpp"
#include "XdmfCheck.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string tinyCase() { return test::sourceDir() + "/tests/integration/cases/study_tiny.yaml"; }

nlohmann::json runCase(const std::string& config, const std::string& out) {
  auto r = test::runProcess({test::bin("orchestrator"), "run", config, "--out", out, "--quiet"}, 600s);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return nlohmann::json::parse(test::slurp(out + "/summary.json"));
}

bool isPng(const std::string& file) {
  const std::string head = test::slurp(file).substr(0, 8);
  return head == std::string("\x89PNG\r\n\x1a\n", 8);
}
}  // namespace

TEST(Study, DepositFormsOnTheGrainWithConsistentBookkeeping) {
  test::TempDir dir("study");
  const std::string a = dir / "run";
  const auto s = runCase(tinyCase(), a);
  ASSERT_EQ(s["status"], "complete");
  // The services' start-up lines (grid, contact law) are information in the log, not
  // warnings; a normal run of the study case logs no warning at all.
  const std::string log = test::slurp(a + "/orchestrator.log");
  EXPECT_TRUE(test::contains(log, "info: fluid service: fluid_service: 10x10x30 cells")) << log;
  EXPECT_TRUE(test::contains(log, "info: dem service: dem_service: contact law normal=jkr")) << log;
  EXPECT_FALSE(test::contains(log, "warning:")) << log;
  const double gen = s["particles_generated"], dep = s["particles_deposited"], pen = s["particles_penetrated"],
               sus = s["particles_suspended"];
  EXPECT_EQ(gen, 120.0);
  EXPECT_EQ(gen, dep + pen + sus) << "generated = deposited + penetrated + suspended";
  EXPECT_GT(dep, 10.0) << "particles aimed at the grain should deposit on it";
  EXPECT_GT(s["contacts_particle_grain"].get<double>(), 0.0);
  // The analysis of the final snapshot agrees with the DEM's own counters.
  const auto& d = s["final_diagnostics"];
  EXPECT_EQ(d["dem/deposited"].get<double>(), dep);
  EXPECT_EQ(d["dem/contacts_pg"].get<double>(), s["contacts_particle_grain"].get<double>());
  EXPECT_EQ(d["dem/contacts_pp"].get<double>(), s["contacts_particle_particle_all"].get<double>());
  // Issue 15, item 4: who captured them, by the first contact: every deposited particle is
  // counted, by the grain or by the deposit, in diagnostics and summary.
  const double byGrain = s["captured_by"]["grain"], byParticle = s["captured_by"]["particle"];
  EXPECT_EQ(d["dem/captured_by_grain"].get<double>(), byGrain);
  EXPECT_EQ(d["dem/captured_by_particle"].get<double>(), byParticle);
  EXPECT_GT(byGrain, 0.0);
  EXPECT_GE(byGrain + byParticle, dep) << "each deposited particle counted (a detached one stays counted)";
  EXPECT_LE(byGrain + byParticle, gen);
  EXPECT_NEAR(s["captured_by"]["grain_share"].get<double>(), byGrain / (byGrain + byParticle), 1e-12);
  EXPECT_EQ(d["dem/penetrated"].get<double>(), pen);
  // Coordination numbers: every deposited particle has a contact; grains count in one variant.
  const double qAll = s["mean_coordination_number"]["including_grains"];
  const double qPP = s["mean_coordination_number"]["particles_only"];
  EXPECT_GE(qAll, 1.0);
  EXPECT_GT(qAll, qPP);
  const double share = s["pm_contact_share"];
  EXPECT_GT(share, 0.0);
  EXPECT_LE(share, 1.0);
  const double pg = s["porosity_geometric"];
  EXPECT_GT(pg, 0.2);
  EXPECT_LT(pg, 0.9);
  double histTotal = 0;
  for (const auto& v : s["coordination_histogram"]["including_grains"]) histTotal += v.get<double>();
  EXPECT_EQ(histTotal, dep);
  for (const char* k : {"capture_efficiency", "porosity_eq17", "porosity_yang", "pressure_drop_final",
                        "pressure_drop_max", "simulated_time", "wall_seconds"})
    EXPECT_TRUE(s.contains(k)) << k;

  // The pressure drop grows with the deposit: against the same run without particles.
  const std::string cleanCfg = dir / "clean.yaml";
  test::writeCase(tinyCase(), {{"dem.insertion.total", "0"}, {"run.name", "study_tiny_clean"}}, cleanCfg);
  const auto c = runCase(cleanCfg, dir / "clean");
  const double withDeposit = s["pressure_drop_final"], clean = c["pressure_drop_final"];
  std::printf("pressure drop: clean bed %.2f Pa, with %g deposited particles %.2f Pa\n", clean, dep, withDeposit);
  EXPECT_GT(withDeposit, clean * 1.005);

  // Snapshots open in ParaView: every dataset the XDMF references exists with its shape.
  for (const char* x : {"/snapshots/particles.xdmf", "/snapshots/fluid.xdmf"}) {
    int items = 0;
    const auto problems = test::checkXdmf(a + x, &items);
    EXPECT_TRUE(problems.empty()) << x << ": " << (problems.empty() ? "" : problems.front());
    EXPECT_GT(items, 0) << x;
  }
  // Both real services restart bit-identically from a checkpoint.
  const std::string b = dir / "restarted";
  auto rr = test::runProcess({test::bin("orchestrator"), "run", tinyCase(), "--out", b, "--quiet", "--restart",
                              a + "/checkpoints/4000"},
                             600s);
  ASSERT_EQ(rr.exitCode, 0) << rr.output;
  for (const char* f : {"/final/fluid.h5", "/final/dem.h5"}) {
    std::string report;
    EXPECT_TRUE(test::h5Identical(a + f, b + f, &report)) << f << ": " << report;
  }
  // `orchestrator report` regenerates the plots from the HDF5 files.
  fs::remove_all(a + "/plots");
  auto r = test::runProcess({test::bin("orchestrator"), "report", a}, 120s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* p : {"pressure_drop.png", "penetrated.png", "capture_efficiency.png", "coordination_histogram.png",
                        "deposit_side_000000005000.png", "deposit_inlet_000000005000.png"})
    EXPECT_TRUE(fs::exists(a + "/plots/" + p) && isPng(a + "/plots/" + p)) << p;
}

TEST(Study, SweepRunsTheGridResumesAndReports) {
  test::TempDir dir("sweep");
  const std::string sweepFile = dir / "sweep.yaml";
  writeFile(sweepFile, "sweep:\n  name: tiny\n  base: " + tinyCase() +
                                 "\n  mu_r_pp: [0.1, 3.0]\n  mu_r_pm: [1.0]\n"
                                 "  overrides: {run.end_time: 2.0e-5, output.plots: false}\n"
                                 "  calibration: {porosity: porosity_geometric, band: [0.0, 1.0], min_coordination: 0.5}\n");
  const std::string out = dir / "out";
  auto r = test::runProcess({test::bin("orchestrator"), "sweep", sweepFile, "--out", out, "--jobs", "2"}, 600s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string csv = test::slurp(out + "/sweep_results.csv");
  EXPECT_TRUE(test::contains(csv, "0.1,1,complete")) << csv;
  EXPECT_TRUE(test::contains(csv, "3,1,complete")) << csv;
  EXPECT_TRUE(fs::exists(out + "/sweep_results.md"));
  EXPECT_TRUE(fs::exists(out + "/coordination_vs_mu_r_pp.png"));
  EXPECT_TRUE(fs::exists(out + "/porosity_vs_mu_r_pp.png"));
  const auto cal = nlohmann::json::parse(test::slurp(out + "/calibration.json"));
  EXPECT_EQ(cal["porosity"], "porosity_geometric");
  EXPECT_TRUE(cal["mu_r_pp_by_mu_r_pm"].contains("1"));
  // Run again: both cases are complete and skipped.
  auto again = test::runProcess({test::bin("orchestrator"), "sweep", sweepFile, "--out", out, "--jobs", "2"}, 120s);
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(test::contains(again.output, "2 of 2 cases already complete")) << again.output;
}

TEST(Study, CalibrationRangesAreContiguousRunsOfTheGrid) {
  // A failing grid point between passing ones splits the range (the study_sweep_quick run:
  // 0.1, 0.6 and 1.8 pass, 1.2 fails; it used to read "[0.1, 1.8]").
  const std::vector<double> grid{0.1, 0.6, 1.2, 1.8, 2.4, 3.0};
  EXPECT_EQ(orch::describeGridRuns(grid, {0.1, 0.6, 1.8}),
            "[0.1, 0.6] and 1.8 (not one interval: the grid points between fail the criterion)");
  EXPECT_EQ(orch::describeGridRuns(grid, {0.6, 1.2, 1.8}), "[0.6, 1.8]");
  EXPECT_EQ(orch::describeGridRuns(grid, {3.0}), "3");
}

TEST(Study, BadSweepFileIsRefusedBeforeAnythingStarts) {
  test::TempDir dir("sweep-bad");
  const std::string sweepFile = dir / "sweep.yaml";
  writeFile(sweepFile, "sweep:\n  base: " + tinyCase() + "\n  mu_r_pp: [0.1, -1]\n  mu_r_pm: [1.0]\n  jobs: 3\n");
  auto r = test::runProcess({test::bin("orchestrator"), "sweep", sweepFile, "--out", dir / "out"}, 60s);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(test::contains(r.output, "sweep.mu_r_pp")) << r.output;
  EXPECT_TRUE(test::contains(r.output, "sweep.jobs: unknown key")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The printed viscosity (1.467 Pa s): the particle relaxation time 5.5e-11 s is below the
// DEM step and the drag coefficient per cell volume is ~1e3 rho/dt; both services must stay
// stable (exact drag relaxation in the DEM, semi-implicit source in the fluid).
TEST(Study, PrintedViscosityRunsStably) {
  test::TempDir dir("study-printed");
  const std::string cfg = dir / "printed.yaml";
  test::writeCase(tinyCase(), {{"fluid.viscosity", "1.467"}, {"run.end_time", "1.0e-5"}, {"run.name", "printed"}}, cfg);
  const auto s = runCase(cfg, dir / "run");
  ASSERT_EQ(s["status"], "complete");
  const auto& d = s["final_diagnostics"];
  const double dp = d["fluid/pressure_drop"];
  // Stokes scaling: 1000 x the ~500 Pa of the likelier viscosity on this grid.
  EXPECT_GT(dp, 1e5);
  EXPECT_LT(dp, 5e6);
  EXPECT_LT(d["fluid/continuity_residual"].get<double>(), 1e-6);
  // The particles move with the fluid (about the inlet speed), not faster: no blow-up.
  const double n = d["dem/in_domain"], ke = d["dem/kinetic_energy"];
  const double m = 1451.0 * M_PI / 6.0 * 1e-18;
  const double vrms = std::sqrt(2 * ke / (n * m));
  EXPECT_GT(vrms, 0.1);
  EXPECT_LT(vrms, 1.5);
}
