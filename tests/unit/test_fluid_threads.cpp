// The fluid's threads (issue 11, item 2; fluid_service/src/Team.hpp): every loop runs over
// fixed chunks whose arithmetic does not depend on the thread that runs it, and sums add
// the chunks in order, so a coupled fluid step gives the same bits for 1, 2 and 3 threads
// whatever shares the threads take.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "FluidCase.hpp"
#include "cfddem/fluid/FluidService.hpp"
#include "ParticleCloud.hpp"
#include "cfddem/fluid/PressureSolver.hpp"
#include "RunConfig.hpp"
#include "cfddem/fluid/Team.hpp"
#include "TestSupport.hpp"

using namespace cfddem;
using namespace cfddem::fluid;

namespace {
// n terms of random sign over 30 orders of magnitude: any other order of addition changes
// the low bits of their sum.
std::vector<double> spreadTerms(size_t n, unsigned seed) {
  std::vector<double> v(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> e(-15.0, 15.0), s(-1.0, 1.0);
  for (double& x : v) x = s(rng) * std::pow(10.0, e(rng));
  return v;
}
}  // namespace

TEST(FluidThreads, TeamVisitsEveryChunkOnceAndSumsInChunkOrder) {
  const size_t n = 10007, chunk = 97;
  const std::vector<double> v = spreadTerms(n, 5);
  // The reference: chunk totals in index order, added in chunk order.
  double ref = 0;
  for (size_t lo = 0; lo < n; lo += chunk) {
    double t = 0;
    for (size_t c = lo; c < std::min(n, lo + chunk); ++c) t += v[c];
    ref += t;
  }
  for (int threads : {1, 2, 3, 7}) {
    Team team;
    team.setThreads(threads);
    std::vector<int> visits(n, 0);
    for (int rep = 0; rep < 50; ++rep) {  // the shares change as the team learns its speeds
      const double sum = team.rangeSum<1>(n, chunk, [&](size_t lo, size_t hi) {
        double t = 0;
        for (size_t c = lo; c < hi; ++c) {
          t += v[c];
          if (rep == 0) ++visits[c];
        }
        return std::array<double, 1>{t};
      })[0];
      ASSERT_EQ(sum, ref) << threads << " threads, repetition " << rep;
    }
    for (size_t c = 0; c < n; ++c) ASSERT_EQ(visits[c], 1) << "index " << c << " with " << threads << " threads";
  }
}

TEST(FluidThreads, ARegionsLoopsAndSumsAreThoseOutsideItAndSingleRunsOnce) {
  // Team::region: the loops inside one OpenMP region end in barriers instead of joins;
  // each must still visit every chunk once, after the loop before it has finished, and
  // return to every thread the sum the loop outside a region gives.
  const size_t n = 10007, chunk = 97;
  const std::vector<double> v = spreadTerms(n, 7);
  for (int threads : {1, 2, 3, 7}) {  // 7 threads on this 2-core machine: the barrier's yield path
    Team team;
    team.setThreads(threads);
    // Each chunk sums the values half the array away: written by another thread's chunks.
    const auto sumOf = [&](const std::vector<double>& x) {
      return team.rangeSum<1>(n, chunk, [&](size_t lo, size_t hi) {
        double t = 0;
        for (size_t c = lo; c < hi; ++c) t += x[(c + n / 2) % n];
        return std::array<double, 1>{t};
      })[0];
    };
    const double ref = sumOf(v);
    std::vector<double> w(n, 0.0);
    std::vector<int> visits(n, 0);
    std::vector<int> bad(static_cast<size_t>(Team::kMaxThreads) * 16, 0);  // a cache line per thread
    int singles = 0;
    team.region(2 * n / chunk + 2, [&] {
      for (int rep = 0; rep < 20; ++rep) {
        // w = v with the sign of the repetition; the next loop reads neighbours' values
        // written by another thread's chunks in this one (a missing barrier shows).
        team.range(n, chunk, [&](size_t lo, size_t hi) {
          for (size_t c = lo; c < hi; ++c) {
            w[c] = rep % 2 ? -v[c] : v[c];
            if (rep == 0) ++visits[c];
          }
        });
        const double got = sumOf(w);
        team.single([&] { ++singles; });
        const double want = rep % 2 ? -ref : ref;  // negation is exact: the sum of -w is -(sum of w)
        if (got != want) bad[static_cast<size_t>(Team::thread()) * 16] += 1;  // checked below, outside
      }
    });
    for (size_t c = 0; c < n; ++c) ASSERT_EQ(visits[c], 1) << "index " << c << " with " << threads << " threads";
    for (int t = 0; t < threads; ++t)
      EXPECT_EQ(bad[static_cast<size_t>(t) * 16], 0) << "sums that differ on thread " << t << " of " << threads;
    EXPECT_EQ(singles, 20) << threads << " threads";
    EXPECT_EQ(sumOf(v), ref) << "the team after its region, " << threads << " threads";
  }
}

TEST(FluidThreads, ATeamCalledInsideAnotherParallelRegionStillVisitsEveryChunk) {
  // Nested OpenMP regions are inactive by default: a loop of a 2-thread team called from a
  // caller's parallel region would get one thread and run only the first thread's share.
  const size_t n = 5003, chunk = 61;
  double ref = 0;
  for (size_t lo = 0; lo < n; lo += chunk) {
    double t = 0;
    for (size_t c = lo; c < std::min(n, lo + chunk); ++c) t += static_cast<double>(c);
    ref += t;
  }
  std::vector<double> got(2 * 16, -1.0);  // a cache line per caller thread
#pragma omp parallel num_threads(2)
  {
    Team team;
    team.setThreads(2);
    const double s = team.rangeSum<1>(n, chunk, [&](size_t lo, size_t hi) {
      double t = 0;
      for (size_t c = lo; c < hi; ++c) t += static_cast<double>(c);
      return std::array<double, 1>{t};
    })[0];
    got[static_cast<size_t>(omp_get_thread_num()) * 16] = s;
  }
  EXPECT_EQ(got[0], ref);
  EXPECT_EQ(got[16], ref);
}

namespace {
// A pressure system with random conductances, large enough (34,848 cells) for the solver
// to share its finest level between threads; periodic z with 33 planes gives the slab
// colouring an odd slab count (9 slabs of 4 or fewer), so the wrap slab takes the third colour.
std::vector<double> solvePressure(int threads, bool periodicZ, int* iterations, bool singular = false) {
  const int nx = 33, ny = 32, nz = 33;
  PressureSolver s;
  s.resize(nx, ny, nz, false, true, periodicZ);
  s.setThreads(threads);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (double& v : s.cx()) v = u(rng);
  for (double& v : s.cy()) v = u(rng);
  for (double& v : s.cz()) v = u(rng);
  for (double& v : s.dirichlet()) v = singular ? 0.0 : 0.05 * u(rng);
  std::vector<double> b(static_cast<size_t>(nx) * ny * nz), p(b.size(), 0.0);
  for (double& v : b) v = u(rng) - 1.25;
  if (singular) {  // no fixed pressure: a right-hand side of zero sum (compatible)
    double mean = 0;
    for (double v : b) mean += v / static_cast<double>(b.size());
    for (double& v : b) v -= mean;
  }
  s.rebuild();
  const LinearStats st = s.solve(p, b, 1e-10, 0.0, 200);
  *iterations = st.iterations;
  EXPECT_LE(st.finalResidual, 1e-10);
  return p;
}
}  // namespace

TEST(FluidThreads, PressureSolveIsBitIdenticalForEveryThreadCount) {
  for (bool periodicZ : {false, true}) {
    int it1 = 0;
    const std::vector<double> p1 = solvePressure(1, periodicZ, &it1);
    EXPECT_GT(it1, 0);
    EXPECT_LT(it1, 60) << "the slab-coloured smoother should keep the multigrid CG fast";
    for (int threads : {2, 3}) {
      int it = 0;
      const std::vector<double> p = solvePressure(threads, periodicZ, &it);
      EXPECT_EQ(it, it1);
      for (size_t c = 0; c < p.size(); ++c)
        ASSERT_EQ(p[c], p1[c]) << "cell " << c << ", " << threads << " threads, periodic z " << periodicZ;
    }
  }
}

TEST(FluidThreads, ASingularPressureSolveIsBitIdenticalForEveryThreadCount) {
  // No fixed-pressure face: the solve removes the mean of r, z and p (its other path).
  int it1 = 0;
  const std::vector<double> p1 = solvePressure(1, false, &it1, true);
  EXPECT_GT(it1, 0);
  for (int threads : {2, 3}) {
    int it = 0;
    const std::vector<double> p = solvePressure(threads, false, &it, true);
    EXPECT_EQ(it, it1);
    for (size_t c = 0; c < p.size(); ++c) ASSERT_EQ(p[c], p1[c]) << "cell " << c << ", " << threads << " threads";
  }
}

TEST(FluidThreads, AThreadCountBeyondTheTeamIsRefusedNamingTheKey) {
  orch::RunConfig rc = orch::loadRunConfig(test::sourceDir() + "/configs/study.yaml");
  protocol::pb::Configure c = rc.fluidConfigure;
  c.mutable_fluid()->set_threads(static_cast<uint32_t>(Team::kMaxThreads) + 1);
  Grid grid;
  std::vector<Sphere> grains;
  FluidParams prm;
  try {
    buildFromSetup(c, grid, grains, prm);
    FAIL() << "a thread count above the team's limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.solver.threads: expected 1..256, got 257"), std::string::npos)
        << e.what();
  }
}

