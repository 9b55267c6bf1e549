#pragma once
// `swarm experiment run MANIFEST --slurm [sbatch options]`: the manifest's jobs
// not done yet, submitted to a Slurm cluster as job arrays (docs/experiments.md,
// "On a Slurm cluster"). Each array task runs the very command `--jobs` runs
// locally (`swarm experiment job MANIFEST ID`), so a job resumes or is skipped
// the same way, and `swarm experiment report` gathers the same results
// whichever way the jobs ran.
#include <string>
#include <vector>

#include "cli/experiment.hpp"

namespace swarm::cli {

// The jobs in waves: wave 0 needs nothing not done, wave w + 1 needs wave w or
// earlier. Each wave is one array, run after the one before has succeeded
// (--dependency=afterok). Jobs already done are left out.
std::vector<std::vector<const experiment::Job*>> slurm_waves(const std::vector<experiment::Job>& jobs,
                                                            const std::vector<std::string>& done);

// Submits them with `sbatch` (and `sbatch_options` on every array), writing
// each wave's job list and script under MANIFEST_OUT/slurm/. Refuses, naming
// the Slurm job, while an earlier submission of the same manifest is still
// queued or running: submitting again would run its jobs twice. Returns the
// exit status for `swarm experiment`.
int submit_to_slurm(const experiment::Manifest& manifest, const std::vector<experiment::Job>& jobs,
                    const std::vector<std::string>& done, const std::string& swarm, int threads,
                    const std::vector<std::string>& sbatch_options);

}  // namespace swarm::cli
