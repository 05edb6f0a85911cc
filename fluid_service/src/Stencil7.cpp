#include "cfddem/fluid/Stencil7.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace cfddem::fluid {

namespace {
void wrap(int n, bool periodic, std::vector<int>& m, std::vector<int>& p) {
  m.resize(n);
  p.resize(n);
  for (int i = 0; i < n; ++i) {
    m[i] = i > 0 ? i - 1 : (periodic ? n - 1 : 0);
    p[i] = i < n - 1 ? i + 1 : (periodic ? 0 : n - 1);
  }
}
}  // namespace

void Stencil7::resize(int nx, int ny, int nz, bool px, bool py, bool pz) {
  nx_ = nx;
  ny_ = ny;
  nz_ = nz;
  const size_t n = static_cast<size_t>(nx) * ny * nz;
  for (auto* v : {&aP, &aW, &aE, &aS, &aN, &aB, &aT, &b}) v->assign(n, 0.0);
  for (auto* v : {&r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_, &ax_, &xn_}) v->assign(n, 0.0);
  wrap(nx, px, im_, ip_);
  wrap(ny, py, jm_, jp_);
  wrap(nz, pz, km_, kp_);
}

// The coefficient and output arrays as raw pointers (no vector indirection in the row loops).
void Stencil7::apply(const std::vector<double>& x, std::vector<double>& y) const {
  const double *P = aP.data(), *W = aW.data(), *E = aE.data(), *S = aS.data(), *N = aN.data(), *B = aB.data(),
               *T = aT.data();
  double* o = y.data();
  team_.each(nz_, [&](int k) {
    forEachCellInPlane(k, x, [&](const Row& r, int i, int iw, int ie) {
      const size_t c = r.base + i;
      o[c] = P[c] * r.xc[i] - W[c] * r.xc[iw] - E[c] * r.xc[ie] - S[c] * r.xs[i] - N[c] * r.xn[i] - B[c] * r.xb[i] -
             T[c] * r.xt[i];
    });
  });
}

void Stencil7::offDiagonal(const std::vector<double>& x, const std::vector<double>& base, std::vector<double>& out) const {
  const double *W = aW.data(), *E = aE.data(), *S = aS.data(), *N = aN.data(), *B = aB.data(), *T = aT.data();
  const double* h0 = base.data();
  double* o = out.data();
  team_.each(nz_, [&](int k) {
    forEachCellInPlane(k, x, [&](const Row& r, int i, int iw, int ie) {
      const size_t c = r.base + i;
      o[c] =
          h0[c] + W[c] * r.xc[iw] + E[c] * r.xc[ie] + S[c] * r.xs[i] + N[c] * r.xn[i] + B[c] * r.xb[i] + T[c] * r.xt[i];
    });
  });
}

void Stencil7::armDifferences(const std::vector<double>& x, const std::vector<double>& self,
                              std::vector<double>& out) const {
  const double *W = aW.data(), *E = aE.data(), *S = aS.data(), *N = aN.data(), *B = aB.data(), *T = aT.data();
  const double* sf = self.data();
  double* o = out.data();
  team_.each(nz_, [&](int k) {
    forEachCellInPlane(k, x, [&](const Row& r, int i, int iw, int ie) {
      const size_t c = r.base + i;
      const double xc = r.xc[i];
      const double sum = W[c] * (r.xc[iw] - xc) + E[c] * (r.xc[ie] - xc) + S[c] * (r.xs[i] - xc) +
                         N[c] * (r.xn[i] - xc) + B[c] * (r.xb[i] - xc) + T[c] * (r.xt[i] - xc);
      o[c] = sum - sf[c] * xc;
    });
  });
}

