#pragma once
// fluid_service's protocol handler over FluidSolver (one step of dt_fluid per window).
#include <memory>

#include "cfddem/fluid/FluidSolver.hpp"
#include "cfddem/protocol/ServiceRuntime.hpp"

namespace cfddem::fluid {
namespace pb = protocol::pb;

/// Builds the solver's grid, grains and parameters from a FluidSetup; throws
/// std::invalid_argument naming the field on bad input.
void buildFromSetup(const pb::Configure& c, Grid& grid, std::vector<Sphere>& grains, FluidParams& params);
/// The solver parameters alone (physics, solver, kernel, drag) from a FluidSetup; throws
/// std::invalid_argument naming the field on bad input.
void readFluidParams(const pb::FluidSetup& f, FluidParams& params);

class FluidService final : public protocol::ServiceHandler {
 public:
  pb::ServiceKind kind() const override { return pb::SERVICE_KIND_FLUID; }
  std::string implementation() const override { return "cfddem fluid_service 0.1"; }
  std::vector<std::string> capabilities() const override { return {"checkpoint", "snapshot"}; }
  void configure(const pb::Configure& request, pb::ConfigureDone& done) override;
  void advance(const pb::Advance& request, pb::AdvanceDone& done) override;
  std::vector<std::string> writeState(const std::string& directory, uint64_t nextWindow) override;
  uint64_t readState(const std::string& directory, const std::vector<std::string>& files) override;
  void writeSnapshot(const pb::Snapshot& request, pb::SnapshotDone& done) override;

  FluidSolver* solver() { return solver_.get(); }
  /// fluid.coupling_mode one_way_frozen: the field was spun up at configure and is frozen.
  bool frozen() const { return frozen_; }
  /// The spin-up of the one-way frozen mode (zero with two_way).
  const SpinUpStats& spinUp() const { return spin_; }

 private:
  pb::Configure cfg_;
  std::unique_ptr<FluidSolver> solver_;
  void setUp(const pb::Configure& request, pb::ConfigureDone& done, bool spinUp);
  uint64_t window_ = 0;  // next window expected
  bool frozen_ = false;
  SpinUpStats spin_;
  double impulse_[3] = {0, 0, 0};  // cumulative momentum given to the fluid by particles (N s)
  double particleVolume_ = 0;      // the solver's particleVolume() after the last window (m^3)
};

}  // namespace cfddem::fluid
