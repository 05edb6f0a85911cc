#include "DiagnosticsSeries.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

DiagnosticsSeries::DiagnosticsSeries(const std::string& path) {
  const bool existed = std::filesystem::exists(path);
  file_ = std::make_unique<Hdf5File>(path, existed ? Hdf5File::Mode::ReadWrite : Hdf5File::Mode::Create);
  if (existed && file_->hasAttribute("/", "columns")) {
    const std::string cols = file_->stringAttribute("/", "columns");
    size_t start = 0;
    while (start < cols.size()) {
      size_t end = cols.find('\n', start);
      if (end == std::string::npos) end = cols.size();
      if (end > start) columns_.push_back(cols.substr(start, end - start));
      start = end + 1;
    }
    rows_ = columns_.empty() ? 0 : file_->shape(columns_.front()).at(0);
  } else {
    for (const char* c : {diagnostics::kWindow, diagnostics::kTime, diagnostics::kWallSeconds}) ensureColumn(c);
  }
}

void DiagnosticsSeries::ensureColumn(const std::string& name) {
  if (std::find(columns_.begin(), columns_.end(), name) != columns_.end()) return;
  file_->createSeries(name);
  if (rows_ > 0) file_->appendSeries(name, std::vector<double>(rows_, kNaN));
  columns_.push_back(name);
  file_->setAttribute("/", "columns", join(columns_, "\n"));
}

void DiagnosticsSeries::append(uint64_t window, double time, double wallSeconds, const ::cfddem::v1::Diagnostics& fluid,
                               const ::cfddem::v1::Diagnostics& dem) {
  std::map<std::string, double> row;
  row[diagnostics::kWindow] = static_cast<double>(window);
  row[diagnostics::kTime] = time;
  row[diagnostics::kWallSeconds] = wallSeconds;
  for (const auto& s : fluid.scalars()) row[diagnostics::column(diagnostics::kFluid, s.name())] = s.value();
  for (const auto& s : dem.scalars()) row[diagnostics::column(diagnostics::kDem, s.name())] = s.value();
  for (const auto& [k, v] : row) ensureColumn(k);
  for (const auto& c : columns_) {
    auto it = row.find(c);
    file_->appendSeries(c, {it == row.end() ? kNaN : it->second});
  }
  ++rows_;
}

void DiagnosticsSeries::truncateAfter(uint64_t window) {
  if (rows_ == 0) return;
  const auto w = file_->read<double>(diagnostics::kWindow);
  uint64_t keep = 0;
  while (keep < w.size() && w[keep] <= static_cast<double>(window)) ++keep;
  for (const auto& c : columns_) file_->resizeSeries(c, keep);
  rows_ = keep;
}

void DiagnosticsSeries::flush() { file_->flush(); }

std::map<std::string, std::vector<double>> readDiagnostics(const std::string& path) {
  Hdf5File f(path, Hdf5File::Mode::ReadOnly);
  std::map<std::string, std::vector<double>> out;
  if (!f.hasAttribute("/", "columns")) return out;
  const std::string cols = f.stringAttribute("/", "columns");
  size_t start = 0;
  while (start < cols.size()) {
    size_t end = cols.find('\n', start);
    if (end == std::string::npos) end = cols.size();
    if (end > start) {
      const std::string c = cols.substr(start, end - start);
      out[c] = f.read<double>(c);
    }
    start = end + 1;
  }
  return out;
}

}  // namespace cfddem::orch
