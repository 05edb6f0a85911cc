#include "cfddem/models/ContactLaw.hpp"

#include <stdexcept>

namespace cfddem::dem {

void ContactLaw::init(const std::string& normalKey, const std::string& dampingKey, const std::string& tangentialKey,
                      const std::string& rollingKey, const std::string& rollingAdhesionKey,
                      const std::string& lubricationKey) {
  const ContactChoice c =
      ContactChoice::resolve(normalKey, dampingKey, tangentialKey, rollingKey, rollingAdhesionKey, lubricationKey);
  // Combination check, once, through the registry (the config factory runs the same).
  const auto problems = combinationProblems(c);
  if (!problems.empty()) throw std::invalid_argument("contact." + problems[0].slot + ": " + problems[0].message);
  choice_ = c;
  normal = static_cast<NormalKind>(c.rows[0]->kind);
  damping = static_cast<DampingKind>(c.rows[1]->kind);
  tangential = static_cast<TangentialKind>(c.rows[2]->kind);
  rolling = static_cast<RollingKind>(c.rows[3]->kind);
  rollingAdhesion = static_cast<RollingAdhesionKind>(c.rows[4]->kind);
  lubrication = static_cast<LubricationKind>(c.rows[5]->kind);
  setOptions(contactOption("rolling_load").defaultValue, contactOption("sliding_load").defaultValue,
             contactOption("jkr_variant").defaultValue);
}

void ContactLaw::setOptions(const std::string& rollingLoadKey, const std::string& slidingLoadKey,
                            const std::string& jkrVariantKey) {
  rollingLoad = static_cast<LoadMeasure>(contactOption("rolling_load").kindOf(rollingLoadKey));
  slidingLoad = static_cast<LoadMeasure>(contactOption("sliding_load").kindOf(slidingLoadKey));
  jkrVariant = static_cast<JkrVariant>(contactOption("jkr_variant").kindOf(jkrVariantKey));
}

PairParams ContactLaw::makePair(const MaterialProps& mi, double Ri, const MaterialProps& mj, double Rj,
                                bool fixedPartner, const InteractionProps& ip) const {
  using namespace kernels;
  const SubModelInfo& nm = choice_.normal();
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
  p.gamma = nm.takes("surface_energy") ? ip.surfaceEnergy : 0.0;
  p.rollDamping = ip.rollingDamping;
  if (nm.cohesive && p.gamma > 0) {
    p.pulloff = jkrPulloffForce(p.Rs, p.gamma);
    if (jkrVariant == JkrVariant::Edem) {
      // One curve both ways, from EDEM's delta_c (docs/physics.md §1, "JKR as EDEM applies it").
      p.deltaBreak = jkrEdemCriticalOverlap(p.Es, p.Rs, p.gamma);
      p.deltaForm = p.deltaBreak;
    } else {
      p.deltaBreak = jkrCriticalOverlap(p.Es, p.Rs, p.gamma);
    }
  }
  // A model acting beyond contact holds the pair down to the break overlap (< 0).
  p.reach = nm.beyondContact ? p.Ri + p.Rj - p.deltaBreak : p.Ri + p.Rj;
  p.jkrC = 2.0 * p.Rs * std::sqrt(M_PI * p.gamma / p.Es);
  p.fourEOver3R = 4.0 * p.Es / (3.0 * p.Rs);
  p.fourSqrtPiGammaE = 4.0 * std::sqrt(M_PI * p.gamma * p.Es);
  p.etaNPerU = -2.0 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(2.0 * p.Es * p.ms);
  p.etaTPerQ = -2.0 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(8.0 * p.Gs * p.ms);
  // The adhesive contact's own rolling resistance, M = 2 F_pulloff xi_crit: with the law's
  // pull-off 3 pi gamma R*, Dominik & Tielens' 6 pi gamma R* xi_crit (docs/physics.md §1).
  if (rollingAdhesion == RollingAdhesionKind::DominikTielens) p.rollAdhesion = 2.0 * p.pulloff * criticalRollingDisplacement;
  // The squeeze film, c = 6 pi mu R*^2 (R* the particle's radius against a plane).
  if (lubrication == LubricationKind::Reynolds) {
    p.lubCoeff = 6.0 * M_PI * lubricationViscosity * p.Rs * p.Rs;
    p.lubMinGap = lubricationMinGap;
    p.lubMaxGap = lubricationMaxGap;
    p.lubReach = p.Ri + p.Rj + lubricationMaxGap;
  }
  return p;
}

}  // namespace cfddem::dem
