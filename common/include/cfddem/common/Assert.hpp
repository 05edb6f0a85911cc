#pragma once
// Invariant checks that stay on in release builds (style.md, lesson 12: the middle tier).
#include <stdexcept>
#include <string>

namespace cfddem {

/// Thrown when an internal invariant is violated: a bug, not a user error.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void invariantFailed(const char* expr, const char* file, int line, const std::string& msg);

}  // namespace cfddem

#define CFDDEM_ASSERT(cond, msg)                                          \
  do {                                                                    \
    if (!(cond)) ::cfddem::invariantFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)
