// DemSystem: read-outs of the particle state, none of which changes it: the state check,
// the contact network, the deposited flags (protocol Deposited.hpp), diagnostics, elastic energy.
#include <algorithm>
#include <cmath>

#include "cfddem/dem/DemSystem.hpp"
#include "cfddem/protocol/Deposited.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

// ------------------------------------------------------------------ checks and diagnostics

void DemSystem::checkState() const {
  for (size_t i = 0; i < parts_.x.size(); ++i) {
    const auto id = static_cast<unsigned long long>(parts_.id[i]);
    if (!isFinite(parts_.x[i]) || !isFinite(parts_.v[i]) || !isFinite(parts_.w[i]))
      throw PhysicsError(strformat("particle %llu has a non-finite state: x = (%g, %g, %g), v = (%g, %g, %g)", id,
                                   parts_.x[i].x, parts_.x[i].y, parts_.x[i].z, parts_.v[i].x, parts_.v[i].y, parts_.v[i].z));
    for (int a = 0; a < 3; ++a) {
      if (box_.periodic[a]) continue;
      if (parts_.x[i][a] < box_.lo[a] - radius_ || parts_.x[i][a] > box_.hi[a] + radius_)
        throw PhysicsError(strformat("particle %llu is outside the domain: %c = %s m (domain %s .. %s)", id, "xyz"[a],
                                     formatDouble(parts_.x[i][a]).c_str(), formatDouble(box_.lo[a]).c_str(),
                                     formatDouble(box_.hi[a]).c_str()));
    }
  }
}

std::vector<ContactRecord> DemSystem::contacts() const {
  std::vector<ContactRecord> out;
  for (size_t i = 0; i < nl_.particles() && i < parts_.x.size(); ++i) {
    for (uint32_t k = nl_.pairBegin(i); k < nl_.pairEnd(i); ++k) {
      const auto& h = nl_.history(k);
      if (h.alive == 0.0) continue;
      const uint32_t j = nl_.partner(k);
      const double dist = norm(box_.minimumImage(parts_.x[j] - parts_.x[i]));
      out.push_back({parts_.id[i], parts_.id[j], -1, 2.0 * radius_ - dist, h.radius()});
    }
    for (uint32_t k = nl_.staticBegin(i); k < nl_.staticEnd(i); ++k) {
      const auto& h = nl_.staticHistory(k);
      if (h.alive == 0.0) continue;
      const auto& sp = statics_[nl_.staticPartner(k)];
      const double dist = sp.plane ? std::fabs(parts_.x[i].z - sp.z0) : norm(box_.minimumImage(sp.centre - parts_.x[i]));
      out.push_back({parts_.id[i], 0, static_cast<int32_t>(nl_.staticPartner(k)), radius_ + (sp.plane ? 0.0 : sp.radius) - dist,
                     h.radius()});
    }
  }
  return out;
}

std::vector<char> DemSystem::depositedFlags() const {
  if (nl_.particles() != parts_.x.size()) return std::vector<char>(parts_.x.size(), 0);
  return contactSummary().deposited;
}

protocol::ContactSummary DemSystem::contactSummary() const {
  return protocol::summarizeContacts(parts_.id, contacts(), statics_, 2.0 * radius_);
}

DemCounters DemSystem::diagnostics() const { return diagnostics(contactSummary()); }

DemCounters DemSystem::diagnostics(const protocol::ContactSummary& summary) const {
  DemCounters d;
  d.generated = insertion_.generated();
  d.inDomain = parts_.x.size();
  d.penetrated = penetrated_;
  d.insertionDeferred = insertion_.deferred();
  d.neighborBuilds = nl_.builds();
  d.contactsPP = summary.particleParticle;
  d.contactsPG = summary.particleGrain;
  d.contactsPW = summary.particleWall;
  d.maxOverlapRatio = summary.maxOverlapRatio;
  d.kineticEnergy = kineticEnergy();
  d.rotationalEnergy = rotationalEnergy();
  d.deposited = summary.depositedCount;
  d.capturedByGrain = capturedByGrain_;
  d.capturedByParticle = capturedByParticle_;
  d.reportsCaptures = true;
  d.radius = radius_;
  return d;
}

double DemSystem::kineticEnergy() const {
  double e = 0;
  for (size_t i = 0; i < parts_.x.size(); ++i) e += 0.5 * mass_ * norm2(parts_.v[i]);
  return e;
}

double DemSystem::rotationalEnergy() const {
  double e = 0;
  for (size_t i = 0; i < parts_.x.size(); ++i) e += 0.5 * inertia_ * norm2(parts_.w[i]);
  return e;
}

void DemSystem::countCaptures() { countCaptures(depositedFlags()); }

void DemSystem::countCaptures(const std::vector<char>& dep) {
  const bool contactsKnown = nl_.particles() == dep.size();
  for (size_t i = 0; i < dep.size(); ++i) {
    if (!dep[i] || parts_.captureCounted[i] || !contactsKnown) continue;
    parts_.captureCounted[i] = 1;
    // Deposited means on a grain or linked to one through particle contacts
    // (depositedFlags): a live grain contact now makes the grain the depositing contact.
    bool onGrain = false;
    for (uint32_t k = nl_.staticBegin(i); k < nl_.staticEnd(i) && !onGrain; ++k)
      onGrain = nl_.staticHistory(k).alive != 0.0 && !statics_[nl_.staticPartner(k)].plane;
    parts_.captureContact[i] = onGrain ? ByGrain : ByParticle;
    ++(onGrain ? capturedByGrain_ : capturedByParticle_);
  }
}

double DemSystem::elasticEnergy() const {
  if (law_.normal != NormalKind::Hertz) return 0.0;
  // Hertz potential 8/15 E* sqrt(R*) delta^(5/2) per contact.
  double e = 0;
  for (const auto& c : contacts()) {
    const PairParams& p = c.partner < 0 ? pp_ : ps_[static_cast<size_t>(c.partner)];
    if (c.overlap > 0) e += 8.0 / 15.0 * p.Es * std::sqrt(p.Rs) * std::pow(c.overlap, 2.5);
  }
  return e;
}

}  // namespace cfddem::dem
