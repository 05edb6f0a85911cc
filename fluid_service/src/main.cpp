// fluid_service: the volume-averaged CFD as a protocol service (thin main over fluid_core).
#include "cfddem/fluid/FluidService.hpp"

int main(int argc, char** argv) {
  cfddem::fluid::FluidService service;
  return cfddem::protocol::serviceMain(argc, argv, service);
}
