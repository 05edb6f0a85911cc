#include "RunConfig.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "CaseOverrides.hpp"
#include "ConfigNode.hpp"
#include "DemSetupFactory.hpp"
#include "FluidSetupFactory.hpp"
#include "SetupFields.hpp"
#include "cfddem/common/Sha256.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {
namespace {


/// n = a / b when that ratio is an integer to round-off; 0 otherwise.
uint64_t integerRatio(double a, double b) {
  if (!(a > 0) || !(b > 0)) return 0;
  const double r = a / b;
  const double n = std::round(r);
  if (n < 1 || std::fabs(r - n) > 1e-9 * n) return 0;
  return static_cast<uint64_t>(n);
}

/// A cadence given in windows (`windowsKey`) or in simulated seconds (`secondsKey`, a whole
/// number of fluid steps), not both: the seconds form keeps a case's output at the same
/// simulated times when only its window changes. Returns `fallback` when neither is given;
/// `lo` is the smallest number of windows accepted.
uint64_t cadence(ConfigNode& node, const std::string& windowsKey, const std::string& secondsKey, uint64_t fallback,
                 int64_t lo, double dtFluid) {
  if (!node.has(secondsKey)) return static_cast<uint64_t>(node.integer(windowsKey, static_cast<int64_t>(fallback), lo, kMaxInt));
  const double seconds = node.number(secondsKey, Range::positive());
  if (node.has(windowsKey)) {
    node.markUsed(windowsKey);
    node.problem(secondsKey, "is given beside " + windowsKey + "; expected one of the two");
    return fallback;
  }
  if (!(seconds > 0) || !(dtFluid > 0)) return fallback;
  const uint64_t n = integerRatio(seconds, dtFluid);
  if (n == 0)
    node.problem(secondsKey, strformat("%s s is not a whole number of fluid steps of %s s; expected a multiple of "
                                       "time.dt_fluid",
                                       formatDouble(seconds).c_str(), formatDouble(dtFluid).c_str()));
  return n;
}

/// tcp://HOST:PORT with HOST a loopback address (127.0.0.0/8, ::1, localhost).
bool isLoopbackTcp(const std::string& endpoint) {
  std::string host = endpoint.substr(6);
  const size_t colon = host.rfind(':');
  if (colon != std::string::npos) host = host.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

/// This host's network interfaces with their IPv4 addresses (getifaddrs).
struct HostInterfaces {
  struct Interface {
    bool loopback = false;
    std::vector<std::string> v4;
  };
  std::map<std::string, Interface> byName;
  HostInterfaces() {
    ifaddrs* list = nullptr;
    if (::getifaddrs(&list) != 0) return;
    for (const ifaddrs* i = list; i; i = i->ifa_next) {
      if (!i->ifa_name) continue;
      Interface& f = byName[i->ifa_name];
      f.loopback = f.loopback || (i->ifa_flags & IFF_LOOPBACK);
      if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET) {
        char text[INET_ADDRSTRLEN] = {};
        ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
        f.v4.push_back(text);
      }
    }
    ::freeifaddrs(list);
  }
  std::string interfaceOf(const std::string& address) const {
    for (const auto& [name, f] : byName)
      if (std::find(f.v4.begin(), f.v4.end(), address) != f.v4.end()) return name;
    return {};
  }
  std::string describeAddresses() const {
    std::vector<std::string> out;
    for (const auto& [name, f] : byName)
      for (const auto& a : f.v4) out.push_back(a + " (" + name + ")");
    return out.empty() ? std::string("none") : join(out, ", ");
  }
  std::string describeNames() const {
    std::vector<std::string> out;
    for (const auto& [name, f] : byName) out.push_back(name);
    return out.empty() ? std::string("none") : join(out, ", ");
  }
};

/// services.NAME.bind with endpoint tcp: an IPv4 address or an interface name of the host
/// the orchestrator runs on (it listens there; README, "Services on other hosts").
void checkBind(ConfigNode& s, const std::string& b, HostChecks host) {
  auto hostProblem = [&](const std::string& what) {
    if (host == HostChecks::Here) s.problem("bind", what);
    else s.warning("bind", what + " (checked again on the host where the run starts)");
  };
  auto beyondLoopback = [&] {
    s.warning("bind", "'" + b + "' listens beyond loopback: hosts that reach it can connect to the port (CURVE "
                      "keeps them from talking to the service)");
  };
  const HostInterfaces here;
  if (b.find_first_not_of("0123456789.") == std::string::npos) {
    in_addr a{};
    if (::inet_pton(AF_INET, b.c_str(), &a) != 1) {
      s.problem("bind", "'" + b + "' is not an IPv4 address (four numbers 0-255 joined by dots, e.g. 10.1.2.3) nor an "
                        "interface name");
      return;
    }
    const bool loopback = (ntohl(a.s_addr) >> 24) == 127;  // the whole of 127.0.0.0/8 is this host's
    if (!loopback && here.interfaceOf(b).empty())
      hostProblem("'" + b + "' is not an address of this host, so the orchestrator cannot listen on it; this host's "
                  "IPv4 addresses: " + here.describeAddresses());
    else if (!loopback)
      beyondLoopback();
    return;
  }
  if (b.size() > 15) {
    s.problem("bind", "'" + b + "' is not an interface name (at most 15 characters) nor an IPv4 address");
    return;
  }
  const auto it = here.byName.find(b);
  if (it == here.byName.end())
    hostProblem("'" + b + "' is not a network interface of this host; its interfaces: " + here.describeNames());
  else if (it->second.v4.empty())
    hostProblem("interface '" + b + "' has no IPv4 address to listen on");
  else if (!it->second.loopback)
    beyondLoopback();
}

/// A two-way run whose particles appear within the fluid kernel's reach of the inlet
/// (cutoff x sigma + r, docs/physics.md §4: the kernel is cut at an open face, not folded
/// back) has the inlet cut the volume and force of every particle as it is inserted: the
/// pressure drop jumps with each insertion (364-700 Pa a window, sigma 2 um inserted at
/// 4 um). Accepted, with a warning naming the numbers.
void checkKernelClearsTheInlet(const YAML::Node& root, ConfigContext& ctx, const pb::DemSetup& dem,
                               const pb::FluidSetup& fl, double inletZ) {
  if (fl.coupling_mode() == pb::COUPLING_MODE_ONE_WAY_FROZEN || !dem.has_insertion() || dem.insertion().total() == 0) return;
  const double sigma = fl.kernel().bandwidth(), cutoff = fl.kernel().cutoff_sigmas(), r = 0.5 * dem.particle_diameter();
  const double reach = cutoff * sigma + r, gap = dem.insertion().plane_z() - inletZ;
  if (!(gap < reach)) return;
  const YAML::Node n = root["dem"]["insertion"]["plane_z"];
  const auto m = n.Mark();
  const std::string where = m.is_null() ? ctx.file + ": " : strformat("%s:%d:%d: ", ctx.file.c_str(), m.line + 1, m.column + 1);
  ctx.warnings.push_back(
      where + strformat("dem.insertion.plane_z: particles are inserted %.4g m from the inlet, within the fluid kernel's "
                        "reach (fluid.kernel.cutoff x bandwidth + radius = %.4g x %.4g + %.4g = %.4g m): the inlet cuts "
                        "the kernel of each particle inserted, which disturbs the pressure drop (docs/physics.md §4); "
                        "insert at least %.4g m downstream of the inlet, or narrow the kernel",
                        gap, cutoff, sigma, r, reach, reach));
}

struct Geometry {
  std::array<double, 3> lo{}, hi{};
  std::string fluidSides, particleSides;
  std::vector<std::array<double, 3>> centres;
  std::vector<double> radii;
};

/// Grains must sit inside the domain and leave throats a particle can pass (docs/case.md).
void checkGrains(ConfigNode& grainsNode, const Geometry& g, double particleDiameter) {
  const size_t n = g.radii.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& c = g.centres[i];
    const double r = g.radii[i];
    const std::string key = strformat("spheres[%zu]", i);
    for (int a = 0; a < 3; ++a) {
      if (c[a] < g.lo[a] || c[a] > g.hi[a]) {
        grainsNode.problem(key, strformat("centre %s lies outside the domain along %c", formatDouble(c[a]).c_str(), "xyz"[a]));
      }
    }
    if (c[2] - r <= g.lo[2] || c[2] + r >= g.hi[2])
      grainsNode.problem(key, "grain cuts the inlet or outlet plane; keep it inside the domain along z");
    // Images across the side faces: mirror images for symmetry planes, shifted copies
    // for periodic sides. The gap to each image must let a particle through.
    for (int a = 0; a < 2; ++a) {
      const double L = g.hi[a] - g.lo[a];
      double gaps[2];
      if (g.fluidSides == "periodic") {
        gaps[0] = gaps[1] = L - 2 * r;
      } else {
        gaps[0] = 2 * (c[a] - g.lo[a]) - 2 * r;
        gaps[1] = 2 * (g.hi[a] - c[a]) - 2 * r;
      }
      for (double gap : gaps)
        if (gap <= particleDiameter)
          grainsNode.problem(key, strformat("the throat between this grain and its image across the %c faces is %s m, "
                                            "not wider than a particle (%s m)",
                                            "xy"[a], formatDouble(gap).c_str(), formatDouble(particleDiameter).c_str()));
    }
    for (size_t j = i + 1; j < n; ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += (c[a] - g.centres[j][a]) * (c[a] - g.centres[j][a]);
      const double gap = std::sqrt(d2) - r - g.radii[j];
      if (gap <= particleDiameter && gap > -1e-30)
        grainsNode.problem(key, strformat("gap to spheres[%zu] is %s m, not wider than a particle", j,
                                          formatDouble(gap).c_str()));
      if (gap <= -1e-30)
        grainsNode.problem(key, strformat("overlaps spheres[%zu]", j));
    }
  }
}