double Stencil7::jacobi(const std::vector<double>& x, std::vector<double>* xnew, double xbar, double* nf) const {
  const double *P = aP.data(), *W = aW.data(), *E = aE.data(), *S = aS.data(), *N = aN.data(), *B = aB.data(),
               *T = aT.data(), *bb = b.data();
  double* o = xnew ? xnew->data() : nullptr;
  // The sums plane by plane, the planes added in order (Team.hpp); the loop is compiled
  // once with and once without the iterate and the normalisation.
  auto pass = [&](auto writeIterate, auto normalise) {
    constexpr bool kWrite = decltype(writeIterate)::value, kNorm = decltype(normalise)::value;
    return team_.eachSum<2>(nz_, [&](int k) {
      double rs = 0, ns = 0;
      forEachCellInPlane(k, x, [&](const Row& r, int i, int iw, int ie) {
        const size_t c = r.base + i;
        const double ax = P[c] * r.xc[i] - W[c] * r.xc[iw] - E[c] * r.xc[ie] - S[c] * r.xs[i] - N[c] * r.xn[i] -
                          B[c] * r.xb[i] - T[c] * r.xt[i];
        const double res = bb[c] - ax;
        rs += std::fabs(res);
        if constexpr (kWrite) o[c] = r.xc[i] + res / P[c];
        if constexpr (kNorm) {
          const double axbar = (P[c] - W[c] - E[c] - S[c] - N[c] - B[c] - T[c]) * xbar;
          ns += std::fabs(ax - axbar) + std::fabs(bb[c] - axbar);
        }
      });
      return std::array<double, 2>{rs, ns};
    });
  };
  using Yes = std::true_type;
  using No = std::false_type;
  const std::array<double, 2> sums =
      o ? (nf ? pass(Yes{}, Yes{}) : pass(Yes{}, No{})) : (nf ? pass(No{}, Yes{}) : pass(No{}, No{}));
  if (nf) *nf = sums[1] + 1e-300;
  return sums[0];
}

double Stencil7::residualNorm(const std::vector<double>& x) {
  apply(x, ax_);
  double s = 0;
  for (size_t c = 0; c < x.size(); ++c) {
    r_[c] = b[c] - ax_[c];
    s += std::fabs(r_[c]);
  }
  return s;
}

void Stencil7::sweep(std::vector<double>& x, bool forward) const {
  // Lexicographic Gauss-Seidel; per row the terms that do not depend on the in-row
  // predecessor are summed first (vectorisable), leaving a one-term recurrence.
  row_.resize(static_cast<size_t>(nx_));
  double* t = row_.data();
  auto row = [&](int j, int k) {
    const size_t base = index(0, j, k);
    const double* xs = &x[index(0, jm_[j], k)];
    const double* xn = &x[index(0, jp_[j], k)];
    const double* xb = &x[index(0, j, km_[k])];
    const double* xt = &x[index(0, j, kp_[k])];
    double* xc = &x[base];
    const double *P = &aP[base], *W = &aW[base], *E = &aE[base], *S = &aS[base], *N = &aN[base], *B = &aB[base],
                 *T = &aT[base], *bb = &b[base];
    const int n = nx_;
    for (int i = 0; i < n; ++i) t[i] = bb[i] + S[i] * xs[i] + N[i] * xn[i] + B[i] * xb[i] + T[i] * xt[i];
    if (n == 1) {
      xc[0] = (t[0] + W[0] * xc[0] + E[0] * xc[0]) / P[0];
      return;
    }
    if (forward) {
      xc[0] = (t[0] + W[0] * xc[im_[0]] + E[0] * xc[1]) / P[0];
      for (int i = 1; i < n - 1; ++i) xc[i] = (t[i] + E[i] * xc[i + 1] + W[i] * xc[i - 1]) / P[i];
      xc[n - 1] = (t[n - 1] + W[n - 1] * xc[n - 2] + E[n - 1] * xc[ip_[n - 1]]) / P[n - 1];
    } else {
      xc[n - 1] = (t[n - 1] + E[n - 1] * xc[ip_[n - 1]] + W[n - 1] * xc[n - 2]) / P[n - 1];
      for (int i = n - 2; i >= 1; --i) xc[i] = (t[i] + W[i] * xc[i - 1] + E[i] * xc[i + 1]) / P[i];
      xc[0] = (t[0] + E[0] * xc[1] + W[0] * xc[im_[0]]) / P[0];
    }
  };
  if (forward) {
    for (int k = 0; k < nz_; ++k)
      for (int j = 0; j < ny_; ++j) row(j, k);
  } else {
    for (int k = nz_ - 1; k >= 0; --k)
      for (int j = ny_ - 1; j >= 0; --j) row(j, k);
  }
}

double Stencil7::normFactor(const std::vector<double>& x) const {
  // OpenFOAM's normalisation: sum |A x - A xbar| + |b - A xbar|, xbar the mean of x.
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(std::max<size_t>(1, x.size()));
  double s = 0;
  for (size_t c = 0; c < x.size(); ++c) {
    const double axbar = (aP[c] - aW[c] - aE[c] - aS[c] - aN[c] - aB[c] - aT[c]) * mean;
    s += std::fabs(ax_[c] - axbar) + std::fabs(b[c] - axbar);
  }
  return s + 1e-300;
}

