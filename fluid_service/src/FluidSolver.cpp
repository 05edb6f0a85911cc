#include "FluidSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cfddem/common/Hdf5File.hpp"

namespace cfddem::fluid {

namespace {
double seconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
constexpr double kPi = 3.14159265358979323846;

/// Smallest t in (0, 1] where the segment a + t (b - a) enters the sphere (a outside).
double segmentEntry(const std::array<double, 3>& a, const std::array<double, 3>& b, const Sphere& s) {
  double d[3], f[3];
  for (int q = 0; q < 3; ++q) {
    d[q] = b[q] - a[q];
    f[q] = a[q] - s.c[q];
  }
  const double A = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double B = 2 * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
  const double C = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - s.r * s.r;
  const double disc = B * B - 4 * A * C;
  if (disc < 0 || A == 0) return 2.0;
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  return t > 0 ? t : 2.0;
}
}  // namespace

bool FluidSolver::insideGrain(const std::array<double, 3>& x) const {
  for (const Sphere& s : grains_) {
    const double dx = x[0] - s.c[0], dy = x[1] - s.c[1], dz = x[2] - s.c[2];
    if (dx * dx + dy * dy + dz * dz < s.r * s.r) return true;
  }
  return false;
}

std::array<double, 3> FluidSolver::unknownPosition(int d, int i, int j, int k) const {
  const int idx[3] = {i, j, k};
  std::array<double, 3> x{};
  for (int a = 0; a < 3; ++a) x[a] = a == d ? grid_.ax[a].node[idx[a]] : grid_.ax[a].centre[idx[a]];
  return x;
}

void FluidSolver::setup(const Grid& grid, const std::vector<Sphere>& grains, const FluidParams& params) {
  grid_ = grid;
  grains_ = grains;
  prm_ = params;
  law_ = drag::lawByKey(prm_.dragLaw).function;
  const size_t nc = grid_.cells();
  p_.assign(nc, 0.0);
  eps_.assign(nc, 1.0);
  epsOld_.assign(nc, 1.0);
  solidCell_.assign(nc, 0);
  for (int k = 0; k < grid_.nz(); ++k)
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) solidCell_[grid_.cell(i, j, k)] = insideGrain(grid_.centre(i, j, k)) ? 1 : 0;
  for (int d = 0; d < 3; ++d) buildComponent(d);
  for (int d = 0; d < 3; ++d) buildStencils(d);
  // Initial field: uniform axial velocity in the fluid (zero in grains and on fixed faces
  // other than the inlet).
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    for (size_t c = 0; c < C.size(); ++c) {
      C.u[c] = C.kind[c] == Fixed ? C.fixed[c] : (d == 2 ? prm_.initialVelocity : 0.0);
      C.uOld[c] = C.u[c];
    }
  }
  psolver_.resize(grid_.nx(), grid_.ny(), grid_.nz(), grid_.ax[0].periodic, grid_.ax[1].periodic, grid_.ax[2].periodic);
  pb_.assign(nc, 0.0);
  kernel_.setup(grid_, solidCell_, prm_.kernelSigma, prm_.kernelCutoff);
  scratchKernel_.setup(grid_, solidCell_, prm_.kernelSigma, prm_.kernelCutoff);
  prevIds_.clear();
  prevX_.clear();
  prevR_.clear();
  for (int d = 0; d < 3; ++d) computeFaceEps(eps_, d, comp_[d].epsF);
  computeFluxes();
  sourceTotal_ = {0, 0, 0};
  sourceLost_ = {0, 0, 0};
  cellFieldsValid_ = false;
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
  for (auto* v : {&C.u, &C.uOld, &C.flux, &C.epsF, &C.epsFOld, &C.src, &C.kimp, &C.hbya, &C.rAU, &C.bNoP}) v->assign(n, 0.0);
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
            }
          }
        }
        if (insideGrain(unknownPosition(d, i, j, k))) {
          C.kind[c] = Fixed;
          C.fixed[c] = 0.0;
          inGrain[c] = 1;
        }
      }
  // Shortley-Weller cuts: arms from a free unknown to an unknown inside a grain.
  C.cuts.clear();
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
            double theta = 1.0;
            for (const Sphere& sp : grains_) theta = std::min(theta, segmentEntry(P, Q, sp));
            theta = std::clamp(theta, prm_.minCutFraction, 1.0);
            C.cuts.push_back({static_cast<uint32_t>(c), static_cast<uint8_t>(2 * a + s), theta});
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

