#include "ContactLaw.hpp"

#include <stdexcept>

#include "cfddem/common/Strings.hpp"

namespace cfddem::dem {

const std::vector<SubModelInfo>& subModelRegistry() {
  static const std::vector<SubModelInfo> table = {
      {"normal", "none", static_cast<int>(NormalKind::None), false, false, 0, "", "no normal force"},
      {"normal", "hertz", static_cast<int>(NormalKind::Hertz), false, false, 0, "",
       "F = 4/3 E* sqrt(R*) delta^3/2 (physics.md 1)"},
      {"normal", "jkr", static_cast<int>(NormalKind::Jkr), true, true, 2, "",
       "JKR, the study's eq. 6, hysteretic, breaks at delta_c (physics.md 1)"},
      {"damping", "none", static_cast<int>(DampingKind::None), false, false, 0, "", "no damping"},
      {"damping", "hertz_mindlin", static_cast<int>(DampingKind::HertzMindlin), false, false, 0, "normal",
       "-2 sqrt(5/6) beta sqrt(S_n m*) v_n, S_n = 2 E* a (physics.md 1)"},
      {"tangential", "none", static_cast<int>(TangentialKind::None), false, false, 0, "", "no tangential force"},
      {"tangential", "mindlin", static_cast<int>(TangentialKind::Mindlin), false, false, 3, "normal",
       "Mindlin no-slip spring S_t = 8 G* sqrt(R* delta+), damped, Coulomb cap mu_s F_crit (physics.md 1)"},
      {"rolling", "none", static_cast<int>(RollingKind::None), false, false, 0, "", "no rolling resistance"},
      {"rolling", "cdt", static_cast<int>(RollingKind::Cdt), false, false, 0, "normal",
       "per-body directional constant torque -mu_r F_crit R_i w_i/|w_i| (the study's eq. 16, EDEM)"},
      {"rolling", "cdt_relative", static_cast<int>(RollingKind::CdtRelative), false, false, 0, "normal",
       "constant torque on the relative rolling spin with R* (physics.md 1)"},
      {"rolling", "epsd", static_cast<int>(RollingKind::Epsd), false, false, 3, "normal",
       "elastic-plastic spring-dashpot, k_r = 2.25 k_n mu_r^2 R*^2 (Ai et al. 2011)"},
      {"rolling", "epsd2", static_cast<int>(RollingKind::Epsd2), false, false, 3, "tangential",
       "LIGGGHTS epsd2, k_r = k_t R*^2, no damper"},
  };
  return table;
}

const SubModelInfo& findSubModel(const std::string& slot, const std::string& key) {
  std::vector<std::string> known;
  for (const auto& m : subModelRegistry()) {
    if (slot != m.slot) continue;
    if (key == m.key) return m;
    known.push_back(m.key);
  }
  throw std::invalid_argument("contact." + slot + ": unknown model '" + key + "'; expected " + join(known, "|"));
}

void ContactLaw::init(const std::string& normalKey, const std::string& dampingKey, const std::string& tangentialKey,
                      const std::string& rollingKey) {
  const SubModelInfo* chosen[4] = {&findSubModel("normal", normalKey), &findSubModel("damping", dampingKey),
                                   &findSubModel("tangential", tangentialKey), &findSubModel("rolling", rollingKey)};
  normal = static_cast<NormalKind>(chosen[0]->kind);
  damping = static_cast<DampingKind>(chosen[1]->kind);
  tangential = static_cast<TangentialKind>(chosen[2]->kind);
  rolling = static_cast<RollingKind>(chosen[3]->kind);
  // Combination check, once: every sub-model that needs another slot gets it.
  for (const auto* m : chosen) {
    const std::string needs = m->needs;
    if (needs.empty()) continue;
    const bool missing = (needs == "normal" && normal == NormalKind::None) ||
                         (needs == "tangential" && tangential == TangentialKind::None);
    if (missing)
      throw std::invalid_argument(strformat("contact.%s: '%s' needs a %s model, but contact.%s is 'none'", m->slot,
                                            m->key, needs.c_str(), needs.c_str()));
  }
}

std::string ContactLaw::describe() const {
  std::string s;
  for (const auto& m : subModelRegistry()) {
    const std::string slot = m.slot;
    const int k = slot == "normal"       ? static_cast<int>(normal)
                  : slot == "damping"    ? static_cast<int>(damping)
                  : slot == "tangential" ? static_cast<int>(tangential)
                                         : static_cast<int>(rolling);
    if (k == m.kind) s += (s.empty() ? "" : ", ") + slot + "=" + m.key;
  }
  return s;
}

PairParams ContactLaw::makePair(const MaterialProps& mi, double Ri, const MaterialProps& mj, double Rj,
                                bool fixedPartner, const InteractionProps& ip) const {
  using namespace kernels;
  PairParams p;
  const double Ei = mi.E(), Ej = mj.E();
  p.Es = effectiveModulus(Ei, mi.nu, Ej, mj.nu);
  p.Gs = effectiveShearModulus(Ei, mi.nu, Ej, mj.nu);
  p.Ri = Ri;
  p.Rj = Rj > 0 ? Rj : 0.0;
  p.Rs = effectiveRadius(Ri, Rj);
  p.mi = mi.density * 4.0 / 3.0 * M_PI * Ri * Ri * Ri;
  p.Ii = 0.4 * p.mi * Ri * Ri;
  if (!fixedPartner) {
    p.mj = mj.density * 4.0 / 3.0 * M_PI * Rj * Rj * Rj;
    p.Ij = 0.4 * p.mj * Rj * Rj;
  }
  p.ms = effectiveMass(p.mi, p.mj);
  p.beta = dampingRatio(ip.restitution);
  p.muS = ip.slidingFriction;
  p.muR = ip.rollingFriction;
  p.gamma = normal == NormalKind::Jkr ? ip.surfaceEnergy : 0.0;
  p.rollDamping = ip.rollingDamping;
  if (normal == NormalKind::Jkr && p.gamma > 0) {
    p.pulloff = jkrPulloffForce(p.Rs, p.gamma);
    p.deltaBreak = jkrCriticalOverlap(p.Es, p.Rs, p.gamma);
  }
  p.reach = p.Ri + p.Rj - p.deltaBreak;
  p.jkrC = 2.0 * p.Rs * std::sqrt(M_PI * p.gamma / p.Es);
  p.fourEOver3R = 4.0 * p.Es / (3.0 * p.Rs);
  p.fourSqrtPiGammaE = 4.0 * std::sqrt(M_PI * p.gamma * p.Es);
  p.etaNPerU = -2.0 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(2.0 * p.Es * p.ms);
  p.etaTPerQ = -2.0 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(8.0 * p.Gs * p.ms);
  return p;
}

}  // namespace cfddem::dem
