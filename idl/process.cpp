#include "idl/process.hpp"

#include "idl/security.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

namespace swarm::dds {

namespace {

// A process `swarm run` started (it names itself in SWARM_LAUNCHER_PID) ends
// with it: SIGKILLed, the launcher cannot stop its children, and a simulator
// left behind would step its episodes to the end for no one (docs/dds.md,
// "Faults"). The kernel sends SIGTERM when the parent dies; a launcher that
// died before this line ran is seen as a changed parent.
void end_with_launcher(const char* name) {
  const char* launcher = std::getenv("SWARM_LAUNCHER_PID");
  if (!launcher || !*launcher) return;
  char* end = nullptr;
  const long pid = std::strtol(launcher, &end, 10);
  if (*end != '\0' || pid <= 1) {
    std::fprintf(stderr, "%s: SWARM_LAUNCHER_PID='%s' is not a process id; not following a launcher\n", name, launcher);
    return;
  }
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != static_cast<pid_t>(pid)) {
    std::fprintf(stderr, "%s: its launcher (pid %ld) has ended; stopping\n", name, pid);
    std::exit(1);
  }
}

}  // namespace

int guarded_main(const char* name, const std::function<int()>& body) {
  try {
    end_with_launcher(name);
    ensure_local_config();
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

bool pump_until(const WaitSet& waitset, const std::function<void()>& step, const std::function<bool()>& done,
                std::chrono::steady_clock::time_point deadline) {
  using std::chrono::milliseconds;
  step();
  while (!done()) {
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    waitset.wait(std::min(left, milliseconds(100)));
    step();
  }
  return true;
}

void wait_for(const WaitSet& waitset, const std::function<void()>& step, const std::function<bool()>& done,
              std::chrono::milliseconds timeout, const std::string& what) {
  if (!pump_until(waitset, step, done, std::chrono::steady_clock::now() + timeout))
    throw std::runtime_error("timed out after " + std::to_string(timeout.count()) + " ms waiting for " + what);
}

PublishedScenario await_scenario(Node& node, std::chrono::milliseconds timeout) {
  auto reader = node.reader(node.topics().scenario, "", durable_qos());
  WaitSet waitset(node.participant());
  waitset.attach(reader);
  PublishedScenario published;
  bool have = false;
  wait_for(
      waitset,
      [&] {
        reader.take_each([&](const swarm_ScenarioMsg& msg) {
          published.scenario = core::parse_scenario(msg.yaml, "the published scenario");
          published.seed = msg.seed;
          published.episodes = msg.episodes;
          have = true;
        });
      },
      [&] { return have; }, timeout, "the scenario from swarm-sim");
  return published;
}

std::string option(const std::vector<std::string>& args, const std::string& name, const std::string& fallback) {
  for (std::size_t i = 0; i < args.size(); ++i)
    if (args[i] == name) {
      if (i + 1 == args.size()) throw std::invalid_argument(name + " needs a value");
      return args[i + 1];
    }
  return fallback;
}

long long integer_option(const std::vector<std::string>& args, const std::string& name, long long fallback,
                         long long lo, long long hi) {
  const std::string text = option(args, name, std::to_string(fallback));
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < lo || value > hi)
    throw std::invalid_argument(name + " '" + text + "': expected an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return value;
}

void network_if_asked(const std::vector<std::string>& args) {
  if (std::find(args.begin(), args.end(), "--ros2-names") != args.end()) setenv("SWARM_DDS_NAMING", "ros2", 1);
  const std::string loss = option(args, "--wire-loss", "");
  if (!loss.empty()) use_wire_loss(loss);
  const std::string interface = option(args, "--interface", "");
  const std::string peers = option(args, "--peers", "");
  if (interface.empty() && peers.empty()) return;
  if (interface.empty()) throw std::invalid_argument("--peers goes with --interface NAME (the interface to use)");
  use_network(parse_network(interface, peers),
              static_cast<int>(integer_option(args, "--participants", kLocalParticipants, 1, 4096)));
}

void secure_if_asked(const std::vector<std::string>& args, const std::string& identity) {
  const std::string dir = option(args, "--secure", "");
  if (!dir.empty()) use_identity(dir, identity);
}

MapTrace::MapTrace(const std::string& name) {
  const char* prefix = std::getenv("SWARM_TRACE_MAPS");
  if (!prefix || !*prefix) return;
  const std::string path = std::string(prefix) + "." + name;
  file_ = std::fopen(path.c_str(), "a");
  if (!file_) throw std::runtime_error("SWARM_TRACE_MAPS: cannot write " + path);
}

MapTrace::~MapTrace() {
  if (file_) std::fclose(file_);
}

void MapTrace::write(int episode, int t, int uav, std::uint64_t digest) {
  if (file_) std::fprintf(file_, "%d %d %d %016llx\n", episode, t, uav, static_cast<unsigned long long>(digest));
}

}  // namespace swarm::dds
