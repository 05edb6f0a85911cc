#include "Orchestrator.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "AtomicFile.hpp"
#include "CheckpointManifest.hpp"
#include "ExchangeStateFile.hpp"
#include "RunLayout.hpp"
#include "StateRequests.hpp"
#include "Summary.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/Codec.hpp"
#include "cfddem/protocol/DataSchema.hpp"
#include "cfddem/protocol/Messages.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;
using protocol::makeEnvelope;

namespace {

constexpr const char* kStateFile = "orchestrator.h5";  // the orchestrator's own state in a checkpoint
// A copy of DIR/diagnostics.h5 as of the checkpoint's window: a resume rebuilds the series
// from it instead of trusting the file a crashed (or disk-full) session was writing.
constexpr const char* kDiagnosticsCopy = "diagnostics.h5";

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string shortDiag(const pb::Diagnostics& d, size_t maxItems = 8) {
  std::string s;
  size_t n = 0;
  for (const auto& x : d.scalars()) {
    if (x.name() == protocol::schema::kComputeSeconds) continue;
    if (n++ >= maxItems) break;
    if (!s.empty()) s += " ";
    s += x.name() + "=" + strformat("%.4g", x.value());
  }
  return s;
}

}  // namespace

Orchestrator::Orchestrator(RunConfig config, RunOptions options)
    : cfg_(std::move(config)), opts_(std::move(options)), snapshots_(cfg_) {
  scheme_ = makeCouplingScheme(cfg_.scheme, cfg_.dtFluid);
}

Orchestrator::~Orchestrator() { killServices(); }

void Orchestrator::prepareOutput() {
  guardSpace(opts_.outDir, [&] { return fs::create_directories(opts_.outDir); });
  lock_ = std::make_unique<RunLock>(opts_.outDir);  // before anything else in DIR is read or written
  prepareRunDirectory(opts_.outDir, opts_.start, cfg_.yamlText);
  store_ = std::make_unique<CheckpointStore>(layout::path(opts_.outDir, layout::kCheckpoints));
  store_->removeTemps();
  snapshots_.load(opts_.outDir);
  sockets_ = std::make_unique<SocketDirectory>();
}

void Orchestrator::openDiagnostics(const std::optional<CheckpointInfo>& from) {
  const std::string path = layout::path(opts_.outDir, layout::kDiagnostics);
  writing_ = path;
  if (from && from->manifest.at("files").contains(kDiagnosticsCopy)) {
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    fs::remove(tmp);  // then created exclusively by the copy, never through a link
    guardSpace(tmp, [&] {
      fs::copy_file(from->path + "/" + kDiagnosticsCopy, tmp);
      fs::rename(tmp, path);
    });
    log::info(strformat("%s rebuilt from the checkpoint at window %llu", path.c_str(),
                        static_cast<unsigned long long>(from->window)));
  } else if (from && fs::exists(path)) {
    // A checkpoint of an older format, without a copy: keep the rows if the file is readable.
    try {
      DiagnosticsSeries probe(path);
    } catch (const std::exception& e) {
      log::warn(strformat("%s is unreadable (%s); its rows up to window %llu are lost, the series restarts there",
                          path.c_str(), e.what(), static_cast<unsigned long long>(from->window)));
      fs::remove(path);
    }
  } else {
    fs::remove(path);  // window 0: whatever an earlier session left is not trusted
  }
  series_ = std::make_unique<DiagnosticsSeries>(path);
  writing_.clear();
}

