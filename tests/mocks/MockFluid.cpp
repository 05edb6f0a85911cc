// mock_fluid: a stand-in fluid that speaks the protocol. Returns a prescribed flow along +z,
// a parabolic profile across x with the inlet velocity as its mean, with the Stokes drag
// coefficient 3 pi mu d, and accumulates the momentum the particles give back. State
// round-trips through HDF5.
#include <chrono>
#include <cmath>

#include "MockFaults.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/StateFile.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::mocks {
namespace pb = protocol::pb;
using protocol::ServiceError;

class MockFluid final : public protocol::ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_FLUID; }
  std::string implementation() const override { return "cfddem mock_fluid"; }

  void configure(const pb::Configure& c, pb::ConfigureDone&) override {
    if (!c.has_fluid()) throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, "configure without a fluid setup");
    cfg_ = c;
    momentum_[0] = momentum_[1] = momentum_[2] = 0;
    particleWindows_ = 0;
  }

  void advance(const pb::Advance& a, pb::AdvanceDone& done) override {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& f = cfg_.fluid();
    const auto& p = a.particles();
    const int n = p.id_size();
    double force[3] = {0, 0, 0};
    if (p.mean_drag_size() == 3 * n)
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) force[c] += p.mean_drag(3 * i + c);
    // The fluid receives the reaction of the drag on the particles.
    for (int c = 0; c < 3; ++c) momentum_[c] -= force[c] * cfg_.dt_fluid();
    particleWindows_ += static_cast<uint64_t>(n);
    auto* s = done.mutable_samples();
    s->mutable_id()->Reserve(n);
    const double beta = 3.0 * M_PI * f.viscosity() * f.particle_diameter();  // Stokes drag coefficient
    const double x0 = f.domain().lo().x(), lx = f.domain().hi().x() - x0;
    for (int i = 0; i < n; ++i) {
      s->add_id(p.id(i));
      const double xi = (p.position(3 * i) - x0) / lx;  // 0..1 across the channel
      s->add_velocity(0.0);
      s->add_velocity(0.0);
      s->add_velocity(6.0 * f.inlet_velocity() * xi * (1.0 - xi));
      for (int c = 0; c < 3; ++c) s->add_pressure_gradient(0.0);
      s->add_void_fraction(1.0);
      s->add_drag_coefficient(beta);
    }
    const auto& lo = f.domain().lo();
    const auto& hi = f.domain().hi();
    const double area = (hi.x() - lo.x()) * (hi.y() - lo.y());
    auto* d = done.mutable_diagnostics();
    protocol::addScalar(*d, "pressure_drop", force[2] / area);
    protocol::addScalar(*d, "momentum_received_z", momentum_[2]);
    protocol::addScalar(*d, "particles", n);
    protocol::addScalar(*d, "compute_seconds",
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

  std::vector<std::string> writeState(const std::string& dir, uint64_t window) override {
    // As the real services do (see mock_dem).
    PartialFile partial(dir + "/fluid.h5");
    try {
      Hdf5File f(partial.path(), Hdf5File::Mode::Create);
      protocol::writeStateHeader(f, implementation(), window, cfg_);
      f.write<double>("/momentum_received", {momentum_[0], momentum_[1], momentum_[2]});
      f.write<uint64_t>("/particle_windows", {particleWindows_});
      f.close();
    } catch (const Hdf5Error& e) {
      throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
    }
    partial.keep();
    return {"fluid.h5"};
  }

  uint64_t readState(const std::string& dir, const std::vector<std::string>&) override {
    try {
      Hdf5File f(dir + "/fluid.h5", Hdf5File::Mode::ReadOnly);
      pb::ConfigureDone ignored;
      configure(protocol::readStateSetup(f, dir + "/fluid.h5"), ignored);
      auto m = f.readExact<double>("/momentum_received", 3);
      for (int c = 0; c < 3; ++c) momentum_[c] = m[c];
      particleWindows_ = f.readExact<uint64_t>("/particle_windows", 1)[0];
      return protocol::readStateWindow(f);
    } catch (const Hdf5Error& e) {
      throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
    }
  }

 private:
  pb::Configure cfg_;
  double momentum_[3] = {0, 0, 0};
  uint64_t particleWindows_ = 0;
};

}  // namespace cfddem::mocks

int main(int argc, char** argv) {
  using namespace cfddem;
  log::setComponent("mock_fluid");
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
  mocks::MockFluid fluid;
  return protocol::runService(fluid, opts, &faults);
}