LinearStats Stencil7::solve(std::vector<double>& x, double tol, double relTol, int maxIterations) {
  LinearStats st;
  // The mean summed plane by plane in lane sums, the planes in order (Team.hpp).
  const size_t plane = static_cast<size_t>(nx_) * ny_;
  double mean = team_.rangeSum<1>(x.size(), std::max<size_t>(1, plane), [&](size_t lo, size_t hi) {
    return std::array<double, 1>{laneSum(lo, hi, [&](size_t c) { return x[c]; })};
  })[0];
  mean /= static_cast<double>(std::max<size_t>(1, x.size()));
  // The first pass gives the initial residual only (at the small steps of the study the
  // predictor's start already meets the tolerance); each later pass gives the residual of
  // its input and the next Jacobi iterate: the solve stops at the first iterate whose
  // residual meets the target (the one it reports).
  double nf = 0;
  const double r0 = jacobi(x, nullptr, mean, &nf);
  st.initialResidual = r0 / nf;
  st.finalResidual = st.initialResidual;
  const double target = std::max(tol, relTol * st.initialResidual);
  if (st.initialResidual <= target) return st;
  jacobi(x, &xn_, 0.0, nullptr);  // the first iterate (the same arithmetic as the pass above)
  double previous = st.initialResidual;
  for (int it = 0; it < maxIterations; ++it) {
    x.swap(xn_);
    st.iterations = it + 1;
    st.finalResidual = jacobi(x, &xn_, 0.0, nullptr) / nf;
    if (st.finalResidual <= target) return st;
    // Slow contraction: the system is diffusion-dominated; Krylov does far better.
    if (it >= 1 && st.finalResidual > 0.5 * previous) {
      residualNorm(x);  // r_ = b - A x for the Krylov start
      return bicgstab(x, target, nf, maxIterations - it - 1, st);
    }
    previous = st.finalResidual;
  }
  return st;
}

LinearStats Stencil7::bicgstab(std::vector<double>& x, double target, double nf, int maxIterations, LinearStats st) {
  const size_t n = x.size();
  auto dot = [](const std::vector<double>& a, const std::vector<double>& y) {
    double s = 0;
    for (size_t c = 0; c < a.size(); ++c) s += a[c] * y[c];
    return s;
  };
  auto norm1 = [&](const std::vector<double>& r) {
    double s = 0;
    for (double v : r) s += std::fabs(v);
    return s / nf;
  };
  // r_ holds b - A x on entry.
  r0_ = r_;
  double rho = 1, alpha = 1, omega = 1;
  std::fill(v_.begin(), v_.end(), 0.0);
  std::fill(p_.begin(), p_.end(), 0.0);
  for (int it = 0; it < maxIterations; ++it) {
    const double rhoNew = dot(r0_, r_);
    if (rhoNew == 0.0) break;
    const double beta = (rhoNew / rho) * (alpha / omega);
    rho = rhoNew;
    for (size_t c = 0; c < n; ++c) p_[c] = r_[c] + beta * (p_[c] - omega * v_[c]);
    for (size_t c = 0; c < n; ++c) y_[c] = p_[c] / aP[c];
    apply(y_, v_);
    const double r0v = dot(r0_, v_);
    if (r0v == 0.0) break;
    alpha = rho / r0v;
    for (size_t c = 0; c < n; ++c) s_[c] = r_[c] - alpha * v_[c];
    st.iterations += 1;
    if (norm1(s_) <= target) {
      for (size_t c = 0; c < n; ++c) x[c] += alpha * y_[c];
      r_ = s_;
      st.finalResidual = norm1(r_);
      return st;
    }
    for (size_t c = 0; c < n; ++c) z_[c] = s_[c] / aP[c];
    apply(z_, t_);
    const double tt = dot(t_, t_);
    omega = tt > 0 ? dot(t_, s_) / tt : 0.0;
    for (size_t c = 0; c < n; ++c) {
      x[c] += alpha * y_[c] + omega * z_[c];
      r_[c] = s_[c] - omega * t_[c];
    }
    st.finalResidual = norm1(r_);
    if (st.finalResidual <= target || omega == 0.0) break;
  }
  return st;
}

}  // namespace cfddem::fluid
