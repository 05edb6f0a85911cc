#include "ExchangeStateFile.hpp"

#include "RunError.hpp"
#include "cfddem/common/Hdf5File.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

void writeExchangeState(const std::string& path, uint64_t window, const std::string& scheme,
                        const std::string& configHash, const ExchangeState& exchange,
                        const ::cfddem::v1::Diagnostics& interval) {
  Hdf5File f(path, Hdf5File::Mode::Create);
  f.setAttribute("/", "window", static_cast<int64_t>(window));
  f.setAttribute("/", "scheme", scheme);
  f.setAttribute("/", "config_hash", configHash);
  std::string a, b;
  exchange.samplesForDem.SerializeToString(&a);
  exchange.particlesForFluid.SerializeToString(&b);
  f.writeBytes("/exchange/samples_for_dem", a);
  f.writeBytes("/exchange/particles_for_fluid", b);
  std::string c;
  interval.SerializeToString(&c);
  f.writeBytes("/diagnostics_interval", c);
}

::cfddem::v1::Diagnostics readDiagnosticsInterval(const std::string& path) {
  Hdf5File f(path, Hdf5File::Mode::ReadOnly);
  ::cfddem::v1::Diagnostics d;
  if (!d.ParseFromString(f.readBytes("/diagnostics_interval")))
    throw RunError(path + ": corrupt /diagnostics_interval");
  return d;
}

ExchangeState readExchangeState(const std::string& path, uint64_t window, const std::string& scheme) {
  Hdf5File f(path, Hdf5File::Mode::ReadOnly);
  if (static_cast<uint64_t>(f.intAttribute("/", "window")) != window)
    throw RunError(path + ": orchestrator state is for another window");
  if (f.stringAttribute("/", "scheme") != scheme)
    log::warn(strformat("%s: checkpoint written with the %s scheme, continuing with %s", path.c_str(),
                        f.stringAttribute("/", "scheme").c_str(), scheme.c_str()));
  ExchangeState exchange;
  if (!exchange.samplesForDem.ParseFromString(f.readBytes("/exchange/samples_for_dem")) ||
      !exchange.particlesForFluid.ParseFromString(f.readBytes("/exchange/particles_for_fluid")))
    throw RunError(path + ": corrupt exchange state");
  return exchange;
}

}  // namespace cfddem::orch
