// The HDF5 wrapper (common/Hdf5File.hpp): round trip of datasets and attributes, type
// names, and errors that name what is wrong.
#include <gtest/gtest.h>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"

using namespace cfddem;

TEST(Hdf5File, RoundTripAndTypedErrors) {
  test::TempDir d("h5");
  const std::string path = d / "x.h5";
  {
    Hdf5File f(path, Hdf5File::Mode::Create);
    f.write<double>("/a/b/values", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, {2, 3});
    f.write<uint64_t>("/ids", {7, 8});
    f.setAttribute("/", "name", std::string("hello"));
    f.setAttribute("/a", "count", int64_t{42});
  }
  Hdf5File f(path, Hdf5File::Mode::ReadOnly);
  EXPECT_EQ(f.shape("/a/b/values"), (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(f.read<double>("/a/b/values")[4], 5.0);
  EXPECT_EQ(f.read<uint64_t>("/ids")[1], 8u);
  EXPECT_EQ(f.stringAttribute("/", "name"), "hello");
  EXPECT_EQ(f.intAttribute("/a", "count"), 42);
  EXPECT_EQ(f.typeName("/ids"), "uint64");
  EXPECT_FALSE(f.exists("/nope/deeper"));
  try {
    f.readExact<double>("/a/b/values", 5);
    FAIL();
  } catch (const Hdf5Error& e) {
    EXPECT_NE(std::string(e.what()).find("has 6 values, expected 5"), std::string::npos);
  }
  EXPECT_THROW(f.read<double>("/missing"), Hdf5Error);
  EXPECT_THROW(Hdf5File(d / "absent.h5", Hdf5File::Mode::ReadOnly), Hdf5Error);
}
