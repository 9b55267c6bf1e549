#pragma once
// What the page of `swarm view` is fed (docs/view.md): the newest frame of a
// live run, or a recording's frames under a cursor that plays, pauses, steps
// and seeks. Thread-safe; the HTTP server waits on it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "view/frame.hpp"

namespace swarm::view {

struct FeedItem {
  std::uint64_t sequence = 0;  // 1, 2, … as frames are shown
  std::string json;
};

class FrameFeed {
 public:
  static constexpr std::size_t kEventHistory = 300;

  // Shows a frame; its events join the history a page gets on connecting.
  void show(const Frame& frame);
  // Shows a frame already in JSON (a recording's line).
  void show_json(std::string json);
  // The newest frame if it is newer than `after`, waiting up to `timeout`.
  std::optional<FeedItem> next(std::uint64_t after, std::chrono::milliseconds timeout) const;
  // The last kEventHistory events of a live run, oldest first, as a JSON array.
  std::string event_history() const;
  // The events of the frames shown after `after` and before `upto`, as one
  // JSON array: what a page that only sees the newest frame would miss.
  std::string skipped_events(std::uint64_t after, std::uint64_t upto) const;
  std::uint64_t shown() const;
  // Wakes every waiter for good (the server stops).
  void close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  // Makes `json` the newest frame, keeps its events for skipped_events and
  // wakes the waiters; the caller holds the lock.
  void publish(std::string json);

  FeedItem newest_;
  std::deque<std::string> events_;
  std::deque<std::pair<std::uint64_t, std::string>> frame_events_;  // recent frames' event arrays
  bool closed_ = false;
};

// A recording played back: one JSON frame per line, as `swarm run --record`
// writes them.
class Replay {
 public:
  // Indexes the file's frames (where each line starts) and reads a frame
  // when it is shown, so a long recording is not held in memory. Throws
  // std::runtime_error naming the file and line when it cannot be read or a
  // line is not a frame.
  static Replay load(const std::string& path);
  explicit Replay(std::vector<std::string> frames);  // frames in memory

  std::size_t size() const { return path_.empty() ? frames_.size() : index_.size(); }
  std::size_t cursor() const { return cursor_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }  // frames a second while playing
  std::string current() const;

  // play, pause, step (one frame on), back (one frame back), seek (to frame
  // `argument`), speed (frames a second, `argument`). Stepping or seeking
  // pauses. Throws std::invalid_argument saying what is allowed.
  void control(const std::string& action, const std::string& argument = "");
  // While playing: one frame on; pauses at the last. Returns whether it moved.
  bool advance();
  // {"playing":…,"cursor":…,"frames":…,"speed":…}
  std::string state_json() const;
  // The line of a last frame cut off by a run that stopped while writing it
  // (it is left out), or 0.
  int cut_off_line() const { return cut_off_line_; }

 private:
  int cut_off_line_ = 0;
  std::vector<std::string> frames_;  // in memory, or
  std::string path_;                 // read from this file, where index_ says
  std::vector<std::pair<std::streamoff, std::size_t>> index_;  // each frame's offset and length
  std::size_t cursor_ = 0;
  bool playing_ = false;
  double speed_ = 30.0;
};

}  // namespace swarm::view
