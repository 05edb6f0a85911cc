#include "InputScript.hpp"

#include <cstdio>

#include "cfddem/models/SetupError.hpp"

namespace cfddem::lig {

using dem::SetupError;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double youngsModulus(const pb::Material& m) { return 2.0 * m.shear_modulus() * (1.0 + m.poisson_ratio()); }

namespace {

/// A symmetric 3x3 per-type-pair table: particle-particle, particle-grain, particle-wall;
/// the pairs without particles (grain-grain, grain-wall, wall-wall) never touch and take
/// the particle-grain value.
std::string pairTable(const char* name, double pp, double pg, double pw) {
  const double t[3][3] = {{pp, pg, pw}, {pg, pg, pg}, {pw, pg, pg}};
  std::string s = std::string("fix prop_") + name + " all property/global " + name + " peratomtypepair 3";
  for (auto& row : t)
    for (double v : row) s += " " + num(v);
  return s;
}

}  // namespace

ModelScript mapContactModel(const pb::DemSetup& d) {
  ModelScript out;
  const auto& c = d.contact();
  if (c.normal() != "hertz")
    throw SetupError("dem.contact.normal: '" + c.normal() +
                     "' is not a LIGGGHTS 3.8 model dem_liggghts maps (it maps hertz; for adhesion use normal hertz "
                     "with dem.contact.cohesion sjkr|sjkr2, or run dem_service for jkr)");
  if (c.tangential() != "mindlin")
    throw SetupError("dem.contact.tangential: '" + c.tangential() +
                     "' has no LIGGGHTS counterpart dem_liggghts maps (pair gran always has a tangential model; it "
                     "maps mindlin to tangential history)");
  if (c.damping() != "hertz_mindlin" && c.damping() != "none")
    throw SetupError("dem.contact.damping: '" + c.damping() + "' is not mapped (hertz_mindlin or none)");
  std::string model = "model hertz tangential history";
  if (!c.cohesion().empty()) {
    if (c.cohesion() != "sjkr" && c.cohesion() != "sjkr2")
      throw SetupError("dem.contact.cohesion: unknown '" + c.cohesion() + "'; expected sjkr|sjkr2");
    model += " cohesion " + c.cohesion();
  }
  const std::string& r = c.rolling();
  if (r == "cdt" || r == "epsd" || r == "epsd2") {
    model += " rolling_friction " + r;
    if (r == "cdt")
      out.warnings.push_back("dem_liggghts: LIGGGHTS' rolling cdt is mu_r k_n delta R* on the relative spin, "
                             "dem_service's cdt mu_r |F_n| R_i on each body's spin (docs/physics.md §1)");
    if (r == "cdt" && c.rolling_rest_threshold() > 0)
      out.warnings.push_back("dem.contact.rolling_rest_threshold is ignored: LIGGGHTS' cdt has no rest threshold");
  } else if (r != "none") {
    throw SetupError("dem.contact.rolling: '" + r +
                     "' is not a LIGGGHTS 3.8 model dem_liggghts maps (cdt, epsd, epsd2 or none)");
  }
  out.pairModel = model;

  const auto& pm = d.particle_material();
  const auto& gm = d.obstacle_material();
  const auto& wm = d.wall_material();
  out.properties.push_back("fix prop_E all property/global youngsModulus peratomtype " + num(youngsModulus(pm)) + " " +
                           num(youngsModulus(gm)) + " " + num(youngsModulus(wm)));
  out.properties.push_back("fix prop_nu all property/global poissonsRatio peratomtype " + num(pm.poisson_ratio()) + " " +
                           num(gm.poisson_ratio()) + " " + num(wm.poisson_ratio()));
  const auto& pp = d.particle_particle();
  const auto& pg = d.particle_obstacle();
  const auto& pw = d.particle_wall();
  // Without damping the restitution is 1: LIGGGHTS' beta = ln e / sqrt(ln^2 e + pi^2) = 0.
  const bool damped = c.damping() == "hertz_mindlin";
  out.properties.push_back(pairTable("coefficientRestitution", damped ? pp.restitution() : 1.0,
                                     damped ? pg.restitution() : 1.0, damped ? pw.restitution() : 1.0));
  out.properties.push_back(pairTable("coefficientFriction", pp.sliding_friction(), pg.sliding_friction(),
                                     pw.sliding_friction()));
  if (r != "none")
    out.properties.push_back(pairTable("coefficientRollingFriction", pp.rolling_friction(), pg.rolling_friction(),
                                       pw.rolling_friction()));
  if (r == "epsd")
    out.properties.push_back(pairTable("coefficientRollingViscousDamping", pp.rolling_damping(), pg.rolling_damping(),
                                       pw.rolling_damping()));
  if (!c.cohesion().empty())
    out.properties.push_back(pairTable("cohesionEnergyDensity", pp.cohesion_energy_density(),
                                       pg.cohesion_energy_density(), pw.cohesion_energy_density()));
  return out;
}

}  // namespace cfddem::lig
