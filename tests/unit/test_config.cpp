// Config validation: every bad config is refused before anything starts, with a message
// that names the file, the key path, the value and what was expected (issue 2, item 3).
#include <gtest/gtest.h>

#include <ifaddrs.h>
#include <net/if.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <functional>

#include "ConfigNode.hpp"
#include "RunConfig.hpp"
#include "Sweep.hpp"
#include "TestSupport.hpp"
#include "cfddem/common/Strings.hpp"

using namespace cfddem;
using namespace cfddem::orch;

namespace {

std::string baseCase() { return test::sourceDir() + "/tests/integration/cases/mock_base.yaml"; }

struct BadCase {
  const char* name;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> expected;  // substrings of the error message
};

std::string errorFor(const std::vector<std::pair<std::string, std::string>>& overrides, const std::string& tag) {
  test::TempDir dir("config-" + tag);
  const std::string file = dir / "case.yaml";
  test::writeCase(baseCase(), overrides, file);
  try {
    loadRunConfig(file);
  } catch (const ConfigError& e) {
    std::string msg = e.what();
    // Messages carry the file name; normalise it for the expectations below.
    size_t pos;
    while ((pos = msg.find(file)) != std::string::npos) msg.replace(pos, file.size(), "case.yaml");
    return msg;
  }
  return "";
}

const std::vector<BadCase>& badCases() {
  static const std::vector<BadCase> cases = {
      {"missing_end_time", {{"run.end_time", "<delete>"}}, {"run.end_time: missing (required)"}},
      {"negative_end_time", {{"run.end_time", "-1.0"}}, {"run.end_time: -1 is out of range", "> 0"}},
      {"end_time_not_whole_windows", {{"run.end_time", "1.5e-8"}}, {"run.end_time", "not a whole number of fluid steps"}},
      {"end_time_overflows", {{"run.end_time", "1e12"}},
       {"run.end_time: 1e+12 s is 1e+20 fluid steps of 1e-08 s: the window count overflows"}},
      {"checkpoint_every_zero", {{"checkpoint.every_windows", "0"}},
       {"checkpoint.every_windows: 0 is out of range", "or 'off' for a run without periodic checkpoints"}},
      {"dt_ratio_not_integer", {{"time.dt_dem", "3.0e-10"}}, {"time.dt_dem", "is not an integer", "33.3"}},
      {"dt_fluid_not_number", {{"time.dt_fluid", "abc"}}, {"time.dt_fluid: got 'abc'", "expected a number > 0"}},
      {"unknown_scheme", {{"coupling.scheme", "seriall"}}, {"coupling.scheme: unknown 'seriall'; expected serial|parallel"}},
      {"unknown_top_level_key", {{"fluidd", "{density: 1}"}}, {"fluidd: unknown key"}},
      {"misspelt_nested_key", {{"dem.insertion.rat", "5"}}, {"dem.insertion.rat: unknown key; did you mean 'rate'?"}},
      {"missing_command", {{"services.dem.command", "<delete>"}}, {"services.dem.command: missing (required)"}},
      {"empty_command", {{"services.fluid.command", "[]"}}, {"services.fluid.command: is empty"}},
      {"bad_endpoint", {{"services.dem.endpoint", "udp://x"}}, {"services.dem.endpoint: unknown 'udp://x'"}},
      {"empty_launcher", {{"services.fluid.launcher", "[]"}}, {"services.fluid.launcher: is empty"}},
      {"bind_without_tcp", {{"services.fluid.bind", "eth0"}},
       {"services.fluid.bind: 'eth0' applies to endpoint: tcp", "not to endpoint 'ipc'"}},
      {"bind_wildcard", {{"services.fluid.endpoint", "tcp"}, {"services.fluid.bind", "0.0.0.0"}},
       {"services.fluid.bind: '0.0.0.0' listens everywhere"}},
      {"bind_with_port", {{"services.fluid.endpoint", "tcp"}, {"services.fluid.bind", "10.0.0.1:5555"}},
       {"services.fluid.bind: '10.0.0.1:5555': expected an interface name (eth0) or an IPv4 address"}},
      {"keep_zero", {{"checkpoint.keep", "0"}}, {"checkpoint.keep: 0 is out of range", "[1, 1000]"}},
      {"every_not_integer", {{"checkpoint.every_windows", "2.5"}}, {"checkpoint.every_windows: got '2.5'", "an integer"}},
      {"poisson_out_of_range", {{"materials.particle.poisson_ratio", "0.7"}},
       {"materials.particle.poisson_ratio: 0.7 is out of range"}},
      {"missing_density", {{"materials.grain.density", "<delete>"}}, {"materials.grain.density: missing (required)"}},
      {"short_vector", {{"domain.hi", "[1.0e-5, 2.0e-5]"}}, {"domain.hi: has 2 entries; expected [x, y, z]"}},
      {"hi_below_lo", {{"domain.lo", "[0.0, 3.0e-5, 0.0]"}}, {"domain.hi: hi.y = 2e-05 must exceed lo.y = 3e-05"}},
      {"throat_too_narrow", {{"grains.spheres", "[{centre: [10.0e-6, 10.0e-6, 30.0e-6], radius: 9.7e-6}]"}},
       {"grains.spheres[0]", "throat", "not wider than a particle"}},
      {"grain_outside", {{"grains.spheres", "[{centre: [10.0e-6, 10.0e-6, 90.0e-6], radius: 4.0e-6}]"}},
       {"grains.spheres[0]", "outside the domain along z"}},
      {"zero_viscosity", {{"fluid.viscosity", "0"}}, {"fluid.viscosity: 0 is out of range; expected a number > 0"}},
      {"one_cell", {{"fluid.grid.nx", "1"}}, {"fluid.grid.nx: 1 is out of range"}},
      {"unknown_rolling_model", {{"dem.contact", "{rolling: cdtt}"}},
       {"dem.contact.rolling: unknown 'cdtt'; expected none|cdt|cdt_relative|epsd|epsd2"}},
      {"parameter_not_taken", {{"dem.particle_particle.rolling_damping", "0.5"}},
       {"dem.particle_particle.rolling_damping: is not taken by the contact law normal=jkr", "rolling=epsd take it"}},
      {"unknown_rolling_load", {{"dem.contact", "{rolling_load: netto}"}},
       {"dem.contact.rolling_load: unknown 'netto'; expected net|repulsive|pulloff_offset"}},
      {"unknown_sliding_load", {{"dem.contact", "{sliding_load: fcrit}"}},
       {"dem.contact.sliding_load: unknown 'fcrit'; expected net|repulsive|pulloff_offset"}},
      {"unknown_jkr_variant", {{"dem.contact", "{jkr_variant: lammps}"}},
       {"dem.contact.jkr_variant: unknown 'lammps'; expected hysteretic|edem"}},
      {"jkr_variant_without_jkr", {{"dem.contact", "{normal: hertz, jkr_variant: edem}"}},
       {"dem.contact.jkr_variant: is not taken by the contact law normal=hertz", "only normal=jkr take it"}},
      {"sliding_load_without_tangential", {{"dem.contact", "{tangential: none, sliding_load: net}"}},
       {"dem.contact.sliding_load: is not taken by the contact law", "only tangential=mindlin take it"}},
      {"rolling_needs_tangential", {{"dem.contact", "{rolling: epsd2, tangential: none}"}},
       {"dem.contact.rolling: 'epsd2' needs a tangential model, but contact.tangential is 'none'"}},
      {"cohesion_energy_without_cohesion", {{"dem.particle_particle.cohesion_energy_density", "1.0e6"}},
       {"dem.particle_particle.cohesion_energy_density: is taken only with dem.contact.cohesion sjkr|sjkr2"}},
      {"unknown_cohesion", {{"dem.contact", "{normal: hertz, cohesion: jkr}"}},
       {"dem.contact.cohesion: unknown 'jkr'; expected none|sjkr|sjkr2"}},
      {"cohesion_on_jkr", {{"dem.contact", "{cohesion: sjkr}"}},
       {"dem.contact.cohesion: is not taken by the contact law normal=jkr, damping=hertz_mindlin, tangential=mindlin, "
        "rolling=cdt; only normal=hertz take it"}},
      {"cohesion_energy_missing",
       {{"dem.contact", "{normal: hertz, cohesion: sjkr, rolling: none}"},
        {"dem.particle_particle", "{restitution: 0.1, sliding_friction: 2.0}"},
        {"dem.particle_grain", "{restitution: 0.1, sliding_friction: 2.0, cohesion_energy_density: 1.0e6}"}},
       {"dem.particle_particle.cohesion_energy_density: missing (required)"}},
      {"unknown_lubrication", {{"dem.contact", "{lubrication: stokes}"}},
       {"dem.contact.lubrication: unknown 'stokes'; expected none|reynolds"}},
      {"lubrication_gaps_missing", {{"dem.contact", "{lubrication: reynolds}"}},
       {"dem.contact.lubrication_min_gap: missing (required)", "dem.contact.lubrication_max_gap: missing (required)"}},
      {"lubrication_zero_min_gap", {{"dem.contact", "{lubrication: reynolds, lubrication_min_gap: 0, lubrication_max_gap: 1.0e-7}"}},
       {"dem.contact.lubrication_min_gap: 0 is out of range; expected a number > 0"}},
      {"lubrication_negative_min_gap",
       {{"dem.contact", "{lubrication: reynolds, lubrication_min_gap: -1.0e-9, lubrication_max_gap: 1.0e-7}"}},
       {"dem.contact.lubrication_min_gap: -1e-09 is out of range"}},
      {"lubrication_max_below_min",
       {{"dem.contact", "{lubrication: reynolds, lubrication_min_gap: 1.0e-8, lubrication_max_gap: 5.0e-9}"}},
       {"dem.contact.lubrication_max_gap: 5e-09 m is not above lubrication_min_gap 1e-08 m; expected h_max > h_min"}},
      {"lubrication_gap_without_lubrication", {{"dem.contact.lubrication_min_gap", "1.0e-9"}},
       {"dem.contact.lubrication_min_gap: is not taken by the contact law", "only lubrication=reynolds take it"}},
      {"lubrication_without_viscosity",
       {{"dem.contact", "{lubrication: reynolds, lubrication_min_gap: 1.0e-9, lubrication_max_gap: 1.0e-7}"},
        {"fluid.viscosity", "<delete>"}},
       {"fluid.viscosity: missing (required)", "dem.contact.lubrication: 'reynolds' needs the fluid's viscosity"}},
      {"unknown_rolling_adhesion", {{"dem.contact", "{rolling_adhesion: jkr}"}},
       {"dem.contact.rolling_adhesion: unknown 'jkr'; expected none|dominik_tielens"}},
      {"rolling_adhesion_negative_xi",
       {{"dem.contact", "{rolling_adhesion: dominik_tielens, critical_rolling_displacement: -1.0e-9}"}},
       {"dem.contact.critical_rolling_displacement: -1e-09 is out of range; expected a number > 0"}},
      {"rolling_adhesion_without_rolling",
       {{"dem.contact", "{rolling: none, rolling_adhesion: dominik_tielens, critical_rolling_displacement: 1.0e-9}"}},
       {"dem.contact.rolling_adhesion: 'dominik_tielens' needs a rolling model, but contact.rolling is 'none'"}},
      {"rolling_adhesion_without_adhesion",
       {{"dem.contact", "{normal: hertz, rolling_adhesion: dominik_tielens, critical_rolling_displacement: 1.0e-9}"}},
       {"dem.contact.rolling_adhesion: 'dominik_tielens' needs a cohesive normal model (its pull-off force): normal "
        "jkr, not 'hertz'"}},
      {"lubrication_on_liggghts",
       {{"services.dem.command", "[dem_liggghts]"},
        {"dem.contact", "{normal: hertz, lubrication: reynolds, lubrication_min_gap: 1.0e-9, lubrication_max_gap: 1.0e-7}"}},
       {"dem.contact.lubrication: 'reynolds' is not implemented by dem_liggghts (it implements none;"}},
      {"zero_restitution", {{"dem.particle_particle.restitution", "0"}},
       {"dem.particle_particle.restitution: 0 is out of range", "(0, 1]"}},
      {"insertion_ends_early", {{"dem.insertion.start_time", "5.0e-6"}}, {"dem.insertion.end_time: ends before start_time"}},
      {"unknown_drag_law", {{"fluid.drag", "{law: ergun}"}},
       {"fluid.drag.law: unknown 'ergun'; expected stokes|schiller_naumann|gidaspow|di_felice"}},
      {"drag_parameter_of_another_law", {{"fluid.drag", "{law: schiller_naumann, switch: 0.7}"}},
       {"fluid.drag.switch: not a parameter of drag law schiller_naumann; it takes coefficient, exponent"}},
      {"drag_parameter_out_of_range", {{"fluid.drag", "{law: gidaspow, switch: 1.5}"}},
       {"fluid.drag.switch: 1.5 is out of range", "(0, 1)"}},
      {"uniform_but_stretched", {{"fluid.grid.stretch_kind", "uniform"}, {"fluid.grid.stretch_z", "2"}},
       {"fluid.grid.stretch_z: 2 with stretch_kind uniform"}},
      {"timeout_not_number", {{"supervision.reply_timeout", "fast"}}, {"supervision.reply_timeout: got 'fast'"}},
      {"bad_boolean", {{"output.plots", "maybe"}}, {"output.plots: got 'maybe'; expected true or false"}},
      {"vector_as_scalar", {{"dem.insertion.velocity", "0.5"}}, {"dem.insertion.velocity: got '0.5'; expected a list"}},
      {"section_not_mapping", {{"fluid", "5"}}, {"fluid: expected a mapping of keys, got '5'"}},
      {"insertion_plane_outside", {{"dem.insertion.plane_z", "7.0e-5"}}, {"dem.insertion.plane_z", "not lie inside"}},
      {"unknown_fluid_sides", {{"domain.fluid_sides", "open"}}, {"domain.fluid_sides: unknown 'open'; expected symmetry|periodic"}},
      {"unknown_contact_definition", {{"output.contact_definition", "overlapping"}},
       {"output.contact_definition: unknown 'overlapping'; expected interacting|touching"}},
      {"unknown_coupling_mode", {{"fluid.coupling_mode", "one_way"}},
       {"fluid.coupling_mode: unknown 'one_way'; expected two_way|one_way_frozen"}},
      {"spinup_two_way_bad_dt", {{"fluid.coupling_mode", "two_way"}, {"fluid.spinup", "{dt: -1.0e-7}"}},
       {"fluid.spinup.dt: -1e-07 is out of range"}},
      {"spinup_tolerance_out_of_range", {{"fluid.coupling_mode", "one_way_frozen"}, {"fluid.spinup", "{tolerance: 0}"}},
       {"fluid.spinup.tolerance: 0 is out of range"}},
      {"unknown_particle_forces", {{"fluid.particle_forces", "viscous"}},
       {"fluid.particle_forces: unknown 'viscous'; expected pressure|pressure_and_viscous"}},
      {"pressure_guess_order_too_high", {{"fluid.solver.pressure_guess_order", "3"}},
       {"fluid.solver.pressure_guess_order: 3 is out of range"}},
      {"cadence_in_windows_and_seconds", {{"output.diagnostics_every_seconds", "1.0e-7"}},
       {"output.diagnostics_every_seconds: is given beside diagnostics_every_windows; expected one of the two"}},
      {"cadence_not_a_whole_number_of_steps",
       {{"checkpoint.every_windows", "<delete>"}, {"checkpoint.every_seconds", "1.5e-8"}},
       {"checkpoint.every_seconds: 1.5e-08 s is not a whole number of fluid steps of 1e-08 s"}},
      {"cadence_seconds_negative", {{"output.snapshot_every_windows", "<delete>"}, {"output.snapshot_every_seconds", "-1.0e-6"}},
       {"output.snapshot_every_seconds: -1e-06 is out of range"}},
  };
  return cases;
}

class BadConfig : public ::testing::TestWithParam<size_t> {};

}  // namespace

