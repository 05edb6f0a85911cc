// FluidSolver, the viscous stress at the particles: the net viscous force of the momentum
// equation's operator per velocity unknown and its cell-centre divergence div tau, for
// model A's particle force V_p div tau (Zhou et al. 2010, JFM 661; docs/physics.md §2).
#include <cmath>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

// The viscous part of assembleMomentum (MomentumAssembly.cpp) applied to the current velocity:
// the arm coefficients mu eps_f A / l, the tangential walls (u = 0 at half a cell) and the
// Shortley-Weller cuts (the arm to a fixed neighbour shortened to theta l with u = 0 there).
// Two paths with the same arithmetic, so the same bits: after a step the assembled momentum
// matrix holds the arm coefficients (its off-diagonals, cut arms zeroed) and viscSelf the
// rest, and Stencil7::armDifferences applies them; before one (a restored or set-up state,
// or eps changed by setParticles) the coefficients are recomputed here with the assembly's
// expressions, the cut arms left out of the arm sum and their coef / theta added to the self
// term in the assembly's order.
void FluidSolver::viscousForces(int d, std::vector<double>& f, const std::vector<uint8_t>* need) const {
  if (!viscousMatrixValid_) {
    viscousForcesFromGeometry(d, f, need);
    return;
  }
  const Comp& C = comp_[d];
  f.resize(C.size());  // every entry written below
  C.m.armDifferences(C.u, C.viscSelf, f);
  if (need)
    for (size_t c = 0; c < C.size(); ++c)
      if (!(*need)[c]) f[c] = 0.0;
}

void FluidSolver::viscousForcesFromGeometry(int d, std::vector<double>& f, const std::vector<uint8_t>* need) const {
  const Comp& C = comp_[d];
  f.assign(C.size(), 0.0);
  const double mu = prm_.mu;
  const int64_t st[3] = {1, C.n[0], static_cast<int64_t>(C.n[0]) * C.n[1]};
  const int md = grid_.ax[d].n();
  const double* u = C.u.data();
  // Arm s (0: minus, 1: plus) along axis a of unknown c at idx: its coefficient
  // mu eps_f A / l and its neighbour (assembleMomentum's expressions); false when absent.
  auto arm = [&](size_t c, const int idx[3], int a, int s, double& coef, size_t& nb) {
    const double len = s ? C.dPlus[a][idx[a]] : C.dMinus[a][idx[a]];
    if (!(len > 0)) return false;
    const double areaA = C.cvw[(a + 1) % 3][idx[(a + 1) % 3]] * C.cvw[(a + 2) % 3][idx[(a + 2) % 3]];
    const double invLen = s ? C.invPlus[a][idx[a]] : C.invMinus[a][idx[a]];
    int q = idx[a] + (s ? 1 : -1);
    if (q < 0) q += C.n[a];
    else if (q >= C.n[a]) q -= C.n[a];
    nb = static_cast<size_t>(static_cast<int64_t>(c) + (q - idx[a]) * st[a]);
    double ev;
    if (a == d) {  // the cell between the two unknowns along d
      int cd = s ? idx[d] : idx[d] - 1;
      if (cd < 0) cd += md;
      if (cd >= md) cd -= md;
      int r[3] = {idx[0], idx[1], idx[2]};
      r[d] = cd;
      ev = eps_[grid_.cell(r[0], r[1], r[2])];
    } else {
      ev = 0.5 * (C.epsF[c] + C.epsF[nb]);
    }
    const double g = areaA * invLen;
    coef = mu * ev * g;
    return true;
  };
  selfScratch_.assign(C.size(), 0.0);
  team_.each(C.n[2], [&](int k) {
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) {
        const size_t c = C.index(i, j, k);
        if (C.kind[c] == Fixed || (need && !(*need)[c])) continue;
        const int idx[3] = {i, j, k};
        double sum = 0, tan = 0;
        for (int a = 0; a < 3; ++a)
          for (int s = 0; s < 2; ++s) {
            double coef;
            size_t nb;
            if (arm(c, idx, a, s, coef, nb)) {
              if (!(C.cutArms[c] >> (2 * a + s) & 1u)) sum += coef * (u[nb] - u[c]);
            } else if (a != d) {  // a wall or the inlet beside the unknown: u = 0 half a cell away
              const Face fc = grid_.face[2 * a + s];
              const double areaA = C.cvw[(a + 1) % 3][idx[(a + 1) % 3]] * C.cvw[(a + 2) % 3][idx[(a + 2) % 3]];
              if (fc == Face::Wall || fc == Face::Inlet) tan += areaA * 2.0 / grid_.ax[a].width[idx[a]];
            }
          }
        f[c] = sum;
        selfScratch_[c] = mu * C.epsF[c] * tan;
      }
  });
  // A cut arm: its neighbour term coef (u_nb - u_c) becomes -coef u_c / theta (Shortley-Weller).
  for (const Cut& cut : C.cuts) {
    const size_t c = cut.index;
    if (C.kind[c] == Fixed || (need && !(*need)[c])) continue;
    const int idx[3] = {static_cast<int>(c % C.n[0]), static_cast<int>((c / C.n[0]) % C.n[1]),
                        static_cast<int>(c / (static_cast<size_t>(C.n[0]) * C.n[1]))};
    double coef;
    size_t nb;
    if (!arm(c, idx, cut.arm / 2, cut.arm % 2, coef, nb)) continue;
    selfScratch_[c] += coef / cut.theta;
  }
  for (size_t c = 0; c < C.size(); ++c)
    if (C.kind[c] != Fixed && !(need && !(*need)[c])) f[c] = f[c] - selfScratch_[c] * u[c];
}

