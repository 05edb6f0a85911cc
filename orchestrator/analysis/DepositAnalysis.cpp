#include "DepositAnalysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Dense>

#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Deposited.hpp"
#include "cfddem/protocol/SchemaFile.hpp"

namespace cfddem::orch {

namespace {
constexpr double kQ0 = 2.02, kM = 87.38, kN = 25.81;  // docs/case.md, eq. 17 constants
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// The study's eq. 17 (docs/case.md): eps = 1 - [(Q/Q0 - 1) / (m - n)]^(1/4).
double porosityEq17(double q) {
  const double x = (q / kQ0 - 1.0) / (kM - kN);
  return x >= 0 && x <= 1 ? 1.0 - std::pow(x, 0.25) : kNaN;
}

// Inverse of Yang, Zou & Yu (2000), Q = Q0 (1 + m (1-eps)^4) / (1 + n (1-eps)^4).
double porosityYang(double q) {
  const double r = q / kQ0;
  const double den = kM - kN * r;
  if (r < 1.0 || den <= 0) return kNaN;
  const double x = (r - 1.0) / den;
  return x <= 1 ? 1.0 - std::pow(x, 0.25) : kNaN;
}

namespace {
/// The morphology measures of DepositStats (DepositAnalysis.hpp) for the deposited particles.
template <class Counts>
void morphology(const Packing& p, DepositStats& s, Counts&& counts) {
  const size_t n = p.radius.size();
  s.heightMean = s.heightP95 = s.upstreamShare = s.depthMean = s.fabricAnisotropy = s.fabricAxisZ = kNaN;
  s.depthMax = 0;
  if (s.deposited == 0) return;
  // Height above, and side of, the nearest grain.
  std::vector<double> heights;
  size_t upstream = 0;
  if (!p.grainRadius.empty()) {
    for (size_t i = 0; i < n; ++i) {
      if (!s.isDeposited[i]) continue;
      const Eigen::Vector3d x(p.position[i][0], p.position[i][1], p.position[i][2]);
      double best = std::numeric_limits<double>::infinity();
      size_t g = 0;
      for (size_t k = 0; k < p.grainRadius.size(); ++k) {
        const Eigen::Vector3d c(p.grainCentre[k][0], p.grainCentre[k][1], p.grainCentre[k][2]);
        const double h = (x - c).norm() - p.grainRadius[k];
        if (h < best) {
          best = h;
          g = k;
        }
      }
      heights.push_back(best);
      if (x.z() < p.grainCentre[g][2]) ++upstream;
    }
    std::sort(heights.begin(), heights.end());
    double sum = 0;
    for (double h : heights) sum += h;
    s.heightMean = sum / static_cast<double>(heights.size());
    // The 95th percentile, linear between order statistics (rank 0.95 (N - 1)).
    const double rank = 0.95 * static_cast<double>(heights.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(rank));
    const size_t hi = std::min(lo + 1, heights.size() - 1);
    s.heightP95 = heights[lo] + (rank - static_cast<double>(lo)) * (heights[hi] - heights[lo]);
    s.upstreamShare = static_cast<double>(upstream) / static_cast<double>(s.deposited);
  }
  // Contact generations from the grain, breadth-first over the live contacts.
  std::vector<int> depth(n, 0);
  std::vector<std::vector<uint32_t>> adj(n);
  for (const auto& [a, b] : p.ppContacts) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  std::vector<uint32_t> queue;
  for (const auto& [a, g] : p.pgContacts)
    if (depth[a] == 0) {
      depth[a] = 1;
      queue.push_back(a);
    }
  for (size_t q = 0; q < queue.size(); ++q)
    for (uint32_t b : adj[queue[q]])
      if (depth[b] == 0) {
        depth[b] = depth[queue[q]] + 1;
        queue.push_back(b);
      }
  double depthSum = 0;
  for (size_t i = 0; i < n; ++i)
    if (s.isDeposited[i]) {
      depthSum += depth[i];
      s.depthMax = std::max(s.depthMax, depth[i]);
    }
  s.depthMean = depthSum / static_cast<double>(s.deposited);
  // Fabric tensor of the counted particle-particle contact normals (Eigen's symmetric eigensolver).
  Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
  size_t normals = 0;
  for (size_t c = 0; c < p.ppContacts.size(); ++c) {
    const auto& [a, b] = p.ppContacts[c];
    if (!s.isDeposited[a] || !counts(p.ppOverlap, c)) continue;
    Eigen::Vector3d d(p.position[b][0] - p.position[a][0], p.position[b][1] - p.position[a][1],
                      p.position[b][2] - p.position[a][2]);
    const double len = d.norm();
    if (!(len > 0)) continue;
    d /= len;
    fabric += d * d.transpose();
    ++normals;
  }
  if (normals > 0) {
    fabric /= static_cast<double>(normals);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fabric);
    const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
    s.fabricAnisotropy = lambda(2) - lambda(0);
    s.fabricAxisZ = std::fabs(eig.eigenvectors().col(2).z());
  }
}
}  // namespace

const char* contactDefinitionName(ContactDefinition d) {
  return d == ContactDefinition::Touching ? "touching" : "interacting";
}

const char* contactDefinitionText(ContactDefinition d) {
  return d == ContactDefinition::Touching
             ? "touching: a live contact counts when its normal overlap is >= 0 (the spheres touch or overlap); "
               "pairs interacting across a gap are not counted"
             : "interacting: every live contact counts (any pair with a live contact force, including pairs "
               "attracting across a gap, negative overlap, as with EDEM's JKR within delta_c)";
}

DepositStats analyseDeposit(const Packing& p, const DepositOptions& o) {
  DepositStats s;
  const size_t n = p.radius.size();
  s.particles = n;
  s.isDeposited.assign(n, 0);
  s.coordinationPP.assign(n, 0);
  s.coordinationAll.assign(n, 0);
  if (!p.ppOverlap.empty() && p.ppOverlap.size() != p.ppContacts.size())
    throw std::invalid_argument("deposit analysis: ppOverlap must be empty or hold one overlap per ppContacts entry");
  if (!p.pgOverlap.empty() && p.pgOverlap.size() != p.pgContacts.size())
    throw std::invalid_argument("deposit analysis: pgOverlap must be empty or hold one overlap per pgContacts entry");
  // Whether contact c counts (DepositOptions::contacts); deposited uses every live contact.
  const bool touchingOnly = o.contacts == ContactDefinition::Touching;
  auto counts = [touchingOnly](const std::vector<double>& overlap, size_t c) {
    return !touchingOnly || overlap.empty() || overlap[c] >= 0.0;
  };
  for (size_t c = 0; c < p.ppContacts.size(); ++c) {
    const auto& [a, b] = p.ppContacts[c];
    if (a >= n || b >= n) throw std::invalid_argument("deposit analysis: contact names a particle index out of range");
    if (!counts(p.ppOverlap, c)) continue;
    ++s.coordinationPP[a];
    ++s.coordinationPP[b];
  }
  std::vector<uint32_t> onGrain;
  onGrain.reserve(p.pgContacts.size());
  for (size_t c = 0; c < p.pgContacts.size(); ++c) {
    const uint32_t a = p.pgContacts[c].first;
    if (a >= n) throw std::invalid_argument("deposit analysis: grain contact names a particle index out of range");
    onGrain.push_back(a);
    if (!counts(p.pgOverlap, c)) continue;
    ++s.coordinationAll[a];
    ++s.contactsPG;
  }
  for (size_t i = 0; i < n; ++i) s.coordinationAll[i] += s.coordinationPP[i];
  // Deposited: the schema's one definition (connected to a grain contact through
  // particle-particle contacts), the same function the DEM's counter uses.
  const std::vector<char> flags = protocol::schema::depositedFlags(n, p.ppContacts, onGrain);
  s.isDeposited.assign(flags.begin(), flags.end());
  double sumPP = 0, sumAll = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!s.isDeposited[i]) continue;
    ++s.deposited;
    sumPP += s.coordinationPP[i];
    sumAll += s.coordinationAll[i];
    auto bump = [](std::vector<size_t>& h, int k) {
      if (h.size() <= static_cast<size_t>(k)) h.resize(static_cast<size_t>(k) + 1, 0);
      ++h[static_cast<size_t>(k)];
    };
    bump(s.histogramAll, s.coordinationAll[i]);
    bump(s.histogramPP, s.coordinationPP[i]);
  }
  for (size_t c = 0; c < p.ppContacts.size(); ++c)
    if (s.isDeposited[p.ppContacts[c].first] && counts(p.ppOverlap, c)) ++s.contactsPP;  // both ends are deposited when one is
  const double nd = static_cast<double>(s.deposited);
  s.meanCoordinationPP = s.deposited ? sumPP / nd : 0.0;
  s.meanCoordinationAll = s.deposited ? sumAll / nd : 0.0;
  const size_t allContacts = s.contactsPP + s.contactsPG;
  s.pmContactShare = allContacts ? static_cast<double>(s.contactsPG) / static_cast<double>(allContacts) : 0.0;
  s.porosityEq17 = s.deposited ? porosityEq17(s.meanCoordinationAll) : kNaN;
  s.porosityYang = s.deposited ? porosityYang(s.meanCoordinationAll) : kNaN;
  s.porosityEq17PP = s.deposited ? porosityEq17(s.meanCoordinationPP) : kNaN;
  s.porosityYangPP = s.deposited ? porosityYang(s.meanCoordinationPP) : kNaN;

  morphology(p, s, counts);

  // Geometric porosity on voxels: region = union of cubes around deposited particles,
  // outside the grains; solid = voxels inside a deposited sphere.
  s.porosityGeometric = kNaN;
  if (s.deposited) {
    double rmax = 0, rmin = std::numeric_limits<double>::infinity();
    std::array<double, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::numeric_limits<double>::infinity();
      hi[a] = -lo[a];
    }
    for (size_t i = 0; i < n; ++i)
      if (s.isDeposited[i]) {
        rmax = std::max(rmax, p.radius[i]);
        rmin = std::min(rmin, p.radius[i]);
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], p.position[i][a] - p.radius[i] - o.regionPad);
          hi[a] = std::max(hi[a], p.position[i][a] + p.radius[i] + o.regionPad);
        }
      }
    const double h = o.voxel > 0 ? o.voxel : 0.08 * rmin;  // diameter / 25
    int nv[3];
    for (int a = 0; a < 3; ++a) nv[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h)));
    const size_t total = static_cast<size_t>(nv[0]) * nv[1] * nv[2];
    if (total > 400000000ull) throw std::invalid_argument("deposit analysis: voxel grid too large; raise porosity_voxel");
    std::vector<uint8_t> vox(total, 0);  // bit 0: region, bit 1: solid
    auto at = [&](int i, int j, int k) { return (static_cast<size_t>(k) * nv[1] + j) * nv[0] + i; };
    for (size_t q = 0; q < n; ++q) {
      if (!s.isDeposited[q]) continue;
      const auto& c = p.position[q];
      const double r = p.radius[q], half = r + o.regionPad;
      int i0[3], i1[3];
      for (int a = 0; a < 3; ++a) {
        i0[a] = std::max(0, static_cast<int>(std::floor((c[a] - half - lo[a]) / h)));
        i1[a] = std::min(nv[a] - 1, static_cast<int>(std::floor((c[a] + half - lo[a]) / h)));
      }
      for (int k = i0[2]; k <= i1[2]; ++k)
        for (int j = i0[1]; j <= i1[1]; ++j)
          for (int i = i0[0]; i <= i1[0]; ++i) {
            const double x[3] = {lo[0] + (i + 0.5) * h, lo[1] + (j + 0.5) * h, lo[2] + (k + 0.5) * h};
            bool inCube = true;
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
              const double d = x[a] - c[a];
              inCube = inCube && std::fabs(d) <= half;
              d2 += d * d;
            }
            if (!inCube) continue;
            uint8_t& v = vox[at(i, j, k)];
            v |= 1;
            if (d2 <= r * r) v |= 2;
          }
    }
    size_t region = 0, solid = 0;
    for (int k = 0; k < nv[2]; ++k)
      for (int j = 0; j < nv[1]; ++j)
        for (int i = 0; i < nv[0]; ++i) {
          const uint8_t v = vox[at(i, j, k)];
          if (!(v & 1)) continue;
          const double x[3] = {lo[0] + (i + 0.5) * h, lo[1] + (j + 0.5) * h, lo[2] + (k + 0.5) * h};
          bool inGrain = false;
          for (size_t g = 0; g < p.grainRadius.size() && !inGrain; ++g) {
            double d2 = 0;
            for (int a = 0; a < 3; ++a) d2 += (x[a] - p.grainCentre[g][a]) * (x[a] - p.grainCentre[g][a]);
            inGrain = d2 < p.grainRadius[g] * p.grainRadius[g];
          }
          if (inGrain) continue;
          ++region;
          if (v & 2) ++solid;
        }
    if (region) s.porosityGeometric = 1.0 - static_cast<double>(solid) / static_cast<double>(region);
  }
  return s;
}

