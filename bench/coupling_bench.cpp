// coupling_bench: per-window coupling cost with the mock peers (1000 particles), over
// ipc:// and tcp://127.0.0.1, beside a bare ZeroMQ exchange of the same payload measured
// in the same run (issue 2, item 9).
//
// Coupled: the orchestrator's ServiceClient + SerialScheme drive mock_dem and mock_fluid
// (separate processes, one DEM sub-step so they compute next to nothing); the cost of a
// window is its wall time minus the compute time the mocks report.
// Bare: the same four messages per window (samples to the DEM, states back, states to the
// fluid, samples back), with the byte sizes measured in the coupled run, between this
// process and two echo processes that hold pre-built replies: raw zmq_send/zmq_recv on
// DEALER sockets, no encoding. Over tcp the coupled services speak CURVE (issue 13), so tcp
// also gets a bare exchange with CURVE on both sockets (this process the server, the echo
// peers clients, as the orchestrator and the services): the like-for-like reference; the
// plain one is printed beside it.
//
// usage: coupling_bench [--windows N] [--warmup N]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "CouplingScheme.hpp"
#include "RunConfig.hpp"
#include "ServiceClient.hpp"
#include "cfddem/common/Allocator.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/protocol/Messages.hpp"

using namespace cfddem;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  double mean = 0, p50 = 0, p99 = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(v.size())))];
  return s;
}

std::string selfExe() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

/// CURVE keys of the bare exchange (Z85 text, 40 characters each).
struct BareCurve {
  char serverPublic[41] = {}, serverSecret[41] = {}, clientPublic[41] = {}, clientSecret[41] = {};
  bool on = false;
};

/// Echo peer: answers every message with a pre-built buffer of `replyBytes`; with keys, a
/// CURVE client of the server key.
int barePeer(const std::string& endpoint, size_t replyBytes, const char* serverPublic = nullptr,
             const char* clientPublic = nullptr, const char* clientSecret = nullptr) {
  void* ctx = zmq_ctx_new();
  void* s = zmq_socket(ctx, ZMQ_DEALER);
  int linger = 0;
  zmq_setsockopt(s, ZMQ_LINGER, &linger, sizeof linger);
  if (serverPublic) {
    zmq_setsockopt(s, ZMQ_CURVE_SERVERKEY, serverPublic, 40);
    zmq_setsockopt(s, ZMQ_CURVE_PUBLICKEY, clientPublic, 40);
    zmq_setsockopt(s, ZMQ_CURVE_SECRETKEY, clientSecret, 40);
  }
  if (zmq_connect(s, endpoint.c_str()) != 0) return 1;
  std::vector<char> reply(replyBytes, 'x');
  zmq_msg_t msg;
  zmq_msg_init(&msg);
  while (true) {
    if (zmq_msg_recv(&msg, s, 0) < 0) break;
    if (zmq_msg_size(&msg) == 1) break;  // stop marker
    zmq_send(s, reply.data(), reply.size(), 0);
  }
  zmq_msg_close(&msg);
  zmq_close(s);
  zmq_ctx_term(ctx);
  return 0;
}

struct Sizes {
  size_t toDem = 0, fromDem = 0, toFluid = 0, fromFluid = 0;
};

