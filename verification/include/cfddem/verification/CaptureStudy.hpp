#pragma once
// Drivers of the capture checks, shared by tests/physics/test_capture_physics.cpp (reduced,
// label physics) and bench/capture_bench.cpp (the tables): the case
// verification/cases/capture.yaml with overrides, its frozen clean-bed flow spun up through
// the real fluid service path (FluidService, one_way_frozen), the streamline capture of that
// flow (StreamlineCapture.hpp) and the capture of coupled DEM particles
// that feel the flow through the fluid's own samples (FluidSolver::sample, kernel or
// interpolate) with the DEM's drag integration.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "CaseOverrides.hpp"
#include "cfddem/fluid/FluidService.hpp"
#include "RunConfig.hpp"
#include "cfddem/verification/StreamlineCapture.hpp"

namespace cfddem::capture {

namespace pb = ::cfddem::v1;
using orch::Overrides;

/// The capture case (verification/cases/capture.yaml, or another) with overrides, loaded
/// through the config factory; `workFile` is where the merged case is written.
orch::RunConfig loadCase(const std::string& caseFile, const Overrides& overrides, const std::string& workFile);

/// The spun-up one-way frozen clean-bed flow of a case.
class FrozenFlow {
 public:
  explicit FrozenFlow(const orch::RunConfig& rc);
  fluid::FluidSolver& solver() { return *svc_.solver(); }
  const fluid::SpinUpStats& spinUp() const { return svc_.spinUp(); }
  const orch::RunConfig& config() const { return rc_; }
  std::vector<fluid::Sphere> grains() { return svc_.solver()->grains().spheres(); }
  double outletZ() { return svc_.solver()->grid().ax[2].node.back(); }
  /// Cross-section area normal to the flow (m^2).
  double crossSection() { return svc_.solver()->grid().ax[0].length() * svc_.solver()->grid().ax[1].length(); }

 private:
  orch::RunConfig rc_;
  fluid::FluidService svc_;
};

/// Start grid: nPerSide x nPerSide starts over the square of half-width `halfWidth` centred
/// on the grain's axis, spacing 2 halfWidth / nPerSide; the fraction of the whole
/// cross-section is captured starts * spacing^2 / cross-section area (starts outside the
/// square are taken as not captured: ringCaptured counts captures on the square's outer
/// ring of starts, which must be zero for that to hold).
struct StartSquare {
  double z = 4e-6, halfWidth = 4e-6;
  int nPerSide = 40;
  fluid::StartPlane plane(double cx, double cy) const;
};

struct Capture {
  size_t starts = 0, captured = 0, unfinished = 0, ringCaptured = 0;
  size_t particleContacts = 0;  // coupled only: particles that touched another particle
  double fraction = 0;          // of all particles entering the whole cross-section
  double seconds = 0;
};

Capture streamlines(FrozenFlow& flow, const StartSquare& sq, double particleRadius, double stepFraction = 0.02);
/// Coupled DEM particles (demConfigure: the DEM part of a capture case) started at the same points,
/// at rest relative to the flow; batches of starts at least 3 d_p apart enter one after
/// the other, 8 d_p apart along the flow, so that they seldom meet (counted); a particle is captured at its first contact with the
/// grain (centre distance < R_g + r_p after a DEM step) and then taken out, as is one past
/// the grain; maxTime: the time the last batch is given (the rest count as unfinished).
/// forces: the model-A forces beside the drag (docs/physics.md §2): none (grad p set to 0, to
/// separate the forces' share of a difference from the streamlines), -V_p grad p only, or
/// -V_p grad p + V_p div tau (the default fluid.particle_forces).
enum class FluidForces { DragOnly, Pressure, PressureAndViscous };
Capture coupled(FrozenFlow& flow, const pb::Configure& demConfigure, const StartSquare& sq, double maxTime = 2e-4,
                FluidForces forces = FluidForces::PressureAndViscous);

}  // namespace cfddem::capture
