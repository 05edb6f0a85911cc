#pragma once
// A 7-point linear system on a structured block, a_P x_P = sum_nb a_nb x_nb + b, as the
// momentum equations of the staggered grid produce it (diagonally dominant, not
// symmetric where immersed-boundary cuts shorten a stencil arm). Periodic axes wrap; on
// other axes the missing arm has a zero coefficient. Solved by symmetric Gauss-Seidel
// Jacobi sweeps (at small dt the rho V / dt part dominates the diagonal, and each sweep
// fuses the residual of its iterate, Saad 2003 §4.1), switching to Jacobi-preconditioned
// BiCGStab when the sweeps contract slowly (viscous-dominated steps, e.g. the printed
// 1.467 Pa s viscosity or the steady Stokes tests).
#include <cstddef>
#include <vector>

#include "cfddem/fluid/PressureSolver.hpp"
#include "cfddem/fluid/Team.hpp"

namespace cfddem::fluid {

class Stencil7 {
 public:
  void resize(int nx, int ny, int nz, bool px, bool py, bool pz);
  /// Threads of the row passes (Team.hpp: the same bits for every count).
  void setThreads(int n) { team_.setThreads(n); }
  size_t size() const { return aP.size(); }
  size_t index(int i, int j, int k) const { return (static_cast<size_t>(k) * ny_ + j) * nx_ + i; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }

  /// Coefficients: W/E along x, S/N along y, B/T along z (minus/plus neighbours).
  std::vector<double> aP, aW, aE, aS, aN, aB, aT, b;

  /// Solves to a normalised residual below max(tol, relTol * initial); x is the warm start.
  LinearStats solve(std::vector<double>& x, double tol, double relTol, int maxIterations);
  /// out = base + sum_nb a_nb x_nb (the off-diagonal part of the row, arms W E S N B T).
  void offDiagonal(const std::vector<double>& x, const std::vector<double>& base, std::vector<double>& out) const;
  /// out = sum over the arms (W, E, S, N, B, T, in this order) of a_nb (x_nb - x) - self x:
  /// the operator's flux form (the viscous force of the momentum operator, ViscousStress.cpp).
  void armDifferences(const std::vector<double>& x, const std::vector<double>& self, std::vector<double>& out) const;

 private:
  void apply(const std::vector<double>& x, std::vector<double>& y) const;
  void sweep(std::vector<double>& x, bool forward) const;
  // One Jacobi sweep xn = x + (b - A x) / aP; returns sum |b - A x| of the input x, and
  // when nf is not null the OpenFOAM normalisation of x with mean xbar (normFactor) in *nf.
  double jacobi(const std::vector<double>& x, std::vector<double>* xn, double xbar, double* nf) const;
  double residualNorm(const std::vector<double>& x);  // r_ = b - A x, ax_ = A x; returns sum |r|
  double normFactor(const std::vector<double>& x) const;
  LinearStats bicgstab(std::vector<double>& x, double target, double nf, int maxIterations, LinearStats st);

  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> im_, ip_, jm_, jp_, km_, kp_;
  std::vector<double> r_, r0_, p_, v_, s_, t_, y_, z_, ax_, xn_;
  mutable std::vector<double> row_;

  /// One grid row of x: its start and the rows of its four cross-row neighbours.
  struct Row {
    size_t base;
    const double *xc, *xs, *xn, *xb, *xt;
  };
  Team team_;
  /// Calls cell(row, i, iw, ie) for every unknown of plane k, row by row, in index order: the
  /// neighbour rows once per row, the wrap tables only at the row ends (apply, offDiagonal,
  /// jacobi; the planes are shared between the team's threads). `cell` must write no array
  /// it reads (the row loop is vectorised without alias checks).
  template <class Cell>
  void forEachCellInPlane(int k, const std::vector<double>& x, Cell&& cell) const {
    for (int j = 0; j < ny_; ++j) {
      const size_t base = index(0, j, k);
      const Row r{base, &x[base], &x[index(0, jm_[j], k)], &x[index(0, jp_[j], k)], &x[index(0, j, km_[k])],
                  &x[index(0, j, kp_[k])]};
      if (nx_ == 1) {
        cell(r, 0, 0, 0);
        continue;
      }
      cell(r, 0, im_[0], 1);
      // Every pass writes an array none of its inputs is (apply, offDiagonal, jacobi,
      // armDifferences): no dependence between the unknowns of a row.
#pragma GCC ivdep
      for (int i = 1; i < nx_ - 1; ++i) cell(r, i, i - 1, i + 1);
      cell(r, nx_ - 1, nx_ - 2, ip_[nx_ - 1]);
    }
  }

};

}  // namespace cfddem::fluid
