#include "cfddem/dem/ChunkSchedule.hpp"

namespace cfddem::dem {

void ChunkSchedule::index(const NeighborList& nl, const ParticleStore& parts) {
  const size_t n = parts.size();
  const size_t chunks = chunkCount(n);
  const uint32_t pairs = n > 0 ? nl.pairEnd(n - 1) : 0;
  // The home ranges, balanced by each chunk's particles and pairs.
  const size_t nt = static_cast<size_t>(nt_);
  home_.assign(nt + 1, 0);
  if (nt > 1 && chunks > 0) {
    std::vector<uint64_t> cum(chunks + 1, 0);
    for (size_t c = 0; c < chunks; ++c) {
      const size_t b = chunkBegin(c), e = chunkEnd(c, n);
      cum[c + 1] = cum[c] + 2 * (e - b) + (nl.pairEnd(e - 1) - nl.pairBegin(b)) +
                   (nl.staticEnd(e - 1) - nl.staticBegin(b));
    }
    for (size_t t = 1; t < nt; ++t) {
      const uint64_t target = cum[chunks] * t / nt;
      const size_t c = static_cast<size_t>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
      home_[t] = static_cast<uint32_t>(std::clamp(c, static_cast<size_t>(home_[t - 1]), chunks));
    }
  }
  home_[nt] = static_cast<uint32_t>(chunks);
  std::vector<uint32_t> homeOfChunk(chunks, 0);
  for (size_t t = 0; t < nt; ++t)
    for (uint32_t c = home_[t]; c < home_[t + 1]; ++c) homeOfChunk[c] = static_cast<uint32_t>(t);
  auto homeOf = [&](size_t particle) { return homeOfChunk[particle / kChunkParticles]; };
  // Slots of the cross-chunk pairs: those within one home first, then those whose partner
  // lies in another home, grouped by the partner's home (the range its thread gathers from
  // and prefetches), each group in pair order.
  crossSlot_.assign(pairs, kNoSlot);
  inStart_.assign(n + 1, 0);
  std::vector<uint32_t> perHome(nt + 1, 0);
  // A pair across homes is also across chunks; its partner gets a ghost (numbered below).
  std::vector<uint32_t> ghostIndex(nt > 1 ? n : 0, kNoSlot);
  uint32_t slots = 0;
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl.pairBegin(i); k < nl.pairEnd(i); ++k) {
      const uint32_t j = nl.partner(k);
      if (i / kChunkParticles == j / kChunkParticles) continue;
      ++slots;
      ++inStart_[j + 1];
      if (homeOf(j) != homeOf(i)) {
        ++perHome[homeOf(j) + 1];
        ghostIndex[j] = 0;
      }
    }
  crossHomeStart_.assign(nt + 1, 0);
  uint32_t next = slots;
  for (size_t t = nt; t-- > 0;) next -= perHome[t + 1];
  for (size_t t = 0; t < nt; ++t) {
    crossHomeStart_[t] = next;
    next += perHome[t + 1];
  }
  crossHomeStart_[nt] = next;
  std::vector<uint32_t> fillHome(crossHomeStart_.begin(), crossHomeStart_.end() - 1);
  uint32_t within = 0;
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl.pairBegin(i); k < nl.pairEnd(i); ++k) {
      const uint32_t j = nl.partner(k);
      if (i / kChunkParticles == j / kChunkParticles) continue;
      crossSlot_[k] = homeOf(j) == homeOf(i) ? within++ : fillHome[homeOf(j)]++;
    }
  for (size_t j = 0; j < n; ++j) inStart_[j + 1] += inStart_[j];
  inSlot_.resize(slots);
  std::vector<uint32_t> fill(inStart_.begin(), inStart_.end() - 1);
  // Each particle's slots in pair order: the order gatherChunk adds them (the same for every
  // thread count, whatever numbers the slots have).
  for (size_t i = 0; i < n; ++i)
    for (uint32_t k = nl.pairBegin(i); k < nl.pairEnd(i); ++k)
      if (crossSlot_[k] != kNoSlot) inSlot_[fill[nl.partner(k)]++] = crossSlot_[k];
  // Per chunk, the particles that receive any slot (gatherChunk visits only these).
  recvStart_.assign(chunks + 1, 0);
  receivers_.clear();
  for (size_t c = 0; c < chunks; ++c) {
    for (size_t j = chunkBegin(c); j < chunkEnd(c, n); ++j)
      if (inStart_[j + 1] > inStart_[j]) receivers_.push_back(static_cast<uint32_t>(j));
    recvStart_[c + 1] = static_cast<uint32_t>(receivers_.size());
  }
  cross_.assign(slots, Reaction{});
  // The ghosts: the particles that a pair of another home reads, in index order.
  pairGhost_.assign(nt > 1 ? pairs : 0, kNoSlot);
  ghostOf_.clear();
  ghostStart_.assign(chunks + 1, 0);
  for (size_t j = 0; j < ghostIndex.size(); ++j)
    if (ghostIndex[j] != kNoSlot) {
      ghostIndex[j] = static_cast<uint32_t>(ghostOf_.size());
      ghostOf_.push_back(static_cast<uint32_t>(j));
      ++ghostStart_[j / kChunkParticles + 1];
    }
  for (size_t c = 0; c < chunks; ++c) ghostStart_[c + 1] += ghostStart_[c];
  // The pairs across homes hold the last slots (crossSlot_ >= crossHomeStart_[0]).
  if (nt > 1)
    for (uint32_t k = 0; k < pairs; ++k)
      if (crossSlot_[k] != kNoSlot && crossSlot_[k] >= crossHomeStart_.front()) pairGhost_[k] = ghostIndex[nl.partner(k)];
  ghost_.resize(ghostOf_.size());
  exportGhosts(parts, 0, chunks);
  stale_ = false;
}


