#pragma once
// A run that cannot start or go on for a reason that is not a service failure.
#include <stdexcept>

namespace cfddem::orch {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cfddem::orch
