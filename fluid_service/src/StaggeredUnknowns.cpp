// FluidSolver, the staggered unknowns: per velocity component its unknowns, their boundary
// kinds, the unknowns fixed inside grains, the Shortley-Weller wall distances of the arms
// that cross a grain surface (FluidSolver.hpp), and the static stencil data.
#include <algorithm>
#include <cmath>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

std::array<double, 3> FluidSolver::unknownPosition(int d, int i, int j, int k) const {
  const int idx[3] = {i, j, k};
  std::array<double, 3> x{};
  for (int a = 0; a < 3; ++a) x[a] = a == d ? grid_.ax[a].node[idx[a]] : grid_.ax[a].centre[idx[a]];
  return x;
}

MacInterpolation FluidSolver::velocityInterpolation() const {
  return MacInterpolation(grid_, grains_, {&comp_[0].u, &comp_[1].u, &comp_[2].u},
                          {componentShape(0), componentShape(1), componentShape(2)});
}

void FluidSolver::buildComponent(int d) {
  Comp& C = comp_[d];
  for (int a = 0; a < 3; ++a) {
    C.per[a] = grid_.ax[a].periodic;
    C.n[a] = grid_.ax[a].n() + (a == d && !C.per[a] ? 1 : 0);
  }
  const size_t n = static_cast<size_t>(C.n[0]) * C.n[1] * C.n[2];
  C.kind.assign(n, Free);
  C.fixed.assign(n, 0.0);
  C.inflow.assign(n, 0);
  for (auto* v : {&C.u, &C.uOld, &C.flux, &C.epsF, &C.epsFOld, &C.src, &C.kimp, &C.hbya, &C.rAU, &C.kf, &C.cond, &C.bNoP, &C.viscSelf}) v->assign(n, 0.0);
  for (int a = 0; a < 3; ++a) {
    const Axis& A = grid_.ax[a];
    const int m = A.n();
    const int len = C.n[a];
    C.cvw[a].assign(len, 0.0);
    C.dPlus[a].assign(len, 0.0);
    C.dMinus[a].assign(len, 0.0);
    for (int i = 0; i < len; ++i) {
      if (a == d) {
        C.cvw[a][i] = A.centreDistance(i);
        if (C.per[a]) {
          C.dPlus[a][i] = A.width[i];
          C.dMinus[a][i] = A.width[(i + m - 1) % m];
        } else {
          C.dPlus[a][i] = i < m ? A.width[i] : 0.0;
          C.dMinus[a][i] = i > 0 ? A.width[i - 1] : 0.0;
        }
      } else {
        C.cvw[a][i] = A.width[i];
        if (C.per[a]) {
          C.dPlus[a][i] = A.centreDistance((i + 1) % m);
          C.dMinus[a][i] = A.centreDistance(i);
        } else {
          C.dPlus[a][i] = i < m - 1 ? A.centreDistance(i + 1) : 0.0;
          C.dMinus[a][i] = i > 0 ? A.centreDistance(i) : 0.0;
        }
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    C.invPlus[a].resize(C.dPlus[a].size());
    C.invMinus[a].resize(C.dMinus[a].size());
    for (size_t q = 0; q < C.dPlus[a].size(); ++q) {
      C.invPlus[a][q] = C.dPlus[a][q] > 0 ? 1.0 / C.dPlus[a][q] : 0.0;
      C.invMinus[a][q] = C.dMinus[a][q] > 0 ? 1.0 / C.dMinus[a][q] : 0.0;
    }
  }
  std::vector<uint8_t> inGrain(n, 0);
  for (int k = 0; k < C.n[2]; ++k)
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) {
        const size_t c = C.index(i, j, k);
        const int idx[3] = {i, j, k};
        if (!C.per[d]) {
          const int id = idx[d];
          const int side = id == 0 ? 0 : (id == C.n[d] - 1 ? 1 : -1);
          if (side >= 0) {
            const Face f = grid_.face[2 * d + side];
            if (f == Face::Outlet) {
              C.kind[c] = Outlet;
            } else {
              C.kind[c] = Fixed;
              C.fixed[c] = (f == Face::Inlet && d == 2) ? prm_.inletVelocity : 0.0;
              C.inflow[c] = f == Face::Inlet && d == 2 ? 1 : 0;
            }
          }
        }
        if (grains_.inside(unknownPosition(d, i, j, k))) {
          C.kind[c] = Fixed;
          C.fixed[c] = 0.0;
          inGrain[c] = 1;
        }
      }
  // Shortley-Weller cuts: arms from a free unknown to an unknown inside a grain.
  C.cuts.clear();
  C.cutArms.assign(C.size(), 0);
  for (int k = 0; k < C.n[2]; ++k)
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) {
        const size_t c = C.index(i, j, k);
        if (C.kind[c] == Fixed) continue;
        const int idx[3] = {i, j, k};
        const auto P = unknownPosition(d, i, j, k);
        for (int a = 0; a < 3; ++a)
          for (int s = 0; s < 2; ++s) {
            const double arm = s ? C.dPlus[a][idx[a]] : C.dMinus[a][idx[a]];
            if (!(arm > 0)) continue;
            int q[3] = {i, j, k};
            q[a] = (q[a] + (s ? 1 : -1) + C.n[a]) % C.n[a];
            const size_t nb = C.index(q[0], q[1], q[2]);
            if (!inGrain[nb]) continue;
            std::array<double, 3> Q = P;
            Q[a] += s ? arm : -arm;  // the neighbour's position, unwrapped
            const double theta = std::clamp(grains_.entryFraction(P, Q), prm_.minCutFraction, 1.0);
            C.cuts.push_back({static_cast<uint32_t>(c), static_cast<uint8_t>(2 * a + s), theta});
            C.cutArms[c] |= static_cast<uint8_t>(1u << (2 * a + s));
          }
      }
  C.m.resize(C.n[0], C.n[1], C.n[2], C.per[0], C.per[1], C.per[2]);
}

