#include "SlurmEngine.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "AtomicFile.hpp"
#include "ChildProcess.hpp"
#include "ConfigNode.hpp"
#include "RunLayout.hpp"
#include "Summary.hpp"
#include "cfddem/common/Log.hpp"
#include "cfddem/common/Strings.hpp"

extern char** environ;

namespace cfddem::orch {
namespace fs = std::filesystem;

namespace {

struct Captured {
  int status = -1;  // exit status; -1 when it could not run or was killed
  std::string out, err;
};

/// Runs argv (looked up in PATH) with stdin from /dev/null, capturing stdout and stderr.
Captured capture(const std::vector<std::string>& argv, const std::string& workDir = "") {
  Captured c;
  int outP[2], errP[2];
  if (::pipe2(outP, O_CLOEXEC) != 0) return c;
  if (::pipe2(errP, O_CLOEXEC) != 0) {
    ::close(outP[0]);
    ::close(outP[1]);
    return c;
  }
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int nul = ::open("/dev/null", O_RDONLY);
    if (nul >= 0) ::dup2(nul, STDIN_FILENO);
    ::dup2(outP[1], STDOUT_FILENO);
    ::dup2(errP[1], STDERR_FILENO);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (!workDir.empty() && ::chdir(workDir.c_str()) != 0) ::_exit(126);
    ::execvp(cargv[0], cargv.data());
    const char* msg = std::strerror(errno);
    (void)!::write(STDERR_FILENO, msg, std::strlen(msg));
    ::_exit(127);
  }
  ::close(outP[1]);
  ::close(errP[1]);
  if (pid < 0) {
    ::close(outP[0]);
    ::close(errP[0]);
    return c;
  }
  pollfd fds[2] = {{outP[0], POLLIN, 0}, {errP[0], POLLIN, 0}};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0)
        (i == 0 ? c.out : c.err).append(buf, static_cast<size_t>(n));
      else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

/// The executable `name` in PATH (empty when absent).
std::string inPath(const std::string& name) {
  const char* p = std::getenv("PATH");
  if (!p) return {};
  std::string path = p, dir;
  for (size_t i = 0; i <= path.size(); ++i) {
    if (i < path.size() && path[i] != ':') {
      dir += path[i];
      continue;
    }
    const std::string f = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(f.c_str(), X_OK) == 0 && fs::is_regular_file(f)) return f;
    dir.clear();
  }
  return {};
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string jobIdFile(const std::string& dir) { return dir + "/slurm/job_id"; }
std::string scriptFile(const std::string& dir) { return dir + "/slurm/sweep.sbatch"; }

std::string readJobId(const std::string& dir) {
  if (!fs::exists(jobIdFile(dir))) return {};
  try {
    return trim(readFile(jobIdFile(dir)));
  } catch (...) {
    return {};
  }
}

/// Lines "JOB_TASK<sep>STATE" (squeue, sacct) -> task index -> state; other lines skipped.
std::map<int, std::string> parseTaskStates(const std::string& text, char sep) {
  std::map<int, std::string> out;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string line = trim(text.substr(pos, eol - pos));
    pos = eol + 1;
    const size_t us = line.find('_'), at = line.find(sep);
    if (us == std::string::npos || at == std::string::npos || at < us) continue;
    try {
      out[std::stoi(line.substr(us + 1, at - us - 1))] = trim(line.substr(at + 1));
    } catch (...) {
    }
  }
  return out;
}

/// Array task index -> Slurm state code (PD, R, CG, ...) of the job's tasks still queued.
/// `ok` false when squeue could not answer.
std::map<int, std::string> queuedTasks(const std::string& jobId, bool* ok, std::string* error) {
  std::map<int, std::string> out;
  const Captured c = capture({"squeue", "-h", "-r", "-j", jobId, "-o", "%i %t"});
  *ok = c.status == 0;
  if (!*ok) {
    // A job that has left the queue (and slurmctld's memory) is "Invalid job id": none queued.
    if (c.err.find("Invalid job id") != std::string::npos)
      *ok = true;
    else if (error)
      *error = trim(c.err.empty() ? c.out : c.err);
    return out;
  }
  return parseTaskStates(c.out, ' ');
}

/// Array task index -> sacct state of finished tasks (empty where accounting is off).
std::map<int, std::string> accountedTasks(const std::string& jobId) {
  std::map<int, std::string> out;
  if (inPath("sacct").empty()) return out;
  const Captured c = capture({"sacct", "-n", "-P", "-X", "-j", jobId, "-o", "JobID,State"});
  if (c.status != 0) return out;
  return parseTaskStates(c.out, '|');
}

