// DIR/diagnostics.h5 (rundir/DiagnosticsSeries.hpp): append, back-fill of a late column
// with NaN, reopen, truncate on resume.
#include <gtest/gtest.h>

#include <cmath>

#include "DiagnosticsSeries.hpp"
#include "TestSupport.hpp"
#include "cfddem/protocol/Messages.hpp"

using namespace cfddem;
using namespace cfddem::orch;

TEST(DiagnosticsSeries, AppendReopenTruncate) {
  test::TempDir d("diag");
  const std::string path = d / "diagnostics.h5";
  {
    DiagnosticsSeries s(path);
    for (uint64_t w = 1; w <= 5; ++w) {
      v1::Diagnostics f, m;
      protocol::addScalar(f, "pressure_drop", 10.0 * w);
      protocol::addScalar(m, "generated", w);
      if (w >= 3) protocol::addScalar(m, "late", 1.0);
      s.append(w, w * 1e-8, 0.1 * w, f, m);
    }
  }
  {
    DiagnosticsSeries s(path);
    EXPECT_EQ(s.rows(), 5u);
    s.truncateAfter(3);
    EXPECT_EQ(s.rows(), 3u);
  }
  auto cols = readDiagnostics(path);
  ASSERT_EQ(cols["window"].size(), 3u);
  EXPECT_DOUBLE_EQ(cols["fluid/pressure_drop"][2], 30.0);
  EXPECT_TRUE(std::isnan(cols["dem/late"][0]));
  EXPECT_DOUBLE_EQ(cols["dem/late"][2], 1.0);
}
