// Writes a seed corpus of valid envelopes (one file each) for fuzz_decode.
#include <fstream>
#include <string>

#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/Messages.hpp"

using namespace cfddem::protocol;

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string dir = argv[1];
  int n = 0;
  auto put = [&](const pb::Envelope& e) {
    std::ofstream(dir + "/seed" + std::to_string(n++), std::ios::binary) << encode(e);
  };
  auto e = makeEnvelope(1);
  e.mutable_hello()->set_implementation("seed");
  e.mutable_hello()->add_capabilities("checkpoint");
  put(e);
  e = makeEnvelope(2);
  auto* a = e.mutable_advance();
  a->set_window(3);
  for (int i = 0; i < 3; ++i) {
    a->mutable_samples()->add_id(i);
    for (int c = 0; c < 3; ++c) {
      a->mutable_samples()->add_velocity(0.1 * c);
      a->mutable_samples()->add_pressure_gradient(-1.0);
    }
    a->mutable_samples()->add_void_fraction(0.9);
    a->mutable_samples()->add_drag_coefficient(1e-8);
  }
  put(e);
  e = makeEnvelope(3);
  auto* d = e.mutable_advance_done();
  for (int i = 0; i < 2; ++i) {
    d->mutable_particles()->add_id(i);
    d->mutable_particles()->add_radius(5e-7);
    for (int c = 0; c < 3; ++c) {
      d->mutable_particles()->add_position(1e-6);
      d->mutable_particles()->add_velocity(0.5);
    }
  }
  addScalar(*d->mutable_diagnostics(), "generated", 2);
  put(e);
  e = makeEnvelope(4);
  e.mutable_configure()->mutable_dem()->mutable_obstacles()->add_radius(5e-6);
  for (int c = 0; c < 3; ++c) e.mutable_configure()->mutable_dem()->mutable_obstacles()->add_centre(1e-5);
  put(e);
  e = makeEnvelope(5);
  e.mutable_error()->set_code(pb::ERROR_CODE_MALFORMED);
  e.mutable_error()->set_message("x");
  put(e);
  return 0;
}
