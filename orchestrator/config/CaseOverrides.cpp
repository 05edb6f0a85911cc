#include "CaseOverrides.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "ConfigNode.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace {

constexpr int kMaxBaseDepth = 8;

/// Every dotted key path under `node` (prefixed by `path`) as set by `file`.
void recordOrigin(const YAML::Node& node, const std::string& path, const std::string& file,
                  std::map<std::string, std::string>& origin) {
  if (!path.empty()) origin[path] = file;
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    recordOrigin(it->second, path.empty() ? key : path + "." + key, file, origin);
  }
}

/// `over` applied to `base` (both mappings): mappings merge key by key, anything else replaces.
/// The nodes are shared, not copied, so that each keeps the line of the file it comes from;
/// `skip` is a top-level key of `over` left out.
void mergeInto(YAML::Node base, const YAML::Node& over, const std::string& skip = "") {
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (key == skip) continue;
    if (it->second.IsMap() && base[key].IsMap()) mergeInto(base[key], it->second);
    else base[key] = it->second;
  }
}

YAML::Node resolve(const YAML::Node& root, const std::string& file, std::map<std::string, std::string>* origin,
                   std::vector<std::string>& chain) {
  if (!root.IsMap() || !root["base"]) {
    if (origin) recordOrigin(root, "", file, *origin);
    return root;
  }
  const YAML::Node b = root["base"];
  const auto m = b.Mark();
  const std::string where = m.is_null() ? file + ": " : strformat("%s:%d:%d: ", file.c_str(), m.line + 1, m.column + 1);
  if (!b.IsScalar() || b.as<std::string>().empty())
    throw ConfigError({where + "base: expected the file name of the case this one applies over"});
  std::filesystem::path basePath = b.as<std::string>();
  if (basePath.is_relative()) basePath = std::filesystem::path(file).parent_path() / basePath;
  const std::string baseFile = basePath.lexically_normal().string();
  for (const auto& seen : chain)
    if (std::filesystem::weakly_canonical(seen) == std::filesystem::weakly_canonical(baseFile))
      throw ConfigError({where + "base: '" + baseFile + "' is this case or one of its bases (a cycle: " +
                         join(chain, " over ") + ")"});
  if (static_cast<int>(chain.size()) >= kMaxBaseDepth)
    throw ConfigError({where + strformat("base: more than %d levels of bases", kMaxBaseDepth)});
  if (!std::filesystem::is_regular_file(baseFile))
    throw ConfigError({where + "base: '" + baseFile + "' does not exist or is not a file"});
  chain.push_back(baseFile);
  YAML::Node merged = resolve(loadYamlFile(baseFile), baseFile, origin, chain);
  if (!merged.IsMap()) throw ConfigError({baseFile + ": expected a mapping of sections at the top level"});
  mergeInto(merged, root, "base");
  if (origin)
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (key != "base") recordOrigin(it->second, key, file, *origin);
    }
  return merged;
}

}  // namespace

YAML::Node resolveBase(const YAML::Node& root, const std::string& file, std::map<std::string, std::string>* origin) {
  std::vector<std::string> chain{file};
  return resolve(root, file, origin, chain);
}

void applyOverrides(YAML::Node root, const Overrides& overrides) {
  for (const auto& [key, value] : overrides) {
    const std::vector<std::string> parts = split(key, '.');
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
    if (value == "<delete>") chain.back().remove(parts.back());
    else chain.back()[parts.back()] = YAML::Load(value);
  }
}

std::string emitCase(const YAML::Node& root) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string(out.c_str()) + "\n";
}

void writeCaseWithOverrides(const std::string& baseFile, const Overrides& overrides, const std::string& outFile) {
  YAML::Node root = resolveBase(loadYamlFile(baseFile), baseFile, nullptr);
  applyOverrides(root, overrides);
  std::ofstream out(outFile);
  out << emitCase(root);
  if (!out) throw std::runtime_error(outFile + ": cannot write the case");
}

}  // namespace cfddem::orch
