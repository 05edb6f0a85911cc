// libFuzzer target for the message decoder: any byte string either decodes to a valid
// Envelope (which must then re-encode and decode to the same thing) or raises a typed
// ProtocolError. Anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstdint>
#include <cstdlib>

#include "cfddem/protocol/Codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cfddem::protocol;
  try {
    const auto env = decode(data, size);
    const std::string again = encode(env);
    const auto back = decode(again.data(), again.size());
    if (back.SerializeAsString() != again) std::abort();
  } catch (const ProtocolError&) {
  }
  return 0;
}
