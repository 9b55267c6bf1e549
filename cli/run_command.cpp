// `swarm run`: the multi-process DDS emulation of a scenario, in lockstep.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/args.hpp"
#include "cli/episode_gatherer.hpp"
#include "cli/commands.hpp"
#include "cli/launcher.hpp"
#include "cli/progress.hpp"
#include "cli/summary.hpp"
#include "idl/process.hpp"
#include "idl/security.hpp"
#include "policies/policy.hpp"
#include "sim/env.hpp"

namespace swarm::cli {

namespace {

std::atomic<int> interrupted{0};
extern "C" void on_signal(int signal) { interrupted = signal; }

struct RunOptions {
  std::string scenario_path, policy = "coverage-greedy", episodes = "1", seed, mode = "lockstep", domain, json,
              per_agent = "1", agent_timeout = "2000", agent_netns, decision_delay = "0", decision_jitter = "0",
              record, secure, interface, peers, agent_hosts, agent_launch, wire_loss;
  std::vector<std::string> overrides;
  bool quiet = false, respawn = false, ros2_names = false;
};

// swarm run's own fields of an episode's JSON line: timing and faults.
std::string run_json(const std::string& mode, const GatheredEpisode& g) {
  char text[896];
  std::snprintf(text, sizeof text,
                "\"mode\":\"%s\",\"seconds\":%.17g,\"latency_p50_ms\":%.17g,\"latency_p99_ms\":%.17g,"
                "\"deadline_misses\":%lld,\"late_uplinks\":%lld,\"rejected\":%lld,\"duplicates\":%lld,"
                "\"fused\":%lld,\"given_up\":%lld,\"out_of_sequence\":%lld,\"acked\":%lld,\"sim_wakeups\":%lld,\"delayed_uplinks\":%lld,"
                "\"delay_ms_mean\":%.17g,\"delay_ms_max\":%.17g,\"records_resent\":%lld,\"samples_written\":%lld,\"events\":",
                mode.c_str(), g.sim.seconds, g.sim.latency_p50_ms, g.sim.latency_p99_ms,
                static_cast<long long>(g.sim.deadline_misses), static_cast<long long>(g.sim.late_uplinks),
                static_cast<long long>(g.ground.rejected), static_cast<long long>(g.ground.duplicates),
                static_cast<long long>(g.ground.fused), static_cast<long long>(g.ground.given_up),
                static_cast<long long>(g.ground.out_of_sequence), static_cast<long long>(g.ground.acked),
                static_cast<long long>(g.sim.wakeups), static_cast<long long>(g.sim.delayed_uplinks),
                g.sim.delay_ms_mean, g.sim.delay_ms_max, g.resent, g.samples);
  return text + json_string(g.events);
}

// Where each agent process starts: through a command prefix (ip netns exec,
// ssh, srun) on one of the hosts, round robin, or here.
struct AgentPlacement {
  std::vector<std::string> hosts;
  std::vector<std::string> launch;  // the template, split at spaces; {host} replaced
  std::pair<std::vector<std::string>, std::string> at(int index) const {
    if (hosts.empty()) return {};
    const std::string& host = hosts[static_cast<std::size_t>(index) % hosts.size()];
    std::vector<std::string> prefix;
    for (std::string word : launch) {
      for (std::size_t at = word.find("{host}"); at != std::string::npos; at = word.find("{host}", at + host.size()))
        word.replace(at, 6, host);
      prefix.push_back(word);
    }
    return {prefix, " on " + host};
  }
};

std::vector<std::string> split_list(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, separator);)
    if (!item.empty()) out.push_back(item);
  return out;
}

