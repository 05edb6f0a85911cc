// fluid.coupling_mode one_way_frozen (FluidService.cpp): the fluid solves the clean-bed flow
// once at configure and the windows only sample that frozen field. Checked here: the frozen
// field equals the clean-bed field a two-way service reaches with no particles after the
// same steps, it does not change between windows whatever the particles do, the samples
// handed to the DEM are that field at the particles (eps = 1, no feedback), and through the
// real services particles inserted at rest are carried onto the grain by it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cfddem/fluid/FluidService.hpp"
#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"

using namespace cfddem;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string tinyCase() { return test::sourceDir() + "/tests/integration/cases/study_tiny.yaml"; }

struct Field {
  std::vector<double> u[3], p, eps;
};
Field fieldOf(const fluid::FluidSolver& s) {
  Field f;
  for (int d = 0; d < 3; ++d) f.u[d] = s.velocity(d);
  f.p = s.pressure();
  f.eps = s.voidFraction();
  return f;
}
double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}
double maxAbs(const std::vector<double>& a) {
  double m = 0;
  for (double x : a) m = std::max(m, std::fabs(x));
  return m;
}
}  // namespace

TEST(OneWayFrozen, FieldIsTheSpunUpCleanBedAndDoesNotChangeBetweenWindows) {
  // The tiny study case, one-way: spin-up with dt = 1e-7 (the reference below steps the same).
  test::TempDir dir("one-way-unit");
  const std::string cfg = dir / "oneway.yaml";
  test::writeCase(tinyCase(),
                  {{"fluid.coupling_mode", "one_way_frozen"}, {"fluid.spinup", "{tolerance: 1.0e-5, dt: 1.0e-7}"}}, cfg);
  const auto rc = orch::loadRunConfig(cfg);
  const protocol::pb::Configure& fc = rc.fluidConfigure;
  ASSERT_EQ(fc.fluid().coupling_mode(), v1::COUPLING_MODE_ONE_WAY_FROZEN);
  fluid::FluidService svc;
  protocol::pb::ConfigureDone done;
  svc.configure(fc, done);
  ASSERT_TRUE(svc.frozen());
  const auto spin = svc.spinUp();
  std::printf("spin-up: %d steps, change %.3g, %.2f s\n", spin.steps, spin.change, spin.seconds);
  EXPECT_TRUE(spin.converged);
  EXPECT_LT(spin.change, 1e-5);
  EXPECT_GT(spin.steps, 10);
  bool logged = false;
  // A converged spin-up is a note (information), not a warning.
  for (const auto& w : done.notes()) logged = logged || w.find("clean-bed spin-up steady after") != std::string::npos;
  for (const auto& w : done.warnings()) EXPECT_EQ(w.find("clean-bed spin-up"), std::string::npos) << w;
  EXPECT_TRUE(logged) << "the spin-up is written to the log";
  const Field frozen = fieldOf(*svc.solver());

  // Reference: the same setup two-way, dt_fluid = the spin-up dt, advanced with no particles
  // for as many steps: the clean-bed field.
  protocol::pb::Configure two = fc;
  two.set_dt_fluid(fc.fluid().spinup_dt());
  two.mutable_fluid()->set_coupling_mode(cfddem::v1::COUPLING_MODE_TWO_WAY);
  two.mutable_fluid()->set_spinup_max_steps(0);  // no spin-up of its own: stepped below
  fluid::FluidService ref;
  protocol::pb::ConfigureDone refDone;
  ref.configure(two, refDone);
  for (int n = 0; n < spin.steps; ++n) {
    protocol::pb::Advance a;
    a.set_window(static_cast<uint64_t>(n));
    protocol::pb::AdvanceDone out;
    ref.advance(a, out);
  }
  const Field clean = fieldOf(*ref.solver());
  const double umax = maxAbs(clean.u[2]), pmax = maxAbs(clean.p);
  EXPECT_GT(umax, 0.5);  // faster than the inlet in the throat
  for (int d = 0; d < 3; ++d) EXPECT_LE(maxDiff(frozen.u[d], clean.u[d]), 1e-12 * umax) << "component " << d;
  EXPECT_LE(maxDiff(frozen.p, clean.p), 1e-12 * pmax);
  EXPECT_EQ(maxDiff(frozen.eps, std::vector<double>(frozen.eps.size(), 1.0)), 0.0) << "clean bed: eps = 1";

  // Windows with particles (moving, with drag): the field does not change; the samples are
  // the frozen field at the particles (the reference samples its identical field there).
  const std::vector<uint64_t> ids{7, 8, 9};
  const std::vector<double> x{10e-6, 10e-6, 15e-6, 4e-6, 12e-6, 24.4e-6, 16e-6, 3e-6, 40e-6};
  const std::vector<double> v{0, 0, 0.4, 0.1, 0, 0.2, 0, 0, 0}, r{0.5e-6, 0.5e-6, 0.5e-6};
  const std::vector<double> drag{0, 0, 1e-8, 0, 0, 2e-8, 0, 0, 3e-8};
  ref.solver()->setParticlesFrozen(ids.size(), ids.data(), x.data(), v.data(), r.data());
  std::vector<double> us, gs, es, bs, ts;
  ref.solver()->sample(us, gs, es, bs, &ts);
  for (uint64_t w = 0; w < 5; ++w) {
    protocol::pb::Advance a;
    a.set_window(w);
    auto* ps = a.mutable_particles();
    for (size_t i = 0; i < ids.size(); ++i) {
      ps->add_id(ids[i]);
      ps->add_radius(r[i]);
      for (int q = 0; q < 3; ++q) {
        ps->add_position(x[3 * i + q]);
        ps->add_velocity(v[3 * i + q]);
        ps->add_mean_drag(drag[3 * i + q]);
      }
    }
    protocol::pb::AdvanceDone out;
    svc.advance(a, out);
    const Field now = fieldOf(*svc.solver());
    for (int d = 0; d < 3; ++d) EXPECT_EQ(maxDiff(now.u[d], frozen.u[d]), 0.0) << "window " << w;
    EXPECT_EQ(maxDiff(now.p, frozen.p), 0.0) << "window " << w;
    EXPECT_EQ(maxDiff(now.eps, frozen.eps), 0.0) << "window " << w;
    const auto& s = out.samples();
    ASSERT_EQ(s.velocity_size(), 9);
    ASSERT_EQ(s.void_fraction_size(), 3);
    for (int i = 0; i < 9; ++i) {
      EXPECT_EQ(s.velocity(i), us[static_cast<size_t>(i)]) << i;
      EXPECT_EQ(s.pressure_gradient(i), gs[static_cast<size_t>(i)]) << i;
      // fluid.particle_forces defaults to pressure_and_viscous: div tau goes to the DEM too.
      ASSERT_EQ(s.stress_divergence_size(), 9);
      EXPECT_EQ(s.stress_divergence(i), ts[static_cast<size_t>(i)]) << i;
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(s.void_fraction(i), es[static_cast<size_t>(i)]);
      EXPECT_NEAR(s.void_fraction(i), 1.0, 1e-12) << "no particle feedback (kernel weights sum to 1)";
      EXPECT_EQ(s.drag_coefficient(i), bs[static_cast<size_t>(i)]);
      EXPECT_GT(s.drag_coefficient(i), 0.0);
    }
    EXPECT_GT(s.velocity(2), 0.2) << "the particle upstream of the grain is in the approach flow";
    double exchanged = 1;
    for (const auto& sc : out.diagnostics().scalars())
      if (sc.name() == "momentum_exchanged_z") exchanged = sc.value();
    EXPECT_EQ(exchanged, 0.0) << "one-way: the particles give the fluid no momentum";
  }
}