std::optional<CheckpointInfo> Orchestrator::startingCheckpoint() {
  if (opts_.start == StartMode::Fresh) return std::nullopt;
  if (opts_.start == StartMode::Restart) {
    CheckpointInfo info;
    try {
      info = CheckpointStore::verify(opts_.restartPath);
    } catch (const CheckpointError& e) {
      throw RunError(std::string("--restart: ") + e.what());
    }
    checkManifest(info, cfg_, opts_.force, true);
    return info;
  }
  std::vector<std::string> warnings;
  auto info = olderCheckpoint(UINT64_MAX, warnings);
  for (auto& w : warnings) log::warn(w);
  if (info) return info;
  if (!hasCompleteCheckpoint(opts_.outDir)) {
    log::info("--resume: no complete checkpoint in '" + store_->root() +
              "' (the run ended before its first one); starting again from window 0");
    return std::nullopt;
  }
  // Every checkpoint whole but of another configuration: the command, not the data, is
  // wrong (another config, or --force); a damaged one makes it a failure of the run.
  bool allWhole = true;
  for (uint64_t w : store_->windows()) {
    try {
      CheckpointStore::verify(store_->pathFor(w));
    } catch (const CheckpointError&) {
      allWhole = false;
    }
  }
  const std::string msg = "--resume: no usable checkpoint in '" + store_->root() +
                          "' (the warnings above say why); pass --force to accept one written with another "
                          "configuration, or remove that directory to start again from window 0";
  if (allWhole) throw UsageError(msg);
  throw RunError(msg);
}

std::optional<CheckpointInfo> Orchestrator::olderCheckpoint(uint64_t below, std::vector<std::string>& warnings) const {
  auto ws = store_->windows();
  for (auto it = ws.rbegin(); it != ws.rend(); ++it) {
    if (*it >= below) continue;
    try {
      auto info = CheckpointStore::verify(store_->pathFor(*it));
      checkManifest(info, cfg_, opts_.force, false);
      return info;
    } catch (const CheckpointError& e) {
      warnings.push_back(std::string("skipping checkpoint: ") + e.what());
    }
  }
  return std::nullopt;
}

void Orchestrator::launchAndConfigure(int attempt) {
  SupervisionSettings s{cfg_.replyTimeout, cfg_.startupTimeout, cfg_.shutdownGrace};
  const std::string logDir = layout::path(opts_.outDir, layout::kLogs);
  fluid_ = std::make_unique<ServiceClient>("fluid", pb::SERVICE_KIND_FLUID, cfg_.fluid, s, logDir, sockets_->path(),
                                           opts_.exeDir);
  dem_ = std::make_unique<ServiceClient>("dem", pb::SERVICE_KIND_DEM, cfg_.dem, s, logDir, sockets_->path(), opts_.exeDir);
  fluid_->start(attempt);
  dem_->start(attempt);
  // The report's deposit analysis reads the contact network of the particle snapshots.
  if (attempt == 0 && dem_->hasCapability(protocol::schema::kCapabilitySnapshot) &&
      !dem_->hasCapability(protocol::schema::kCapabilityContacts))
    log::warn("dem service '" + dem_->implementation() + "' does not advertise '" +
              protocol::schema::kCapabilityContacts +
              "': its particle snapshots lack the contact network, so the report will have no deposit analysis "
              "(protocol/SCHEMA.md)");
  for (auto* svc : {fluid_.get(), dem_.get()}) {
    auto env = makeEnvelope(0);
    *env.mutable_configure() = svc == fluid_.get() ? cfg_.fluidConfigure : cfg_.demConfigure;
    auto rep = svc->call(std::move(env), "configure", std::max(cfg_.replyTimeout, cfg_.startupTimeout));
    if (!rep.has_configure_done())
      throw ServiceFailure(svc->name(), ServiceFailure::Kind::Protocol,
                           svc->name() + " service answered configure with " + protocol::bodyName(rep), true);
    for (const auto& n : rep.configure_done().notes()) log::info(svc->name() + " service: " + n);
    for (const auto& w : rep.configure_done().warnings()) log::warn(svc->name() + " service: " + w);
    if (svc == fluid_.get()) {
      // The fluid's clean-bed spin-up at configure (fluid.spinup), for summary.json.
      nlohmann::json spin = nlohmann::json::object();
      for (const auto& sc : rep.configure_done().diagnostics().scalars())
        for (const auto& key : protocol::schema::spinup_keys::kAll)
          if (sc.name() == key.wire) spin[key.summary] = sc.value();
      if (!spin.empty()) {
        spin["meaning"] = "the clean-bed flow the fluid solved at configure, before t = 0, in pseudo-time steps of "
                          "fluid.spinup.dt (not simulated time); a restore replaces it with the checkpoint's flow";
        fluidSpinup_ = spin;
      }
    }
  }
}

