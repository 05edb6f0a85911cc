#include "cfddem/fluid/PressureSolver.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace cfddem::fluid {

namespace {
// Levels below this many cells are not worth sharing between threads (at 32768, the first
// coarse level of 29x29x86 and 40x40x120 ran on one thread: 2 threads' pressure solve
// 4-8 % slower, the same bits).
constexpr size_t kSerialCells = 4096;
// Planes per slab of the smoother's colouring (smooth()).
constexpr int kSlabPlanes = 4;
// Values per thread in the smoother's scratch: two arrays for each of four rows, rounded up
// to whole cache lines plus one, so no two threads write the same line.
template <class T>
size_t rowBufStride(int nx) {
  const size_t line = 64 / sizeof(T);
  return (8 * static_cast<size_t>(nx) + line - 1) / line * line + line;
}
}  // namespace

void PressureSolver::initLevel(Level& L, int nx, int ny, int nz, const bool per[3]) {
  L.nx = nx;
  L.ny = ny;
  L.nz = nz;
  for (int a = 0; a < 3; ++a) L.per[a] = per[a];
  L.cx.assign(static_cast<size_t>(nx + 1) * ny * nz, 0.0);
  L.cy.assign(static_cast<size_t>(nx) * (ny + 1) * nz, 0.0);
  L.cz.assign(static_cast<size_t>(nx) * ny * (nz + 1), 0.0);
  L.dext.assign(L.n(), 0.0);
  auto nbr = [](int n, bool periodic, std::vector<int>& m, std::vector<int>& p) {
    m.resize(n);
    p.resize(n);
    for (int i = 0; i < n; ++i) {
      m[i] = i > 0 ? i - 1 : (periodic ? n - 1 : 0);
      p[i] = i < n - 1 ? i + 1 : (periodic ? 0 : n - 1);
    }
  };
  nbr(nx, per[0], L.im, L.ip);
  nbr(ny, per[1], L.jm, L.jp);
  nbr(nz, per[2], L.km, L.kp);
  L.x.assign(L.n(), 0.0);
  L.b.assign(L.n(), 0.0);
}

void PressureSolver::resize(int nx, int ny, int nz, bool px, bool py, bool pz) {
  const bool per[3] = {px, py, pz};
  levels_.assign(1, Level{});
  initLevel(levels_[0], nx, ny, nz, per);
  nlev_ = 0;
  lastCx_.clear();
}

void PressureSolver::finishLevel(Level& L) {
  periodicFaces(L);
  computeDiagonal(L);
}

void PressureSolver::periodicFaces(Level& L) {
  // Periodic axes: the two boundary faces are the same face.
  if (L.per[0])
    for (int k = 0; k < L.nz; ++k)
      for (int j = 0; j < L.ny; ++j) L.cx[L.fx(L.nx, j, k)] = L.cx[L.fx(0, j, k)];
  if (L.per[1])
    for (int k = 0; k < L.nz; ++k)
      for (int i = 0; i < L.nx; ++i) L.cy[L.fy(i, L.ny, k)] = L.cy[L.fy(i, 0, k)];
  if (L.per[2])
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) L.cz[L.fz(i, j, L.nz)] = L.cz[L.fz(i, j, 0)];
}

void PressureSolver::computeDiagonal(Level& L) {
  L.diag.resize(L.n());
  L.invDiag.resize(L.n());
  team_.each(L.nz, [&](int k) {
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const size_t c = L.fz(i, j, k);
        const double d = L.cx[L.fx(i, j, k)] + L.cx[L.fx(i + 1, j, k)] + L.cy[L.fy(i, j, k)] +
                         L.cy[L.fy(i, j + 1, k)] + L.cz[L.fz(i, j, k)] + L.cz[L.fz(i, j, k + 1)] + L.dext[c];
        L.diag[c] = d;
        L.invDiag[c] = d > 0 ? 1.0 / d : 0.0;
      }
  });
}

