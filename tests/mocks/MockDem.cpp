// mock_dem: a stand-in DEM that speaks the protocol. Deterministic and stateful: inserts
// particles on the insertion plane at the configured rate from a seeded generator and
// moves them with the drag coefficient and fluid velocity it receives (implicit drag per
// sub-step), no contacts. State round-trips through HDF5.
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <unordered_map>

#include "MockFaults.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/SchemaFile.hpp"
#include "cfddem/protocol/StateFile.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::mocks {
namespace pb = protocol::pb;
using protocol::ServiceError;

class MockDem final : public protocol::ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_DEM; }
  std::string implementation() const override { return "cfddem mock_dem"; }
  std::vector<std::string> capabilities() const override { return {"checkpoint", "snapshot"}; }

  void configure(const pb::Configure& c, pb::ConfigureDone& done) override {
    if (!c.has_dem()) throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, "configure without a dem setup");
    cfg_ = c;
    const auto& d = c.dem();
    if (!(d.particle_diameter() > 0) || !(d.particle_material().density() > 0))
      throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, "particle diameter and density must be positive");
    radius_ = 0.5 * d.particle_diameter();
    mass_ = d.particle_material().density() * 4.0 / 3.0 * M_PI * radius_ * radius_ * radius_;
    rng_.seed(c.seed());
    ids_.clear();
    x_.clear();
    v_.clear();
    generated_ = penetrated_ = 0;
    done.add_notes("mock_dem: no contacts are computed");
  }

  void advance(const pb::Advance& a, pb::AdvanceDone& done) override {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& d = cfg_.dem();
    const double dt = cfg_.dt_dem();
    const uint32_t n = cfg_.substeps();
    std::unordered_map<uint64_t, size_t> sampleIndex;
    const auto& s = a.samples();
    for (int i = 0; i < s.id_size(); ++i) sampleIndex[s.id(i)] = static_cast<size_t>(i);
    std::vector<double> drag(x_.size(), 0.0);
    std::vector<int> steps(ids_.size(), 0);
    // Fluid data per particle for the window (new particles get none: no fluid force).
    std::vector<double> beta(ids_.size(), 0.0), uf(3 * ids_.size(), 0.0);
    for (size_t p = 0; p < ids_.size(); ++p) {
      auto it = sampleIndex.find(ids_[p]);
      if (it == sampleIndex.end()) continue;
      beta[p] = s.drag_coefficient(static_cast<int>(it->second));
      for (int c = 0; c < 3; ++c) uf[3 * p + c] = s.velocity(static_cast<int>(3 * it->second + c));
    }
    const auto& lo = d.domain().lo();
    const auto& hi = d.domain().hi();
    const double g[3] = {d.gravity().x(), d.gravity().y(), d.gravity().z()};
    for (uint32_t k = 0; k < n; ++k) {
      const uint64_t step = a.window() * n + k + 1;
      insertUpTo(static_cast<double>(step) * dt, drag, steps, beta, uf);
      for (size_t p = 0; p < ids_.size(); ++p) {
        const double b = beta[p];
        for (int c = 0; c < 3; ++c) {
          double& vc = v_[3 * p + c];
          const double u = uf[3 * p + c];
          // Implicit drag (docs/physics.md §2): v' = (v + dt/m (m g + beta u)) / (1 + dt beta / m).
          vc = (vc + dt / mass_ * (mass_ * g[c] + b * u)) / (1.0 + dt * b / mass_);
          drag[3 * p + c] += b * (u - vc);
          x_[3 * p + c] += vc * dt;
        }
        ++steps[p];
        for (int c = 0; c < 2; ++c) {
          const double l = c == 0 ? lo.x() : lo.y(), h = c == 0 ? hi.x() : hi.y();
          double& xc = x_[3 * p + c];
          if (xc < l + radius_) { xc = 2 * (l + radius_) - xc; v_[3 * p + c] = -v_[3 * p + c]; }
          if (xc > h - radius_) { xc = 2 * (h - radius_) - xc; v_[3 * p + c] = -v_[3 * p + c]; }
        }
      }
      removeOutlet(hi.z(), drag, steps, beta, uf);
    }
    auto* ps = done.mutable_particles();
    for (size_t p = 0; p < ids_.size(); ++p) {
      ps->add_id(ids_[p]);
      ps->add_radius(radius_);
      for (int c = 0; c < 3; ++c) {
        ps->add_position(x_[3 * p + c]);
        ps->add_velocity(v_[3 * p + c]);
        ps->add_mean_drag(steps[p] ? drag[3 * p + c] / n : 0.0);
      }
    }
    double ke = 0;
    for (double vc : v_) ke += 0.5 * mass_ * vc * vc;
    auto* diag = done.mutable_diagnostics();
    protocol::addScalar(*diag, "generated", static_cast<double>(generated_));
    protocol::addScalar(*diag, "in_domain", static_cast<double>(ids_.size()));
    protocol::addScalar(*diag, "penetrated", static_cast<double>(penetrated_));
    protocol::addScalar(*diag, "kinetic_energy", ke);
    protocol::addScalar(*diag, "compute_seconds",
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

  std::vector<std::string> writeState(const std::string& dir, uint64_t window) override {
    // As the real services do: a file not written whole is removed, an HDF5 error is a
    // typed protocol error (state-io), and success is reported only after the file closed.
    PartialFile partial(dir + "/dem.h5");
    try {
      Hdf5File f(partial.path(), Hdf5File::Mode::Create);
      protocol::writeStateHeader(f, implementation(), window, cfg_);
      f.write<uint64_t>("/particles/id", ids_);
      f.write<double>("/particles/position", x_, {ids_.size(), 3});
      f.write<double>("/particles/velocity", v_, {ids_.size(), 3});
      f.write<uint64_t>("/counters", {generated_, penetrated_});
      std::ostringstream rng;
      rng << rng_;
      f.writeBytes("/rng", rng.str());
      f.close();
    } catch (const Hdf5Error& e) {
      throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
    }
    partial.keep();
    return {"dem.h5"};
  }

  uint64_t readState(const std::string& dir, const std::vector<std::string>& files) override {
    try {
      Hdf5File f(dir + "/dem.h5", Hdf5File::Mode::ReadOnly);
      pb::ConfigureDone ignored;
      configure(protocol::readStateSetup(f, dir + "/dem.h5"), ignored);  // same factory path as a fresh configure
      ids_ = f.read<uint64_t>("/particles/id");
      x_ = f.readExact<double>("/particles/position", 3 * ids_.size());
      v_ = f.readExact<double>("/particles/velocity", 3 * ids_.size());
      auto c = f.readExact<uint64_t>("/counters", 2);
      generated_ = c[0];
      penetrated_ = c[1];
      std::istringstream rng(f.readBytes("/rng"));
      rng >> rng_;
      return protocol::readStateWindow(f);
    } catch (const Hdf5Error& e) {
      throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
    }
  }

  void writeSnapshot(const pb::Snapshot& s, pb::SnapshotDone& done) override {
    // The schema's per-particle kinematics and radii (protocol/SCHEMA.md), no contact
    // network: hence no "contacts" capability and no deposit analysis in the report.
    namespace P = protocol::schema::particles;
    const std::string file = s.stem() + ".h5";
    protocol::schema::Extents e;
    e.particles = ids_.size();
    PartialFile partial(s.directory() + "/" + file);  // removed unless written whole
    try {
      Hdf5File f(partial.path(), Hdf5File::Mode::Create);
      protocol::schema::writeDataset(f, P::kPosition, x_, e, done, file);
      protocol::schema::writeDataset(f, P::kVelocity, v_, e, done, file);
      protocol::schema::writeDataset(f, P::kId, ids_, e, done, file);
      protocol::schema::writeDataset(f, P::kRadius, std::vector<double>(ids_.size(), radius_), e, done, file);
      f.close();
    } catch (const Hdf5Error& err) {
      throw ServiceError(pb::ERROR_CODE_STATE_IO, err.what());
    }
    partial.keep();
    done.add_files(file);
    done.set_topology(P::kTopology);
  }

 private:
  void insertUpTo(double t, std::vector<double>& drag, std::vector<int>& steps, std::vector<double>& beta,
                  std::vector<double>& uf) {
    const auto& ins = cfg_.dem().insertion();
    if (t < ins.start_time()) return;
    const double tc = std::min(t, ins.end_time());
    const auto target = std::min<uint64_t>(ins.total(), static_cast<uint64_t>(std::floor(ins.rate() * (tc - ins.start_time()) + 1e-9)));
    const auto& lo = cfg_.dem().domain().lo();
    const auto& hi = cfg_.dem().domain().hi();
    std::uniform_real_distribution<double> ux(lo.x() + radius_, hi.x() - radius_);
    std::uniform_real_distribution<double> uy(lo.y() + radius_, hi.y() - radius_);
    while (generated_ < target) {
      ids_.push_back(++generated_);
      const double px = ux(rng_), py = uy(rng_);
      x_.insert(x_.end(), {px, py, ins.plane_z()});
      v_.insert(v_.end(), {ins.velocity().x(), ins.velocity().y(), ins.velocity().z()});
      drag.insert(drag.end(), {0.0, 0.0, 0.0});
      uf.insert(uf.end(), {0.0, 0.0, 0.0});
      beta.push_back(0.0);
      steps.push_back(0);
    }
  }

  void removeOutlet(double zmax, std::vector<double>& drag, std::vector<int>& steps, std::vector<double>& beta,
                    std::vector<double>& uf) {
    size_t w = 0;
    for (size_t p = 0; p < ids_.size(); ++p) {
      if (x_[3 * p + 2] > zmax) {
        ++penetrated_;
        continue;
      }
      if (w != p) {
        ids_[w] = ids_[p];
        steps[w] = steps[p];
        beta[w] = beta[p];
        for (int c = 0; c < 3; ++c) {
          uf[3 * w + c] = uf[3 * p + c];
          x_[3 * w + c] = x_[3 * p + c];
          v_[3 * w + c] = v_[3 * p + c];
          drag[3 * w + c] = drag[3 * p + c];
        }
      }
      ++w;
    }
    ids_.resize(w);
    steps.resize(w);
    beta.resize(w);
    uf.resize(3 * w);
    x_.resize(3 * w);
    v_.resize(3 * w);
    drag.resize(3 * w);
  }

  pb::Configure cfg_;
  double radius_ = 0, mass_ = 0;
  std::mt19937_64 rng_;
  std::vector<uint64_t> ids_;
  std::vector<double> x_, v_;
  uint64_t generated_ = 0, penetrated_ = 0;
};

}  // namespace cfddem::mocks

int main(int argc, char** argv) {
  using namespace cfddem;
  log::setComponent("mock_dem");
  std::vector<std::string> rest;
  protocol::ServiceOptions opts;
  mocks::MockFaults faults;
  try {
    opts = protocol::parseServiceOptions(argc, argv, rest);
    faults.parse(rest);
    if (!rest.empty()) throw std::invalid_argument("unknown argument '" + rest.front() + "'");
  } catch (const std::exception& e) {
    log::error(e.what());
    return 2;
  }
  mocks::MockDem dem;
  return protocol::runService(dem, opts, &faults);
}
