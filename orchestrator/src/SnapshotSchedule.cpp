#include "SnapshotSchedule.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "RunLayout.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Messages.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

SnapshotSchedule::SnapshotSchedule(const RunConfig& cfg) : cfg_(cfg) {
  for (uint64_t w = cfg.snapshotEvery; cfg.snapshotEvery > 0 && w <= cfg.windows; w += cfg.snapshotEvery)
    windows_.push_back(w);
  for (double t : cfg.pictureTimes) {
    const auto w = static_cast<uint64_t>(std::llround(t / cfg.dtFluid));
    windows_.push_back(std::min(w, cfg.windows));
  }
  windows_.push_back(cfg.windows);  // the final state is always pictured
  std::sort(windows_.begin(), windows_.end());
  windows_.erase(std::unique(windows_.begin(), windows_.end()), windows_.end());
}

bool SnapshotSchedule::due(uint64_t window) const { return std::binary_search(windows_.begin(), windows_.end(), window); }

void SnapshotSchedule::load(const std::string& runDir) {
  // An index is written through a rename, but one left by an older build or damaged by
  // hand must not stop a resume: the snapshots after the restored window are rewritten.
  auto loadOrEmpty = [&](const std::string& service) {
    const std::string p = layout::snapshotIndex(runDir, service);
    try {
      return loadSnapshotIndex(p);
    } catch (const std::exception& e) {
      log::warn(p + " is unreadable (" + e.what() + "); the snapshot index starts again");
      return std::vector<SnapshotRecord>{};
    }
  };
  dem_ = loadOrEmpty("dem");
  fluid_ = loadOrEmpty("fluid");
}

void SnapshotSchedule::dropAfter(uint64_t window) {
  auto prune = [](std::vector<SnapshotRecord>& v, uint64_t w) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](const SnapshotRecord& r) { return r.window > w; }), v.end());
  };
  prune(dem_, window);
  prune(fluid_, window);
}

void SnapshotSchedule::take(uint64_t window, const std::string& runDir, ServiceClient& dem, ServiceClient& fluid) {
  const std::string dir = layout::path(runDir, layout::kSnapshots);
  for (auto* svc : {&dem, &fluid}) {
    if (!svc->hasCapability(protocol::schema::kCapabilitySnapshot)) continue;
    const bool isDem = svc == &dem;
    const std::string stem = isDem ? "particles" : "fluid";
    auto env = protocol::makeEnvelope(0);
    auto* s = env.mutable_snapshot();
    s->set_window(window);
    s->set_time(cfg_.timeOf(window));
    s->set_directory(fs::absolute(dir).string());
    s->set_stem(strformat("%s_%012llu", stem.c_str(), static_cast<unsigned long long>(window)));
    const std::string stemName = s->stem();
    auto& records = isDem ? dem_ : fluid_;
    bool indexed = false;
    try {
      auto rep = svc->call(std::move(env), "snapshot at window " + std::to_string(window));
      if (!rep.has_snapshot_done()) continue;
      records.erase(std::remove_if(records.begin(), records.end(),
                                   [&](const SnapshotRecord& r) { return r.window >= window; }),
                    records.end());
      records.push_back({window, cfg_.timeOf(window), rep.snapshot_done()});
      saveSnapshotIndex(layout::snapshotIndex(runDir, svc->name()), records);
      indexed = true;
      writeXdmfSeries(dir + "/" + stem + ".xdmf", stem, records);
    } catch (...) {
      // A snapshot the index does not list (the service failed to write it, or the index
      // could not be written: a full disk) is not left behind to be taken for one. The
      // services remove their own partial files already; this covers one that does not.
      if (indexed) throw;
      if (!records.empty() && records.back().window == window) records.pop_back();
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().filename().string().rfind(stemName, 0) == 0 && !e.is_symlink(ec)) fs::remove(e.path(), ec);
      throw;
    }
  }
}

}  // namespace cfddem::orch
