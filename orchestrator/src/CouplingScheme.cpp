#include "CouplingScheme.hpp"

#include <chrono>
#include <stdexcept>

#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Messages.hpp"

namespace cfddem::orch {
namespace {

/// A window's request: its index and time (dt and sub-steps are the Configure's).
protocol::pb::Envelope advanceRequest(uint64_t window, double dt) {
  auto env = protocol::makeEnvelope(0);
  auto* a = env.mutable_advance();
  a->set_window(window);
  a->set_time(static_cast<double>(window) * dt);
  return env;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string windowLabel(uint64_t w) { return "advance of window " + std::to_string(w); }

}  // namespace

WindowResult SerialScheme::advance(uint64_t window, CouplingPeer& fluid, CouplingPeer& dem, ExchangeState& ex,
                                   WindowTiming& timing) {
  WindowResult r;
  auto demReq = advanceRequest(window, dt_);
  demReq.mutable_advance()->mutable_samples()->Swap(&ex.samplesForDem);
  auto t0 = std::chrono::steady_clock::now();
  auto demRep = dem.call(std::move(demReq), windowLabel(window));
  timing.demSeconds = since(t0);

  auto fluidReq = advanceRequest(window, dt_);
  fluidReq.mutable_advance()->mutable_particles()->Swap(demRep.mutable_advance_done()->mutable_particles());
  r.particles = static_cast<uint64_t>(fluidReq.advance().particles().id_size());
  t0 = std::chrono::steady_clock::now();
  auto fluidRep = fluid.call(std::move(fluidReq), windowLabel(window));
  timing.fluidSeconds = since(t0);

  ex.samplesForDem.Swap(fluidRep.mutable_advance_done()->mutable_samples());
  r.dem.Swap(demRep.mutable_advance_done()->mutable_diagnostics());
  r.fluid.Swap(fluidRep.mutable_advance_done()->mutable_diagnostics());
  return r;
}

WindowResult ParallelScheme::advance(uint64_t window, CouplingPeer& fluid, CouplingPeer& dem, ExchangeState& ex,
                                     WindowTiming& timing) {
  WindowResult r;
  auto demReq = advanceRequest(window, dt_);
  demReq.mutable_advance()->mutable_samples()->Swap(&ex.samplesForDem);
  auto fluidReq = advanceRequest(window, dt_);
  fluidReq.mutable_advance()->mutable_particles()->Swap(&ex.particlesForFluid);
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t demSeq = dem.send(std::move(demReq));
  const uint64_t fluidSeq = fluid.send(std::move(fluidReq));
  auto demRep = dem.await(demSeq, windowLabel(window));
  timing.demSeconds = since(t0);
  auto fluidRep = fluid.await(fluidSeq, windowLabel(window));
  timing.fluidSeconds = since(t0);
  ex.particlesForFluid.Swap(demRep.mutable_advance_done()->mutable_particles());
  r.particles = static_cast<uint64_t>(ex.particlesForFluid.id_size());
  ex.samplesForDem.Swap(fluidRep.mutable_advance_done()->mutable_samples());
  r.dem.Swap(demRep.mutable_advance_done()->mutable_diagnostics());
  r.fluid.Swap(fluidRep.mutable_advance_done()->mutable_diagnostics());
  return r;
}

std::unique_ptr<CouplingScheme> makeCouplingScheme(const std::string& name, double dt) {
  if (name == "serial") return std::make_unique<SerialScheme>(dt);
  if (name == "parallel") return std::make_unique<ParallelScheme>(dt);
  throw std::invalid_argument("coupling.scheme: unknown '" + name + "'; expected serial|parallel");
}

}  // namespace cfddem::orch