AgentPlacement agent_placement(const std::string& hosts_text, const std::string& launch_text,
                               const std::vector<std::string>& namespaces) {
  AgentPlacement placement;
  if (!namespaces.empty()) {
    if (!hosts_text.empty() || !launch_text.empty())
      throw UsageError("--agent-netns is --agent-hosts with --agent-launch 'ip netns exec {host}': give one or the other");
    return {namespaces, {"ip", "netns", "exec", "{host}"}};
  }
  if (hosts_text.empty()) {
    if (!launch_text.empty()) throw UsageError("--agent-launch goes with --agent-hosts H[,H...] (where to start agents)");
    return placement;
  }
  placement.hosts = split_list(hosts_text, ',');
  for (const auto& host : placement.hosts)
    if (host.find_first_of(" \t'\"$`;&|<>") != std::string::npos)
      throw UsageError("--agent-hosts: '" + host + "' is not a host name");
  placement.launch = split_list(launch_text.empty() ? "ssh {host}" : launch_text, ' ');
  const bool names_host = std::any_of(placement.launch.begin(), placement.launch.end(),
                                      [](const std::string& w) { return w.find("{host}") != std::string::npos; });
  if (placement.launch.empty() || !names_host)
    throw UsageError("--agent-launch '" + launch_text + "': the template must name {host}, e.g. 'ssh {host}'");
  return placement;
}

// The namespaces of --agent-netns, each checked to exist before anything
// starts (ip netns keeps them in /run/netns).
std::vector<std::string> network_namespaces(const std::string& list_text) {
  const std::vector<std::string> namespaces = split_list(list_text, ',');
  for (const auto& name : namespaces) {
    if (name.find('/') != std::string::npos || name == "." || name == "..")
      throw UsageError("--agent-netns: '" + name + "' is not a namespace name");
    if (!std::filesystem::exists("/run/netns/" + name))
      throw UsageError("--agent-netns: no network namespace '" + name + "' (/run/netns/" + name +
                       " is missing; `ip netns list` shows those there are, `ip netns add " + name + "` makes it)");
  }
  return namespaces;
}

// --secure DIR, else the scenario's dds.security (relative to the scenario
// file), as an absolute path; "" when the run is not secured.
std::string security_directory(const std::string& option, const core::Scenario& scenario,
                               const std::string& scenario_path) {
  namespace fs = std::filesystem;
  if (!option.empty()) return fs::absolute(option).string();
  if (scenario.dds_security.empty()) return "";
  const fs::path given(scenario.dds_security);
  return (given.is_absolute() ? given : fs::absolute(fs::path(scenario_path).parent_path() / given)).string();
}

// Every identity the run will start with, checked before anything starts.
void check_identities(const std::string& dir, int uav_count, int per_agent) {
  for (const char* role : {"operator", "simulator", "ground-station"}) dds::check_identity(dir, role);
  for (int first = 0; first < uav_count; first += per_agent) dds::check_identity(dir, dds::agent_identity(first));
}

// --respawn's policy: a process that dies is started again after a backoff
// that doubles from 100 ms to 1.6 s with each death in a row within 30 s;
// one that dies a 6th time within 30 s is given up on (it fails at start).
class Supervisor {
 public:
  bool may_restart(const Child& child) {
    auto& deaths = recent_[child.label];
    const auto now = std::chrono::steady_clock::now();
    deaths.erase(std::remove_if(deaths.begin(), deaths.end(), [&](auto at) { return now - at > kWindow; }),
                 deaths.end());
    deaths.push_back(now);
    return deaths.size() <= kMaxDeaths;
  }
  std::chrono::milliseconds backoff(const Child& child) const {
    const auto it = recent_.find(child.label);
    const std::size_t in_row = it == recent_.end() ? 1 : it->second.size();
    return std::chrono::milliseconds(100 << std::min<std::size_t>(in_row - 1, 4));
  }

 private:
  static constexpr auto kWindow = std::chrono::seconds(30);
  static constexpr std::size_t kMaxDeaths = 5;
  std::map<std::string, std::vector<std::chrono::steady_clock::time_point>> recent_;
};

