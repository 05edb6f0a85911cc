#pragma once
// One coupling scheme, one class, one small interface (style.md lesson 1, after preCICE's
// CouplingScheme). A scheme moves the data of one window between the two services; the
// orchestrator owns time, checkpoints and recovery.
#include <memory>
#include <string>

#include "CouplingPeer.hpp"
#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::orch {

/// Data in flight between windows; part of the orchestrator's checkpoint state.
struct ExchangeState {
  pb::FluidSamples samplesForDem;        // fluid samples the DEM uses in the next window
  pb::ParticleStates particlesForFluid;  // parallel scheme: DEM states the fluid uses next
};

struct WindowResult {
  pb::Diagnostics fluid;
  pb::Diagnostics dem;
  uint64_t particles = 0;
};

struct WindowTiming {
  double demSeconds = 0;    // wall time waiting for the DEM reply
  double fluidSeconds = 0;  // wall time waiting for the fluid reply
};

class CouplingScheme {
 public:
  virtual ~CouplingScheme() = default;
  virtual std::string name() const = 0;
  /// Advances both services through window `window` ([t_k, t_k + dt_f)).
  virtual WindowResult advance(uint64_t window, CouplingPeer& fluid, CouplingPeer& dem, ExchangeState& exchange,
                               WindowTiming& timing) = 0;
};

/// Serial (Gauss-Seidel): DEM first with the fluid samples of the previous window, then the
/// fluid with the DEM states and drag of this window. Default: the fluid's semi-implicit
/// drag then uses particle velocities of the same window.
class SerialScheme final : public CouplingScheme {
 public:
  explicit SerialScheme(double dt) : dt_(dt) {}
  std::string name() const override { return "serial"; }
  WindowResult advance(uint64_t window, CouplingPeer& fluid, CouplingPeer& dem, ExchangeState& exchange,
                       WindowTiming& timing) override;

 private:
  double dt_;
};

/// Parallel (Jacobi): both advance at once on the previous window's data. Both processes
/// compute simultaneously (faster on two cores); the exchange lags by one window.
class ParallelScheme final : public CouplingScheme {
 public:
  explicit ParallelScheme(double dt) : dt_(dt) {}
  std::string name() const override { return "parallel"; }
  WindowResult advance(uint64_t window, CouplingPeer& fluid, CouplingPeer& dem, ExchangeState& exchange,
                       WindowTiming& timing) override;

 private:
  double dt_;
};

/// Factory keyed by the config value coupling.scheme.
std::unique_ptr<CouplingScheme> makeCouplingScheme(const std::string& name, double dt);

}  // namespace cfddem::orch
