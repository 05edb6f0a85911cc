#include "cfddem/models/Insertion.hpp"

#include <algorithm>
#include <cmath>

#include "cfddem/models/InsertionRule.hpp"

namespace cfddem::dem {

Insertion::Insertion(const InsertionSetup& setup, double dt, double radius, const Box& box, uint64_t seed)
    : setup_(setup), dt_(dt), radius_(radius), box_(box), velocity_(setup.velocity) {
  rng_.reseed(seed);
}

double Insertion::target(uint64_t step) const {
  return insertionSchedule(setup_.rate, setup_.startTime, setup_.endTime, static_cast<double>(setup_.total),
                           static_cast<double>(step + 1) * dt_);
}

bool Insertion::tryInsertOne(const std::vector<Vec3>& x, const std::vector<StaticPartner>& statics,
                             const std::function<void(const Vec3&, const Vec3&)>& add) {
  const InsertionRule rule = insertionRule(setup_.margin, setup_.minGap, radius_);
  const double margin = rule.margin;
  const double minDist = rule.minDistance;
  const uint32_t attempts = setup_.maxAttempts;
  for (uint32_t k = 0; k < attempts; ++k) {
    const Vec3 p{rng_.uniform(box_.lo.x + margin, box_.hi.x - margin), rng_.uniform(box_.lo.y + margin, box_.hi.y - margin),
                 setup_.planeZ};
    bool ok = true;
    for (size_t i = 0; i < x.size() && ok; ++i)
      if (norm2(box_.minimumImage(x[i] - p)) < minDist * minDist) ok = false;
    for (const auto& s : statics) {
      if (!ok) break;
      if (s.plane) ok = std::fabs(p.z - s.z0) > radius_ + setup_.minGap;
      else ok = norm(box_.minimumImage(s.centre - p)) > s.radius + radius_ + setup_.minGap;
    }
    if (!ok) continue;
    add(p, velocity_);
    ++generated_;
    return true;
  }
  return false;
}

void Insertion::insert(uint64_t step, const std::vector<Vec3>& x, const std::vector<StaticPartner>& statics,
                       const std::function<void(const Vec3&, const Vec3&)>& add) {
  const double target = this->target(step);
  while (static_cast<double>(generated_) < target) {
    if (!tryInsertOne(x, statics, add)) {
      ++deferred_;  // the plane is crowded: try again at the next step
      break;
    }
  }
}

void Insertion::restore(uint64_t generated, uint64_t deferred, const std::array<uint64_t, 4>& rngState) {
  generated_ = generated;
  deferred_ = deferred;
  rng_.setState(rngState);
}

}  // namespace cfddem::dem
