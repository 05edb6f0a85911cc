// dem_service as a separate process through the protocol against mock_fluid: a run
// completes with particles reaching the grain, diagnostics and snapshots are written, and a
// restart from a checkpoint ends bit-identical to the straight run.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "TestSupport.hpp"
#include "XdmfCheck.hpp"
#include "cfddem/common/Sha256.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string caseFile() { return test::sourceDir() + "/tests/integration/cases/dem_with_mock_fluid.yaml"; }

test::ProcessResult run(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{test::bin("orchestrator"), "run", caseFile(), "--out", out, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return test::runProcess(argv, 240s);
}
}  // namespace

TEST(DemService, RunsAgainstTheMockFluidAndRestartsBitIdentically) {
  test::TempDir dir("dem-service");
  const std::string a = dir / "straight";
  auto r = run(a);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto s = nlohmann::json::parse(test::slurp(a + "/summary.json"));
  EXPECT_EQ(s["dem_implementation"], "cfddem dem_service 0.1");
  const auto& d = s["final_diagnostics"];
  EXPECT_EQ(d["dem/generated"].get<double>(), 60.0);
  EXPECT_GT(d["dem/contacts_pg"].get<double>(), 0.0) << "no particle reached the grain";
  EXPECT_GT(d["dem/deposited"].get<double>(), 0.0);
  EXPECT_LE(d["dem/max_overlap_ratio"].get<double>(), 0.3);
  int items = 0;
  auto problems = test::checkXdmf(a + "/snapshots/particles.xdmf", &items);
  EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems.front());
  EXPECT_GT(items, 0);

  const std::string b = dir / "restarted";
  auto r2 = run(b, {"--restart", a + "/checkpoints/400"});
  ASSERT_EQ(r2.exitCode, 0) << r2.output;
  std::string report;
  EXPECT_TRUE(test::h5Identical(a + "/final/dem.h5", b + "/final/dem.h5", &report)) << report;
  EXPECT_EQ(sha256File(a + "/final/dem.h5"), sha256File(b + "/final/dem.h5"));
}

TEST(DemService, ModelCombinationIsRefusedBeforeAnythingStarts) {
  test::TempDir dir("dem-service-bad");
  const std::string file = dir / "case.yaml";
  test::writeCase(caseFile(), {{"dem.contact", "{normal: none, damping: hertz_mindlin}"}}, file);
  auto r = test::runProcess({test::bin("orchestrator"), "run", file, "--out", dir / "out", "--quiet"}, 60s);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(test::contains(r.output, "dem.contact.damping: 'hertz_mindlin' needs a normal model")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}
