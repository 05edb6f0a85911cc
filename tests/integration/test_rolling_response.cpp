// Issue 9, item 5 (reduced): the deposit must respond to the particle-particle rolling
// friction. Before the load measure became a named choice (docs/physics.md §1, "Load measure
// in the friction and rolling limits"), the rolling limit used F_crit = |F_JKR + 2 F_pulloff|,
// 100-1000x any torque the flow applies, and every mu_r_pp gave the same deposit (Q equal to
// three digits over 0.6-3.0 in configs/deposition_fast_sweep.yaml). With EDEM's choices (rolling
// load `net`) the fast one-way case at reduced size must give a different mean coordination
// number at mu_r_pp = 0.1 and 3.0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "TestSupport.hpp"

using namespace std::chrono_literals;
namespace test = cfddem::test;

namespace {

struct Deposit {
  double deposited = 0, q = 0;
};

Deposit runWith(const test::TempDir& dir, const std::string& muR) {
  const std::string cfg = dir / ("case_" + muR + ".yaml");
  test::writeCase(test::sourceDir() + "/configs/deposition_fast.yaml",
                  {{"dem.particle_particle.rolling_friction", muR},
                   {"dem.insertion.total", "200"},
                   {"dem.insertion.end_time", "1.0e-5"},
                   {"run.end_time", "6.0e-5"},
                   {"output.plots", "false"}},
                  cfg);
  const std::string out = dir / ("run_" + muR);
  auto r = test::runProcess({test::bin("orchestrator"), "run", cfg, "--out", out, "--quiet"}, 600s);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  const auto s = nlohmann::json::parse(test::slurp(out + "/summary.json"));
  EXPECT_EQ(s["status"], "complete");
  return {s["particles_deposited"].get<double>(), s["mean_coordination_number"]["including_grains"].get<double>()};
}

}  // namespace

TEST(RollingResponse, DepositDiffersBetweenSmallAndLargeRollingFriction) {
  test::TempDir dir("rolling-response");
  const Deposit lo = runWith(dir, "0.1"), hi = runWith(dir, "3.0");
  std::printf("mu_r_pp 0.1: %g deposited, Q %.4f; mu_r_pp 3.0: %g deposited, Q %.4f\n", lo.deposited, lo.q,
              hi.deposited, hi.q);
  ASSERT_GT(lo.deposited, 10.0);
  ASSERT_GT(hi.deposited, 10.0);
  // Inert rolling friction gave Q equal to 1e-3 relative; require a 2 % difference.
  EXPECT_GT(std::fabs(lo.q - hi.q), 0.02 * std::max(lo.q, hi.q));
}
