#include "cli/slurm.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "cli/summary.hpp"

namespace swarm::cli {

namespace {

namespace fs = std::filesystem;
using experiment::Job;

struct Captured {
  int status = 0;  // the exit status; 127 when the program could not be started
  std::string out, err;
};

// Runs argv[0] (looked up on PATH) without a shell and gathers what it prints.
Captured capture(const std::vector<std::string>& argv) {
  int out_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1};
  const auto close_all = [&] {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
      if (fd >= 0) close(fd);
  };
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) {
    const std::string why = std::strerror(errno);
    close_all();
    throw std::runtime_error("pipe: " + why);
  }
  const pid_t pid = fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    close_all();
    throw std::runtime_error("fork: " + why);
  }
  if (pid == 0) {
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    close(out_pipe[0]), close(err_pipe[0]), close(out_pipe[1]), close(err_pipe[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]), close(err_pipe[1]);
  Captured c;
  // Both pipes at once, so that a child filling one while we wait on the
  // other cannot block.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* texts[2] = {&c.out, &c.err};
  for (int open = 2; open > 0;) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buffer[4096];
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        texts[i]->append(buffer, static_cast<std::size_t>(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (const auto& fd : fds)
    if (fd.fd >= 0) close(fd.fd);
  int status = 0;
  waitpid(pid, &status, 0);
  c.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return c;
}

Captured slurm(const std::vector<std::string>& argv) {
  Captured c = capture(argv);
  if (c.status == 127)
    throw std::runtime_error(argv[0] + " could not be started: is Slurm installed (Debian: slurm-client) and on PATH?");
  return c;
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The ids of our queued or running Slurm jobs: those whose comment is this
// manifest's output folder.
std::vector<std::string> queued(const std::string& comment) {
  const Captured c = slurm({"squeue", "--noheader", "--format=%A|%k"});
  if (c.status != 0) throw std::runtime_error("squeue failed: " + c.err);
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (start < c.out.size()) {
    const std::size_t end = std::min(c.out.find('\n', start), c.out.size());
    const std::string line = c.out.substr(start, end - start);
    const auto bar = line.find('|');
    if (bar != std::string::npos && line.substr(bar + 1) == comment) {
      const std::string id = line.substr(0, bar);
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    }
    start = end + 1;
  }
  return ids;
}

std::string wave_script(const experiment::Manifest& manifest, const std::string& stem, int wave,
                        const std::string& swarm, int threads) {
  const std::string jobs_file = stem + ".jobs";
  return "#!/bin/sh\n"
         "# swarm experiment " + manifest.name + ", wave " + std::to_string(wave) +
         ": one array task a line of " + jobs_file +
         "\n# (written by swarm experiment run --slurm; each task is a line of swarm experiment plan)\n"
         "job=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + quoted(jobs_file) + ")\n"
         "exec " + quoted(swarm) + " experiment job " + quoted(fs::absolute(manifest.path).string()) +
         " \"$job\" --threads \"${SLURM_CPUS_PER_TASK:-" + std::to_string(threads) + "}\"\n";
}

}  // namespace

std::vector<std::vector<const Job*>> slurm_waves(const std::vector<Job>& jobs, const std::vector<std::string>& done) {
  std::map<std::string, int> wave_of;  // of the jobs to run
  const auto is_done = [&](const std::string& id) { return std::find(done.begin(), done.end(), id) != done.end(); };
  std::vector<std::vector<const Job*>> waves;
  // jobs_of lists every job after those it needs, so one pass places them.
  for (const auto& job : jobs) {
    if (is_done(job.id)) continue;
    int wave = 0;
    for (const auto& need : job.needs) {
      const auto it = wave_of.find(need);
      if (it != wave_of.end()) wave = std::max(wave, it->second + 1);
      else if (!is_done(need)) throw std::logic_error(job.id + " needs " + need + ", listed after it");
    }
    wave_of[job.id] = wave;
    if (static_cast<int>(waves.size()) <= wave) waves.resize(static_cast<std::size_t>(wave) + 1);
    waves[static_cast<std::size_t>(wave)].push_back(&job);
  }
  return waves;
}

int submit_to_slurm(const experiment::Manifest& manifest, const std::vector<Job>& jobs,
                    const std::vector<std::string>& done, const std::string& swarm, int threads,
                    const std::vector<std::string>& sbatch_options) {
  const auto waves = slurm_waves(jobs, done);
  if (waves.empty()) {
    std::printf("%s: every job done (%zu); `swarm experiment report %s` gathers the results\n", manifest.name.c_str(),
                jobs.size(), manifest.path.c_str());
    return 0;
  }
  const std::string comment = fs::absolute(manifest.out).lexically_normal().string();
  const auto earlier = queued(comment);
  if (!earlier.empty()) {
    std::string ids;
    for (const auto& id : earlier) ids += (ids.empty() ? "" : ", ") + id;
    std::fprintf(stderr,
                 "swarm experiment: %s is queued or running on Slurm already (job %s); submitting again would run "
                 "its jobs twice. Wait for it (squeue), or cancel it (scancel %s), then run this again: jobs done by "
                 "then are not submitted\n",
                 manifest.name.c_str(), ids.c_str(), earlier.front().c_str());
    return 1;
  }
  const std::string dir = manifest.out + "/slurm";
  fs::create_directories(dir);
  // An array holds at most kArrayTasks tasks (Slurm's MaxArraySize is 1001 by
  // default): a larger wave goes as several arrays, and the next wave waits
  // for all of them. A wave after a failed one is cancelled, not left
  // pending for ever (--kill-on-invalid-dep), so submitting again works.
  constexpr std::size_t kArrayTasks = 1000;
  std::vector<std::string> previous;  // the arrays of the wave before
  std::string summary;
  std::size_t submitted = 0, arrays = 0;
  for (std::size_t w = 0; w < waves.size(); ++w) {
    std::vector<std::string> this_wave;
    for (std::size_t from = 0; from < waves[w].size(); from += kArrayTasks) {
      const std::size_t count = std::min(kArrayTasks, waves[w].size() - from);
      const std::string stem = dir + "/wave" + std::to_string(w) + (from == 0 ? "" : "." + std::to_string(from / kArrayTasks));
      std::ofstream list(stem + ".jobs", std::ios::trunc);
      for (std::size_t i = from; i < from + count; ++i) list << waves[w][i]->id << "\n";
      list.close();
      std::ofstream script(stem + ".sh", std::ios::trunc);
      script << wave_script(manifest, stem, static_cast<int>(w), swarm, threads);
      script.close();
      if (!list || !script) throw std::runtime_error("cannot write " + stem + ".jobs and .sh");
      std::vector<std::string> argv{"sbatch", "--parsable",
                                    "--array=0-" + std::to_string(count - 1),
                                    "--job-name=swarm-" + manifest.name,
                                    "--comment=" + comment,
                                    "--chdir=" + fs::current_path().string(),
                                    "--output=" + fs::absolute(stem).string() + "-%A_%a.out"};
      if (!previous.empty()) {
        std::string after = "--dependency=afterok";
        for (const auto& id : previous) after += ":" + id;
        argv.insert(argv.end(), {after, "--kill-on-invalid-dep=yes"});
      }
      argv.insert(argv.end(), sbatch_options.begin(), sbatch_options.end());
      argv.push_back(stem + ".sh");
      const Captured c = slurm(argv);
      const std::string id = c.out.substr(0, c.out.find_first_not_of("0123456789"));
      if (c.status != 0 || id.empty()) {
        std::fprintf(stderr, "swarm experiment: sbatch refused wave %zu of %s (%d): %s%s", w, manifest.name.c_str(),
                     c.status, c.err.c_str(),
                     submitted ? "the arrays before it are queued; scancel them to start over\n" : "");
        return 1;
      }
      summary += (summary.empty() ? "" : ", ") + id + " (" + counted(static_cast<long long>(count), "job") +
                 (previous.empty() ? "" : ", after " + previous.front() + (previous.size() > 1 ? "…" : "")) + ")";
      submitted += count;
      ++arrays;
      this_wave.push_back(id);
    }
    previous = this_wave;
  }
  std::printf("%s: %s of %zu submitted to Slurm as %s; follow them with squeue, their output is in %s/, and "
              "`swarm experiment report %s` gathers the results once they are done\n",
              manifest.name.c_str(), counted(static_cast<long long>(submitted), "job").c_str(), jobs.size(),
              counted(static_cast<long long>(arrays), "array").c_str(), dir.c_str(), manifest.path.c_str());
  std::printf("arrays: %s\n", summary.c_str());
  return 0;
}

}  // namespace swarm::cli
