#pragma once
// `orchestrator sweep FILE --engine slurm`: the sweep as one Slurm job array, one case per
// task (README, "On a cluster"). Slurm schedules; we only write the case configs and the batch
// script, submit it with `sbatch --parsable`, and record the job id in the sweep directory:
//   DIR/sweep.yaml              the sweep file with its base made absolute (status, collect)
//   DIR/cases/NAME.yaml         each case's run configuration
//   DIR/slurm/sweep.sbatch      the batch script (array of the cases not yet complete)
//   DIR/slurm/job_id            the submitted job's id (written only after sbatch accepted)
//   DIR/slurm/submissions.log   every submission: job id, array, time
//   DIR/slurm/logs/task-N.out   each task's Slurm output (appended across requeues)
// Each task runs `orchestrator sweep task DIR N`: idempotent (complete: skip; checkpoint:
// resume; else start), and on the TERM that Slurm sends before the time limit it has the
// run checkpoint and stop, then requeues itself; the requeued task resumes.
#include <string>
#include <vector>

#include "Sweep.hpp"

namespace cfddem::orch {

/// Array indices as Slurm's --array list with the throttle, e.g. "0-3,5,7-8%2".
std::string slurmArraySpec(const std::vector<int>& indices, int throttle);

struct SlurmScriptInputs {
  std::string sweepDir;      // absolute
  std::string orchestrator;  // absolute path of the orchestrator executable
  std::vector<int> indices;  // the array tasks (cases not yet complete)
};

/// The batch script (text) for the cases `in.indices` of `cfg`.
std::string slurmBatchScript(const SweepConfig& cfg, const SlurmScriptInputs& in);

/// Writes the configs and the script, submits, records the job id; the exit code (0
/// submitted or nothing left to do, 1 submission refused or impossible, 2 a job of the
/// directory still queued).
int submitSlurmSweep(const SweepConfig& cfg, const SweepOptions& opts);

/// `orchestrator sweep task DIR INDEX`: one case, idempotently (see above).
int runSweepTask(const std::string& dir, int index, const std::string& exeDir);

/// `orchestrator sweep status DIR`: each case done / running / pending / failed.
int sweepStatus(const std::string& dir);

/// `orchestrator sweep collect DIR`: tables, plots, calibration from the complete cases.
int sweepCollect(const std::string& dir);

/// Writes DIR/sweep.yaml: the sweep file with its base made absolute.
void writeSweepRecord(const SweepConfig& cfg, const std::string& dir);

}  // namespace cfddem::orch
