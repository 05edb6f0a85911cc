// FluidSolver: set-up and state files. The other parts of the class live by job in
// StaggeredUnknowns.cpp (unknowns, boundary kinds, Shortley-Weller arms), MomentumAssembly.cpp,
// Piso.cpp (the time step), ParticleCoupling.cpp and FluidDiagnostics.cpp.
#include "cfddem/fluid/FluidSolver.hpp"

#include "cfddem/common/Hdf5File.hpp"

namespace cfddem::fluid {

void FluidSolver::setup(const Grid& grid, const std::vector<Sphere>& grains, const FluidParams& params) {
  grid_ = grid;
  grains_ = ImmersedGrains(grains);
  prm_ = params;
  law_ = drag::lawByKey(prm_.dragLaw).function;
  const size_t nc = grid_.cells();
  p_.assign(nc, 0.0);
  pLags_ = 0;
  pLagDt_ = 0;
  eps_.assign(nc, 1.0);
  epsOld_.assign(nc, 1.0);
  solidCell_.assign(nc, 0);
  for (int k = 0; k < grid_.nz(); ++k)
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i) solidCell_[grid_.cell(i, j, k)] = grains_.inside(grid_.centre(i, j, k)) ? 1 : 0;
  for (int d = 0; d < 3; ++d) buildComponent(d);
  for (int d = 0; d < 3; ++d) buildStencils(d);
  for (int d = 0; d < 3; ++d) {
    Comp& C = comp_[d];
    C.outlets.clear();
    C.openFaces.clear();
    for (size_t c = 0; c < C.size(); ++c) {
      if (C.kind[c] == Outlet) C.outlets.push_back(static_cast<int32_t>(c));
      if (!C.per[d] && (C.inflow[c] || C.kind[c] == Outlet)) C.openFaces.push_back(static_cast<int32_t>(c));
    }
  }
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
  team_.setThreads(prm_.threads);
  psolver_.setThreads(prm_.threads);
  for (int d = 0; d < 3; ++d) comp_[d].m.setThreads(prm_.threads);
  pb_.assign(nc, 0.0);
  kernel_.setup(grid_, solidCell_, prm_.kernelSigma, prm_.kernelCutoff);
  scratchKernel_.setup(grid_, solidCell_, prm_.kernelSigma, prm_.kernelCutoff);
  prevIds_.clear();
  prevX_.clear();
  prevV_.clear();
  prevR_.clear();
  ghostX_.clear();
  ghostV_.clear();
  ghostR_.clear();
  for (int d = 0; d < 3; ++d) computeFaceEps(eps_, d, comp_[d].epsF);
  computeFluxes();
  sourceTotal_ = {0, 0, 0};
  sourceLost_ = {0, 0, 0};
  cellFieldsValid_ = false;
  viscousMatrixValid_ = false;
}

void FluidSolver::writeState(Hdf5File& f) const {
  const std::array<size_t, 3> nc = {static_cast<size_t>(grid_.nz()), static_cast<size_t>(grid_.ny()),
                                    static_cast<size_t>(grid_.nx())};
  f.write<double>("/fields/p", p_, {nc[0], nc[1], nc[2]});
  f.write<double>("/fields/eps", eps_, {nc[0], nc[1], nc[2]});
  // The final pressures of the previous steps (the final corrector's guess, Piso.cpp), so
  // that a restart continues bit for bit; absent when no step of the run's dt is known.
  if (pLags_ > 0) {
    f.write<double>("/solver/p_history_dt", std::vector<double>{pLagDt_});
    f.write<double>("/solver/p_lag1", pLag_[0], {nc[0], nc[1], nc[2]});
    if (pLags_ > 1) f.write<double>("/solver/p_lag2", pLag_[1], {nc[0], nc[1], nc[2]});
  }
  f.write<uint64_t>("/particles/id", prevIds_);
  f.write<double>("/particles/position", prevX_, {prevIds_.size(), 3});
  f.write<double>("/particles/radius", prevR_);
  f.write<double>("/particles/velocity", prevV_, {prevIds_.size(), 3});
  f.write<double>("/ghosts/position", ghostX_, {ghostR_.size(), 3});
  f.write<double>("/ghosts/velocity", ghostV_, {ghostR_.size(), 3});
  f.write<double>("/ghosts/radius", ghostR_);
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
  // A state written before any step of the run's dt has no pressure history: it starts afresh.
  pLags_ = 0;
  pLagDt_ = 0;
  if (f.exists("/solver/p_lag1")) {
    pLagDt_ = f.readExact<double>("/solver/p_history_dt", 1)[0];
    pLag_[0] = f.readExact<double>("/solver/p_lag1", grid_.cells());
    pLags_ = 1;
    if (f.exists("/solver/p_lag2")) {
      pLag_[1] = f.readExact<double>("/solver/p_lag2", grid_.cells());
      pLags_ = 2;
    }
  }
  epsOld_ = eps_;
  prevIds_ = f.read<uint64_t>("/particles/id");
  prevX_ = f.readExact<double>("/particles/position", 3 * prevIds_.size());
  prevR_ = f.readExact<double>("/particles/radius", prevIds_.size());
  prevV_ = f.readExact<double>("/particles/velocity", 3 * prevIds_.size());
  ghostR_ = f.read<double>("/ghosts/radius");
  ghostX_ = f.readExact<double>("/ghosts/position", 3 * ghostR_.size());
  ghostV_ = f.readExact<double>("/ghosts/velocity", 3 * ghostR_.size());
  const char* names[3] = {"/fields/u_x", "/fields/u_y", "/fields/u_z"};
  for (int d = 0; d < 3; ++d) {
    comp_[d].u = f.readExact<double>(names[d], comp_[d].size());
    comp_[d].uOld = comp_[d].u;
    computeFaceEps(eps_, d, comp_[d].epsF);
  }
  computeFluxes();
  cellFieldsValid_ = false;
  viscousMatrixValid_ = false;
}

}  // namespace cfddem::fluid
