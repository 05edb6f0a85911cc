// dem_service: the DEM as a protocol service (thin main over dem_core).
#include "cfddem/dem/DemService.hpp"

int main(int argc, char** argv) {
  cfddem::dem::DemService service;
  return cfddem::protocol::serviceMain(argc, argv, service);
}
