#pragma once
// The orchestrator's own state file in a checkpoint (orchestrator.h5): the window, the
// scheme and config hash it was written with, and the coupling data in flight between
// windows (ExchangeState).
#include <cstdint>
#include <string>

#include "CouplingScheme.hpp"

namespace cfddem::orch {

void writeExchangeState(const std::string& path, uint64_t window, const std::string& scheme,
                        const std::string& configHash, const ExchangeState& exchange);
/// Reads the exchange state of `window`; throws RunError when the file is for another
/// window or corrupt; warns when it was written with another scheme than `scheme`.
ExchangeState readExchangeState(const std::string& path, uint64_t window, const std::string& scheme);

}  // namespace cfddem::orch
