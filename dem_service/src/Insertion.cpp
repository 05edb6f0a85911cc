#include "Insertion.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::dem {

Insertion::Insertion(const ::cfddem::v1::Insertion& setup, double dt, double radius, const Box& box, uint64_t seed)
    : setup_(setup),
      dt_(dt),
      radius_(radius),
      box_(box),
      velocity_{setup.velocity().x(), setup.velocity().y(), setup.velocity().z()} {
  rng_.reseed(seed);
}

double Insertion::target(uint64_t step) const {
  const double t = std::min(static_cast<double>(step + 1) * dt_, setup_.end_time());
  if (t < setup_.start_time()) return 0;
  return std::min(static_cast<double>(setup_.total()), std::floor(setup_.rate() * (t - setup_.start_time()) + 1e-9));
}

bool Insertion::tryInsertOne(const std::vector<Vec3>& x, const std::vector<StaticPartner>& statics,
                             const std::function<void(const Vec3&, const Vec3&)>& add) {
  const double margin = std::max(setup_.margin(), radius_);
  const double minDist = 2.0 * radius_ + setup_.min_gap();
  const uint32_t attempts = setup_.max_attempts();
  for (uint32_t k = 0; k < attempts; ++k) {
    const Vec3 p{rng_.uniform(box_.lo.x + margin, box_.hi.x - margin), rng_.uniform(box_.lo.y + margin, box_.hi.y - margin),
                 setup_.plane_z()};
    bool ok = true;
    for (size_t i = 0; i < x.size() && ok; ++i)
      if (norm2(box_.minimumImage(x[i] - p)) < minDist * minDist) ok = false;
    for (const auto& s : statics) {
      if (!ok) break;
      if (s.plane) ok = std::fabs(p.z - s.z0) > radius_ + setup_.min_gap();
      else ok = norm(box_.minimumImage(s.centre - p)) > s.radius + radius_ + setup_.min_gap();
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
