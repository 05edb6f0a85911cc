// Adhesive micron particles in a liquid (docs/physics.md §1, "Lubrication" and "Adhesive
// rolling resistance"): the squeeze film against Brenner's asymptote and its closing time,
// stability at a film far stiffer than the step, a restart across a film, and the threshold of
// the adhesive contact's own rolling resistance. Label physics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "RunConfig.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/dem/DemSystem.hpp"
#include "cfddem/models/ContactKernels.hpp"

using namespace cfddem;
using namespace cfddem::dem;
namespace pb = ::cfddem::v1;

namespace {

constexpr double kMu = 1.467e-3;  // Pa s, the study's likelier viscosity
constexpr double kA = 0.5e-6;     // particle radius (m)

/// The physics tests' DEM case (fully periodic box, no gravity) with hertz contacts without
/// damping or friction and the reynolds film between h_min and h_max.
pb::Configure filmSetup(double hMin, double hMax) {
  static const orch::RunConfig rc = orch::loadRunConfig(test::sourceDir() + "/tests/physics/cases/dem_base.yaml");
  pb::Configure c = rc.demConfigure;
  auto* d = c.mutable_dem();
  for (int f = 0; f < 6; ++f) d->mutable_domain()->set_particle_boundary(f, pb::BOUNDARY_KIND_PERIODIC);
  *d->mutable_gravity() = pb::Vec3{};
  auto* m = d->mutable_contact();
  m->set_normal("hertz");
  m->set_damping("none");
  m->set_tangential("none");
  m->set_rolling("none");
  m->set_lubrication("reynolds");
  m->set_lubrication_min_gap(hMin);
  m->set_lubrication_max_gap(hMax);
  m->set_lubrication_viscosity(kMu);
  return c;
}

/// One sphere above the wall plane z = 2 um at the surface gap h0, pushed towards it by F.
struct PlaneApproach {
  DemSystem s;
  double F;
  PlaneApproach(pb::Configure c, double h0, double F_, double v0 = 0.0) : s([&] {
      c.mutable_dem()->add_wall_planes_z(2e-6);
      return c;
    }()), F(F_) {
    s.addParticle({10e-6, 10e-6, 2e-6 + kA + h0}, {0, 0, -v0});
    const double V = 4.0 / 3.0 * M_PI * kA * kA * kA;
    s.setUniformFluid(0.0, {}, {0.0, 0.0, F / V});  // -V grad p = (0, 0, -F)
  }
  double gap() const { return s.positions()[0].z - 2e-6 - kA; }
  double approach() const { return -s.velocities()[0].z; }
};

}  // namespace

TEST(DemLiquid, ASpherePushedAtAPlaneApproachesAtBrennersVelocity) {
  // Brenner (1961) to leading order in h/a: a sphere of radius a pushed at a plane by F through
  // the film moves at v = F h / (6 pi mu a^2) (its inertia is negligible: m h / (6 pi mu a^2)
  // is 1e-8 s here against h / v = 7e-6 s). Checked as the gap closes through 100 .. 5 nm.
  const double F = 1e-9, c = 6 * M_PI * kMu * kA * kA;
  PlaneApproach p(filmSetup(1e-9, 0.25e-6), 0.2e-6, F);
  std::vector<double> marks{100e-9, 50e-9, 20e-9, 10e-9, 5e-9};
  size_t next = 0;
  for (int k = 0; k < 2000000 && next < marks.size(); ++k) {
    p.s.run(1);
    if (p.gap() <= marks[next]) {
      const double h = p.gap(), expected = F * h / c;
      std::printf("h %.4g m: v %.6g m/s, F h / (6 pi mu a^2) %.6g m/s\n", h, p.approach(), expected);
      EXPECT_NEAR(p.approach() / expected, 1.0, 0.02) << "h = " << h;
      ++next;
    }
  }
  EXPECT_EQ(next, marks.size()) << "the gap did not close to 5 nm";
}

