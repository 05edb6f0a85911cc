// The fluid's linear solvers on their own (issue 11, item 1): the pressure solver (CG under
// a single-precision multigrid V-cycle with wavefront Gauss-Seidel smoothing) and the
// momentum solver (Jacobi sweeps with a BiCGStab fallback) must meet the tolerance in the
// OpenFOAM-normalised residual of the solution they return, computed here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cfddem/fluid/PressureSolver.hpp"
#include "cfddem/fluid/Stencil7.hpp"

using namespace cfddem::fluid;

namespace {

// sum |b - A p| / (sum |A p - A pbar| + |b - A pbar|), pbar the mean of p (OpenFOAM's norm).
double pressureResidual(const PressureSolver& s, const std::vector<double>& p, const std::vector<double>& b) {
  std::vector<double> ap(p.size()), one(p.size(), 1.0), aone(p.size());
  s.apply(p, ap);
  s.apply(one, aone);
  double mean = 0;
  for (double v : p) mean += v;
  mean /= static_cast<double>(p.size());
  double r = 0, nf = 0;
  for (size_t c = 0; c < p.size(); ++c) {
    r += std::fabs(b[c] - ap[c]);
    nf += std::fabs(ap[c] - mean * aone[c]) + std::fabs(b[c] - mean * aone[c]);
  }
  return r / nf;
}

struct PressureCase {
  int nx, ny, nz;
  bool per[3];
  bool dirichletTop;  // fixed-pressure conductance on the top z layer (else singular)
};

void runPressureCase(const PressureCase& pc, unsigned seed) {
  PressureSolver s;
  s.resize(pc.nx, pc.ny, pc.nz, pc.per[0], pc.per[1], pc.per[2]);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> cond(0.5, 2.0), rhs(-1.0, 1.0);
  const int nx = pc.nx, ny = pc.ny, nz = pc.nz;
  // Interior faces (and the wrap faces of periodic axes, face 0) get conductances; the
  // boundary faces of non-periodic axes stay zero.
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i)
        if ((i > 0 && i < nx) || (pc.per[0] && i == 0)) s.cx()[(static_cast<size_t>(k) * ny + j) * (nx + 1) + i] = cond(rng);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i)
        if ((j > 0 && j < ny) || (pc.per[1] && j == 0)) s.cy()[(static_cast<size_t>(k) * (ny + 1) + j) * nx + i] = cond(rng);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if ((k > 0 && k < nz) || (pc.per[2] && k == 0)) s.cz()[(static_cast<size_t>(k) * ny + j) * nx + i] = cond(rng);
  const size_t n = static_cast<size_t>(nx) * ny * nz;
  if (pc.dirichletTop)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) s.dirichlet()[(static_cast<size_t>(nz - 1) * ny + j) * nx + i] = 2.0 * cond(rng);
  std::vector<double> b(n), p(n, 0.0);
  double mean = 0;
  for (double& v : b) mean += (v = rhs(rng));
  if (!pc.dirichletTop)
    for (double& v : b) v -= mean / static_cast<double>(n);  // compatible right-hand side
  s.rebuild();
  EXPECT_EQ(s.singular(), !pc.dirichletTop);
  const double tol = 1e-9;
  const LinearStats st = s.solve(p, b, tol, 0.0, 200);
  EXPECT_LE(st.finalResidual, tol);
  EXPECT_GT(st.iterations, 0);
  EXPECT_LT(st.iterations, 60) << "the multigrid preconditioner should keep CG well under 60 iterations";
  // The residual of the returned p, computed afresh (the recurrence's r may drift).
  EXPECT_LE(pressureResidual(s, p, b), 2 * tol);
  // A second solve from the solution stops at once (warm start).
  const LinearStats again = s.solve(p, b, tol, 0.0, 200);
  EXPECT_EQ(again.iterations, 0);
}

}  // namespace

TEST(FluidLinearSolvers, PressureMultigridCgMeetsTheNormalisedToleranceWithAFixedPressureFace) {
  runPressureCase({13, 11, 37, {false, false, false}, true}, 1);
}

TEST(FluidLinearSolvers, PressureMultigridCgMeetsTheNormalisedToleranceOnAFullyPeriodicBox) {
  runPressureCase({12, 9, 20, {true, true, true}, false}, 2);
}

