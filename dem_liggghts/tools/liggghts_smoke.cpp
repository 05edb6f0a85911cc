// Stand-alone check that LIGGGHTS opens as a library in this process on one MPI rank, runs
// a Hertz binary collision, and that its errors come back as exceptions: prints the
// restitution and contact time and exits 0, or exits 1 with the problem.
#include <cmath>
#include <cstdio>

#include "cfddem/liggghts/LiggghtsEngine.hpp"

using cfddem::lig::LiggghtsEngine;
using cfddem::lig::LiggghtsError;

int main() {
  try {
    LiggghtsEngine e;
    e.commands({"units si", "atom_style granular", "atom_modify map array sort 0 0", "boundary f f f", "newton off",
                "communicate single vel yes", "region dom block -5e-6 5e-6 -5e-6 5e-6 -5e-6 5e-6 units box",
                "create_box 1 dom", "neighbor 2e-7 bin", "neigh_modify delay 0",
                "fix m1 all property/global youngsModulus peratomtype 5e7",
                "fix m2 all property/global poissonsRatio peratomtype 0.25",
                "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
                "fix m4 all property/global coefficientFriction peratomtypepair 1 0.3",
                "pair_style gran model hertz tangential history", "pair_coeff * *", "timestep 1e-10",
                "create_atoms 1 single -0.6e-6 0 0 units box", "create_atoms 1 single 0.6e-6 0 0 units box",
                "set atom * diameter 1e-6 density 1451", "fix integr all nve/sphere"});
    e.v()[0][0] = 0.5;
    e.v()[1][0] = -0.5;
    int first = -1, last = -1;
    for (int s = 0; s < 40; ++s) {
      e.command("run 100 post no");
      const double gap = e.x()[1][0] - e.x()[0][0] - 1e-6;
      if (gap < 0 && first < 0) first = s;
      if (gap < 0) last = s;
    }
    const double eRest = (e.v()[1][0] - e.v()[0][0]) / 1.0;  // approach speed 1 m/s
    std::printf("liggghts_smoke: restitution %.4f (input 0.5), in contact during windows %d..%d of 100 steps\n", eRest,
                first, last);
    try {
      e.command("pair_style no_such_style");
      std::printf("liggghts_smoke: a bad command was not reported\n");
      return 1;
    } catch (const LiggghtsError& err) {
      std::printf("liggghts_smoke: LIGGGHTS' error came back as an exception: %s\n", err.what());
    }
    return std::fabs(eRest - 0.5) < 0.02 ? 0 : 1;
  } catch (const LiggghtsError& err) {
    std::printf("liggghts_smoke: %s\n", err.what());
    return 1;
  }
}
