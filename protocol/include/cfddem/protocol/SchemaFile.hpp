#pragma once
// Writing and checking snapshot datasets through the data schema (DataSchema.hpp): a
// writer names the schema entry, the helper writes the data with the declared shape and
// units attribute and declares it for the XDMF descriptor, so the file, the declaration
// and the schema cannot disagree.
#include <string>
#include <vector>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::protocol::schema {

/// Writes `data` as dataset `d` of `f` (shape d.shapeFor(e), attribute "units") and, when
/// the entry has an XDMF name, declares it in `done` as a dataset of `file`. Throws
/// std::logic_error when T is not the schema's type, Hdf5Error when the data does not fill
/// the shape.
template <class T>
void writeDataset(Hdf5File& f, const Dataset& d, const std::vector<T>& data, const Extents& e,
                  ::cfddem::v1::SnapshotDone& done, const std::string& file);

/// Extents of a particle snapshot (from /id, /contacts/id_i and /statics/radius, each 0
/// when absent) and of a fluid snapshot (from the node arrays).
Extents particleExtents(const Hdf5File& f);
Extents fluidExtents(const Hdf5File& f);

/// One line per dataset of `list` that `f` lacks or holds with another type, shape or
/// units attribute than declared; empty when all match.
std::vector<std::string> checkDatasets(const Hdf5File& f, const Dataset* list, size_t count, const Extents& e);
template <size_t N>
std::vector<std::string> checkDatasets(const Hdf5File& f, const std::array<Dataset, N>& list, const Extents& e) {
  return checkDatasets(f, list.data(), N, e);
}
/// Paths of the datasets of `list` that `f` lacks.
std::vector<std::string> missingDatasets(const Hdf5File& f, const Dataset* list, size_t count);
template <size_t N>
std::vector<std::string> missingDatasets(const Hdf5File& f, const std::array<Dataset, N>& list) {
  return missingDatasets(f, list.data(), N);
}

}  // namespace cfddem::protocol::schema
