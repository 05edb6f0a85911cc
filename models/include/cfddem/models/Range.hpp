#pragma once
// The admissible values of a numeric parameter: lo..hi, each end open or closed. The one
// range type of the project: the contact and drag registries state their parameters' ranges
// with it, and the config factory checks a case's values against it.
#include <limits>
#include <string>

namespace cfddem {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false, hiOpen = false;
  static constexpr Range any() { return {}; }
  static constexpr Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range closed(double a, double b) { return {a, b, false, false}; }
  static constexpr Range openClosed(double a, double b) { return {a, b, true, false}; }
  static constexpr Range closedOpen(double a, double b) { return {a, b, false, true}; }
  static constexpr Range open(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const;
  /// What a message says was expected: "a number > 0", "a number in (0, 1]".
  std::string describe() const;
  /// The interval alone: "(0, 1]", "[0, inf)".
  std::string interval() const;
};

}  // namespace cfddem
