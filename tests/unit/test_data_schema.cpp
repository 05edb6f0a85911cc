// The schema checker itself (protocol/SchemaFile.hpp): it must notice a missing dataset,
// a wrong type, a wrong shape and a wrong or missing units attribute, and accept a file
// written through writeDataset.
#include <gtest/gtest.h>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

using namespace cfddem;
namespace schema = cfddem::protocol::schema;
namespace P = schema::particles;

TEST(DataSchema, ShapesFollowTheExtents) {
  schema::Extents e;
  e.particles = 7;
  e.cells[0] = 4;
  e.cells[1] = 5;
  e.cells[2] = 6;
  EXPECT_EQ(P::kPosition.shapeFor(e), (std::vector<uint64_t>{7, 3}));
  EXPECT_EQ(P::kCounters.shapeFor(e), (std::vector<uint64_t>{4}));
  EXPECT_EQ(schema::fluid::kVelocity.shapeFor(e), (std::vector<uint64_t>{6, 5, 4, 3}));
  EXPECT_EQ(schema::fluid::kXNodes.shapeFor(e), (std::vector<uint64_t>{5}));
}

TEST(DataSchema, WriterDeclaresAndCheckerAccepts) {
  test::TempDir dir("schema-unit");
  const std::string file = dir / "p.h5";
  cfddem::v1::SnapshotDone done;
  schema::Extents e;
  e.particles = 2;
  {
    Hdf5File f(file, Hdf5File::Mode::Create);
    schema::writeDataset(f, P::kId, std::vector<uint64_t>{4, 9}, e, done, "p.h5");
    schema::writeDataset(f, P::kRadius, std::vector<double>{1e-6, 2e-6}, e, done, "p.h5");
    schema::writeDataset(f, P::kContactI, std::vector<uint64_t>{}, e, done, "p.h5");
  }
  Hdf5File f(file, Hdf5File::Mode::ReadOnly);
  const std::array<schema::Dataset, 3> list{P::kId, P::kRadius, P::kContactI};
  EXPECT_TRUE(schema::checkDatasets(f, list, schema::particleExtents(f)).empty());
  ASSERT_EQ(done.datasets_size(), 2) << "contacts carry no XDMF attribute and are not declared";
  EXPECT_EQ(done.datasets(1).path(), "/radius");
  EXPECT_EQ(done.datasets(1).type(), "float64");
  EXPECT_EQ(f.stringAttribute("/radius", schema::kUnitsAttribute), "m");
}

TEST(DataSchema, WriterRefusesTheWrongType) {
  test::TempDir dir("schema-unit");
  Hdf5File f(dir / "p.h5", Hdf5File::Mode::Create);
  cfddem::v1::SnapshotDone done;
  schema::Extents e;
  e.particles = 1;
  EXPECT_THROW(schema::writeDataset(f, P::kRadius, std::vector<int32_t>{1}, e, done, "p.h5"), std::logic_error);
}

TEST(DataSchema, CheckerNamesEveryDeviation) {
  test::TempDir dir("schema-unit");
  const std::string file = dir / "p.h5";
  {
    Hdf5File f(file, Hdf5File::Mode::Create);
    f.write<uint64_t>("/id", {1, 2, 3});
    f.setAttribute("/id", schema::kUnitsAttribute, std::string("id"));  // correct
    f.write<int32_t>("/radius", {1, 2, 3});                             // wrong type
    f.setAttribute("/radius", schema::kUnitsAttribute, std::string("m"));
    f.write<double>("/velocity", std::vector<double>(9, 0.0));          // wrong shape: [9], not [3,3]
    f.setAttribute("/velocity", schema::kUnitsAttribute, std::string("m/s"));
    f.write<double>("/position", std::vector<double>(9, 0.0), {3, 3});
    f.setAttribute("/position", schema::kUnitsAttribute, std::string("mm"));  // wrong units
    f.write<int32_t>("/coordination", {0, 1, 2});                             // no units
  }
  Hdf5File f(file, Hdf5File::Mode::ReadOnly);
  const std::array<schema::Dataset, 6> list{P::kId, P::kRadius, P::kVelocity, P::kPosition, P::kCoordination,
                                            P::kDeposited};
  const auto e = schema::particleExtents(f);
  EXPECT_EQ(e.particles, 3u);
  const auto problems = schema::checkDatasets(f, list, e);
  const std::string all = join(problems, "\n");
  ASSERT_EQ(problems.size(), 5u) << all;
  EXPECT_EQ(problems[0], "/radius: type int32, expected float64");
  EXPECT_EQ(problems[1], "/velocity: shape [9], expected [3,3]");
  EXPECT_EQ(problems[2], "/position: units 'mm', expected 'm'");
  EXPECT_EQ(problems[3], "/coordination: no 'units' attribute (expected 'count')");
  EXPECT_EQ(problems[4], "/deposited: missing");
  EXPECT_EQ(schema::missingDatasets(f, list), (std::vector<std::string>{"/deposited"}));
}
