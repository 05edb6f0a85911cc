#include "DragLaws.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cfddem::fluid::drag {

namespace {
constexpr double kTinyRe = 1e-12;
}

double stokes(const Params& p, double, double) { return 3.0 * M_PI * p.mu * p.d; }

double schillerNaumann(const Params& p, double eps, double slip) {
  const double re = p.rho * eps * p.d * slip / p.mu;
  const double area = 0.25 * M_PI * p.d * p.d;
  if (re < kTinyRe) return 0.5 * 24.0 * p.mu / (p.rho * eps * p.d) * p.rho * area;  // Stokes limit: 3 pi mu d / eps
  const double cd = re <= 1000.0 ? 24.0 / re * (1.0 + p.schillerCoefficient * std::pow(re, p.schillerExponent)) : 0.44;
  return 0.5 * cd * p.rho * area * slip;
}

double gidaspow(const Params& p, double eps, double slip) {
  const double solid = std::max(1.0 - eps, 1e-12);
  const double vp = M_PI / 6.0 * p.d * p.d * p.d;
  double K;
  if (eps < p.gidaspowSwitch) {
    K = 150.0 * solid * solid * p.mu / (eps * p.d * p.d) + 1.75 * solid * p.rho * slip / p.d;
  } else {
    const double re = p.rho * p.d * slip / p.mu;
    const double ere = eps * re;
    double cdTimesSlip;  // C_D |u - v|, finite as the slip goes to zero
    if (ere < 1000.0)
      cdTimesSlip = 24.0 * p.mu / (eps * p.rho * p.d) * (1.0 + 0.15 * std::pow(std::max(ere, 0.0), 0.687));
    else
      cdTimesSlip = 0.44 * slip;
    K = 0.75 * cdTimesSlip * eps * solid * p.rho * std::pow(eps, -2.65) / p.d;
  }
  return K * vp / solid;
}

double diFelice(const Params& p, double eps, double slip) {
  const double re = std::max(p.rho * eps * p.d * slip / p.mu, kTinyRe);
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2.0);
  const double l = 1.5 - std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
  // C_D |u-v| stays finite as Re -> 0: (0.63 + 4.8/sqrt(Re))^2 |u-v| ~ 23 mu / (rho eps d).
  const double cdSlip = cd * slip > 0 ? cd * slip : 23.04 * p.mu / (p.rho * eps * p.d);
  return 0.125 * cdSlip * p.rho * M_PI * p.d * p.d * eps * eps * std::pow(eps, -chi);
}

Law byName(const std::string& name) {
  if (name == "stokes") return &stokes;
  if (name == "schiller_naumann") return &schillerNaumann;
  if (name == "gidaspow" || name.empty()) return &gidaspow;
  if (name == "di_felice") return &diFelice;
  throw std::invalid_argument("drag.law: unknown '" + name + "'; expected stokes|schiller_naumann|gidaspow|di_felice");
}

}  // namespace cfddem::fluid::drag
