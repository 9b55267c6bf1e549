// `swarm bench --startup`: how long the lean processes take to start and how
// much memory they hold (issue: libtorch only where a torch policy runs).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/launcher.hpp"
#include "idl/process.hpp"

namespace swarm::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Sample {
  double milliseconds = 0;
  // Peak resident set. For a command, ru_maxrss, which Linux carries over
  // exec from the spawning process (this one), so it is an upper bound; for an
  // agent, its own VmHWM read while it runs.
  double resident_mb = 0;
};

// The process's own peak resident set (VmHWM) in MB, 0 once it is gone.
double peak_resident_mb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  return 0;
}

pid_t spawn(const std::string& program, const std::vector<std::string>& args) {
  return spawn_with_output(program, args, "/dev/null", /*with_stderr=*/false);
}

// Waits for `pid` to end; its peak resident set in MB.
double reap(pid_t pid, const std::string& what) {
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(what + " did not exit cleanly");
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// A command that runs to its end: exec to exit.
Sample time_command(const std::string& program, const std::vector<std::string>& args) {
  const auto start = Clock::now();
  const pid_t pid = spawn(program, args);
  Sample s;
  s.resident_mb = reap(pid, program);
  s.milliseconds = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return s;
}

// An agent that joins a one-episode run: exec until its hello reaches us (the
// scenario read, its endpoints matched with the simulator's), and its peak
// resident set over the whole episode.
Sample time_agent(const std::string& directory, const std::string& scenario, int uav_count, const std::string& policy,
                  int domain) {
  const std::string d = std::to_string(domain);
  const std::string config = dds::loopback_config(8);
  setenv("CYCLONEDDS_URI", config.c_str(), 1);
  Launcher launcher({{"CYCLONEDDS_URI", config}});
  launcher.start("swarm-gs", {"--domain", d}, "swarm-gs");
  launcher.start("swarm-sim", {scenario, "--episodes", "1", "--seed", "0", "--domain", d}, "swarm-sim");
  dds::Node node(domain);
  auto hellos = node.reader(node.topics().hello, "", dds::durable_qos());
  dds::WaitSet waitset(node.participant());
  waitset.attach(hellos);
  const auto start = Clock::now();
  const pid_t pid = spawn(directory + "/swarm-agent", {"--uav", "0-" + std::to_string(uav_count - 1), "--policy", policy, "--domain", d});
  bool joined = false;
  Sample s;
  dds::wait_for(
      waitset,
      [&] {
        hellos.take_each([&](const swarm_Hello& h) {
          if (h.role != dds::kAgentRole || h.pid != pid || joined) return;
          joined = true;
          s.milliseconds = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        });
      },
      [&] { return joined; }, std::chrono::seconds(60), "the agent's hello");
  // Until it exits: its own high-water mark, read while it lives.
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    s.resident_mb = std::max(s.resident_mb, peak_resident_mb(pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("swarm-agent did not exit cleanly");
  launcher.finish(10.0);
  return s;
}

}  // namespace

int startup_benchmark(const std::string& scenario, int uav_count, const std::vector<std::string>& torch_policies,
                      int rounds, int domain) {
  const std::string directory = executable_directory();
  const std::string swarm = directory + "/swarm";
  struct Row {
    std::string what;
    std::vector<Sample> samples;
  };
  std::vector<Row> rows{{"swarm --help", {}},
                        {"swarm keys", {}},
                        {"swarm-agent --help (exec to exit)", {}},
                        {"swarm-agent --policy coverage-greedy (exec to joined)", {}}};
  for (const auto& p : torch_policies) rows.push_back({"swarm-agent --policy " + p + " (exec to joined)", {}});
  for (int r = 0; r < rounds; ++r) {
    rows[0].samples.push_back(time_command(swarm, {"--help"}));
    rows[1].samples.push_back(time_command(swarm, {"keys"}));
    rows[2].samples.push_back(time_command(directory + "/swarm-agent", {"--help"}));
    rows[3].samples.push_back(time_agent(directory, scenario, uav_count, "coverage-greedy", domain));
    for (std::size_t p = 0; p < torch_policies.size(); ++p)
      rows[4 + p].samples.push_back(time_agent(directory, scenario, uav_count, torch_policies[p], domain));
  }
  std::printf("start-up over %d rounds: wall time from exec; peak resident set: the agents' own VmHWM, the\n"
              "commands' ru_maxrss (an upper bound: Linux counts this process's %.1f MB at exec). \"joined\": the\n"
              "agent has read the scenario from DDS, matched the simulator's endpoints and said hello\n\n",
              rounds, peak_resident_mb(getpid()));
  std::printf("%-70s %9s %9s %10s\n", "process", "mean ms", "max ms", "peak MB");
  for (const auto& row : rows) {
    double sum = 0, worst = 0, resident = 0;
    for (const auto& s : row.samples) {
      sum += s.milliseconds;
      worst = std::max(worst, s.milliseconds);
      resident = std::max(resident, s.resident_mb);
    }
    std::printf("%-70s %9.1f %9.1f %10.1f\n", row.what.c_str(), sum / static_cast<double>(row.samples.size()), worst,
                resident);
  }
  return 0;
}

}  // namespace swarm::cli
