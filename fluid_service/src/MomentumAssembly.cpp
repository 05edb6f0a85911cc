// FluidSolver, momentum: face void fractions, face fluxes and the implicit momentum
// equation per component (FluidSolver.hpp; docs/physics.md §3).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

namespace {
// Pointers of one row (j, k) of component D's unknowns for the branch-free row kernel of
// assembleMomentum: each indexed by i (the x index), valid for 1 <= i <= n0 - 2.
struct MomentumRow {
  double mu, rdt, rho, body;
  const double *cvw0, *invM0, *invP0;  // along x (per i)
  double cvw1, cvw2, invM1, invP1, invM2, invP2;  // along y at j, along z at k
  int64_t st[3];
  const uint8_t* kind;
  const double *fixed, *u, *uOld, *epsF, *epsFOld, *flux, *kimp, *src;
  const double* epsCell[2];    // eps of the cells below / above the unknown along D
  const double* fluxT[3][2][2];  // [a][s][t]: component a's flux on this arm's face, cell idx[D]-1+t
  double *aP, *bNoP, *nbc[6], *viscSelf;
};

template <int D, bool kConvect>
void momentumRowT(const MomentumRow& R, int i0, int i1) {
  // Branch-free (a Fixed unknown's values are computed like the others, then replaced in a
  // second pass), the arms written out and no alias checks (ivdep below), so that the loop
  // vectorises across i; each unknown's arithmetic is the general pass's, in its order.
  const double* __restrict cvw0 = R.cvw0;
  const double* __restrict invM0 = R.invM0;
  const double* __restrict invP0 = R.invP0;
  const double* __restrict u = R.u;
  const double* __restrict uOld = R.uOld;
  const double* __restrict epsF = R.epsF;
  const double* __restrict epsFOld = R.epsFOld;
  const double* __restrict flux = R.flux;
  const double* __restrict kimp = R.kimp;
  const double* __restrict src = R.src;
  const double* __restrict eC0 = R.epsCell[0];
  const double* __restrict eC1 = R.epsCell[1];
  constexpr int A1 = D == 0 ? 1 : 0, A2 = D == 2 ? 1 : 2;  // the two axes across D
  const double* __restrict t100 = R.fluxT[A1][0][0];
  const double* __restrict t101 = R.fluxT[A1][0][1];
  const double* __restrict t110 = R.fluxT[A1][1][0];
  const double* __restrict t111 = R.fluxT[A1][1][1];
  const double* __restrict t200 = R.fluxT[A2][0][0];
  const double* __restrict t201 = R.fluxT[A2][0][1];
  const double* __restrict t210 = R.fluxT[A2][1][0];
  const double* __restrict t211 = R.fluxT[A2][1][1];
  double* __restrict oP = R.aP;
  double* __restrict oB = R.bNoP;
  double* __restrict n0 = R.nbc[0];
  double* __restrict n1 = R.nbc[1];
  double* __restrict n2 = R.nbc[2];
  double* __restrict n3 = R.nbc[3];
  double* __restrict n4 = R.nbc[4];
  double* __restrict n5 = R.nbc[5];
  const double mu = R.mu, rdt = R.rdt, rho = R.rho, body = R.body;
  const double cvw1 = R.cvw1, cvw2 = R.cvw2;
  const int64_t s1 = R.st[1], s2 = R.st[2];
  const double iM1 = R.invM1, iP1 = R.invP1, iM2 = R.invM2, iP2 = R.invP2;
  // The outputs (coefficients, a_P, b) are other arrays than every input: no dependence.
#pragma GCC ivdep
  for (int i = i0; i < i1; ++i) {
    const double V = cvw0[i] * cvw1 * cvw2;
    const double e = epsF[i];
    const double area0 = cvw1 * cvw2, area1 = cvw2 * cvw0[i], area2 = cvw0[i] * cvw1;
    const double uc = u[i];
    // ev of an arm: the cell's eps along D, the mean of the two face eps across.
    const double ev0 = D == 0 ? eC0[i] : 0.5 * (e + epsF[i - 1]);
    const double ev1 = D == 0 ? eC1[i] : 0.5 * (e + epsF[i + 1]);
    const double ev2 = D == 1 ? eC0[i] : 0.5 * (e + epsF[i - s1]);
    const double ev3 = D == 1 ? eC1[i] : 0.5 * (e + epsF[i + s1]);
    const double ev4 = D == 2 ? eC0[i] : 0.5 * (e + epsF[i - s2]);
    const double ev5 = D == 2 ? eC1[i] : 0.5 * (e + epsF[i + s2]);
    const double c0 = mu * ev0 * (area0 * invM0[i]);
    const double c1 = mu * ev1 * (area0 * invP0[i]);
    const double c2 = mu * ev2 * (area1 * iM1);
    const double c3 = mu * ev3 * (area1 * iP1);
    const double c4 = mu * ev4 * (area2 * iM2);
    const double c5 = mu * ev5 * (area2 * iP2);
    double conv = 0;
    if constexpr (kConvect) {
      // F of an arm: along D the mean of the two fluxes, across it the mean of the two
      // fluxes of that component on the arm's face.
      auto across = [&](const double* __restrict f0, const double* __restrict f1) { return 0.5 * (f0[i] + f1[i]); };
      const double fm0 = D == 0 ? 0.5 * (flux[i] + flux[i - 1]) : across(t100, t101);
      const double fp0 = D == 0 ? 0.5 * (flux[i] + flux[i + 1]) : across(t110, t111);
      const double fm1 = D == 1 ? 0.5 * (flux[i] + flux[i - s1]) : (D == 0 ? across(t100, t101) : across(t200, t201));
      const double fp1 = D == 1 ? 0.5 * (flux[i] + flux[i + s1]) : (D == 0 ? across(t110, t111) : across(t210, t211));
      const double fm2 = D == 2 ? 0.5 * (flux[i] + flux[i - s2]) : across(t200, t201);
      const double fp2 = D == 2 ? 0.5 * (flux[i] + flux[i + s2]) : across(t210, t211);
      conv += (-fm0) * (0.5 * (uc + u[i - 1]));
      conv += fp0 * (0.5 * (uc + u[i + 1]));
      conv += (-fm1) * (0.5 * (uc + u[i - s1]));
      conv += fp1 * (0.5 * (uc + u[i + s1]));
      conv += (-fm2) * (0.5 * (uc + u[i - s2]));
      conv += fp2 * (0.5 * (uc + u[i + s2]));
    }
    const double tan = 0.0;
    double aP = rdt * e * V + kimp[i] + mu * e * tan;
    const double bb = rdt * epsFOld[i] * uOld[i] * V + kimp[i] * uOld[i] + src[i] + e * V * body - rho * conv;
    n0[i] = c0;
    n1[i] = c1;
    n2[i] = c2;
    n3[i] = c3;
    n4[i] = c4;
    n5[i] = c5;
    aP += c0;
    aP += c1;
    aP += c2;
    aP += c3;
    aP += c4;
    aP += c5;
    oP[i] = aP;
    oB[i] = bb;
  }
  // The Fixed unknowns of the span take their own row.
  for (int i = i0; i < i1; ++i)
    if (R.kind[i] == 1) {
      for (double* q : R.nbc) q[i] = 0.0;
      R.aP[i] = 1.0;
      R.bNoP[i] = R.fixed[i];
    }
  // No tangential wall and no cut in a row kernel's span: the viscous self term is zero.
  std::fill(R.viscSelf + i0, R.viscSelf + i1, 0.0);
}

template <int D>
void momentumRow(const MomentumRow& R, int i0, int i1) {
  if (R.rho == 0.0) momentumRowT<D, false>(R, i0, i1);
  else momentumRowT<D, true>(R, i0, i1);
}
}  // namespace

