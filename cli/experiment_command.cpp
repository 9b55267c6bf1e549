// `swarm experiment run|plan|report|job <manifest.yaml>` (docs/experiments.md).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/experiment.hpp"
#include "cli/experiment_report.hpp"
#include "cli/launcher.hpp"
#include "cli/slurm.hpp"
#include "cli/summary.hpp"

namespace swarm::cli {

namespace {

namespace fs = std::filesystem;
using experiment::Job;
using experiment::JobState;
using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

int default_threads(int jobs) {
  const auto cores = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1, static_cast<int>(cores) / std::max(1, jobs));
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  return text;
}

// What is left at the pace of this session: from the training steps still to
// run while there are any (evaluations are short beside them), else from the
// jobs finished so far.
struct Progress {
  long long steps_total = 0, steps_at_start = 0;
  int jobs_finished = 0;
  Clock::time_point start = Clock::now();

  std::string eta(long long steps_now, int jobs_left) const {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const long long gained = steps_now - steps_at_start;
    if (steps_now < steps_total) {
      if (gained <= 0 || elapsed < 1) return "?";
      return clock_text(static_cast<double>(steps_total - steps_now) * elapsed / static_cast<double>(gained));
    }
    if (jobs_left == 0) return "0:00:00";
    if (jobs_finished == 0) return "?";
    return clock_text(elapsed * jobs_left / jobs_finished);
  }
};

long long training_steps(const std::vector<Job>& jobs) {
  long long steps = 0;
  for (const auto& job : jobs)
    if (job.kind == Job::Kind::kTrain)
      steps += experiment::state_of(job) == JobState::kDone ? job.steps : std::min(job.steps, experiment::steps_done(job));
  return steps;
}

pid_t spawn_job(const std::string& swarm, const std::string& manifest, const Job& job, int threads) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork for " + job.id);
  if (pid == 0) {
    const std::string t = std::to_string(threads);
    execl(swarm.c_str(), swarm.c_str(), "experiment", "job", manifest.c_str(), job.id.c_str(), "--threads", t.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// A stale training (its folder finished by another recipe) stops the run before
// anything starts: retraining would throw hours away, reusing it would report a
// recipe it was not trained by. A stale evaluation is said and run again.
bool stale_jobs_allowed(const std::vector<Job>& jobs, const std::map<std::string, JobState>& state, bool quiet) {
  bool allowed = true;
  for (const auto& job : jobs) {
    if (state.at(job.id) != JobState::kStale) continue;
    if (job.kind == Job::Kind::kTrain) {
      std::fprintf(stderr, "swarm experiment: %s\n", experiment::stale_reason(job).c_str());
      allowed = false;
    } else if (!quiet) {
      std::fprintf(stderr, "swarm experiment: %s\nIt runs again.\n", experiment::stale_reason(job).c_str());
    }
  }
  return allowed;
}

int run_all(const experiment::Manifest& manifest, int parallel, int threads, bool quiet) {
  const std::string swarm = executable_directory() + "/swarm";
  const auto jobs = experiment::jobs_of(manifest, threads);
  std::map<std::string, JobState> state;
  for (const auto& job : jobs) state[job.id] = experiment::state_of(job);
  if (!stale_jobs_allowed(jobs, state, quiet)) return 1;
  std::map<pid_t, const Job*> running;
  std::vector<std::string> failed;
  Progress progress;
  for (const auto& job : jobs)
    if (job.kind == Job::Kind::kTrain) progress.steps_total += job.steps;
  progress.steps_at_start = training_steps(jobs);
  signal(SIGINT, on_interrupt);
  signal(SIGTERM, on_interrupt);
  const bool tty = isatty(2);
  std::string last_line;
  auto is_done = [&](const std::string& id) { return state[id] == JobState::kDone; };
  auto report = [&](bool force) {
    if (quiet) return;
    int done = 0, left = 0;
    std::string names;
    for (const auto& job : jobs) {
      if (is_done(job.id)) ++done;
      else left += 1;
    }
    for (const auto& [pid, job] : running) {
      std::string name = job->id;
      if (job->kind == Job::Kind::kTrain)
        name += " " + std::to_string(100 * std::min(job->steps, experiment::steps_done(*job)) / job->steps) + "%";
      names += (names.empty() ? "" : ", ") + name;
    }
    const int unfinished = left;
    left -= static_cast<int>(running.size());
    const std::string line = "[" + manifest.name + "] " + std::to_string(done) + "/" + std::to_string(jobs.size()) +
                             " done, " + std::to_string(running.size()) + " running" +
                             (names.empty() ? "" : " (" + names + ")") + ", " + std::to_string(left) + " left, ETA " +
                             progress.eta(training_steps(jobs), unfinished);
    if (tty) std::fprintf(stderr, "\r\033[K%s", line.c_str());
    else if (force || line.substr(0, line.find(" running")) != last_line.substr(0, last_line.find(" running")))
      std::fprintf(stderr, "%s\n", line.c_str());
    last_line = line;
  };
  auto last_report = Clock::now();
  report(true);
  while (true) {
    if (!g_interrupted) {
      for (const auto& job : jobs) {
        if (static_cast<int>(running.size()) >= parallel) break;
        if (is_done(job.id)) continue;
        bool running_now = false;
        for (const auto& [pid, j] : running) running_now |= j->id == job.id;
        if (running_now || std::find(failed.begin(), failed.end(), job.id) != failed.end()) continue;
        bool ready = true;
        for (const auto& need : job.needs) ready &= is_done(need);
        if (!ready) continue;
        running[spawn_job(swarm, manifest.path, job, threads)] = &job;
        report(true);
      }
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Job* job = running[pid];
      running.erase(pid);
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      state[job->id] = experiment::state_of(*job);
      if (ok) ++progress.jobs_finished;
      if (!ok && !g_interrupted) {
        failed.push_back(job->id);
        std::fprintf(stderr, "%sswarm experiment: job %s failed (see %s/logs/)\n", tty ? "\n" : "", job->id.c_str(),
                     manifest.out.c_str());
      }
      if (running.empty()) report(true);
      continue;
    }
    if (g_interrupted) {
      for (const auto& [child, job] : running) kill(child, SIGINT);  // swarm train saves a checkpoint on SIGINT
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (Clock::now() - last_report > std::chrono::seconds(1)) {
      report(false);
      last_report = Clock::now();
    }
  }
  if (tty && !quiet) std::fputc('\n', stderr);
  if (g_interrupted) {
    std::fprintf(stderr, "swarm experiment: interrupted; run the same command again to resume\n");
    return 130;
  }
  int blocked = 0;
  for (const auto& job : jobs) blocked += is_done(job.id) ? 0 : 1;
  if (!failed.empty() || blocked) {
    std::fprintf(stderr, "swarm experiment: %s failed, %d not done; the logs are in %s/logs/\n",
                 counted(static_cast<long long>(failed.size()), "job").c_str(), blocked, manifest.out.c_str());
    return 1;
  }
  std::printf("%s: every job done (%zu); `swarm experiment report %s` gathers the results\n", manifest.name.c_str(),
              jobs.size(), manifest.path.c_str());
  return 0;
}

}  // namespace

int experiment_command(const std::vector<std::string>& all_args) {
  // Everything after --slurm is sbatch's.
  const auto slurm_at = std::find(all_args.begin(), all_args.end(), "--slurm");
  const bool on_slurm = slurm_at != all_args.end();
  const std::vector<std::string> args(all_args.begin(), slurm_at);
  const std::vector<std::string> sbatch_options(on_slurm ? slurm_at + 1 : all_args.end(), all_args.end());
  std::string action, manifest_path, job_id, jobs_text = "1", threads_text, results;
  bool quiet = false;
  ArgParser parser("swarm experiment run|plan|report|job <manifest.yaml> [JOB] [options]",
                   "Runs an experiment manifest (experiments/*.yaml, docs/experiments.md): its trainings, one per\n"
                   "seed, then the evaluations that compare their policies on the same seeds.\n"
                   "  run     every job not done yet, --jobs at a time; an interrupted run resumes where it stopped;\n"
                   "          with --slurm [sbatch options] (last): submitted to a Slurm cluster as job arrays instead\n"
                   "  plan    one shell command per job, trainings first (for GNU parallel or a Slurm array)\n"
                   "  report  gathers the outputs into results/<name>/: Markdown, CSV and PNG figures\n"
                   "  job     runs one job by its id (what plan prints)");
  parser.positional("ACTION", "run, plan, report or job", &action);
  parser.positional("<manifest.yaml>", "the experiment manifest", &manifest_path);
  parser.positional("JOB", "with job: the job's id, e.g. train/mappo/seed0", &job_id, /*required=*/false);
  parser.option("--jobs", "N", "run, plan: jobs at a time on this machine (default 1; sets the default --threads)",
                &jobs_text);
  parser.option("--threads", "N", "update workers of each training (default: the cores over --jobs)", &threads_text);
  parser.option("--results", "DIR", "report: where to write (default results/<name>)", &results);
  parser.flag("--quiet", "run: no progress display", &quiet);
  if (!parser.parse(args)) return 0;
  if (action.empty() || manifest_path.empty()) throw UsageError("name an action and a manifest (see --help)");
  if (action != "run" && action != "plan" && action != "report" && action != "job")
    throw UsageError("unknown action '" + action + "'; allowed: run, plan, report, job");
  if (!job_id.empty() && action != "job") throw UsageError("a JOB id goes with the job action only");
  const int parallel = static_cast<int>(to_unsigned("--jobs", jobs_text, 1, 256));
  const int threads =
      threads_text.empty() ? default_threads(parallel) : static_cast<int>(to_unsigned("--threads", threads_text, 1, 64));
  const auto manifest = experiment::load_manifest(manifest_path);
  const std::string swarm = executable_directory() + "/swarm";
  if (on_slurm && action != "run") throw UsageError("--slurm goes with the run action only");
  if (action == "run" && on_slurm) {
    const auto jobs = experiment::jobs_of(manifest, threads);
    std::map<std::string, JobState> state;
    std::vector<std::string> done;
    for (const auto& job : jobs) {
      state[job.id] = experiment::state_of(job);
      if (state[job.id] == JobState::kDone) done.push_back(job.id);
    }
    if (!stale_jobs_allowed(jobs, state, quiet)) return 1;
    return submit_to_slurm(manifest, jobs, done, swarm, threads, sbatch_options);
  }
  if (action == "run") return run_all(manifest, parallel, threads, quiet);
  if (action == "job") {
    if (job_id.empty()) throw UsageError("job needs the job's id (swarm experiment plan lists them)");
    const auto jobs = experiment::jobs_of(manifest, threads);
    return experiment::run_job(manifest, experiment::find_job(jobs, job_id), swarm);
  }
  if (action == "plan") {
    const auto jobs = experiment::jobs_of(manifest, threads);
    std::printf("# %s: %zu jobs; every line resumes or skips its job. Trainings first, then the evaluations,\n"
                "# which need them: e.g. `swarm experiment plan M | grep train/ | parallel -j2`, then the rest.\n",
                manifest.name.c_str(), jobs.size());
    for (const auto& job : jobs) std::printf("%s\n", experiment::job_command(manifest, job, swarm, threads).c_str());
    return 0;
  }
  return experiment::write_report(manifest, results.empty() ? "results/" + manifest.name : results);
}

}  // namespace swarm::cli