void FluidSolver::computeFaceEps(const std::vector<double>& eps, int d, std::vector<double>& out) const {
  const Comp& C = comp_[d];
  for (size_t c = 0; c < C.size(); ++c) {
    const int32_t lo = C.cellLo[c], hi = C.cellHi[c];
    out[c] = lo >= 0 && hi >= 0 ? 0.5 * (eps[lo] + eps[hi]) : eps[lo >= 0 ? lo : hi];
  }
}

double FluidSolver::faceArea(int d, int i, int j, int k) const {
  const int idx[3] = {i, j, k};
  double A = 1;
  for (int a = 0; a < 3; ++a)
    if (a != d) A *= grid_.ax[a].width[idx[a]];
  return A;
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
  for (int k = 0; k < n2; ++k)
    for (int j = 0; j < n1; ++j)
      for (int i = 0; i < n0; ++i) {
        const size_t c = C.index(i, j, k);
        if (C.kind[c] == Fixed) {
          for (double* q : nbc) q[c] = 0.0;
          M.aP[c] = 1.0;
          C.bNoP[c] = C.fixed[c];
          continue;
        }
        const int idx[3] = {i, j, k};
        const double V = C.cvw[0][i] * C.cvw[1][j] * C.cvw[2][k];
        const double e = C.epsF[c];
        double tan = 0, conv = 0;
        double coef[6];
        for (int a = 0; a < 3; ++a) {
          const double areaA = C.cvw[(a + 1) % 3][idx[(a + 1) % 3]] * C.cvw[(a + 2) % 3][idx[(a + 2) % 3]];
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
              if (a == d) {
                int cd = s ? idx[d] : idx[d] - 1;
                if (cd < 0) cd += md;
                if (cd >= md) cd -= md;
                int r[3] = {i, j, k};
                r[d] = cd;
                ev = eps_[grid_.cell(r[0], r[1], r[2])];
              } else {
                ev = 0.5 * (e + C.epsF[nb]);
              }
              coef[arm] = mu * ev * g;
            } else if (a != d) {
              const Face fc = grid_.face[arm];
              if (fc == Face::Wall || fc == Face::Inlet) tan += areaA * 2.0 / grid_.ax[a].width[idx[a]];
            }
            // Convective flux through this face of the control volume, and its value.
            if (rho == 0.0) continue;
            double F, val;
            if (a == d) {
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
              const int b = 3 - a - d;
              const int m = cells[a];
              int fa = s ? idx[a] + 1 : idx[a];
              if (A.per[a]) fa %= m;
              int cs[2] = {idx[d] - 1, idx[d]};
              if (C.per[d]) cs[0] = (cs[0] + md) % md;
              double f[2] = {0.0, 0.0};
              int ng = 0;
              for (int cd : cs) {
                if (cd < 0 || cd >= md) continue;
                int r[3];
                r[a] = fa;
                r[d] = cd;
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
      }
  for (const Cut& cut : C.cuts) {
    const double cf = nbc[cut.arm][cut.index];
    M.aP[cut.index] += cf * (1.0 / cut.theta - 1.0);
    nbc[cut.arm][cut.index] = 0.0;
  }
}

void FluidSolver::addPressureToB(int d) {
  Comp& C = comp_[d];
  Stencil7& M = C.m;
  const double po = prm_.outletPressure;
  for (size_t c = 0; c < C.size(); ++c) {
    M.b[c] = C.bNoP[c];
    if (C.kind[c] == Fixed) continue;
    const double pl = C.cellLo[c] >= 0 ? p_[C.cellLo[c]] : po;
    const double pr = C.cellHi[c] >= 0 ? p_[C.cellHi[c]] : po;
    // Model A: -eps grad p integrated over the control volume = -eps A (p_R - p_L).
    M.b[c] -= C.epsF[c] * C.area[c] * (pr - pl);
  }
}

void FluidSolver::correctorStage(bool final, StepStats& st) {
  const double t0 = seconds();
  auto& cx = psolver_.cx();
  auto& cy = psolver_.cy();
  auto& cz = psolver_.cz();
  auto& dext = psolver_.dirichlet();
  std::fill(cx.begin(), cx.end(), 0.0);
  std::fill(cy.begin(), cy.end(), 0.0);
  std::fill(cz.begin(), cz.end(), 0.0);
  std::fill(dext.begin(), dext.end(), 0.0);
  std::fill(pb_.begin(), pb_.end(), 0.0);
  const double po = prm_.outletPressure;
  // H/a_P, conductances (eps A)^2 / a_P, and the divergence of eps A H/a_P.
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    auto& cf = d == 0 ? cx : (d == 1 ? cy : cz);
    const Stencil7& M = C.m;
    const double* nbc[6] = {M.aW.data(), M.aE.data(), M.aS.data(), M.aN.data(), M.aB.data(), M.aT.data()};
    for (size_t c = 0; c < C.size(); ++c) {
      double flux, cond = 0;
      if (C.kind[c] == Fixed) {
        C.hbya[c] = C.fixed[c];
        C.rAU[c] = 0;
        flux = C.epsF[c] * C.area[c] * C.fixed[c];
      } else {
        double H = C.bNoP[c];
        for (int arm = 0; arm < 6; ++arm) H += nbc[arm][c] * C.u[C.nb[arm][c]];
        C.rAU[c] = 1.0 / M.aP[c];
        C.hbya[c] = H * C.rAU[c];
        const double eA = C.epsF[c] * C.area[c];
        cond = eA * eA * C.rAU[c];
        flux = eA * C.hbya[c];
      }
      // Flux leaves the cell below the face and enters the cell above.
      if (C.cellLo[c] >= 0) pb_[C.cellLo[c]] -= flux;
      if (C.cellHi[c] >= 0) pb_[C.cellHi[c]] += flux;
      if (C.kind[c] == Outlet) {
        const int32_t cell = C.cellLo[c] >= 0 ? C.cellLo[c] : C.cellHi[c];
        dext[cell] += cond;
        pb_[cell] += cond * po;
      } else if (C.pface[c] >= 0) {
        cf[C.pface[c]] = cond;
      }
    }
  }
  // Void-fraction rate: sum_f eps_f A_f u_f = -(eps^{n+1} - eps^n) V / dt.
  for (int k = 0; k < grid_.nz(); ++k)
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t c = grid_.cell(i, j, k);
        pb_[c] -= (eps_[c] - epsOld_[c]) * grid_.cellVolume(i, j, k) / dt_;
      }
  const double t1 = seconds();
  st.tPressureBuild += t1 - t0;
  psolver_.rebuild();
  const LinearStats ps = psolver_.solve(p_, pb_, prm_.pressureTolerance, final ? 0.0 : prm_.pressureRelTolerance,
                                        prm_.maxIterations);
  st.pressureIterations += ps.iterations;
  st.tPressureSolve += seconds() - t1;
  // Velocity correction u = H/a_P - eps A / a_P (p_R - p_L).
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    for (size_t c = 0; c < C.size(); ++c) {
      if (C.kind[c] == Fixed) {
        C.u[c] = C.fixed[c];
        continue;
      }
      const double pl = C.cellLo[c] >= 0 ? p_[C.cellLo[c]] : po;
      const double pr = C.cellHi[c] >= 0 ? p_[C.cellHi[c]] : po;
      C.u[c] = C.hbya[c] - C.epsF[c] * C.area[c] * C.rAU[c] * (pr - pl);
    }
  }
  computeFluxes();
}

