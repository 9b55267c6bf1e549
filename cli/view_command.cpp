// `swarm view`: a web page of a run, live over DDS or replayed from a
// recording (docs/view.md). Live, it is a read-only participant: it only
// reads the simulator's best-effort view topic, so it cannot slow the run.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "idl/process.hpp"
#include "idl/security.hpp"
#include "idl/view_msg.hpp"
#include "view/server.hpp"

namespace swarm::cli {

namespace {

volatile std::sig_atomic_t stop_signal = 0;
void on_stop_signal(int) { stop_signal = 1; }

// Feeds the page every view frame of the run on `domain` until `done`
// (the server has stopped).
void follow_run(int domain, view::FrameFeed& feed, const std::atomic<bool>& done) {
  dds::Node node(domain);
  auto frames = node.reader(node.topics().view, "", dds::view_qos());
  dds::WaitSet waitset(node.participant());
  waitset.attach(frames);
  while (!done) {
    waitset.wait(std::chrono::milliseconds(200));
    frames.take_each([&](const swarm_ViewFrame& m) { feed.show(dds::from_message(m)); });
  }
}

}  // namespace

int view_command(const std::vector<std::string>& args) {
  std::string recording, host = "127.0.0.1", port_text = "8080", domain_text, secure;
  ArgParser parser("swarm view [RECORDING] [options]",
                   "Serves a web page of a run on http://HOST:PORT/: the scene (zones, UAVs with their link and\n"
                   "trail, active and verified targets), the ground station's m_T and m_U, each UAV's freshness\n"
                   "and buffer, the score and the events. Live, it watches the `swarm run` on --domain (on this\n"
                   "host or, with a CYCLONEDDS_URI of your own, another); given a RECORDING of\n"
                   "`swarm run --record FILE`, it replays it with play, pause, step and seek.");
  parser.positional("RECORDING", "a recording to replay instead of watching a live run", &recording, false);
  parser.option("--port", "P", "the port to serve on (default 8080; 0: any free one, printed)", &port_text);
  parser.option("--host", "H", "the address to serve on (default 127.0.0.1: this machine only)", &host);
  parser.option("--domain", "D", "live: the DDS domain id of the run (default 0)", &domain_text);
  parser.option("--secure", "DIR", "live, a secured run (swarm run --secure DIR): join as DIR's viewer identity",
                &secure);
  if (!parser.parse(args)) return 0;
  const int port = static_cast<int>(to_unsigned("--port", port_text, 0, 65535));
  if (!recording.empty() && !domain_text.empty())
    throw UsageError("--domain watches a live run; a RECORDING is replayed from the file (give one or the other)");
  const int domain = domain_text.empty() ? 0 : static_cast<int>(to_unsigned("--domain", domain_text, 0, 232));
  if (!secure.empty() && !recording.empty()) throw UsageError("--secure joins a live run; a RECORDING needs none");
  if (!secure.empty()) dds::use_identity(secure, "viewer");

  view::FrameFeed feed;
  std::unique_ptr<view::Replay> replay;
  std::string source = "domain " + std::to_string(domain);
  if (!recording.empty()) {
    replay = std::make_unique<view::Replay>(view::Replay::load(recording));
    source = recording;
  } else {
    dds::ensure_local_config();
  }
  const std::size_t frames = replay ? replay->size() : 0;
  if (replay && replay->cut_off_line())
    std::fprintf(stderr, "swarm view: note: %s:%d is a frame cut off (the run stopped while writing it); left out\n",
                 recording.c_str(), replay->cut_off_line());
  view::Server server(feed, std::move(replay), source);
  server.bind(host, port);
  std::printf("swarm view: http://%s:%d/ (%s%s)\n", host.c_str(), server.port(),
              frames ? "replaying " : "live, ", frames ? (source + ", " + std::to_string(frames) + " frames").c_str()
                                                       : source.c_str());
  std::fflush(stdout);

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::atomic<bool> stop_requested{false}, served{false}, failed{false};
  // Asks the server to stop until it has: a stop asked for before it listens
  // would otherwise be lost.
  std::thread watcher([&] {
    while (!stop_signal && !stop_requested) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    while (!served) {
      server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::thread follower;
  if (!frames)
    follower = std::thread([&] {
      try {
        follow_run(domain, feed, served);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "swarm view: cannot watch domain %d: %s\n", domain, e.what());
        failed = true;
        stop_requested = true;
      }
    });
  server.run();
  served = true;
  stop_requested = true;
  watcher.join();
  if (follower.joinable()) follower.join();
  return failed ? 1 : 0;
}

}  // namespace swarm::cli