TEST_P(BadConfig, IsRefusedNamingTheKey) {
  const BadCase& c = badCases()[GetParam()];
  const std::string msg = errorFor(c.overrides, c.name);
  ASSERT_FALSE(msg.empty()) << c.name << ": the config was accepted";
  for (const auto& e : c.expected) EXPECT_NE(msg.find(e), std::string::npos) << c.name << ": '" << e << "' not in\n" << msg;
  EXPECT_NE(msg.find("case.yaml:"), std::string::npos) << "message does not name the file:\n" << msg;
}

INSTANTIATE_TEST_SUITE_P(AllCases, BadConfig, ::testing::Range<size_t>(0, badCases().size()),
                         [](const ::testing::TestParamInfo<size_t>& i) { return std::string(badCases()[i.param].name); });

TEST(Config, AllProblemsAreReportedAtOnce) {
  const std::string msg = errorFor({{"coupling.scheme", "x"}, {"fluid.viscosity", "-1"}, {"checkpoint.keep", "0"}}, "multi");
  EXPECT_NE(msg.find("3 problems"), std::string::npos) << msg;
}

TEST(Config, YamlSyntaxErrorNamesTheLine) {
  test::TempDir dir("config-syntax");
  const std::string file = dir / "bad.yaml";
  {
    std::ofstream out(file);
    out << "run:\n  name: x\n  end_time: [1, 2\n";
  }
  try {
    loadRunConfig(file);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  }
}

