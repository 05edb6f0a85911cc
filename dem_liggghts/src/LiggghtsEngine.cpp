#include "cfddem/liggghts/LiggghtsEngine.hpp"

#include <mpi.h>

#include "atom.h"
#include "fix_external.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

namespace cfddem::lig {

LiggghtsEngine::LiggghtsEngine() {
  installErrorTrap();
  // No screen, no log file: LIGGGHTS' messages reach us only through its errors.
  const char* args[] = {"dem_liggghts", "-screen", "none", "-log", "none", "-echo", "none"};
  void* handle = nullptr;
  try {
    lammps_open_no_mpi(7, const_cast<char**>(args), &handle);
  } catch (const LiggghtsError& e) {
    throw LiggghtsError(std::string("liggghts: could not open the library: ") + e.what());
  }
  lmp_ = static_cast<LAMMPS_NS::LAMMPS*>(handle);
}

LiggghtsEngine::~LiggghtsEngine() {
  // A poisoned instance is abandoned (see the header); MPI stays initialised for the next.
  if (lmp_ != nullptr && !poisoned_) lammps_close(lmp_);
}

void LiggghtsEngine::command(const std::string& line) {
  if (poisoned_) throw LiggghtsError("liggghts: the instance failed earlier; configure again");
  history_.push_back(line);
  try {
    lammps_command(lmp_, const_cast<char*>(line.c_str()));
  } catch (const LiggghtsError& e) {
    poisoned_ = true;
    throw LiggghtsError(std::string("liggghts: ") + e.what() + " (command: " + line + ")");
  }
}

void LiggghtsEngine::commands(const std::vector<std::string>& lines) {
  for (const auto& l : lines) command(l);
}

void LiggghtsEngine::setCallback(const std::string& fixId, ForceCallback fn, void* context) {
  const int k = lmp_->modify->find_fix(fixId.c_str());
  auto* fix = k < 0 ? nullptr : dynamic_cast<LAMMPS_NS::FixExternal*>(lmp_->modify->fix[k]);
  if (fix == nullptr) throw LiggghtsError("liggghts: no fix external with id " + fixId);
  fix->set_callback(reinterpret_cast<LAMMPS_NS::FixExternal::FnPtr>(fn), context);
}

int LiggghtsEngine::nlocal() const { return lmp_->atom->nlocal; }
int* LiggghtsEngine::tag() const { return lmp_->atom->tag; }
int* LiggghtsEngine::type() const { return lmp_->atom->type; }
double** LiggghtsEngine::x() const { return lmp_->atom->x; }
double** LiggghtsEngine::v() const { return lmp_->atom->v; }
double** LiggghtsEngine::omega() const { return lmp_->atom->omega; }
double** LiggghtsEngine::f() const { return lmp_->atom->f; }
double* LiggghtsEngine::radius() const { return lmp_->atom->radius; }
double* LiggghtsEngine::rmass() const { return lmp_->atom->rmass; }
int* LiggghtsEngine::image() const { return lmp_->atom->image; }
int64_t LiggghtsEngine::timestep() const { return lmp_->update->ntimestep; }
double LiggghtsEngine::dt() const { return lmp_->update->dt; }
bool LiggghtsEngine::inSetup() const { return lmp_->update->setupflag != 0; }
int64_t LiggghtsEngine::lastStep() const { return lmp_->update->laststep; }
int64_t LiggghtsEngine::neighborBuilds() const { return lmp_->neighbor->ncalls; }

}  // namespace cfddem::lig