Packing readParticleSnapshot(const std::string& file) {
  namespace P = protocol::schema::particles;
  Hdf5File f(file, Hdf5File::Mode::ReadOnly);
  const auto missing = protocol::schema::missingDatasets(f, P::kForDeposit);
  if (!missing.empty()) {
    const bool networkOnly = std::all_of(missing.begin(), missing.end(), [](const std::string& m) {
      return m.rfind("/contacts/", 0) == 0 || m.rfind("/statics/", 0) == 0;
    });
    throw MissingSnapshotData(file + " lacks " + join(missing, ", ") +
                                  ", which the deposit analysis reads (protocol/SCHEMA.md; a DEM service that writes "
                                  "the contact network advertises the '" + protocol::schema::kCapabilityContacts +
                                  "' capability)",
                              networkOnly);
  }
  Packing p;
  const auto ids = f.read<uint64_t>(P::kId.path);
  const size_t n = ids.size();
  const auto x = f.readExact<double>(P::kPosition.path, 3 * n);
  p.radius = f.readExact<double>(P::kRadius.path, n);
  p.position.resize(n);
  std::unordered_map<uint64_t, uint32_t> index;
  for (size_t i = 0; i < n; ++i) {
    p.position[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    index[ids[i]] = static_cast<uint32_t>(i);
  }
  const auto ci = f.read<uint64_t>(P::kContactI.path);
  const auto cj = f.readExact<uint64_t>(P::kContactJ.path, ci.size());
  const auto partner = f.readExact<int64_t>(P::kContactStatic.path, ci.size());
  const auto gr = f.read<double>(P::kStaticRadius.path);
  const auto gc = f.readExact<double>(P::kStaticCentre.path, 3 * gr.size());
  const auto plane = f.readExact<int32_t>(P::kStaticPlane.path, gr.size());
  if (f.exists(P::kImpactSpeed.path)) p.impactSpeed = f.readExact<double>(P::kImpactSpeed.path, n);
  const bool haveOverlap = f.exists(P::kContactOverlap.path);
  const auto overlap = haveOverlap ? f.readExact<double>(P::kContactOverlap.path, ci.size()) : std::vector<double>{};
  // Grains are the non-plane statics; map static index -> grain index.
  std::vector<int64_t> grainOf(gr.size(), -1);
  for (size_t s = 0; s < gr.size(); ++s)
    if (!plane[s]) {
      grainOf[s] = static_cast<int64_t>(p.grainRadius.size());
      p.grainRadius.push_back(gr[s]);
      p.grainCentre.push_back({gc[3 * s], gc[3 * s + 1], gc[3 * s + 2]});
    }
  for (size_t c = 0; c < ci.size(); ++c) {
    auto a = index.find(ci[c]);
    if (a == index.end()) throw std::runtime_error(file + ": contact names unknown particle id");
    if (partner[c] < 0) {
      auto b = index.find(cj[c]);
      if (b == index.end()) throw std::runtime_error(file + ": contact names unknown particle id");
      p.ppContacts.emplace_back(a->second, b->second);
      if (haveOverlap) p.ppOverlap.push_back(overlap[c]);
    } else {
      const auto s = static_cast<size_t>(partner[c]);
      if (s >= grainOf.size()) throw std::runtime_error(file + ": contact names unknown static partner");
      if (grainOf[s] >= 0) {
        p.pgContacts.emplace_back(a->second, static_cast<uint32_t>(grainOf[s]));
        if (haveOverlap) p.pgOverlap.push_back(overlap[c]);
      }
    }
  }
  return p;
}

}  // namespace cfddem::orch