StepStats FluidSolver::step(double dt) {
  StepStats st;
  dt_ = dt;
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    C.uOld = C.u;
    computeFaceEps(epsOld_, d, C.epsFOld);
    computeFaceEps(eps_, d, C.epsF);
  }
  // Previous-step fluxes eps^n A u^n for the explicit convection.
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    for (size_t c = 0; c < C.size(); ++c) C.flux[c] = C.epsFOld[c] * C.area[c] * C.uOld[c];
  }
  double t0 = seconds();
  for (int d = 0; d < 3; ++d) assembleMomentum(d, dt);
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
      correctorStage(outer + 1 == prm_.outerIterations && corr + 1 == prm_.correctors, st);
  }
  // Continuity residual of the final fluxes.
  {
    std::vector<double>& div = pb_;
    std::fill(div.begin(), div.end(), 0.0);
    for (int d = 0; d < 3; ++d) {
      const Comp& C = comp_[d];
      for (size_t c = 0; c < C.size(); ++c) {
        if (C.cellLo[c] >= 0) div[C.cellLo[c]] += C.flux[c];
        if (C.cellHi[c] >= 0) div[C.cellHi[c]] -= C.flux[c];
      }
    }
    double worst = 0;
    for (int k = 0; k < grid_.nz(); ++k)
      for (int j = 0; j < grid_.ny(); ++j)
        for (int i = 0; i < grid_.nx(); ++i) {
          const size_t c = grid_.cell(i, j, k);
          const double V = grid_.cellVolume(i, j, k);
          const double r = (div[c] + (eps_[c] - epsOld_[c]) * V / dt) * dt / V;
          worst = std::max(worst, std::fabs(r));
        }
    st.continuityResidual = worst;
  }
  epsOld_ = eps_;
  cellFieldsValid_ = false;
  return st;
}