SweepConfig loadRecord(const std::string& dir) {
  const std::string f = dir + "/sweep.yaml";
  if (!fs::exists(f))
    throw ConfigError({f + ": missing; '" + dir +
                       "' is not a sweep directory (orchestrator sweep FILE --out DIR "
                       "writes it)"});
  return loadSweepConfig(f, HostChecks::Elsewhere);  // status and collect run on a login node
}

std::string summaryStatus(const std::string& caseDir) {
  const std::string sp = layout::path(caseDir, layout::kSummary);
  if (!fs::exists(sp)) return {};
  try {
    return nlohmann::json::parse(readFile(sp)).value(summary::kStatus, "");
  } catch (...) {
    return {};
  }
}

/// This task's own id for scontrol: JOB_TASK for an array task. Its SLURM_JOB_ID alone
/// will not do: one task of every array carries the array's id there, and `scontrol
/// requeue` of that id requeues the whole array, cancelling the other tasks in mid-run.
/// Empty outside Slurm.
std::string slurmTaskId() {
  const char* arrayJob = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* arrayTask = std::getenv("SLURM_ARRAY_TASK_ID");
  if (arrayJob && *arrayJob && arrayTask && *arrayTask) return std::string(arrayJob) + "_" + arrayTask;
  const char* job = std::getenv("SLURM_JOB_ID");
  return job && *job ? std::string(job) : std::string();
}

volatile sig_atomic_t gTaskStop = 0;
void onTaskSignal(int) { gTaskStop = 1; }

}  // namespace