TEST(OneWayFrozen, RealServicesCarryParticlesInsertedAtRestOntoTheGrain) {
  // Particles inserted at rest 10 um upstream of the grain move only through the samples of
  // the frozen field; fluid snapshots at different windows hold the same field.
  test::TempDir dir("one-way-run");
  const std::string cfg = dir / "oneway.yaml";
  test::writeCase(tinyCase(),
                  {{"fluid.coupling_mode", "one_way_frozen"},
                   {"fluid.spinup", "{tolerance: 1.0e-6, dt: 2.0e-7}"},
                   {"run.end_time", "6.0e-5"},
                   {"dem.insertion.total", "40"},
                   {"dem.insertion.end_time", "4.0e-6"},
                   {"dem.insertion.velocity", "[0.0, 0.0, 0.0]"},
                   {"output.snapshot_every_windows", "1000"},
                   {"output.plots", "false"},
                   {"output.picture_times", "<delete>"},
                   {"checkpoint.every_windows", "off"}},
                  cfg);
  const std::string out = dir / "run";
  auto r = test::runProcess({test::bin("orchestrator"), "run", cfg, "--out", out, "--quiet"}, 600s);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto s = nlohmann::json::parse(test::slurp(out + "/summary.json"));
  ASSERT_EQ(s["status"], "complete");
  const double gen = s["particles_generated"], dep = s["particles_deposited"], pen = s["particles_penetrated"];
  std::printf("one-way run: generated %g, deposited %g, penetrated %g\n", gen, dep, pen);
  EXPECT_EQ(gen, 40.0);
  EXPECT_GT(dep, 0.0) << "particles at rest reach the grain only through the fluid samples";
  EXPECT_GT(s["final_diagnostics"]["dem/kinetic_energy"].get<double>(), 0.0) << "particles move";
  // The spin-up is in the summary (issue 10, item 2), with the frozen field's pressure drop.
  ASSERT_TRUE(s.contains("fluid_spinup")) << s.dump(1);
  EXPECT_EQ(s["fluid_spinup"]["converged"], 1.0);
  EXPECT_GT(s["fluid_spinup"]["steps"].get<double>(), 10.0);
  EXPECT_EQ(s["fluid_spinup"]["pressure_drop"].get<double>(), s["final_diagnostics"]["fluid/pressure_drop"].get<double>());
  // The pressure drop is the same in every stored window.
  Hdf5File diag(out + "/diagnostics.h5", Hdf5File::Mode::ReadOnly);
  const auto dp = diag.read<double>("/fluid/pressure_drop");
  ASSERT_GT(dp.size(), 2u);
  for (double x : dp) EXPECT_EQ(x, dp.front());
  EXPECT_GT(dp.front(), 100.0);
  // Fluid snapshots at different windows: identical velocity and pressure.
  std::vector<std::string> snaps;
  for (const auto& e : fs::directory_iterator(out + "/snapshots")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fluid", 0) == 0 && e.path().extension() == ".h5") snaps.push_back(e.path().string());
  }
  std::sort(snaps.begin(), snaps.end());
  ASSERT_GE(snaps.size(), 2u);
  Hdf5File a(snaps.front(), Hdf5File::Mode::ReadOnly), b(snaps.back(), Hdf5File::Mode::ReadOnly);
  EXPECT_EQ(a.read<double>("/velocity"), b.read<double>("/velocity")) << snaps.front() << " vs " << snaps.back();
  EXPECT_EQ(a.read<double>("/pressure"), b.read<double>("/pressure"));
}