namespace {
std::string configErrorOf(const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Inputs are bounded before a byte is parsed (README, "Limits"): a config or sweep file
// that is not a regular file (/dev/zero used to be read for ever, 4.2 GB after 8 s; a FIFO
// would block) or that is larger than 1 MiB (a 50 MB one took 14 s and 2.5 GB) is refused
// naming the file and what was expected. A file of exactly the limit is read.
TEST(Config, NonRegularOrOversizedInputIsRefusedBeforeParsing) {
  test::TempDir dir("config-limits");
  ASSERT_EQ(::mkfifo((dir / "fifo.yaml").c_str(), 0600), 0);
  for (const auto& [file, what] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "/dev/zero: is a character device; expected a YAML file"},
           {dir / "fifo.yaml", "fifo.yaml: is a FIFO; expected a YAML file"},
           {dir.path(), ": is a directory; expected a YAML file"}}) {
    SCOPED_TRACE(file);
    EXPECT_NE(configErrorOf([&] { loadRunConfig(file); }).find(what), std::string::npos);
    EXPECT_NE(configErrorOf([&] { loadSweepConfig(file); }).find(what), std::string::npos);
  }
  // The mock base case padded with comments to the limit, and one byte more.
  const std::string base = readFile(baseCase());
  std::string atLimit = base;
  while (atLimit.size() < kMaxConfigBytes) atLimit += std::string(std::min<size_t>(79, kMaxConfigBytes - atLimit.size() - 1), '#') + "\n";
  ASSERT_EQ(atLimit.size(), kMaxConfigBytes);
  writeFile(dir / "at_limit.yaml", atLimit);
  EXPECT_NO_THROW(loadRunConfig(dir / "at_limit.yaml"));
  writeFile(dir / "over.yaml", atLimit + "#");
  const std::string msg = configErrorOf([&] { loadRunConfig(dir / "over.yaml"); });
  EXPECT_NE(msg.find("over.yaml: 1048577 bytes; a configuration or sweep file holds at most 1048576 bytes"),
            std::string::npos)
      << msg;
  EXPECT_NE(configErrorOf([&] { loadSweepConfig(dir / "over.yaml"); }).find("holds at most 1048576 bytes"),
            std::string::npos);
  EXPECT_NE(configErrorOf([&] { parseRunConfig(atLimit + "#", "text.yaml"); }).find("text.yaml: 1048577 bytes"),
            std::string::npos);
}

