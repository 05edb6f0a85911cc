// Capture tables of issue 15: the fraction of the particles entering the cross-section that
// the grain captures, from the streamlines of the resolved clean-bed flow and from coupled
// DEM particles, against the cell models (fluid_service/src/FiltrationTheory.hpp).
//   capture_bench [key=value ...]
// keys: grid=16,16,48  sigma=1e-6  sampling=kernel|interpolate  dp=0.25e-6,0.5e-6,...
//       density=1.0,...  half=4e-6  n=40  coupled=0|1  streamlines=0|1  work=DIR
//       forces=viscous|pressure|drag (coupled particles' model-A forces beside the drag:
//       -V_p grad p + V_p div tau, -V_p grad p only, or none)
// One spin-up per invocation; every listed d_p (and density) is run on that flow.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cfddem/verification/CaptureStudy.hpp"
#include "cfddem/verification/FiltrationTheory.hpp"

using namespace cfddem;

const std::string kCase = std::string(CFDDEM_SOURCE_DIR) + "/verification/cases/capture.yaml";

namespace {
std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
std::vector<double> list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ',')) v.push_back(std::stod(t));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a{{"grid", "16,16,48"}, {"sigma", "1e-6"},     {"sampling", ""},
                                       {"dp", "1e-6"},       {"density", "1.0"},    {"half", "4e-6"},
                                       {"n", "40"},          {"coupled", "1"},      {"streamlines", "1"},
                                       {"work", "/tmp"}, {"forces", "viscous"}};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos || !a.count(s.substr(0, eq))) {
      std::fprintf(stderr, "capture_bench: unknown argument '%s'\n", s.c_str());
      return 2;
    }
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  if (a["forces"] != "viscous" && a["forces"] != "pressure" && a["forces"] != "drag") {
    std::fprintf(stderr, "capture_bench: forces='%s', expected viscous|pressure|drag\n", a["forces"].c_str());
    return 2;
  }
  const auto g = list(a["grid"]);
  capture::Overrides ov{{"fluid.grid", "{nx: " + std::to_string(int(g[0])) + ", ny: " + std::to_string(int(g[1])) +
                                           ", nz: " + std::to_string(int(g[2])) + "}"},
                        {"fluid.kernel.bandwidth", a["sigma"]}};
  if (!a["sampling"].empty()) ov.push_back({"fluid.kernel.sampling", a["sampling"]});
  const std::string work = (std::filesystem::path(a["work"]) / "capture_bench.yaml").string();
  capture::FrozenFlow flow(capture::loadCase(kCase, ov, work));
  std::printf("# grid %s sigma %s sampling %s: spin-up %d steps, %.1f s, pressure drop %.2f Pa\n", a["grid"].c_str(),
              a["sigma"].c_str(), a["sampling"].empty() ? "(default)" : a["sampling"].c_str(), flow.spinUp().steps,
              flow.spinUp().seconds, flow.solver().pressureDrop());
  const auto grain = flow.grains().at(0);
  const double alpha = 4.0 / 3.0 * M_PI * std::pow(grain.r, 3) / std::pow(20e-6, 3);  // cubic array of 20 um
  const double projected = M_PI * grain.r * grain.r / flow.crossSection();
  std::printf("# cell models at solid fraction %.4f; fraction = eta * pi a^2 / L^2 = eta * %.4f\n", alpha, projected);
  std::printf("# %8s %8s %6s %10s %10s %10s %10s %10s %8s %10s %8s %6s %6s\n", "d_p", "R", "St", "Happel", "Kuwabara",
              "1.5AsR^2", "stream", "coupled", "cpl/str", "ring s/c", "unfin", "ppc", "sec");
  const double mu = flow.config().fluidConfigure.fluid().viscosity();
  const double U = flow.config().fluidConfigure.fluid().inlet_velocity();
  for (double rho : list(a["density"]))
    for (double dp : list(a["dp"])) {
      capture::Overrides o2 = ov;
      o2.push_back({"dem.particle_diameter", num(dp)});
      o2.push_back({"materials.particle.density", num(rho)});
      const orch::RunConfig rc = capture::loadCase(kCase, o2, work);
      const double R = dp / (2 * grain.r);
      const double St = rho * dp * dp / (18 * mu) * U / grain.r;
      capture::StartSquare sq;
      sq.halfWidth = std::stod(a["half"]);
      sq.nPerSide = std::stoi(a["n"]);
      capture::Capture s, c;
      if (a["streamlines"] == "1") s = capture::streamlines(flow, sq, 0.5 * dp);
      if (a["coupled"] == "1") {
        const auto forces = a["forces"] == "drag"       ? capture::FluidForces::DragOnly
                            : a["forces"] == "pressure" ? capture::FluidForces::Pressure
                                                        : capture::FluidForces::PressureAndViscous;
        c = capture::coupled(flow, rc.demConfigure, sq, 2e-4, forces);  // this d_p and density on the same flow
      }
      const double eH = fluid::theory::interceptionEfficiency(fluid::theory::CellModel::Happel, alpha, R);
      const double eK = fluid::theory::interceptionEfficiency(fluid::theory::CellModel::Kuwabara, alpha, R);
      const double e0 = 1.5 * fluid::theory::happelAs(alpha) * R * R;
      std::printf("  %8.3g %8.4f %6.3g %10.5f %10.5f %10.5f %10.5f %10.5f %8.3f %4zu/%-4zu %8zu %6zu %6.1f\n", dp, R, St,
                  eH * projected, eK * projected, e0 * projected, s.fraction, c.fraction,
                  s.fraction > 0 ? c.fraction / s.fraction : 0.0, s.ringCaptured, c.ringCaptured,
                  s.unfinished + c.unfinished, c.particleContacts, s.seconds + c.seconds);
      std::fflush(stdout);
    }
  return 0;
}
