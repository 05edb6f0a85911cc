#include "cfddem/dem/NeighborList.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "StateArrays.hpp"
#include "cfddem/common/Hdf5File.hpp"

namespace cfddem::dem {

void NeighborList::configure(const Box& box, double reachPP, std::vector<double> reachPS, double skin) {
  box_ = box;
  reachPP_ = reachPP;
  reachPS_ = std::move(reachPS);
  skin_ = skin;
  valid_ = false;
}

bool NeighborList::needsRebuild(const std::vector<Vec3>& x) const {
  if (!valid_ || x.size() != xref_.size()) return true;
  const double lim2 = 0.25 * skin_ * skin_;
  for (size_t i = 0; i < x.size(); ++i) {
    const Vec3 d = box_.minimumImage(x[i] - xref_[i]);
    if (norm2(d) > lim2) return true;
  }
  return false;
}

void NeighborList::cellGrid(int nc[3], double inv[3]) const {
  // Cells of at least the interaction reach plus skin; an axis with fewer than 3 cells
  // uses one (no cell visited twice).
  const double cut = reachPP_ + skin_;
  const Vec3 L = box_.length();
  for (int a = 0; a < 3; ++a) {
    nc[a] = std::max(1, static_cast<int>(std::floor(L[a] / cut)));
    if (nc[a] < 3) nc[a] = 1;
    nc[a] = std::min(nc[a], 1024);
    inv[a] = nc[a] / L[a];
  }
}

std::vector<uint32_t> NeighborList::spatialOrder(const std::vector<Vec3>& x, const std::vector<uint64_t>& ids) const {
  int nc[3];
  double inv[3];
  cellGrid(nc, inv);
  const size_t n = x.size();
  std::vector<std::pair<uint64_t, uint32_t>> keys(n);
  for (size_t i = 0; i < n; ++i) {
    uint64_t key = 0;
    uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const int k = static_cast<int>(std::floor((x[i][a] - box_.lo[a]) * inv[a]));
      c[a] = static_cast<uint32_t>(std::clamp(k, 0, nc[a] - 1));
    }
    for (int bit = 9; bit >= 0; --bit)
      for (int a = 0; a < 3; ++a) key = (key << 1) | ((c[a] >> bit) & 1u);
    keys[i] = {(key << 32) | 0u, static_cast<uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end(), [&](const auto& p, const auto& q) {
    if (p.first != q.first) return p.first < q.first;
    return ids[p.second] < ids[q.second];
  });
  std::vector<uint32_t> order(n);
  for (size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

void NeighborList::build(const std::vector<Vec3>& x, const std::vector<uint64_t>& ids,
                         const std::vector<StaticPartner>& statics) {
  const size_t n = x.size();
  const double cut = reachPP_ + skin_;
  const double cut2 = cut * cut;
  int nc[3];
  double inv[3];
  cellGrid(nc, inv);
  const size_t ncell = static_cast<size_t>(nc[0]) * nc[1] * nc[2];
  auto cellOf = [&](const Vec3& p, int c[3]) {
    for (int a = 0; a < 3; ++a) {
      int k = static_cast<int>(std::floor((p[a] - box_.lo[a]) * inv[a]));
      if (box_.periodic[a]) {
        k %= nc[a];
        if (k < 0) k += nc[a];
      } else {
        k = std::clamp(k, 0, nc[a] - 1);
      }
      c[a] = k;
    }
  };
  std::vector<uint32_t> cellIndex(n);
  cellStart_.assign(ncell + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    int c[3];
    cellOf(x[i], c);
    cellIndex[i] = static_cast<uint32_t>((static_cast<size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]);
    ++cellStart_[cellIndex[i] + 1];
  }
  for (size_t c = 0; c < ncell; ++c) cellStart_[c + 1] += cellStart_[c];
  cellItems_.assign(n, 0);
  {
    std::vector<uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (size_t i = 0; i < n; ++i) cellItems_[fill[cellIndex[i]]++] = static_cast<uint32_t>(i);
  }

  // ---- old list, for the history transfer (matched by ids)
  std::vector<uint32_t> oldStart = std::move(start_), oldPartner = std::move(partner_);
  std::vector<ContactHistory> oldHistory = std::move(history_);
  std::vector<uint32_t> oldSStart = std::move(sstart_), oldSPartner = std::move(spartner_);
  std::vector<ContactHistory> oldSHistory = std::move(shistory_);
  std::vector<uint64_t> oldIds = std::move(ids_);
  uint64_t maxId = 0;
  for (auto id : ids) maxId = std::max(maxId, id);
  for (auto id : oldIds) maxId = std::max(maxId, id);
  std::vector<int64_t> oldOwner(maxId + 1, -1);
  for (size_t i = 0; i < oldIds.size(); ++i) oldOwner[oldIds[i]] = static_cast<int64_t>(i);

  // ---- particle pairs, each under its lower-id particle
  start_.assign(n + 1, 0);
  partner_.clear();
  history_.clear();
  std::vector<uint32_t> mine;
  for (size_t i = 0; i < n; ++i) {
    mine.clear();
    int c[3];
    cellOf(x[i], c);
    for (int dz = -1; dz <= 1; ++dz) {
      if (nc[2] == 1 && dz != 0) continue;
      int cz = c[2] + dz;
      if (box_.periodic[2]) cz = (cz + nc[2]) % nc[2];
      else if (cz < 0 || cz >= nc[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        if (nc[1] == 1 && dy != 0) continue;
        int cy = c[1] + dy;
        if (box_.periodic[1]) cy = (cy + nc[1]) % nc[1];
        else if (cy < 0 || cy >= nc[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          if (nc[0] == 1 && dx != 0) continue;
          int cx = c[0] + dx;
          if (box_.periodic[0]) cx = (cx + nc[0]) % nc[0];
          else if (cx < 0 || cx >= nc[0]) continue;
          const size_t cell = (static_cast<size_t>(cz) * nc[1] + cy) * nc[0] + cx;
          for (uint32_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
            const uint32_t j = cellItems_[k];
            if (ids[j] <= ids[i]) continue;
            const Vec3 d = box_.minimumImage(x[j] - x[i]);
            if (norm2(d) < cut2) mine.push_back(j);
          }
        }
      }
    }
    std::sort(mine.begin(), mine.end(), [&](uint32_t p, uint32_t q) { return ids[p] < ids[q]; });
    // History transfer: merge with the old partner list of the same particle (ids ascending).
    const int64_t o = ids[i] <= maxId ? oldOwner[ids[i]] : -1;
    uint32_t op = o >= 0 ? oldStart[o] : 0, oe = o >= 0 ? oldStart[o + 1] : 0;
    for (uint32_t j : mine) {
      partner_.push_back(j);
      ContactHistory h;
      const uint64_t jid = ids[j];
      while (op < oe && oldIds[oldPartner[op]] < jid) ++op;
      if (op < oe && oldIds[oldPartner[op]] == jid) h = oldHistory[op];
      history_.push_back(h);
    }
    start_[i + 1] = static_cast<uint32_t>(partner_.size());
  }

  // ---- static partners (few: brute force)
  sstart_.assign(n + 1, 0);
  spartner_.clear();
  shistory_.clear();
  for (size_t i = 0; i < n; ++i) {
    const int64_t o = ids[i] <= maxId ? oldOwner[ids[i]] : -1;
    for (size_t k = 0; k < statics.size(); ++k) {
      const auto& s = statics[k];
      const double reach = reachPS_[k] + skin_;
      double d;
      if (s.plane) d = std::fabs(x[i].z - s.z0);
      else d = norm(box_.minimumImage(s.centre - x[i]));
      if (d >= reach) continue;
      spartner_.push_back(static_cast<uint32_t>(k));
      ContactHistory h;
      if (o >= 0)
        for (uint32_t q = oldSStart[o]; q < oldSStart[o + 1]; ++q)
          if (oldSPartner[q] == k) h = oldSHistory[q];
      shistory_.push_back(h);
    }
    sstart_[i + 1] = static_cast<uint32_t>(spartner_.size());
  }

  xref_ = x;
  ids_ = ids;
  valid_ = true;
  ++builds_;
}

void NeighborList::writeState(Hdf5File& f) const {
  using namespace state;
  f.write<uint64_t>("/neighbors/start", widen(start_));
  f.write<uint64_t>("/neighbors/partner", widen(partner_));
  f.write<double>("/neighbors/history", flattenHistory(history_), {history_.size(), 8});
  f.write<uint64_t>("/neighbors/static_start", widen(sstart_));
  f.write<uint64_t>("/neighbors/static_partner", widen(spartner_));
  f.write<double>("/neighbors/static_history", flattenHistory(shistory_), {shistory_.size(), 8});
  f.write<double>("/neighbors/reference_position", flatten(xref_), {xref_.size(), 3});
  f.write<uint64_t>("/neighbors/ids", ids_);
  f.write<uint64_t>("/neighbors/valid_builds", {valid_ ? 1ull : 0ull, builds_});
}

void NeighborList::readState(const Hdf5File& f) {
  using namespace state;
  start_ = narrow(f.read<uint64_t>("/neighbors/start"));
  partner_ = narrow(f.read<uint64_t>("/neighbors/partner"));
  history_ = unflattenHistory(f.readExact<double>("/neighbors/history", 8 * partner_.size()));
  sstart_ = narrow(f.read<uint64_t>("/neighbors/static_start"));
  spartner_ = narrow(f.read<uint64_t>("/neighbors/static_partner"));
  shistory_ = unflattenHistory(f.readExact<double>("/neighbors/static_history", 8 * spartner_.size()));
  xref_ = unflatten(f.read<double>("/neighbors/reference_position"));
  ids_ = f.read<uint64_t>("/neighbors/ids");
  const auto vb = f.readExact<uint64_t>("/neighbors/valid_builds", 2);
  builds_ = vb[1];
  valid_ = vb[0] != 0;
}

}  // namespace cfddem::dem