std::string slurmArraySpec(const std::vector<int>& indicesIn, int throttle) {
  std::vector<int> ix = indicesIn;
  std::sort(ix.begin(), ix.end());
  ix.erase(std::unique(ix.begin(), ix.end()), ix.end());
  std::string out;
  for (size_t i = 0; i < ix.size();) {
    size_t j = i;
    while (j + 1 < ix.size() && ix[j + 1] == ix[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += std::to_string(ix[i]);
    if (j > i) out += "-" + std::to_string(ix[j]);
    i = j + 1;
  }
  if (throttle > 0) out += "%" + std::to_string(throttle);
  return out;
}

std::string slurmBatchScript(const SweepConfig& c, const SlurmScriptInputs& in) {
  const SlurmSettings& s = c.slurm;
  const auto cases = sweepCases(c);
  std::string t = "#!/bin/bash\n";
  t += "# generated by orchestrator sweep --engine slurm from " + c.file + ": one array task per case,\n";
  t += "# each run idempotently by `orchestrator sweep task` (complete: skipped; checkpoint: resumed).\n";
  t += "#SBATCH --job-name=" + c.name + "\n";
  t += "#SBATCH --array=" + slurmArraySpec(in.indices, s.throttle) + "\n";
  t += "#SBATCH --time=" + s.timeLimit + "\n";
  t += "#SBATCH --nodes=1\n";
  t += "#SBATCH --ntasks=1\n";
  t += "#SBATCH --cpus-per-task=" + std::to_string(s.cpusPerTask) + "\n";
  if (!s.partition.empty()) t += "#SBATCH --partition=" + s.partition + "\n";
  if (!s.account.empty()) t += "#SBATCH --account=" + s.account + "\n";
  t += "#SBATCH --requeue\n";
  // TERM to the batch shell (the task runner, exec'd below) before the limit: the run
  // finishes its window, checkpoints and exits 0; the runner then requeues the task.
  t += "#SBATCH --signal=B:TERM@" + std::to_string(s.signalSeconds) + "\n";
  t += "#SBATCH --open-mode=append\n";
  t += "#SBATCH --output=" + in.sweepDir + "/slurm/logs/task-%a.out\n";
  t += "#SBATCH --chdir=" + in.sweepDir + "\n";
  for (const auto& o : s.extraOptions) t += "#SBATCH " + o + "\n";
  t += "#\n# array task -> case:\n";
  for (int i : in.indices)
    if (i >= 0 && static_cast<size_t>(i) < cases.size())
      t += "#   " + std::to_string(i) + " " + cases[static_cast<size_t>(i)].name + "\n";
  t += "exec " + shellQuote(in.orchestrator) + " sweep task " + shellQuote(in.sweepDir) +
       " \"${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task}\"\n";
  return t;
}

void writeSweepRecord(const SweepConfig& c, const std::string& dir) {
  YAML::Node root = loadYamlText(c.yamlText.empty() ? readFile(c.file) : c.yamlText, c.file);
  root["sweep"]["base"] = fs::absolute(c.baseFile).lexically_normal().string();
  if (!root["sweep"]["name"]) root["sweep"]["name"] = c.name;
  YAML::Emitter e;
  e << root;
  writeFileAtomically(dir + "/sweep.yaml", std::string("# the sweep as run here, from ") + c.file +
                                               " (its base made absolute); read by sweep status and collect\n" +
                                               e.c_str() + "\n");
}

int submitSlurmSweep(const SweepConfig& c, const SweepOptions& o) {
  auto refuse = [](const std::string& why) {
    std::fprintf(stderr, "orchestrator sweep --engine slurm: %s; nothing was submitted.\n", why.c_str());
    return 1;
  };
  const std::string sbatch = inPath("sbatch");
  if (sbatch.empty()) return refuse("'sbatch' is not in PATH (is this a Slurm login node? module load slurm?)");
  const std::string exe = fs::absolute(o.exeDir.empty() ? std::string("orchestrator") : o.exeDir + "/orchestrator")
                              .lexically_normal()
                              .string();
  if (::access(exe.c_str(), X_OK) != 0) return refuse("the orchestrator executable '" + exe + "' is not found");
  const std::string dir = fs::absolute(o.outDir).lexically_normal().string();
  if (dir.find_first_of(" \t\n%'\"\\") != std::string::npos)
    return refuse("the sweep directory '" + dir +
                  "' has a space, quote, backslash or '%' (sbatch options and "
                  "file patterns cannot carry it)");
  // One submission at a time: a job of this directory still queued would run the same cases.
  if (const std::string prev = readJobId(dir); !prev.empty()) {
    bool ok = false;
    std::string err;
    const auto queued = queuedTasks(prev, &ok, &err);
    if (!ok) return refuse("cannot ask squeue about the previous job " + prev + " of " + dir + ": " + err);
    if (!queued.empty()) {
      refuse(strformat("job %s of %s still has %zu task(s) in the queue; wait for it (orchestrator sweep "
                       "status %s) or scancel %s first",
                       prev.c_str(), dir.c_str(), queued.size(), dir.c_str(), prev.c_str()));
      return 2;  // the directory is in use, as a run directory held by another session
    }
  }
  const auto cases = sweepCases(c);
  std::vector<int> todo;
  for (size_t i = 0; i < cases.size(); ++i)
    if (!sweepCaseComplete(c, cases[i], dir)) todo.push_back(static_cast<int>(i));
  fs::create_directories(dir + "/cases");
  fs::create_directories(dir + "/slurm/logs");
  writeSweepRecord(c, dir);
  if (todo.empty()) {
    std::printf("sweep %s: all %zu cases are complete in %s; nothing to submit (orchestrator sweep collect %s)\n",
                c.name.c_str(), cases.size(), dir.c_str(), dir.c_str());
    return 0;
  }
  for (int i : todo)
    writeFileAtomically(dir + "/cases/" + cases[static_cast<size_t>(i)].name + ".yaml",
                        sweepCaseYaml(c, cases[static_cast<size_t>(i)]));
  const std::string script = scriptFile(dir);
  writeFileAtomically(script, slurmBatchScript(c, {dir, exe, todo}));
  const Captured r = capture({sbatch, "--parsable", script}, dir);
  if (r.status != 0) {
    fs::remove(script);
    std::string why = trim(r.err.empty() ? r.out : r.err);
    return refuse(strformat("sbatch refused the job (%s): %s",
                            r.status < 0 ? "did not exit normally" : strformat("exit status %d", r.status).c_str(),
                            why.empty() ? "(no message)" : why.c_str()));
  }
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  const std::string printed = trim(r.out);
  const std::string id = printed.substr(0, printed.find(';'));
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    std::fprintf(stderr,
                 "orchestrator sweep --engine slurm: sbatch exited 0 but printed '%s', not a job id; the job may "
                 "have been submitted: check squeue -n %s, and scancel it before submitting again\n",
                 printed.c_str(), c.name.c_str());
    return 1;
  }
  try {
    writeFileAtomically(jobIdFile(dir), id + "\n");
    const std::time_t now = std::time(nullptr);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    std::string logText = fs::exists(dir + "/slurm/submissions.log") ? readFile(dir + "/slurm/submissions.log") : "";
    logText += id + " array=" + slurmArraySpec(todo, c.slurm.throttle) + " " + when + "\n";
    writeFileAtomically(dir + "/slurm/submissions.log", logText);
  } catch (const std::exception& e) {
    // Not recorded: not submitted either.
    const Captured cancel = capture({"scancel", id});
    fs::remove(jobIdFile(dir));
    std::fprintf(stderr,
                 "orchestrator sweep --engine slurm: job %s was submitted but its id could not be recorded (%s); %s\n",
                 id.c_str(), e.what(),
                 cancel.status == 0 ? "it was cancelled, nothing is left submitted"
                                    : ("scancel failed too: cancel it by hand: scancel " + id).c_str());
    return 1;
  }
  std::printf(
      "sweep %s: submitted Slurm job %s, %zu task(s) (array %s) of %zu cases; %zu already complete\n"
      "  follow:  orchestrator sweep status %s\n  tables:  orchestrator sweep collect %s\n",
      c.name.c_str(), id.c_str(), todo.size(), slurmArraySpec(todo, c.slurm.throttle).c_str(), cases.size(),
      cases.size() - todo.size(), dir.c_str(), dir.c_str());
  return 0;
}

int runSweepTask(const std::string& dirIn, int index, const std::string& exeDir) {
  const std::string dir = fs::absolute(dirIn).lexically_normal().string();
  const SweepConfig c = loadRecord(dir);
  const auto cases = sweepCases(c);
  if (index < 0 || static_cast<size_t>(index) >= cases.size()) {
    std::fprintf(stderr, "orchestrator sweep task: index %d is not a case of %s (0..%zu)\n", index, dir.c_str(),
                 cases.size() - 1);
    return 2;
  }
  const SweepCase& k = cases[static_cast<size_t>(index)];
  const std::string caseDir = dir + "/cases/" + k.name, cfgFile = dir + "/cases/" + k.name + ".yaml";
  if (sweepCaseComplete(c, k, dir)) {
    std::printf("case %s (task %d): complete, skipped\n", k.name.c_str(), index);
    return 0;
  }
  fs::create_directories(dir + "/cases");
  if (!fs::exists(cfgFile)) writeFileAtomically(cfgFile, sweepCaseYaml(c, k));
  const std::string exe = exeDir.empty() ? std::string("orchestrator") : exeDir + "/orchestrator";
  std::vector<std::string> argv{exe, "run", cfgFile, "--out", caseDir, "--quiet"};
  if (fs::exists(caseDir + "/checkpoints") && !fs::is_empty(caseDir + "/checkpoints")) {
    argv.push_back("--resume");
    std::printf("case %s (task %d): resuming from its newest checkpoint\n", k.name.c_str(), index);
  } else {
    if (fs::exists(caseDir)) fs::remove_all(caseDir);  // a start that never checkpointed
    std::printf("case %s (task %d): starting\n", k.name.c_str(), index);
  }
  std::fflush(stdout);
  struct sigaction sa {};
  sa.sa_handler = onTaskSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  ChildProcess run;
  try {
    run.start(argv, {}, dir + "/cases/" + k.name + ".log", dir + "/cases/" + k.name + ".log");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "case %s: cannot start the run: %s\n", k.name.c_str(), e.what());
    return 1;
  }
  bool forwarded = false;
  while (!run.waitExit(0.2)) {
    if (gTaskStop && !forwarded) {
      // The run finishes its window, writes a checkpoint and exits 0 (Signals.hpp).
      std::printf("case %s: TERM received, asking the run to checkpoint and stop\n", k.name.c_str());
      std::fflush(stdout);
      ::kill(run.pid(), SIGTERM);
      forwarded = true;
    }
  }
  const int st = run.waitStatus();
  const bool exited0 = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  if (exited0 && sweepCaseComplete(c, k, dir)) {
    std::printf("case %s: complete\n", k.name.c_str());
    return 0;
  }
  if (exited0 && gTaskStop) {
    const std::string job = slurmTaskId();
    // A plain scancel TERMs every process of the job (the run has checkpointed all the
    // same) and leaves it COMPLETING: cancelled by its owner, not to be brought back. The
    // TERM before the time limit and scancel --signal=TERM --batch leave it RUNNING.
    const Captured state = job.empty() ? Captured{} : capture({"squeue", "-h", "-j", job, "-o", "%T"});
    const std::string jobState = state.status == 0 ? trim(state.out) : std::string();
    if (!job.empty() && !jobState.empty() && jobState != "RUNNING") {
      std::printf("case %s: stopped with a checkpoint; %s is %s (cancelled), so it is not requeued: submit the sweep "
                  "again to resume it\n",
                  k.name.c_str(), job.c_str(), jobState.c_str());
    } else if (!job.empty()) {
      const Captured rq = capture({"scontrol", "requeue", job});
      if (rq.status == 0)
        std::printf("case %s: stopped with a checkpoint; task requeued (%s)\n", k.name.c_str(), job.c_str());
      else
        std::printf("case %s: stopped with a checkpoint; requeue of %s failed: %s (resubmit the sweep to resume)\n",
                    k.name.c_str(), job.c_str(), trim(rq.err).c_str());
    } else {
      std::printf("case %s: stopped with a checkpoint; run the task again to resume\n", k.name.c_str());
    }
    return 0;
  }
  std::fprintf(stderr, "case %s: the run ended with %s (status '%s'); end of %s.log:\n%s\n", k.name.c_str(),
               describeWaitStatus(st).c_str(), summaryStatus(caseDir).c_str(), k.name.c_str(),
               tailFile(dir + "/cases/" + k.name + ".log", 5).c_str());
  return WIFEXITED(st) && WEXITSTATUS(st) != 0 ? WEXITSTATUS(st) : 1;
}