// What YAML::Load would drop or cut without a word: a second document ('---' and more keys
// after the first document) and a NUL byte ('seed: 2024\0 0601' read as seed 2024, the same
// config hash as 'seed: 2024'); any other control byte. Each refused naming line and column.
TEST(Config, SecondDocumentAndControlBytesAreRefused) {
  const std::string base = readFile(baseCase());
  const std::string secondDoc = base + "---\nrun: {seed: 7}\n";
  const std::string lines = std::to_string(std::count(base.begin(), base.end(), '\n') + 1);
  std::string msg = configErrorOf([&] { parseRunConfig(secondDoc, "two.yaml"); });
  EXPECT_NE(msg.find("two.yaml:" + lines + ":1: a second YAML document begins here"), std::string::npos) << msg;
  // A leading '---' before the one document, and a closing '...', are fine.
  EXPECT_NO_THROW(parseRunConfig("---\n" + base + "...\n", "one.yaml"));
  const size_t at = base.find("seed: 12345");
  ASSERT_NE(at, std::string::npos);
  const size_t line = static_cast<size_t>(std::count(base.begin(), base.begin() + static_cast<long>(at), '\n') + 1);
  const size_t column = at - (base.rfind('\n', at) + 1) + 1;  // of the key
  // Both used to be read as seed 12345, with the hash of 'seed: 12345'.
  for (const std::string value : {std::string("\"12345\0 0601\"", 13), std::string("12345\0" "0601", 10)}) {
    std::string nul = base;
    nul.replace(at, 11, "seed: " + value);
    msg = configErrorOf([&] { parseRunConfig(nul, "nul.yaml"); });
    const size_t nulColumn = column + 6 + value.find('\0');
    EXPECT_NE(msg.find(strformat("nul.yaml:%zu:%zu: a NUL byte (\\0) in the text", line, nulColumn)), std::string::npos)
        << msg;
  }
  std::string bell = base;
  bell.replace(bell.find("mock_base"), 9, "mock\x07" "base");
  msg = configErrorOf([&] { parseRunConfig(bell, "bell.yaml"); });
  EXPECT_NE(msg.find("the control byte 0x07 in the text"), std::string::npos) << msg;
  // Tabs, CR LF line ends and UTF-8 stay accepted.
  std::string crlf;
  for (char c : base) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_NO_THROW(parseRunConfig(crlf, "crlf.yaml"));
  EXPECT_NO_THROW(parseRunConfig(base + "# \u03bc_r, tab:\t.\n", "utf8.yaml"));
}

TEST(Config, ValidCaseBuildsBothSetups) {
  const RunConfig rc = loadRunConfig(baseCase());
  EXPECT_EQ(rc.substeps, 100u);
  EXPECT_EQ(rc.windows, 600u);
  EXPECT_EQ(rc.scheme, "serial");
  EXPECT_TRUE(rc.demConfigure.has_dem());
  EXPECT_TRUE(rc.fluidConfigure.has_fluid());
  EXPECT_DOUBLE_EQ(rc.demConfigure.dem().particle_material().density(), 1451.0);
  EXPECT_DOUBLE_EQ(rc.fluidConfigure.fluid().viscosity(), 1.467e-3);
  EXPECT_EQ(rc.demConfigure.dem().obstacles().radius_size(), 1);
  EXPECT_EQ(rc.fluidConfigure.fluid().domain().fluid_boundary_size(), 6);
  EXPECT_EQ(rc.demConfigure.dem().contact().normal(), "jkr");
  EXPECT_EQ(rc.configHash.size(), 64u);
}

TEST(Config, CouplingModeAndContactDefinitionDefaultsAndChoices) {
  const RunConfig base = loadRunConfig(baseCase());
  EXPECT_EQ(base.fluidConfigure.fluid().coupling_mode(), v1::COUPLING_MODE_TWO_WAY);
  EXPECT_EQ(base.fluidConfigure.fluid().spinup_max_steps(), 0u);
  EXPECT_EQ(base.contactDefinition, "interacting");
  test::TempDir dir("config-oneway");
  test::writeCase(baseCase(),
                  {{"fluid.coupling_mode", "one_way_frozen"}, {"fluid.spinup", "{max_steps: 300}"},
                   {"output.contact_definition", "touching"}},
                  dir / "oneway.yaml");
  const RunConfig rc = loadRunConfig(dir / "oneway.yaml");
  const auto& f = rc.fluidConfigure.fluid();
  EXPECT_EQ(f.coupling_mode(), v1::COUPLING_MODE_ONE_WAY_FROZEN);
  EXPECT_EQ(f.spinup_max_steps(), 300u);
  EXPECT_DOUBLE_EQ(f.spinup_tolerance(), 1e-7);          // the factory's default
  EXPECT_DOUBLE_EQ(f.spinup_dt(), rc.fluidConfigure.dt_fluid());  // default: dt_fluid
  EXPECT_EQ(rc.contactDefinition, "touching");
  // The coupling mode determines the simulated states: it is in the config hash.
  EXPECT_NE(rc.configHash, base.configHash);
}