void PressureSolver::coarsen(const Level& f, Level& c) {
  const int nx = (f.nx + 1) / 2, ny = (f.ny + 1) / 2, nz = (f.nz + 1) / 2;
  // The storage is set up when the level is new (or its size changed); the conductances are
  // then zeroed plane by plane below, on the team. The upper boundary faces of the last
  // plane (cz at nz) stay as initLevel left them (zero, or the periodic copy finishLevel
  // writes each time).
  if (c.nx != nx || c.ny != ny || c.nz != nz || c.cx.empty()) initLevel(c, nx, ny, nz, f.per);
  // Per coarse plane (its fine planes in order), so the planes can be shared.
  team_.each(nz, [&](int K) {
    auto zeroPlane = [K](std::vector<double>& v, size_t perPlane) {
      std::fill(v.begin() + static_cast<std::ptrdiff_t>(K * perPlane),
                v.begin() + static_cast<std::ptrdiff_t>((K + 1) * perPlane), 0.0);
    };
    zeroPlane(c.cx, static_cast<size_t>(nx + 1) * ny);
    zeroPlane(c.cy, static_cast<size_t>(nx) * (ny + 1));
    zeroPlane(c.cz, static_cast<size_t>(nx) * ny);
    zeroPlane(c.dext, static_cast<size_t>(nx) * ny);
    for (int k = 2 * K; k < std::min(f.nz, 2 * K + 2); ++k)
      for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
          const int I = i / 2, J = j / 2;
          // Only the faces on the aggregate's lower side connect aggregates.
          if (i % 2 == 0) c.cx[c.fx(I, J, K)] += 0.5 * f.cx[f.fx(i, j, k)];
          if (j % 2 == 0) c.cy[c.fy(I, J, K)] += 0.5 * f.cy[f.fy(i, j, k)];
          if (k % 2 == 0) c.cz[c.fz(I, J, K)] += 0.5 * f.cz[f.fz(i, j, k)];
          c.dext[c.fz(I, J, K)] += 0.5 * f.dext[f.fz(i, j, k)];
        }
  }, f.n() < kSerialCells);
  // Upper boundary faces of non-periodic axes stay zero except fixed-pressure contributions
  // already in dext; periodic wraps are copied in finishLevel.
  finishLevel(c);
}

void PressureSolver::rebuild() {
  // The hierarchy is a deterministic function of the level-0 conductances: when they are
  // bit-identical to the last call (a step without particle changes) it is reused as it
  // stands. (Later PISO correctors of a step do not call it: Piso.cpp.)
  Level& L0 = levels_[0];
  periodicFaces(L0);  // the caller fills the arrays without the wrap copies
  // Compared with the last call's copy and copied over it in one pass on the team (the
  // count of differing entries is exact in any order).
  auto sync = [&](const std::vector<double>& now, std::vector<double>& last) {
    bool sized = last.size() == now.size();
    if (!sized) last.assign(now.size(), 0.0);
    const double differing = team_.rangeSum<1>(now.size(), 4096, [&](size_t lo, size_t hi) {
      return std::array<double, 1>{laneSum(lo, hi, [&](size_t q) {
        const double d = now[q] == last[q] ? 0.0 : 1.0;
        last[q] = now[q];
        return d;
      })};
    })[0];
    return !sized || differing > 0;
  };
  bool changed = nlev_ == 0;
  for (auto [now, last] : {std::pair{&L0.cx, &lastCx_}, {&L0.cy, &lastCy_}, {&L0.cz, &lastCz_}, {&L0.dext, &lastD_}})
    changed = sync(*now, *last) || changed;  // every pair synced
  if (!changed) return;
  finishLevel(levels_[0]);
  // No fixed-pressure face (the conductances to them are >= 0): p is defined up to a constant.
  // Searched from the end, where the outlet's cells are.
  singular_ = std::all_of(L0.dext.rbegin(), L0.dext.rend(), [](double d) { return d == 0.0; });
  // Coarse levels are rebuilt in place (their storage is reused from the last rebuild).
  size_t nl = 1;
  while (nl < 12) {
    const Level& f = levels_[nl - 1];
    if (f.n() <= 64 || (f.nx <= 2 && f.ny <= 2 && f.nz <= 2)) break;
    if (levels_.size() <= nl) levels_.emplace_back();
    coarsen(levels_[nl - 1], levels_[nl]);
    ++nl;
  }
  levels_.resize(nl);
  nlev_ = levels_.size();
  // Single-precision copy of the hierarchy for the V-cycle.
  flevels_.resize(nlev_);
  for (size_t l = 0; l < nlev_; ++l) {
    const Level& D = levels_[l];
    LevelF& F = flevels_[l];
    F.nx = D.nx;
    F.ny = D.ny;
    F.nz = D.nz;
    for (int a = 0; a < 3; ++a) F.per[a] = D.per[a];
    F.im = D.im;
    F.ip = D.ip;
    F.jm = D.jm;
    F.jp = D.jp;
    F.km = D.km;
    F.kp = D.kp;
    auto cast = [&](const std::vector<double>& v, std::vector<float>& out) {
      out.resize(v.size());
      team_.range(v.size(), 4096, [&](size_t lo, size_t hi) {
        for (size_t q = lo; q < hi; ++q) out[q] = static_cast<float>(v[q]);
      });
    };
    cast(D.cx, F.cx);
    cast(D.cy, F.cy);
    cast(D.cz, F.cz);
    cast(D.diag, F.diag);
    cast(D.invDiag, F.invDiag);
    // Sized only: the V-cycle writes x and b before it reads them.
    F.x.resize(D.n(), 0.0f);
    F.b.resize(D.n(), 0.0f);
  }
  const size_t n = levels_[0].n();
  for (auto* v : {&r_, &z_, &d_, &q_, &Ax_, &rOld_}) v->resize(n, 0.0);  // all overwritten before use
}