void Orchestrator::resetFresh() {
  exchange_ = ExchangeState{};
  startWindow_ = 0;
  series_->truncateAfter(0);
  interval_.reset();
  snapshots_.dropAfter(0);
}

void Orchestrator::restore(const CheckpointInfo& info) {
  const auto& services = info.manifest.at("services");
  const std::string dir = fs::absolute(info.path).string();
  for (auto* svc : {fluid_.get(), dem_.get()}) {
    std::vector<std::string> files;
    for (const auto& f : services.at(svc->name()).at("files")) files.push_back(f.get<std::string>());
    requestRestore(*svc, info.window, dir, files, std::max(cfg_.replyTimeout, cfg_.startupTimeout));
  }
  exchange_ = readExchangeState(info.path + "/" + kStateFile, info.window, scheme_->name());
  startWindow_ = info.window;
  series_->truncateAfter(info.window);
  interval_.load(readDiagnosticsInterval(info.path + "/" + kStateFile));
  snapshots_.dropAfter(info.window);
  wallBase_ = info.manifest.value("orchestrator", nlohmann::json::object()).value("wall_seconds", 0.0);
  log::info(strformat("restored both services from %s (window %llu, t = %s s)", info.path.c_str(),
                      static_cast<unsigned long long>(info.window), formatDouble(cfg_.timeOf(info.window)).c_str()));
}

std::string Orchestrator::writeState(uint64_t window, const std::string& finalDir) {
  writing_ = strformat("the checkpoint at window %llu", static_cast<unsigned long long>(window));
  const std::string tmp = store_->beginTemp(window);
  nlohmann::json manifest = newManifest(cfg_, window);
  std::vector<std::string> files;
  nlohmann::json services = nlohmann::json::object();
  // Both services write at once; then the replies are collected.
  const std::vector<CouplingPeer*> peers{fluid_.get(), dem_.get()};
  const auto reported = requestCheckpoint(peers, window, fs::absolute(tmp).string());
  for (size_t i = 0; i < peers.size(); ++i) {
    nlohmann::json s;
    s["implementation"] = i == 0 ? fluid_->implementation() : dem_->implementation();
    files.insert(files.end(), reported[i].begin(), reported[i].end());
    s["files"] = reported[i];
    services[peers[i]->name()] = s;
  }
  writeExchangeState(tmp + "/" + kStateFile, window, scheme_->name(), cfg_.configHash, exchange_, interval_.save());
  files.push_back(kStateFile);
  if (finalDir.empty()) {
    series_->flush();
    guardSpace(tmp, [&] { return fs::copy_file(layout::path(opts_.outDir, layout::kDiagnostics), tmp + "/" + kDiagnosticsCopy); });
    files.push_back(kDiagnosticsCopy);
  }
  manifest["services"] = services;
  manifest["orchestrator"] = {{"file", kStateFile},
                              {"scheme", scheme_->name()},
                              {"windows_total", cfg_.windows},
                              {"wall_seconds", wallBase_ + (nowSeconds() - wallStart_)}};
  const std::string target = finalDir.empty() ? store_->pathFor(window) : finalDir;
  store_->commit(tmp, target, manifest, files);
  if (finalDir.empty()) store_->prune(cfg_.checkpointKeep);
  log::info(strformat("wrote %s (window %llu)", target.c_str(), static_cast<unsigned long long>(window)));
  writing_.clear();
  return target;
}

