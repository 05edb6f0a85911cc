// FluidSolver, diagnostics and output fields: cell-centre velocity and pressure gradient,
// pressure drop, superficial velocity, minimum void fraction, Courant number.
#include <algorithm>
#include <cmath>

#include "FluidSolver.hpp"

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

double FluidSolver::particleVolume() const {
  double v = 0;
  for (int k = 0; k < grid_.nz(); ++k)
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) {
        const size_t c = grid_.cell(i, j, k);
        if (!solidCell_[c]) v += (1.0 - eps_[c]) * grid_.cellVolume(i, j, k);
      }
  return v;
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

}  // namespace cfddem::fluid
