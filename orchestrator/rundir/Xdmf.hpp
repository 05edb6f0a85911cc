#pragma once
// XDMF descriptors that ParaView opens, written from what the services report about the
// datasets in their snapshot files (SnapshotDone).
#include <string>
#include <vector>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

struct SnapshotRecord {
  uint64_t window = 0;
  double time = 0;
  ::cfddem::v1::SnapshotDone done;
};

/// Writes a temporal collection of all records to `path`; dataset file names in the
/// records are relative to the directory of `path`.
void writeXdmfSeries(const std::string& path, const std::string& name, const std::vector<SnapshotRecord>& records);

/// The index of snapshots per service, kept beside the XDMF files (JSON).
void saveSnapshotIndex(const std::string& path, const std::vector<SnapshotRecord>& records);
std::vector<SnapshotRecord> loadSnapshotIndex(const std::string& path);

}  // namespace cfddem::orch
