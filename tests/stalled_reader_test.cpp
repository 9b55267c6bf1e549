// A watcher that never takes cannot slow the run. Before the run starts, a
// foreign participant puts a reader on every topic in every partition the run
// uses, with the most demanding QoS a reader can ask for: reliable, keep-all,
// room for one sample (so its history is full after the first and it refuses
// the rest). It never takes. The run must still complete with the digest of
// a run without it, at a tick rate of the same order (a writer that waited on
// this reader would block for its max_blocking_time, 10 s, at every write).
//
//   swarm_stalled_reader_test <swarm> <scenario.yaml> <domain> <out-dir>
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

// Runs `args` with stdout into `path`; its exit status, or -1 when it had to
// be stopped (by its pid) after `seconds`.
int run(std::vector<std::string> args, const std::string& path, int seconds) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);  // its errors too
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) return -2;
  int status = 0;
  for (int i = 0; i < seconds * 10; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGTERM);
  waitpid(pid, &status, 0);
  return -1;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string digest_of(const std::string& summary) {
  std::smatch m;
  return std::regex_search(summary, m, std::regex("digest ([0-9a-f]+)")) ? m[1].str() : "";
}

double ticks_per_second(const std::string& summary) {
  std::smatch m;
  return std::regex_search(summary, m, std::regex("= ([0-9]+) ticks/s")) ? std::stod(m[1].str()) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return fail("usage: swarm_stalled_reader_test <swarm> <scenario.yaml> <domain> <out-dir>");
  const std::string swarm = argv[1], scenario = argv[2], domain = argv[3], out = argv[4];
  setenv("CYCLONEDDS_URI", swarm::dds::loopback_config(32).c_str(), 1);
  const std::vector<std::string> args{swarm, "run", scenario, "--episodes", "5", "--seed", "5", "--domain", domain, "--quiet"};

  const int clean_rc = run(args, out + "/clean.txt", 120);
  const std::string clean = read_file(out + "/clean.txt");
  if (clean_rc != 0 || digest_of(clean).empty()) return fail("the run without a watcher failed:\n" + clean);

  swarm::dds::Node node(std::stoi(domain));
  const auto& t = node.topics();
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(qos, 1, 1, 1);
  // Deleted with the participant, when the test ends.
  int readers = 0;
  for (const std::string partition : {"", "ground", "air", "uav/0", "uav/1", "uav/2"}) {
    dds_qos_t* sub_qos = dds_create_qos();
    const char* name = partition.c_str();
    dds_qset_partition(sub_qos, 1, &name);
    const dds_entity_t subscriber =
        swarm::dds::check(dds_create_subscriber(node.participant().get(), sub_qos, nullptr), "dds_create_subscriber");
    dds_delete_qos(sub_qos);
    for (dds_entity_t topic : {t.scenario.get(), t.episode_start.get(), t.hello.get(), t.episode_report.get(),
                               t.sensor.get(), t.uplink.get(), t.tick_close.get(), t.claims.get(), t.downlink.get(),
                               t.snapshot.get(), t.step_report.get(), t.action.get(), t.policy_command.get(),
                               t.policy_ack.get(), t.view.get()}) {
      swarm::dds::check(dds_create_reader(subscriber, topic, qos, nullptr), "dds_create_reader");
      ++readers;
    }
  }
  dds_delete_qos(qos);

  const int watched_rc = run(args, out + "/watched.txt", 240);
  const std::string watched = read_file(out + "/watched.txt");
  if (watched_rc != 0) return fail("with a reader that never takes, the run " +
                                   std::string(watched_rc == -1 ? "did not finish in 240 s" : "failed") + ":\n" + watched);
  if (digest_of(watched) != digest_of(clean))
    return fail("the digest changed with the watcher: " + digest_of(watched) + " against " + digest_of(clean));
  const double before = ticks_per_second(clean), after = ticks_per_second(watched);
  std::printf("%d stalled readers: digest %s unchanged; %.0f ticks/s without, %.0f with\n", readers,
              digest_of(clean).c_str(), before, after);
  // Of the same order: a writer that waited on this reader would fall by orders
  // of magnitude (10 s a write). What the reader still costs, it costs by being
  // sent every sample and refusing it (BENCHMARKS.md).
  if (after < 0.25 * before) return fail("the watcher slowed the run to under a quarter of its rate");
  return 0;
}
