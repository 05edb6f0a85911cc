#pragma once
// The per-particle arrays of the DEM, index order = id order between neighbour builds.
// Every array is listed ONCE, in forEachArray(); resizing, compaction, reordering and the
// state I/O all go through that visitor, so adding an array is one line there.
#include <cstdint>
#include <vector>

#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

struct ParticleStore {
  std::vector<uint64_t> id;
  std::vector<Vec3> x, v, w;        // position, velocity, angular velocity
  std::vector<Vec3> f, t;           // force, torque of the current step
  std::vector<double> roll;         // CDT per-body rolling resistance magnitude
  std::vector<double> beta;         // drag coefficient for the window
  std::vector<Vec3> uf, fp;         // fluid velocity, pressure-gradient force
  std::vector<Vec3> dragImpulse;    // integral of the drag over the window
  // The kind of the contact through which the particle joined the deposit
  // (DemSystem::CaptureContact, set when it is first found deposited) and whether that has
  // been counted (0/1).
  std::vector<uint64_t> captureContact, captureCounted;
  // The normal approach speed of the contact points when the particle first touched another
  // body (overlap >= 0), m/s; -1 while it has touched none (DemSystem::impactSpeeds()).
  std::vector<double> impactSpeed;

  /// Calls `visit(array, stateName)` for every array; `stateName` is the dataset under
  /// /particles/ of the state file, or nullptr for the window's fluid data and
  /// accumulators (set again by every Advance, not part of the state).
  template <class Visitor>
  void forEachArray(Visitor&& visit) {
    visit(id, "id");
    visit(x, "position");
    visit(v, "velocity");
    visit(w, "angular_velocity");
    visit(f, "force");
    visit(t, "torque");
    visit(roll, "rolling_resistance");
    visit(captureContact, "capture_contact");
    visit(captureCounted, "capture_counted");
    visit(impactSpeed, "impact_speed");
    visit(beta, nullptr);
    visit(uf, nullptr);
    visit(fp, nullptr);
    visit(dragImpulse, nullptr);
  }
  template <class Visitor>
  void forEachArray(Visitor&& visit) const {
    const_cast<ParticleStore*>(this)->forEachArray(
        [&](const auto& a, const char* name) { visit(a, name); });
  }

  size_t size() const { return x.size(); }
  /// Every array to n entries; new entries are zero.
  void resize(size_t n) {
    forEachArray([n](auto& a, const char*) { a.resize(n); });
  }
  /// Appends one particle with zero forces and fluid data.
  void append(uint64_t newId, const Vec3& x0, const Vec3& v0, const Vec3& w0) {
    const size_t n = size();
    resize(n + 1);
    id[n] = newId;
    impactSpeed[n] = -1.0;
    x[n] = x0;
    v[n] = v0;
    w[n] = w0;
  }
  /// Entry `from` to `to` in every array (compaction after removals).
  void move(size_t from, size_t to) {
    forEachArray([from, to](auto& a, const char*) { a[to] = a[from]; });
  }
  /// a[k] = old a[order[k]] in every array.
  void permute(const std::vector<uint32_t>& order) {
    forEachArray([&order](auto& a, const char*) {
      auto copy = a;
      for (size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
    });
  }
};

}  // namespace cfddem::dem
