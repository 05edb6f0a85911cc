#include "cfddem/protocol/DemExchange.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/PartialFile.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/models/SetupError.hpp"
#include "cfddem/protocol/Choices.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Deposited.hpp"
#include "cfddem/protocol/Messages.hpp"
#include "cfddem/protocol/ProtocolError.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

namespace cfddem::protocol {

using dem::SetupError;
using dem::Vec3;
namespace schema_dem = schema::dem_keys;

namespace {
Vec3 toVec(const pb::Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// Index of each id in `ids` (ids unique); -1 where absent.
std::vector<int64_t> indexById(const std::vector<uint64_t>& ids) {
  uint64_t maxId = 0;
  for (auto id : ids) maxId = std::max(maxId, id);
  std::vector<int64_t> index(ids.empty() ? 0 : maxId + 1, -1);
  for (size_t i = 0; i < ids.size(); ++i) index[ids[i]] = static_cast<int64_t>(i);
  return index;
}
}  // namespace

// ---------------------------------------------------------------- setup

void requireSubsteps(const pb::Configure& c) {
  if (c.substeps() == 0 || std::fabs(c.dt_fluid() - c.substeps() * c.dt_dem()) > 1e-9 * c.dt_fluid())
    throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                       strformat("dt_fluid %s is not substeps %u x dt_dem %s", formatDouble(c.dt_fluid()).c_str(),
                                 c.substeps(), formatDouble(c.dt_dem()).c_str()));
}

DemGeometry readDemGeometry(const pb::DemSetup& d) {
  DemGeometry g;
  if (d.domain().particle_boundary_size() != 6) throw SetupError("domain.particle_boundary: expected 6 faces");
  g.box.lo = toVec(d.domain().lo());
  g.box.hi = toVec(d.domain().hi());
  for (int a = 0; a < 3; ++a)
    if (!(g.box.hi[a] > g.box.lo[a])) throw SetupError("domain: hi must exceed lo on every axis");
  for (int f = 0; f < 6; ++f) {
    const int k = d.domain().particle_boundary(f);
    g.faces.kind[f] = k == pb::BOUNDARY_KIND_PERIODIC ? dem::FaceKind::Periodic
                      : k == pb::BOUNDARY_KIND_OUTLET ? dem::FaceKind::Outlet
                                                      : dem::FaceKind::Reflecting;
  }
  for (int a = 0; a < 3; ++a) {
    const bool p0 = g.faces.kind[2 * a] == dem::FaceKind::Periodic, p1 = g.faces.kind[2 * a + 1] == dem::FaceKind::Periodic;
    if (p0 != p1) throw SetupError(strformat("domain.particle_boundary: axis %c is periodic on one face only", "xyz"[a]));
    g.box.periodic[a] = p0;
  }
  const auto& ob = d.obstacles();
  for (int k = 0; k < ob.radius_size(); ++k) {
    if (!(ob.radius(k) > 0)) throw SetupError(strformat("obstacles.radius[%d]: expected > 0", k));
    dem::StaticPartner s;
    s.centre = {ob.centre(3 * k), ob.centre(3 * k + 1), ob.centre(3 * k + 2)};
    s.radius = ob.radius(k);
    g.statics.push_back(s);
  }
  g.grains = g.statics.size();
  for (double z : d.wall_planes_z()) {
    dem::StaticPartner s;
    s.plane = true;
    s.z0 = z;
    g.statics.push_back(s);
  }
  return g;
}

dem::InsertionSetup readInsertion(const pb::Insertion& in) {
  dem::InsertionSetup s;
  s.planeZ = in.plane_z();
  s.rate = in.rate();
  s.total = in.total();
  s.startTime = in.start_time();
  s.endTime = in.end_time();
  s.velocity = toVec(in.velocity());
  s.minGap = in.min_gap();
  s.maxAttempts = in.max_attempts();
  s.margin = in.margin();
  return s;
}

dem::DragIntegration readDragIntegration(const pb::DemSetup& d) {
  switch (d.drag_integration()) {
    case pb::DRAG_INTEGRATION_IMPLICIT: return dem::DragIntegration::Implicit;
    case pb::DRAG_INTEGRATION_EXPONENTIAL: return dem::DragIntegration::Exponential;
    default: break;
  }
  throw SetupError(strformat("dem.drag_integration: unspecified or unknown value %d; expected %s",
                             static_cast<int>(d.drag_integration()),
                             join(choiceSpellings<pb::DragIntegration>(), "|").c_str()));
}

// ---------------------------------------------------------------- per window

std::vector<std::pair<uint64_t, dem::FluidAction>> readFluidSamples(const pb::FluidSamples& s, double particleVolume) {
  // The array lengths were checked by the decoder (Codec.cpp).
  std::vector<std::pair<uint64_t, dem::FluidAction>> out;
  out.reserve(static_cast<size_t>(s.id_size()));
  const bool withStress = s.stress_divergence_size() != 0;
  for (int k = 0; k < s.id_size(); ++k) {
    const uint64_t id = s.id(k);
    const double b = s.drag_coefficient(k);
    const double eps = s.void_fraction(k);
    const Vec3 u{s.velocity(3 * k), s.velocity(3 * k + 1), s.velocity(3 * k + 2)};
    const Vec3 g{s.pressure_gradient(3 * k), s.pressure_gradient(3 * k + 1), s.pressure_gradient(3 * k + 2)};
    const Vec3 tau = withStress ? Vec3{s.stress_divergence(3 * k), s.stress_divergence(3 * k + 1),
                                       s.stress_divergence(3 * k + 2)}
                                : Vec3{};
    if (!(b >= 0) || !std::isfinite(b) || !isFinite(u) || !isFinite(g) || !isFinite(tau) ||
        !(eps > 0 && eps <= 1.0 + 1e-12))
      throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                         strformat("fluid sample for particle %llu is not usable (drag coefficient %s, void "
                                   "fraction %s, finite velocity %d, finite pressure gradient %d, finite "
                                   "stress divergence %d)",
                                   static_cast<unsigned long long>(id), formatDouble(b).c_str(),
                                   formatDouble(eps).c_str(), isFinite(u), isFinite(g), isFinite(tau)));
    out.emplace_back(id, dem::FluidAction{b, u, dem::modelAForce(particleVolume, g, tau)});
  }
  return out;
}

