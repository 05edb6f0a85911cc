#include "Sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "ChildProcess.hpp"
#include "ConfigNode.hpp"
#include "Plot.hpp"
#include "RunConfig.hpp"
#include "RunLayout.hpp"
#include "SlurmEngine.hpp"
#include "Summary.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {
namespace fs = std::filesystem;

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char ch : s) {
    if (ch == sep) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

std::string shortNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

volatile std::sig_atomic_t gSweepStop = 0;
void onSweepSignal(int) { gSweepStop = 1; }

/// The sweep file's `engine:` block (SweepConfig.hpp, SlurmSettings).
void readEngine(ConfigNode e, SlurmSettings& s) {
  auto plainWord = [](const std::string& v) {
    return !v.empty() && std::all_of(v.begin(), v.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == ',';
    });
  };
  s.partition = e.text("partition", "");
  if (e.has("partition") && !plainWord(s.partition))
    e.problem("partition", "'" + s.partition + "' is not a partition name (letters, digits, _ - . , only)");
  s.account = e.text("account", "");
  if (e.has("account") && !plainWord(s.account))
    e.problem("account", "'" + s.account + "' is not an account name (letters, digits, _ - . , only)");
  s.timeLimit = e.text("time_limit", s.timeLimit);
  s.timeLimitSeconds = parseSlurmTimeLimit(s.timeLimit);
  if (s.timeLimitSeconds <= 0)
    e.problem("time_limit", "'" + s.timeLimit + "' is not a Slurm time limit; expected MM, MM:SS, HH:MM:SS, D-HH, "
                            "D-HH:MM or D-HH:MM:SS (more than zero)");
  s.cpusPerTask = static_cast<int>(e.integer("cpus_per_task", s.cpusPerTask, 1, 4096));
  s.throttle = static_cast<int>(e.integer("throttle", 0, 0, 100000));
  s.signalSeconds = static_cast<int>(e.integer("signal_seconds", s.signalSeconds, 1, 65535));
  if (s.timeLimitSeconds > 0 && s.signalSeconds >= s.timeLimitSeconds)
    e.problem("signal_seconds", strformat("%d s is not before the end of time_limit %s (%lld s); the checkpoint "
                                          "signal must come before the limit",
                                          s.signalSeconds, s.timeLimit.c_str(), s.timeLimitSeconds));
  if (e.has("extra_options")) s.extraOptions = e.texts("extra_options");
  for (size_t i = 0; i < s.extraOptions.size(); ++i) {
    const std::string& o = s.extraOptions[i];
    if (o.rfind("--", 0) != 0 || o.size() < 3 || o.find_first_of("\n\r") != std::string::npos)
      e.problem("extra_options", strformat("[%zu] '%s': expected one sbatch option '--name[=value]' on one line",
                                           i, o.c_str()));
    for (const char* owned : {"--array", "--signal", "--requeue", "--no-requeue", "--output", "--error", "--chdir",
                              "--open-mode", "--parsable"})
      if (o == owned || o.rfind(std::string(owned) + "=", 0) == 0)
        e.problem("extra_options",
                  strformat("[%zu] '%s': the sweep sets %s itself (it makes the tasks resumable)", i, o.c_str(), owned));
  }
}
}  // namespace

long long parseSlurmTimeLimit(const std::string& t) {
  // Slurm's formats: "MM", "MM:SS", "HH:MM:SS", "D-HH", "D-HH:MM", "D-HH:MM:SS".
  auto allDigits = [](const std::string& x) {
    return !x.empty() && x.size() <= 9 && std::all_of(x.begin(), x.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  long long days = 0;
  std::string rest = t;
  const size_t dash = t.find('-');
  const bool hasDays = dash != std::string::npos;
  if (hasDays) {
    if (!allDigits(t.substr(0, dash))) return -1;
    days = std::stoll(t.substr(0, dash));
    rest = t.substr(dash + 1);
  }
  const std::vector<std::string> f = split(rest, ':');
  if (f.size() > 3) return -1;
  for (const auto& x : f)
    if (!allDigits(x)) return -1;
  std::vector<long long> v;
  for (const auto& x : f) v.push_back(std::stoll(x));
  // Only the leading field may be as large as it likes (90:00, 48:00:00): a minute or second
  // after another field is below 60, an hour after the days below 24 ("25:99:99" is no time).
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i] >= 60) return -1;
  if (hasDays && v[0] >= 24) return -1;
  long long secs = 0;
  if (hasDays) {  // D-HH, D-HH:MM, D-HH:MM:SS
    secs = v[0] * 3600 + (v.size() > 1 ? v[1] * 60 : 0) + (v.size() > 2 ? v[2] : 0);
  } else if (v.size() == 1) {  // MM
    secs = v[0] * 60;
  } else if (v.size() == 2) {  // MM:SS
    secs = v[0] * 60 + v[1];
  } else {  // HH:MM:SS
    secs = v[0] * 3600 + v[1] * 60 + v[2];
  }
  return days * 86400 + secs;
}

