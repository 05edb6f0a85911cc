#pragma once
// The LIGGGHTS input built from the protocol's DEM setup (docs/physics.md §1 for the models
// on both sides): which of our contact sub-models LIGGGHTS 3.8 has and how they map
//   normal hertz + damping hertz_mindlin -> model hertz (the same F = 4/3 E* sqrt(R*) d^3/2
//                                           and damping -2 sqrt(5/6) beta sqrt(S_n m*))
//   damping none                          -> hertz with restitution 1 (beta = 0)
//   tangential mindlin                    -> tangential history (k_t = 8 G* sqrt(R* d), Coulomb cap)
//   rolling cdt | epsd | epsd2            -> rolling_friction cdt | epsd | epsd2 (LIGGGHTS' cdt
//                                           acts on the relative spin with load k_n d and R*)
//   cohesion sjkr | sjkr2                 -> cohesion sjkr | sjkr2 (F = k A, A the contact area)
// and what it refuses (what EngineSupport.cpp does not list for dem_liggghts), naming the key:
// normal jkr / none, tangential none, rolling cdt_relative. Atom types: 1 particles, 2 grains
// (frozen spheres), 3 wall planes.
#include <string>
#include <vector>

#include "cfddem/v1/cfddem.pb.h"

namespace cfddem::lig {

namespace pb = ::cfddem::v1;

struct ModelScript {
  std::string pairModel;                 // "model hertz tangential history ..." for pair_style gran and fix wall/gran
  std::vector<std::string> properties;   // the fix property/global lines
  std::vector<std::string> warnings;     // mapped with a difference worth saying
};

/// Maps the contact law and materials; throws dem::SetupError "dem.contact.normal: ..."
/// naming the key of anything LIGGGHTS cannot honour.
ModelScript mapContactModel(const pb::DemSetup& d);

/// Young's modulus E = 2 G (1 + nu) of a material given by shear modulus and Poisson ratio.
double youngsModulus(const pb::Material& m);

/// A double as LIGGGHTS reads it back exactly (%.17g).
std::string num(double v);

}  // namespace cfddem::lig