void Orchestrator::afterWindow(uint64_t window, const WindowResult& result, const WindowTiming& timing) {
  demWait_ += timing.demSeconds;
  fluidWait_ += timing.fluidSeconds;
  demCompute_ += protocol::scalar(result.dem, protocol::schema::kComputeSeconds, 0.0);
  fluidCompute_ += protocol::scalar(result.fluid, protocol::schema::kComputeSeconds, 0.0);
  interval_.add(result.fluid, result.dem);
  if (window % cfg_.diagnosticsEvery == 0 || window == cfg_.windows) {
    writing_ = layout::path(opts_.outDir, layout::kDiagnostics);
    series_->append(window, cfg_.timeOf(window), wallBase_ + (nowSeconds() - wallStart_), interval_);
    interval_.reset();
    for (const auto& w : result.dem.warnings()) log::warn("dem service: " + w);
    for (const auto& w : result.fluid.warnings()) log::warn("fluid service: " + w);
  }
  if (snapshots_.due(window)) {
    writing_ = strformat("the snapshot at window %llu in %s", static_cast<unsigned long long>(window),
                         layout::path(opts_.outDir, layout::kSnapshots).c_str());
    snapshots_.take(window, opts_.outDir, *dem_, *fluid_);
  }
  writing_.clear();
}

void Orchestrator::progress(uint64_t window, const WindowResult& result, bool force) {
  const double now = nowSeconds();
  // The rate of this process: windows advanced since the end of its first window (re-done
  // ones after a relaunch included) over the wall time since then. The launch, the
  // configure (a fluid spin-up can take minutes) and the first window's set-up are a
  // start-up transient, not the rate: extrapolated from, they made the first ETA read 55 h
  // for a run of minutes. Until a window has passed since that mark, no ETA ('?').
  if (rateMarkTime_ < 0) {
    rateMarkTime_ = now;
    rateMarkWindows_ = windowsThisSession_;
  }
  if (!force && now - lastProgress_ < cfg_.progressInterval) return;
  lastProgress_ = now;
  const double wall = now - wallStart_;
  const double done = static_cast<double>(windowsThisSession_ - rateMarkWindows_);
  const double left = static_cast<double>(cfg_.windows - window);
  const double eta = done > 0 && now > rateMarkTime_ ? (now - rateMarkTime_) / done * left : NAN;
  const std::string line = strformat(
      "window %llu/%llu  t=%.4e s  %.1f%%  wall %s  ETA %s | dem: %s | fluid: %s",
      static_cast<unsigned long long>(window), static_cast<unsigned long long>(cfg_.windows), cfg_.timeOf(window),
      100.0 * static_cast<double>(window) / static_cast<double>(cfg_.windows), formatDuration(wall).c_str(),
      formatDuration(eta).c_str(), shortDiag(result.dem).c_str(), shortDiag(result.fluid).c_str());
  if (!opts_.quiet) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  log::debug(line);
}

