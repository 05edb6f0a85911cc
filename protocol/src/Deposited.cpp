#include "cfddem/protocol/Deposited.hpp"

#include <stdexcept>

namespace cfddem::protocol::schema {

std::vector<char> depositedFlags(size_t n, const std::vector<std::pair<uint32_t, uint32_t>>& ppContacts,
                                 const std::vector<uint32_t>& onGrain) {
  std::vector<std::vector<uint32_t>> adj(n);
  for (const auto& [i, j] : ppContacts) {
    if (i >= n || j >= n) throw std::invalid_argument("depositedFlags: contact names a particle index out of range");
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  std::vector<char> dep(n, 0);
  std::vector<uint32_t> queue;
  for (uint32_t i : onGrain) {
    if (i >= n) throw std::invalid_argument("depositedFlags: grain contact names a particle index out of range");
    if (!dep[i]) {
      dep[i] = 1;
      queue.push_back(i);
    }
  }
  for (size_t q = 0; q < queue.size(); ++q)
    for (uint32_t j : adj[queue[q]])
      if (!dep[j]) {
        dep[j] = 1;
        queue.push_back(j);
      }
  return dep;
}

}  // namespace cfddem::protocol::schema