void packParticleStates(const std::vector<uint64_t>& ids, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                        const std::vector<Vec3>& meanDrag, double radius, pb::ParticleStates& out) {
  const int n = static_cast<int>(ids.size());
  out.mutable_id()->Reserve(n);
  out.mutable_position()->Reserve(3 * n);
  out.mutable_velocity()->Reserve(3 * n);
  out.mutable_mean_drag()->Reserve(3 * n);
  out.mutable_radius()->Reserve(n);
  for (size_t i = 0; i < ids.size(); ++i) {
    out.add_id(ids[i]);
    out.add_radius(radius);
    for (int c = 0; c < 3; ++c) {
      out.add_position(x[i][c]);
      out.add_velocity(v[i][c]);
      out.add_mean_drag(meanDrag[i][c]);
    }
  }
}

ContactSummary summarizeContacts(const std::vector<uint64_t>& ids, const std::vector<ContactRecord>& contacts,
                                 const std::vector<dem::StaticPartner>& statics, double diameter) {
  ContactSummary out;
  const std::vector<int64_t> index = indexById(ids);
  std::vector<std::pair<uint32_t, uint32_t>> pp;
  std::vector<uint32_t> onGrain;
  for (const auto& c : contacts) {
    const auto i = static_cast<uint32_t>(index[c.idI]);
    if (c.partner < 0) {
      ++out.particleParticle;
      pp.emplace_back(i, static_cast<uint32_t>(index[c.idJ]));
    } else if (statics[static_cast<size_t>(c.partner)].plane) {
      ++out.particleWall;
    } else {
      ++out.particleGrain;
      onGrain.push_back(i);
    }
    out.maxOverlapRatio = std::max(out.maxOverlapRatio, c.overlap / diameter);
  }
  out.deposited = schema::depositedFlags(ids.size(), pp, onGrain);
  for (char f : out.deposited) out.depositedCount += f ? 1 : 0;
  return out;
}

void addDemDiagnostics(const DemCounters& c, double overlapWarn, uint64_t& overlapWarnings, pb::Diagnostics& out) {
  addScalar(out, schema_dem::kGenerated, static_cast<double>(c.generated));
  addScalar(out, schema_dem::kInDomain, static_cast<double>(c.inDomain));
  addScalar(out, schema_dem::kPenetrated, static_cast<double>(c.penetrated));
  addScalar(out, schema_dem::kDeposited, static_cast<double>(c.deposited));
  addScalar(out, schema_dem::kContactsPP, static_cast<double>(c.contactsPP));
  addScalar(out, schema_dem::kContactsPG, static_cast<double>(c.contactsPG));
  addScalar(out, schema_dem::kContactsPW, static_cast<double>(c.contactsPW));
  addScalar(out, schema_dem::kMaxOverlapRatio, c.maxOverlapRatio);
  addScalar(out, schema_dem::kKineticEnergy, c.kineticEnergy);
  addScalar(out, schema_dem::kRotationalEnergy, c.rotationalEnergy);
  addScalar(out, schema_dem::kInsertionDeferred, static_cast<double>(c.insertionDeferred));
  addScalar(out, schema_dem::kNeighborBuilds, static_cast<double>(c.neighborBuilds));
  addScalar(out, schema_dem::kInserted, static_cast<double>(c.inserted));
  addScalar(out, schema_dem::kRemoved, static_cast<double>(c.removed));
  if (c.reportsCaptures) {
    addScalar(out, schema_dem::kCapturedByGrain, static_cast<double>(c.capturedByGrain));
    addScalar(out, schema_dem::kCapturedByParticle, static_cast<double>(c.capturedByParticle));
  }
  const double r = c.radius;
  addScalar(out, schema_dem::kParticleVolume,
            static_cast<double>(c.inDomain) * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r);
  if (c.maxOverlapRatio > overlapWarn && overlapWarnings++ % 1000 == 0)
    out.add_warnings(strformat("largest overlap is %.3g of the diameter (bound %.3g)", c.maxOverlapRatio, overlapWarn));
}