void FluidSolver::setParticles(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r,
                               const double* meanDrag) {
  pid_.resize(n);
  for (size_t p = 0; p < n; ++p) pid_[p] = ids ? ids[p] : static_cast<uint64_t>(p);
  px_.assign(x, x + 3 * n);
  pv_.assign(v, v + 3 * n);
  pr_.assign(r, r + n);
  kernel_.map(n, x);
  unmapped_ = 0;
  // eps = 1 - sum_p V_p w_pc / V_c, floored (physics.md 4).
  std::vector<double> solidVol(grid_.cells(), 0.0);
  for (size_t p = 0; p < n; ++p) {
    if (!kernel_.mapped(p)) {
      ++unmapped_;
      continue;
    }
    const double vp = 4.0 / 3.0 * kPi * r[p] * r[p] * r[p];
    kernel_.forEach(p, [&](size_t cell, double w) { solidVol[cell] += vp * w; });
  }
  for (int k = 0; k < grid_.nz(); ++k)
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t c = grid_.cell(i, j, k);
        eps_[c] = solidCell_[c] ? 1.0 : std::max(prm_.voidFloor, 1.0 - solidVol[c] / grid_.cellVolume(i, j, k));
      }
  // Appearing and vanishing particles: their volume counts as present in eps^n as well
  // (ids compared with the previous call; both lists are in the DEM's order).
  {
    std::vector<uint64_t> prevSorted = prevIds_, curSorted = pid_;
    std::sort(prevSorted.begin(), prevSorted.end());
    std::sort(curSorted.begin(), curSorted.end());
    auto present = [](const std::vector<uint64_t>& list, uint64_t id) { return std::binary_search(list.begin(), list.end(), id); };
    for (size_t p = 0; p < n; ++p) {
      if (!kernel_.mapped(p) || present(prevSorted, pid_[p])) continue;
      const double vp = 4.0 / 3.0 * kPi * r[p] * r[p] * r[p];
      kernel_.forEach(p, [&](size_t cell, double w) { epsOld_[cell] -= vp * w / grid_.cellVolume(cell); });
    }
    std::vector<double> gone;
    std::vector<double> goneR;
    for (size_t q = 0; q < prevIds_.size(); ++q)
      if (!present(curSorted, prevIds_[q])) {
        gone.insert(gone.end(), {prevX_[3 * q], prevX_[3 * q + 1], prevX_[3 * q + 2]});
        goneR.push_back(prevR_[q]);
      }
    if (!goneR.empty()) {
      scratchKernel_.map(goneR.size(), gone.data());
      for (size_t q = 0; q < goneR.size(); ++q) {
        const double vp = 4.0 / 3.0 * kPi * goneR[q] * goneR[q] * goneR[q];
        scratchKernel_.forEach(q, [&](size_t cell, double w) { epsOld_[cell] += vp * w / grid_.cellVolume(cell); });
      }
    }
    prevIds_ = pid_;
    prevX_ = px_;
    prevR_ = pr_;
  }
  // Drag coefficients at the current fluid state, and the cell force / coefficient fields.
  std::vector<double> us, gs, es, beta;
  sample(us, gs, es, beta);
  std::vector<double> cellF(3 * grid_.cells(), 0.0), cellK(grid_.cells(), 0.0);
  for (size_t p = 0; p < n; ++p) {
    if (!kernel_.mapped(p)) continue;
    const double F[3] = {meanDrag ? meanDrag[3 * p] : 0.0, meanDrag ? meanDrag[3 * p + 1] : 0.0,
                         meanDrag ? meanDrag[3 * p + 2] : 0.0};
    kernel_.forEach(p, [&](size_t cell, double w) {
      for (int q = 0; q < 3; ++q) cellF[3 * cell + q] -= w * F[q];  // reaction on the fluid
      cellK[cell] += w * beta[p];
    });
  }
  // Cell quantities to the two faces of each cell along each component: half each, or all
  // to the free one when the other is fixed (symmetry plane, grain, inlet).
  sourceTotal_ = {0, 0, 0};
  sourceLost_ = {0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    std::fill(C.src.begin(), C.src.end(), 0.0);
    std::fill(C.kimp.begin(), C.kimp.end(), 0.0);
    const int md = grid_.ax[d].n();
    for (int k = 0; k < grid_.nz(); ++k)
      for (int j = 0; j < grid_.ny(); ++j)
        for (int i = 0; i < grid_.nx(); ++i) {
          const size_t cell = grid_.cell(i, j, k);
          const double F = cellF[3 * cell + d], K = cellK[cell];
          if (F == 0.0 && K == 0.0) continue;
          int q[3] = {i, j, k};
          const int ci = q[d];
          q[d] = ci;
          const size_t f0 = C.index(q[0], q[1], q[2]);
          q[d] = C.per[d] ? (ci + 1) % md : ci + 1;
          const size_t f1 = C.index(q[0], q[1], q[2]);
          const bool free0 = C.kind[f0] != Fixed, free1 = C.kind[f1] != Fixed;
          if (free0 && free1) {
            C.src[f0] += 0.5 * F;
            C.src[f1] += 0.5 * F;
            C.kimp[f0] += 0.5 * K;
            C.kimp[f1] += 0.5 * K;
          } else if (free0 || free1) {
            const size_t f = free0 ? f0 : f1;
            C.src[f] += F;
            C.kimp[f] += K;
          } else {
            sourceLost_[d] += F;
          }
        }
    double s = 0;
    for (double q : C.src) s += q;
    sourceTotal_[d] = s;
  }
}

