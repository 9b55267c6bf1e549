#pragma once
// The web server of `swarm view` (docs/view.md): the page and its script,
// built into the binary (no CDN: it works offline), and
//   GET  /events   server-sent events: the event history, then each new frame
//   GET  /state    the newest frame as JSON
//   GET  /info     {"mode":"live"|"replay","source":…} (and the replay's state)
//   POST /control?action=play|pause|step|back|seek|speed[&value=V]   replay only
// cpp-httplib stays inside server.cpp.
#include <memory>
#include <string>

#include "view/feed.hpp"

namespace swarm::view {

class Server {
 public:
  // `replay` null: a live run fed by the caller through `feed`.
  Server(FrameFeed& feed, std::unique_ptr<Replay> replay, std::string source);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds; port 0 picks a free one. Throws std::runtime_error when it cannot.
  void bind(const std::string& host, int port);
  int port() const;
  // Serves until stop(); plays the replay, if any, meanwhile.
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The page, its script and its style, as served.
extern const char* const kPageHtml;

}  // namespace swarm::view