void fillDomain(pb::Domain& d, const Geometry& g) {
  *d.mutable_lo() = toVec3(g.lo);
  *d.mutable_hi() = toVec3(g.hi);
  const bool fper = g.fluidSides == "periodic";
  const bool pper = g.particleSides == "periodic";
  for (int f = 0; f < 4; ++f) {
    d.add_fluid_boundary(fper ? pb::BOUNDARY_KIND_PERIODIC : pb::BOUNDARY_KIND_SYMMETRY);
    d.add_particle_boundary(pper ? pb::BOUNDARY_KIND_PERIODIC : pb::BOUNDARY_KIND_SYMMETRY);
  }
  d.add_fluid_boundary(pb::BOUNDARY_KIND_INLET);
  d.add_fluid_boundary(pb::BOUNDARY_KIND_OUTLET);
  d.add_particle_boundary(pb::BOUNDARY_KIND_INLET);
  d.add_particle_boundary(pb::BOUNDARY_KIND_OUTLET);
}

void fillObstacles(pb::Obstacles& o, const Geometry& g, const std::string& material) {
  o.set_material(material);
  for (size_t i = 0; i < g.radii.size(); ++i) {
    for (int a = 0; a < 3; ++a) o.add_centre(g.centres[i][a]);
    o.add_radius(g.radii[i]);
  }
}