TEST(Config, HashFollowsPhysicsNotRunControl) {
  test::TempDir dir("config-hash");
  const RunConfig base = loadRunConfig(baseCase());
  auto hashWith = [&](std::vector<std::pair<std::string, std::string>> o, const std::string& name) {
    test::writeCase(baseCase(), o, dir / name);
    return loadRunConfig(dir / name).configHash;
  };
  EXPECT_EQ(hashWith({{"run.end_time", "1.0e-5"}, {"checkpoint.every_windows", "50"}, {"output.progress_interval", "3"}}, "a.yaml"),
            base.configHash);
  EXPECT_NE(hashWith({{"fluid.viscosity", "1.467"}}, "b.yaml"), base.configHash);
  EXPECT_NE(hashWith({{"run.seed", "7"}}, "c.yaml"), base.configHash);
  EXPECT_NE(hashWith({{"coupling.scheme", "parallel"}}, "d.yaml"), base.configHash);
  // The thread counts are run control (the states are the same bits for every count): a
  // run resumes on another count without --force.
  test::writeCase(baseCase(), {{"fluid.solver.threads", "2"}, {"dem.threads", "2"}}, dir / "e.yaml");
  const RunConfig threads = loadRunConfig(dir / "e.yaml");
  ASSERT_EQ(threads.fluidConfigure.fluid().threads(), 2u);
  ASSERT_EQ(threads.demConfigure.dem().threads(), 2u);
  EXPECT_EQ(threads.configHash, base.configHash);
  EXPECT_TRUE(threads.matchesHash(base.configHash));
}

TEST(Config, ShippedConfigsAreValid) {
  for (const char* f : {"mock_quick.yaml"}) {
    EXPECT_NO_THROW(loadRunConfig(test::sourceDir() + "/configs/" + f)) << f;
  }
}

TEST(Config, LiggghtsStudyConfigSwapsOnlyTheEngineAndTheModels) {
  // configs/study_quick_liggghts.yaml (issue 12): hertz + sjkr + cdt, dem_liggghts; the rest
  // of the setup is study_quick's, so the fluid setup is the same message.
  const RunConfig q = loadRunConfig(test::sourceDir() + "/configs/study_quick.yaml");
  const RunConfig l = loadRunConfig(test::sourceDir() + "/configs/study_quick_liggghts.yaml");
  const auto& c = l.demConfigure.dem().contact();
  EXPECT_EQ(c.normal(), "hertz");
  EXPECT_EQ(c.cohesion(), "sjkr");
  EXPECT_EQ(c.rolling(), "cdt");
  EXPECT_DOUBLE_EQ(l.demConfigure.dem().particle_particle().cohesion_energy_density(), 7.98e6);
  EXPECT_DOUBLE_EQ(l.demConfigure.dem().particle_obstacle().cohesion_energy_density(), 1.32e7);
  EXPECT_EQ(l.fluidConfigure.SerializeAsString(), q.fluidConfigure.SerializeAsString());
  v1::Configure a = l.demConfigure, b = q.demConfigure;
  a.mutable_dem()->clear_contact();
  b.mutable_dem()->clear_contact();
  for (auto* m : {&a, &b}) {
    m->mutable_dem()->clear_particle_particle();
    m->mutable_dem()->clear_particle_obstacle();
    m->mutable_dem()->clear_particle_wall();
  }
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString()) << "only the contact models differ";
  // Without a cohesion model nothing new is set: the setups of existing cases are unchanged.
  EXPECT_TRUE(q.demConfigure.dem().contact().cohesion().empty());
  EXPECT_EQ(q.demConfigure.dem().particle_particle().cohesion_energy_density(), 0.0);
}

TEST(Config, ContactParametersComeFromTheRegistry) {
  // epsd takes rolling_damping (default 0.3 in dem_service/models/ContactRegistry.cpp);
  // the case does not give it, so the factory writes the registry's default.
  test::TempDir dir("config-epsd");
  const std::string file = dir / "case.yaml";
  test::writeCase(baseCase(), {{"dem.contact", "{rolling: epsd}"}}, file);
  const RunConfig rc = loadRunConfig(file);
  EXPECT_EQ(rc.demConfigure.dem().contact().rolling(), "epsd");
  EXPECT_DOUBLE_EQ(rc.demConfigure.dem().particle_particle().rolling_damping(), 0.3);
  EXPECT_DOUBLE_EQ(rc.demConfigure.dem().contact().rolling_rest_threshold(), 0.0) << "not taken by epsd";
  // Without damping, restitution is not taken: given in the case, it is refused.
  const std::string msg = errorFor({{"dem.contact", "{damping: none}"}}, "no-damping");
  EXPECT_NE(msg.find("dem.particle_particle.restitution: is not taken by the contact law"), std::string::npos) << msg;
  EXPECT_NE(msg.find("damping=hertz_mindlin take it"), std::string::npos) << msg;
}

TEST(Config, ContactOptionsDefaultToEdemsChoices) {
  // dem.contact.rolling_load / sliding_load / jkr_variant not given: the registry defaults,
  // EDEM's (rolling net, sliding repulsive, JKR edem; dem_service/models/ContactRegistry.cpp).
  const RunConfig rc = loadRunConfig(baseCase());
  const auto& c = rc.demConfigure.dem().contact();
  EXPECT_EQ(c.rolling_load(), "net");
  EXPECT_EQ(c.sliding_load(), "repulsive");
  EXPECT_EQ(c.jkr_variant(), "edem");
  test::TempDir dir("config-options");
  const std::string file = dir / "case.yaml";
  test::writeCase(baseCase(),
                  {{"dem.contact", "{rolling_load: pulloff_offset, sliding_load: net, jkr_variant: hysteretic}"}}, file);
  const RunConfig given = loadRunConfig(file);
  const auto& g = given.demConfigure.dem().contact();
  EXPECT_EQ(g.rolling_load(), "pulloff_offset");
  EXPECT_EQ(g.sliding_load(), "net");
  EXPECT_EQ(g.jkr_variant(), "hysteretic");
}

TEST(Config, StudyConfigsUseEdemsChoices) {
  for (const char* f : {"study.yaml", "study_quick.yaml", "study_printed_viscosity.yaml"}) {
    const RunConfig rc = loadRunConfig(test::sourceDir() + "/configs/" + f);
    const auto& c = rc.demConfigure.dem().contact();
    EXPECT_EQ(c.rolling_load(), "net") << f;
    EXPECT_EQ(c.sliding_load(), "repulsive") << f;
    EXPECT_EQ(c.jkr_variant(), "edem") << f;
    // Issue 10: the particle phase starts in the developed flow (a spin-up at configure), and
    // the insertion plane lies beyond the kernel's reach from the inlet face.
    EXPECT_GT(rc.fluidConfigure.fluid().spinup_max_steps(), 0u) << f;
    const auto& k = rc.fluidConfigure.fluid().kernel();
    EXPECT_GE(rc.demConfigure.dem().insertion().plane_z(),
              k.cutoff_sigmas() * k.bandwidth() + 0.5 * rc.demConfigure.dem().particle_diameter())
        << f;
  }
}