// ---------------------------------------------------------------- snapshot

void writeParticleSnapshot(const std::vector<uint64_t>& ids, const std::vector<Vec3>& xs, const std::vector<Vec3>& vs,
                           const std::vector<Vec3>& ws, double radius, const std::vector<double>* impactSpeed,
                           const std::vector<ContactRecord>& contacts, const std::vector<dem::StaticPartner>& statics,
                           uint64_t generated, uint64_t penetrated, const pb::Snapshot& req, pb::SnapshotDone& done) {
  const std::string file = req.stem() + ".h5";
  const size_t n = ids.size();
  std::vector<double> x, v, w;
  x.reserve(3 * n);
  v.reserve(3 * n);
  w.reserve(3 * n);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      x.push_back(xs[i][c]);
      v.push_back(vs[i][c]);
      w.push_back(ws[i][c]);
    }
  const std::vector<int64_t> index = indexById(ids);
  std::vector<int32_t> coord(n, 0), grainContacts(n, 0), deposited(n, 0);
  std::vector<uint64_t> ci, cj;
  std::vector<int64_t> cpartner;
  std::vector<double> coverlap;
  for (const auto& c : contacts) {
    ci.push_back(c.idI);
    cj.push_back(c.idJ);
    cpartner.push_back(c.partner);
    coverlap.push_back(c.overlap);
    const auto a = static_cast<size_t>(index[c.idI]);
    if (c.partner < 0) {
      ++coord[a];
      ++coord[static_cast<size_t>(index[c.idJ])];
    } else {
      ++grainContacts[a];
    }
  }
  const ContactSummary summary = summarizeContacts(ids, contacts, statics, 2.0 * radius);
  for (size_t i = 0; i < n; ++i) deposited[i] = summary.deposited[i];
  std::vector<double> radii(n, radius);
  std::vector<double> gc, gr;
  std::vector<int32_t> gplane;
  for (const auto& st : statics) {
    gc.insert(gc.end(), {st.centre.x, st.centre.y, st.plane ? st.z0 : st.centre.z});
    gr.push_back(st.radius);
    gplane.push_back(st.plane ? 1 : 0);
  }
  namespace P = schema::particles;
  using schema::writeDataset;
  schema::Extents ext;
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
    writeDataset(f, P::kId, ids, ext, done, file);
    writeDataset(f, P::kRadius, radii, ext, done, file);
    writeDataset(f, P::kCoordination, coord, ext, done, file);
    writeDataset(f, P::kGrainContacts, grainContacts, ext, done, file);
    writeDataset(f, P::kDeposited, deposited, ext, done, file);
    writeDataset(f, P::kImpactSpeed,
                 impactSpeed ? *impactSpeed : std::vector<double>(n, std::numeric_limits<double>::quiet_NaN()), ext,
                 done, file);
    writeDataset(f, P::kContactI, ci, ext, done, file);
    writeDataset(f, P::kContactJ, cj, ext, done, file);
    writeDataset(f, P::kContactStatic, cpartner, ext, done, file);
    writeDataset(f, P::kContactOverlap, coverlap, ext, done, file);
    writeDataset(f, P::kStaticCentre, gc, ext, done, file);
    writeDataset(f, P::kStaticRadius, gr, ext, done, file);
    writeDataset(f, P::kStaticPlane, gplane, ext, done, file);
    writeDataset(f, P::kCounters,
                 std::vector<double>{static_cast<double>(generated), static_cast<double>(penetrated),
                                     static_cast<double>(n), static_cast<double>(summary.depositedCount)},
                 ext, done, file);
    f.close();
  } catch (const Hdf5Error& e) {
    throw ServiceError(pb::ERROR_CODE_STATE_IO, e.what());
  }
  partial.keep();
  done.add_files(file);
  done.set_topology(P::kTopology);
}

}  // namespace cfddem::protocol
