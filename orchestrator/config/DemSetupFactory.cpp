#include "DemSetupFactory.hpp"

#include <cstdint>

#include "cfddem/models/ContactRegistry.hpp"
#include "cfddem/models/EngineSupport.hpp"
#include "cfddem/models/InsertionRule.hpp"
#include "SetupFields.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {
namespace {

using dem::ContactChoice;
using dem::ParamScope;
using dem::ParamSpec;

Range rangeOf(const ParamSpec& s) { return s.range; }

/// The models that take `key`, "rolling=cdt|epsd" style, for messages.
std::string takenBy(const std::string& key) {
  std::string out;
  for (const auto& m : dem::subModelRegistry())
    if (m.takes(key)) out += (out.empty() ? "" : ", ") + std::string(m.slot) + "=" + m.key;
  return out;
}

/// A parameter of the contact law: read when a chosen model takes it (the registry's
/// default and range), refused when given but not taken, else set to the registry value.
double readParameter(ConfigNode& node, const ParamSpec& spec, const ContactChoice* choice) {
  if (choice != nullptr && !choice->takes(spec.key)) {
    if (node.has(spec.key)) {
      node.problem(spec.key, strformat("is not taken by the contact law %s; only %s take it (remove the key)",
                                       choice->describe().c_str(), takenBy(spec.key).c_str()));
      node.markUsed(spec.key);
    }
    return spec.defaultValue;
  }
  return spec.required ? node.number(spec.key, rangeOf(spec)) : node.number(spec.key, spec.defaultValue, rangeOf(spec));
}

void readInteraction(ConfigNode node, const ContactChoice* choice, const std::string& cohesion,
                     pb::InteractionParams& p) {
  // The SJKR cohesion energy density: only with a cohesion model (LIGGGHTS', dem_liggghts).
  if (!cohesion.empty()) {
    p.set_cohesion_energy_density(node.number("cohesion_energy_density", Range::nonNegative()));
  } else if (node.has("cohesion_energy_density")) {
    node.problem("cohesion_energy_density", "is taken only with dem.contact.cohesion sjkr|sjkr2 (remove the key)");
    node.markUsed("cohesion_energy_density");
  }
  for (const ParamSpec* spec : dem::contactParameters()) {
    if (spec->scope != ParamScope::Interaction) continue;
    const double v = readParameter(node, *spec, choice);
    const std::string key = spec->key;
    if (key == "restitution") p.set_restitution(v);
    else if (key == "sliding_friction") p.set_sliding_friction(v);
    else if (key == "rolling_friction") p.set_rolling_friction(v);
    else if (key == "surface_energy") p.set_surface_energy(v);
    else if (key == "rolling_damping") p.set_rolling_damping(v);
    else node.problem(key, "registry parameter without a field in InteractionParams");
  }
}

}  // namespace

void readDemMaterial(ConfigNode node, pb::Material& m, const std::string& fallbackName) {
  m.set_name(node.text("name", fallbackName));
  m.set_density(node.number("density", rangeOf(dem::materialParameter("density"))));
  m.set_shear_modulus(node.number("shear_modulus", rangeOf(dem::materialParameter("shear_modulus"))));
  m.set_poisson_ratio(node.number("poisson_ratio", rangeOf(dem::materialParameter("poisson_ratio"))));
}

