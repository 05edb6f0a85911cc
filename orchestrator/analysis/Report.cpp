#include "Report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "DepositAnalysis.hpp"
#include "DiagnosticsSeries.hpp"
#include "Plot.hpp"
#include "RunLayout.hpp"
#include "Summary.hpp"
#include "Xdmf.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/DataSchema.hpp"

namespace cfddem::orch {
namespace fs = std::filesystem;

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<double> series(const Hdf5File& f, const std::string& name, size_t n) {
  if (!f.exists(name)) return std::vector<double>(n, std::nan(""));
  auto v = f.read<double>(name);
  v.resize(n, std::nan(""));
  return v;
}

plot::SphereSet sceneOf(const Packing& p, const DepositStats& s) {
  plot::SphereSet set;
  for (size_t g = 0; g < p.grainRadius.size(); ++g) {
    set.centre.push_back(p.grainCentre[g]);
    set.radius.push_back(p.grainRadius[g]);
    set.colour.push_back({170, 170, 175});
  }
  for (size_t i = 0; i < p.radius.size(); ++i) {
    set.centre.push_back(p.position[i]);
    set.radius.push_back(p.radius[i]);
    set.colour.push_back(s.isDeposited[i] ? plot::Rgb{200, 110, 30} : plot::Rgb{40, 110, 200});
  }
  return set;
}
}  // namespace

