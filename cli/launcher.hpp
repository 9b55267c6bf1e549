#pragma once
// Starts, watches and stops the emulation's processes for `swarm run`.
#include <sys/types.h>

#include <string>
#include <vector>

namespace swarm::cli {

// The directory of the running executable (from /proc/self/exe).
std::string executable_directory();

// The project's scenarios/default.yaml: in the working directory, else beside
// the build (bin/../../scenarios), else where this binary was built from.
// Throws std::invalid_argument naming the places looked in.
std::string default_scenario_path();

// `a` followed by `b`: one argument list from two.
std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b);

// Starts `program args…` (a path, or a bare name looked for on PATH) in this environment with its stdout sent to
// `output`, opened for appending (e.g. a log, or /dev/null), and its stderr
// too when `with_stderr`. Throws std::runtime_error naming the program.
pid_t spawn_with_output(const std::string& program, const std::vector<std::string>& args, const std::string& output,
                        bool with_stderr);

struct Child {
  std::string label;  // e.g. "swarm-agent --uav 2"
  pid_t pid = -1;
  bool running = false;
  int exit_code = 0;  // valid once not running
  int signal = 0;     // the signal that ended it, or 0
  // How it was started, so that it can be started again.
  std::string program;
  std::vector<std::string> args, prefix;
  int restarts = 0;
  bool replaced = false;  // ended and started again (Launcher::restart): a new Child runs in its place
};

class Launcher {
 public:
  explicit Launcher(std::vector<std::pair<std::string, std::string>> environment);
  ~Launcher();  // stops whatever is still running

  // Starts `program` (looked up beside the running executable) with `args`,
  // through `prefix` when one is given (e.g. {"ip", "netns", "exec", "h1"}).
  void start(const std::string& program, const std::vector<std::string>& args, const std::string& label,
             const std::vector<std::string>& prefix = {});
  // Reaps children that ended; returns the first that failed, or nullptr.
  const Child* poll();
  // Starts an ended child again, as it was started; returns the new one.
  const Child& restart(const Child& ended);
  bool running(const std::string& label_prefix) const;
  // Waits up to `seconds` for every child to end by itself, then stops the rest.
  void finish(double seconds);
  void stop_all();  // SIGTERM, then SIGKILL after a grace period
  const std::vector<Child>& children() const { return children_; }

 private:
  std::vector<std::pair<std::string, std::string>> environment_;
  std::string directory_;
  std::vector<Child> children_;
};

std::string describe_end(const Child& child);

}  // namespace swarm::cli