// A temporary folder of this run's (the ground station's journal), removed
// with the run; none when not `wanted`.
class RunFolder {
 public:
  explicit RunFolder(bool wanted) {
    if (!wanted) return;
    std::string pattern = (std::filesystem::temp_directory_path() / "swarm-run-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a folder in " + pattern + " for the journal");
    path_ = pattern;
  }
  ~RunFolder() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The recording's absolute path, checked writable before anything starts.
std::string recording_path(const std::string& path) {
  const std::string absolute = std::filesystem::absolute(path).string();
  if (!std::ofstream(absolute)) throw UsageError("--record " + path + ": cannot write it (does its folder exist?)");
  return absolute;
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  RunOptions o;
  ArgParser parser("swarm run <scenario.yaml> [options]",
                   "Runs the scenario as separate processes over Cyclone DDS: swarm-sim (world, clock, channel\n"
                   "gate), swarm-gs (global belief) and swarm-agent (one per UAV, or --uavs-per-agent). In lockstep\n"
                   "mode it prints the same summary and digest as `swarm episode` for the same seeds.");
  parser.positional("<scenario.yaml>", "the scenario file", &o.scenario_path);
  parser.option("--policy", "SPEC", std::string("policy of every UAV (default coverage-greedy): ") + policies::kPolicyNames,
                &o.policy);
  parser.option("--episodes", "N", "episodes to run (default 1)", &o.episodes);
  parser.option("--seed", "S", "seed of the first episode (default: the scenario's seed key)", &o.seed);
  parser.option("--mode", "MODE",
                "lockstep (default: every step waits for every agent) or realtime (the simulator ticks at\n"
                "      dds.tick_hz; a late action means stay, a late uplink is fused later by its age)",
                &o.mode);
  parser.option("--domain", "D", "DDS domain id (default: the scenario's dds.domain)", &o.domain);
  parser.option("--uavs-per-agent", "N", "UAVs hosted by each agent process (default 1)", &o.per_agent);
  parser.option("--agent-netns", "NS[,NS...]",
                "start the agents in these network namespaces, round robin (ip netns exec; needs root)",
                &o.agent_netns);
  parser.option("--interface", "NAME",
                "over several hosts: every process uses this network interface (with --peers; docs/dds.md,\n"
                "      \"Several hosts\")",
                &o.interface);
  parser.option("--peers", "A,B,...", "the address of every host of the run, for unicast discovery", &o.peers);
  parser.option("--agent-hosts", "H[,H...]",
                "start the agents on these hosts, round robin, through --agent-launch (default: ssh {host})",
                &o.agent_hosts);
  parser.option("--agent-launch", "TEMPLATE",
                "the command that starts a program on host {host}, the agent's command line appended to it,\n"
                "      e.g. 'ssh {host}', 'srun -N1 -n1 -w {host}', 'ip netns exec {host}' (split at spaces)",
                &o.agent_launch);
  parser.option("--wire-loss", "PERMILLE",
                "every process's DDS participant drops this many per mille of the datagrams it sends (data,\n"
                "      heartbeats, acknowledgements and discovery alike; no delay, no reordering; docs/dds.md,\n"
                "      \"Loss on the wire\"). Default 0",
                &o.wire_loss);
  parser.flag("--ros2-names",
              "name topics and types as ROS 2 does (rt/swarm/..., swarm_msgs::msg::dds_::X_; ros2/swarm_msgs),\n"
              "      so that ROS 2 tools over rmw_cyclonedds can read the run (docs/dds.md, \"ROS 2 names\")",
              &o.ros2_names);
  parser.option("--decision-delay-ms", "T", "every agent waits T ms before each action (a slow computer)",
                &o.decision_delay);
  parser.option("--decision-jitter-ms", "J",
                "and a further 0..J ms, drawn per decision (seeded: the same run waits the same)", &o.decision_jitter);
  parser.option("--agent-timeout-ms", "T",
                "an agent silent this long is lost and its UAV hovers until an agent rejoins (default 2000)",
                &o.agent_timeout);
  parser.repeated("--set", "KEY=VALUE", "override a scenario key (repeatable)", &o.overrides);
  parser.option("--json", "FILE", "write one JSON line per episode to FILE ('-' for stdout)", &o.json);
  parser.option("--record", "FILE",
                "record every step for `swarm view FILE` (one JSON frame a line, docs/view.md)", &o.record);
  parser.option("--secure", "DIR",
                "DDS Security: every process joins with its own identity from DIR (swarm pki init DIR; default:\n"
                "      the scenario's dds.security)",
                &o.secure);
  parser.flag("--respawn",
              "supervise: a dead agent or ground station is started again (with backoff) and reported; the\n"
              "      ground station journals what it fuses and recovers from it, so the run goes on unchanged",
              &o.respawn);
  parser.flag("--quiet", "print no progress bar", &o.quiet);
  if (!parser.parse(args)) return 0;
  if (o.mode != "lockstep" && o.mode != "realtime")
    throw UsageError("--mode " + o.mode + ": allowed: lockstep or realtime");

  const core::Scenario scenario = core::load_scenario_file(o.scenario_path, o.overrides);
  policies::make_policy(o.policy, scenario);  // refuse a bad policy before anything starts
  const auto episodes = static_cast<int>(to_unsigned("--episodes", o.episodes, 1, 1000000));
  const std::uint64_t seed = o.seed.empty() ? scenario.seed : to_unsigned("--seed", o.seed, 0, UINT64_MAX);
  const int domain = o.domain.empty() ? scenario.dds_domain : static_cast<int>(to_unsigned("--domain", o.domain, 0, 232));
  const int per_agent = static_cast<int>(to_unsigned("--uavs-per-agent", o.per_agent, 1, 4096));
  const int agent_processes = (scenario.uav_count + per_agent - 1) / per_agent;
  const auto agent_timeout = to_unsigned("--agent-timeout-ms", o.agent_timeout, 50, 600000);
  const std::string record = o.record.empty() ? "" : recording_path(o.record);

  // Loopback only, unless the caller named a network or brought a Cyclone
  // configuration of its own.
  const int participants = std::max(dds::kLocalParticipants, agent_processes + 8);
  std::vector<std::string> network_args;  // what every process is started with
  if (!o.wire_loss.empty()) {
    dds::use_wire_loss(o.wire_loss);  // this process and its children here
    network_args = {"--wire-loss", o.wire_loss};  // and those started elsewhere (ssh does not pass the environment)
  }
  if (!o.interface.empty() || !o.peers.empty()) {
    if (o.interface.empty()) throw UsageError("--peers goes with --interface NAME (the interface every process uses)");
    dds::use_network(dds::parse_network(o.interface, o.peers), participants);
    network_args = concat(network_args, {"--interface", o.interface, "--peers", o.peers, "--participants",
                                         std::to_string(participants)});
  }
  const std::string config = dds::ensure_local_config(participants);
  if (o.ros2_names) {
    setenv("SWARM_DDS_NAMING", "ros2", 1);  // this process, and the children it starts here
    network_args.push_back("--ros2-names");  // and those started elsewhere (ssh does not pass the environment)
  }

  const std::vector<std::string> namespaces = network_namespaces(o.agent_netns);
  const AgentPlacement placement = agent_placement(o.agent_hosts, o.agent_launch, namespaces);
  const std::string secure = security_directory(o.secure, scenario, o.scenario_path);
  std::vector<std::string> secure_args;  // what every process is started with
  if (!secure.empty()) {
    check_identities(secure, scenario.uav_count, per_agent);
    dds::use_identity(secure, "operator");
    secure_args = {"--secure", secure};
  }
  JsonLines json(o.json, {o.scenario_path, o.overrides, o.policy});
  // With --json -, stdout holds only JSON lines.
  std::FILE* report = json.to_stdout() ? stderr : stdout;

  dds::Node node(domain);
  auto reports = node.reader(node.topics().episode_report, "", dds::durable_qos());
  auto swaps = node.reader(node.topics().policy_ack, "", dds::durable_qos());
  // Until the first episode starts, an agent that dies is started again: the
  // simulator is still gathering its processes and would otherwise wait for
  // it until it gives up (30 s).
  auto starts = node.reader(node.topics().episode_start, "", dds::durable_qos());
  bool stepping = false;
  constexpr int kStartupRestarts = 3;
  dds::WaitSet waitset(node.participant());
  waitset.attach(reports);

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  Launcher launcher({{"CYCLONEDDS_URI", config}});
  const std::string d = std::to_string(domain);
  // Supervised, the ground station journals into a folder of this run's own.
  const RunFolder journal_folder(o.respawn);
  std::vector<std::string> gs_args = concat(concat(secure_args, network_args), {"--domain", d});
  if (o.respawn) gs_args = concat(gs_args, {"--journal", journal_folder.path() + "/ground.journal"});
  launcher.start("swarm-gs", gs_args, "swarm-gs");
  for (int first = 0, index = 0; first < scenario.uav_count; first += per_agent, ++index) {
    const int last = std::min(scenario.uav_count, first + per_agent) - 1;
    const std::string range = first == last ? std::to_string(first) : std::to_string(first) + "-" + std::to_string(last);
    const auto [prefix, where] = placement.at(index);
    launcher.start("swarm-agent",
                   concat(concat(secure_args, network_args), {"--uav", range, "--policy", o.policy, "--domain", d, "--decision-delay-ms",
                                      std::to_string(to_unsigned("--decision-delay-ms", o.decision_delay, 0, 60000)),
                                      "--decision-jitter-ms",
                                      std::to_string(to_unsigned("--decision-jitter-ms", o.decision_jitter, 0, 60000))}),
                   "swarm-agent --uav " + range + where, prefix);
  }
  std::vector<std::string> sim_args{o.scenario_path, "--seed", std::to_string(seed), "--episodes",
                                    std::to_string(episodes), "--domain", d, "--agent-timeout-ms",
                                    std::to_string(agent_timeout), "--mode", o.mode};
  for (const auto& s : o.overrides) sim_args.insert(sim_args.end(), {"--set", s});
  if (!record.empty()) sim_args.insert(sim_args.end(), {"--record", record});
  launcher.start("swarm-sim", concat(concat(sim_args, secure_args), network_args), "swarm-sim");

  // A lost agent never reports; its episode waits this long for the others.
  EpisodeGatherer gatherer(agent_processes, std::chrono::seconds(2));
  // Once the simulator and ground station are gone, the reports still to come
  // are in flight: wait this long for them, then say which never came.
  constexpr auto kReportsAfterExit = std::chrono::seconds(5);
  std::optional<std::chrono::steady_clock::time_point> both_gone_at;
  EpisodeSummary summary;  // running sums: a run of any length holds a few numbers a metric
  const auto summed = [&] { return static_cast<int>(summary.episodes()); };
  long long ticks = 0, rejected = 0, duplicates = 0, fused = 0, given_up = 0, out_of_sequence = 0, acked = 0;
  long long misses = 0, late = 0;
  long long held = 0, held_records = 0, held_steps = 0, outages = 0, resent = 0, samples = 0;
  double p50_sum = 0, p99_max = 0, seconds = 0, held_ms_sum = 0, held_ms_max = 0;
  std::vector<std::string> lost_agents, policy_swaps, restarts;
  Supervisor supervisor;
  const auto take_swaps = [&] {
    swaps.take_each([&](const swarm_PolicyAck& a) {
      policy_swaps.push_back("UAV " + std::to_string(a.uav) + ": " + a.message + (a.ok ? " (swapped)" : " (refused)"));
    });
  };
  std::string events;
  const auto sum_up = [&](const GatheredEpisode& g) {
    if (!g.events.empty()) events += "episode " + std::to_string(g.episode) + ": " + g.events;
    p50_sum += g.sim.latency_p50_ms;
    ticks += g.sim.length;
    seconds += g.sim.seconds;
    p99_max = std::max(p99_max, g.sim.latency_p99_ms);
    misses += g.sim.deadline_misses;
    late += g.sim.late_uplinks;
    rejected += g.ground.rejected;
    duplicates += g.ground.duplicates;
    fused += g.ground.fused;
    given_up += g.ground.given_up;
    out_of_sequence += g.ground.out_of_sequence;
    acked += g.ground.acked;
    held += g.sim.delayed_uplinks;
    held_records += g.sim.records_delayed;
    held_steps += g.sim.delay_steps;
    held_ms_sum += g.sim.delay_ms_mean * static_cast<double>(g.sim.delayed_uplinks);
    held_ms_max = std::max(held_ms_max, g.sim.delay_ms_max);
    outages += g.sim.outage_steps;
    resent += g.resent;
    samples += g.samples;
  };
  ProgressBar progress("episodes", episodes, !o.quiet);
  while (summed() < episodes) {
    if (interrupted) {
      launcher.stop_all();
      std::fprintf(stderr, "swarm run: interrupted; stopped every process it started\n");
      return 130;
    }
    starts.take_each([&](const swarm_EpisodeStart&) { stepping = true; });
    if (const Child* failed = launcher.poll()) {
      const bool agent = failed->label.rfind("swarm-agent", 0) == 0;
      const bool ground = failed->label == "swarm-gs";
      // Supervised while the simulator runs: after it, a process that exits
      // (as agents do when the simulator leaves) has nothing to rejoin.
      if (o.respawn && (agent || ground) && launcher.running("swarm-sim") && supervisor.may_restart(*failed)) {
        const std::string end = describe_end(*failed);
        std::this_thread::sleep_for(supervisor.backoff(*failed));
        const Child& again = launcher.restart(*failed);
        restarts.push_back(end + "; started again (pid " + std::to_string(again.pid) + ")");
        std::fprintf(stderr, "swarm run: %s; started it again (pid %d, restart %d)%s\n", end.c_str(),
                     static_cast<int>(again.pid), again.restarts,
                     ground ? ": it recovers from its journal" : ": its UAVs rejoin");
      } else if (agent && !stepping && failed->restarts < kStartupRestarts) {
        const std::string end = describe_end(*failed);
        std::this_thread::sleep_for(std::chrono::milliseconds(200 << failed->restarts));  // backoff
        const Child& again = launcher.restart(*failed);
        std::fprintf(stderr, "swarm run: %s while the run was starting; started it again (pid %d, restart %d of %d)\n",
                     end.c_str(), static_cast<int>(again.pid), again.restarts, kStartupRestarts);
      } else if (agent) {  // a fault the emulation survives
        std::fprintf(stderr, "swarm run: %s; its UAVs hover until an agent for them rejoins\n",
                     describe_end(*failed).c_str());
        lost_agents.push_back(failed->label);
      } else {
        launcher.stop_all();
        std::fprintf(stderr, "swarm run: %s; stopped the others\n", describe_end(*failed).c_str());
        return 1;
      }
    }
    waitset.wait(std::chrono::milliseconds(100));
    take_swaps();
    const auto now = std::chrono::steady_clock::now();
    reports.take_each([&](const swarm_EpisodeReport& r) { gatherer.add(r, now); });
    while (const auto g = gatherer.next(now)) {
      sum_up(*g);
      const policies::EpisodeResult result = episode_result(*g);
      summary.add(result);
      json.write(result, run_json(o.mode, *g));
      progress.update(summary.episodes());
    }
    if (launcher.running("swarm-sim") || launcher.running("swarm-gs")) continue;
    if (!both_gone_at) both_gone_at = now;
    if (summed() < episodes && now - *both_gone_at > kReportsAfterExit) {
      launcher.stop_all();
      std::fprintf(stderr,
                   "swarm run: swarm-sim and swarm-gs finished, but %d of %d episodes were never reported in full "
                   "(waiting for %s); stopped the others\n",
                   episodes - summed(), episodes, gatherer.waiting_for().c_str());
      return 1;
    }
  }
  progress.finish();
  launcher.finish(10.0);
  for (const auto& child : launcher.children())
    if ((child.exit_code != 0 || child.signal != 0) && !child.replaced && child.label.rfind("swarm-agent", 0) != 0) {
      std::fprintf(stderr, "swarm run: %s\n", describe_end(child).c_str());
      return 1;
    }
  json.flush();
  take_swaps();  // acknowledgements that came with the last episode
  std::ostringstream out;
  out << "scenario " << o.scenario_path << "  policy " << o.policy << "  downlink "
      << core::to_string(scenario.downlink) << "  " << counted(episodes, "episode") << "  seeds " << seed << ".."
      << seed + static_cast<std::uint64_t>(episodes) - 1 << "  mode " << o.mode << " over DDS (domain " << domain
      << ", " << counted(agent_processes, "agent process", "agent processes")
      << (secure.empty() ? "" : ", secured with " + secure) << ")\n\n"
      << summary.table() << "\n"
      << "ground station: " << counted(rejected, "record") << " rejected, " << counted(duplicates, "duplicate")
      << " ignored, " << counted(fused, "record") << " fused, acknowledged sequence numbers sum to " << acked;
  // The sum is fused + given up: nothing acknowledged was lost on the way.
  if (given_up > 0) out << " (" << given_up << " of them given up on board)";
  if (out_of_sequence > 0)
    out << "; " << counted(out_of_sequence, "record") << " refused out of sequence (after an uplink lost on the way; sent again)";
  out << "\n";
  if (!events.empty() || !lost_agents.empty() || !restarts.empty() || gatherer.late_reports() > 0) {
    out << "faults:\n" << events;
    for (const auto& label : lost_agents) out << "  process lost: " << label << "\n";
    for (const auto& line : restarts) out << "  restarted (--respawn): " << line << "\n";
    if (gatherer.late_reports() > 0)
      out << "  " << counted(gatherer.late_reports(), "agent report") << " came after their episode was summed; "
          << "its records buffered and dropped leave them out\n";
  }
  if (!policy_swaps.empty()) {
    out << "policy swaps (swarm policy):\n";
    for (const auto& line : policy_swaps) out << "  " << line << "\n";
  }
  char line[384];
  if (seconds > 0) {
    std::snprintf(line, sizeof line, "%s: %s in %.3f s of stepping = %.0f ticks/s\n", o.mode.c_str(),
                  counted(ticks, "tick").c_str(), seconds, static_cast<double>(ticks) / seconds);
    out << line;
  }
  if (ticks > 0) {
    std::snprintf(line, sizeof line, "traffic: %.1f samples written a tick, by all processes together\n",
                  static_cast<double>(samples) / static_cast<double>(ticks));
    out << line;
  }
  std::snprintf(line, sizeof line,
                "tick latency (start to step report): p50 %.3f ms (mean over episodes), p99 %.3f ms (worst episode)\n",
                p50_sum / episodes, p99_max);
  out << line;
  // What the channel applied (link.*), as the simulator counted it.
  if (held > 0 || outages > 0 || resent > 0) {
    std::snprintf(line, sizeof line,
                  "channel: %s on accessible cells without a link; %s (%s) held back %.2f steps on average, "
                  "%.1f ms (at most %.1f ms); %s sent again\n",
                  counted(outages, "UAV-step").c_str(), counted(held, "uplink").c_str(),
                  counted(held_records, "record").c_str(),
                  held_records > 0 ? static_cast<double>(held_steps) / static_cast<double>(held_records) : 0.0,
                  held > 0 ? held_ms_sum / static_cast<double>(held) : 0.0, held_ms_max, counted(resent, "record").c_str());
    out << line;
  }
  if (o.mode == "realtime") {
    std::snprintf(line, sizeof line, "real time at %g Hz: %s missed their deadline (UAV stayed), %s a step late\n",
                  scenario.dds_tick_hz, counted(misses, "action").c_str(), counted(late, "uplink came", "uplinks came").c_str());
    out << line;
  }
  out << summary.digest_line();
  std::fputs(out.str().c_str(), report);
  return 0;
}

}  // namespace swarm::cli
