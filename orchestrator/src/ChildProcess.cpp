#include "ChildProcess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cfddem/common/Strings.hpp"

extern char** environ;

namespace cfddem::orch {

std::string describeWaitStatus(int status) {
  if (WIFEXITED(status)) return strformat("exit status %d", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return strformat("killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return strformat("wait status %d", status);
}

ChildProcess::~ChildProcess() { kill(); }

void ChildProcess::start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                         const std::string& stdoutPath, const std::string& stderrPath) {
  if (argv.empty()) throw std::runtime_error("empty command");
  stderrPath_ = stderrPath;
  // Everything the child needs is prepared before fork(): only async-signal-safe calls after.
  std::vector<std::string> envStore;
  for (char** e = environ; *e; ++e) envStore.emplace_back(*e);
  for (const auto& kv : env) envStore.push_back(kv);
  std::vector<char*> cargv, cenv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  for (const auto& e : envStore) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);

  int outFd = -1, errFd = -1;
  try {
    outFd = openForWriting(stdoutPath, true);
    errFd = openForWriting(stderrPath, true);
  } catch (const std::exception& e) {
    if (outFd >= 0) ::close(outFd);
    throw std::runtime_error(strformat("cannot open the log files of '%s': %s", argv[0].c_str(), e.what()));
  }
  // A pipe reports exec failure to the parent (closed on successful exec).
  int pipeFds[2];
  if (::pipe2(pipeFds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(outFd);
    ::close(errFd);
    throw std::runtime_error(strformat("fork failed: %s", std::strerror(errno)));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(outFd, STDOUT_FILENO);
    ::dup2(errFd, STDERR_FILENO);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (std::strchr(cargv[0], '/')) ::execve(cargv[0], cargv.data(), cenv.data());
    else ::execvpe(cargv[0], cargv.data(), cenv.data());
    const int err = errno;
    (void)!::write(pipeFds[1], &err, sizeof err);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that the group exists before we could signal it
  ::close(pipeFds[1]);
  ::close(outFd);
  ::close(errFd);
  int childErr = 0;
  const ssize_t n = ::read(pipeFds[0], &childErr, sizeof childErr);
  ::close(pipeFds[0]);
  pid_ = pid;
  ended_ = false;
  if (n == static_cast<ssize_t>(sizeof childErr)) {
    reap(true);
    throw std::runtime_error(strformat("cannot execute '%s': %s", argv[0].c_str(), std::strerror(childErr)));
  }
}

void ChildProcess::reap(bool block) {
  if (ended_ || pid_ < 0) return;
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, block ? 0 : WNOHANG);
  } while (r < 0 && errno == EINTR);
  if (r == pid_) {
    ended_ = true;
    status_ = status;
  } else if (r < 0) {
    ended_ = true;
    status_ = 0;
  }
}

bool ChildProcess::running() {
  reap(false);
  return !ended_;
}

std::optional<std::string> ChildProcess::exitDescription() {
  reap(false);
  if (!ended_) return std::nullopt;
  return describeWaitStatus(status_);
}

bool ChildProcess::waitExit(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (true) {
    reap(false);
    if (ended_) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::vector<std::string> ChildProcess::groupMembers() const {
  std::vector<std::string> out;
  if (pid_ <= 0) return out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;
    // "PID (COMM) STATE PPID PGRP ...": COMM may hold spaces and parentheses.
    const size_t open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos || close < open) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    long ppid = 0, pgrp = 0;
    if (!(rest >> state >> ppid >> pgrp)) continue;
    if (pgrp != pid_ || state == "Z" || state == "X") continue;
    out.push_back("pid " + name + " (" + stat.substr(open + 1, close - open - 1) + ")");
  }
  return out;
}

bool ChildProcess::signalGroupAndWait(int sig, double seconds) {
  // Once the process itself is reaped, its number stays reserved only while the group has
  // members: signal the group only while it has some.
  if (!ended_ || !groupMembers().empty()) ::kill(-pid_, sig);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (true) {
    reap(false);
    if (ended_ && groupMembers().empty()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string ChildProcess::stop(double graceSeconds) {
  if (pid_ < 0) return {};
  reap(false);
  const auto members = groupMembers();
  if (ended_ && members.empty()) return {};
  const std::string who = members.empty() ? "pid " + std::to_string(pid_) : join(members, ", ");
  if (signalGroupAndWait(SIGTERM, graceSeconds)) return who + " ended by SIGTERM";
  const std::string left = join(groupMembers(), ", ");
  signalGroupAndWait(SIGKILL, 2.0);
  if (!ended_) reap(true);
  return who + " sent SIGTERM; " + (left.empty() ? "pid " + std::to_string(pid_) : left) + " still there after " +
         formatDouble(graceSeconds) + " s, ended by SIGKILL";
}

std::string ChildProcess::kill() {
  if (pid_ < 0) return {};
  reap(false);
  const auto members = groupMembers();
  if (ended_ && members.empty()) return {};
  const std::string who = members.empty() ? "pid " + std::to_string(pid_) : join(members, ", ");
  signalGroupAndWait(SIGKILL, 2.0);
  if (!ended_) reap(true);
  return who + " ended by SIGKILL";
}

}  // namespace cfddem::orch