void ChunkSchedule::prefetch(int tid, bool kickPhase) const {
  // The lines another core wrote since this core last read them, requested all at once
  // (instead of one miss after another where the loop meets them): at the kick, the reactions
  // other homes left for this home's particles and, for writing, this home's ghosts; at the
  // forces, the ghosts of other homes and, for writing, the slots this home's pairs fill for
  // other homes.
  if (ghost_.empty()) return;
  const size_t t = static_cast<size_t>(tid);
  auto lines = [](const void* begin, const void* end, bool write) {
    for (const char* p = static_cast<const char*>(begin); p < static_cast<const char*>(end); p += 64) {
      if (write) __builtin_prefetch(p, 1, 3);
      else __builtin_prefetch(p, 0, 3);
    }
  };
  const Reaction* r = cross_.data();
  const Kinematics* g = ghost_.data();
  const uint32_t g0 = ghostStart_[home_[t]], g1 = ghostStart_[home_[t + 1]];
  if (kickPhase) {
    lines(r + crossHomeStart_[t], r + crossHomeStart_[t + 1], false);
    lines(g + g0, g + g1, true);  // this home's ghosts, which the kick rewrites
    return;
  }
  lines(g, g + g0, false);
  lines(g + g1, g + ghost_.size(), false);
  lines(r + crossHomeStart_.front(), r + crossHomeStart_[t], true);
  lines(r + crossHomeStart_[t + 1], r + crossHomeStart_.back(), true);
}


void ChunkSchedule::ensureHomes(const NeighborList& nl, const ParticleStore& parts) {
  const size_t chunks = chunkCount(parts.size()), nt = static_cast<size_t>(nt_);
  const bool indexed = !stale_ && nl.valid() && nl.particles() == parts.size();
  if (indexed && home_.size() == nt + 1 && home_.back() == chunks) return;
  // Not indexed for these particles (no valid neighbour list yet): uniform shares and no
  // ghosts (the force pass runs only after a build, which indexes the pairs).
  home_.assign(nt + 1, 0);
  for (size_t t = 0; t <= nt; ++t) home_[t] = static_cast<uint32_t>(chunks * t / nt);
  pairGhost_.clear();
  ghostOf_.clear();
  ghostStart_.assign(chunks + 1, 0);
  ghost_.clear();
  crossHomeStart_.clear();
}

void ChunkSchedule::exportGhosts(const ParticleStore& parts, size_t c0, size_t c1) {
  if (ghost_.empty()) return;
  c1 = std::min(c1, ghostStart_.size() - 1);
  for (size_t c = c0; c < c1; ++c)
    for (uint32_t g = ghostStart_[c]; g < ghostStart_[c + 1]; ++g) {
      const uint32_t j = ghostOf_[g];
      ghost_[g] = Kinematics{parts.x[j], parts.v[j], parts.w[j]};
    }
}


}  // namespace cfddem::dem