// Row kernels: face conductances of a row are contiguous (x faces i and i+1 in one row,
// y and z faces in the neighbouring rows), so each cell reads its six conductances and
// six neighbours through row pointers; only the row ends use the wrap tables.
namespace {
template <class T>
struct Row {
  const T *cw, *cs, *cn, *cb, *ct;
  const T *xs, *xn, *xb, *xt;
};
}  // namespace

#define CFDDEM_PS_ROW(L, x, j, k, R)                                                                            \
  const Row<T> R{&L.cx[L.fx(0, j, k)], &L.cy[L.fy(0, j, k)], &L.cy[L.fy(0, j + 1, k)], &L.cz[L.fz(0, j, k)],       \
              &L.cz[L.fz(0, j, k + 1)], &x[L.fz(0, L.jm[j], k)], &x[L.fz(0, L.jp[j], k)], &x[L.fz(0, j, L.km[k])], \
              &x[L.fz(0, j, L.kp[k])]}

namespace {
/// cell(i, west, east) along one row of n cells: the in-row neighbours, the wrap (or the cell
/// itself) at the two ends (residual and applyDot).
template <class Cell>
inline void rowCells(int n, int westOfFirst, int eastOfLast, Cell&& cell) {
  if (n == 1) {
    cell(0, 0, 0);
    return;
  }
  cell(0, westOfFirst, 1);
  for (int i = 1; i < n - 1; ++i) cell(i, i - 1, i + 1);
  cell(n - 1, n - 2, eastOfLast);
}

/// y_i = (A x)_i along one row for i in [begin, end), the in-row neighbours at i - 1 and
/// i + 1 (the row ends, where they may be the wrap, are the caller's); with kB, y_i =
/// b_i - (A x)_i. Restrict parameters: the loop vectorises without alias checks.
template <bool kB, class T>
void stencilRow(int begin, int end, const T* __restrict bb, const T* __restrict dg, const T* __restrict cw,
                const T* __restrict xc, const T* __restrict cs, const T* __restrict xs, const T* __restrict cn,
                const T* __restrict xn, const T* __restrict cb, const T* __restrict xb, const T* __restrict ct,
                const T* __restrict xt, T* __restrict y) {
  for (int i = begin; i < end; ++i) {
    const T a = dg[i] * xc[i] - cw[i] * xc[i - 1] - cw[i + 1] * xc[i + 1] - cs[i] * xs[i] - cn[i] * xn[i] -
                cb[i] * xb[i] - ct[i] * xt[i];
    y[i] = kB ? bb[i] - a : a;
  }
}
}  // namespace

template <class T>
void PressureSolver::residualRow(const Lvl<T>& L, const std::vector<T>& x, const std::vector<T>* b, int j, int k,
                                 T* rr) const {
  CFDDEM_PS_ROW(L, x, j, k, R);
  const size_t base = L.fz(0, j, k);
  const T* xc = &x[base];
  const T* dg = &L.diag[base];
  const T* bb = b ? &(*b)[base] : nullptr;
  auto cell = [&](int i, int iw, int ie) {
    const T a = dg[i] * xc[i] - R.cw[i] * xc[iw] - R.cw[i + 1] * xc[ie] - R.cs[i] * R.xs[i] - R.cn[i] * R.xn[i] -
                R.cb[i] * R.xb[i] - R.ct[i] * R.xt[i];
    rr[i] = bb ? bb[i] - a : a;
  };
  const int n = L.nx;
  if (n < 2) {
    rowCells(n, L.im[0], L.ip[n - 1], cell);
    return;
  }
  // The whole row in one vector loop where the cells one before and one past it are in the
  // array (their values enter the ends only, which are then redone with the row's wraps).
  const int lo = base > 0 ? 0 : 1, hi = base + n < L.n() ? n : n - 1;
  if (bb)
    stencilRow<true, T>(lo, hi, bb, dg, R.cw, xc, R.cs, R.xs, R.cn, R.xn, R.cb, R.xb, R.ct, R.xt, rr);
  else
    stencilRow<false, T>(lo, hi, nullptr, dg, R.cw, xc, R.cs, R.xs, R.cn, R.xn, R.cb, R.xb, R.ct, R.xt, rr);
  cell(0, L.im[0], 1);
  cell(n - 1, n - 2, L.ip[n - 1]);
}

