#pragma once
// What every emulation process shares: a top-level error guard, waiting on a
// condition with a deadline, and reading the scenario the simulator published.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "idl/topics.hpp"

namespace swarm::dds {

// Runs body(); prints "<name>: error: ..." and returns 1 on any exception.
int guarded_main(const char* name, const std::function<int()>& body);

// Pumps `step` (which takes what arrived) until `done()` or `deadline`;
// returns whether done() held.
bool pump_until(const WaitSet& waitset, const std::function<void()>& step, const std::function<bool()>& done,
                std::chrono::steady_clock::time_point deadline);

// The same with a timeout; throws std::runtime_error("timed out waiting for
// <what>") when it runs out.
void wait_for(const WaitSet& waitset, const std::function<void()>& step, const std::function<bool()>& done,
              std::chrono::milliseconds timeout, const std::string& what);

// The scenario as the simulator published it (durable), parsed and validated.
struct PublishedScenario {
  core::Scenario scenario;
  std::uint64_t seed = 0;
  int episodes = 1;
};
PublishedScenario await_scenario(Node& node, std::chrono::milliseconds timeout);

// "--name value" from argv, or fallback. A flag given without a value throws.
std::string option(const std::vector<std::string>& args, const std::string& name, const std::string& fallback);
// The same, as an integer in [lo, hi]; throws std::invalid_argument naming the
// option, the text and the range.
long long integer_option(const std::vector<std::string>& args, const std::string& name, long long fallback,
                         long long lo, long long hi);

// For tests: with SWARM_TRACE_MAPS=PREFIX in the environment, the ground
// station and the agents write a line per step with the digest of the map
// they hold ("episode t uav digest"; uav −1 for the ground station's) to
// PREFIX.<name>, so that a test can compare every replica with the ground
// station's map. Without it, write does nothing.
class MapTrace {
 public:
  explicit MapTrace(const std::string& name);
  ~MapTrace();
  MapTrace(const MapTrace&) = delete;
  MapTrace& operator=(const MapTrace&) = delete;
  void write(int episode, int t, int uav, std::uint64_t digest);
  // Whether SWARM_TRACE_MAPS asked for the trace: a map's digest is worth
  // computing only then (it reads every cell; at K = 16 on large.yaml it was
  // a fifth of the agents' time).
  bool enabled() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
};

// `--secure DIR` from argv: join the secured domain as `identity`
// (idl/security.hpp); nothing without the option. Before the first Node.
void secure_if_asked(const std::vector<std::string>& args, const std::string& identity);

// `--interface NAME --peers A,B,... [--participants N]` from argv: this
// process uses that network (dds::use_network); loopback without them. And
// `--ros2-names`: topics and types named as ROS 2 names them (topics.hpp);
// `--wire-loss PERMILLE`: datagrams dropped on sending (dds::use_wire_loss).
// Before the first Node.
void network_if_asked(const std::vector<std::string>& args);

}  // namespace swarm::dds