namespace {
/// The base YAML with the grid point and the overrides applied.
std::string caseYaml(const SweepConfig& c, double pp, double pm) {
  YAML::Node root = loadYamlFile(c.baseFile);
  root["run"]["name"] = c.name + "_" + sweepCaseName(pp, pm);
  root["dem"]["particle_particle"]["rolling_friction"] = pp;
  root["dem"]["particle_grain"]["rolling_friction"] = pm;
  for (const auto& [key, value] : c.overrides) {
    std::vector<std::string> parts = split(key, '.');
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
    chain.back()[parts.back()] = YAML::Load(value);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string("# generated by orchestrator sweep from ") + c.baseFile + "\n" + out.c_str() + "\n";
}

}  // namespace

std::vector<SweepCase> sweepCases(const SweepConfig& c) {
  std::vector<SweepCase> out;
  for (double pp : c.muPP)
    for (double pm : c.muPM) out.push_back({sweepCaseName(pp, pm), pp, pm});
  return out;
}

std::string sweepCaseYaml(const SweepConfig& c, const SweepCase& k) { return caseYaml(c, k.pp, k.pm); }

bool sweepCaseComplete(const SweepConfig& c, const SweepCase& k, const std::string& outDir) {
  const std::string dir = outDir + "/cases/" + k.name;
  const std::string sp = layout::path(dir, layout::kSummary);
  if (!fs::exists(sp)) return false;
  try {
    const RunConfig rc =
        parseRunConfig(caseYaml(c, k.pp, k.pm), outDir + "/cases/" + k.name + ".yaml", HostChecks::Elsewhere);
    const auto j = nlohmann::json::parse(readFile(sp));
    // Complete is what the run says, not what its deposit analysis holds: a DEM without a
    // contact network (mock_dem) completes without porosity_eq17.
    return j.value(summary::kStatus, "") == "complete" && rc.matchesHash(j.value(summary::kConfigHash, ""));
  } catch (...) {
    return false;
  }
}

std::string describeGridRuns(std::vector<double> grid, const std::vector<double>& ok) {
  // Contiguous runs of the grid, so that a grid point between two passing ones that fails
  // is never reported inside a range.
  std::sort(grid.begin(), grid.end());
  auto passes = [&](double v) { return std::find(ok.begin(), ok.end(), v) != ok.end(); };
  std::vector<std::string> runs;
  for (size_t i = 0; i < grid.size();) {
    if (!passes(grid[i])) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < grid.size() && passes(grid[j + 1])) ++j;
    runs.push_back(i == j ? shortNumber(grid[i]) : "[" + shortNumber(grid[i]) + ", " + shortNumber(grid[j]) + "]");
    i = j + 1;
  }
  std::string out;
  for (size_t k = 0; k < runs.size(); ++k) out += (k ? (k + 1 == runs.size() ? " and " : ", ") : "") + runs[k];
  if (runs.size() > 1) out += " (not one interval: the grid points between fail the criterion)";
  return out;
}

std::string sweepCaseName(double pp, double pm) { return "pp" + shortNumber(pp) + "_pm" + shortNumber(pm); }

