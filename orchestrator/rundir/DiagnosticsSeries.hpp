#pragma once
// DIR/diagnostics.h5: one extendable 1-D dataset per quantity, all of equal length:
// /window (windows completed), /time, /wall_seconds, /fluid/<name>, /dem/<name>.
// A quantity that appears later is back-filled with NaN.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

namespace diagnostics {
inline constexpr const char* kWindow = "window";
inline constexpr const char* kTime = "time";
inline constexpr const char* kWallSeconds = "wall_seconds";
inline constexpr const char* kFluid = "fluid";  // group of the fluid service's keys
inline constexpr const char* kDem = "dem";      // group of the DEM service's keys
/// Column of a service's diagnostic key (protocol/DataSchema.hpp), e.g. "dem/generated".
inline std::string column(const char* group, const std::string& key) { return std::string(group) + "/" + key; }
}  // namespace diagnostics

class DiagnosticsSeries {
 public:
  /// Opens (or creates) the file; existing rows are kept.
  explicit DiagnosticsSeries(const std::string& path);
  void append(uint64_t window, double time, double wallSeconds, const ::cfddem::v1::Diagnostics& fluid,
              const ::cfddem::v1::Diagnostics& dem);
  /// Drops rows after `window` (used when a run resumes from a checkpoint).
  void truncateAfter(uint64_t window);
  uint64_t rows() const { return rows_; }
  void flush();

 private:
  void ensureColumn(const std::string& name);
  std::unique_ptr<Hdf5File> file_;
  std::vector<std::string> columns_;
  uint64_t rows_ = 0;
};

/// Reads every column of a diagnostics file (name -> values).
std::map<std::string, std::vector<double>> readDiagnostics(const std::string& path);

}  // namespace cfddem::orch