void FluidSolver::updateStressDivergence(const std::vector<uint8_t>* cells) const {
  updateCellFields(false);
  if (stressValid_) return;
  if (viscousMatrixValid_) cells = nullptr;  // from the matrix the whole field costs less than a mask
  const size_t nc = grid_.cells();
  cellS_.resize(3 * nc);
  std::vector<double>& f = viscF_;  // kept between calls (no allocation per step)
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    // Only the unknowns on the faces of the cells asked for (the particles' kernels): the
    // others are not read (sample() sums the kernel cells only).
    if (cells) {
      needUnknown_.assign(C.size(), 0);
      for (const int32_t cell : stressCells_) {
        const size_t nx = static_cast<size_t>(grid_.nx()), ny = static_cast<size_t>(grid_.ny());
        int q[3] = {static_cast<int>(cell % nx), static_cast<int>((cell / nx) % ny), static_cast<int>(cell / (nx * ny))};
        needUnknown_[C.index(q[0], q[1], q[2])] = 1;
        q[d] = C.per[d] ? (q[d] + 1) % C.n[d] : q[d] + 1;
        needUnknown_[C.index(q[0], q[1], q[2])] = 1;
      }
    }
    viscousForces(d, f, cells ? &needUnknown_ : nullptr);
    // Per cell, the mean of div(eps tau) / eps at its free unknowns below and above along d
    // (a gather over the cell's two faces, the lower first, so planes can be shared).
    // div(eps tau) / eps at each unknown (eps_f V of its own control volume), once per
    // unknown in a pass over the unknowns; ok marks the unknowns that count (free, with a
    // fluid volume).
    std::vector<double>& q = faceScratch_;
    std::vector<uint8_t>& ok = faceOk_;
    q.resize(C.size());
    ok.resize(C.size());
    forUnknownRows(d, [&](size_t c, int i, int j, int k) {
      if (cells && !needUnknown_[c]) return;
      const double eV = C.epsF[c] * C.cvw[0][i] * C.cvw[1][j] * C.cvw[2][k];
      const bool counts = C.kind[c] != Fixed && eV > 0;
      ok[c] = counts;
      q[c] = counts ? f[c] / eV : 0.0;
    });
    forCellFaceRows(d, [&](size_t cellRow, size_t loRow, size_t hiRow, int, int) {
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t cell = cellRow + static_cast<size_t>(i);
        if (cells && !(*cells)[cell]) continue;
        const size_t lo = loRow + static_cast<size_t>(i), hi = hiOf(d, loRow, hiRow, i);
        double sum = 0;
        int count = 0;
        if (ok[lo]) {
          sum += q[lo];
          ++count;
        }
        if (ok[hi]) {
          sum += q[hi];
          ++count;
        }
        cellS_[3 * cell + d] = count ? sum / count : 0.0;
      }
    });
  }
  stressValid_ = cells == nullptr;  // a partial field is recomputed on the next call
}

void FluidSolver::updateStressDivergenceAtParticles() const {
  if (viscousMatrixValid_) {
    updateStressDivergence();
    return;
  }
  // The cells of the mapped particles' kernels, in first-touch order.
  stressMask_.assign(grid_.cells(), 0);
  stressCells_.clear();
  for (size_t p = 0; p < kernel_.particles(); ++p) {
    if (!kernel_.mapped(p)) continue;
    kernel_.forEach(p, [&](size_t cell, double) {
      if (!stressMask_[cell]) {
        stressMask_[cell] = 1;
        stressCells_.push_back(static_cast<int32_t>(cell));
      }
    });
  }
  updateStressDivergence(&stressMask_);
}

const std::vector<double>& FluidSolver::cellStressDivergence() const {
  updateCellFields(false);  // invalidates the stress when the state changed
  updateStressDivergence();
  return cellS_;
}

}  // namespace cfddem::fluid
