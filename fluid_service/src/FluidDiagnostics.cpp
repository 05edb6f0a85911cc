// FluidSolver, diagnostics and output fields: cell-centre velocity and pressure gradient,
// pressure drop, superficial velocity, minimum void fraction, Courant number.
#include <algorithm>
#include <array>
#include <cmath>

#include "cfddem/fluid/FluidSolver.hpp"

namespace cfddem::fluid {

void FluidSolver::updateCellFields(bool withVelocity) const {
  const size_t nc = grid_.cells();
  if (!cellFieldsValid_) {
    stressValid_ = false;  // derived from the same state (ViscousStress.cpp)
    cellVelocityValid_ = false;
    cellG_.resize(3 * nc);
    const double po = prm_.outletPressure;
    std::vector<double>& g = faceScratch_;
    for (int d = 0; d < 3; ++d) {
      const Comp& C = comp_[d];
      // Per cell, from its two faces along d (the lower first): the mean of the face
      // pressure gradients (p_hi - p_lo) / gdist at its free faces (each face's gradient
      // computed once, in a pass over the faces). Periodic cases carry the imposed mean
      // gradient outside p.
      g.resize(C.size());
      const double* p = p_.data();
      forUnknownRows(d, [&](size_t c, int, int, int) {
        const int32_t l = C.cellLo[c], h = C.cellHi[c];
        const double pl = l >= 0 ? p[l] : po, pr = h >= 0 ? p[h] : po;
        g[c] = C.kind[c] == Fixed ? 0.0 : (pr - pl) / C.gdist[c];  // not read at Fixed faces
      });
      const double mean = prm_.meanPressureGradient[d];
      const uint8_t* kind = C.kind.data();
      forCellFaceRows(d, [&](size_t cellRow, size_t loRow, size_t hiRow, int, int) {
        for (int i = 0; i < grid_.nx(); ++i) {
          const size_t lo = loRow + static_cast<size_t>(i), hi = hiOf(d, loRow, hiRow, i);
          double sum = 0;
          int count = 0;
          if (kind[lo] != Fixed) {
            sum += g[lo];
            ++count;
          }
          if (kind[hi] != Fixed) {
            sum += g[hi];
            ++count;
          }
          cellG_[3 * (cellRow + static_cast<size_t>(i)) + d] = (count ? sum / count : 0.0) + mean;
        }
      });
    }
    cellFieldsValid_ = true;
  }
  if (withVelocity && !cellVelocityValid_) {
    // Per cell, the mean of its two face velocities along d (the lower first).
    cellU_.resize(3 * nc);
    for (int d = 0; d < 3; ++d) {
      const Comp& C = comp_[d];
      const double* u = C.u.data();
      forCellFaceRows(d, [&](size_t cellRow, size_t loRow, size_t hiRow, int, int) {
        for (int i = 0; i < grid_.nx(); ++i)
          cellU_[3 * (cellRow + static_cast<size_t>(i)) + d] =
              0.5 * u[loRow + static_cast<size_t>(i)] + 0.5 * u[hiOf(d, loRow, hiRow, i)];
      });
    }
    cellVelocityValid_ = true;
  }
}

const std::vector<double>& FluidSolver::cellVelocities() const {
  updateCellFields();
  return cellU_;
}

const std::vector<double>& FluidSolver::cellPressureGradients() const {
  updateCellFields();
  return cellG_;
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

// The per-window diagnostics on the thread team, plane by plane: sums add the planes in
// order (Team.hpp), extremes are exact in any order.
double FluidSolver::particleVolume() const {
  return team_.eachSum<1>(grid_.nz(), [&](int k) {
    double v = 0;
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t c = grid_.cell(i, j, k);
        if (!solidCell_[c]) v += (1.0 - eps_[c]) * grid_.cellVolume(i, j, k);
      }
    return std::array<double, 1>{v};
  })[0];
}

double FluidSolver::superficialVelocity(int d) const {
  // Volume average of u_d over the box: sum over faces of u * (control volume).
  const Comp& C = comp_[d];
  const double s = team_.eachSum<1>(C.n[2], [&](int k) {
    double t = 0;
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) t += C.u[C.index(i, j, k)] * C.cvw[0][i] * C.cvw[1][j] * C.cvw[2][k];
    return std::array<double, 1>{t};
  })[0];
  return s / (grid_.ax[0].length() * grid_.ax[1].length() * grid_.ax[2].length());
}

double FluidSolver::minVoidFraction() const {
  const size_t plane = static_cast<size_t>(grid_.nx()) * grid_.ny();
  diagPlane_.assign(static_cast<size_t>(grid_.nz()), 1.0);
  team_.each(grid_.nz(), [&](int k) {
    double m = 1.0;
    for (size_t c = k * plane; c < (k + 1) * plane; ++c)
      if (!solidCell_[c]) m = std::min(m, eps_[c]);
    diagPlane_[static_cast<size_t>(k)] = m;
  });
  double m = 1.0;
  for (double v : diagPlane_) m = std::min(m, v);
  return m;
}

double FluidSolver::courant(double dt) const {
  // max over the unknowns of |u| dt / w, w the control-volume width along d. The largest |u|
  // per position along d first, then one division per position: x -> x dt / w is
  // non-decreasing under rounding, so this is the same maximum, bit for bit.
  double m = 0;
  for (int d = 0; d < 3; ++d) {
    const Comp& C = comp_[d];
    const size_t nd = static_cast<size_t>(C.n[d]), nz = static_cast<size_t>(C.n[2]);
    diagPlane_.assign(nz * nd, 0.0);  // per plane k, the largest |u| at each position along d
    team_.each(C.n[2], [&](int k) {
      double* col = &diagPlane_[static_cast<size_t>(k) * nd];
      for (int j = 0; j < C.n[1]; ++j) {
        const double* u = &C.u[C.index(0, j, k)];
        for (int i = 0; i < C.n[0]; ++i) {
          const size_t q = d == 0 ? static_cast<size_t>(i) : (d == 1 ? static_cast<size_t>(j) : static_cast<size_t>(k));
          col[q] = std::max(col[q], std::fabs(u[i]));
        }
      }
    });
    for (size_t k = 0; k < nz; ++k)
      for (size_t q = 0; q < nd; ++q) m = std::max(m, diagPlane_[k * nd + q] * dt / C.cvw[d][q]);
  }
  return m;
}

}  // namespace cfddem::fluid