template <class T>
void PressureSolver::residual(const Lvl<T>& L, const std::vector<T>& x, const std::vector<T>& b,
                              std::vector<T>& r) const {
  team_.each(
      L.nz,
      [&](int k) {
        for (int j = 0; j < L.ny; ++j) residualRow(L, x, &b, j, k, &r[L.fz(0, j, k)]);
      },
      L.n() < kSerialCells);
}

void PressureSolver::apply(const std::vector<double>& x, std::vector<double>& y) const {
  const Level& L = levels_[0];
  team_.each(L.nz, [&](int k) {
    for (int j = 0; j < L.ny; ++j) residualRow(L, x, static_cast<const std::vector<double>*>(nullptr), j, k,
                                               &y[L.fz(0, j, k)]);
  });
}

double PressureSolver::applyDot(const std::vector<double>& x, std::vector<double>& y) const {
  const Level& L = levels_[0];
  // y = A x row by row, then x . y over the plane in lane sums; the planes summed in order
  // (Team.hpp).
  const size_t plane = static_cast<size_t>(L.nx) * L.ny;
  return team_.eachSum<1>(L.nz, [&](int k) {
    for (int j = 0; j < L.ny; ++j) residualRow(L, x, static_cast<const std::vector<double>*>(nullptr), j, k,
                                               &y[L.fz(0, j, k)]);
    const size_t lo = static_cast<size_t>(k) * plane;
    return std::array<double, 1>{laneSum(lo, lo + plane, [&](size_t c) { return x[c] * y[c]; })};
  })[0];
}

template <class T>
void PressureSolver::smooth(Lvl<T>& L, bool forward) const {
  // One Gauss-Seidel sweep (forward or backward) in slab-coloured order: the planes are cut
  // into slabs of kSlabPlanes, coloured alternately (a third colour for the last slab of an
  // odd count on a periodic z axis, which would touch slab 0). Slabs of one colour share no
  // stencil arm, so they are swept independently (by any thread, in any order: the same
  // iterate), each lexicographically; the forward sweep takes the colours 0, 1, 2 and the
  // backward sweep 2, 1, 0 with each slab reversed, so backward is the adjoint of forward and
  // the V-cycle stays symmetric. A level of one slab is the plain lexicographic sweep.
  const int nz = L.nz;
  const int ns = (nz + kSlabPlanes - 1) / kSlabPlanes;
  const bool third = L.per[2] && ns > 1 && ns % 2 == 1;
  const int paired = third ? ns - 1 : ns;  // slabs coloured 0 / 1
  for (int q = 0; q < 3; ++q) {
    const int colour = forward ? q : 2 - q;
    const int count = colour == 2 ? (third ? 1 : 0) : (paired - colour + 1) / 2;
    team_.each(
        count,
        [&](int m) {
          const int s = colour == 2 ? ns - 1 : colour + 2 * m;
          sweepSlab(L, s * kSlabPlanes, std::min(nz, (s + 1) * kSlabPlanes), forward);
        },
        L.n() < kSerialCells);
  }
}

namespace {
/// The smoother's row preparation (sweepSlab): t_i = (b_i + the four cross-row arms + c_o x_o)
/// / a_P and w_i = c_r / a_P for i in [begin, end), o the old in-row neighbour (x at i + o)
/// and r the face of the recurrence's neighbour (conductance at i + r). A function with
/// restrict parameters so that the loop vectorises without alias checks.
template <class T>
void smootherRow(int begin, int end, int o, int r, const T* __restrict bb, const T* __restrict cs,
                 const T* __restrict xs, const T* __restrict cn, const T* __restrict xn, const T* __restrict cb,
                 const T* __restrict xb, const T* __restrict ct, const T* __restrict xt, const T* __restrict cw,
                 const T* __restrict xc, const T* __restrict inv, T* __restrict t, T* __restrict w) {
  // o = 1, r = 0 (forward) or o = -1, r = 1 (backward); the face of the old neighbour is
  // i + 1 forward and i backward, i.e. i + (o + 1) / 2 = i + 1 - r.
  const int fo = 1 - r;
  for (int i = begin; i < end; ++i) {
    t[i] = (bb[i] + cs[i] * xs[i] + cn[i] * xn[i] + cb[i] * xb[i] + ct[i] * xt[i] + cw[i + fo] * xc[i + o]) * inv[i];
    w[i] = cw[i + r] * inv[i];
  }
}
}  // namespace

