#pragma once
// Variants of a case without copies of it: a case file that names a base (`base:
// other.yaml`) and gives only what differs, and dotted-key overrides ("fluid.viscosity" ->
// "1.467", values in YAML syntax; "<delete>" removes the key), how a sweep writes its cases
// and drivers and tests derive theirs.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace cfddem::orch {

using Overrides = std::vector<std::pair<std::string, std::string>>;

/// The tree of a case whose top level has `base: FILE` (relative to the case's folder): the
/// base's tree (its own base resolved first) with the case's keys applied over it, mapping by
/// mapping (a mapping merges key by key; any other value replaces the base's), the `base` key
/// removed. `origin`, when given, gets for every dotted key path the file that sets it (for
/// messages that name the file a line is in). A case without `base` is returned as it is.
/// Throws ConfigError naming the file and the key for a base that is missing, not a file
/// name, or part of a cycle, and for more than 8 levels.
YAML::Node resolveBase(const YAML::Node& root, const std::string& file, std::map<std::string, std::string>* origin);

/// Applies `overrides` to `root` in order.
void applyOverrides(YAML::Node root, const Overrides& overrides);
/// The YAML text of `root`, doubles with 17 significant digits (they read back exactly).
std::string emitCase(const YAML::Node& root);
/// Reads `baseFile` (through the config loader's checks), applies `overrides` and writes the
/// result to `outFile`.
void writeCaseWithOverrides(const std::string& baseFile, const Overrides& overrides, const std::string& outFile);

}  // namespace cfddem::orch
