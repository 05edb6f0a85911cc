#include "cfddem/models/Range.hpp"

#include <cmath>

#include "cfddem/common/Strings.hpp"

namespace cfddem {

bool Range::contains(double v) const {
  if (loOpen ? !(v > lo) : !(v >= lo)) return false;
  if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  if (hasLo && !hasHi) return strformat("a number %s %s", loOpen ? ">" : ">=", formatDouble(lo).c_str());
  if (!hasLo && hasHi) return strformat("a number %s %s", hiOpen ? "<" : "<=", formatDouble(hi).c_str());
  if (hasLo && hasHi) return "a number in " + interval();
  return "a finite number";
}

std::string Range::interval() const {
  auto end = [](double x) { return std::isinf(x) ? std::string(x > 0 ? "inf" : "-inf") : formatDouble(x); };
  return std::string(loOpen || std::isinf(lo) ? "(" : "[") + end(lo) + ", " + end(hi) +
         (hiOpen || std::isinf(hi) ? ")" : "]");
}

}  // namespace cfddem
