// The HDF5 wrapper (common/Hdf5File.hpp): round trip of datasets and attributes, type
// names, and errors that name what is wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cerrno>
#include <filesystem>

#include "TestSupport.hpp"
#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"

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

// A file opened for writing is never a symbolic link's target (run directories: a link
// there would have a service or the orchestrator write into whatever it points to):
// Hdf5File, writeFile and openForWriting refuse one, naming it, and leave the target alone.
TEST(Hdf5File, WritingThroughASymbolicLinkIsRefused) {
  test::TempDir dir("hdf5-link");
  const std::string victim = dir / "victim", link = dir / "link.h5";
  writeFile(victim, "precious");
  std::filesystem::create_symlink(victim, link);
  for (auto mode : {Hdf5File::Mode::Create, Hdf5File::Mode::ReadWrite}) {
    try {
      Hdf5File f(link, mode);
      ADD_FAILURE() << "opened for writing through a link";
    } catch (const Hdf5Error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + link + "': it is a symbolic link"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(writeFile(link, "overwritten"), std::runtime_error);
  EXPECT_THROW(openForWriting(link, true), std::runtime_error);
  EXPECT_EQ(readFile(victim), "precious");
  // A dangling link: nothing is created at its target.
  std::filesystem::create_symlink(dir / "absent", dir / "dangling.h5");
  EXPECT_THROW(Hdf5File(dir / "dangling.h5", Hdf5File::Mode::Create), Hdf5Error);
  EXPECT_THROW(writeFile(dir / "dangling.h5", "x"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "absent"));
  // A FIFO is not a regular file: refused at once, not waited on.
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_THROW(writeFile(dir / "fifo", "x"), std::runtime_error);
}

// A failed write is decided to be for want of space where it fails: by its errno (ENOSPC,
// EDQUOT), or by the filesystem's free space when the layer gave none (cfddem/common/DiskFull.hpp).
TEST(DiskFull, AFailedWriteIsForWantOfSpaceByItsErrnoOrTheFreeSpace) {
  test::TempDir dir("diskfull-errno");
  const std::string file = dir / "x.h5";
  EXPECT_TRUE(failedForSpace(file, ENOSPC));
  EXPECT_TRUE(failedForSpace(file, EDQUOT));
  EXPECT_FALSE(failedForSpace(file, EACCES)) << "a refused write on a filesystem with room is not a full disk";
  EXPECT_THROW(throwIfDiskFull("write", file, ENOSPC), DiskFullError);
  EXPECT_NO_THROW(throwIfDiskFull("write", file, EIO));
}