bool Orchestrator::writeSummary(const std::string& status, const std::string& reason) {
  // Rebuilt by this session, not merged into what an earlier (perhaps crashed) one left;
  // the report merges its read-out after a complete run.
  nlohmann::json j = nlohmann::json::object();
  j[summary::kStatus] = status;
  if (!reason.empty()) j[summary::kReason] = reason;
  j["run"] = cfg_.name;
  j[summary::kConfigHash] = cfg_.configHash;
  j["coupling_scheme"] = cfg_.scheme;
  j[summary::kWindows] = windowReached_;
  j[summary::kSimulatedTime] = cfg_.timeOf(windowReached_);
  j[summary::kWindowsPlanned] = cfg_.windows;
  j[summary::kSimulatedTimePlanned] = cfg_.timeOf(cfg_.windows);
  j["wall_seconds"] = wallBase_ + (nowSeconds() - wallStart_);
  j["recoveries"] = recoveries_;
  j["fluid_implementation"] = fluid_ ? fluid_->implementation() : "";
  j["dem_implementation"] = dem_ ? dem_->implementation() : "";
  if (!fluidSpinup_.is_null()) j["fluid_spinup"] = fluidSpinup_;
  if (series_) {
    // What a row of each series in diagnostics.h5 means (issue 10: no point samples).
    nlohmann::json cols = nlohmann::json::object();
    for (const auto& c : series_->columns()) cols[c] = meaningOf(c);
    j["diagnostics"] = {{"file", layout::kDiagnostics},
                        {"every_windows", cfg_.diagnosticsEvery},
                        {"rows", "each row describes every window since the previous row (interval_windows of them), "
                                 "not a sample of its last window"},
                        {"series", cols}};
  }
  j["time_split_this_session"] = {{"dem_wait_seconds", demWait_},
                                  {"fluid_wait_seconds", fluidWait_},
                                  {"dem_compute_seconds", demCompute_},
                                  {"fluid_compute_seconds", fluidCompute_},
                                  {"windows", windowsThisSession_}};
  nlohmann::json fin = nlohmann::json::object();
  for (const auto& s : lastResult_.fluid.scalars()) fin["fluid/" + s.name()] = s.value();
  for (const auto& s : lastResult_.dem.scalars()) fin["dem/" + s.name()] = s.value();
  j[summary::kFinalDiagnostics] = fin;
  try {
    summary::write(opts_.outDir, j);
  } catch (const std::runtime_error& e) {  // WriteError, DiskFullError
    // Absent rather than stale or empty: an earlier session's summary would tell another story.
    std::error_code ec;
    fs::remove(layout::path(opts_.outDir, layout::kSummary), ec);
    log::warn(std::string("summary.json not written: ") + e.what());
    summaryError_ = e.what();
    summaryDiskFull_ = dynamic_cast<const DiskFullError*>(&e) != nullptr;
    return false;
  }
  return true;
}

int Orchestrator::stopForDiskFull(const std::string& what) {
  std::string detail;
  outOfSpace(opts_.outDir, &detail);
  const std::string msg =
      strformat("No space left on device: cannot write %s (the filesystem of '%s' has %s): %s", writing_.c_str(),
                opts_.outDir.c_str(), detail.c_str(), what.c_str());
  log::error(msg);
  log::error("a full disk is not a service failure: the services are not relaunched");
  stopServices("the disk of the run directory is full");
  killServices();
  std::error_code ec;
  if (store_) {
    try {
      store_->removeTemps();  // the partial checkpoint: frees what it took
    } catch (const std::exception&) {
    }
  }
  series_.reset();  // closed here, while the process still runs, not by HDF5 at exit
  writeSummary("failed", msg);
  const bool haveCheckpoint = hasCompleteCheckpoint(opts_.outDir);
  std::fprintf(stderr,
               "orchestrator: stopped at window %llu: the disk of '%s' is full (%s).\n"
               "free space there, then continue with: orchestrator run %s --out %s --resume%s\n",
               static_cast<unsigned long long>(windowReached_), opts_.outDir.c_str(), detail.c_str(), cfg_.file.c_str(),
               opts_.outDir.c_str(), haveCheckpoint ? "" : " (no checkpoint yet: it starts again from window 0)");
  return kExitDiskFull;
}

void Orchestrator::stopServices(const std::string& reason) {
  if (fluid_) fluid_->stop(reason);
  if (dem_) dem_->stop(reason);
}

void Orchestrator::killServices() {
  if (fluid_) fluid_->kill();
  if (dem_) dem_->kill();
}