SweepConfig loadSweepConfig(const std::string& file, HostChecks host) {
  SweepConfig c;
  c.file = file;
  c.yamlText = readConfigFile(file);
  YAML::Node rootYaml = loadYamlText(c.yamlText, file);
  auto ctx = std::make_shared<ConfigContext>();
  ctx->file = file;
  {
    ConfigNode root(rootYaml, "", ctx);
    if (root.has("engine")) readEngine(root.child("engine"), c.slurm);
    ConfigNode s = root.child("sweep");
    c.name = s.text("name", fs::path(file).stem().string());
    const std::string base = s.text("base");
    c.baseFile = (fs::path(file).parent_path() / base).lexically_normal().string();
    if (!base.empty() && base[0] == '/') c.baseFile = base;
    if (!fs::exists(c.baseFile)) s.problem("base", "'" + c.baseFile + "' does not exist");
    c.muPP = s.numbers("mu_r_pp", Range::nonNegative());
    c.muPM = s.numbers("mu_r_pm", Range::nonNegative());
    if (c.muPP.empty()) s.problem("mu_r_pp", "expected at least one value");
    if (c.muPM.empty()) s.problem("mu_r_pm", "expected at least one value");
    // Each grid value is one case directory, named by the value at 6 significant digits:
    // two values with one name would share it (one refused by its lock, both listed).
    for (const auto& [key, values] : {std::pair<const char*, const std::vector<double>&>{"mu_r_pp", c.muPP},
                                      std::pair<const char*, const std::vector<double>&>{"mu_r_pm", c.muPM}})
      for (size_t i = 0; i < values.size(); ++i)
        for (size_t j = 0; j < i; ++j)
          if (shortNumber(values[i]) == shortNumber(values[j])) {
            s.problem(key, strformat("[%zu] %s repeats [%zu] %s%s; each value of the grid must be distinct (one "
                                     "case directory each)",
                                     i, formatDouble(values[i]).c_str(), j, formatDouble(values[j]).c_str(),
                                     values[i] == values[j]
                                         ? ""
                                         : strformat(" at the 6 significant digits that name the case ('%s')",
                                                     shortNumber(values[i]).c_str())
                                               .c_str()));
            break;
          }
    if (s.has("overrides")) {
      YAML::Node ov = rootYaml["sweep"]["overrides"];
      if (!ov.IsMap()) s.problem("overrides", "expected a mapping of dotted keys to values");
      else
        for (auto it = ov.begin(); it != ov.end(); ++it) {
          YAML::Emitter e;
          e << it->second;
          c.overrides.emplace_back(it->first.as<std::string>(), e.c_str());
        }
      ConfigNode ovn = s.childOrEmpty("overrides");
      for (const auto& kv : c.overrides) ovn.markUsed(kv.first);
    }
    ConfigNode cal = s.childOrEmpty("calibration");
    c.porosityVariant = cal.choice("porosity", "porosity_eq17", {"porosity_eq17", "porosity_yang", "porosity_geometric"});
    c.coordinationVariant = cal.choice("coordination", "including_grains", {"including_grains", "particles_only"});
    if (cal.has("band")) {
      const auto b = cal.numbers("band", Range::closed(0.0, 1.0));
      if (b.size() != 2 || !(b[0] < b[1])) cal.problem("band", "expected [low, high] with low < high");
      else {
        c.bandLo = b[0];
        c.bandHi = b[1];
      }
    }
    c.minCoordination = cal.number("min_coordination", 2.13, Range::nonNegative());
  }
  if (!ctx->problems.empty()) throw ConfigError(ctx->problems);
  // Every case must be a valid run configuration before anything starts.
  std::vector<std::string> problems;
  if (fs::exists(c.baseFile))
    for (double pp : c.muPP)
      for (double pm : c.muPM) {
        try {
          parseRunConfig(caseYaml(c, pp, pm), c.baseFile + " [" + sweepCaseName(pp, pm) + "]", host);
        } catch (const ConfigError& e) {
          problems.push_back(e.what());
        } catch (const std::exception& e) {
          problems.push_back(std::string(sweepCaseName(pp, pm)) + ": " + e.what());
        }
        if (!problems.empty()) throw ConfigError(problems);  // the first failing case says it all
      }
  return c;
}

