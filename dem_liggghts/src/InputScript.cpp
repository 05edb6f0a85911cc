#include "InputScript.hpp"

#include <cstdio>

#include "cfddem/models/EngineSupport.hpp"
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
  // What dem_liggghts implements (EngineSupport.cpp): refused naming the key otherwise.
  const dem::EngineSupport& self = *dem::findEngine("dem_liggghts");
  const std::string cohesion = c.cohesion().empty() ? "none" : c.cohesion();
  const std::pair<const char*, std::string> chosen[] = {
      {"normal", c.normal()},           {"damping", c.damping()},         {"tangential", c.tangential()},
      {"rolling", c.rolling()},         {"rolling_adhesion", c.rolling_adhesion()},
      {"lubrication", c.lubrication()}, {"cohesion", cohesion}};
  for (const auto& [key, value] : chosen) {
    const std::string problem = dem::supportProblem(self, key, value);
    if (!problem.empty()) throw SetupError(std::string("dem.contact.") + key + ": " + problem);
  }
  // normal hertz + damping -> model hertz; tangential mindlin -> tangential history.
  std::string model = "model hertz tangential history";
  if (cohesion != "none") model += " cohesion " + cohesion;
  const std::string& r = c.rolling();
  if (r != "none") model += " rolling_friction " + r;
  for (const auto& [key, what] : self.ownWay)
    if (key != "rolling_load" || r != "none") out.warnings.push_back("dem_liggghts: dem.contact." + key + ": " + what);
  if (r == "cdt" && c.rolling_rest_threshold() > 0)
    out.warnings.push_back("dem.contact.rolling_rest_threshold is ignored: LIGGGHTS' cdt has no rest threshold");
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
