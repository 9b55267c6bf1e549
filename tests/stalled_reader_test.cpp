// A watcher that never takes cannot slow the run. Three runs of the same
// scenario: alone; watched by a foreign participant with a reader on every
// topic in every partition the run uses that takes whatever arrives; and
// watched by such readers that never take, with the most demanding QoS a
// reader can ask for: reliable, keep-all, room for one sample (so their
// history is full after the first and they refuse the rest). Every run must
// have the digest of the run alone, and not taking must cost no more than
// being watched at all (a writer that waited on such a reader would block for
// its max_blocking_time, 10 s, at every write).
//
// With `unbounded`, the readers keep everything instead (they acknowledge
// what they never take): the most common watcher that falls behind.
//
//   swarm_stalled_reader_test <swarm> <scenario.yaml> <domain> <out-dir> [full|unbounded]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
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
  const int error = posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);  // it holds heap memory (LeakSanitizer)
  if (error != 0) return -2;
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

// A foreign participant with a reader on every topic in every partition the
// run uses: reliable, keep-all, with room for one sample ("full") or without
// bound ("unbounded"); `takes`: a thread takes whatever arrives.
class Watcher {
 public:
  Watcher(int domain, const std::string& history, bool takes) : node_(domain) {
    const auto& t = node_.topics();
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    if (history == "full") dds_qset_resource_limits(qos, 1, 1, 1);
    for (const std::string partition : {"", "ground", "air", "map", "uav/0", "uav/1", "uav/2"}) {
      dds_qos_t* sub_qos = dds_create_qos();
      const char* name = partition.c_str();
      dds_qset_partition(sub_qos, 1, &name);
      const dds_entity_t subscriber =
          swarm::dds::check(dds_create_subscriber(node_.participant().get(), sub_qos, nullptr), "dds_create_subscriber");
      dds_delete_qos(sub_qos);
      for (dds_entity_t topic : {t.scenario.get(), t.episode_start.get(), t.hello.get(), t.episode_report.get(),
                                 t.sensor.get(), t.uplink.get(), t.tick_close.get(), t.claims.get(), t.downlink.get(),
                                 t.map_delta.get(), t.snapshot.get(), t.step_report.get(), t.action.get(), t.policy_command.get(),
                                 t.policy_ack.get(), t.view.get()})
        readers_.push_back(swarm::dds::check(dds_create_reader(subscriber, topic, qos, nullptr), "dds_create_reader"));
    }
    dds_delete_qos(qos);  // the readers are deleted with the participant
    if (takes) taker_ = std::thread([this] { take_all(); });
  }
  ~Watcher() {
    stop_ = true;
    if (taker_.joinable()) taker_.join();
  }
  int readers() const { return static_cast<int>(readers_.size()); }

 private:
  void take_all() {
    while (!stop_) {
      bool any = false;
      for (dds_entity_t reader : readers_) {
        void* samples[64] = {nullptr};
        dds_sample_info_t infos[64];
        const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
        if (n > 0) dds_return_loan(reader, samples, n), any = true;
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  swarm::dds::Node node_;
  std::vector<dds_entity_t> readers_;
  std::atomic<bool> stop_{false};
  std::thread taker_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6)
    return fail("usage: swarm_stalled_reader_test <swarm> <scenario.yaml> <domain> <out-dir> [full|unbounded]");
  const std::string swarm = argv[1], scenario = argv[2], domain = argv[3], out = argv[4];
  const std::string history = argc == 6 ? argv[5] : "full";
  if (history != "full" && history != "unbounded") return fail("history '" + history + "': allowed: full, unbounded");
  setenv("CYCLONEDDS_URI", swarm::dds::loopback_config(32).c_str(), 1);
  const std::vector<std::string> args{swarm, "run", scenario, "--episodes", "5", "--seed", "5", "--domain", domain, "--quiet"};

  const auto watched_run = [&](const std::string& name, std::string& summary) {
    const std::string path = out + "/stalled_" + history + "_" + name + ".txt";
    const int rc = run(args, path, 240);
    summary = read_file(path);
    if (rc != 0)
      throw std::runtime_error("the run " + name + " " + (rc == -1 ? "did not finish in 240 s" : "failed") + ":\n" + summary);
  };
  std::string clean, prompt, stalled;
  int readers = 0;
  try {
    watched_run("alone", clean);
    {
      Watcher taking(std::stoi(domain), "unbounded", true);
      watched_run("watched_by_a_taking_reader", prompt);
    }
    Watcher never(std::stoi(domain), history, false);
    readers = never.readers();
    watched_run("watched_by_a_reader_that_never_takes", stalled);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  if (digest_of(clean).empty() || digest_of(stalled) != digest_of(clean) || digest_of(prompt) != digest_of(clean))
    return fail("the digest changed with a watcher: " + digest_of(stalled) + " (never takes), " + digest_of(prompt) +
                " (takes), " + digest_of(clean) + " (alone)");
  const double alone = ticks_per_second(clean), taking = ticks_per_second(prompt), never = ticks_per_second(stalled);
  std::printf("%d readers on every topic and partition: digest %s in all three runs; %.0f ticks/s alone, %.0f watched "
              "by readers that take, %.0f by readers that never take (%s history)\n",
              readers, digest_of(clean).c_str(), alone, taking, never, history.c_str());
  // A writer that waited on a reader that never takes would fall by orders of
  // magnitude (10 s a write). Being watched at all costs the sending and the
  // watcher's receiving (2 cores here); not taking must cost no more than that,
  // within the noise of a run.
  if (never < 0.5 * taking) return fail("a reader that never takes slowed the run more than one that takes");
  return 0;
}
