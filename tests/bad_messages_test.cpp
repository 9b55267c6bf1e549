// A foreign participant publishes bad evidence straight onto the ground
// partition while `swarm run` is going: a UAV id out of range, cells outside
// the grid, NaN, negative and unnormalised masses, and records that repeat an
// (uav, seq) already fused; and a hello claiming 2^31 − 1 UAVs. The ground
// station must reject and count each bad record, the simulator clamp the
// hello, and the final belief map must be that of a run without them.
//
// With --secure DIR the run is secured (swarm pki init DIR) and this
// participant holds no certificate: it sends the same messages throughout the
// run, none reaches a process, and nothing is rejected or counted.
//
//   swarm_bad_messages_test <swarm> <scenario.yaml> <domain> <out-dir> [--secure DIR]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "idl/process.hpp"
#include "policies/rollout.hpp"

extern char** environ;

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "FAILED: %s\n", why.c_str());
  return 1;
}

swarm_EvidenceMsg record(std::uint64_t seq, int cell, double t, double n, double u) {
  return swarm_EvidenceMsg{seq, cell, 1, {t, n, u}};
}

}  // namespace

int main(int argc, char** argv) {
  const bool secured = argc == 7 && std::string(argv[5]) == "--secure";
  if (argc != 5 && !secured)
    return fail("usage: swarm_bad_messages_test <swarm> <scenario.yaml> <domain> <out-dir> [--secure DIR]");
  const std::string swarm = argv[1], scenario_path = argv[2], domain = argv[3], out = argv[4];
  setenv("CYCLONEDDS_URI", swarm::dds::loopback_config(16).c_str(), 1);

  // The run under test, stdout to a file.
  const std::string stdout_path = out + "/run.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args{swarm, "run", scenario_path, "--seed", "3", "--domain", domain, "--quiet",
                                "--json", out + "/run.jsonl"};
  if (secured) args.insert(args.end(), {"--secure", argv[6]});
  std::vector<char*> argv_run;
  for (auto& a : args) argv_run.push_back(a.data());
  argv_run.push_back(nullptr);
  pid_t pid = -1;
  const int spawn_error = posix_spawn(&pid, swarm.c_str(), &actions, nullptr, argv_run.data(), environ);
  posix_spawn_file_actions_destroy(&actions);  // it holds heap memory (LeakSanitizer)
  if (spawn_error != 0) return fail("cannot start swarm run");

  int rc = 0, status = 0;
  bool reaped = false;
  try {
    swarm::dds::Node node(std::stoi(domain));
    // A hello claiming 2^31 − 1 UAVs (durable: the simulator reads it while it
    // gathers its processes): its range is clamped, not looped over.
    auto hello = node.writer(node.topics().hello, "", swarm::dds::durable_qos());
    hello.write(swarm_Hello{swarm::dds::kAgentRole, 0, 2147483647, 0});
    auto uplink = node.writer(node.topics().uplink, swarm::dds::kGroundPartition, swarm::dds::step_qos());
    auto steps = node.reader(node.topics().step_report, "", swarm::dds::step_qos());
    swarm::dds::WaitSet waitset(node.participant());
    waitset.attach(steps);
    int tick = 0;
    // Inject once UAV 0's first records (seq 1..) are fused and the ground
    // station reads the ground partition. Unauthenticated, this participant
    // hears nothing: it sends from the start to the end of the run instead.
    if (!secured)
      swarm::dds::wait_for(waitset, [&] { steps.take_each([&](const swarm_StepReport& r) { tick = r.t; }); },
                           [&] { return tick >= 10 && uplink.matched() >= 1; }, std::chrono::seconds(60),
                           "step 10 of the run");
    std::vector<swarm_EvidenceMsg> bad_uav{record(900, 5, 0.5, 0.25, 0.25)};
    std::vector<swarm_EvidenceMsg> bad_content{
        record(901, -1, 0.5, 0.25, 0.25),         // cell outside the grid
        record(902, 2500, 0.5, 0.25, 0.25),       // cell outside the grid
        record(903, 7, std::nan(""), 0.5, 0.5),   // NaN
        record(904, 7, -0.2, 0.6, 0.6),           // negative mass
        record(905, 7, 0.5, 0.5, 0.2)};           // sums to 1.2
    std::vector<swarm_EvidenceMsg> repeated{record(1, 7, 0.9, 0, 0.1), record(2, 8, 0.9, 0, 0.1),
                                            record(3, 9, 0.9, 0, 0.1)};
    auto send = [&](int uav, std::vector<swarm_EvidenceMsg>& records) {
      std::vector<swarm_Uplink> one(1);
      one[0].episode = 0;
      one[0].uav = uav;
      one[0].t = tick + 1;
      swarm::dds::borrow(one[0].records, records);
      swarm_UplinkBundle msg{};
      swarm::dds::borrow(msg.uplinks, one);
      uplink.write(msg);
    };
    int sent = 0, matched = 0;
    do {
      send(99, bad_uav);
      send(0, bad_content);
      send(0, repeated);
      ++sent;
      matched = std::max(matched, static_cast<int>(uplink.matched() + steps.matched()));
      if (secured) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      reaped = waitpid(pid, &status, WNOHANG) == pid;
    } while (secured && !reaped && sent < 3000);
    if (secured) {
      if (matched != 0) throw std::runtime_error("an unauthenticated participant matched a secured run's endpoint");
      std::printf("sent the bad messages %d times; no endpoint of the secured run matched\n", sent);
    }
    dds_wait_for_acks(uplink.get(), DDS_SECS(secured ? 0 : 10));
  } catch (const std::exception& e) {
    rc = fail(e.what());
  }

  for (int i = 0; i < 1200 && !reaped; ++i) {
    reaped = waitpid(pid, &status, WNOHANG) == pid;
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!reaped) {  // still running: stop it by its pid
    kill(pid, SIGTERM);
    waitpid(pid, &status, 0);
    return fail("swarm run did not finish");
  }
  if (rc) return rc;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return fail("swarm run failed");

  std::ifstream text(stdout_path);
  std::stringstream summary;
  summary << text.rdbuf();
  const std::string counted = secured ? "ground station: 0 records rejected, 0 duplicates ignored"
                                      : "ground station: 6 records rejected, 3 duplicates ignored";
  if (summary.str().find(counted) == std::string::npos)
    return fail("expected '" + counted + "' in\n" + summary.str());

  const auto scenario = swarm::core::load_scenario_file(scenario_path);
  swarm::sim::Env env(scenario);
  auto team = swarm::policies::make_team("greedy", scenario);
  const std::string expected = swarm::core::to_hex(swarm::policies::run_episode(env, team, 3).digest);
  if (summary.str().find("digest " + expected) == std::string::npos)
    return fail("the map was touched: expected digest " + expected + " in\n" + summary.str());
  std::printf("%s, digest %s as without them\n", counted.c_str(), expected.c_str());
  return 0;
}
