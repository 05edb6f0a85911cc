#pragma once
// The state requests the run control sends to both peers: checkpoint (both write at once,
// then the replies are collected) and restore.
#include <cstdint>
#include <string>
#include <vector>

#include "CouplingPeer.hpp"

namespace cfddem::orch {

/// Asks every peer to write its state of `window` into `directory` (absolute), all
/// requests before any reply is awaited; returns the file names each peer reported, in the
/// order of `peers`. Throws ServiceFailure when a peer answers with anything else or
/// reports a file it did not write there.
std::vector<std::vector<std::string>> requestCheckpoint(const std::vector<CouplingPeer*>& peers, uint64_t window,
                                                        const std::string& directory);

/// Asks `peer` to restore window `window` from `files` in `directory` (absolute).
void requestRestore(CouplingPeer& peer, uint64_t window, const std::string& directory,
                    const std::vector<std::string>& files, double timeoutSeconds);

}  // namespace cfddem::orch