template <class T>
void PressureSolver::sweepSlab(Lvl<T>& L, int k0, int k1, bool forward) const {
  // Lexicographic Gauss-Seidel over the planes [k0, k1). Per row, everything but the
  // in-row predecessor is summed and scaled by 1/a_P first (vectorisable), leaving the
  // short recurrence x_i = t_i + w_i x_{i-1} with w_i = c_{i,i-1} / a_P (one multiply-add
  // on the chain instead of three operations; the same iterate in exact arithmetic).
  // Rows are visited by hyperplanes j + (k - k0) = h (a wavefront, Trottenberg et al. 2001
  // §7.6): a row's neighbours inside the slab lie on the hyperplanes h - 1 and h + 1
  // (periodic wraps included), so every row sees exactly the values the lexicographic order
  // gives it, and the rows of one hyperplane are independent: their recurrences run four at
  // a time, interleaved, instead of one latency-bound chain. Rows outside the slab belong to
  // another colour and stay fixed.
  std::vector<T>& x = L.x;
  const int n = L.nx;
  T* buf = L.rowBuf.data() + static_cast<size_t>(Team::thread()) * rowBufStride<T>(n);
  // t_i and w_i of row (j, k) for the sweep's direction: forward, t_i takes the (old) east
  // neighbour and w_i the west conductance; backward the mirror image. The end cell whose
  // outer neighbour may be the wrap (already new) is not taken from here: its bare sum is
  // returned and the caller updates it by the textbook formula. The loop runs over the
  // whole row (whole vectors) where the neighbour one past the row's end is in the array
  // (the next row's cell: a finite value, its result overwritten).
  const size_t total = L.n();
  auto prep = [&](int j, int k, T* t, T* w) {
    CFDDEM_PS_ROW(L, x, j, k, R);
    const size_t base = L.fz(0, j, k);
    const T* bb = &L.b[base];
    const T* xc = &x[base];
    const T* inv = &L.invDiag[base];
    auto arms = [&](int i) {
      return bb[i] + R.cs[i] * R.xs[i] + R.cn[i] * R.xn[i] + R.cb[i] * R.xb[i] + R.ct[i] * R.xt[i];
    };
    if (forward) {
      smootherRow<T>(0, base + n < total ? n : n - 1, 1, 0, bb, R.cs, R.xs, R.cn, R.xn, R.cb, R.xb, R.ct, R.xt, R.cw,
                     xc, inv, t, w);
      return arms(n - 1);
    }
    smootherRow<T>(base > 0 ? 0 : 1, n, -1, 1, bb, R.cs, R.xs, R.cn, R.xn, R.cb, R.xb, R.ct, R.xt, R.cw, xc, inv, t,
                   w);
    return arms(0);
  };
  // Rows (j0 + g, kj - j0 - g), g < G: the same per-row arithmetic, interleaved.
  auto rowsG = [&](auto G, int j0, int kj) {
    constexpr int kG = decltype(G)::value;
    T* xc[kG];
    const T *cw[kG], *inv[kG], *t[kG], *w[kG];
    T end[kG];  // the bare sum of the row's last cell in the sweep
    for (int g = 0; g < kG; ++g) {
      const int j = j0 + g, k = kj - j;
      const size_t base = L.fz(0, j, k);
      xc[g] = &x[base];
      inv[g] = &L.invDiag[base];
      cw[g] = &L.cx[L.fx(0, j, k)];
      T* tg = buf + static_cast<size_t>(2 * g) * n;
      T* wg = tg + n;
      end[g] = prep(j, k, tg, wg);
      t[g] = tg;
      w[g] = wg;
    }
    T prev[kG];
    if (forward) {
      // i = 0 sees its west neighbour before the sweep (wrap or itself, with c = 0).
      for (int g = 0; g < kG; ++g) prev[g] = xc[g][L.im[0]];
      for (int i = 0; i < n - 1; ++i)
        for (int g = 0; g < kG; ++g) prev[g] = xc[g][i] = t[g][i] + w[g][i] * prev[g];
      for (int g = 0; g < kG; ++g)
        xc[g][n - 1] = (end[g] + cw[g][n - 1] * prev[g] + cw[g][n] * xc[g][L.ip[n - 1]]) * inv[g][n - 1];
    } else {
      for (int g = 0; g < kG; ++g) prev[g] = xc[g][L.ip[n - 1]];
      for (int i = n - 1; i >= 1; --i)
        for (int g = 0; g < kG; ++g) prev[g] = xc[g][i] = t[g][i] + w[g][i] * prev[g];
      for (int g = 0; g < kG; ++g) xc[g][0] = (end[g] + cw[g][1] * prev[g] + cw[g][0] * xc[g][L.im[0]]) * inv[g][0];
    }
  };
  // A row of fewer than two cells: the textbook update.
  auto rowShort = [&](int j, int k) {
    CFDDEM_PS_ROW(L, x, j, k, R);
    const size_t base = L.fz(0, j, k);
    T* xc = &x[base];
    const T* inv = &L.invDiag[base];
    const T* bb = &L.b[base];
    auto upd = [&](int i, int iw, int ie) {
      xc[i] = (bb[i] + R.cs[i] * R.xs[i] + R.cn[i] * R.xn[i] + R.cb[i] * R.xb[i] + R.ct[i] * R.xt[i] +
               R.cw[i] * xc[iw] + R.cw[i + 1] * xc[ie]) *
              inv[i];
    };
    if (n == 1) {
      upd(0, 0, 0);
    } else if (forward) {
      for (int i = 0; i < n; ++i) upd(i, L.im[i], L.ip[i]);
    } else {
      for (int i = n - 1; i >= 0; --i) upd(i, L.im[i], L.ip[i]);
    }
  };
  const int ny = L.ny, depth = k1 - k0;
  if (n < 2) {
    if (forward) {
      for (int k = k0; k < k1; ++k)
        for (int j = 0; j < ny; ++j) rowShort(j, k);
    } else {
      for (int k = k1 - 1; k >= k0; --k)
        for (int j = ny - 1; j >= 0; --j) rowShort(j, k);
    }
    return;
  }
  const int hmax = ny - 1 + depth - 1;
  for (int q = 0; q <= hmax; ++q) {
    const int h = forward ? q : hmax - q;
    const int jlo = std::max(0, h - (depth - 1)), jhi = std::min(ny - 1, h);
    int j = jlo;
    for (; j + 3 <= jhi; j += 4) rowsG(std::integral_constant<int, 4>{}, j, k0 + h);
    for (; j <= jhi; ++j) rowsG(std::integral_constant<int, 1>{}, j, k0 + h);
  }
}
#undef CFDDEM_PS_ROW

