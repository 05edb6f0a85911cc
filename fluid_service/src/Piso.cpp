// FluidSolver, the time step: momentum predictor and PISO pressure correctors (Issa 1986;
// FluidSolver.hpp, docs/physics.md §3).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

namespace {
// Unknowns per work chunk of the index loops (Team.hpp).
constexpr size_t kChunk = 2048;
double seconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

template <class Cell>
void FluidSolver::netOutflowRow(int j, int k, Cell&& cell) const {
  const int nx = grid_.nx(), ny = grid_.ny(), nz = grid_.nz();
  const Comp &X = comp_[0], &Y = comp_[1], &Z = comp_[2];
  const int jy = Y.per[1] ? (j + 1) % ny : j + 1;
  const int kz = Z.per[2] ? (k + 1) % nz : k + 1;
  const double* fx = &X.flux[X.index(0, j, k)];
  const double* fyl = &Y.flux[Y.index(0, j, k)];
  const double* fyh = &Y.flux[Y.index(0, jy, k)];
  const double* fzl = &Z.flux[Z.index(0, j, k)];
  const double* fzh = &Z.flux[Z.index(0, j, kz)];
  for (int i = 0; i < nx; ++i) {
    const int ix = X.per[0] ? (i + 1) % nx : i + 1;
    cell(i, (fx[ix] - fx[i]) + (fyh[i] - fyl[i]) + (fzh[i] - fzl[i]));
  }
}

void FluidSolver::correctorStage(bool first, bool final, StepStats& st) {
  const double t0 = seconds();
  auto& cx = psolver_.cx();
  auto& cy = psolver_.cy();
  auto& cz = psolver_.cz();
  auto& dext = psolver_.dirichlet();
  // The conductance arrays are written at the free faces only; the others (fixed or
  // outlet faces, kinds fixed at setup) stay zero from PressureSolver::resize. a_P, eps_f
  // and so 1/a_P and the conductances are the same for every corrector of a step: the
  // first one computes them.
  auto zero = [&](std::vector<double>& v) {
    team_.range(v.size(), kChunk, [&](size_t lo, size_t hi) { std::fill(v.begin() + lo, v.begin() + hi, 0.0); });
  };
  if (first) zero(dext);
  zero(pb_);
  const double po = prm_.outletPressure;
  // H/a_P, conductances (eps A)^2 / a_P, and the divergence of eps A H/a_P; C.flux holds
  // eps A H/a_P until the velocity correction below.
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    auto& cf = d == 0 ? cx : (d == 1 ? cy : cz);
    const Stencil7& M = C.m;
    const size_t n = C.size();
    if (first) {
      team_.range(n, kChunk, [&](size_t lo, size_t hi) {
        for (size_t c = lo; c < hi; ++c) {
          const double rAU = 1.0 / M.aP[c];
          const double eA = C.epsF[c] * C.area[c];
          C.rAU[c] = rAU;
          C.cond[c] = eA * eA * rAU;
          C.kf[c] = eA * rAU;
        }
        for (size_t c = lo; c < hi; ++c) {
          if (C.kind[c] == Fixed) {
            C.rAU[c] = 0;
            C.cond[c] = 0;
            C.kf[c] = 0;
          } else if (C.kind[c] != Outlet && C.pface[c] >= 0) {
            cf[C.pface[c]] = C.cond[c];
          }
        }
      });
      for (const int32_t c : C.outlets) {  // in index order
        const int32_t cell = C.cellLo[c] >= 0 ? C.cellLo[c] : C.cellHi[c];
        dext[cell] += C.cond[c];
      }
    }
    // H = b - sum_nb a_nb u_nb by the row stencil (absent arms have zero coefficients), then
    // H/a_P and eps A H/a_P (a separate pass: fused into the stencil pass, the select below
    // keeps the compiler from vectorising the stencil, which costs more than the pass).
    M.offDiagonal(C.u, C.bNoP, C.hbya);
    team_.range(n, kChunk, [&](size_t lo, size_t hi) {
      for (size_t c = lo; c < hi; ++c) {  // branch-free (both sides evaluated, one selected)
        const double hbya = C.kind[c] == Fixed ? C.fixed[c] : C.hbya[c] * C.rAU[c];
        C.hbya[c] = hbya;
        C.flux[c] = C.epsF[c] * C.area[c] * hbya;
      }
    });
    for (const int32_t c : C.outlets) {  // in index order
      const int32_t cell = C.cellLo[c] >= 0 ? C.cellLo[c] : C.cellHi[c];
      pb_[cell] += C.cond[c] * po;
    }
  }
  // The net inflow (eps A H/a_P) gathered per cell, and the void-fraction rate:
  // sum_f eps_f A_f u_f = -(eps^{n+1} - eps^n) V / dt.
  team_.each(grid_.nz(), [&](int k) {
    for (int j = 0; j < grid_.ny(); ++j) {
      double* out = &pb_[grid_.cell(0, j, k)];
      netOutflowRow(j, k, [&](int i, double net) { out[i] += -net; });
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t c = grid_.cell(i, j, k);
        out[i] -= (eps_[c] - epsOld_[c]) * grid_.cellVolume(i, j, k) / dt_;
      }
    }
  });
  const double t1 = seconds();
  st.tPressureBuild += t1 - t0;
  // The conductances change only in the first corrector of a step (above): a later one
  // solves with the hierarchy as it stands.
  if (first) psolver_.rebuild();
  if (final && pLags_ > 0 && prm_.pressureGuessOrder > 0) {
    // The final corrector starts from the final pressures of the last steps extrapolated in
    // time, p^n+1 ~ 2 p^n - p^n-1 or 3 p^n - 3 p^n-1 + p^n-2 (polynomial extrapolation at
    // equal steps), instead of the first corrector's p*: p* overshoots the step's change of
    // p several times over (the second corrector takes most of it back), so p* is the worse
    // guess. The solve then meets the same tolerance from a smaller residual.
    const bool quadratic = prm_.pressureGuessOrder >= 2 && pLags_ >= 2;
    const std::vector<double>&p0 = pStart_, &p1 = pLag_[0], &p2 = pLag_[1];
    team_.range(p_.size(), kChunk, [&](size_t lo, size_t hi) {
      if (quadratic) {
        for (size_t c = lo; c < hi; ++c) p_[c] = 3.0 * (p0[c] - p1[c]) + p2[c];
      } else {
        for (size_t c = lo; c < hi; ++c) p_[c] = 2.0 * p0[c] - p1[c];
      }
    });
  }
  const LinearStats ps = psolver_.solve(p_, pb_, prm_.pressureTolerance, final ? 0.0 : prm_.pressureRelTolerance,
                                        prm_.maxIterations);
  st.pressureIterations += ps.iterations;
  st.tPressureSolve += seconds() - t1;
  // Velocity correction u = H/a_P - eps A / a_P (p_R - p_L), and after the final corrector
  // the fluxes eps A u (an earlier corrector's fluxes are not read: the next corrector
  // overwrites them with eps A H/a_P before it uses them).
  auto correct = [&](auto withFlux) {
    for (int d = 0; d < 3; ++d) {
      Comp& C = comp_[d];
      team_.range(C.size(), kChunk, [&](size_t lo, size_t hi) {
        // Branch-free: both sides are evaluated and one is selected (kf = eps A / a_P, 0 at
        // Fixed unknowns, whose neighbour pressures are then those of any face).
        const double* p = p_.data();
        for (size_t c = lo; c < hi; ++c) {
          const int32_t l = C.cellLo[c], h = C.cellHi[c];
          const double pl = l >= 0 ? p[l] : po;
          const double pr = h >= 0 ? p[h] : po;
          const double u = C.hbya[c] - C.kf[c] * (pr - pl);
          const double v = C.kind[c] == Fixed ? C.fixed[c] : u;
          C.u[c] = v;
          if constexpr (decltype(withFlux)::value) C.flux[c] = C.epsF[c] * C.area[c] * v;
        }
      });
    }
  };
  if (final) correct(std::true_type{});
  else correct(std::false_type{});
}