void FluidSolver::computeFaceEps(const std::vector<double>& eps, int d, std::vector<double>& out) const {
  const Comp& C = comp_[d];
  for (size_t c = 0; c < C.size(); ++c) {
    const int32_t lo = C.cellLo[c], hi = C.cellHi[c];
    // The inlet prescribes the superficial velocity of particle-free fluid (docs/physics.md §3):
    // eps = 1 there, whatever particle the first cell holds (its eps would throttle the inflow).
    if (C.inflow[c]) out[c] = 1.0;
    else out[c] = lo >= 0 && hi >= 0 ? 0.5 * (eps[lo] + eps[hi]) : eps[lo >= 0 ? lo : hi];
  }
}

void FluidSolver::computeFluxes() {
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    for (size_t c = 0; c < C.size(); ++c) C.flux[c] = C.epsF[c] * C.area[c] * C.u[c];
  }
}

// Momentum coefficients and explicit terms in one pass over the unknowns, with the
// geometry and the stencil recomputed from the per-axis arrays (the same expressions, in
// the same order, as buildStencils() stores for the other phases), so that the pass
// streams only the fields.
void FluidSolver::assembleMomentum(int d, double dt) {
  Comp& C = comp_[d];
  Stencil7& M = C.m;
  const double body = prm_.rho * prm_.gravity[d] - prm_.meanPressureGradient[d];
  const double mu = prm_.mu, rdt = prm_.rho / dt, rho = prm_.rho;
  double* nbc[6] = {M.aW.data(), M.aE.data(), M.aS.data(), M.aN.data(), M.aB.data(), M.aT.data()};
  const int n0 = C.n[0], n1 = C.n[1], n2 = C.n[2];
  const int64_t st[3] = {1, n0, static_cast<int64_t>(n0) * n1};
  const int cells[3] = {grid_.ax[0].n(), grid_.ax[1].n(), grid_.ax[2].n()};
  const int md = cells[d];
  const double* u = C.u.data();
  // The general unknown: any boundary kind, absent or wrapping arms.
  // Compiled per component (D = d) with the arm loops unrolled, so the axis arithmetic folds.
  auto generalD = [&]<int D>(std::integral_constant<int, D>, int i, int j, int k) {
        const size_t c = C.index(i, j, k);
        if (C.kind[c] == Fixed) {
          for (double* q : nbc) q[c] = 0.0;
          M.aP[c] = 1.0;
          C.bNoP[c] = C.fixed[c];
          C.viscSelf[c] = 0.0;
          return;
        }
        const int idx[3] = {i, j, k};
        const double V = C.cvw[0][i] * C.cvw[1][j] * C.cvw[2][k];
        const double e = C.epsF[c];
        double tan = 0, conv = 0;
        double coef[6];
#pragma GCC unroll 3
        for (int a = 0; a < 3; ++a) {
          const double areaA = C.cvw[(a + 1) % 3][idx[(a + 1) % 3]] * C.cvw[(a + 2) % 3][idx[(a + 2) % 3]];
#pragma GCC unroll 2
          for (int s = 0; s < 2; ++s) {
            const int arm = 2 * a + s;
            const double len = s ? C.dPlus[a][idx[a]] : C.dMinus[a][idx[a]];
            const double invLen = s ? C.invPlus[a][idx[a]] : C.invMinus[a][idx[a]];
            size_t nb = c;
            if (len > 0) {
              int q = idx[a] + (s ? 1 : -1);
              if (q < 0) q += C.n[a];
              else if (q >= C.n[a]) q -= C.n[a];
              nb = static_cast<size_t>(static_cast<int64_t>(c) + (q - idx[a]) * st[a]);
            }
            // Viscous coefficient.
            coef[arm] = 0;
            if (len > 0) {
              const double g = areaA * invLen;
              double ev;
              if (a == D) {
                int cd = s ? idx[D] : idx[D] - 1;
                if (cd < 0) cd += md;
                if (cd >= md) cd -= md;
                int r[3] = {i, j, k};
                r[D] = cd;
                ev = eps_[grid_.cell(r[0], r[1], r[2])];
              } else {
                ev = 0.5 * (e + C.epsF[nb]);
              }
              coef[arm] = mu * ev * g;
            } else if (a != D) {
              const Face fc = grid_.face[arm];
              if (fc == Face::Wall || fc == Face::Inlet) tan += areaA * 2.0 / grid_.ax[a].width[idx[a]];
            }
            // Convective flux through this face of the control volume, and its value.
            if (rho == 0.0) continue;
            double F, val;
            if (a == D) {
              if (len > 0) {
                F = 0.5 * (C.flux[c] + C.flux[nb]);
                val = 0.5 * (u[c] + u[nb]);
              } else if (C.kind[c] == Outlet) {
                F = 1.0 * (C.flux[c] + 0.0);
                val = u[c];
              } else {
                continue;
              }
            } else {
              uint8_t mode = 0;
              if (!(len > 0)) {
                const Face fc = grid_.face[arm];
                mode = fc == Face::Outlet ? 1 : (fc == Face::Inlet ? 2 : 3);
              }
              if (mode == 3) continue;
              const Comp& A = comp_[a];
              const int b = 3 - a - D;
              const int m = cells[a];
              int fa = s ? idx[a] + 1 : idx[a];
              if (A.per[a]) fa %= m;
              int cs[2] = {idx[D] - 1, idx[D]};
              if (C.per[D]) cs[0] = (cs[0] + md) % md;
              double f[2] = {0.0, 0.0};
              int ng = 0;
              for (int cd : cs) {
                if (cd < 0 || cd >= md) continue;
                int r[3];
                r[a] = fa;
                r[D] = cd;
                r[b] = idx[b];
                f[ng++] = A.flux[A.index(r[0], r[1], r[2])];
              }
              F = 0.5 * (f[0] + f[1]);
              val = mode == 0 ? 0.5 * (u[c] + u[nb]) : (mode == 1 ? u[c] : 0.0);
            }
            conv += (s ? F : -F) * val;
          }
        }
        double aP = rdt * e * V + C.kimp[c] + mu * e * tan;
        const double bb = rdt * C.epsFOld[c] * C.uOld[c] * V + C.kimp[c] * C.uOld[c] + C.src[c] + e * V * body -
                          rho * conv;
        for (int arm = 0; arm < 6; ++arm) {
          nbc[arm][c] = coef[arm];
          aP += coef[arm];
        }
        M.aP[c] = aP;
        C.bNoP[c] = bb;
        C.viscSelf[c] = mu * e * tan;
  };
  auto general = [&](int i, int j, int k) {
    if (d == 0) generalD(std::integral_constant<int, 0>{}, i, j, k);
    else if (d == 1) generalD(std::integral_constant<int, 1>{}, i, j, k);
    else generalD(std::integral_constant<int, 2>{}, i, j, k);
  };
  // Rows whose middle unknowns have all six arms inside the block (no wrap, no boundary
  // face, both cells along d present) take the branch-free row kernel, the rest the
  // general pass; both evaluate the same expressions in the same order. A row writes only
  // its own unknowns, so the planes are shared between the team's threads.
  team_.each(n2, [&](int k) {
    for (int j = 0; j < n1; ++j) {
      const bool inner = n0 >= 3 && j >= 1 && j <= n1 - 2 && k >= 1 && k <= n2 - 2;
      if (!inner) {
        for (int i = 0; i < n0; ++i) general(i, j, k);
        continue;
      }
      general(0, j, k);
      MomentumRow R{};
      const int64_t row = static_cast<int64_t>(C.index(0, j, k));
      R.mu = mu;
      R.rdt = rdt;
      R.rho = rho;
      R.body = body;
      R.cvw0 = C.cvw[0].data();
      R.invM0 = C.invMinus[0].data();
      R.invP0 = C.invPlus[0].data();
      R.cvw1 = C.cvw[1][j];
      R.cvw2 = C.cvw[2][k];
      R.invM1 = C.invMinus[1][j];
      R.invP1 = C.invPlus[1][j];
      R.invM2 = C.invMinus[2][k];
      R.invP2 = C.invPlus[2][k];
      for (int a = 0; a < 3; ++a) R.st[a] = st[a];
      R.kind = C.kind.data() + row;
      R.fixed = C.fixed.data() + row;
      R.u = u + row;
      R.uOld = C.uOld.data() + row;
      R.epsF = C.epsF.data() + row;
      R.epsFOld = C.epsFOld.data() + row;
      R.flux = C.flux.data() + row;
      R.kimp = C.kimp.data() + row;
      R.src = C.src.data() + row;
      R.aP = M.aP.data() + row;
      R.bNoP = C.bNoP.data() + row;
      R.viscSelf = C.viscSelf.data() + row;
      for (int arm = 0; arm < 6; ++arm) R.nbc[arm] = nbc[arm] + row;
      const int jk[3] = {0, j, k};
      // Offsets are relative to i = 0; every access is at 1 <= i <= n0 - 2 (inside the arrays).
      for (int s = 0; s < 2; ++s) {
        int r[3] = {0, j, k};
        r[d] += s - 1;
        R.epsCell[s] = eps_.data() + (static_cast<int64_t>(r[2]) * grid_.ny() + r[1]) * grid_.nx() + r[0];
      }
      for (int a = 0; a < 3; ++a) {
        if (a == d) continue;
        const Comp& A = comp_[a];
        for (int s = 0; s < 2; ++s)
          for (int t = 0; t < 2; ++t) {
            int r[3] = {jk[0], jk[1], jk[2]};
            r[a] += s;
            r[d] += t - 1;
            R.fluxT[a][s][t] = A.flux.data() + (static_cast<int64_t>(r[2]) * A.n[1] + r[1]) * A.n[0] + r[0];
          }
      }
      if (d == 0) momentumRow<0>(R, 1, n0 - 1);
      else if (d == 1) momentumRow<1>(R, 1, n0 - 1);
      else momentumRow<2>(R, 1, n0 - 1);
      general(n0 - 1, j, k);
    }
  });
  for (const Cut& cut : C.cuts) {
    const double cf = nbc[cut.arm][cut.index];
    M.aP[cut.index] += cf * (1.0 / cut.theta - 1.0);
    nbc[cut.arm][cut.index] = 0.0;
    C.viscSelf[cut.index] += cf / cut.theta;
  }
}

void FluidSolver::addPressureToB(int d) {
  Comp& C = comp_[d];
  Stencil7& M = C.m;
  const double po = prm_.outletPressure;
  team_.range(C.size(), 2048, [&](size_t lo, size_t hi) {
    const double* p = p_.data();
    for (size_t c = lo; c < hi; ++c) {  // branch-free (both sides evaluated, one selected)
      const int32_t l = C.cellLo[c], h = C.cellHi[c];
      const double pl = l >= 0 ? p[l] : po;
      const double pr = h >= 0 ? p[h] : po;
      // Model A: -eps grad p integrated over the control volume = -eps A (p_R - p_L).
      const double withP = C.bNoP[c] - C.epsF[c] * C.area[c] * (pr - pl);
      M.b[c] = C.kind[c] == Fixed ? C.bNoP[c] : withP;
    }
  });
}

}  // namespace cfddem::fluid