int Orchestrator::run() {
  wallStart_ = nowSeconds();
  std::optional<CheckpointInfo> from;
  try {
    prepareOutput();
    from = startingCheckpoint();
    openDiagnostics(from);
  } catch (const DiskFullError& e) {
    if (writing_.empty()) writing_ = "the run directory";
    return stopForDiskFull(e.what());
  }
  windowReached_ = from ? from->window : 0;
  log::info(strformat("run '%s': %llu windows of %s s, %u DEM sub-steps each, %s coupling, config hash %s",
                      cfg_.name.c_str(), static_cast<unsigned long long>(cfg_.windows),
                      formatDouble(cfg_.dtFluid).c_str(), cfg_.substeps, cfg_.scheme.c_str(),
                      cfg_.configHash.substr(0, 12).c_str()));
  Recovery rec;
  while (true) {
    bool restoring = false;
    try {
      launchAndConfigure(rec.attempt);
      if (from) {
        restoring = true;
        restore(*from);
        restoring = false;
      } else {
        resetFresh();
        if (snapshots_.due(0)) snapshots_.take(0, opts_.outDir, *dem_, *fluid_);
      }
      return runWindows(from, rec);
    } catch (const DiskFullError& e) {
      return stopForDiskFull(e.what());
    } catch (const ServiceFailure& f) {
      if (f.kind() == ServiceFailure::Kind::DiskFull) return stopForDiskFull(f.what());
      if (restoring) {
        if (fallBack(from, rec, f.what())) continue;
        return failedRestart(f.what());
      }
      if (const std::optional<int> code = recover(f, from, rec)) return *code;
    } catch (const std::exception& e) {
      // Our own reading or writing: the orchestrator state of a checkpoint (restore), the
      // diagnostics, a checkpoint's files, the snapshot index.
      if (restoring) {
        if (fallBack(from, rec, e.what())) continue;
        return failedRestart(e.what());
      }
      writeSummary("failed", e.what());
      throw;
    }
  }
}

int Orchestrator::runWindows(std::optional<CheckpointInfo>& from, Recovery& rec) {
  uint64_t window = startWindow_;
  windowReached_ = window;
  while (window < cfg_.windows) {
    WindowTiming timing;
    WindowResult result = scheme_->advance(window, *fluid_, *dem_, exchange_, timing);
    ++window;
    ++windowsThisSession_;
    windowReached_ = window;
    if (rec.failures > 0 && window > rec.failureWindow) rec.failures = 0;
    afterWindow(window, result, timing);
    lastResult_ = std::move(result);
    progress(window, lastResult_, window == cfg_.windows);
    const bool periodic = cfg_.checkpointEvery > 0 && window % cfg_.checkpointEvery == 0 && window < cfg_.windows;
    if (periodic || (stopRequested() && window < cfg_.windows)) {
      const std::string p = writeState(window, "");
      from = CheckpointStore::verify(p);
      series_->flush();
    }
    if (stopRequested() && window < cfg_.windows) {
      stopServices("interrupted");
      writeSummary("stopped", "interrupted by a signal");
      std::printf("stopped at window %llu (t = %s s) with a checkpoint in %s\nresume with: orchestrator run %s --out %s --resume\n",
                  static_cast<unsigned long long>(window), formatDouble(cfg_.timeOf(window)).c_str(),
                  store_->pathFor(window).c_str(), cfg_.file.c_str(), opts_.outDir.c_str());
      std::fflush(stdout);
      log::info("interrupted; checkpoint written at window " + std::to_string(window));
      return 0;
    }
  }
  return finishRun();
}

int Orchestrator::finishRun() {
  writeState(cfg_.windows, layout::path(opts_.outDir, layout::kFinal));
  writing_ = layout::path(opts_.outDir, layout::kDiagnostics);
  series_->flush();
  writing_.clear();
  stopServices("run complete");
  writing_ = layout::path(opts_.outDir, layout::kSummary);
  if (!writeSummary("complete")) {
    series_.reset();
    if (summaryDiskFull_) {
      std::string detail;
      outOfSpace(opts_.outDir, &detail);
      log::error(strformat("No space left on device: the run is complete (final/ written) but %s could not be "
                           "written (the filesystem of '%s' has %s)",
                           writing_.c_str(), opts_.outDir.c_str(), detail.c_str()));
      std::fprintf(stderr,
                   "orchestrator: free space, then write the summary again with: orchestrator run %s --out %s "
                   "--resume (it redoes the windows after the last checkpoint)\n",
                   cfg_.file.c_str(), opts_.outDir.c_str());
      return kExitDiskFull;
    }
    log::error("the run is complete (final/ written) but its summary is not: " + summaryError_);
    return 1;
  }
  writing_.clear();
  series_.reset();  // close diagnostics.h5 before the report reads it
  if (opts_.afterComplete) {
    try {
      opts_.afterComplete(opts_.outDir, cfg_);
    } catch (const std::exception& e) {
      log::warn(std::string("report: ") + e.what() + " (the run itself is complete; rerun 'orchestrator report')");
    }
  }
  log::info(strformat("run complete: %llu windows, t = %s s, wall %s", static_cast<unsigned long long>(cfg_.windows),
                      formatDouble(cfg_.timeOf(cfg_.windows)).c_str(), formatDuration(nowSeconds() - wallStart_).c_str()));
  return 0;
}

