#pragma once
// A setup value a DEM engine cannot work with; the message names the field.
#include <stdexcept>

namespace cfddem::dem {

class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cfddem::dem