TEST(DemLiquid, TwoEqualSpheresSqueezeAtTheReducedRadiusLaw) {
  // Two equal spheres pressed together with F each: their relative dynamics is
  // m* dv/dt = F - beta v, m* = m/2, beta = 6 pi mu R*^2 / h with R* = a/2, so they close at
  // v_rel = F h / (6 pi mu (a/2)^2), four times the sphere-plane speed at the same F and h.
  const double F = 1e-9, c = 6 * M_PI * kMu * (0.5 * kA) * (0.5 * kA);
  DemSystem s(filmSetup(1e-9, 0.25e-6));
  const double h0 = 0.2e-6;
  s.addParticle({10e-6 - kA - 0.5 * h0, 10e-6, 10e-6}, {});
  s.addParticle({10e-6 + kA + 0.5 * h0, 10e-6, 10e-6}, {});
  std::vector<std::pair<uint64_t, FluidAction>> push;
  push.push_back({s.ids()[0], FluidAction{0.0, {}, {F, 0, 0}}});
  push.push_back({s.ids()[1], FluidAction{0.0, {}, {-F, 0, 0}}});
  s.setFluid(push);
  std::vector<double> marks{100e-9, 20e-9, 5e-9};
  size_t next = 0;
  for (int k = 0; k < 2000000 && next < marks.size(); ++k) {
    s.run(1);
    const double h = norm(s.positions()[1] - s.positions()[0]) - 2 * kA;
    if (h <= marks[next]) {
      const double v = s.velocities()[0].x - s.velocities()[1].x, expected = F * h / c;
      std::printf("pair h %.4g m: v_rel %.6g m/s, F h / (6 pi mu (a/2)^2) %.6g m/s\n", h, v, expected);
      EXPECT_NEAR(v / expected, 1.0, 0.02) << "h = " << h;
      ++next;
    }
  }
  EXPECT_EQ(next, marks.size());
}

TEST(DemLiquid, TheGapClosesInTheAnalyticTime) {
  // dh/dt = -F h / c with c = 6 pi mu a^2 (the quasi-steady law above): the gap falls from h0
  // to h1 in t = (c / F) ln(h0 / h1). Started at its quasi-steady speed F h0 / c; h1 = h_min.
  const double F = 2e-9, c = 6 * M_PI * kMu * kA * kA, h0 = 0.2e-6, hMin = 2e-9;
  PlaneApproach p(filmSetup(hMin, 0.25e-6), h0, F, F * h0 / c);
  uint64_t steps = 0;
  while (p.gap() > hMin && steps < 5000000) {
    p.s.run(1);
    ++steps;
  }
  const double t = static_cast<double>(steps) * p.s.dt(), expected = c / F * std::log(h0 / hMin);
  std::printf("closing time %.6g s, (c / F) ln(h0 / h_min) %.6g s\n", t, expected);
  EXPECT_NEAR(t / expected, 1.0, 0.02);
}

TEST(DemLiquid, AFilmFarStifferThanTheStepStaysStable) {
  // h_min = 0.01 nm: near contact the film's relaxation time m h_min / c is 1/90 of the DEM
  // step. The implicit update never reverses the approach and the sphere arrives at the plane
  // at the regularised speed F h_min / c, far below the 0.5 m/s it starts with.
  const double F = 1e-7, hMin = 1e-11, c = 6 * M_PI * kMu * kA * kA;
  PlaneApproach p(filmSetup(hMin, 0.25e-6), 20e-9, F, 0.5);
  double vmin = 1e300;
  int k = 0;
  for (; k < 1000000 && p.gap() > 0.5 * hMin; ++k) {
    p.s.run(1);
    ASSERT_TRUE(std::isfinite(p.approach()));
    vmin = std::min(vmin, p.approach());
  }
  ASSERT_LT(p.gap(), 0.5 * hMin) << "did not arrive after " << k << " steps";
  EXPECT_GE(vmin, 0.0) << "the film reversed the approach";
  std::printf("arrival after %d steps at %.4g m/s; F h_min / c = %.4g m/s\n", k, p.approach(), F * hMin / c);
  EXPECT_NEAR(p.approach() / (F * hMin / c), 1.0, 0.05) << "arrives at the regularised speed";
}

TEST(DemLiquid, ARestartAcrossAFilmContinuesBitIdentically) {
  // The film pairs of the last force pass are part of the state (the next run's first kick
  // applies them): a run stopped and restored mid-approach ends with the same bits as one that
  // went on (in the same two runs: each run starts and ends with a half-kick).
  test::TempDir dir("dem-film-restart");
  const double F = 1e-9;
  PlaneApproach straight(filmSetup(1e-9, 0.25e-6), 30e-9, F);
  PlaneApproach first(filmSetup(1e-9, 0.25e-6), 30e-9, F);
  straight.s.run(300);
  straight.s.run(400);
  first.s.run(300);
  {
    Hdf5File f(dir / "dem.h5", Hdf5File::Mode::Create);
    first.s.writeState(f);
  }
  PlaneApproach second(filmSetup(1e-9, 0.25e-6), 30e-9, F);
  {
    Hdf5File f(dir / "dem.h5", Hdf5File::Mode::ReadOnly);
    second.s.readState(f);
  }
  second.s.setUniformFluid(0.0, {}, {0.0, 0.0, F / (4.0 / 3.0 * M_PI * kA * kA * kA)});
  second.s.run(400);
  EXPECT_EQ(second.s.positions()[0].z, straight.s.positions()[0].z);
  EXPECT_EQ(second.s.velocities()[0].z, straight.s.velocities()[0].z);
}
