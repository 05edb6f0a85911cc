#pragma once
// A service process launched by the orchestrator: own process group (a terminal Ctrl-C
// reaches only the orchestrator), killed with the orchestrator (PR_SET_PDEATHSIG),
// stdout and stderr to log files.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace cfddem::orch {

class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Starts argv[0] (searched in PATH when it has no '/'); throws std::runtime_error if
  /// it cannot be started. `env` entries "KEY=VALUE" are added to the environment.
  void start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
             const std::string& stdoutPath, const std::string& stderrPath);

  pid_t pid() const { return pid_; }
  bool running();
  /// Exit description once it has ended ("exit status 3", "killed by signal 9 (Killed)").
  std::optional<std::string> exitDescription();
  /// Raw wait status, valid once ended.
  int waitStatus() const { return status_; }
  /// Waits up to `seconds` for the process to end by itself; true when it has.
  bool waitExit(double seconds);
  /// SIGTERM, wait up to `graceSeconds`, then SIGKILL; reaps the process.
  void stop(double graceSeconds);
  void kill();
  const std::string& stderrPath() const { return stderrPath_; }

 private:
  void reap(bool block);
  pid_t pid_ = -1;
  bool ended_ = true;
  int status_ = 0;
  std::string stderrPath_;
};

/// Describes a wait status in words.
std::string describeWaitStatus(int status);

}  // namespace cfddem::orch
