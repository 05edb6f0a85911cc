#include "cfddem/protocol/DataSchema.hpp"

#include <stdexcept>

#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

namespace cfddem::protocol::schema {

uint64_t extent(Dim d, const Extents& e) {
  switch (d) {
    case Dim::None: return 0;
    case Dim::Particles: return e.particles;
    case Dim::Contacts: return e.contacts;
    case Dim::Statics: return e.statics;
    case Dim::Three: return 3;
    case Dim::Counters: return 4;
    case Dim::CellsX: return e.cells[0];
    case Dim::CellsY: return e.cells[1];
    case Dim::CellsZ: return e.cells[2];
    case Dim::NodesX: return e.cells[0] + 1;
    case Dim::NodesY: return e.cells[1] + 1;
    case Dim::NodesZ: return e.cells[2] + 1;
  }
  return 0;
}

size_t Dataset::rank() const {
  size_t r = 0;
  while (r < shape.size() && shape[r] != Dim::None) ++r;
  return r;
}

std::vector<uint64_t> Dataset::shapeFor(const Extents& e) const {
  std::vector<uint64_t> s;
  for (size_t i = 0; i < rank(); ++i) s.push_back(extent(shape[i], e));
  return s;
}

namespace {
template <class T> constexpr const char* typeOf();
template <> constexpr const char* typeOf<double>() { return "float64"; }
template <> constexpr const char* typeOf<int64_t>() { return "int64"; }
template <> constexpr const char* typeOf<uint64_t>() { return "uint64"; }
template <> constexpr const char* typeOf<int32_t>() { return "int32"; }

uint64_t length(const Hdf5File& f, const char* path) { return f.exists(path) ? f.shape(path).at(0) : 0; }
}  // namespace

template <class T>
void writeDataset(Hdf5File& f, const Dataset& d, const std::vector<T>& data, const Extents& e,
                  ::cfddem::v1::SnapshotDone& done, const std::string& file) {
  if (std::string(typeOf<T>()) != d.type)
    throw std::logic_error(strformat("schema dataset %s is %s, written as %s", d.path, d.type, typeOf<T>()));
  const auto shape = d.shapeFor(e);
  f.write<T>(d.path, data, shape);
  f.setAttribute(d.path, kUnitsAttribute, std::string(d.units));
  if (*d.xdmf) addDataset(done, file, d.path, shape, d.type, d.xdmf, d.center);
}

template void writeDataset<double>(Hdf5File&, const Dataset&, const std::vector<double>&, const Extents&,
                                   ::cfddem::v1::SnapshotDone&, const std::string&);
template void writeDataset<int64_t>(Hdf5File&, const Dataset&, const std::vector<int64_t>&, const Extents&,
                                    ::cfddem::v1::SnapshotDone&, const std::string&);
template void writeDataset<uint64_t>(Hdf5File&, const Dataset&, const std::vector<uint64_t>&, const Extents&,
                                     ::cfddem::v1::SnapshotDone&, const std::string&);
template void writeDataset<int32_t>(Hdf5File&, const Dataset&, const std::vector<int32_t>&, const Extents&,
                                    ::cfddem::v1::SnapshotDone&, const std::string&);

Extents particleExtents(const Hdf5File& f) {
  Extents e;
  e.particles = length(f, particles::kId.path);
  e.contacts = length(f, particles::kContactI.path);
  e.statics = length(f, particles::kStaticRadius.path);
  return e;
}

Extents fluidExtents(const Hdf5File& f) {
  Extents e;
  const char* nodes[3] = {fluid::kXNodes.path, fluid::kYNodes.path, fluid::kZNodes.path};
  for (int a = 0; a < 3; ++a) {
    const uint64_t n = length(f, nodes[a]);
    e.cells[a] = n > 0 ? n - 1 : 0;
  }
  return e;
}

std::vector<std::string> checkDatasets(const Hdf5File& f, const Dataset* list, size_t count, const Extents& e) {
  std::vector<std::string> problems;
  for (size_t i = 0; i < count; ++i) {
    const Dataset& d = list[i];
    if (!f.exists(d.path)) {
      problems.push_back(std::string(d.path) + ": missing");
      continue;
    }
    const std::string type = f.typeName(d.path);
    if (type != d.type) problems.push_back(strformat("%s: type %s, expected %s", d.path, type.c_str(), d.type));
    const auto want = d.shapeFor(e), got = f.shape(d.path);
    if (want != got) {
      auto text = [](const std::vector<uint64_t>& s) {
        std::string t;
        for (auto x : s) t += (t.empty() ? "" : ",") + std::to_string(x);
        return "[" + t + "]";
      };
      problems.push_back(strformat("%s: shape %s, expected %s", d.path, text(got).c_str(), text(want).c_str()));
    }
    if (!f.hasAttribute(d.path, kUnitsAttribute))
      problems.push_back(strformat("%s: no '%s' attribute (expected '%s')", d.path, kUnitsAttribute, d.units));
    else if (f.stringAttribute(d.path, kUnitsAttribute) != d.units)
      problems.push_back(strformat("%s: units '%s', expected '%s'", d.path,
                                   f.stringAttribute(d.path, kUnitsAttribute).c_str(), d.units));
  }
  return problems;
}

std::vector<std::string> missingDatasets(const Hdf5File& f, const Dataset* list, size_t count) {
  std::vector<std::string> out;
  for (size_t i = 0; i < count; ++i)
    if (!f.exists(list[i].path)) out.push_back(list[i].path);
  return out;
}

}  // namespace cfddem::protocol::schema
