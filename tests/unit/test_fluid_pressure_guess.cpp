// The final PISO corrector's initial pressure (issue 11, item 1; fluid_service/src/Piso.cpp,
// fluid.solver.pressure_guess_order): extrapolated in time from the last steps' final
// pressures it must meet the same tolerance in fewer iterations, cost less accuracy than a
// tenfold looser tolerance would, and survive a restart bit for bit (the history is part of
// the fluid's state).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "FluidCase.hpp"
#include "ParticleCloud.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "TestSupport.hpp"

using namespace cfddem;
using namespace cfddem::fluid;

namespace {
struct History {
  std::vector<double> p, u[3];
  std::vector<double> gradp;  // grad p sampled at the particles after the last step
  std::vector<double> pressureDrop;  // per step
  int pressureIterations = 0;
  double worstContinuity = 0;
};

// The study's box and grid (configs/study.yaml) from rest, with a cloud of particles that
// moves every step, so eps and the drag sources change each step.
void configure(FluidSolver& s, int order, double tolerance, double* dt) {
  protocol::pb::Configure c = test::fluidConfigure(test::sourceDir() + "/configs/study.yaml", 1);
  c.mutable_fluid()->set_pressure_guess_order(static_cast<uint32_t>(order));
  if (tolerance > 0) c.mutable_fluid()->set_pressure_tolerance(tolerance);
  test::setUpFluid(s, c);
  *dt = c.dt_fluid();
}

void advance(FluidSolver& s, test::ParticleCloud& cloud, double dt, int steps, History& out) {
  for (int n = 0; n < steps; ++n) {
    s.setParticles(cloud.size(), cloud.ids.data(), cloud.x.data(), cloud.v.data(), cloud.r.data(), cloud.drag.data(),
                   dt);
    const StepStats st = s.step(dt);
    out.pressureIterations += st.pressureIterations;
    out.worstContinuity = std::max(out.worstContinuity, st.continuityResidual);
    out.pressureDrop.push_back(s.pressureDrop());
    cloud.move(dt);
  }
  out.p = s.pressure();
  for (int d = 0; d < 3; ++d) out.u[d] = s.velocity(d);
  std::vector<double> su, eps, beta;
  s.sample(su, out.gradp, eps, beta);
}

History runCase(int order, double tolerance, int steps) {
  FluidSolver s;
  double dt = 0;
  configure(s, order, tolerance, &dt);
  test::ParticleCloud cloud(300, 3);
  History out;
  advance(s, cloud, dt, steps, out);
  return out;
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t c = 0; c < a.size(); ++c) m = std::max(m, std::fabs(a[c] - b[c]));
  return m;
}
}  // namespace

TEST(FluidPressureGuess, ExtrapolatedGuessMeetsTheSameToleranceInFewerIterations) {
  const int steps = 60;
  const History previous = runCase(0, 0.0, steps);  // the previous corrector's pressure (OpenFOAM's)
  const History linear = runCase(1, 0.0, steps);
  const History quadratic = runCase(2, 0.0, steps);
  // The references: converged far below the tolerance, and the previous practice with the
  // tolerance ten times looser (1e-5 against the study's 1e-6).
  const History tight = runCase(0, 1e-11, steps);
  const History loose = runCase(0, 1e-5, steps);
  std::printf("pressure iterations over %d steps: previous %d, linear %d, quadratic %d (tight %d, loose %d)\n", steps,
              previous.pressureIterations, linear.pressureIterations, quadratic.pressureIterations,
              tight.pressureIterations, loose.pressureIterations);
  EXPECT_LT(linear.pressureIterations, previous.pressureIterations);
  EXPECT_LT(quadratic.pressureIterations, previous.pressureIterations);
  // Accuracy, against the tight solve. A guess only moves where inside the tolerance the
  // solve ends. The previous corrector's guess starts far away (its iterations end well
  // below the tolerance), the extrapolated one near, so it ends nearer the tolerance:
  // - the velocities and the continuity residual must stay closer to the tight solve than
  //   the previous practice with a tenfold looser tolerance, and so must the pressure drop
  //   of every step.
  // - The pressure field and grad p at the particles are printed, not bounded: they end
  //   about as far from the tight solve as that looser solve does (measured: grad p 33 Pa/m
  //   off with the quadratic guess, 17 with the looser tolerance, 2 with the previous guess,
  //   of about 1e7 Pa/m), which is why the option is not the default (FluidSetupFactory.cpp).
  auto dropRelative = [&](const History& h) {
    double m = 0;
    for (int n = 0; n < steps; ++n)
      m = std::max(m, std::fabs(h.pressureDrop[n] - tight.pressureDrop[n]) / std::fabs(tight.pressureDrop[n]));
    return m;
  };
  auto uDistance = [&](const History& h) {
    double m = 0;
    for (int d = 0; d < 3; ++d) m = std::max(m, maxAbsDiff(h.u[d], tight.u[d]));
    return m;
  };
  for (const auto& [name, h] : {std::pair<const char*, const History*>{"previous", &previous}, {"linear", &linear},
                                {"quadratic", &quadratic}, {"loose", &loose}})
    std::printf("%-9s max |u - u_tight| %.3e m/s, max |drop - drop_tight| / drop_tight %.3e (last step %+.3e Pa), "
                "max |p - p_tight| %.3e Pa, max |grad p - tight| at the particles %.3e Pa/m, worst continuity residual %.3e\n",
                name, uDistance(*h), dropRelative(*h), h->pressureDrop.back() - tight.pressureDrop.back(),
                maxAbsDiff(h->p, tight.p), maxAbsDiff(h->gradp, tight.gradp), h->worstContinuity);
  for (const History* h : {&linear, &quadratic}) {
    EXPECT_LT(dropRelative(*h), dropRelative(loose));
    EXPECT_LT(uDistance(*h), uDistance(loose));
    EXPECT_LT(h->worstContinuity, loose.worstContinuity);
  }
}

TEST(FluidPressureGuess, AStateWrittenMidRunContinuesBitForBit) {
  // 5 steps, the state written, 6 more; against a solver that reads that state and runs the
  // same 6 steps. With the pressure history in the state the two end in the same bits.
  const int before = 5, after = 6;
  FluidSolver a;
  double dt = 0;
  configure(a, 2, 0.0, &dt);
  test::ParticleCloud cloud(300, 3);
  History ra;
  advance(a, cloud, dt, before, ra);
  test::TempDir tmp("pressure_guess");
  const std::string path = tmp / "state.h5";
  {
    Hdf5File f(path, Hdf5File::Mode::Create);
    a.writeState(f);
  }
  test::ParticleCloud cloudB = cloud;
  History rest;
  advance(a, cloud, dt, after, rest);

  FluidSolver b;
  configure(b, 2, 0.0, &dt);
  {
    Hdf5File f(path, Hdf5File::Mode::ReadOnly);
    b.readState(f);
  }
  History rb;
  advance(b, cloudB, dt, after, rb);
  ASSERT_EQ(rb.p.size(), rest.p.size());
  for (size_t c = 0; c < rest.p.size(); ++c) ASSERT_EQ(rb.p[c], rest.p[c]) << "p[" << c << "]";
  for (int d = 0; d < 3; ++d)
    for (size_t c = 0; c < rest.u[d].size(); ++c) ASSERT_EQ(rb.u[d][c], rest.u[d][c]) << "u" << d << "[" << c << "]";
  EXPECT_EQ(rb.pressureIterations, rest.pressureIterations);
}
