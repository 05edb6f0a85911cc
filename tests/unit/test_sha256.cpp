// SHA-256 of the checkpoint checksums (common/Sha256.hpp) against the published vector.
#include <gtest/gtest.h>

#include "cfddem/common/Sha256.hpp"

using namespace cfddem;

TEST(Sha256, KnownVector) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}
