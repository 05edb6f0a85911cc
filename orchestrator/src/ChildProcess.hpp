#pragma once
// A process launched by the orchestrator: own process group (a terminal Ctrl-C reaches only
// the orchestrator), killed with the orchestrator (PR_SET_PDEATHSIG), stdout and stderr to
// log files. Ending it ends its whole process group: a launcher's children (srun's,
// a shell's) are in that group, and signalling the launcher alone left them running under
// init. The teardown is bounded: TERM to the group, a wait of at most the grace, then KILL
// to what is left; it reports what it ended.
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
  /// it cannot be started. `env` entries "KEY=VALUE" are added to the environment. The log
  /// files are opened with openForWriting (never through a symbolic link).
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
  /// Ends the process group: SIGTERM, a wait of up to `graceSeconds` for every member to
  /// end, then SIGKILL to those left; reaps the process. Also ends what is left of the
  /// group after the process itself has exited (a launcher's orphaned children). Returns
  /// what was ended, e.g. "pid 12 (sh), pid 13 (sleep) ended by SIGTERM", empty when the
  /// group was already gone.
  std::string stop(double graceSeconds);
  /// SIGKILL to the process group at once; reaps the process. Returns what was ended.
  std::string kill();
  const std::string& stderrPath() const { return stderrPath_; }

 private:
  void reap(bool block);
  /// The live (not zombie) members of the process group, "pid N (name)" each.
  std::vector<std::string> groupMembers() const;
  /// Signals the group (or nothing when it has no live member); waits up to `seconds`
  /// for the process to be reaped and the group to be empty. True when it is.
  bool signalGroupAndWait(int sig, double seconds);
  pid_t pid_ = -1;
  bool ended_ = true;
  int status_ = 0;
  std::string stderrPath_;
};

/// Describes a wait status in words.
std::string describeWaitStatus(int status);

}  // namespace cfddem::orch
