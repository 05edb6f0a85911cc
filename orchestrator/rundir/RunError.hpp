#pragma once
// A run that cannot start or go on for a reason that is not a service failure.
#include <stdexcept>

namespace cfddem::orch {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A command that cannot be carried out as given, refused before it changed anything: the
/// README's usage class, exit status 2 (a run directory that is unusable or holds the
/// wrong thing for the command, in use by another session, a --restart that is no usable
/// checkpoint). The message says what to do instead.
class UsageError : public RunError {
 public:
  using RunError::RunError;
};

}  // namespace cfddem::orch