std::string hashInputs(const RunConfig& rc) {
  std::string blob;
  std::string a, b;
  pb::Configure fluid = rc.fluidConfigure, dem = rc.demConfigure;
  // The thread counts are run control, not physics (RunConfig::configHash).
  if (fluid.has_fluid()) fluid.mutable_fluid()->clear_threads();
  if (dem.has_dem()) dem.mutable_dem()->clear_threads();
  fluid.SerializeToString(&a);  // deterministic for our messages (no maps)
  dem.SerializeToString(&b);
  blob += "fluid:" + sha256Hex(a) + "\n";
  blob += "dem:" + sha256Hex(b) + "\n";
  blob += "scheme:" + rc.scheme + "\n";
  blob += "dt_fluid:" + formatDouble(rc.dtFluid) + "\n";
  blob += "dt_dem:" + formatDouble(rc.dtDem) + "\n";
  blob += "seed:" + std::to_string(rc.seed) + "\n";
  return sha256Hex(blob);
}

}  // namespace

RunConfig parseRunConfig(const std::string& yamlText, const std::string& file, HostChecks host) {
  auto ctx = std::make_shared<ConfigContext>();
  ctx->file = file;
  RunConfig rc;
  rc.file = file;
  rc.yamlText = yamlText;
  YAML::Node rootYaml = loadYamlText(yamlText, file);
  if (rootYaml.IsMap() && rootYaml["base"]) {
    // A case over a base (CaseOverrides.hpp): the whole case is validated, and kept as run.
    rootYaml = resolveBase(rootYaml, file, &ctx->origin);
    rc.yamlText = "# " + file + " resolved over its base (the case as run)\n" + emitCase(rootYaml);
  }
  rc.directory = std::filesystem::path(file).parent_path().string();
  if (!rootYaml.IsMap()) throw ConfigError({file + ": expected a mapping of sections at the top level"});

  Geometry geo;
  {
    ConfigNode root(rootYaml, "", ctx);

    // ---- run and time
    {
      ConfigNode run = root.child("run");
      rc.name = run.text("name", std::filesystem::path(file).stem().string());
      const double endTime = run.number("end_time", Range::positive());
      rc.seed = static_cast<uint64_t>(run.integer("seed", 1, 0, kMaxInt));
      ConfigNode time = root.child("time");
      rc.dtFluid = time.number("dt_fluid", Range::positive());
      rc.dtDem = time.number("dt_dem", Range::positive());
      if (rc.dtFluid > 0 && rc.dtDem > 0) {
        rc.substeps = static_cast<uint32_t>(integerRatio(rc.dtFluid, rc.dtDem));
        if (rc.substeps == 0)
          time.problem("dt_dem", strformat("dt_fluid / dt_dem = %s / %s = %s is not an integer; expected dt_dem to "
                                           "divide dt_fluid exactly (docs/physics.md §5)",
                                           formatDouble(rc.dtFluid).c_str(), formatDouble(rc.dtDem).c_str(),
                                           formatDouble(rc.dtFluid / rc.dtDem).c_str()));
        if (endTime > 0 && endTime / rc.dtFluid > static_cast<double>(kMaxInt)) {
          run.problem("end_time", strformat("%s s is %s fluid steps of %s s: the window count overflows; expected at "
                                            "most 2^53 = %lld windows",
                                            formatDouble(endTime).c_str(), formatDouble(endTime / rc.dtFluid).c_str(),
                                            formatDouble(rc.dtFluid).c_str(), static_cast<long long>(kMaxInt)));
        } else if (endTime > 0) {
          rc.windows = integerRatio(endTime, rc.dtFluid);
          if (rc.windows == 0)
            run.problem("end_time", strformat("%s is not a whole number of fluid steps of %s s",
                                              formatDouble(endTime).c_str(), formatDouble(rc.dtFluid).c_str()));
        }
      }
    }

    {
      ConfigNode coupling = root.childOrEmpty("coupling");
      rc.scheme = coupling.choice("scheme", "serial", {"serial", "parallel"});
    }

    // ---- services
    {
      ConfigNode services = root.child("services");
      for (const char* kind : {"fluid", "dem"}) {
        ConfigNode s = services.child(kind);
        ServiceLaunch& l = std::string(kind) == "fluid" ? rc.fluid : rc.dem;
        l.command = s.texts("command");
        if (s.has("command") && l.command.empty()) s.problem("command", "is empty; expected [executable, args...]");
        l.endpoint = s.text("endpoint", "ipc");
        if (l.endpoint != "ipc" && l.endpoint != "tcp" && l.endpoint.rfind("ipc://", 0) != 0 &&
            l.endpoint.rfind("tcp://", 0) != 0)
          s.problem("endpoint", "unknown '" + l.endpoint + "'; expected ipc|tcp|ipc://PATH|tcp://HOST:PORT");
        else if (l.endpoint.rfind("tcp://", 0) == 0 && !isLoopbackTcp(l.endpoint))
          s.warning("endpoint", "'" + l.endpoint + "' listens beyond loopback: other hosts can reach the port (CURVE "
                                "keeps them from talking to the service); 'tcp' binds 127.0.0.1 only");
        if (s.has("launcher")) {
          l.launcher = s.texts("launcher");
          if (l.launcher.empty()) s.problem("launcher", "is empty; expected [executable, args...] put before the command");
          for (const auto& a : l.launcher)
            if (a.empty()) s.problem("launcher", "has an empty argument");
        }
        l.bind = s.text("bind", "");
        if (s.has("bind")) {
          const std::string& b = l.bind;
          if (l.endpoint != "tcp")
            s.problem("bind", "'" + b + "' applies to endpoint: tcp (the orchestrator picks the port), not to endpoint '" +
                                  l.endpoint + "'");
          else if (b.empty() || b.find_first_of(":/* \t[]") != std::string::npos)
            s.problem("bind", "'" + b + "': expected an interface name (eth0) or an IPv4 address (10.1.2.3)");
          else if (b == "0.0.0.0")
            s.problem("bind", "'0.0.0.0' listens everywhere and gives the service no address to connect to; name the "
                              "interface or address that the service's host reaches");
          else
            checkBind(s, b, host);
        }
      }
    }

    {
      ConfigNode cp = root.childOrEmpty("checkpoint");
      // No checkpoints only when asked for in words: 0 used to mean that, silently.
      if (cp.isWord("every_windows", "off")) {
        cp.markUsed("every_windows");
        rc.checkpointEvery = 0;
      } else {
        rc.checkpointEvery = cadence(cp, "every_windows", "every_seconds", 0, 0, rc.dtFluid);
        if (cp.has("every_windows") && !cp.has("every_seconds") && rc.checkpointEvery == 0)
          cp.problem("every_windows", "0 is out of range; expected a number of windows >= 1, or 'off' for a run "
                                      "without periodic checkpoints");
      }
      rc.checkpointKeep = static_cast<uint32_t>(cp.integer("keep", 3, 1, 1000));
    }
    {
      ConfigNode sv = root.childOrEmpty("supervision");
      rc.replyTimeout = sv.number("reply_timeout", 120.0, Range::positive());
      rc.startupTimeout = sv.number("startup_timeout", 30.0, Range::positive());
      rc.maxFailures = static_cast<uint32_t>(sv.integer("max_consecutive_failures", 3, 1, 100));
      rc.shutdownGrace = sv.number("shutdown_grace", 5.0, Range::positive());
    }
    {
      ConfigNode out = root.childOrEmpty("output");
      rc.diagnosticsEvery = cadence(out, "diagnostics_every_windows", "diagnostics_every_seconds", 100, 1, rc.dtFluid);
      rc.snapshotEvery = cadence(out, "snapshot_every_windows", "snapshot_every_seconds", 0, 0, rc.dtFluid);
      rc.progressInterval = out.number("progress_interval", 5.0, Range::positive());
      rc.plots = out.boolean("plots", true);
      if (out.has("picture_times")) rc.pictureTimes = out.numbers("picture_times", Range::nonNegative());
      rc.depositRegionPad = out.number("deposit_region_pad", 0.0, Range::nonNegative());
      rc.geometricVoxel = out.number("porosity_voxel", 0.0, Range::nonNegative());
      // interacting: every live contact (EDEM's notion: a JKR pair within delta_c is a
      // contact); touching: overlap >= 0 only. Deposited uses every live contact either way.
      rc.contactDefinition = out.choice("contact_definition", "interacting", {"interacting", "touching"});
    }

    // ---- geometry shared by both services
    {
      ConfigNode domain = root.child("domain");
      geo.lo = domain.vec3("lo", {0, 0, 0}, Range{});
      geo.hi = domain.vec3("hi");
      for (int a = 0; a < 3; ++a)
        if (!(geo.hi[a] > geo.lo[a]))
          domain.problem("hi", strformat("hi.%c = %s must exceed lo.%c = %s", "xyz"[a], formatDouble(geo.hi[a]).c_str(),
                                         "xyz"[a], formatDouble(geo.lo[a]).c_str()));
      geo.fluidSides = domain.choice("fluid_sides", "symmetry", {"symmetry", "periodic"});
      geo.particleSides = domain.choice("particle_sides", "reflecting", {"reflecting", "periodic"});
    }
    const auto gravity = root.vec3("gravity", {0, 0, 0}, Range{});

    pb::Material particleMat, grainMat, wallMat;
    {
      ConfigNode mats = root.child("materials");
      readDemMaterial(mats.child("particle"), particleMat, "particle");
      readDemMaterial(mats.child("grain"), grainMat, "grain");
      if (mats.has("wall")) readDemMaterial(mats.child("wall"), wallMat, "wall");
      else wallMat = grainMat;
    }

    pb::Configure& fc = rc.fluidConfigure;
    pb::Configure& dc = rc.demConfigure;
    pb::DemSetup& dem = *dc.mutable_dem();
    pb::FluidSetup& fl = *fc.mutable_fluid();

    // ---- DEM section (read first: the particle diameter checks the grains)
    readDemSection(root.child("dem"), geo.lo, geo.hi, rc.dem.command.empty() ? std::string() : rc.dem.command[0], dem);

    // ---- grains
    {
      ConfigNode grains = root.childOrEmpty("grains");
      if (grains.has("spheres")) {
        for (auto& s : grains.list("spheres")) {
          geo.centres.push_back(s.vec3("centre"));
          geo.radii.push_back(s.number("radius", Range::positive()));
        }
      }
      checkGrains(grains, geo, dem.particle_diameter());
    }

    // ---- fluid section (FluidSetupFactory.cpp)
    {
      ConfigNode f = root.child("fluid");
      readFluidSetup(f, dem.particle_diameter(), rc.dtFluid, fl);
      // The lubrication film's viscosity is the fluid's: one value in the case.
      if (dem.contact().lubrication() != "none") {
        if (fl.viscosity() > 0) dem.mutable_contact()->set_lubrication_viscosity(fl.viscosity());
        else root.child("dem").childOrEmpty("contact").problem(
                 "lubrication", "'" + dem.contact().lubrication() + "' needs the fluid's viscosity (fluid.viscosity > 0)");
      }
    }
    checkKernelClearsTheInlet(rootYaml, *ctx, dem, fl, geo.lo[2]);

    // ---- fill the shared parts
    fillDomain(*dem.mutable_domain(), geo);
    fillDomain(*fl.mutable_domain(), geo);
    *dem.mutable_gravity() = toVec3(gravity);
    *fl.mutable_gravity() = toVec3(gravity);
    *dem.mutable_particle_material() = particleMat;
    *dem.mutable_obstacle_material() = grainMat;
    *dem.mutable_wall_material() = wallMat;
    fillObstacles(*dem.mutable_obstacles(), geo, grainMat.name());
    fillObstacles(*fl.mutable_obstacles(), geo, grainMat.name());
    fl.set_particle_diameter(dem.particle_diameter());
    dem.set_seed(rc.seed);
  }  // every ConfigNode reports its unknown keys here
  if (!ctx->problems.empty()) throw ConfigError(ctx->problems);
  rc.warnings = ctx->warnings;

  for (pb::Configure* c : {&rc.fluidConfigure, &rc.demConfigure}) {
    c->set_dt_fluid(rc.dtFluid);
    c->set_dt_dem(rc.dtDem);
    c->set_substeps(rc.substeps);
    c->set_seed(rc.seed);
  }
  rc.configHash = hashInputs(rc);
  return rc;
}

RunConfig loadRunConfig(const std::string& file, HostChecks host) {
  return parseRunConfig(readConfigFile(file), file, host);
}

}  // namespace cfddem::orch