// Issue 10, item 2: with fluid.spinup in a two-way run, the fluid solves the clean-bed flow
// at configure (pseudo-time, before t = 0) and the coupled run starts from it: the first
// window's pressure drop is the developed clean-bed value within 1 %. Without it the flow
// starts impulsively from the uniform inlet velocity (window 1: ~1e5 Pa against ~5e2 Pa).
TEST(TwoWaySpinUp, TheCoupledRunStartsFromTheDevelopedCleanBedFlow) {
  test::TempDir dir("two-way-spinup");
  auto firstWindow = [&](bool spin, double& steady) {
    const std::string cfg = dir / (spin ? "spin.yaml" : "plain.yaml");
    if (spin) test::writeCase(tinyCase(), {{"fluid.spinup", "{tolerance: 1.0e-7, dt: 1.0e-7}"}}, cfg);
    else test::writeCase(tinyCase(), {}, cfg);
    const auto rc = orch::loadRunConfig(cfg);
    EXPECT_EQ(rc.fluidConfigure.fluid().coupling_mode(), v1::COUPLING_MODE_TWO_WAY);
    fluid::FluidService svc;
    protocol::pb::ConfigureDone done;
    svc.configure(rc.fluidConfigure, done);
    EXPECT_FALSE(svc.frozen());
    bool logged = false;
    for (const auto& w : done.notes())
      logged = logged || w.find("two_way: clean-bed spin-up steady after") != std::string::npos;
    EXPECT_EQ(logged, spin) << "the spin-up is written to the log when it runs";
    fluid::FluidSolver& s = *svc.solver();
    steady = s.pressureDrop();
    s.setParticles(0, nullptr, nullptr, nullptr, nullptr, nullptr);
    s.step(rc.fluidConfigure.dt_fluid());
    return s.pressureDrop();
  };
  double steady = 0, unused = 0;
  const double spun = firstWindow(true, steady), plain = firstWindow(false, unused);
  std::printf("window 1: %.3f Pa after the spin-up (its steady clean bed %.3f Pa); %.1f Pa without it\n", spun,
              steady, plain);
  EXPECT_GT(steady, 0.0);
  EXPECT_LT(std::fabs(spun - steady), 0.01 * steady);
  EXPECT_GT(std::fabs(plain - steady), 0.5 * steady) << "the check must be able to fail";
}
