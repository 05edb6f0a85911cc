#include "cfddem/dem/DemService.hpp"

#include <chrono>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Completeness.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/SchemaFile.hpp"
#include "cfddem/protocol/StateFile.hpp"

namespace cfddem::dem {

using protocol::ServiceError;
namespace schema = protocol::schema;

std::string DemService::implementation() const { return "cfddem dem_service 0.1"; }

void DemService::configure(const pb::Configure& request, pb::ConfigureDone& done) {
  protocol::requireComplete(request);
  try {
    system_ = std::make_unique<DemSystem>(request);
  } catch (const SetupError& e) {
    system_.reset();
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, std::string("dem setup: ") + e.what());
  }
  protocol::requireSubsteps(request);
  for (const auto& w : system_->setupWarnings()) done.add_warnings(w);
  done.add_notes("dem_service: contact law " + system_->law().describe());
}

void DemService::advance(const pb::Advance& a, pb::AdvanceDone& done) {
  // The window index, its sub-steps and the array lengths were checked by the runtime and
  // the decoder; the samples' values are checked here, once.
  const auto t0 = std::chrono::steady_clock::now();
  if (!system_) throw ServiceError(pb::ERROR_CODE_UNEXPECTED, "advance before configure");
  DemSystem& s = *system_;
  s.setFluid(protocol::readFluidSamples(a.samples(), s.volume()));
  s.resetDragAccumulators();
  const uint64_t generatedBefore = s.generated(), penetratedBefore = s.penetrated();
  s.run(s.configure().substeps());
  try {
    s.checkState();
  } catch (const PhysicsError& e) {
    throw ServiceError(pb::ERROR_CODE_PHYSICS, e.what());
  }
  const double window = s.configure().substeps() * s.dt();
  std::vector<Vec3> drag(s.size());
  for (size_t i = 0; i < drag.size(); ++i) drag[i] = s.meanDrag(i, window);
  protocol::packParticleStates(s.ids(), s.positions(), s.velocities(), drag, s.radius(), *done.mutable_particles());
  const protocol::ContactSummary contacts = s.contactSummary();  // once per window
  s.countCaptures(contacts.deposited);
  protocol::DemCounters d = s.diagnostics(contacts);
  d.inserted = d.generated - generatedBefore;
  d.removed = d.penetrated - penetratedBefore;
  auto* diag = done.mutable_diagnostics();
  protocol::addDemDiagnostics(d, s.configure().dem().overlap_warn(), overlapWarnings_, *diag);
  protocol::addScalar(*diag, schema::kComputeSeconds,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

std::vector<std::string> DemService::writeState(const std::string& dir, uint64_t nextWindow) {
  PartialFile partial(dir + "/dem.h5");  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    protocol::writeStateHeader(f, implementation(), nextWindow, system_->configure());
    f.setAttribute("/", "contact_law", system_->law().describe());
    system_->writeState(f);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  return {"dem.h5"};
}

uint64_t DemService::readState(const std::string& dir, const std::vector<std::string>&) {
  try {
    Hdf5File f(dir + "/dem.h5", Hdf5File::Mode::ReadOnly);
    // The checkpoint's own setup, through the same factory as a fresh configure.
    pb::ConfigureDone ignored;
    pb::Configure setup = protocol::readStateSetup(f, dir + "/dem.h5");
    // The thread count is the running configuration's, not the checkpoint's (how the run
    // uses this machine; a state continues bit for bit with any count, DemSystemState.cpp).
    // Without a configure first, the checkpoint's.
    if (system_ && system_->configure().has_dem() && setup.has_dem())
      setup.mutable_dem()->set_threads(system_->configure().dem().threads());
    configure(setup, ignored);
    system_->readState(f);
    return protocol::readStateWindow(f);
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  } catch (const SetupError& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
}

void DemService::writeSnapshot(const pb::Snapshot& req, pb::SnapshotDone& done) {
  const DemSystem& s = *system_;
  protocol::writeParticleSnapshot(s.ids(), s.positions(), s.velocities(), s.angularVelocities(), s.radius(),
                                  &s.impactSpeeds(), s.contacts(), s.statics(), s.generated(), s.penetrated(), req,
                                  done);
}

}  // namespace cfddem::dem