int runSweep(const SweepConfig& c, const SweepOptions& o) {
  fs::create_directories(o.outDir + "/cases");
  writeSweepRecord(c, o.outDir);
  struct Case {
    std::string name, yaml, dir, configFile;
    double pp, pm;
    enum { Pending, Running, Done, Failed } state = Pending;
    std::unique_ptr<ChildProcess> proc;
    std::string error;
  };
  std::vector<Case> cases;
  for (double pp : c.muPP)
    for (double pm : c.muPM) {
      Case k;
      k.name = sweepCaseName(pp, pm);
      k.pp = pp;
      k.pm = pm;
      k.dir = o.outDir + "/cases/" + k.name;
      k.configFile = o.outDir + "/cases/" + k.name + ".yaml";
      k.yaml = caseYaml(c, pp, pm);
      cases.push_back(std::move(k));
    }
  // Resumability: a case whose summary says complete for the same configuration is done.
  for (auto& k : cases) {
    if (sweepCaseComplete(c, {k.name, k.pp, k.pm}, o.outDir)) k.state = Case::Done;
    else writeFile(k.configFile, k.yaml);
  }
  std::signal(SIGINT, onSweepSignal);
  std::signal(SIGTERM, onSweepSignal);
  const std::string exe = o.exeDir.empty() ? std::string("orchestrator") : o.exeDir + "/orchestrator";
  auto counts = [&]() {
    int d = 0, r = 0, f = 0, p = 0;
    for (const auto& k : cases) {
      d += k.state == Case::Done;
      r += k.state == Case::Running;
      f += k.state == Case::Failed;
      p += k.state == Case::Pending;
    }
    return std::array<int, 4>{d, r, f, p};
  };
  const int skipped = counts()[0];
  if (skipped) log::info(strformat("sweep '%s': %d of %zu cases already complete, skipped", c.name.c_str(), skipped,
                                   cases.size()));
  const auto t0 = std::chrono::steady_clock::now();
  double lastPrint = -1e9;
  while (true) {
    for (auto& k : cases) {
      if (k.state != Case::Running) continue;
      if (k.proc->running()) continue;
      const int st = k.proc->waitStatus();
      if (WIFEXITED(st) && WEXITSTATUS(st) == 0 && !gSweepStop) {
        k.state = Case::Done;
      } else if (gSweepStop) {
        k.state = Case::Pending;
      } else {
        k.state = Case::Failed;
        k.error = describeWaitStatus(st) + ": " + tailFile(k.dir + ".log", 3);
        log::warn("sweep case " + k.name + " failed (" + k.error + ")");
      }
      k.proc.reset();
    }
    auto n = counts();
    if (gSweepStop) {
      if (n[1] == 0) break;
    } else {
      for (auto& k : cases) {
        if (n[1] >= o.jobs) break;
        if (k.state != Case::Pending) continue;
        std::vector<std::string> argv{exe, "run", k.configFile, "--out", k.dir, "--quiet"};
        if (fs::exists(k.dir + "/checkpoints")) argv.push_back("--resume");
        else if (fs::exists(k.dir)) fs::remove_all(k.dir);  // a start that never checkpointed
        k.proc = std::make_unique<ChildProcess>();
        try {
          k.proc->start(argv, {}, k.dir + ".log", k.dir + ".log");
          k.state = Case::Running;
        } catch (const std::exception& e) {
          k.state = Case::Failed;
          k.error = e.what();
          k.proc.reset();
        }
        n = counts();
      }
      if (n[1] == 0 && n[3] == 0) break;
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!o.quiet && el - lastPrint >= 5.0) {
      std::printf("sweep %s: %d done, %d running, %d left, %d failed  (wall %s)\n", c.name.c_str(), n[0], n[1], n[3],
                  n[2], formatDuration(el).c_str());
      std::fflush(stdout);
      lastPrint = el;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (gSweepStop) {
    for (auto& k : cases)
      if (k.proc) k.proc->stop(30);
    std::printf("sweep interrupted; rerun the same command to continue (complete cases are skipped, the others "
                "resume from their checkpoints)\n");
    return 0;
  }
  writeSweepReport(c, o.outDir);
  const auto n = counts();
  std::printf("sweep %s: %d complete, %d failed; tables and plots in %s\n", c.name.c_str(), n[0], n[2], o.outDir.c_str());
  for (const auto& k : cases)
    if (k.state == Case::Failed) std::printf("  failed: %s: %s\n", k.name.c_str(), k.error.c_str());
  return n[2] ? 1 : 0;
}

void writeSweepReport(const SweepConfig& c, const std::string& outDir) {
  struct Row {
    double pp, pm;
    nlohmann::json s;
  };
  std::vector<Row> rows;
  for (double pp : c.muPP)
    for (double pm : c.muPM) {
      const std::string sp = layout::path(outDir + "/cases/" + sweepCaseName(pp, pm), layout::kSummary);
      nlohmann::json s = nlohmann::json::object();
      if (fs::exists(sp)) {
        try {
          s = nlohmann::json::parse(readFile(sp));
        } catch (...) {
        }
      }
      rows.push_back({pp, pm, s});
    }
  auto get = [](const nlohmann::json& s, const std::string& key, const std::string& sub = "") {
    const nlohmann::json* v = s.contains(key) ? &s.at(key) : nullptr;
    if (v && !sub.empty()) v = v->contains(sub) ? &v->at(sub) : nullptr;
    return v && v->is_number() ? v->get<double>() : std::nan("");
  };
  const char* cols[] = {"mu_r_pp", "mu_r_pm", "status", "Q_including_grains", "Q_particles_only", "porosity_eq17",
                        "porosity_yang", "porosity_geometric", "pm_contact_share", "capture_efficiency",
                        "pressure_drop_final"};
  std::string csv, md;
  for (size_t i = 0; i < std::size(cols); ++i) {
    csv += std::string(i ? "," : "") + cols[i];
    md += std::string("| ") + cols[i] + " ";
  }
  csv += "\n";
  md += "|\n";
  for (size_t i = 0; i < std::size(cols); ++i) md += "|---";
  md += "|\n";
  auto fmt = [](double v) { return std::isfinite(v) ? strformat("%.6g", v) : std::string("NA"); };
  for (const auto& r : rows) {
    const std::string status = r.s.value(summary::kStatus, "missing");
    const double vals[] = {get(r.s, summary::kMeanCoordination, "including_grains"),
                           get(r.s, summary::kMeanCoordination, "particles_only"), get(r.s, summary::kPorosityEq17),
                           get(r.s, summary::kPorosityYang), get(r.s, summary::kPorosityGeometric),
                           get(r.s, summary::kPmContactShare), get(r.s, summary::kCaptureEfficiency),
                           get(r.s, summary::kPressureDropFinal)};
    csv += fmt(r.pp) + "," + fmt(r.pm) + "," + status;
    md += "| " + fmt(r.pp) + " | " + fmt(r.pm) + " | " + status + " ";
    for (double v : vals) {
      csv += "," + fmt(v);
      md += "| " + fmt(v) + " ";
    }
    csv += "\n";
    md += "|\n";
  }
  writeFile(outDir + "/sweep_results.csv", csv);
  writeFile(outDir + "/sweep_results.md", "# Sweep " + c.name + "\n\n" + md);

  // Plots against mu_r_pp, one line per mu_r_pm.
  std::vector<plot::Series> q, por;
  for (double pm : c.muPM) {
    plot::Series sq, sp;
    sq.name = sp.name = "\u03bc_r,pm = " + shortNumber(pm);
    for (const auto& r : rows)
      if (r.pm == pm) {
        sq.x.push_back(r.pp);
        sq.y.push_back(get(r.s, "mean_coordination_number", c.coordinationVariant));
        sp.x.push_back(r.pp);
        sp.y.push_back(get(r.s, c.porosityVariant));
      }
    q.push_back(sq);
    por.push_back(sp);
  }
  plot::linePlot(outDir + "/coordination_vs_mu_r_pp.png", "Mean coordination number of the deposit",
                 "Particle-particle rolling friction \u03bc_r,pp", "Q (" + c.coordinationVariant + ")", q, true);
  plot::linePlot(outDir + "/porosity_vs_mu_r_pp.png", "Deposit porosity", "Particle-particle rolling friction \u03bc_r,pp",
                 "Porosity (" + c.porosityVariant + ")", por, true);

  // Calibration: mu_r_pp whose porosity lies in the band while Q stays above the floor.
  std::string rep = "# Calibration report: " + c.name + "\n\n";
  rep += strformat("Criterion: %s in [%g, %g] and mean coordination number (%s) >= %g.\n\n", c.porosityVariant.c_str(),
                   c.bandLo, c.bandHi, c.coordinationVariant.c_str(), c.minCoordination);
  nlohmann::json cal = nlohmann::json::object();
  for (double pm : c.muPM) {
    std::vector<double> ok;
    for (const auto& r : rows) {
      if (r.pm != pm) continue;
      const double p = get(r.s, c.porosityVariant), qq = get(r.s, "mean_coordination_number", c.coordinationVariant);
      if (std::isfinite(p) && std::isfinite(qq) && p >= c.bandLo && p <= c.bandHi && qq >= c.minCoordination)
        ok.push_back(r.pp);
    }
    std::string line = "- mu_r_pm = " + shortNumber(pm) + ": ";
    if (ok.empty()) line += "no mu_r_pp in the grid satisfies the criterion";
    else {
      line += "mu_r_pp in " + describeGridRuns(c.muPP, ok);
      line += " (grid points:";
      for (double v : ok) line += " " + shortNumber(v);
      line += ")";
    }
    rep += line + "\n";
    cal[shortNumber(pm)] = ok;
  }
  writeFile(outDir + "/calibration.md", rep);
  writeFile(outDir + "/calibration.json",
            nlohmann::json{{"porosity", c.porosityVariant}, {"coordination", c.coordinationVariant},
                           {"band", {c.bandLo, c.bandHi}}, {"min_coordination", c.minCoordination},
                           {"mu_r_pp_by_mu_r_pm", cal}}
                    .dump(2) +
                "\n");
}

}  // namespace cfddem::orch
