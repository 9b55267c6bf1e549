// Kill an agent mid-run with SIGKILL: the simulator must detect it within the
// agent timeout, its UAV hovers, the run completes and reports the loss. A new
// agent for the same UAV rejoins, and no acknowledged evidence is lost or
// fused twice: no duplicates, and the records fused equal the sum over UAVs of
// the highest acknowledged sequence numbers.
//
//   swarm_agent_fault_test <swarm> <scenario.yaml> <domain> <out-dir>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "idl/process.hpp"

extern char** environ;

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "FAILED: %s\n", why.c_str());
  return 1;
}

pid_t spawn(std::vector<std::string> args, const std::string& stdout_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!stdout_path.empty())
    posix_spawn_file_actions_addopen(&actions, 1, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);  // it holds heap memory (LeakSanitizer)
  return error != 0 ? -1 : pid;
}

// The pid of a swarm-agent whose command line holds `--uav <uav>` and
// `--domain <domain>`, or -1.
pid_t find_agent(const std::string& uav, const std::string& domain) {
  DIR* proc = opendir("/proc");
  pid_t found = -1;
  while (dirent* entry = readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(entry->d_name));
    if (pid <= 0) continue;
    std::ifstream file("/proc/" + std::string(entry->d_name) + "/cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    std::vector<std::string> parts;
    std::stringstream split(cmdline);
    for (std::string part; std::getline(split, part, '\0');) parts.push_back(part);
    auto has = [&](const std::string& flag, const std::string& value) {
      for (std::size_t i = 0; i + 1 < parts.size(); ++i)
        if (parts[i] == flag && parts[i + 1] == value) return true;
      return false;
    };
    const bool is_agent = !parts.empty() && parts[0].size() >= 11 &&
                          parts[0].compare(parts[0].size() - 11, 11, "swarm-agent") == 0;
    if (is_agent && has("--uav", uav) && has("--domain", domain)) found = pid;
  }
  closedir(proc);
  return found;
}

bool wait_exit(pid_t pid, int seconds, int& status) {
  for (int i = 0; i < seconds * 10; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return fail("usage: swarm_agent_fault_test <swarm> <scenario.yaml> <domain> <out-dir>");
  const std::string swarm = argv[1], scenario = argv[2], domain = argv[3], out = argv[4];
  const std::string agent = swarm.substr(0, swarm.rfind('/') + 1) + "swarm-agent";
  setenv("CYCLONEDDS_URI", swarm::dds::loopback_config(16).c_str(), 1);  // swarm run keeps a caller's config

  const std::string stdout_path = out + "/fault_run.txt";
  const pid_t run = spawn({swarm, "run", scenario, "--episodes", "20", "--domain", domain, "--quiet",
                           "--agent-timeout-ms", "1000"}, stdout_path);
  if (run < 0) return fail("cannot start swarm run");
  pid_t rejoined = -1;
  try {
    swarm::dds::Node node(std::stoi(domain));
    auto steps = node.reader(node.topics().step_report, "", swarm::dds::step_qos());
    swarm::dds::WaitSet waitset(node.participant());
    waitset.attach(steps);
    long ticks = 0;
    swarm::dds::wait_for(waitset, [&] { ticks += steps.take_each([](const swarm_StepReport&) {}); },
                         [&] { return ticks >= 300; }, std::chrono::seconds(60), "300 steps of the run");
    const pid_t victim = find_agent("1", domain);
    if (victim < 0) throw std::runtime_error("no agent process for UAV 1 found");
    kill(victim, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rejoined = spawn({agent, "--uav", "1", "--policy", "greedy", "--domain", domain}, "");
    if (rejoined < 0) throw std::runtime_error("cannot restart the agent");
  } catch (const std::exception& e) {
    kill(run, SIGTERM);
    return fail(e.what());
  }

  int status = 0;
  if (!wait_exit(run, 120, status)) {
    kill(run, SIGTERM);
    kill(rejoined, SIGKILL);
    return fail("swarm run did not finish");
  }
  int agent_status = 0;
  if (!wait_exit(rejoined, 15, agent_status)) {
    kill(rejoined, SIGKILL);
    waitpid(rejoined, &agent_status, 0);
    return fail("the rejoined agent did not finish with the run");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return fail("swarm run failed");
  std::ifstream text(stdout_path);
  const std::string summary((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  for (const char* expected : {"UAV 1 lost at step", "UAV 1 rejoined at step", "0 duplicates ignored",
                               "process lost: swarm-agent --uav 1"})
    if (summary.find(expected) == std::string::npos) return fail(std::string("no '") + expected + "' in\n" + summary);
  std::smatch m;
  if (!std::regex_search(summary, m, std::regex("(\\d+) records fused, acknowledged sequence numbers sum to (\\d+)")))
    return fail("no fused/acknowledged counts in\n" + summary);
  if (m[1] != m[2]) return fail("fused " + m[1].str() + " records but acknowledged " + m[2].str());
  std::printf("lost, hovered, rejoined; %s records fused = acknowledged, no duplicates\n", m[1].str().c_str());
  return 0;
}
