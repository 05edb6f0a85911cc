#pragma once
// Verlet neighbour lists built from cell lists, rebuilt on a displacement criterion
// (half the skin). Each particle pair is listed once, under the particle with the lower id,
// partners sorted by id; particle-static partner pairs (grains, planes) likewise. Both are
// CSR arrays, each entry with its ContactHistory. Histories move to the new list on a
// rebuild, matched by particle ids, so they survive rebuilds, reordering, insertions and
// removals.
#include <cstdint>
#include <vector>

#include "cfddem/models/ContactTypes.hpp"
#include "cfddem/models/Geometry.hpp"
#include "cfddem/models/Vec3.hpp"

namespace cfddem {
class Hdf5File;
}

namespace cfddem::dem {

class NeighborList {
 public:
  /// `reachPP`: largest particle-particle centre distance of interaction; `reachPS[k]` per
  /// static partner; `skin`: Verlet skin.
  void configure(const Box& box, double reachPP, std::vector<double> reachPS, double skin);

  /// Order of the particles along a Morton curve over the cells (ties by id), so that
  /// contiguous index ranges are compact regions. order[k] = old index of the k-th.
  std::vector<uint32_t> spatialOrder(const std::vector<Vec3>& x, const std::vector<uint64_t>& ids) const;
  /// Rebuilds from the positions; carries histories over from the previous list.
  void build(const std::vector<Vec3>& x, const std::vector<uint64_t>& ids, const std::vector<StaticPartner>& statics);
  /// True when some particle moved more than half the skin since the last build.
  bool needsRebuild(const std::vector<Vec3>& x) const;
  /// Forces a rebuild at the next check (particles added or removed).
  void invalidate() { valid_ = false; }
  /// After a restore of the arrays from a checkpoint.
  void markValid() { valid_ = true; }
  double skin() const { return skin_; }

  /// The lists with their histories, the reference positions and the build counter under
  /// /neighbors/ of a state file; readState restores them into a list configured from the
  /// same setup.
  void writeState(Hdf5File& f) const;
  void readState(const Hdf5File& f);
  bool valid() const { return valid_; }

  /// Particles of the last build.
  size_t particles() const { return start_.empty() ? 0 : start_.size() - 1; }
  uint64_t builds() const { return builds_; }

  // ---- the lists (inline: the force loop runs over them)
  /// Particle-particle pairs owned by particle i: entries [pairBegin(i), pairEnd(i)).
  uint32_t pairBegin(size_t i) const { return start_[i]; }
  uint32_t pairEnd(size_t i) const { return start_[i + 1]; }
  uint32_t partner(uint32_t k) const { return partner_[k]; }
  ContactHistory& history(uint32_t k) { return history_[k]; }
  const ContactHistory& history(uint32_t k) const { return history_[k]; }
  /// Particle-static pairs of particle i: entries [staticBegin(i), staticEnd(i)).
  uint32_t staticBegin(size_t i) const { return sstart_[i]; }
  uint32_t staticEnd(size_t i) const { return sstart_[i + 1]; }
  uint32_t staticPartner(uint32_t k) const { return spartner_[k]; }
  ContactHistory& staticHistory(uint32_t k) { return shistory_[k]; }
  const ContactHistory& staticHistory(uint32_t k) const { return shistory_[k]; }
  /// Positions at the last build (for the displacement criterion), when built for n particles.
  bool hasReference(size_t n) const { return xref_.size() == n; }
  const Vec3& reference(size_t i) const { return xref_[i]; }

 private:
  // particle-particle pairs, owner i: [start[i], start[i+1])
  std::vector<uint32_t> start_, partner_;
  std::vector<ContactHistory> history_;
  // particle-static pairs
  std::vector<uint32_t> sstart_, spartner_;
  std::vector<ContactHistory> shistory_;
  std::vector<Vec3> xref_;
  std::vector<uint64_t> ids_;    // particle ids at build time
  uint64_t builds_ = 0;
  Box box_;
  double reachPP_ = 0, skin_ = 0;
  std::vector<double> reachPS_;
  bool valid_ = false;
  std::vector<uint32_t> cellStart_, cellItems_;
  void cellGrid(int nc[3], double inv[3]) const;
};

}  // namespace cfddem::dem
