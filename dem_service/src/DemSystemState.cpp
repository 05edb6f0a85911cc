// DemSystem: the state file (particles through the ParticleStore visitor, the neighbour
// list's own state, the insertion stream, the counters), restored into a system built from
// the same setup.
#include <string>
#include <type_traits>

#include "cfddem/dem/DemSystem.hpp"
#include "StateArrays.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

// ------------------------------------------------------------------ state

void DemSystem::writeState(Hdf5File& f) const {
  const size_t n = parts_.size();
  parts_.forEachArray([&](const auto& a, const char* name) {
    if (name == nullptr) return;
    const std::string path = std::string("/particles/") + name;
    using T = typename std::decay_t<decltype(a)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>) f.write<double>(path, state::flatten(a), {n, 3});
    else f.write<T>(path, a);
  });
  nl_.writeState(f);
  const auto s = insertion_.rngState();
  f.write<uint64_t>("/rng", {s[0], s[1], s[2], s[3]});
  f.write<uint64_t>("/counters", {step_, insertion_.generated(), penetrated_, insertion_.deferred(), nextId_,
                                  forcesValid_ ? 1ull : 0ull});
  f.write<uint64_t>("/capture_counters", {capturedByGrain_, capturedByParticle_});
  // The cdt_relative contacts of the last force pass, in the order applyRelativeRolling takes
  // them: with valid forces the next run's opening kick applies them before any new pass.
  std::vector<uint64_t> pairIds;
  std::vector<double> pairData;
  for (const std::vector<RollingPair>& chunk : rolling_)
    for (const RollingPair& c : chunk) {
      pairIds.insert(pairIds.end(), {c.i, c.j});
      pairData.insert(pairData.end(), {c.n.x, c.n.y, c.n.z, c.limit, c.Ii, c.Ij});
    }
  f.write<uint64_t>("/rolling_pairs/particles", pairIds, {pairIds.size() / 2, 2});
  f.write<double>("/rolling_pairs/normal_limit_inertia", pairData, {pairData.size() / 6, 6});
  // The film pairs of the last force pass likewise (applyLubrication).
  std::vector<uint64_t> filmIds;
  std::vector<double> filmData;
  for (const std::vector<FilmPair>& chunk : films_)
    for (const FilmPair& c : chunk) {
      filmIds.insert(filmIds.end(), {c.i, c.j});
      filmData.insert(filmData.end(), {c.n.x, c.n.y, c.n.z, c.beta});
    }
  f.write<uint64_t>("/lubrication_pairs/particles", filmIds, {filmIds.size() / 2, 2});
  f.write<double>("/lubrication_pairs/normal_beta", filmData, {filmData.size() / 4, 4});
}

void DemSystem::readState(const Hdf5File& f) {
  const size_t n = f.read<uint64_t>("/particles/id").size();
  parts_.forEachArray([&](auto& a, const char* name) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if (name == nullptr) {
      a.resize(n);
      return;
    }
    const std::string path = std::string("/particles/") + name;
    if constexpr (std::is_same_v<T, Vec3>) a = state::unflatten(f.readExact<double>(path, 3 * n));
    else a = f.readExact<T>(path, n);
  });
  nl_.readState(f);
  // The cross-chunk slots are derived from the list; the chunks do not depend on the thread
  // count, so a state continues bit for bit with any number of threads.
  sched_.invalidate();
  rolling_.assign(1, {});
  {
    const auto ids = f.read<uint64_t>("/rolling_pairs/particles");
    const auto data = f.readExact<double>("/rolling_pairs/normal_limit_inertia", 3 * ids.size());
    for (size_t q = 0; q < ids.size() / 2; ++q) {
      const uint32_t i = static_cast<uint32_t>(ids[2 * q]), j = static_cast<uint32_t>(ids[2 * q + 1]);
      if (i >= n || (j != kFixedPartner && j >= n))
        throw SetupError(strformat("/rolling_pairs/particles: pair %zu names particle %u or %u of %zu", q, i, j, n));
      const double* d = &data[6 * q];
      rolling_[0].push_back({i, j, Vec3{d[0], d[1], d[2]}, d[3], d[4], d[5]});
    }
  }
  films_.assign(1, {});
  {
    const auto ids = f.read<uint64_t>("/lubrication_pairs/particles");
    const auto data = f.readExact<double>("/lubrication_pairs/normal_beta", 2 * ids.size());
    for (size_t q = 0; q < ids.size() / 2; ++q) {
      const uint32_t i = static_cast<uint32_t>(ids[2 * q]), j = static_cast<uint32_t>(ids[2 * q + 1]);
      if (i >= n || (j != kFixedPartner && j >= n))
        throw SetupError(strformat("/lubrication_pairs/particles: pair %zu names particle %u or %u of %zu", q, i, j, n));
      const double* d = &data[4 * q];
      films_[0].push_back({i, j, Vec3{d[0], d[1], d[2]}, d[3]});
    }
  }
  const auto r = f.readExact<uint64_t>("/rng", 4);
  const auto c = f.readExact<uint64_t>("/counters", 6);
  insertion_.restore(c[1], c[3], {r[0], r[1], r[2], r[3]});
  step_ = c[0];
  penetrated_ = c[2];
  nextId_ = c[4];
  forcesValid_ = c[5] != 0;
  const auto cc = f.readExact<uint64_t>("/capture_counters", 2);
  capturedByGrain_ = cc[0];
  capturedByParticle_ = cc[1];
}

}  // namespace cfddem::dem
