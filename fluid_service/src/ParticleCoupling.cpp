// FluidSolver, particle coupling: the particles' volume and drag spread onto the grid by the
// kernel, and the fluid sampled back at the particles with the drag law (docs/physics.md §2, 4).
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void FluidSolver::storeParticles(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r) {
  pid_.resize(n);
  for (size_t p = 0; p < n; ++p) pid_[p] = ids ? ids[p] : static_cast<uint64_t>(p);
  px_.assign(x, x + 3 * n);
  pv_.assign(v, v + 3 * n);
  pr_.assign(r, r + n);
  kernel_.map(n, x);
  unmapped_ = 0;
  for (size_t p = 0; p < n; ++p) unmapped_ += kernel_.mapped(p) ? 0 : 1;
}

void FluidSolver::setParticles(size_t n, const uint64_t* ids, const double* x, const double* v, const double* r,
                               const double* meanDrag, double dtComing) {
  storeParticles(n, ids, x, v, r);
  viscousMatrixValid_ = false;  // eps changes below
  const auto volume = [](double rad) { return 4.0 / 3.0 * kPi * rad * rad * rad; };
  // Appearing and vanishing particles (ids compared with the previous call; both lists are
  // in the DEM's order).
  std::vector<uint64_t> prevSorted = prevIds_, curSorted = pid_;
  std::sort(prevSorted.begin(), prevSorted.end());
  std::sort(curSorted.begin(), curSorted.end());
  auto present = [](const std::vector<uint64_t>& list, uint64_t id) { return std::binary_search(list.begin(), list.end(), id); };
  // Ghosts: last call's ghosts and the particles that just left across an open face, moved
  // on by one step; kept while their kernel still reaches inside (setParticles doc).
  std::vector<double> gx, gv, gr, goneX, goneR;
  for (size_t q = 0; q < ghostR_.size(); ++q) {
    gx.insert(gx.end(), {ghostX_[3 * q], ghostX_[3 * q + 1], ghostX_[3 * q + 2]});
    gv.insert(gv.end(), {ghostV_[3 * q], ghostV_[3 * q + 1], ghostV_[3 * q + 2]});
    gr.push_back(ghostR_[q]);
  }
  for (size_t q = 0; q < prevIds_.size(); ++q) {
    if (present(curSorted, prevIds_[q])) continue;
    gx.insert(gx.end(), {prevX_[3 * q], prevX_[3 * q + 1], prevX_[3 * q + 2]});
    gv.insert(gv.end(), {prevV_[3 * q], prevV_[3 * q + 1], prevV_[3 * q + 2]});
    gr.push_back(prevR_[q]);
  }
  // A ghost while its kernel straddles an open face and the step carries it further out;
  // otherwise (it vanished inside the domain, or stopped) it leaves eps^n as well.
  std::vector<double> fracWas(gr.size(), 1.0);
  const std::vector<double> gxWas = gx;
  if (!gr.empty()) {
    scratchKernel_.map(gr.size(), gx.data());
    for (size_t q = 0; q < gr.size(); ++q) fracWas[q] = scratchKernel_.insideFraction(q);
  }
  for (size_t q = 0; q < gr.size(); ++q)
    for (int a = 0; a < 3; ++a) gx[3 * q + a] += gv[3 * q + a] * dtComing;
  ghostX_.clear();
  ghostV_.clear();
  ghostR_.clear();
  if (!gr.empty()) {
    scratchKernel_.map(gr.size(), gx.data());
    for (size_t q = 0; q < gr.size(); ++q) {
      if (fracWas[q] < 1.0 && scratchKernel_.mapped(q) && scratchKernel_.insideFraction(q) < fracWas[q]) {
        ghostX_.insert(ghostX_.end(), {gx[3 * q], gx[3 * q + 1], gx[3 * q + 2]});
        ghostV_.insert(ghostV_.end(), {gv[3 * q], gv[3 * q + 1], gv[3 * q + 2]});
        ghostR_.push_back(gr[q]);
      } else {
        goneX.insert(goneX.end(), {gxWas[3 * q], gxWas[3 * q + 1], gxWas[3 * q + 2]});
        goneR.push_back(gr[q]);
      }
    }
  }
  // eps = 1 - sum_p V_p w_pc / V_c over particles and ghosts, floored (docs/physics.md §4).
  // Per-window scratch fields kept between calls (no allocation of whole fields per window).
  std::vector<double>& solidVol = solidVolScratch_;
  solidVol.resize(grid_.cells());
  if (!ghostR_.empty()) scratchKernel_.map(ghostR_.size(), ghostX_.data());
  // By blocks of planes on the thread team (one block on one thread): a block takes every
  // particle's share in its planes, the particles in order, so each cell's sum is formed as
  // in one pass over the particles, whatever the blocks.
  const size_t planeCells = static_cast<size_t>(grid_.nx()) * grid_.ny();
  const int nz = grid_.nz();
  const int blocks = team_.threads() == 1 ? 1 : std::min(nz, 8 * team_.threads());
  team_.each(blocks, [&](int b) {
    const int k0 = nz * b / blocks, k1 = nz * (b + 1) / blocks;
    std::fill(solidVol.begin() + k0 * planeCells, solidVol.begin() + k1 * planeCells, 0.0);
    for (size_t p = 0; p < n; ++p) {
      if (!kernel_.mapped(p)) continue;
      const double vp = volume(r[p]);
      kernel_.forEachInPlanes(p, k0, k1, [&](size_t cell, double w) { solidVol[cell] += vp * w; });
    }
    for (size_t q = 0; q < ghostR_.size(); ++q) {
      const double vp = volume(ghostR_[q]);
      scratchKernel_.forEachInPlanes(q, k0, k1, [&](size_t cell, double w) { solidVol[cell] += vp * w; });
    }
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < grid_.ny(); ++j)
        for (int i = 0; i < grid_.nx(); ++i) {
          const size_t c = grid_.cell(i, j, k);
          eps_[c] = solidCell_[c] ? 1.0 : std::max(prm_.voidFloor, 1.0 - solidVol[c] / grid_.cellVolume(i, j, k));
        }
  });
  volumeAppeared_ = 0;
  volumeVanished_ = 0;
  {
    // Appearing particles, in eps^n one step upstream of x (docs/physics.md §4; setParticles doc).
    std::vector<double> came, cameR;
    for (size_t p = 0; p < n; ++p) {
      if (!kernel_.mapped(p) || present(prevSorted, pid_[p])) continue;
      came.insert(came.end(), {x[3 * p] - v[3 * p] * dtComing, x[3 * p + 1] - v[3 * p + 1] * dtComing,
                               x[3 * p + 2] - v[3 * p + 2] * dtComing});
      cameR.push_back(r[p]);
    }
    if (!cameR.empty()) {
      scratchKernel_.map(cameR.size(), came.data());
      for (size_t q = 0; q < cameR.size(); ++q) {
        const double vp = volume(cameR[q]);
        scratchKernel_.forEach(q, [&](size_t cell, double w) {
          epsOld_[cell] -= vp * w / grid_.cellVolume(cell);
          volumeAppeared_ += vp * w;
        });
      }
    }
    if (!goneR.empty()) {
      scratchKernel_.map(goneR.size(), goneX.data());
      for (size_t q = 0; q < goneR.size(); ++q) {
        const double vp = volume(goneR[q]);
        scratchKernel_.forEach(q, [&](size_t cell, double w) {
          epsOld_[cell] += vp * w / grid_.cellVolume(cell);
          volumeVanished_ += vp * w;
        });
      }
    }
    prevIds_ = pid_;
    prevX_ = px_;
    prevV_ = pv_;
    prevR_ = pr_;
  }
  // Drag coefficients at the current fluid state, and the cell force / coefficient fields.
  std::vector<double> us, gs, es, beta;
  sample(us, gs, es, beta);
  std::vector<double>& cellF = cellFScratch_;
  std::vector<double>& cellK = cellKScratch_;
  cellF.resize(3 * grid_.cells());
  cellK.resize(grid_.cells());
  team_.each(blocks, [&](int b) {  // by blocks of planes, the particles in order (as eps above)
    const int k0 = nz * b / blocks, k1 = nz * (b + 1) / blocks;
    std::fill(cellF.begin() + 3 * k0 * planeCells, cellF.begin() + 3 * k1 * planeCells, 0.0);
    std::fill(cellK.begin() + k0 * planeCells, cellK.begin() + k1 * planeCells, 0.0);
    for (size_t p = 0; p < n; ++p) {
      if (!kernel_.mapped(p)) continue;
      const double F[3] = {meanDrag ? meanDrag[3 * p] : 0.0, meanDrag ? meanDrag[3 * p + 1] : 0.0,
                           meanDrag ? meanDrag[3 * p + 2] : 0.0};
      kernel_.forEachInPlanes(p, k0, k1, [&](size_t cell, double w) {
        for (int q = 0; q < 3; ++q) cellF[3 * cell + q] -= w * F[q];  // reaction on the fluid
        cellK[cell] += w * beta[p];
      });
    }
  });
  // Cell quantities to the two faces of each cell along each component: half each, or all
  // to the free one when the other is fixed (symmetry plane, grain, inlet). On the thread
  // team by planes (x and y components) or rows (z): the two faces of a cell along d lie in
  // its plane (row), and each face receives its two cells in the order of one pass.
  sourceTotal_ = {0, 0, 0};
  sourceLost_ = {0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    const int md = grid_.ax[d].n();
    auto cellToFaces = [&](int i, int j, int k, double& lost) {
      const size_t cell = grid_.cell(i, j, k);
      const double F = cellF[3 * cell + d], K = cellK[cell];
      if (F == 0.0 && K == 0.0) return;
      int q[3] = {i, j, k};
      const int ci = q[d];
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
        lost += F;
      }
    };
    std::array<double, 1> lost{};
    if (d < 2) {
      lost = team_.eachSum<1>(grid_.nz(), [&](int k) {
        const size_t a = C.index(0, 0, k), b = a + static_cast<size_t>(C.n[0]) * C.n[1];
        std::fill(C.src.begin() + a, C.src.begin() + b, 0.0);
        std::fill(C.kimp.begin() + a, C.kimp.begin() + b, 0.0);
        double l = 0;
        for (int j = 0; j < grid_.ny(); ++j)
          for (int i = 0; i < grid_.nx(); ++i) cellToFaces(i, j, k, l);
        return std::array<double, 1>{l};
      });
    } else {
      lost = team_.eachSum<1>(grid_.ny(), [&](int j) {
        for (int k = 0; k < C.n[2]; ++k) {
          const size_t a = C.index(0, j, k), b = a + static_cast<size_t>(C.n[0]);
          std::fill(C.src.begin() + a, C.src.begin() + b, 0.0);
          std::fill(C.kimp.begin() + a, C.kimp.begin() + b, 0.0);
        }
        double l = 0;
        for (int k = 0; k < grid_.nz(); ++k)
          for (int i = 0; i < grid_.nx(); ++i) cellToFaces(i, j, k, l);
        return std::array<double, 1>{l};
      });
    }
    sourceLost_[d] = lost[0];
    sourceTotal_[d] = team_.rangeSum<1>(C.src.size(), 4096, [&](size_t lo, size_t hi) {
      double t = 0;
      for (size_t c = lo; c < hi; ++c) t += C.src[c];
      return std::array<double, 1>{t};
    })[0];
  }
}

