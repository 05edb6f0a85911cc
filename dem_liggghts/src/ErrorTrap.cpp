// LIGGGHTS reports a bad input or state through LAMMPS_NS::Error::all/one (and fix_error,
// compute_error, cg), which finalize MPI and exit the process. These definitions take
// their place (the executable's symbols interpose the shared library's: LIGGGHTS calls them
// through its PLT) and throw a LiggghtsError with the message instead, so that the service
// answers with a protocol error and stays up. Written here, not copied: each only builds the
// message and throws.
#include "cfddem/liggghts/LiggghtsEngine.hpp"

#include <string>

#include "compute.h"
#include "error.h"
#include "fix.h"

namespace cfddem::lig {
void installErrorTrap() {}
}  // namespace cfddem::lig

namespace LAMMPS_NS {

namespace {
[[noreturn]] void raise(const char* file, int line, const std::string& what) {
  throw cfddem::lig::LiggghtsError(what + " [" + (file ? file : "?") + ":" + std::to_string(line) + "]");
}
}  // namespace

void Error::universe_all(const char* file, int line, const char* str) { raise(file, line, str ? str : ""); }
void Error::universe_one(const char* file, int line, const char* str) { raise(file, line, str ? str : ""); }
void Error::all(const char* file, int line, const char* str) { raise(file, line, str ? str : ""); }
void Error::one(const char* file, int line, const char* str) { raise(file, line, str ? str : ""); }
void Error::fix_error(const char* file, int line, Fix* fix, const char* str) {
  raise(file, line, std::string("fix ") + (fix ? fix->style : "?") + " (id " + (fix ? fix->id : "?") + "): " + (str ? str : ""));
}
void Error::fix_error(const char* file, int line, Fix* fix, const char* varname, const char* str) {
  raise(file, line, std::string("fix ") + (fix ? fix->style : "?") + " (id " + (fix ? fix->id : "?") + "), " +
                        (varname ? varname : "") + ": " + (str ? str : ""));
}
void Error::compute_error(const char* file, int line, Compute* c, const char* str) {
  raise(file, line, std::string("compute ") + (c ? c->style : "?") + " (id " + (c ? c->id : "?") + "): " + (str ? str : ""));
}
void Error::cg(const char* file, int line, const char* str) {
  raise(file, line, std::string(str ? str : "") + " does not support coarse-graining");
}

}  // namespace LAMMPS_NS
