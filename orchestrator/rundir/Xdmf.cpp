#include "Xdmf.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "AtomicFile.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace {

std::string dims(const ::cfddem::v1::DatasetInfo& d) {
  std::string s;
  for (int i = 0; i < d.shape_size(); ++i) s += (i ? " " : "") + std::to_string(d.shape(i));
  return s;
}

std::string numberType(const std::string& t) {
  if (t == "float64") return "NumberType=\"Float\" Precision=\"8\"";
  if (t == "int64") return "NumberType=\"Int\" Precision=\"8\"";
  if (t == "uint64") return "NumberType=\"UInt\" Precision=\"8\"";
  if (t == "int32") return "NumberType=\"Int\" Precision=\"4\"";
  return "NumberType=\"UChar\" Precision=\"1\"";
}

std::string dataItem(const ::cfddem::v1::DatasetInfo& d) {
  return strformat("<DataItem Dimensions=\"%s\" %s Format=\"HDF\">%s:%s</DataItem>", dims(d).c_str(),
                   numberType(d.type()).c_str(), d.file().c_str(), d.path().c_str());
}

const ::cfddem::v1::DatasetInfo* find(const ::cfddem::v1::SnapshotDone& s, const std::string& attr) {
  for (const auto& d : s.datasets())
    if (d.attribute() == attr) return &d;
  return nullptr;
}

}  // namespace

void writeXdmfSeries(const std::string& path, const std::string& name, const std::vector<SnapshotRecord>& records) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
  x << "  <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& r : records) {
    const auto& s = r.done;
    x << "   <Grid Name=\"" << name << "_" << r.window << "\" GridType=\"Uniform\">\n";
    x << "    <Time Value=\"" << formatDouble(r.time) << "\"/>\n";
    if (s.topology() == "rectilinear") {
      const auto* xn = find(s, "x_nodes");
      const auto* yn = find(s, "y_nodes");
      const auto* zn = find(s, "z_nodes");
      if (!xn || !yn || !zn) continue;
      x << strformat("    <Topology TopologyType=\"3DRectMesh\" Dimensions=\"%llu %llu %llu\"/>\n",
                     static_cast<unsigned long long>(zn->shape(0)), static_cast<unsigned long long>(yn->shape(0)),
                     static_cast<unsigned long long>(xn->shape(0)));
      x << "    <Geometry GeometryType=\"VXVYVZ\">\n     " << dataItem(*xn) << "\n     " << dataItem(*yn) << "\n     "
        << dataItem(*zn) << "\n    </Geometry>\n";
    } else {
      const auto* g = find(s, "geometry");
      if (!g) continue;
      x << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << g->shape(0) << "\"/>\n";
      x << "    <Geometry GeometryType=\"XYZ\">\n     " << dataItem(*g) << "\n    </Geometry>\n";
    }
    for (const auto& d : s.datasets()) {
      const std::string& a = d.attribute();
      if (a.empty() || a == "geometry" || a == "x_nodes" || a == "y_nodes" || a == "z_nodes") continue;
      const bool vector = d.shape_size() >= 2 && d.shape(d.shape_size() - 1) == 3 &&
                          !(s.topology() == "rectilinear" && d.shape_size() == 3);
      x << "    <Attribute Name=\"" << a << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar") << "\" Center=\""
        << (d.center().empty() ? "Node" : d.center()) << "\">\n     " << dataItem(d) << "\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  writeFileAtomically(path, x.str());
}

void saveSnapshotIndex(const std::string& path, const std::vector<SnapshotRecord>& records) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : records) {
    nlohmann::json e;
    e["window"] = r.window;
    e["time"] = r.time;
    e["topology"] = r.done.topology();
    e["files"] = std::vector<std::string>(r.done.files().begin(), r.done.files().end());
    nlohmann::json ds = nlohmann::json::array();
    for (const auto& d : r.done.datasets()) {
      ds.push_back({{"file", d.file()},
                    {"path", d.path()},
                    {"shape", std::vector<uint64_t>(d.shape().begin(), d.shape().end())},
                    {"type", d.type()},
                    {"center", d.center()},
                    {"attribute", d.attribute()}});
    }
    e["datasets"] = ds;
    j.push_back(e);
  }
  writeFileAtomically(path, j.dump(1) + "\n");
}

std::vector<SnapshotRecord> loadSnapshotIndex(const std::string& path) {
  std::vector<SnapshotRecord> out;
  if (!std::filesystem::exists(path)) return out;
  const auto j = nlohmann::json::parse(readFile(path));
  for (const auto& e : j) {
    SnapshotRecord r;
    r.window = e.at("window").get<uint64_t>();
    r.time = e.at("time").get<double>();
    r.done.set_topology(e.at("topology").get<std::string>());
    for (const auto& f : e.at("files")) r.done.add_files(f.get<std::string>());
    for (const auto& d : e.at("datasets")) {
      auto* di = r.done.add_datasets();
      di->set_file(d.at("file").get<std::string>());
      di->set_path(d.at("path").get<std::string>());
      for (const auto& s : d.at("shape")) di->add_shape(s.get<uint64_t>());
      di->set_type(d.at("type").get<std::string>());
      di->set_center(d.at("center").get<std::string>());
      di->set_attribute(d.at("attribute").get<std::string>());
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace cfddem::orch