void FluidSolver::setParticlesFrozen(size_t n, const uint64_t* ids, const double* x, const double* v,
                                     const double* r) {
  storeParticles(n, ids, x, v, r);
  sourceTotal_ = {0, 0, 0};
  sourceLost_ = {0, 0, 0};
}

void FluidSolver::sample(std::vector<double>& u, std::vector<double>& gradp, std::vector<double>& eps,
                         std::vector<double>& beta, std::vector<double>* stressDivergence) const {
  const size_t n = kernel_.particles();
  if (stressDivergence) stressDivergence->assign(3 * n, 0.0);
  u.assign(3 * n, 0.0);
  gradp.assign(3 * n, 0.0);
  eps.assign(n, 1.0);
  beta.assign(n, 0.0);
  // Cell-centre fields once per field state (setParticles and the sample after the step
  // of the previous window see the same fields), then the kernel sums per particle.
  const bool interpolate = prm_.sampling == FluidParams::Sampling::Interpolate;
  if (n > 0) updateCellFields(!interpolate);
  if (n > 0 && stressDivergence) updateStressDivergenceAtParticles();
  const MacInterpolation resolved = velocityInterpolation();
  // Each particle's sums on its own (the particles shared by the thread team).
  team_.range(n, 8, [&](size_t plo, size_t phi) {
  for (size_t p = plo; p < phi; ++p) {
    if (!kernel_.mapped(p)) continue;
    double su[3] = {0, 0, 0}, sg[3] = {0, 0, 0}, ss[3] = {0, 0, 0}, se = 0;
    // The kernel sums, compiled for each combination of the two optional fields (the kernel
    // mean of the cell velocities, unless interpolated; div tau when asked for).
    auto sums = [&](auto withU, auto withS) {
      kernel_.forEach(p, [&](size_t cell, double w) {
        for (int q = 0; q < 3; ++q) {
          if constexpr (decltype(withU)::value) su[q] += w * cellU_[3 * cell + q];
          sg[q] += w * cellG_[3 * cell + q];
        }
        if constexpr (decltype(withS)::value)
          for (int q = 0; q < 3; ++q) ss[q] += w * cellS_[3 * cell + q];
        se += w * eps_[cell];
      });
    };
    using Yes = std::true_type;
    using No = std::false_type;
    if (interpolate) stressDivergence ? sums(No{}, Yes{}) : sums(No{}, No{});
    else stressDivergence ? sums(Yes{}, Yes{}) : sums(Yes{}, No{});
    // The weights sum to the inside fraction (Kernel.hpp): the sample is their mean.
    const double inside = kernel_.insideFraction(p);
    for (int q = 0; q < 3; ++q) {
      su[q] /= inside;
      sg[q] /= inside;
    }
    se /= inside;
    if (interpolate) {
      const auto ui = resolved.velocity({px_[3 * p], px_[3 * p + 1], px_[3 * p + 2]});
      for (int q = 0; q < 3; ++q) su[q] = ui[q];
    }
    double slip2 = 0;
    for (int q = 0; q < 3; ++q) {
      u[3 * p + q] = su[q];
      gradp[3 * p + q] = sg[q];
      if (stressDivergence) (*stressDivergence)[3 * p + q] = ss[q] / inside;
      const double s = su[q] - pv_[3 * p + q];
      slip2 += s * s;
    }
    eps[p] = se;
    drag::Params dp = prm_.drag;
    dp.d = 2.0 * pr_[p];
    beta[p] = law_(dp, se, std::sqrt(slip2));
  }
  });
}

}  // namespace cfddem::fluid
