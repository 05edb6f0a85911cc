#include "CaseOverrides.hpp"

#include <fstream>
#include <stdexcept>

#include "ConfigNode.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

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
  YAML::Node root = loadYamlFile(baseFile);
  applyOverrides(root, overrides);
  std::ofstream out(outFile);
  out << emitCase(root);
  if (!out) throw std::runtime_error(outFile + ": cannot write the case");
}

}  // namespace cfddem::orch