namespace {
struct CoupledState {
  std::vector<double> p, eps, u[3], sampleU, sampleG, sampleS;
  double pressureDrop = 0;
};

// The study's box and grid (configs/study.yaml, 24 x 24 x 80) with a cloud of particles that
// moves every step (eps, the drag sources and the pressure hierarchy change each step).
CoupledState runCoupled(int threads, int steps) {
  const protocol::pb::Configure c = test::fluidConfigure(test::sourceDir() + "/configs/study.yaml", threads);
  FluidSolver s;
  test::setUpFluid(s, c);
  test::ParticleCloud cloud(300, 3);
  const double dt = c.dt_fluid();
  for (int step = 0; step < steps; ++step) {
    s.setParticles(cloud.size(), cloud.ids.data(), cloud.x.data(), cloud.v.data(), cloud.r.data(), cloud.drag.data(),
                   dt);
    s.step(dt);
    cloud.move(20.0 * dt);
  }
  CoupledState out;
  out.p = s.pressure();
  out.eps = s.voidFraction();
  for (int d = 0; d < 3; ++d) out.u[d] = s.velocity(d);
  std::vector<double> eps, beta;
  s.sample(out.sampleU, out.sampleG, eps, beta, &out.sampleS);
  out.pressureDrop = s.pressureDrop();
  return out;
}

void expectSame(const std::vector<double>& a, const std::vector<double>& b, const char* what, int threads) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t c = 0; c < a.size(); ++c) ASSERT_EQ(a[c], b[c]) << what << " [" << c << "], " << threads << " threads";
}
}  // namespace

TEST(FluidThreads, CoupledStepsOnTheStudyBoxAreBitIdenticalForOneTwoAndThreeThreads) {
  const int steps = 12;
  const CoupledState one = runCoupled(1, steps);
  ASSERT_GT(one.pressureDrop, 0.0);
  double epsMin = 1.0;
  for (double e : one.eps) epsMin = std::min(epsMin, e);
  ASSERT_LT(epsMin, 0.999) << "the particle cloud should show in the void fraction";
  for (int threads : {2, 3}) {
    const CoupledState t = runCoupled(threads, steps);
    expectSame(t.p, one.p, "p", threads);
    expectSame(t.eps, one.eps, "eps", threads);
    for (int d = 0; d < 3; ++d) expectSame(t.u[d], one.u[d], "u", threads);
    expectSame(t.sampleU, one.sampleU, "sampled u", threads);
    expectSame(t.sampleG, one.sampleG, "sampled grad p", threads);
    expectSame(t.sampleS, one.sampleS, "sampled div tau", threads);
    EXPECT_EQ(t.pressureDrop, one.pressureDrop);
  }
}