void FluidSolver::updateCellFields() const {
  if (cellFieldsValid_) return;
  const size_t nc = grid_.cells();
  cellU_.assign(3 * nc, 0.0);
  cellG_.assign(3 * nc, 0.0);
  cellN_.assign(3 * nc, 0);
  const double po = prm_.outletPressure;
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    for (size_t c = 0; c < C.size(); ++c) {
      const int32_t lo = C.cellLo[c], hi = C.cellHi[c];
      if (lo >= 0) cellU_[3 * lo + d] += 0.5 * C.u[c];
      if (hi >= 0) cellU_[3 * hi + d] += 0.5 * C.u[c];
      if (C.kind[c] == Fixed) continue;
      const double pl = lo >= 0 ? p_[lo] : po, pr = hi >= 0 ? p_[hi] : po;
      const double g = (pr - pl) / C.gdist[c];
      if (lo >= 0) {
        cellG_[3 * lo + d] += g;
        ++cellN_[3 * lo + d];
      }
      if (hi >= 0) {
        cellG_[3 * hi + d] += g;
        ++cellN_[3 * hi + d];
      }
    }
  }
  // Periodic cases carry the imposed mean gradient outside p.
  for (size_t q = 0; q < 3 * nc; ++q)
    cellG_[q] = (cellN_[q] ? cellG_[q] / cellN_[q] : 0.0) + prm_.meanPressureGradient[q % 3];
  cellFieldsValid_ = true;
}

const std::vector<double>& FluidSolver::cellVelocities() const {
  updateCellFields();
  return cellU_;
}

const std::vector<double>& FluidSolver::cellPressureGradients() const {
  updateCellFields();
  return cellG_;
}

void FluidSolver::sample(std::vector<double>& u, std::vector<double>& gradp, std::vector<double>& eps,
                         std::vector<double>& beta) const {
  const size_t n = kernel_.particles();
  u.assign(3 * n, 0.0);
  gradp.assign(3 * n, 0.0);
  eps.assign(n, 1.0);
  beta.assign(n, 0.0);
  // Cell-centre fields once per field state (setParticles and the sample after the step
  // of the previous window see the same fields), then the kernel sums per particle.
  if (n > 0) updateCellFields();
  for (size_t p = 0; p < n; ++p) {
    if (!kernel_.mapped(p)) continue;
    double su[3] = {0, 0, 0}, sg[3] = {0, 0, 0}, se = 0;
    kernel_.forEach(p, [&](size_t cell, double w) {
      for (int q = 0; q < 3; ++q) {
        su[q] += w * cellU_[3 * cell + q];
        sg[q] += w * cellG_[3 * cell + q];
      }
      se += w * eps_[cell];
    });
    double slip2 = 0;
    for (int q = 0; q < 3; ++q) {
      u[3 * p + q] = su[q];
      gradp[3 * p + q] = sg[q];
      const double s = su[q] - pv_[3 * p + q];
      slip2 += s * s;
    }
    eps[p] = se;
    drag::Params dp = prm_.drag;
    dp.d = 2.0 * pr_[p];
    beta[p] = law_(dp, se, std::sqrt(slip2));
  }
}