pid_t spawnPeer(const std::string& endpoint, size_t replyBytes, const BareCurve& k) {
  const std::string bytes = std::to_string(replyBytes);
  const std::string exe = selfExe();
  const pid_t pid = fork();
  if (pid == 0) {
    if (k.on)
      execl(exe.c_str(), exe.c_str(), "--bare-peer", endpoint.c_str(), bytes.c_str(), k.serverPublic, k.clientPublic,
            k.clientSecret, static_cast<char*>(nullptr));
    else
      execl(exe.c_str(), exe.c_str(), "--bare-peer", endpoint.c_str(), bytes.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

std::vector<double> bareWindows(const std::string& transport, const Sizes& sz, int warmup, int windows,
                                const std::string& tmp, bool curve) {
  void* ctx = zmq_ctx_new();
  void* dem = zmq_socket(ctx, ZMQ_DEALER);
  void* fluid = zmq_socket(ctx, ZMQ_DEALER);
  BareCurve keys;
  if (curve) {
    keys.on = zmq_curve_keypair(keys.serverPublic, keys.serverSecret) == 0 &&
              zmq_curve_keypair(keys.clientPublic, keys.clientSecret) == 0;
    if (!keys.on) {
      std::fprintf(stderr, "coupling_bench: this libzmq has no CURVE\n");
      std::exit(1);
    }
    const int server = 1;
    for (void* s : {dem, fluid}) {
      zmq_setsockopt(s, ZMQ_CURVE_SERVER, &server, sizeof server);
      zmq_setsockopt(s, ZMQ_CURVE_SECRETKEY, keys.serverSecret, 40);
    }
  }
  std::string epDem, epFluid;
  if (transport == "ipc") {
    epDem = "ipc://" + tmp + "/bare-dem.sock";
    epFluid = "ipc://" + tmp + "/bare-fluid.sock";
    zmq_bind(dem, epDem.c_str());
    zmq_bind(fluid, epFluid.c_str());
  } else {
    zmq_bind(dem, "tcp://127.0.0.1:*");
    zmq_bind(fluid, "tcp://127.0.0.1:*");
    char buf[256];
    size_t len = sizeof buf;
    zmq_getsockopt(dem, ZMQ_LAST_ENDPOINT, buf, &len);
    epDem = buf;
    len = sizeof buf;
    zmq_getsockopt(fluid, ZMQ_LAST_ENDPOINT, buf, &len);
    epFluid = buf;
  }
  const pid_t pd = spawnPeer(epDem, sz.fromDem, keys);
  const pid_t pf = spawnPeer(epFluid, sz.fromFluid, keys);
  std::vector<char> toDem(sz.toDem, 'a'), toFluid(sz.toFluid, 'b');
  zmq_msg_t msg;
  zmq_msg_init(&msg);
  std::vector<double> out;
  for (int w = 0; w < warmup + windows; ++w) {
    const auto t0 = Clock::now();
    zmq_send(dem, toDem.data(), toDem.size(), 0);
    zmq_msg_recv(&msg, dem, 0);
    zmq_send(fluid, toFluid.data(), toFluid.size(), 0);
    zmq_msg_recv(&msg, fluid, 0);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (w >= warmup) out.push_back(us);
  }
  zmq_send(dem, "q", 1, 0);
  zmq_send(fluid, "q", 1, 0);
  zmq_msg_close(&msg);
  waitpid(pd, nullptr, 0);
  waitpid(pf, nullptr, 0);
  int linger = 0;
  zmq_setsockopt(dem, ZMQ_LINGER, &linger, sizeof linger);
  zmq_setsockopt(fluid, ZMQ_LINGER, &linger, sizeof linger);
  zmq_close(dem);
  zmq_close(fluid);
  zmq_ctx_term(ctx);
  return out;
}

std::vector<double> coupledWindows(const std::string& transport, int warmup, int windows, const std::string& tmp,
                                   Sizes& sizes, double& computeUs) {
  const std::string exeDir = std::filesystem::path(selfExe()).parent_path().string();
  orch::RunConfig cfg = orch::loadRunConfig(std::string(CFDDEM_BENCH_SOURCE_DIR) + "/coupling_bench.yaml");
  cfg.fluid.endpoint = cfg.dem.endpoint = transport;
  orch::SupervisionSettings s{30, 30, 5};
  orch::ServiceClient fluid("fluid", v1::SERVICE_KIND_FLUID, cfg.fluid, s, tmp, tmp, exeDir);
  orch::ServiceClient dem("dem", v1::SERVICE_KIND_DEM, cfg.dem, s, tmp, tmp, exeDir);
  fluid.start(0);
  dem.start(0);
  for (auto* svc : {&fluid, &dem}) {
    auto env = protocol::makeEnvelope(0);
    *env.mutable_configure() = svc == &fluid ? cfg.fluidConfigure : cfg.demConfigure;
    svc->call(env, "configure");
  }
  orch::SerialScheme scheme(cfg.dtFluid);
  orch::ExchangeState ex;
  std::vector<double> out;
  double compute = 0;
  for (int w = 0; w < warmup + windows; ++w) {
    orch::WindowTiming timing;
    const size_t toDem = [&] {
      v1::Envelope e = protocol::makeEnvelope(1);
      *e.mutable_advance()->mutable_samples() = ex.samplesForDem;
      return e.ByteSizeLong();
    }();
    const auto t0 = Clock::now();
    auto r = scheme.advance(static_cast<uint64_t>(w), fluid, dem, ex, timing);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    const double c = 1e6 * (protocol::scalar(r.dem, "compute_seconds") + protocol::scalar(r.fluid, "compute_seconds"));
    if (w >= warmup) {
      out.push_back(us - c);
      compute += c;
    }
    if (w == warmup + windows - 1) {
      sizes.toDem = toDem;
      // Sizes of the other three messages of a window, as the scheme builds them.
      v1::Envelope e = protocol::makeEnvelope(1);
      auto* st = e.mutable_advance_done()->mutable_particles();
      const int n = ex.samplesForDem.id_size();
      for (int i = 0; i < n; ++i) {
        st->add_id(i + 1);
        st->add_radius(1.0);
        for (int k = 0; k < 3; ++k) {
          st->add_position(1.0);
          st->add_velocity(1.0);
          st->add_mean_drag(1.0);
        }
      }
      *e.mutable_advance_done()->mutable_diagnostics() = r.dem;
      sizes.fromDem = e.ByteSizeLong();
      sizes.toFluid = sizes.fromDem;
      v1::Envelope f = protocol::makeEnvelope(1);
      *f.mutable_advance_done()->mutable_samples() = ex.samplesForDem;
      *f.mutable_advance_done()->mutable_diagnostics() = r.fluid;
      sizes.fromFluid = f.ByteSizeLong();
    }
  }
  computeUs = compute / windows;
  fluid.stop("bench done");
  dem.stop("bench done");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  // The same allocator setting as the orchestrator and the services, for both measurements.
  tuneAllocatorForMessages();
  if (argc >= 7 && std::string(argv[1]) == "--bare-peer")
    return barePeer(argv[2], std::stoul(argv[3]), argv[4], argv[5], argv[6]);
  if (argc >= 4 && std::string(argv[1]) == "--bare-peer") return barePeer(argv[2], std::stoul(argv[3]));
  int windows = 3000, warmup = 300;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--windows") windows = std::stoi(argv[i + 1]);
    else if (a == "--warmup") warmup = std::stoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: coupling_bench [--windows N] [--warmup N]\n");
      return 2;
    }
  }
  log::setLevel(log::Level::Warn);
  signal(SIGPIPE, SIG_IGN);
  char tmpl[] = "/tmp/cfddem-bench-XXXXXX";
  const std::string tmp = mkdtemp(tmpl);
  std::printf("coupling_bench: 1000 particles, %d windows after %d warm-up, serial scheme, mock peers\n", windows, warmup);
  std::printf("%-5s %-8s %10s %10s %10s\n", "", "", "mean_us", "p50_us", "p99_us");
  double worst = 0;
  for (const std::string transport : {"ipc", "tcp"}) {
    Sizes sz;
    double computeUs = 0;
    const auto coupled = stats(coupledWindows(transport, warmup, windows, tmp, sz, computeUs));
    const auto bare = stats(bareWindows(transport, sz, warmup, windows, tmp, false));
    std::printf("%-5s %-8s %10.1f %10.1f %10.1f   (mock compute %.1f us/window excluded)\n", transport.c_str(),
                "coupled", coupled.mean, coupled.p50, coupled.p99, computeUs);
    std::printf("%-5s %-8s %10.1f %10.1f %10.1f   (bytes per window: %zu + %zu + %zu + %zu)\n", transport.c_str(),
                "bare", bare.mean, bare.p50, bare.p99, sz.toDem, sz.fromDem, sz.toFluid, sz.fromFluid);
    // tcp: the services speak CURVE, so the like-for-like reference is the CURVE exchange.
    Stats ref = bare;
    if (transport == "tcp") {
      ref = stats(bareWindows(transport, sz, warmup, windows, tmp, true));
      std::printf("%-5s %-8s %10.1f %10.1f %10.1f   (the same with CURVE on both sockets)\n", transport.c_str(),
                  "bare+cv", ref.mean, ref.p50, ref.p99);
      std::printf("%-5s ratio_mean_vs_plain %.2f\n", transport.c_str(), coupled.mean / bare.mean);
    }
    const double ratio = coupled.mean / ref.mean;
    std::printf("%-5s ratio_mean %.2f  ratio_p99 %.2f\n", transport.c_str(), ratio, coupled.p99 / ref.p99);
    worst = std::max(worst, ratio);
  }
  std::filesystem::remove_all(tmp);
  std::printf("worst_ratio_mean %.2f (target <= 1.5)\n", worst);
  return 0;
}
