// study_bench: wall time per coupling window of the study (issue 5, item 7) and its split
// between fluid, DEM and coupling, against particle count and cell count; extrapolated to
// the full configs/study.yaml (220,000 windows).
//   study_bench [--config FILE] [--windows N] [--particles a,b,c] [--cells NXxNYxNZ,...]
// Each point is a real coupled run (orchestrator + fluid_service + dem_service) of N windows
// after the particles have been inserted (all within the first 2e-6 s, on the study's
// insertion plane); the figures come from the run's summary.json.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
std::string exeDir() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

struct Point {
  int particles;
  int nx, ny, nz;
};

struct Result {
  double wall = 0, fluid = 0, dem = 0, windows = 0, inDomain = 0;
};

Result runPoint(const std::string& base, const Point& pt, int windows, const std::string& work) {
  YAML::Node y = YAML::LoadFile(base);
  const double dt = y["time"]["dt_fluid"].as<double>();
  const double tIns = 2e-6;  // insert everything early, then measure
  y["run"]["name"] = "study_bench";
  y["run"]["end_time"] = dt * windows + tIns;
  y["checkpoint"]["every_windows"] = 1000000;
  y["output"]["snapshot_every_windows"] = 0;
  y["output"]["plots"] = false;
  y["output"]["picture_times"] = std::vector<double>{};
  y["output"]["progress_interval"] = 3600;
  y["dem"]["insertion"]["total"] = pt.particles;
  y["dem"]["insertion"]["rate"] = pt.particles / tIns * 1.0001;
  y["dem"]["insertion"]["end_time"] = tIns;
  y["fluid"]["grid"]["nx"] = pt.nx;
  y["fluid"]["grid"]["ny"] = pt.ny;
  y["fluid"]["grid"]["nz"] = pt.nz;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << y;
  const std::string cfg = work + "/case.yaml", out = work + "/run";
  std::ofstream(cfg) << e.c_str() << "\n";
  fs::remove_all(out);
  const std::string cmd = exeDir() + "/orchestrator run " + cfg + " --out " + out + " --quiet > " + work + "/log 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "study_bench: run failed, see %s/log\n", work.c_str());
    std::exit(1);
  }
  std::ifstream in(out + "/summary.json");
  nlohmann::json j;
  in >> j;
  Result r;
  r.wall = j["wall_seconds"];
  r.fluid = j["time_split_this_session"]["fluid_compute_seconds"];
  r.dem = j["time_split_this_session"]["dem_compute_seconds"];
  r.windows = j["windows"];
  r.inDomain = j["final_diagnostics"].value("dem/in_domain", 0.0);
  return r;
}

int positive(const std::string& option, const std::string& v) {
  size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || x < 1) throw std::invalid_argument(option + " expects positive integers, got '" + v + "'");
  return x;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(item);
  return v;
}
}  // namespace

int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study_bench: %s\n", e.what());
    return 2;
  }
}

int run(int argc, char** argv) {
  std::string config = std::string(CFDDEM_SOURCE_DIR) + "/configs/study.yaml";
  int windows = 1000;
  std::vector<int> particles{100, 300, 1000};
  std::vector<Point> cells{{300, 16, 16, 48}, {300, 24, 24, 80}, {300, 29, 29, 86}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "study_bench: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--config") config = v;
    else if (a == "--windows") windows = positive(a, v);
    else if (a == "--particles") {
      particles.clear();
      for (auto& p : splitList(v)) particles.push_back(positive(a, p));
    } else if (a == "--cells") {
      cells.clear();
      for (auto& c : splitList(v)) {
        Point p{300, 0, 0, 0};
        if (std::sscanf(c.c_str(), "%dx%dx%d", &p.nx, &p.ny, &p.nz) != 3) {
          std::fprintf(stderr, "study_bench: --cells expects NXxNYxNZ,... got '%s'\n", c.c_str());
          return 2;
        }
        cells.push_back(p);
      }
    } else {
      std::fprintf(stderr, "study_bench: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  const YAML::Node base = YAML::LoadFile(config);
  const int bnx = base["fluid"]["grid"]["nx"].as<int>(), bny = base["fluid"]["grid"]["ny"].as<int>(),
            bnz = base["fluid"]["grid"]["nz"].as<int>();
  const double total = base["run"]["end_time"].as<double>() / base["time"]["dt_fluid"].as<double>();
  const std::string work = (fs::temp_directory_path() / "cfddem-study-bench").string();
  fs::create_directories(work);
  std::printf("config %s: %.0f windows in the full run; each point: %d windows after insertion\n", config.c_str(), total,
              windows);
  std::printf("%-10s %-12s %9s %10s %10s %10s %12s\n", "particles", "cells", "in_domain", "ms/window", "fluid_ms",
              "dem_ms", "coupling_ms");
  auto report = [&](const Point& p) {
    const Result r = runPoint(config, p, windows, work);
    const double w = r.windows;
    const double ms = 1e3 * r.wall / w, f = 1e3 * r.fluid / w, d = 1e3 * r.dem / w;
    std::printf("%-10d %-12s %9.0f %10.3f %10.3f %10.3f %12.3f\n", p.particles,
                (std::to_string(p.nx) + "x" + std::to_string(p.ny) + "x" + std::to_string(p.nz)).c_str(), r.inDomain,
                ms, f, d, ms - f - d);
    std::fflush(stdout);
    return ms;
  };
  double studyMs = 0;
  for (int n : particles) {
    const double ms = report({n, bnx, bny, bnz});
    if (n == particles.front()) studyMs = ms;
  }
  for (const auto& p : cells) report(p);
  std::printf("full_study_minutes_estimate %.1f (at %d particles in the domain, %dx%dx%d cells)\n",
              studyMs * total / 6e4, particles.front(), bnx, bny, bnz);
  return 0;
}
