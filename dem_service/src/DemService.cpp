#include "DemService.hpp"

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
  if (request.substeps() == 0 ||
      std::fabs(request.dt_fluid() - request.substeps() * request.dt_dem()) > 1e-9 * request.dt_fluid())
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                       strformat("dt_fluid %s is not substeps %u x dt_dem %s", formatDouble(request.dt_fluid()).c_str(),
                                 request.substeps(), formatDouble(request.dt_dem()).c_str()));
  for (const auto& w : system_->setupWarnings()) done.add_warnings(w);
  done.add_notes("dem_service: contact law " + system_->law().describe());
}

void DemService::advance(const pb::Advance& a, pb::AdvanceDone& done) {
  const auto t0 = std::chrono::steady_clock::now();
  DemSystem& s = *system_;
  if (a.substeps() != s.configure().substeps())
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                       strformat("advance with %u sub-steps, configured with %u", a.substeps(), s.configure().substeps()));
  try {
    s.setFluidSamples(a.samples());
  } catch (const std::invalid_argument& e) {
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT, e.what());
  }
  s.resetDragAccumulators();
  const uint64_t expected = a.window() * a.substeps();
  if (s.stepCount() != expected)
    throw ServiceError(pb::ERROR_CODE_OUT_OF_ORDER, strformat("window %llu starts at step %llu, the DEM is at step %llu",
                                                              static_cast<unsigned long long>(a.window()),
                                                              static_cast<unsigned long long>(expected),
                                                              static_cast<unsigned long long>(s.stepCount())));
  const uint64_t generatedBefore = s.generated(), penetratedBefore = s.penetrated();
  s.run(a.substeps());
  try {
    s.checkState();
  } catch (const PhysicsError& e) {
    throw ServiceError(pb::ERROR_CODE_PHYSICS, e.what());
  }
  const double window = a.substeps() * s.dt();
  auto* ps = done.mutable_particles();
  const size_t n = s.size();
  ps->mutable_id()->Reserve(static_cast<int>(n));
  ps->mutable_position()->Reserve(static_cast<int>(3 * n));
  ps->mutable_velocity()->Reserve(static_cast<int>(3 * n));
  ps->mutable_mean_drag()->Reserve(static_cast<int>(3 * n));
  ps->mutable_radius()->Reserve(static_cast<int>(n));
  for (size_t i = 0; i < n; ++i) {
    ps->add_id(s.ids()[i]);
    ps->add_radius(s.radius());
    const Vec3& x = s.positions()[i];
    const Vec3& v = s.velocities()[i];
    const Vec3 d = s.meanDrag(i, window);
    for (int c = 0; c < 3; ++c) {
      ps->add_position(x[c]);
      ps->add_velocity(v[c]);
      ps->add_mean_drag(d[c]);
    }
  }
  const std::vector<char> deposit = s.depositedFlags();  // once per window (issue 11)
  s.countCaptures(deposit);
  const DemDiagnostics d = s.diagnostics(deposit);
  auto* diag = done.mutable_diagnostics();
  protocol::addScalar(*diag, schema::dem_keys::kGenerated, static_cast<double>(d.generated));
  protocol::addScalar(*diag, schema::dem_keys::kInDomain, static_cast<double>(d.inDomain));
  protocol::addScalar(*diag, schema::dem_keys::kPenetrated, static_cast<double>(d.penetrated));
  protocol::addScalar(*diag, schema::dem_keys::kDeposited, static_cast<double>(d.deposited));
  protocol::addScalar(*diag, schema::dem_keys::kContactsPP, static_cast<double>(d.contactsPP));
  protocol::addScalar(*diag, schema::dem_keys::kContactsPG, static_cast<double>(d.contactsPG));
  protocol::addScalar(*diag, schema::dem_keys::kContactsPW, static_cast<double>(d.contactsPW));
  protocol::addScalar(*diag, schema::dem_keys::kMaxOverlapRatio, d.maxOverlapRatio);
  protocol::addScalar(*diag, schema::dem_keys::kKineticEnergy, d.kineticEnergy);
  protocol::addScalar(*diag, schema::dem_keys::kRotationalEnergy, d.rotationalEnergy);
  protocol::addScalar(*diag, schema::dem_keys::kInsertionDeferred, static_cast<double>(d.insertionDeferred));
  protocol::addScalar(*diag, schema::dem_keys::kNeighborBuilds, static_cast<double>(d.neighborBuilds));
  protocol::addScalar(*diag, schema::dem_keys::kInserted, static_cast<double>(d.generated - generatedBefore));
  protocol::addScalar(*diag, schema::dem_keys::kRemoved, static_cast<double>(d.penetrated - penetratedBefore));
  protocol::addScalar(*diag, schema::dem_keys::kCapturedByGrain, static_cast<double>(d.capturedByGrain));
  protocol::addScalar(*diag, schema::dem_keys::kCapturedByParticle, static_cast<double>(d.capturedByParticle));
  const double r = s.radius();
  protocol::addScalar(*diag, schema::dem_keys::kParticleVolume,
                      static_cast<double>(d.inDomain) * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r);
  const double bound = s.configure().dem().overlap_warn();
  if (d.maxOverlapRatio > bound && overlapWarnings_++ % 1000 == 0)
    diag->add_warnings(strformat("largest overlap is %.3g of the diameter (bound %.3g)", d.maxOverlapRatio, bound));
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
  const std::string file = req.stem() + ".h5";
  const size_t n = s.size();
  std::vector<double> x, v, w;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      x.push_back(s.positions()[i][c]);
      v.push_back(s.velocities()[i][c]);
      w.push_back(s.angularVelocities()[i][c]);
    }
  const auto contacts = s.contacts();
  const auto dep = s.depositedFlags();
  std::vector<int32_t> coord(n, 0), grainContacts(n, 0), deposited(n, 0);
  std::vector<uint64_t> ci, cj;
  std::vector<int64_t> cpartner;
  std::vector<double> coverlap;
  {
    std::vector<int64_t> index;
    uint64_t maxId = 0;
    for (auto id : s.ids()) maxId = std::max(maxId, id);
    index.assign(maxId + 1, -1);
    for (size_t i = 0; i < n; ++i) index[s.ids()[i]] = static_cast<int64_t>(i);
    for (const auto& c : contacts) {
      ci.push_back(c.idI);
      cj.push_back(c.idJ);
      cpartner.push_back(c.partner);
      coverlap.push_back(c.overlap);
      const auto a = index[c.idI];
      if (c.partner < 0) {
        ++coord[static_cast<size_t>(a)];
        ++coord[static_cast<size_t>(index[c.idJ])];
      } else {
        ++grainContacts[static_cast<size_t>(a)];
      }
    }
  }
  for (size_t i = 0; i < n; ++i) deposited[i] = dep[i];
  std::vector<double> radius(n, s.radius());
  std::vector<double> gc, gr;
  std::vector<int32_t> gplane;
  for (const auto& st : s.statics()) {
    gc.insert(gc.end(), {st.centre.x, st.centre.y, st.plane ? st.z0 : st.centre.z});
    gr.push_back(st.radius);
    gplane.push_back(st.plane ? 1 : 0);
  }
  namespace P = protocol::schema::particles;
  using protocol::schema::writeDataset;
  protocol::schema::Extents ext;
  ext.particles = n;
  ext.contacts = ci.size();
  ext.statics = gr.size();
  PartialFile partial(req.directory() + "/" + file);  // removed unless written whole
  try {
    Hdf5File f(partial.path(), Hdf5File::Mode::Create);
    f.setAttribute("/", "time", req.time());
    f.setAttribute("/", "window", static_cast<int64_t>(req.window()));
    writeDataset(f, P::kPosition, x, ext, done, file);
    writeDataset(f, P::kVelocity, v, ext, done, file);
    writeDataset(f, P::kAngularVelocity, w, ext, done, file);
    writeDataset(f, P::kId, s.ids(), ext, done, file);
    writeDataset(f, P::kRadius, radius, ext, done, file);
    writeDataset(f, P::kCoordination, coord, ext, done, file);
    writeDataset(f, P::kGrainContacts, grainContacts, ext, done, file);
    writeDataset(f, P::kDeposited, deposited, ext, done, file);
    writeDataset(f, P::kContactI, ci, ext, done, file);
    writeDataset(f, P::kContactJ, cj, ext, done, file);
    writeDataset(f, P::kContactStatic, cpartner, ext, done, file);
    writeDataset(f, P::kContactOverlap, coverlap, ext, done, file);
    writeDataset(f, P::kStaticCentre, gc, ext, done, file);
    writeDataset(f, P::kStaticRadius, gr, ext, done, file);
    writeDataset(f, P::kStaticPlane, gplane, ext, done, file);
    const auto d = s.diagnostics();
    writeDataset(f, P::kCounters,
                 std::vector<double>{static_cast<double>(d.generated), static_cast<double>(d.penetrated),
                                     static_cast<double>(d.inDomain), static_cast<double>(d.deposited)},
                 ext, done, file);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  done.add_files(file);
  done.set_topology(P::kTopology);
}

}  // namespace cfddem::dem
