#pragma once
// Particle insertion (docs/case.md): particles appear at random points of the plane z = plane_z
// at a constant rate between start_time and end_time, up to `total`; a point too close to
// a particle or a static partner (min_gap) is redrawn, up to max_attempts times, after
// which the insertion is deferred to the next step. Owns its random stream and counters.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "cfddem/models/Geometry.hpp"
#include "cfddem/models/Rng.hpp"
#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

/// The insertion's parameters (dem.insertion in a case).
struct InsertionSetup {
  double planeZ = 0;        // the plane z = planeZ the centres lie in
  double rate = 0;          // particles per second
  uint64_t total = 0;       // at most this many in all
  double startTime = 0, endTime = 0;
  Vec3 velocity;            // of every new particle
  double minGap = 0;        // smallest surface gap to an existing particle or partner
  uint32_t maxAttempts = 0; // draws per particle before it is deferred to the next step
  double margin = 0;        // distance kept from the side faces
};

class Insertion {
 public:
  Insertion() = default;
  Insertion(const InsertionSetup& setup, double dt, double radius, const Box& box, uint64_t seed);

  /// Particles due by the end of global step `step`: rate (t - start_time), capped at total.
  double target(uint64_t step) const;
  /// Some particle is due at `step` that has not been inserted.
  bool due(uint64_t step) const { return static_cast<double>(generated_) < target(step); }
  /// Inserts what is due at `step` among the particles at `x` (which grows through `add`)
  /// and the static partners.
  void insert(uint64_t step, const std::vector<Vec3>& x, const std::vector<StaticPartner>& statics,
              const std::function<void(const Vec3& position, const Vec3& velocity)>& add);

  uint64_t generated() const { return generated_; }
  uint64_t deferred() const { return deferred_; }
  std::array<uint64_t, 4> rngState() const { return rng_.state(); }
  /// After a restore from a checkpoint.
  void restore(uint64_t generated, uint64_t deferred, const std::array<uint64_t, 4>& rngState);

 private:
  bool tryInsertOne(const std::vector<Vec3>& x, const std::vector<StaticPartner>& statics,
                    const std::function<void(const Vec3&, const Vec3&)>& add);

  InsertionSetup setup_;
  double dt_ = 0, radius_ = 0;
  Box box_;
  Vec3 velocity_;
  Rng rng_;
  uint64_t generated_ = 0, deferred_ = 0;
};

}  // namespace cfddem::dem