bool Orchestrator::fallBack(std::optional<CheckpointInfo>& from, Recovery& rec, const std::string& why) {
  // A checkpoint whose checksums match but that the services (or we) cannot restore is
  // skipped like a corrupt one: the next older one, else window 0. False when there is
  // nothing to fall back to (a --restart checkpoint of the user's choice).
  log::warn(strformat("checkpoint '%s' verified but did not restore: %s", from->path.c_str(), why.c_str()));
  for (auto* svc : {fluid_.get(), dem_.get()})
    if (svc) svc->stop("restore failed", std::min(1.0, cfg_.shutdownGrace));
  killServices();
  if (fs::path(from->path).parent_path() != fs::path(store_->root())) return false;
  rec.unrestorable.insert(from->window);
  from = newestRestorable(from->window, rec);
  log::warn("falling back to " + (from ? "the older checkpoint at window " + std::to_string(from->window)
                                       : std::string("window 0 (no older checkpoint)")));
  ++rec.attempt;
  return true;
}

int Orchestrator::failedRestart(const std::string& why) {
  writeSummary("failed", why);
  log::error("the checkpoint given to --restart cannot be restored; stopping");
  return 1;
}

std::optional<CheckpointInfo> Orchestrator::newestRestorable(uint64_t below, const Recovery& rec) const {
  std::vector<std::string> warnings;
  std::optional<CheckpointInfo> c = olderCheckpoint(below, warnings);
  while (c && rec.unrestorable.count(c->window)) c = olderCheckpoint(c->window, warnings);
  for (auto& w : warnings) log::warn(w);
  return c;
}

std::optional<int> Orchestrator::recover(const ServiceFailure& f, std::optional<CheckpointInfo>& from, Recovery& rec) {
  log::error(f.what());
  // Let live peers log the error we sent them and exit; a hung one is killed after 1 s.
  for (auto* svc : {fluid_.get(), dem_.get()})
    if (svc) svc->stop("failure: " + f.service() + " service", std::min(1.0, cfg_.shutdownGrace));
  killServices();
  if (!f.retryable()) {
    writeSummary("failed", f.what());
    log::error("this failure cannot be cured by a relaunch; stopping");
    return 1;
  }
  ++rec.failures;
  rec.failureWindow = std::max(rec.failureWindow, windowReached_);
  if (rec.failures >= cfg_.maxFailures) {
    writeSummary("failed", f.what());
    log::error(strformat("stopping after %u consecutive failures; the last: %s", rec.failures, f.what()));
    return 1;
  }
  from = newestRestorable(UINT64_MAX, rec);
  if (from) {
    try {
      checkManifest(*from, cfg_, opts_.force, true);
    } catch (const std::exception& e) {
      log::error(e.what());
      writeSummary("failed", e.what());
      return 1;
    }
  }
  ++rec.attempt;
  ++recoveries_;
  log::warn(strformat("failure %u of at most %u: relaunching both services and restarting from %s", rec.failures,
                      cfg_.maxFailures,
                      from ? ("the checkpoint at window " + std::to_string(from->window)).c_str() : "window 0"));
  if (stopRequested()) {
    log::info("interrupt received during recovery; stopping");
    writeSummary("stopped", "interrupted by a signal during a recovery");
    return 0;
  }
  return std::nullopt;
}

}  // namespace cfddem::orch
