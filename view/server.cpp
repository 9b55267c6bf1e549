#include "view/server.hpp"

#include <httplib.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/json.hpp"

namespace swarm::view {

struct Server::Impl {
  FrameFeed& feed;
  std::unique_ptr<Replay> replay;
  std::string source;
  std::mutex replay_mutex;
  // Wakes the player at once on a control (a new speed takes effect now, not
  // after the old period) or on stop; `controls` counts the controls.
  std::condition_variable replay_changed;
  std::uint64_t controls = 0;
  std::atomic<bool> stopping{false};

  void stop_player() {
    {
      std::lock_guard<std::mutex> lock(replay_mutex);
      stopping = true;
    }
    replay_changed.notify_all();
  }
  httplib::Server http;
  int port = 0;

  Impl(FrameFeed& f, std::unique_ptr<Replay> r, std::string s) : feed(f), replay(std::move(r)), source(std::move(s)) {}

  std::string info() {
    std::string out = std::string("{\"mode\":\"") + (replay ? "replay" : "live") + "\",\"source\":" +
                      core::json_string(source);
    if (replay) {
      std::lock_guard<std::mutex> lock(replay_mutex);
      out += ",\"replay\":" + replay->state_json();
    }
    return out + "}";
  }

  void routes() {
    // A page holds a worker for its event stream: room for many pages, and
    // idle keep-alive connections do not hold one for long.
    http.new_task_queue = [] { return new httplib::ThreadPool(32); };
    http.set_keep_alive_timeout(2);
    http.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(kPageHtml, "text/html; charset=utf-8");
    });
    http.Get("/info", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(info(), "application/json");
    });
    http.Get("/state", [this](const httplib::Request&, httplib::Response& res) {
      const auto item = feed.next(0, std::chrono::milliseconds(0));
      if (!item) {
        res.status = 503;
        res.set_content("{\"error\":\"no frame yet: is a run going on this domain?\"}", "application/json");
        return;
      }
      res.set_content(item->json, "application/json");
    });
    http.Get("/events", [this](const httplib::Request&, httplib::Response& res) { stream(res); });
    http.Post("/control", [this](const httplib::Request& req, httplib::Response& res) { control(req, res); });
  }

  // Server-sent events: the history of a live run, then every new frame; a
  // comment every second keeps the connection open and notices a closed page.
  void stream(httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    auto last = std::make_shared<std::uint64_t>(0);
    auto greeted = std::make_shared<bool>(false);
    res.set_chunked_content_provider("text/event-stream", [this, last, greeted](std::size_t, httplib::DataSink& sink) {
      if (stopping) return false;
      if (!*greeted) {
        *greeted = true;
        const std::string history = "event: history\ndata: " + (replay ? std::string("[]") : feed.event_history()) + "\n\n";
        if (!sink.write(history.data(), history.size())) return false;
      }
      const auto item = feed.next(*last, std::chrono::milliseconds(1000));
      std::string message = ": waiting\n\n";
      if (item) {
        // Frames shown since the last one sent are skipped, their events not.
        const std::string missed = *last ? feed.skipped_events(*last, item->sequence) : "[]";
        message = missed == "[]" ? "" : "event: events\ndata: " + missed + "\n\n";
        *last = item->sequence;
        message += "data: " + item->json + "\n\n";
      }
      return !stopping && sink.write(message.data(), message.size());
    });
  }

  void control(const httplib::Request& req, httplib::Response& res) {
    if (!replay) {
      res.status = 409;
      res.set_content("{\"error\":\"a live run cannot be controlled; replay a recording to pause and step\"}",
                      "application/json");
      return;
    }
    // A page of ours says so; a form on another site cannot set the header
    // (and its preflight gets no answer).
    if (req.get_header_value("X-Swarm-View") != "1") {
      res.status = 403;
      res.set_content("{\"error\":\"control requests come from the swarm view page (header X-Swarm-View: 1)\"}",
                      "application/json");
      return;
    }
    try {
      std::lock_guard<std::mutex> lock(replay_mutex);
      const std::size_t before = replay->cursor();
      replay->control(req.get_param_value("action"), req.get_param_value("value"));
      if (replay->cursor() != before) feed.show_json(replay->current());
      res.set_content(replay->state_json(), "application/json");
      ++controls;
      replay_changed.notify_all();
    } catch (const std::invalid_argument& e) {
      res.status = 400;
      res.set_content("{\"error\":" + core::json_string(e.what()) + "}", "application/json");
    }
  }

  // Plays the replay at its speed while the server runs.
  void play() {
    std::unique_lock<std::mutex> lock(replay_mutex);
    feed.show_json(replay->current());
    while (!stopping) {
      const std::uint64_t seen = controls;
      const auto period = std::chrono::duration<double>(1.0 / replay->speed());
      // A control or stop meanwhile: start the period again at its speed.
      if (replay_changed.wait_for(lock, period, [&] { return stopping || controls != seen; })) continue;
      if (replay->advance()) feed.show_json(replay->current());
    }
  }
};

Server::Server(FrameFeed& feed, std::unique_ptr<Replay> replay, std::string source)
    : impl_(std::make_unique<Impl>(feed, std::move(replay), std::move(source))) {
  impl_->routes();
}

Server::~Server() { stop(); }

void Server::bind(const std::string& host, int port) {
  if (port == 0) impl_->port = impl_->http.bind_to_any_port(host);
  else impl_->port = impl_->http.bind_to_port(host, port) ? port : -1;
  if (impl_->port <= 0)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             " (in use? choose another with --port, or --port 0 for any free one)");
}

int Server::port() const { return impl_->port; }

void Server::run() {
  std::thread player;
  if (impl_->replay) player = std::thread([this] { impl_->play(); });
  impl_->http.listen_after_bind();
  impl_->stop_player();
  impl_->feed.close();
  if (player.joinable()) player.join();
}

void Server::stop() {
  impl_->stop_player();
  impl_->feed.close();
  impl_->http.stop();
}

}  // namespace swarm::view
