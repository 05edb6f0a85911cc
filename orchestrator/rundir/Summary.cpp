#include "Summary.hpp"

#include <filesystem>

#include "AtomicFile.hpp"
#include "RunLayout.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch::summary {

nlohmann::json read(const std::string& runDir, bool tolerant) {
  const std::string p = layout::path(runDir, layout::kSummary);
  if (!std::filesystem::exists(p)) return nlohmann::json::object();
  if (!tolerant) return nlohmann::json::parse(readFile(p));
  try {
    return nlohmann::json::parse(readFile(p));
  } catch (...) {
    return nlohmann::json::object();
  }
}

void write(const std::string& runDir, const nlohmann::json& j) {
  writeFileAtomically(layout::path(runDir, layout::kSummary), j.dump(2) + "\n");
}

void merge(const std::string& runDir, const nlohmann::json& fields) {
  nlohmann::json s = read(runDir, false);
  for (auto it = fields.begin(); it != fields.end(); ++it) s[it.key()] = it.value();
  write(runDir, s);
}

}  // namespace cfddem::orch::summary
