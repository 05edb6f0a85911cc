#pragma once
// Helpers shared by the tests: fresh temporary directories, running executables with a
// deadline, waiting on conditions (never bare sleeps), YAML case overrides.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace cfddem::test {

/// Directory of the built executables and of the source tree (set by CMake).
std::string binDir();
std::string sourceDir();
std::string bin(const std::string& name);

/// A fresh, empty directory removed at destruction (kept if CFDDEM_KEEP_TEST_DIRS is set).
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& rel) const { return path_ + "/" + rel; }

 private:
  std::string path_;
};

struct ProcessResult {
  int exitCode = -1;   // -1 if killed by a signal
  int signal = 0;
  bool timedOut = false;
  std::string output;  // stdout and stderr interleaved
  double seconds = 0;
};

/// Runs argv to completion (killing it after `timeout`), capturing its output.
ProcessResult runProcess(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                         const std::string& workDir = "");

/// A process started in the background; output goes to a file.
class BackgroundProcess {
 public:
  BackgroundProcess(const std::vector<std::string>& argv, const std::string& outputFile);
  ~BackgroundProcess();
  int pid() const { return pid_; }
  void signal(int sig);
  /// Waits for exit; returns the result (timedOut if it had to be killed).
  ProcessResult wait(std::chrono::milliseconds timeout);
  bool running();

 private:
  int pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string outputFile_;
  std::chrono::steady_clock::time_point start_;
};

/// Polls `condition` until it holds or `timeout` passes; returns whether it held.
bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

/// Reads a file (empty string if missing).
std::string slurp(const std::string& path);
bool contains(const std::string& haystack, const std::string& needle);

/// Loads a YAML case, applies "a.b.c=value" style overrides (value parsed as YAML), and
/// writes the result to `outFile`.
void writeCase(const std::string& baseFile, const std::vector<std::pair<std::string, std::string>>& overrides,
               const std::string& outFile);

/// The mock integration case (tests/integration/cases/mock_base.yaml) with overrides, written
/// as `name` in `dir`; returns its path.
std::string mockBaseCase();
std::string writeMockCase(const TempDir& dir, const std::vector<std::pair<std::string, std::string>>& overrides,
                          const std::string& name = "case.yaml");

/// True when every dataset of two HDF5 files is equal (h5diff exit status 0).
bool h5Identical(const std::string& a, const std::string& b, std::string* report = nullptr);

}  // namespace cfddem::test