nlohmann::json writeReport(const std::string& runDir, const RunConfig& cfg) {
  const std::string diagFile = layout::path(runDir, layout::kDiagnostics);
  const std::string snapDir = layout::path(runDir, layout::kSnapshots);
  nlohmann::json r = nlohmann::json::object();

  // ---- time series
  std::vector<double> t, dp, dpLo, dpHi, gen, pen, dep, byGrain, byParticle;
  if (fs::exists(diagFile)) {
    Hdf5File f(diagFile, Hdf5File::Mode::ReadOnly);
    namespace D = diagnostics;
    namespace K = protocol::schema;
    t = f.read<double>(std::string("/") + D::kTime);
    dp = series(f, "/" + D::column(D::kFluid, K::fluid_keys::kPressureDrop), t.size());
    // The interval min and max of each row (rundir/DiagnosticsSeries.hpp); NaN in a run
    // recorded before they were kept.
    dpLo = series(f, "/" + D::column(D::kFluid, K::fluid_keys::kPressureDrop) + "_min", t.size());
    dpHi = series(f, "/" + D::column(D::kFluid, K::fluid_keys::kPressureDrop) + "_max", t.size());
    gen = series(f, "/" + D::column(D::kDem, K::dem_keys::kGenerated), t.size());
    pen = series(f, "/" + D::column(D::kDem, K::dem_keys::kPenetrated), t.size());
    dep = series(f, "/" + D::column(D::kDem, K::dem_keys::kDeposited), t.size());
    byGrain = series(f, "/" + D::column(D::kDem, K::dem_keys::kCapturedByGrain), t.size());
    byParticle = series(f, "/" + D::column(D::kDem, K::dem_keys::kCapturedByParticle), t.size());
  }
  std::vector<double> capture(t.size(), std::nan("")), captureGrain(t.size(), std::nan("")),
      captureParticle(t.size(), std::nan(""));
  for (size_t i = 0; i < t.size(); ++i)
    if (gen[i] > 0) {
      capture[i] = dep[i] / gen[i];
      captureGrain[i] = byGrain[i] / gen[i];
      captureParticle[i] = byParticle[i] / gen[i];
    }
  double dpMax = std::nan(""), dpFinal = std::nan("");
  for (double v : dp)
    if (std::isfinite(v)) dpMax = std::isfinite(dpMax) ? std::max(dpMax, v) : v;
  if (!dp.empty()) dpFinal = dp.back();

  // ---- deposit analysis of the last particle snapshot
  const auto index = loadSnapshotIndex(layout::snapshotIndex(runDir, "dem"));
  DepositOptions opt;
  opt.voxel = cfg.geometricVoxel;
  opt.regionPad = cfg.depositRegionPad;
  opt.contacts = cfg.contactDefinition == "touching" ? ContactDefinition::Touching : ContactDefinition::Interacting;
  DepositStats last;
  Packing lastPacking;
  bool haveDeposit = false;
  if (!index.empty()) {
    const auto& rec = index.back();
    if (rec.done.files_size() > 0) {
      lastPacking = readParticleSnapshot(snapDir + "/" + rec.done.files(0));
      last = analyseDeposit(lastPacking, opt);
      haveDeposit = true;
    }
  }
  double generated = gen.empty() ? 0.0 : gen.back(), penetrated = pen.empty() ? 0.0 : pen.back();
  const double deposited = haveDeposit ? static_cast<double>(last.deposited) : 0.0;
  const double inDomain = haveDeposit ? static_cast<double>(last.particles) : 0.0;
  r[summary::kGenerated] = generated;
  r[summary::kDeposited] = deposited;
  r[summary::kPenetrated] = penetrated;
  r["particles_suspended"] = inDomain - deposited;
  r[summary::kCaptureEfficiency] = generated > 0 ? num(deposited / generated) : nlohmann::json(nullptr);
  // Who captured the deposited particles: the contact that deposited each (protocol/SCHEMA.md).
  {
    const double g = byGrain.empty() ? std::nan("") : byGrain.back();
    const double p = byParticle.empty() ? std::nan("") : byParticle.back();
    r[summary::kCapturedBy] = {
        {"grain", num(g)},
        {"particle", num(p)},
        {"grain_share", std::isfinite(g) && std::isfinite(p) && g + p > 0 ? num(g / (g + p)) : nlohmann::json(nullptr)},
        {"definition", "cumulative particles counted when first found deposited (at the end of a coupling window), "
                       "by the contact that deposited them, the one through which each joined the grain-connected "
                       "network: a grain when it touches one at that window's end (captured by the collector), else "
                       "another particle (captured by the deposit); a contact made in flight does not count; "
                       "diagnostics dem/captured_by_grain, dem/captured_by_particle"}};
  }
  r[summary::kContactDefinition] = {{"choice", contactDefinitionName(opt.contacts)},
                                    {"definition", contactDefinitionText(opt.contacts)},
                                    {"applies_to", "mean_coordination_number, coordination_histogram, pm_contact_share, "
                                                   "contacts_* and the porosities from Q"},
                                    {"deposited", "every live contact (the one definition, protocol Deposited.hpp), "
                                                  "whatever the choice"}};
  r[summary::kMeanCoordination] = {{"including_grains", num(last.meanCoordinationAll)},
                                   {"particles_only", num(last.meanCoordinationPP)},
                                   {"definition", "mean over deposited particles of the number of contacts (by "
                                                  "contact_definition); including_grains counts particle-grain "
                                                  "contacts too"}};
  nlohmann::json hist = nlohmann::json::array(), histPP = nlohmann::json::array();
  for (size_t v : last.histogramAll) hist.push_back(v);
  for (size_t v : last.histogramPP) histPP.push_back(v);
  r["coordination_histogram"] = {{"including_grains", hist}, {"particles_only", histPP},
                                 {"definition", "number of deposited particles with 0, 1, 2, ... contacts"}};
  r[summary::kPmContactShare] = num(last.pmContactShare);
  r["contacts_particle_particle"] = last.contactsPP;
  r["contacts_particle_particle_all"] = lastPacking.ppContacts.size();  // deposited or not, every live contact
  r["contacts_particle_grain"] = last.contactsPG;
  r[summary::kPorosityEq17] = num(last.porosityEq17);
  r[summary::kPorosityYang] = num(last.porosityYang);
  r[summary::kPorosityGeometric] = num(last.porosityGeometric);
  // The impact speeds of the deposited particles (the snap-in of adhesive contacts, the
  // lubrication's effect): a histogram on decades split in three, and its quantiles.
  {
    std::vector<double> v;
    for (size_t i = 0; i < lastPacking.impactSpeed.size() && i < last.isDeposited.size(); ++i)
      if (last.isDeposited[i] && lastPacking.impactSpeed[i] >= 0) v.push_back(lastPacking.impactSpeed[i]);
    std::sort(v.begin(), v.end());
    auto quantile = [&](double q) {
      if (v.empty()) return std::nan("");
      const double rank = q * static_cast<double>(v.size() - 1);
      const size_t lo = static_cast<size_t>(std::floor(rank)), hi = std::min(lo + 1, v.size() - 1);
      return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
    };
    const std::vector<double> edges{0.0, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0};
    std::vector<size_t> counts(edges.size(), 0);  // the last bin: >= 100 m/s
    for (double x : v) {
      size_t b = 0;
      while (b + 1 < edges.size() && x >= edges[b + 1]) ++b;
      ++counts[b];
    }
    r[summary::kImpactSpeed] = {
        {"particles", v.size()},
        {"median", num(quantile(0.5))},
        {"p95", num(quantile(0.95))},
        {"max", v.empty() ? nlohmann::json(nullptr) : num(v.back())},
        {"bin_lower_edges", edges},
        {"bin_counts", counts},
        {"definition", "over deposited particles: the normal approach speed of the contact points (m/s) when the "
                       "particle first touched another body (overlap >= 0); bin k counts speeds in [edge k, edge k+1) "
                       "(the last: >= its edge)"}};
  }
  r[summary::kMorphology] = {
      {"height_mean", num(last.heightMean)},
      {"height_p95", num(last.heightP95)},
      {"upstream_share", num(last.upstreamShare)},
      {"depth_mean", num(last.depthMean)},
      {"depth_max", last.depthMax},
      {"fabric_anisotropy", num(last.fabricAnisotropy)},
      {"fabric_axis_z", num(last.fabricAxisZ)},
      {"definition",
       "over deposited particles, flow along +z: height = centre distance from the nearest grain's surface (m; a "
       "monolayer: the radius), mean and 95th percentile; upstream_share = share with the centre upstream of the "
       "nearest grain's centre; depth = contact generations from the grain (1 on a grain), mean and largest; "
       "fabric = eigenvalues of <n n> over the counted particle-particle contacts: anisotropy = largest minus "
       "smallest (0 isotropic), axis_z = |z| of the principal direction (docs/results.md, Morphology)"}};
  r["porosity_from_particles_only_q"] = {{"eq17", num(last.porosityEq17PP)}, {"yang", num(last.porosityYangPP)}};
  r["porosity_definitions"] = {
      {"porosity_eq17", "study eq. 17 with Q including grain contacts"},
      {"porosity_yang", "inverse of Yang, Zou & Yu (2000) with Q including grain contacts"},
      {"porosity_geometric", "1 - sphere volume / region volume on voxels; region = union of cubes of half-side r + "
                             "pad around deposited particles, outside grains"}};
  r[summary::kPressureDropFinal] = num(dpFinal);
  r["pressure_drop_max"] = num(dpMax);

  // ---- merge into summary.json
  summary::merge(runDir, r);

  // ---- plots
  if (cfg.plots) {
    const std::string pd = layout::path(runDir, layout::kPlots);
    fs::create_directories(pd);
    // Time in ms for a study-length run, in us for a short one.
    const double tEnd = t.empty() ? 0.0 : t.back();
    const bool ms = tEnd >= 5e-4;
    const double tScale = ms ? 1e3 : 1e6;
    const std::string tLabel = ms ? "Time (ms)" : "Time (\u00b5s)";
    std::vector<double> tu(t.size());
    for (size_t i = 0; i < t.size(); ++i) tu[i] = t[i] * tScale;
    auto line = [](const std::string& name, const std::vector<double>& x, const std::vector<double>& y) {
      plot::Series s;
      s.name = name;
      s.x = x;
      s.y = y;
      return s;
    };
    plot::Series dps = line("mean over each diagnostics interval", tu, dp);
    bool band = false;
    for (double v : dpLo) band = band || std::isfinite(v);
    if (band) {
      dps.low = dpLo;
      dps.high = dpHi;
      dps.bandName = "min to max over each interval";
      dps.clipBand = true;  // single-window contact events (JKR snap-in) would flatten the curve
      dps.bandUnit = "Pa";
    } else {
      dps.name.clear();
    }
    plot::linePlot(pd + "/pressure_drop.png", "Pressure drop across the pore", tLabel, "Pressure drop (Pa)", {dps});
    plot::linePlot(pd + "/penetrated.png", "Particles generated, deposited and penetrated", tLabel, "Particles",
                   {line("penetrated (cumulative)", tu, pen), line("deposited", tu, dep),
                    line("generated (cumulative)", tu, gen)});
    std::vector<plot::Series> cap{line("deposited", tu, capture)};
    if (std::any_of(captureGrain.begin(), captureGrain.end(), [](double v) { return std::isfinite(v); })) {
      cap.push_back(line("by the grain (first contact)", tu, captureGrain));
      cap.push_back(line("by deposited particles", tu, captureParticle));
    }
    plot::linePlot(pd + "/capture_efficiency.png", "Capture efficiency", tLabel, "Share of the generated particles", cap);
    std::vector<double> h(last.histogramAll.begin(), last.histogramAll.end());
    plot::barPlot(pd + "/coordination_histogram.png", "Coordination number of deposited particles (grains included)",
                  "Contacts per particle", "Deposited particles", h);
    // Deposit pictures at the snapshot closest to each requested time (and the last).
    std::vector<double> times = cfg.pictureTimes;
    if (times.empty() && !index.empty()) times.push_back(index.back().time);
    const auto& lo = cfg.demConfigure.dem().domain().lo();
    const auto& hi = cfg.demConfigure.dem().domain().hi();
    const std::array<double, 3> blo{lo.x(), lo.y(), lo.z()}, bhi{hi.x(), hi.y(), hi.z()};
    for (double want : times) {
      const SnapshotRecord* best = nullptr;
      for (const auto& rec : index)
        if (!best || std::fabs(rec.time - want) < std::fabs(best->time - want)) best = &rec;
      if (!best || best->done.files_size() == 0) continue;
      // The last snapshot is analysed above already.
      const bool isLast = haveDeposit && best == &index.back();
      Packing other;
      DepositStats otherStats;
      if (!isLast) {
        other = readParticleSnapshot(snapDir + "/" + best->done.files(0));
        otherStats = analyseDeposit(other, opt);
      }
      const Packing& pk = isLast ? lastPacking : other;
      const DepositStats& st = isLast ? last : otherStats;
      const auto scene = sceneOf(pk, st);
      const std::string tag = strformat("%012llu", static_cast<unsigned long long>(best->window));
      const std::string label = ms ? strformat("t = %.4g ms, %zu deposited", best->time * 1e3, st.deposited)
                                   : strformat("t = %.4g \u00b5s, %zu deposited", best->time * 1e6, st.deposited);
      plot::spherePicture(pd + "/deposit_side_" + tag + ".png", "Side view (along y), " + label, scene, 1, blo, bhi);
      plot::spherePicture(pd + "/deposit_inlet_" + tag + ".png", "From the inlet (along z), " + label, scene, 2, blo, bhi);
    }
  }
  return r;
}

}  // namespace cfddem::orch