void PressureSolver::vcycle(size_t l) {
  // A level too small to share, and the levels below it, on one thread (in the solve's
  // region: thread 0, the others waiting at one barrier).
  if (flevels_[l].n() < kSerialCells) team_.single([&] { vcycleLevel(l); });
  else vcycleLevel(l);
}

void PressureSolver::vcycleLevel(size_t l) {
  LevelF& L = flevels_[l];
  zeroFill(L.x, L.n() < kSerialCells);
  if (l + 1 == nlev_) {
    for (int s = 0; s < 20; ++s) {
      smooth(L, true);
      smooth(L, false);
    }
    return;
  }
  // Pre-smoothing forward then backward, post-smoothing the same pair: the V-cycle stays
  // symmetric (the post-smoother is the adjoint of the pre-smoother), as CG needs.
  smooth(L, true);
  smooth(L, false);
  LevelF& C = flevels_[l + 1];
  zeroFill(C.b, C.n() < kSerialCells);
  // The residual and its restriction (sum over the aggregate) in one pass, per coarse plane
  // (its two fine planes in order, so planes can be shared): each fine row's residual goes
  // into the thread's scratch and straight into the coarse right-hand side; the fine
  // residual is not stored. Prolongation (injection) below, row by row.
  const bool serial = L.n() < kSerialCells;
  team_.each(
      C.nz,
      [&](int K) {
        float* r = L.rowBuf.data() + static_cast<size_t>(Team::thread()) * rowBufStride<float>(L.nx);
        for (int k = 2 * K; k < std::min(L.nz, 2 * K + 2); ++k)
          for (int j = 0; j < L.ny; ++j) {
            residualRow(L, L.x, &L.b, j, k, r);
            float* cb = &C.b[C.fz(0, j / 2, K)];
            // cb[I] += r[2I], then += r[2I+1]: the order of the plain loop over i, by pairs.
            const int pairs = L.nx / 2;
            for (int I = 0; I < pairs; ++I) cb[I] = (cb[I] + r[2 * I]) + r[2 * I + 1];
            if (L.nx % 2) cb[pairs] += r[L.nx - 1];
          }
      },
      serial);
  vcycle(l + 1);
  team_.each(
      L.nz,
      [&](int k) {
        for (int j = 0; j < L.ny; ++j) {
          const float* cx = &C.x[C.fz(0, j / 2, k / 2)];
          float* x = &L.x[L.fz(0, j, k)];
          const int pairs = L.nx / 2;
          for (int I = 0; I < pairs; ++I) {
            x[2 * I] += cx[I];
            x[2 * I + 1] += cx[I];
          }
          if (L.nx % 2) x[L.nx - 1] += cx[pairs];
        }
      },
      serial);
  smooth(L, true);
  smooth(L, false);
}

