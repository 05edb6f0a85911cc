#pragma once
// A case file with dotted-key overrides applied ("fluid.viscosity" -> "1.467", values in
// YAML syntax; "<delete>" removes the key): how a sweep writes its cases and how drivers and
// tests derive a variant of a case without copying it.
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace cfddem::orch {

using Overrides = std::vector<std::pair<std::string, std::string>>;

/// Applies `overrides` to `root` in order.
void applyOverrides(YAML::Node root, const Overrides& overrides);
/// The YAML text of `root`, doubles with 17 significant digits (they read back exactly).
std::string emitCase(const YAML::Node& root);
/// Reads `baseFile` (through the config loader's checks), applies `overrides` and writes the
/// result to `outFile`.
void writeCaseWithOverrides(const std::string& baseFile, const Overrides& overrides, const std::string& outFile);

}  // namespace cfddem::orch