StepStats FluidSolver::step(double dt) {
  StepStats st;
  dt_ = dt;
  // The pressure history holds steps of one dt only (equal-step extrapolation).
  if (dt != pLagDt_) pLags_ = 0;
  if (prm_.pressureGuessOrder > 0) pStart_ = p_;
  // u^n, the face void fractions (old and new; computeFaceEps in one pass) and the
  // previous-step fluxes eps^n A u^n for the explicit convection.
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    team_.range(C.size(), kChunk, [&](size_t clo, size_t chi) {
    // Branch-free: a face with one cell reads that cell twice and takes one value; the
    // inlet takes 1 (the values are those of the three cases written out).
    const double *eOld = epsOld_.data(), *eNew = eps_.data();
    for (size_t c = clo; c < chi; ++c) {
      const int32_t lo = C.cellLo[c], hi = C.cellHi[c];
      const bool both = lo >= 0 && hi >= 0;
      const int32_t a = lo >= 0 ? lo : hi, b = hi >= 0 ? hi : lo;
      const double eoBoth = 0.5 * (eOld[a] + eOld[b]), enBoth = 0.5 * (eNew[a] + eNew[b]);
      const double eoOne = both ? eoBoth : eOld[a], enOne = both ? enBoth : eNew[a];
      const double eo = C.inflow[c] ? 1.0 : eoOne, en = C.inflow[c] ? 1.0 : enOne;
      const double u = C.u[c];
      C.uOld[c] = u;
      C.epsFOld[c] = eo;
      C.epsF[c] = en;
      C.flux[c] = eo * C.area[c] * u;
    }
    });
  }
  double t0 = seconds();
  for (int d = 0; d < 3; ++d) assembleMomentum(d, dt);
  viscousMatrixValid_ = true;
  st.tAssemble += seconds() - t0;
  for (int outer = 0; outer < prm_.outerIterations; ++outer) {
    // Momentum predictor with the latest pressure.
    t0 = seconds();
    for (int d = 0; d < 3; ++d) {
      addPressureToB(d);
      const LinearStats ms =
          comp_[d].m.solve(comp_[d].u, prm_.momentumTolerance, 0.0, std::max(prm_.maxIterations, prm_.momentumFallbackIterations));
      st.momentumIterations += ms.iterations;
    }
    st.tMomentum += seconds() - t0;
    for (int corr = 0; corr < prm_.correctors; ++corr)
      correctorStage(outer == 0 && corr == 0, outer + 1 == prm_.outerIterations && corr + 1 == prm_.correctors, st);
  }
  // Continuity residual of the final fluxes: per cell the flux out (upper faces) minus the
  // flux in (lower faces), the largest |residual| per plane, then over the planes.
  {
    planeMax_.assign(static_cast<size_t>(grid_.nz()), 0.0);
    team_.each(grid_.nz(), [&](int k) {
      double worst = 0;
      for (int j = 0; j < grid_.ny(); ++j)
        netOutflowRow(j, k, [&](int i, double div) {
          const size_t c = grid_.cell(i, j, k);
          const double V = grid_.cellVolume(i, j, k);
          const double r = (div + (eps_[c] - epsOld_[c]) * V / dt) * dt / V;
          worst = std::max(worst, std::fabs(r));
        });
      planeMax_[static_cast<size_t>(k)] = worst;
    });
    double worst = 0;
    for (double w : planeMax_) worst = std::max(worst, w);
    st.continuityResidual = worst;
  }
  // Volume flow through the open faces (inlet, outlet) of the final fluxes, m^3/s.
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    for (const int32_t c : C.openFaces) {
      if (C.cellLo[c] < 0) st.inflow += C.flux[c];        // low face: flux along +d enters
      else if (C.cellHi[c] < 0) st.outflow += C.flux[c];  // high face: flux along +d leaves
    }
  }
  epsOld_ = eps_;
  if (prm_.pressureGuessOrder > 0) {
    pLag_[1].swap(pLag_[0]);
    pLag_[0].swap(pStart_);
    pLags_ = std::min(pLags_ + 1, 2);
    pLagDt_ = dt;
  }
  cellFieldsValid_ = false;
  return st;
}

SpinUpStats FluidSolver::spinUp(double dt, double tol, int maxSteps) {
  SpinUpStats r;
  const double t0 = seconds();
  setParticles(0, nullptr, nullptr, nullptr, nullptr, nullptr);  // clean bed: eps = 1, no sources
  for (int n = 1; n <= maxSteps; ++n) {
    step(dt);
    double du = 0, umax = 0;
    for (int d = 0; d < 3; ++d) {
      const Comp& C = comp_[d];
      for (size_t c = 0; c < C.size(); ++c) {
        du = std::max(du, std::fabs(C.u[c] - C.uOld[c]));
        umax = std::max(umax, std::fabs(C.u[c]));
      }
    }
    r.steps = n;
    r.change = umax > 0 ? du / umax : 0.0;
    if (!std::isfinite(r.change)) break;
    if (r.change < tol) {
      r.converged = true;
      break;
    }
  }
  r.seconds = seconds() - t0;
  pLags_ = 0;  // pseudo-time steps: not a history of the run's time steps
  return r;
}

}  // namespace cfddem::fluid
