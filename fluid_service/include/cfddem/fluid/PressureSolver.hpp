#pragma once
// Pressure equation sum_f C_f (p_c - p_nb) + D_c p_c = b_c on a structured grid (C_f the
// face conductances, D_c the conductance to fixed-pressure boundaries), solved by conjugate
// gradients preconditioned with one geometric multigrid V-cycle: 2x2x2 aggregation,
// coarse conductances summed over the aggregate face and halved (two cells in series),
// symmetric Gauss-Seidel smoothing in slab-coloured order (smooth()), so the preconditioner
// is symmetric positive definite and the slabs of a colour can be shared between threads.
// Warm-started from the previous solution by the caller.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cfddem/fluid/Team.hpp"

namespace cfddem::fluid {

struct LinearStats {
  int iterations = 0;
  double initialResidual = 0;
  double finalResidual = 0;
};

/// Residual normalised as OpenFOAM does (sum |b - Ax| over sum |Ax - A xbar| + |b - A xbar|),
/// so tolerances mean the same in both codes.
class PressureSolver {
 public:
  /// Grid dimensions and periodic flags; conductance arrays are then filled by the caller
  /// through cx(), cy(), cz() (face arrays, x faces: (nx+1) per row) and dirichlet(); an
  /// entry the caller does not write keeps its value (zero after resize).
  void resize(int nx, int ny, int nz, bool px, bool py, bool pz);
  std::vector<double>& cx() { return levels_[0].cx; }
  std::vector<double>& cy() { return levels_[0].cy; }
  std::vector<double>& cz() { return levels_[0].cz; }
  std::vector<double>& dirichlet() { return levels_[0].dext; }
  /// Builds the hierarchy from the level-0 conductances (call after changing them).
  void rebuild();
  /// Solves A p = b to the tolerance max(tol, relTol * initial residual).
  LinearStats solve(std::vector<double>& p, const std::vector<double>& b, double tol, double relTol, int maxIterations);
  /// y = A x on level 0.
  void apply(const std::vector<double>& x, std::vector<double>& y) const;
  bool singular() const { return singular_; }
  /// y = A x on level 0; returns x . y.
  double applyDot(const std::vector<double>& x, std::vector<double>& y) const;
  size_t levels() const { return nlev_; }
  /// Threads of the solve (Team.hpp): the iterates are the same bits for every count.
  void setThreads(int n) { team_.setThreads(n); }

 private:
  template <class T>
  struct Lvl {
    int nx = 0, ny = 0, nz = 0;
    bool per[3] = {false, false, false};
    std::vector<T> cx, cy, cz, dext, diag, invDiag;
    std::vector<int> im, ip, jm, jp, km, kp;  // neighbour indices along each axis
    std::vector<T> x, b;
    mutable std::vector<T> rowBuf;  // smoother scratch (4 rows per thread)
    size_t n() const { return static_cast<size_t>(nx) * ny * nz; }
    size_t fx(int i, int j, int k) const { return (static_cast<size_t>(k) * ny + j) * (nx + 1) + i; }
    size_t fy(int i, int j, int k) const { return (static_cast<size_t>(k) * (ny + 1) + j) * nx + i; }
    size_t fz(int i, int j, int k) const { return (static_cast<size_t>(k) * ny + j) * nx + i; }
  };
  // The hierarchy is built in double; the V-cycle runs on a single-precision copy of it
  // (mixed precision: the preconditioner in float under the double Krylov iteration).
  using Level = Lvl<double>;
  using LevelF = Lvl<float>;
  void initLevel(Level& L, int nx, int ny, int nz, const bool per[3]);
  void finishLevel(Level& L);
  void periodicFaces(Level& L);
  void computeDiagonal(Level& L);
  void coarsen(const Level& f, Level& c);
  /// One row's residual b - A x into rr[0, nx); without b (nullptr), A x.
  template <class T>
  void residualRow(const Lvl<T>& L, const std::vector<T>& x, const std::vector<T>* b, int j, int k, T* rr) const;
  template <class T>
  void residual(const Lvl<T>& L, const std::vector<T>& x, const std::vector<T>& b, std::vector<T>& r) const;
  template <class T>
  void smooth(Lvl<T>& L, bool forward) const;
  template <class T>
  void sweepSlab(Lvl<T>& L, int k0, int k1, bool forward) const;
  void vcycle(size_t l);
  void vcycleLevel(size_t l);
  LinearStats solveBody(std::vector<double>& p, const std::vector<double>& b, double tol, double relTol,
                        int maxIterations);
  /// v = 0, on the thread team unless `serial` (a small level).
  template <class T>
  void zeroFill(std::vector<T>& v, bool serial) const {
    team_.each(static_cast<int>((v.size() + 8191) / 8192), [&](int c) {
      const size_t lo = static_cast<size_t>(c) * 8192, hi = std::min(v.size(), lo + 8192);
      std::fill(v.begin() + static_cast<std::ptrdiff_t>(lo), v.begin() + static_cast<std::ptrdiff_t>(hi), T(0));
    }, serial);
  }
  double normFactor(const std::vector<double>& x, const std::vector<double>& b, const std::vector<double>& Ax) const;
  void removeMean(std::vector<double>& v) const;
  double activeMean(const std::vector<double>& v) const;  // mean over cells with a non-zero diagonal

  Team team_;
  std::vector<Level> levels_;
  std::vector<LevelF> flevels_;
  size_t nlev_ = 0;
  bool singular_ = false;
  std::vector<double> r_, z_, d_, q_, Ax_, rOld_;
  std::vector<double> lastCx_, lastCy_, lastCz_, lastD_;
};

}  // namespace cfddem::fluid
