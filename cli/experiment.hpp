#pragma once
// Experiment manifests (`swarm experiment`, docs/experiments.md): training
// jobs and the evaluations that compare their policies, as one YAML file that
// runs on one machine with --jobs N, or job by job on many (plan), and
// resumes after any interruption.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::cli::experiment {

class ManifestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// One learner trained with one recipe, once per seed.
struct Training {
  std::string id;        // names it in evaluations and in the output folders
  std::string algo;      // ppo | mappo | qmix
  std::string scenario;  // a scenario file
  std::string features;  // a preset, or empty for the scenario's own
  std::vector<std::string> overrides;  // key=value, as --set
  std::vector<std::uint64_t> seeds{0};
  long long steps = 0;
  // Further `swarm train` flags, e.g. {"lr-anneal", "2000000"} for --lr-anneal.
  std::vector<std::pair<std::string, std::string>> options;
};

// Policies played on the same seeds of one scenario (swarm compare), once, or
// once per value of a swept scenario key.
struct Evaluation {
  std::string id;
  std::string scenario;
  std::vector<std::string> overrides;
  // greedy, random, torch:PATH, torch-argmax:PATH, or a training's id
  // (every seed of it) or id@seed (one), which plays with its training's
  // belief model and features; the others with the evaluation scenario's.
  // Either form of a training may end in /STEPS: its numbered checkpoint
  // first at or after STEPS env steps instead of its final one.
  std::vector<std::string> policies;
  int episodes = 200;
  std::uint64_t seed = 0;
  bool per_step = false;                  // also the Figure 3 curves (compare --steps-csv)
  std::vector<int> figure_steps;          // Figure 2 of each policy's first episode (compare --figure)
  std::string sweep_key;                  // empty: no sweep
  std::vector<std::string> sweep_values;  // one comparison per value
};

struct Manifest {
  std::string path;         // the manifest file
  std::string name;         // results/<name>, runs/experiments/<name>
  std::string description;  // the opening of the report
  std::string out;          // where the jobs write: runs/experiments/<name> unless given
  // A script `report` runs last, /usr/bin/python3 SCRIPT RESULTS_DIR OUT: its
  // standard output (Markdown) closes the README (e.g. scripts/freshness_report.py).
  std::string analysis;
  // Whether the report draws a figure per evaluation (<evaluation>.png); a
  // manifest of many evaluations whose analysis draws its own says false.
  bool evaluation_figures = true;
  // Whether the report draws the trade-off of success against false claims:
  // one point per setting (evaluation, swept value, policy), the Pareto front
  // marked (pareto.csv, pareto.png).
  bool pareto = false;
  std::vector<Training> trainings;
  std::vector<Evaluation> evaluations;
};

// Reads and checks a manifest before anything runs: unknown keys (with the
// allowed ones), unknown algorithms, presets or policies, scenario files that
// are missing or bad, duplicate ids. Throws ManifestError naming the file,
// the line and what is allowed.
Manifest load_manifest(const std::string& path);

// One policy of an evaluation, as swarm compare gets it.
struct PolicyEntry {
  std::string label;  // greedy, or mappo@0 (mappo@0/1000000) for a trained one
  std::string spec;   // greedy, or torch:<out>/train/mappo/seed0
  // A trained policy plays with its training's belief model and feature
  // switches (what it observes, how stale evidence is weighted, what it was
  // rewarded for): swarm compare --policy-set.
  std::vector<std::string> overrides;
  // A numbered checkpoint of the run in `spec` instead of its final one: the
  // first at or after this many env steps (0: the final checkpoint). Which
  // file that is is known once the training is done (resolved_spec).
  long long at_steps = 0;
};

struct Job {
  enum class Kind { kTrain, kEvaluate };
  Kind kind = Kind::kTrain;
  std::string id;                     // train/<id>/seed<k>, eval/<id> or eval/<id>/<value>
  std::vector<std::string> needs;     // ids of the jobs that must be done first
  std::vector<std::string> needed_recipes;  // eval: the recipes of the trainings it plays, in `needs` order
  std::string out;                    // the run folder (train) or the comparison's file stem (eval)
  std::vector<std::string> args;      // the swarm command line after `swarm`, without --resume
  long long steps = 0;                // train: env steps when done
  std::vector<PolicyEntry> policies;  // eval
  std::string sweep_value;            // eval: the swept key's value, if any
  bool per_step = false;              // eval: writes <out>.steps.csv too
  std::vector<int> figure_steps;      // eval: writes <out>_figures/figure_<letter>.png too
};

// Every job of the manifest: the trainings (one per seed) first, then the
// evaluations, which need the trainings they play. `threads` goes to every
// swarm train as --threads.
std::vector<Job> jobs_of(const Manifest& manifest, int threads);
const Job& find_job(const std::vector<Job>& jobs, const std::string& id);

enum class JobState { kDone, kPartial, kPending, kStale };
// Done: a training's folder holds its done marker, an evaluation's CSV
// exists, each made by the job's recipe. Partial: a training with a checkpoint
// but no marker (it resumes). Stale: done, but by another recipe (the manifest
// was edited since): an evaluation runs again, a training is refused
// (stale_reason says why) rather than thrown away or silently reused.
JobState state_of(const Job& job);

// The job's recipe: its command line without --threads (the update workers
// never change a result), each numbered checkpoint named by its steps. A
// training's done marker and an evaluation's <out>.recipe.txt record it.
std::string recipe_of(const Job& job);
// Why a stale job is stale: the recipe it was made by beside the manifest's
// (and, for a training, what the user can do about it).
std::string stale_reason(const Job& job);

// Runs one job unless it is done: a partial training resumes (--resume), an
// evaluation writes its files under temporary names and renames them at the
// end, so a killed job never looks done. Output goes to <out>/logs/. Returns
// the exit code. `swarm` is the executable to run.
int run_job(const Manifest& manifest, const Job& job, const std::string& swarm);

// The shell command that runs one job, resumable: `swarm experiment job …`,
// its trainings with `threads` update workers.
std::string job_command(const Manifest& manifest, const Job& job, const std::string& swarm, int threads);

// What swarm compare is given for the policy: its spec, or for a numbered
// checkpoint torch:<run>/checkpoint-<steps>.pt, the first at or after
// at_steps. Throws ManifestError naming the run's checkpoints when it has none
// that late.
std::string resolved_spec(const PolicyEntry& policy);

// A training's progress: env steps in its metrics.csv (0 when none).
long long steps_done(const Job& job);

}  // namespace swarm::cli::experiment