TEST(FluidLinearSolvers, PressureSolveIsBitReproducible) {
  // Two solver instances, the same system: the same iterate bit for bit.
  std::vector<double> p1, p2;
  for (int rep = 0; rep < 2; ++rep) {
    PressureSolver s;
    s.resize(10, 10, 30, true, false, false);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (double& v : s.cx()) v = u(rng);
    for (double& v : s.cy()) v = u(rng);
    for (double& v : s.cz()) v = u(rng);
    for (double& v : s.dirichlet()) v = 0.1 * u(rng);
    std::vector<double> b(1000 * 3), p(b.size(), 0.0);
    for (double& v : b) v = u(rng) - 1.0;
    s.rebuild();
    s.solve(p, b, 1e-8, 0.0, 100);
    (rep ? p2 : p1) = p;
  }
  ASSERT_EQ(p1.size(), p2.size());
  for (size_t c = 0; c < p1.size(); ++c) ASSERT_EQ(p1[c], p2[c]) << "cell " << c;
}

namespace {
// Random 7-point system with diagonal aP = sum of the neighbours + extra (the rho V/dt part).
double momentumCase(double extra, int* iterations) {
  const int nx = 9, ny = 8, nz = 14;
  Stencil7 m;
  m.resize(nx, ny, nz, false, true, false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const size_t n = m.size();
  for (size_t c = 0; c < n; ++c) {
    const int i = static_cast<int>(c % nx), k = static_cast<int>(c / (static_cast<size_t>(nx) * ny));
    m.aW[c] = i > 0 ? u(rng) : 0.0;
    m.aE[c] = i < nx - 1 ? u(rng) : 0.0;
    m.aS[c] = u(rng);
    m.aN[c] = u(rng);
    m.aB[c] = k > 0 ? u(rng) : 0.0;
    m.aT[c] = k < nz - 1 ? u(rng) : 0.0;
    m.aP[c] = m.aW[c] + m.aE[c] + m.aS[c] + m.aN[c] + m.aB[c] + m.aT[c] + extra * u(rng);
    m.b[c] = u(rng) - 1.0;
  }
  std::vector<double> x(n, 0.0);
  const double tol = 1e-10;
  const LinearStats st = m.solve(x, tol, 0.0, 2000);
  *iterations = st.iterations;
  EXPECT_LE(st.finalResidual, tol);
  // The residual of the returned x, afresh, with OpenFOAM's normalisation.
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double r = 0, nf = 0;
  for (size_t c = 0; c < n; ++c) {
    const int i = static_cast<int>(c % nx), j = static_cast<int>((c / nx) % ny),
              k = static_cast<int>(c / (static_cast<size_t>(nx) * ny));
    auto at = [&](int ii, int jj, int kk) { return x[m.index(ii, (jj + ny) % ny, kk)]; };
    const double ax = m.aP[c] * x[c] - m.aW[c] * (i > 0 ? at(i - 1, j, k) : 0.0) -
                      m.aE[c] * (i < nx - 1 ? at(i + 1, j, k) : 0.0) - m.aS[c] * at(i, j - 1, k) -
                      m.aN[c] * at(i, j + 1, k) - m.aB[c] * (k > 0 ? at(i, j, k - 1) : 0.0) -
                      m.aT[c] * (k < nz - 1 ? at(i, j, k + 1) : 0.0);
    const double axbar = (m.aP[c] - m.aW[c] - m.aE[c] - m.aS[c] - m.aN[c] - m.aB[c] - m.aT[c]) * mean;
    r += std::fabs(m.b[c] - ax);
    nf += std::fabs(ax - axbar) + std::fabs(m.b[c] - axbar);
  }
  return r / nf;
}
}  // namespace

TEST(FluidLinearSolvers, MomentumJacobiMeetsTheToleranceWhenTheDiagonalDominates) {
  // rho V / dt >> the viscous coefficients, as at dt = 1e-8 s: Jacobi alone, few sweeps.
  int its = 0;
  EXPECT_LE(momentumCase(50.0, &its), 1e-10);
  EXPECT_LT(its, 20);
}

TEST(FluidLinearSolvers, MomentumFallsBackToKrylovWhenDiffusionDominates) {
  // Weak diagonal excess: Jacobi contracts slowly; the BiCGStab fallback must still meet it.
  int its = 0;
  EXPECT_LE(momentumCase(1e-3, &its), 1e-10);
  EXPECT_LT(its, 2000);
}
