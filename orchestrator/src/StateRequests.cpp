#include "StateRequests.hpp"

#include <filesystem>
#include <optional>

#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> requestCheckpoint(const std::vector<CouplingPeer*>& peers, uint64_t window,
                                                        const std::string& directory) {
  std::vector<uint64_t> pending;
  for (auto* peer : peers) {
    auto env = protocol::makeEnvelope(0);
    env.mutable_checkpoint()->set_window(window);
    env.mutable_checkpoint()->set_directory(directory);
    pending.push_back(peer->send(std::move(env)));
  }
  // Every reply is collected before the first failure is thrown, so that no answer is left
  // pending on a channel (the shutdown that follows would read it as out of order).
  std::vector<std::vector<std::string>> files;
  std::optional<ServiceFailure> first;
  for (size_t i = 0; i < peers.size(); ++i) {
    CouplingPeer& peer = *peers[i];
    try {
      auto rep = peer.await(pending[i], "checkpoint at window " + std::to_string(window));
      if (!rep.has_checkpoint_done())
        throw ServiceFailure(peer.name(), ServiceFailure::Kind::Protocol,
                             peer.name() + " service answered checkpoint with " + protocol::bodyName(rep), true);
      std::vector<std::string> sf(rep.checkpoint_done().files().begin(), rep.checkpoint_done().files().end());
      for (const auto& f : sf)
        if (f.find('/') != std::string::npos || !fs::exists(directory + "/" + f))
          throw ServiceFailure(peer.name(), ServiceFailure::Kind::Protocol,
                               peer.name() + " service reported a state file it did not write: '" + f + "'", true);
      files.push_back(std::move(sf));
    } catch (const ServiceFailure& f) {
      if (!first) first = f;
      files.emplace_back();
    }
  }
  if (first) throw *first;
  return files;
}

void requestRestore(CouplingPeer& peer, uint64_t window, const std::string& directory,
                    const std::vector<std::string>& files, double timeoutSeconds) {
  auto env = protocol::makeEnvelope(0);
  auto* r = env.mutable_restore();
  r->set_window(window);
  r->set_directory(directory);
  for (const auto& f : files) r->add_files(f);
  auto rep = peer.call(std::move(env), "restore", timeoutSeconds);
  if (!rep.has_restore_done() || rep.restore_done().window() != window)
    throw ServiceFailure(peer.name(), ServiceFailure::Kind::Protocol,
                         peer.name() + " service did not restore window " + std::to_string(window), true);
}

}  // namespace cfddem::orch
