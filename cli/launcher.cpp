#include "cli/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace swarm::cli {

std::string executable_directory() {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error(std::string("cannot find the swarm executable: ") + std::strerror(errno));
  path[n] = '\0';
  std::string full(path);
  return full.substr(0, full.rfind('/'));
}

std::string default_scenario_path() {
  const std::vector<std::string> places = {"scenarios/default.yaml", executable_directory() + "/../../scenarios/default.yaml",
                                           std::string(SWARM_SOURCE_SCENARIOS) + "/default.yaml"};
  for (const auto& place : places)
    if (access(place.c_str(), R_OK) == 0) return place;
  std::string looked;
  for (const auto& place : places) looked += (looked.empty() ? "" : ", ") + place;
  throw std::invalid_argument("no default scenario found (looked in " + looked + "); name one with --scenario FILE");
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

pid_t spawn_with_output(const std::string& program, const std::vector<std::string>& args, const std::string& output,
                        bool with_stderr) {
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (with_stderr) posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  // A bare name is looked for on PATH (e.g. openssl); a path is taken as it is.
  const bool bare = program.find('/') == std::string::npos;
  const int error = (bare ? posix_spawnp : posix_spawn)(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("cannot start " + program + ": " + std::strerror(error));
  return pid;
}

Launcher::Launcher(std::vector<std::pair<std::string, std::string>> environment)
    : environment_(std::move(environment)), directory_(executable_directory()) {}

Launcher::~Launcher() { stop_all(); }

void Launcher::start(const std::string& program, const std::vector<std::string>& args, const std::string& label,
                     const std::vector<std::string>& prefix) {
  const std::string path = directory_ + "/" + program;
  if (access(path.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run " + path + ": " + std::strerror(errno) + " (build the project first)");
  // A child started here ends when this process does (SWARM_LAUNCHER_PID,
  // idl/process.cpp); one started through a prefix (ssh, srun) has another
  // parent, and is not told to follow this one.
  auto environment = environment_;
  environment.emplace_back("SWARM_LAUNCHER_PID", prefix.empty() ? std::to_string(getpid()) : "");
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    bool replaced = false;
    for (const auto& [key, value] : environment) replaced = replaced || std::strncmp(*e, (key + "=").c_str(), key.size() + 1) == 0;
    if (!replaced) env_strings.emplace_back(*e);
  }
  for (const auto& [key, value] : environment) env_strings.push_back(key + "=" + value);
  std::vector<char*> envp, argv;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> all_args = prefix;
  all_args.push_back(path);
  all_args.insert(all_args.end(), args.begin(), args.end());
  for (auto& a : all_args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  // With a prefix the first word is looked up on PATH, like a shell would.
  const int rc = prefix.empty() ? posix_spawn(&pid, path.c_str(), nullptr, nullptr, argv.data(), envp.data())
                                : posix_spawnp(&pid, prefix[0].c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (rc != 0) throw std::runtime_error("cannot start " + label + ": " + std::strerror(rc));
  children_.push_back({label, pid, true, 0, 0, program, args, prefix, 0});
}

const Child& Launcher::restart(const Child& ended) {
  const Child copy = ended;  // `ended` lives in children_, which start() may move
  for (auto& child : children_)
    if (child.pid == copy.pid) child.replaced = true;
  start(copy.program, copy.args, copy.label, copy.prefix);
  children_.back().restarts = copy.restarts + 1;
  return children_.back();
}

const Child* Launcher::poll() {
  const Child* failed = nullptr;
  for (auto& child : children_) {
    if (!child.running) continue;
    int status = 0;
    if (waitpid(child.pid, &status, WNOHANG) != child.pid) continue;
    child.running = false;
    child.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    child.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    // One failure a call: the caller handles it (restarts may add children),
    // and the next call finds the others.
    if (child.exit_code != 0 || child.signal != 0) {
      failed = &child;
      break;
    }
  }
  return failed;
}

bool Launcher::running(const std::string& label_prefix) const {
  for (const auto& child : children_)
    if (child.running && child.label.rfind(label_prefix, 0) == 0) return true;
  return false;
}

void Launcher::finish(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    poll();
    bool any = false;
    for (const auto& child : children_) any = any || child.running;
    if (!any) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stop_all();
}

void Launcher::stop_all() {
  bool any = false;
  for (auto& child : children_)
    if (child.running) kill(child.pid, SIGTERM), any = true;
  if (!any) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    poll();
    bool left = false;
    for (const auto& child : children_) left = left || child.running;
    if (!left) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& child : children_)
    if (child.running) {
      kill(child.pid, SIGKILL);
      waitpid(child.pid, nullptr, 0);
      child.running = false;
      child.signal = SIGKILL;
    }
}

std::string describe_end(const Child& child) {
  if (child.signal) return child.label + " (pid " + std::to_string(child.pid) + ") was killed by signal " +
                           std::to_string(child.signal) + " (" + strsignal(child.signal) + ")";
  return child.label + " (pid " + std::to_string(child.pid) + ") exited with code " + std::to_string(child.exit_code);
}

}  // namespace swarm::cli