double PressureSolver::normFactor(const std::vector<double>& x, const std::vector<double>& b,
                                  const std::vector<double>& Ax) const {
  const Level& L = levels_[0];
  const double mean = activeMean(x);
  const size_t plane = static_cast<size_t>(L.nx) * L.ny;
  const double s = team_.rangeSum<1>(L.n(), plane, [&](size_t lo, size_t hi) {
    return std::array<double, 1>{laneSum(lo, hi, [&](size_t c) {
      const double axbar = mean * L.dext[c];  // A applied to a constant field
      return std::fabs(Ax[c] - axbar) + std::fabs(b[c] - axbar);
    })};
  })[0];
  return s + 1e-300;
}

double PressureSolver::activeMean(const std::vector<double>& v) const {
  const Level& L = levels_[0];
  // Summed plane by plane, the planes in order (Team.hpp).
  const size_t plane = static_cast<size_t>(L.nx) * L.ny;
  const auto s = team_.rangeSum<2>(L.n(), plane, [&](size_t lo, size_t hi) {
    return laneSum2(lo, hi, [&](size_t c) { return L.diag[c] > 0 ? v[c] : 0.0; },
                    [&](size_t c) { return L.diag[c] > 0 ? 1.0 : 0.0; });
  });
  return s[1] > 0 ? s[0] / s[1] : 0.0;
}

void PressureSolver::removeMean(std::vector<double>& v) const {
  const Level& L = levels_[0];
  const double mean = activeMean(v);
  team_.range(L.n(), static_cast<size_t>(L.nx) * L.ny, [&](size_t lo, size_t hi) {
    for (size_t c = lo; c < hi; ++c)
      if (L.diag[c] > 0) v[c] -= mean;
  });
}

LinearStats PressureSolver::solve(std::vector<double>& p, const std::vector<double>& b, double tol, double relTol,
                                  int maxIterations) {
  // The smoother's scratch (four rows' t and w per thread) sized here, outside the region.
  for (LevelF& F : flevels_) F.rowBuf.resize(rowBufStride<float>(F.nx) * static_cast<size_t>(team_.threads()));
  // The whole solve in one region of the team (Team.hpp): a loop costs a barrier, not a
  // fork and a join. Every thread runs solveBody; its sums (at most two per plane) and
  // decisions are the same on every thread.
  LinearStats result;
  team_.region(2 * static_cast<size_t>(levels_[0].nz), [&] {
    const LinearStats st = solveBody(p, b, tol, relTol, maxIterations);
    if (Team::thread() == 0) result = st;
  });
  return result;
}

