// libFuzzer target for the config loader: any text either loads and validates into a
// RunConfig or is refused with a ConfigError (syntax, duplicate keys, bad values). Anything
// else (a crash, a sanitizer report, another exception, a hang) is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "ConfigNode.hpp"
#include "RunConfig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cfddem::orch;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const RunConfig rc = parseRunConfig(text, "fuzz.yaml");
    if (rc.windows == 0 || rc.substeps == 0 || rc.configHash.size() != 64) std::abort();
  } catch (const ConfigError& e) {
    if (e.problems().empty()) std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "config loader threw something else than ConfigError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