// The drag law's parameters travel by name, every one of them (defaults from the drag
// registry included) and in the registry's order, so the config hash is deterministic.
TEST(Config, DragParametersAreSentByNameInRegistryOrder) {
  test::TempDir dir("config-drag");
  const std::string file = dir / "case.yaml";
  test::writeCase(baseCase(), {{"fluid.drag", "{wen_yu_exponent: 0.7, law: gidaspow}"}}, file);
  const RunConfig rc = loadRunConfig(file);
  const auto& drag = rc.fluidConfigure.fluid().drag();
  EXPECT_EQ(drag.law(), "gidaspow");
  ASSERT_EQ(drag.parameters_size(), 3);
  EXPECT_EQ(drag.parameters(0).name(), "switch");
  EXPECT_EQ(drag.parameters(0).value(), 0.8);
  EXPECT_EQ(drag.parameters(1).name(), "wen_yu_coefficient");
  EXPECT_EQ(drag.parameters(1).value(), 0.15);
  EXPECT_EQ(drag.parameters(2).name(), "wen_yu_exponent");
  EXPECT_EQ(drag.parameters(2).value(), 0.7);
  test::writeCase(baseCase(), {{"fluid.drag", "{law: stokes}"}}, file);
  EXPECT_EQ(loadRunConfig(file).fluidConfigure.fluid().drag().parameters_size(), 0);
}