void FluidSolver::buildStencils(int d) {
  Comp& C = comp_[d];
  const size_t n = C.size();
  const int md = grid_.ax[d].n();
  const int nx = grid_.nx(), ny = grid_.ny();
  C.area.assign(n, 0.0);
  C.gdist.assign(n, 0.0);
  C.cellLo.assign(n, -1);
  C.cellHi.assign(n, -1);
  C.pface.assign(n, -1);
  for (int q = 0; q < 6; ++q) {
    C.nb[q].assign(n, 0);
  }
  for (int k = 0; k < C.n[2]; ++k)
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) {
        const size_t c = C.index(i, j, k);
        const int idx[3] = {i, j, k};
        C.area[c] = faceArea(d, i, j, k);
        C.gdist[c] = C.cvw[d][idx[d]];
        const int f = idx[d];
        const int lo = C.per[d] ? (f - 1 + md) % md : f - 1;
        const int hi = C.per[d] ? f % md : f;
        int q3[3] = {i, j, k};
        if (lo >= 0) {
          q3[d] = lo;
          C.cellLo[c] = static_cast<int32_t>(grid_.cell(q3[0], q3[1], q3[2]));
        }
        if (hi < md) {
          q3[d] = hi;
          C.cellHi[c] = static_cast<int32_t>(grid_.cell(q3[0], q3[1], q3[2]));
        }
        if (C.kind[c] == Free) {
          size_t fi;
          if (d == 0) fi = (static_cast<size_t>(k) * ny + j) * (nx + 1) + i;
          else if (d == 1) fi = (static_cast<size_t>(k) * (ny + 1) + j) * nx + i;
          else fi = (static_cast<size_t>(k) * ny + j) * nx + i;
          C.pface[c] = static_cast<int32_t>(fi);
        }
        // Neighbour per arm (itself when the arm is absent), for the PISO corrector.
        for (int a = 0; a < 3; ++a)
          for (int s = 0; s < 2; ++s) {
            const double len = s ? C.dPlus[a][idx[a]] : C.dMinus[a][idx[a]];
            int q[3] = {i, j, k};
            q[a] = (q[a] + (s ? 1 : -1) + C.n[a]) % C.n[a];
            C.nb[2 * a + s][c] = static_cast<int32_t>(len > 0 ? C.index(q[0], q[1], q[2]) : c);
          }
      }
}

double FluidSolver::faceArea(int d, int i, int j, int k) const {
  const int idx[3] = {i, j, k};
  double A = 1;
  for (int a = 0; a < 3; ++a)
    if (a != d) A *= grid_.ax[a].width[idx[a]];
  return A;
}

}  // namespace cfddem::fluid