LinearStats PressureSolver::solveBody(std::vector<double>& p, const std::vector<double>& b, double tol,
                                      double relTol, int maxIterations) {
  Level& L0 = levels_[0];
  const size_t n = L0.n();
  // The vector loops run over chunks of one grid plane; sums add the chunks in order.
  const size_t plane = static_cast<size_t>(L0.nx) * L0.ny;
  LinearStats st;
  LevelF& F0 = flevels_[0];
  team_.range(n, plane, [&](size_t lo, size_t hi) {
    for (size_t c = lo; c < hi; ++c)
      if (L0.diag[c] == 0) p[c] = 0.0;
  });
  // r = b - A p; the first V-cycle's right-hand side (float r) in the same pass unless a
  // null space is removed from r first.
  residual(L0, p, b, r_);
  const bool fuseCast = !singular_;
  team_.range(n, plane, [&](size_t lo, size_t hi) {
    for (size_t c = lo; c < hi; ++c) {
      if (L0.diag[c] == 0) r_[c] = 0.0;
      Ax_[c] = b[c] - r_[c];
    }
    if (fuseCast)
      for (size_t c = lo; c < hi; ++c) F0.b[c] = static_cast<float>(r_[c]);
  });
  if (singular_) removeMean(r_);
  double nf = normFactor(p, b, Ax_);
  auto resNorm = [&]() {
    return team_.rangeSum<1>(n, plane, [&](size_t lo, size_t hi) {
      return std::array<double, 1>{laneSum(lo, hi, [&](size_t c) { return std::fabs(r_[c]); })};
    })[0] / nf;
  };
  st.initialResidual = resNorm();
  st.finalResidual = st.initialResidual;
  const double target = std::max(tol, relTol * st.initialResidual);
  if (st.initialResidual <= target) return st;
  double rz = 0, alphaPrev = 0;
  for (int it = 0; it < maxIterations; ++it) {
    // z = M^-1 r (one single-precision V-cycle; F0.b = r was written with r)
    if (!fuseCast)
      team_.range(n, plane, [&](size_t lo, size_t hi) {
        for (size_t c = lo; c < hi; ++c) F0.b[c] = static_cast<float>(r_[c]);
      });
    vcycle(0);
    // Flexible (Polak-Ribiere) beta = (r - r_old).z / rz_old, as the float preconditioner
    // is not exactly linear (Notay 2000, SIAM J. Sci. Comput. 22:1444); without a null
    // space r_old = r + alpha q, so r_old.z = r.z + alpha q.z.
    double rzNew = 0, rzOld = 0;
    if (singular_) {
      team_.range(n, plane, [&](size_t lo, size_t hi) {
        for (size_t c = lo; c < hi; ++c) z_[c] = static_cast<double>(F0.x[c]);
      });
      removeMean(z_);
      const auto s2 = team_.rangeSum<2>(n, plane, [&](size_t lo, size_t hi) {
        return laneSum2(lo, hi, [&](size_t c) { return r_[c] * z_[c]; }, [&](size_t c) { return rOld_[c] * z_[c]; });
      });
      rzNew = s2[0];
      rzOld = s2[1];
      team_.range(n, plane, [&](size_t lo, size_t hi) { std::copy(r_.data() + lo, r_.data() + hi, rOld_.data() + lo); });
    } else {
      const auto s2 = team_.rangeSum<2>(n, plane, [&](size_t lo, size_t hi) {
        for (size_t c = lo; c < hi; ++c) z_[c] = static_cast<double>(F0.x[c]);
        return laneSum2(lo, hi, [&](size_t c) { return r_[c] * z_[c]; }, [&](size_t c) { return q_[c] * z_[c]; });
      });
      rzNew = s2[0];
      rzOld = rzNew + alphaPrev * s2[1];
    }
    if (it == 0) {
      team_.range(n, plane, [&](size_t lo, size_t hi) { std::copy(z_.data() + lo, z_.data() + hi, d_.data() + lo); });
    } else {
      const double beta = (rzNew - rzOld) / rz;
      team_.range(n, plane, [&](size_t lo, size_t hi) {
        for (size_t c = lo; c < hi; ++c) d_[c] = z_[c] + beta * d_[c];
      });
    }
    rz = rzNew;
    const double dq = applyDot(d_, q_);
    if (!(dq > 0)) break;
    const double alpha = rz / dq;
    alphaPrev = alpha;
    const double rs = team_.rangeSum<1>(n, plane, [&](size_t lo, size_t hi) {
      for (size_t c = lo; c < hi; ++c) {
        p[c] += alpha * d_[c];
        r_[c] -= alpha * q_[c];
      }
      if (fuseCast)
        for (size_t c = lo; c < hi; ++c) F0.b[c] = static_cast<float>(r_[c]);
      return std::array<double, 1>{laneSum(lo, hi, [&](size_t c) { return std::fabs(r_[c]); })};
    })[0];
    st.iterations = it + 1;
    if (singular_) {
      removeMean(r_);
      st.finalResidual = resNorm();
    } else {
      st.finalResidual = rs / nf;
    }
    if (st.finalResidual <= target) break;
  }
  if (singular_) removeMean(p);
  return st;
}

}  // namespace cfddem::fluid