double FluidSolver::pressureDrop() const {
  if (grid_.ax[2].periodic) return prm_.meanPressureGradient[2] * -grid_.ax[2].length();
  // Area average over the fluid cells of the first layer, extrapolated to the inlet face.
  const Axis& Z = grid_.ax[2];
  double sum = 0, area = 0;
  for (int j = 0; j < grid_.ny(); ++j)
    for (int i = 0; i < grid_.nx(); ++i) {
      const size_t c0 = grid_.cell(i, j, 0);
      if (solidCell_[c0]) continue;
      const double A = grid_.ax[0].width[i] * grid_.ax[1].width[j];
      double pin = p_[c0];
      if (Z.n() > 1) pin += (p_[c0] - p_[grid_.cell(i, j, 1)]) * 0.5 * Z.width[0] / Z.centreDistance(1);
      sum += A * pin;
      area += A;
    }
  return (area > 0 ? sum / area : 0.0) - prm_.outletPressure;
}

double FluidSolver::superficialVelocity(int d) const {
  // Volume average of u_d over the box: sum over faces of u * (control volume).
  const Comp& C = comp_[d];
  double s = 0;
  for (int k = 0; k < C.n[2]; ++k)
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i)
        s += C.u[C.index(i, j, k)] * C.cvw[0][i] * C.cvw[1][j] * C.cvw[2][k];
  return s / (grid_.ax[0].length() * grid_.ax[1].length() * grid_.ax[2].length());
}

double FluidSolver::minVoidFraction() const {
  double m = 1.0;
  for (size_t c = 0; c < eps_.size(); ++c)
    if (!solidCell_[c]) m = std::min(m, eps_[c]);
  return m;
}

double FluidSolver::courant(double dt) const {
  double m = 0;
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    for (int k = 0; k < C.n[2]; ++k)
      for (int j = 0; j < C.n[1]; ++j)
        for (int i = 0; i < C.n[0]; ++i) {
          const int idx[3] = {i, j, k};
          const double w = C.cvw[d][idx[d]];
          m = std::max(m, std::fabs(C.u[C.index(i, j, k)]) * dt / w);
        }
  }
  return m;
}

void FluidSolver::writeState(Hdf5File& f) const {
  const std::array<size_t, 3> nc = {static_cast<size_t>(grid_.nz()), static_cast<size_t>(grid_.ny()),
                                    static_cast<size_t>(grid_.nx())};
  f.write<double>("/fields/p", p_, {nc[0], nc[1], nc[2]});
  f.write<double>("/fields/eps", eps_, {nc[0], nc[1], nc[2]});
  f.write<uint64_t>("/particles/id", prevIds_);
  f.write<double>("/particles/position", prevX_, {prevIds_.size(), 3});
  f.write<double>("/particles/radius", prevR_);
  const char* names[3] = {"/fields/u_x", "/fields/u_y", "/fields/u_z"};
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    f.write<double>(names[d], C.u,
                    {static_cast<size_t>(C.n[2]), static_cast<size_t>(C.n[1]), static_cast<size_t>(C.n[0])});
  }
}

void FluidSolver::readState(Hdf5File& f) {
  p_ = f.readExact<double>("/fields/p", grid_.cells());
  eps_ = f.readExact<double>("/fields/eps", grid_.cells());
  epsOld_ = eps_;
  prevIds_ = f.read<uint64_t>("/particles/id");
  prevX_ = f.readExact<double>("/particles/position", 3 * prevIds_.size());
  prevR_ = f.readExact<double>("/particles/radius", prevIds_.size());
  const char* names[3] = {"/fields/u_x", "/fields/u_y", "/fields/u_z"};
  for (int d = 0; d < 3; ++d) {
    comp_[d].u = f.readExact<double>(names[d], comp_[d].size());
    comp_[d].uOld = comp_[d].u;
    computeFaceEps(eps_, d, comp_[d].epsF);
  }
  computeFluxes();
  cellFieldsValid_ = false;
}

}  // namespace cfddem::fluid
