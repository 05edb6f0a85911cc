// The data schema (protocol/DataSchema.hpp, protocol/SCHEMA.md) against what the real
// services write: dem_service and fluid_service run through the orchestrator on a short
// cases/study_tiny.yaml (long enough for particles to reach the grain), then every schema
// dataset of the last particle and fluid snapshots must be present with the declared
// type, shape and units attribute, and the services' XDMF declarations must match it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace schema = cfddem::protocol::schema;

namespace {

struct Run {
  test::TempDir dir{"schema"};
  std::string out;
  Run() {
    const std::string file = dir / "case.yaml";
    test::writeCase(test::sourceDir() + "/tests/integration/cases/study_tiny.yaml",
                    {{"run.end_time", "2.5e-5"}, {"output.picture_times", "[2.5e-5]"},
                     {"output.snapshot_every_windows", "2500"}},
                    file);
    out = dir / "run";
    const auto r = test::runProcess({test::bin("orchestrator"), "run", file, "--out", out, "--quiet"}, 300s);
    EXPECT_EQ(r.exitCode, 0) << r.output;
  }
};

Run& theRun() {
  static Run run;
  return run;
}

nlohmann::json lastIndexEntry(const std::string& out, const std::string& service) {
  const auto j = nlohmann::json::parse(test::slurp(out + "/snapshots/" + service + "_index.json"));
  EXPECT_FALSE(j.empty());
  return j.back();
}

template <size_t N>
void expectDeclarationsMatch(const nlohmann::json& entry, const std::array<schema::Dataset, N>& all,
                             const schema::Extents& e) {
  size_t declared = 0;
  for (const auto& d : all) {
    if (!*d.xdmf) continue;
    ++declared;
    const nlohmann::json* found = nullptr;
    for (const auto& x : entry.at("datasets"))
      if (x.at("path") == d.path) found = &x;
    ASSERT_NE(found, nullptr) << d.path << " is not declared in SnapshotDone";
    EXPECT_EQ((*found)["type"], d.type) << d.path;
    EXPECT_EQ((*found)["attribute"], d.xdmf) << d.path;
    EXPECT_EQ((*found)["center"], d.center) << d.path;
    EXPECT_EQ((*found)["shape"].get<std::vector<uint64_t>>(), d.shapeFor(e)) << d.path;
  }
  EXPECT_EQ(entry.at("datasets").size(), declared) << "a declared dataset is not in the schema";
}

}  // namespace

TEST(SchemaServices, DemServiceParticleSnapshotFollowsTheSchema) {
  const auto& out = theRun().out;
  const auto entry = lastIndexEntry(out, "dem");
  EXPECT_EQ(entry["topology"], schema::particles::kTopology);
  const std::string file = out + "/snapshots/" + entry["files"][0].get<std::string>();
  Hdf5File f(file, Hdf5File::Mode::ReadOnly);
  const auto e = schema::particleExtents(f);
  EXPECT_GT(e.particles, 0u) << "the case inserts particles before the snapshot";
  EXPECT_GT(e.contacts, 0u) << "particles reach the grain before the snapshot";
  EXPECT_GT(e.statics, 0u) << "the case has a grain";
  const auto problems = schema::checkDatasets(f, schema::particles::kAll, e);
  EXPECT_TRUE(problems.empty()) << join(problems, "\n");
  expectDeclarationsMatch(entry, schema::particles::kAll, e);
}

TEST(SchemaServices, FluidServiceSnapshotFollowsTheSchema) {
  const auto& out = theRun().out;
  const auto entry = lastIndexEntry(out, "fluid");
  EXPECT_EQ(entry["topology"], schema::fluid::kTopology);
  const std::string file = out + "/snapshots/" + entry["files"][0].get<std::string>();
  Hdf5File f(file, Hdf5File::Mode::ReadOnly);
  const auto e = schema::fluidExtents(f);
  // study_tiny: 20 x 20 x 60 um with 2 um cells.
  EXPECT_EQ(e.cells[0], 10u);
  EXPECT_EQ(e.cells[1], 10u);
  EXPECT_EQ(e.cells[2], 30u);
  const auto problems = schema::checkDatasets(f, schema::fluid::kAll, e);
  EXPECT_TRUE(problems.empty()) << join(problems, "\n");
  expectDeclarationsMatch(entry, schema::fluid::kAll, e);
}

TEST(SchemaServices, ServicesReportEveryKeyTheReportReads) {
  const auto s = nlohmann::json::parse(test::slurp(theRun().out + "/summary.json"));
  const auto& d = s.at("final_diagnostics");
  for (const char* k : {schema::dem_keys::kGenerated, schema::dem_keys::kPenetrated, schema::dem_keys::kDeposited})
    EXPECT_TRUE(d.contains(std::string("dem/") + k)) << k;
  EXPECT_TRUE(d.contains(std::string("fluid/") + schema::fluid_keys::kPressureDrop));
  EXPECT_TRUE(s.contains("particles_deposited")) << "the report read the snapshot through the schema";
}