namespace {

/// The base case's text with `insert` placed after the first line that starts with `after`.
std::string baseWithLine(const std::string& after, const std::string& insert) {
  std::string text = readFile(baseCase());
  const size_t at = text.find("\n" + after);
  EXPECT_NE(at, std::string::npos) << after;
  const size_t eol = text.find('\n', at + 1);
  text.insert(eol + 1, insert);
  return text;
}

std::string errorForText(const std::string& text) {
  try {
    parseRunConfig(text, "case.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// yaml-cpp keeps the first of two equal keys silently (issue 13, item 3): the loader
// refuses them, naming the key path and both places.
TEST(Config, DuplicateKeyInOneMappingIsRefusedWithBothLines) {
  // time: is at line 7 of mock_base.yaml, dt_fluid at 8:3; the copy goes in at line 10.
  const std::string msg = errorForText(baseWithLine("  dt_dem:", "  dt_fluid: 2.0e-8\n"));
  ASSERT_FALSE(msg.empty()) << "a duplicate dt_fluid was accepted";
  EXPECT_NE(msg.find("case.yaml:10:3: time.dt_fluid: duplicate key 'dt_fluid'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("first given at case.yaml:8:3"), std::string::npos) << msg;
}

TEST(Config, DuplicateSectionIsRefusedWithBothLines) {
  const std::string msg = errorForText(readFile(baseCase()) + "time:\n  dt_fluid: 2.0e-8\n  dt_dem: 1.0e-10\n");
  ASSERT_FALSE(msg.empty()) << "a second time: section was accepted";
  EXPECT_NE(msg.find(": time: duplicate key 'time'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("first given at case.yaml:7:1"), std::string::npos) << msg;
}

TEST(Config, DuplicateKeysAreFoundInFlowMappingsAndLists) {
  const auto d = duplicateKeys("a: {x: 1, y: 2, x: 3}\nb:\n  - {k: 1}\n  - {k: 1, k: 2}\nc: [1, 1]\nk: 1\n", "f.yaml");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NE(d[0].find("f.yaml:1:17: a.x: duplicate key 'x'; it is first given at f.yaml:1:5"), std::string::npos) << d[0];
  EXPECT_NE(d[1].find("f.yaml:4:12: b[1].k: duplicate key 'k'"), std::string::npos) << d[1];
  // Equal keys in different mappings, equal list items and anchors used twice are fine.
  EXPECT_TRUE(duplicateKeys("a: &m {x: 1}\nb: *m\nc: *m\nd: {? [1, 2] : 1, ? [1, 2] : 2}\n", "f.yaml").empty());
}

TEST(Config, DuplicateKeyInASweepFileIsRefused) {
  test::TempDir dir("config-dup-sweep");
  const std::string file = dir / "sweep.yaml";
  {
    std::ofstream out(file);
    out << "sweep:\n  base: " << baseCase() << "\n  mu_r_pp: [0.1]\n  mu_r_pm: [0.1]\n  mu_r_pp: [3.0]\n";
  }
  try {
    loadYamlFile(file);
    FAIL() << "a duplicate mu_r_pp was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file + ":5:3: sweep.mu_r_pp: duplicate key 'mu_r_pp'"), std::string::npos)
        << e.what();
  }
}

// checkpoint.every_windows: 0 used to disable checkpoints silently (issue 13, item 9): it
// is refused (BadConfig.checkpoint_every_zero) and `off` says so in words.
TEST(Config, CheckpointsOffIsExplicit) {
  test::TempDir dir("config-cp-off");
  test::writeCase(baseCase(), {{"checkpoint.every_windows", "off"}}, dir / "off.yaml");
  EXPECT_EQ(loadRunConfig(dir / "off.yaml").checkpointEvery, 0u);
  EXPECT_EQ(loadRunConfig(baseCase()).checkpointEvery, 200u);
  EXPECT_EQ(loadRunConfig(test::sourceDir() + "/configs/deposition_fast.yaml").checkpointEvery, 0u);
  const std::string msg = errorFor({{"checkpoint.every_windows", "never"}}, "cp-never");
  EXPECT_NE(msg.find("checkpoint.every_windows: got 'never'"), std::string::npos) << msg;
}

// Cadences in simulated seconds: the same output times at any window.
TEST(Config, CadencesMayBeGivenInSimulatedSeconds) {
  test::TempDir dir("config-cadence");
  const std::vector<std::pair<std::string, std::string>> seconds = {
      {"checkpoint.every_windows", "<delete>"},          {"checkpoint.every_seconds", "2.0e-6"},
      {"output.diagnostics_every_windows", "<delete>"}, {"output.diagnostics_every_seconds", "1.0e-7"},
      {"output.snapshot_every_windows", "<delete>"},    {"output.snapshot_every_seconds", "2.0e-6"}};
  test::writeCase(baseCase(), seconds, dir / "s.yaml");
  const RunConfig a = loadRunConfig(dir / "s.yaml");
  const RunConfig windows = loadRunConfig(baseCase());
  EXPECT_EQ(a.checkpointEvery, windows.checkpointEvery);
  EXPECT_EQ(a.diagnosticsEvery, windows.diagnosticsEvery);
  EXPECT_EQ(a.snapshotEvery, windows.snapshotEvery);
  // A window ten times longer: a tenth of the windows, the same simulated times.
  auto longer = seconds;
  longer.push_back({"time.dt_fluid", "1.0e-7"});
  longer.push_back({"run.end_time", "1.0e-5"});
  test::writeCase(baseCase(), longer, dir / "l.yaml");
  const RunConfig b = loadRunConfig(dir / "l.yaml");
  EXPECT_EQ(b.checkpointEvery * 10, windows.checkpointEvery);
  EXPECT_EQ(b.diagnosticsEvery * 10, windows.diagnosticsEvery);
  EXPECT_EQ(b.snapshotEvery * 10, windows.snapshotEvery);
}

// dem.insertion.total far above what the insertion places (issue 13, item 9): accepted,
// with a warning naming the key and the bound from the insertion's own schedule and rule.
TEST(Config, InsertionTotalAboveTheScheduleWarns) {
  EXPECT_TRUE(loadRunConfig(baseCase()).warnings.empty()) << "total 200 = rate 5e7 * 4e-6 s: no warning";
  test::TempDir dir("config-total");
  test::writeCase(baseCase(), {{"dem.insertion.total", "1e12"}}, dir / "many.yaml");
  const RunConfig rc = loadRunConfig(dir / "many.yaml");
  ASSERT_EQ(rc.warnings.size(), 1u);
  const std::string& w = rc.warnings[0];
  EXPECT_NE(w.find("many.yaml:"), std::string::npos) << w;
  EXPECT_NE(w.find("dem.insertion.total: 1e+12 particles can never be inserted"), std::string::npos) << w;
  EXPECT_NE(w.find("schedules 200"), std::string::npos) << w;
  // 19 um square of centres 1.1 um apart: at most (20.1 um)^2 * 2 / (sqrt 3 * (1.1 um)^2) = 385.
  EXPECT_NE(w.find("at most 385 at a time"), std::string::npos) << w;
  EXPECT_EQ(rc.demConfigure.dem().insertion().total(), 1000000000000u) << "still accepted as given";
}

// tcp endpoints bound beyond loopback are accepted with a warning (issue 13, item 5).
TEST(Config, TcpBeyondLoopbackWarns) {
  test::TempDir dir("config-tcp");
  test::writeCase(baseCase(), {{"services.fluid.endpoint", "tcp://0.0.0.0:5555"},
                               {"services.dem.endpoint", "tcp://127.0.0.1:5556"}}, dir / "tcp.yaml");
  const RunConfig rc = loadRunConfig(dir / "tcp.yaml");
  ASSERT_EQ(rc.warnings.size(), 1u);
  EXPECT_NE(rc.warnings[0].find("services.fluid.endpoint: 'tcp://0.0.0.0:5555' listens beyond loopback"),
            std::string::npos) << rc.warnings[0];
  test::writeCase(baseCase(), {{"services.fluid.endpoint", "tcp"}, {"services.dem.endpoint", "tcp://[::1]:7000"}},
                  dir / "local.yaml");
  EXPECT_TRUE(loadRunConfig(dir / "local.yaml").warnings.empty());
}

// A launcher prefix and a bind interface for services on other hosts (issue 14, item 2).
TEST(Config, LauncherAndBindAreRead) {
  test::TempDir dir("config-launcher");
  test::writeCase(baseCase(), {{"services.fluid.endpoint", "tcp"}, {"services.fluid.bind", "ib0"},
                               {"services.fluid.launcher", "[srun, --nodes=1, --ntasks=1, --exclusive]"}},
                  dir / "l.yaml");
  // Read as on a login node: ib0 is an interface of the compute nodes, not necessarily here.
  const RunConfig rc = loadRunConfig(dir / "l.yaml", HostChecks::Elsewhere);
  EXPECT_EQ(rc.fluid.launcher, (std::vector<std::string>{"srun", "--nodes=1", "--ntasks=1", "--exclusive"}));
  EXPECT_EQ(rc.fluid.bind, "ib0");
  EXPECT_TRUE(rc.dem.launcher.empty());
  ASSERT_EQ(rc.warnings.size(), 1u);
  const bool hasIb0 = if_nametoindex("ib0") != 0;
  EXPECT_NE(rc.warnings[0].find(hasIb0 ? "services.fluid.bind: 'ib0' listens beyond loopback"
                                       : "services.fluid.bind: 'ib0' is not a network interface of this host"),
            std::string::npos)
      << rc.warnings[0];
  // Where the service runs is not physics: the config hash stays that of the local run.
  EXPECT_EQ(rc.configHash, loadRunConfig(baseCase()).configHash);
}

// services.NAME.bind is where the orchestrator listens: an IPv4 address or an interface of
// the host it runs on. Values that cannot work (999.1.1.1, 12, nosuchif0, 1.2.3.4) used to
// pass `check` with a "beyond loopback" warning and fail at run; 'lo' got that warning too.
// Syntax is refused everywhere; what only this host can say is a problem here and a
// warning for a configuration that runs elsewhere (a Slurm submission).
TEST(Config, BindIsCheckedAgainstThisHostsInterfaces) {
  test::TempDir dir("config-bind");
  auto load = [&](const std::string& bind, HostChecks host) {
    test::writeCase(baseCase(), {{"services.fluid.endpoint", "tcp"}, {"services.fluid.bind", bind}}, dir / "b.yaml");
    return loadRunConfig(dir / "b.yaml", host);
  };
  auto problem = [&](const std::string& bind, HostChecks host = HostChecks::Here) {
    return configErrorOf([&] { load(bind, host); });
  };
  for (const char* bad : {"999.1.1.1", "12", "1.2.3", "256.0.0.1"})
    EXPECT_NE(problem(bad).find(std::string("services.fluid.bind: '") + bad + "' is not an IPv4 address"),
              std::string::npos)
        << bad << ": " << problem(bad);
  EXPECT_NE(problem("999.1.1.1", HostChecks::Elsewhere).find("is not an IPv4 address"), std::string::npos);
  EXPECT_NE(problem("nosuchif0").find("services.fluid.bind: 'nosuchif0' is not a network interface of this host; "
                                      "its interfaces: "),
            std::string::npos)
      << problem("nosuchif0");
  const std::string notHere = problem("1.2.3.4");
  EXPECT_NE(notHere.find("'1.2.3.4' is not an address of this host, so the orchestrator cannot listen on it; this "
                         "host's IPv4 addresses: "),
            std::string::npos)
      << notHere;
  EXPECT_NE(notHere.find("127.0.0.1 (lo)"), std::string::npos) << notHere;
  EXPECT_NE(problem("averylonginterfacename").find("is not an interface name (at most 15 characters)"),
            std::string::npos);
  for (const char* local : {"lo", "127.0.0.1", "127.0.0.2"}) {
    SCOPED_TRACE(local);
    const RunConfig rc = load(local, HostChecks::Here);
    EXPECT_TRUE(rc.warnings.empty()) << rc.warnings.front();
  }
  // Elsewhere, what only that host can say is a warning.
  for (const char* remote : {"nosuchif0", "1.2.3.4"}) {
    const RunConfig rc = load(remote, HostChecks::Elsewhere);
    ASSERT_EQ(rc.warnings.size(), 1u) << remote;
    EXPECT_NE(rc.warnings[0].find("(checked again on the host where the run starts)"), std::string::npos)
        << rc.warnings[0];
  }
  // An interface of this host beyond loopback, when it has one: accepted with the warning.
  ifaddrs* list = nullptr;
  std::string outside;
  if (::getifaddrs(&list) == 0) {
    for (const ifaddrs* i = list; i; i = i->ifa_next)
      if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET && !(i->ifa_flags & IFF_LOOPBACK)) outside = i->ifa_name;
    ::freeifaddrs(list);
  }
  if (!outside.empty()) {
    const RunConfig rc = load(outside, HostChecks::Here);
    ASSERT_EQ(rc.warnings.size(), 1u);
    EXPECT_NE(rc.warnings[0].find("'" + outside + "' listens beyond loopback"), std::string::npos) << rc.warnings[0];
  }
}

// Particles inserted within the fluid kernel's reach of the inlet (cutoff x sigma + r) have
// the inlet cut their kernel as they appear, which disturbs the pressure drop (364-700 Pa a
// window with sigma 2 um at 4 um): accepted with a warning naming the numbers, except in a
// one-way frozen run (no particle feedback). The study's 4 um clears the default kernel.
TEST(Config, KernelReachingTheInletFromTheInsertionPlaneWarns) {
  test::TempDir dir("config-kernel");
  auto warnings = [&](const std::vector<std::pair<std::string, std::string>>& o) {
    test::writeCase(baseCase(), o, dir / "k.yaml");
    return loadRunConfig(dir / "k.yaml").warnings;
  };
  const auto w = warnings({{"fluid.kernel", "{bandwidth: 2.0e-6}"}, {"dem.insertion.plane_z", "4.0e-6"}});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("k.yaml:"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("dem.insertion.plane_z: particles are inserted 4e-06 m from the inlet, within the fluid "
                      "kernel's reach (fluid.kernel.cutoff x bandwidth + radius = 3 x 2e-06 + 5e-07 = 6.5e-06 m)"),
            std::string::npos)
      << w[0];
  EXPECT_EQ(warnings({{"fluid.kernel", "{bandwidth: 2.0e-6}"}, {"dem.insertion.plane_z", "7.0e-6"}}).size(), 0u);
  EXPECT_EQ(warnings({{"fluid.kernel", "{bandwidth: 1.0e-6, cutoff: 2.0}"}, {"dem.insertion.plane_z", "2.0e-6"}}).size(),
            1u);
  EXPECT_EQ(warnings({{"fluid.kernel", "{bandwidth: 2.0e-6}"},
                      {"dem.insertion.plane_z", "4.0e-6"},
                      {"fluid.coupling_mode", "one_way_frozen"}})
                .size(),
            0u);
  EXPECT_TRUE(warnings({}).empty()) << "the base case inserts beyond the default kernel's reach";
}

// A case over a base (`base:`, CaseOverrides.hpp): the base's keys with the case's applied
// over them, mapping by mapping; a problem names the file its line is in; a missing base
// and a cycle are refused naming the key.
TEST(Config, ACaseOverABaseIsTheBaseWithItsKeysApplied) {
  test::TempDir dir("config-base");
  const std::string base = test::sourceDir() + "/configs/study.yaml";
  const RunConfig printed = loadRunConfig(test::sourceDir() + "/configs/study_printed_viscosity.yaml");
  test::writeCase(base, {{"run.name", "study_printed_viscosity"}, {"fluid.viscosity", "1.467"}}, dir / "full.yaml");
  EXPECT_EQ(printed.configHash, loadRunConfig(dir / "full.yaml").configHash)
      << "the overlay is study.yaml with the viscosity changed";
  EXPECT_DOUBLE_EQ(printed.fluidConfigure.fluid().viscosity(), 1.467);
  EXPECT_EQ(printed.fluidConfigure.fluid().grid_z().cells(), 80u) << "a key the overlay leaves is the base's";
  EXPECT_NE(printed.yamlText.find("viscosity: 1.467"), std::string::npos) << "the case as run is the whole case";
  EXPECT_EQ(printed.yamlText.find("base:"), std::string::npos);

  const std::string badBase = dir / "bad_base.yaml";
  test::writeCase(base, {{"fluid.density", "-1"}}, badBase);
  const std::string over = dir / "over.yaml";
  writeFile(over, "base: bad_base.yaml\nfluid:\n  viscosity: -2\n");
  try {
    loadRunConfig(over);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(over + ":3:14: fluid.viscosity: -2 is out of range"), std::string::npos) << m;
    EXPECT_NE(m.find(badBase + ":"), std::string::npos) << "the base's problem names the base file: " << m;
    EXPECT_NE(m.find(": fluid.density: -1 is out of range"), std::string::npos) << m;
  }
  writeFile(dir / "cycle.yaml", "base: cycle.yaml\n");
  writeFile(dir / "missing.yaml", "base: nothere.yaml\n");
  for (const auto& [file, expected] : {std::pair<std::string, std::string>{"cycle.yaml", "is this case or one of its bases"},
                                       {"missing.yaml", "does not exist or is not a file"}}) {
    try {
      loadRunConfig(dir / file);
      ADD_FAILURE() << file << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(":1:7: base: "), std::string::npos) << e.what();
    }
  }
}