void readDemSection(ConfigNode d, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                    const std::string& engineExecutable, pb::DemSetup& dem) {
  dem.set_particle_diameter(d.number("particle_diameter", Range::positive()));

  // ---- contact law: keys and combinations through the registry
  ConfigNode contact = d.childOrEmpty("contact");
  auto* cm = dem.mutable_contact();
  // The law when the case names none: the study's (docs/case.md), without the adhesive
  // rolling resistance and the lubrication its software (EDEM) does not have.
  const std::pair<const char*, const char*> defaults[dem::kContactSlots] = {
      {"normal", "jkr"}, {"damping", "hertz_mindlin"},    {"tangential", "mindlin"},
      {"rolling", "cdt"}, {"rolling_adhesion", "none"}, {"lubrication", "none"}};
  std::string keys[dem::kContactSlots];
  bool allKnown = true;
  for (size_t s = 0; s < dem::kContactSlots; ++s) {
    const std::string& slot = dem::contactSlots()[s];
    const auto known = dem::subModelKeys(slot);
    const size_t before = contact.context().problems.size();
    keys[s] = contact.choice(slot, defaults[s].second, known);
    allKnown = allKnown && contact.context().problems.size() == before;
  }
  cm->set_normal(keys[0]);
  cm->set_damping(keys[1]);
  cm->set_tangential(keys[2]);
  cm->set_rolling(keys[3]);
  cm->set_rolling_adhesion(keys[4]);
  cm->set_lubrication(keys[5]);
  const ContactChoice choice = ContactChoice::resolve(keys[0], keys[1], keys[2], keys[3], keys[4], keys[5]);
  // With an unknown key the law is not known: check parameters by range only.
  const ContactChoice* law = allKnown ? &choice : nullptr;
  if (law != nullptr)
    for (const auto& p : dem::combinationProblems(choice)) contact.problem(p.slot, p.message);
  for (const ParamSpec* spec : dem::contactParameters()) {
    if (spec->scope != ParamScope::Contact) continue;
    const double v = readParameter(contact, *spec, law);
    const std::string key = spec->key;
    if (key == "rolling_rest_threshold") cm->set_rolling_rest_threshold(v);
    else if (key == "critical_rolling_displacement") cm->set_critical_rolling_displacement(v);
    else if (key == "lubrication_min_gap") cm->set_lubrication_min_gap(v);
    else if (key == "lubrication_max_gap") cm->set_lubrication_max_gap(v);
    else contact.problem(spec->key, "registry parameter without a field in ContactModel");
  }
  if (keys[5] != "none" && cm->lubrication_max_gap() <= cm->lubrication_min_gap() && cm->lubrication_min_gap() > 0)
    contact.problem("lubrication_max_gap", strformat("%s m is not above lubrication_min_gap %s m; expected h_max > h_min",
                                                     formatDouble(cm->lubrication_max_gap()).c_str(),
                                                     formatDouble(cm->lubrication_min_gap()).c_str()));
  // The film's viscosity is the fluid's (RunConfig copies fluid.viscosity after the fluid
  // section is read); 0 until then.
  cm->set_lubrication_viscosity(0.0);

  // Named options (load measures, JKR variant): values and defaults from the registry; given
  // for a law that does not take them, refused like a parameter.
  std::vector<std::pair<std::string, std::string>> chosenOptions;
  for (const auto& opt : dem::contactOptions()) {
    std::string v = opt.defaultValue;
    if (law != nullptr && !opt.takenBy(*law)) {
      if (contact.has(opt.key)) {
        std::string takers;
        for (const auto& m : dem::subModelRegistry())
          if (std::string(opt.slot) == m.slot && std::string(m.key) != "none" && (!*opt.model || std::string(opt.model) == m.key))
            takers += (takers.empty() ? "" : ", ") + std::string(m.slot) + "=" + m.key;
        contact.problem(opt.key, strformat("is not taken by the contact law %s; only %s take it (remove the key)",
                                           law->describe().c_str(), takers.c_str()));
        contact.markUsed(opt.key);
      }
    } else {
      v = contact.choice(opt.key, opt.defaultValue, opt.keys());
    }
    const std::string key = opt.key;
    if (key == "rolling_load") cm->set_rolling_load(v);
    else if (key == "sliding_load") cm->set_sliding_load(v);
    else if (key == "jkr_variant") cm->set_jkr_variant(v);
    else if (key == "cohesion") cm->set_cohesion(v == "none" ? "" : v);  // unset without one
    else contact.problem(key, "registry option without a field in ContactModel");
    chosenOptions.emplace_back(key, v);
  }

  // What the engine the case runs implements (EngineSupport.cpp), when the command names one.
  if (const dem::EngineSupport* engine = dem::findEngine(engineExecutable); engine != nullptr && allKnown) {
    for (size_t s = 0; s < dem::kContactSlots; ++s) {
      const std::string problem = dem::supportProblem(*engine, dem::contactSlots()[s], keys[s]);
      if (!problem.empty()) contact.problem(dem::contactSlots()[s], problem);
    }
    for (const auto& [key, value] : chosenOptions) {
      const std::string problem = dem::supportProblem(*engine, key, value);
      if (!problem.empty()) contact.problem(key, problem);
    }
  }
  readInteraction(d.child("particle_particle"), law, cm->cohesion(), *dem.mutable_particle_particle());
  readInteraction(d.child("particle_grain"), law, cm->cohesion(), *dem.mutable_particle_obstacle());
  if (d.has("particle_wall")) readInteraction(d.child("particle_wall"), law, cm->cohesion(), *dem.mutable_particle_wall());
  else *dem.mutable_particle_wall() = dem.particle_obstacle();
  if (d.has("walls_z"))
    for (double z : d.numbers("walls_z", Range{})) dem.add_wall_planes_z(z);

  // ---- insertion
  ConfigNode ins = d.child("insertion");
  auto* in = dem.mutable_insertion();
  in->set_plane_z(ins.number("plane_z", Range{}));
  in->set_rate(ins.number("rate", Range::positive()));
  in->set_total(static_cast<uint64_t>(ins.integer("total", 0, kMaxInt)));
  in->set_start_time(ins.number("start_time", 0.0, Range::nonNegative()));
  in->set_end_time(ins.number("end_time", Range::nonNegative()));
  *in->mutable_velocity() = toVec3(ins.vec3("velocity", Range{}));
  in->set_min_gap(ins.number("min_gap", 0.1 * dem.particle_diameter(), Range::nonNegative()));
  in->set_margin(ins.number("margin", 0.5 * dem.particle_diameter(), Range::nonNegative()));
  in->set_max_attempts(static_cast<uint32_t>(ins.integer("max_attempts", 200, 1, 1000000)));
  if (in->end_time() < in->start_time()) ins.problem("end_time", "ends before start_time");
  if (in->plane_z() - 0.5 * dem.particle_diameter() < lo[2] || in->plane_z() + 0.5 * dem.particle_diameter() > hi[2])
    ins.problem("plane_z", strformat("%s: particles inserted there would not lie inside the domain along z",
                                     formatDouble(in->plane_z()).c_str()));

  {
    // total far above what the insertion places is accepted (the run ends with fewer), but
    // said: the schedule and the plane's capacity under the placement rule (InsertionRule).
    const double scheduled = dem::insertionSchedule(in->rate(), in->start_time(), in->end_time(),
                                                    static_cast<double>(in->total()), in->end_time());
    if (static_cast<double>(in->total()) > scheduled) {
      const auto rule = dem::insertionRule(in->margin(), in->min_gap(), 0.5 * dem.particle_diameter());
      const uint64_t plane = dem::insertionPlaneCapacity(rule, hi[0] - lo[0], hi[1] - lo[1]);
      ins.warning("total", strformat("%s particles can never be inserted: rate * (end_time - start_time) = %s * %s s "
                                     "schedules %s; the plane holds at most %llu at a time (centres %s m apart, %s m "
                                     "inside the side faces); the run ends with at most %s",
                                     formatDouble(static_cast<double>(in->total())).c_str(),
                                     formatDouble(in->rate()).c_str(),
                                     formatDouble(in->end_time() - in->start_time()).c_str(),
                                     formatDouble(scheduled).c_str(), static_cast<unsigned long long>(plane),
                                     formatDouble(rule.minDistance).c_str(), formatDouble(rule.margin).c_str(),
                                     formatDouble(scheduled).c_str()));
    }
  }

  dem.set_neighbor_skin(d.number("neighbor_skin", 0.1 * dem.particle_diameter(), Range::positive()));
  dem.set_threads(static_cast<uint32_t>(d.integer("threads", 1, 1, kMaxThreads)));
  dem.set_drag_integration(readChoice(d, "drag_integration", pb::DRAG_INTEGRATION_EXPONENTIAL));
  ConfigNode warn = d.childOrEmpty("warnings");
  dem.set_rayleigh_fraction_warn(warn.number("rayleigh_fraction", 0.2, Range::openClosed(0.0, 10.0)));
  dem.set_overlap_warn(warn.number("overlap", 0.05, Range::positive()));
  dem.set_fluid_forces(d.boolean("fluid_forces", true));
}

}  // namespace cfddem::orch