int sweepStatus(const std::string& dirIn) {
  const std::string dir = fs::absolute(dirIn).lexically_normal().string();
  const SweepConfig c = loadRecord(dir);
  const auto cases = sweepCases(c);
  const std::string job = readJobId(dir);
  std::map<int, std::string> queued, accounted;
  bool queueOk = true;
  std::string queueError;
  if (!job.empty()) {
    if (inPath("squeue").empty()) {
      queueOk = false;
      queueError = "'squeue' is not in PATH";
    } else {
      queued = queuedTasks(job, &queueOk, &queueError);
    }
    accounted = accountedTasks(job);
  }
  int done = 0, running = 0, pending = 0, failed = 0, other = 0;
  std::printf("sweep %s in %s%s\n", c.name.c_str(), dir.c_str(),
              job.empty() ? " (no Slurm job recorded)" : (", Slurm job " + job).c_str());
  if (!queueOk)
    std::printf("  (squeue did not answer: %s; states from the run directories only)\n", queueError.c_str());
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& k = cases[i];
    const std::string caseDir = dir + "/cases/" + k.name;
    const int idx = static_cast<int>(i);
    std::string state, detail;
    const std::string st = summaryStatus(caseDir);
    if (sweepCaseComplete(c, k, dir)) {
      state = "done";
      ++done;
    } else if (queued.count(idx)) {
      const std::string q = queued[idx];
      if (q == "R" || q == "CG" || q == "CF" || q == "S" || q == "ST") {
        state = "running";
        ++running;
      } else {
        state = "pending";
        ++pending;
      }
      detail = "slurm " + q + (st == "stopped" ? ", resumes from its checkpoint" : "");
    } else {
      const std::string acct = accounted.count(idx) ? accounted[idx] : "";
      const bool ran = fs::exists(caseDir) || fs::exists(caseDir + ".log");
      if (st == "stopped" && acct.empty()) {
        state = "stopped";
        detail = "checkpointed, not queued: submit the sweep again to resume it";
        ++other;
      } else if (st == "failed" || (!acct.empty() && acct != "COMPLETED") || (!job.empty() && queueOk && ran)) {
        state = "failed";
        ++failed;
        detail = acct.empty() ? (st.empty() ? "not complete and no longer queued" : "summary: " + st) : "slurm " + acct;
      } else {
        state = ran ? (st.empty() ? "incomplete" : st) : "not started";
        ++other;
      }
    }
    std::printf("  %-3zu %-20s %-8s%s\n", i, k.name.c_str(), state.c_str(),
                detail.empty() ? "" : ("  " + detail).c_str());
    if (state == "failed") {
      std::string tail = tailFile(caseDir + ".log", 3);
      if (tail.empty()) tail = tailFile(dir + "/slurm/logs/task-" + std::to_string(i) + ".out", 3);
      size_t pos = 0;
      while (pos < tail.size()) {
        size_t eol = tail.find('\n', pos);
        if (eol == std::string::npos) eol = tail.size();
        std::printf("        | %s\n", tail.substr(pos, eol - pos).c_str());
        pos = eol + 1;
      }
    }
  }
  std::printf("%d done, %d running, %d pending, %d failed, %d other, of %zu\n", done, running, pending, failed, other,
              cases.size());
  return 0;
}

int sweepCollect(const std::string& dirIn) {
  const std::string dir = fs::absolute(dirIn).lexically_normal().string();
  const SweepConfig c = loadRecord(dir);
  const auto cases = sweepCases(c);
  size_t done = 0;
  for (const auto& k : cases) done += sweepCaseComplete(c, k, dir);
  writeSweepReport(c, dir);
  std::printf("sweep %s: %zu of %zu cases complete; tables, plots and calibration report in %s%s\n", c.name.c_str(),
              done, cases.size(), dir.c_str(),
              done < cases.size() ? " (the missing cases read 'missing' or their status)" : "");
  return 0;
}

}  // namespace cfddem::orch
