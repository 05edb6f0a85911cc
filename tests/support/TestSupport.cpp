#include "TestSupport.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace cfddem::test {

namespace fs = std::filesystem;

std::string binDir() { return CFDDEM_TEST_BIN_DIR; }
std::string sourceDir() { return CFDDEM_TEST_SOURCE_DIR; }
std::string bin(const std::string& name) { return binDir() + "/" + name; }

TempDir::TempDir(const std::string& tag) {
  const char* base = std::getenv("TMPDIR");
  std::string templ = std::string(base && *base ? base : "/tmp") + "/cfddem-test-" + tag + "-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed for " + templ);
  path_ = buf.data();
}

TempDir::~TempDir() {
  if (std::getenv("CFDDEM_KEEP_TEST_DIRS")) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

namespace {
pid_t spawn(const std::vector<std::string>& argv, int outFd, const std::string& workDir) {
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    if (!workDir.empty() && ::chdir(workDir.c_str()) != 0) ::_exit(126);
    ::dup2(outFd, STDOUT_FILENO);
    ::dup2(outFd, STDERR_FILENO);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  return pid;
}
void fillResult(ProcessResult& r, int status) {
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
}
}  // namespace

ProcessResult runProcess(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                         const std::string& workDir) {
  char name[] = "/tmp/cfddem-test-out-XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn(argv, fd, workDir);
  ::close(fd);
  ProcessResult r;
  int status = 0;
  const auto deadline = t0 + timeout;
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  fillResult(r, status);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.output = slurp(name);
  ::unlink(name);
  return r;
}

BackgroundProcess::BackgroundProcess(const std::vector<std::string>& argv, const std::string& outputFile)
    : outputFile_(outputFile), start_(std::chrono::steady_clock::now()) {
  const int fd = ::open(outputFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + outputFile);
  pid_ = spawn(argv, fd, "");
  ::close(fd);
}

BackgroundProcess::~BackgroundProcess() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
  }
}

void BackgroundProcess::signal(int sig) { ::kill(pid_, sig); }

bool BackgroundProcess::running() {
  if (reaped_) return false;
  if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

ProcessResult BackgroundProcess::wait(std::chrono::milliseconds timeout) {
  ProcessResult r;
  const bool ended = waitFor([&] { return !running(); }, timeout);
  if (!ended) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    reaped_ = true;
    r.timedOut = true;
  }
  fillResult(r, status_);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  r.output = slurp(outputFile_);
  return r;
}

bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (condition()) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

namespace {
void setPath(YAML::Node root, const std::string& path, const std::string& value) {
  std::vector<std::string> keys;
  std::stringstream ss(path);
  std::string k;
  while (std::getline(ss, k, '.')) keys.push_back(k);
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < keys.size(); ++i) chain.push_back(chain.back()[keys[i]]);
  if (value == "<delete>") chain.back().remove(keys.back());
  else chain.back()[keys.back()] = YAML::Load(value);
}
}  // namespace

void writeCase(const std::string& baseFile, const std::vector<std::pair<std::string, std::string>>& overrides,
               const std::string& outFile) {
  YAML::Node root = YAML::LoadFile(baseFile);
  for (const auto& [path, value] : overrides) setPath(root, path, value);
  std::ofstream out(outFile);
  out << YAML::Dump(root) << "\n";
}

std::string mockBaseCase() { return sourceDir() + "/tests/integration/cases/mock_base.yaml"; }

std::string writeMockCase(const TempDir& dir, const std::vector<std::pair<std::string, std::string>>& overrides,
                          const std::string& name) {
  const std::string file = dir / name;
  writeCase(mockBaseCase(), overrides, file);
  return file;
}

bool h5Identical(const std::string& a, const std::string& b, std::string* report) {
  auto r = runProcess({"/usr/bin/h5diff", "-r", a, b}, std::chrono::seconds(60));
  if (report) *report = r.output;
  return r.exitCode == 0;
}

}  // namespace cfddem::test
