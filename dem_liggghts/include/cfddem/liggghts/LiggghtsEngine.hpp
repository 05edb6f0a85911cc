#pragma once
// One LIGGGHTS 3.8 instance opened as a library in this process, on one MPI rank
// (lammps_open_no_mpi). Every command goes through command(), which turns LIGGGHTS' own
// errors into a LiggghtsError carrying its message (ErrorTrap.cpp catches Error::all and
// friends, which would otherwise end the process). An instance that has thrown is
// unusable (LIGGGHTS leaves it half-changed, and closing it double-frees): it is left
// open, never touched again, and the service opens a fresh one on the next configure.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace cfddem::lig {

class LiggghtsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The per-step callback of `fix external pf/callback`: (context, step, nlocal, tags, x, fexternal).
using ForceCallback = void (*)(void*, int64_t, int, int*, double**, double**);

class LiggghtsEngine {
 public:
  LiggghtsEngine();
  ~LiggghtsEngine();
  LiggghtsEngine(const LiggghtsEngine&) = delete;
  LiggghtsEngine& operator=(const LiggghtsEngine&) = delete;

  /// Runs one input line; throws LiggghtsError "liggghts: MESSAGE (command: LINE)".
  void command(const std::string& line);
  void commands(const std::vector<std::string>& lines);
  /// Points `fix <fixId> ... external pf/callback` at `fn`.
  void setCallback(const std::string& fixId, ForceCallback fn, void* context);
  bool poisoned() const { return poisoned_; }
  /// The lines run so far (the input script, for the log).
  const std::vector<std::string>& history() const { return history_; }

  // ---- atom access (one rank: every atom is local)
  int nlocal() const;
  int* tag() const;
  int* type() const;
  double** x() const;
  double** v() const;
  double** omega() const;
  double** f() const;
  double* radius() const;
  double* rmass() const;
  int* image() const;
  int64_t timestep() const;
  double dt() const;
  bool inSetup() const;
  int64_t lastStep() const;
  /// Neighbour-list builds so far.
  int64_t neighborBuilds() const;

 private:
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  bool poisoned_ = false;
  std::vector<std::string> history_;
};

/// Makes sure ErrorTrap.cpp is linked in (its definitions replace LIGGGHTS' Error members).
void installErrorTrap();

}  // namespace cfddem::lig
