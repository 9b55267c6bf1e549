#include "view/feed.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace swarm::view {

namespace {
constexpr std::size_t kRecentFrames = 256;

// The events array of a frame's JSON: its last key (to_json writes it so).
std::string events_array(const std::string& json) {
  const auto at = json.rfind(",\"events\":[");
  if (at == std::string::npos || json.size() < at + 12) return "[]";
  return json.substr(at + 10, json.size() - at - 11);
}

// The elements of a JSON array's text, without its brackets.
std::string elements(const std::string& array) { return array.size() >= 2 ? array.substr(1, array.size() - 2) : ""; }
}  // namespace

void FrameFeed::publish(std::string json) {
  std::string array = events_array(json);
  newest_ = {newest_.sequence + 1, std::move(json)};
  frame_events_.emplace_back(newest_.sequence, std::move(array));
  if (frame_events_.size() > kRecentFrames) frame_events_.pop_front();
  changed_.notify_all();
}

void FrameFeed::show(const Frame& frame) {
  std::string json = to_json(frame);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& e : frame.events) {
    events_.push_back(event_json(frame, e));
    if (events_.size() > kEventHistory) events_.pop_front();
  }
  publish(std::move(json));
}

void FrameFeed::show_json(std::string json) {
  std::lock_guard<std::mutex> lock(mutex_);
  publish(std::move(json));
}

std::string FrameFeed::skipped_events(std::uint64_t after, std::uint64_t upto) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  for (const auto& [sequence, array] : frame_events_) {
    if (sequence <= after || sequence >= upto) continue;
    const std::string inner = elements(array);
    if (!inner.empty()) out += (out.empty() ? "" : ",") + inner;
  }
  return "[" + out + "]";
}

std::optional<FeedItem> FrameFeed::next(std::uint64_t after, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || newest_.sequence > after; });
  if (closed_ || newest_.sequence <= after) return std::nullopt;
  return newest_;
}

std::string FrameFeed::event_history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out = "[";
  for (std::size_t i = 0; i < events_.size(); ++i) out += (i ? "," : "") + events_[i];
  return out + "]";
}

std::uint64_t FrameFeed::shown() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return newest_.sequence;
}

void FrameFeed::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

bool FrameFeed::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

Replay Replay::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read it (expected a recording of `swarm run --record FILE`)");
  std::vector<std::pair<std::streamoff, std::size_t>> index;
  std::string line;
  int bad_line = 0;
  std::streamoff at = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::streamoff start = at;
    at += static_cast<std::streamoff>(line.size()) + 1;
    if (line.empty()) continue;
    if (bad_line)  // a bad line before the last: not a recording
      throw std::runtime_error(path + ":" + std::to_string(bad_line) +
                               ": not a view frame (expected one JSON frame a line, as `swarm run --record` writes)");
    const bool frame = line.front() == '{' && line.back() == '}' && line.find("\"t\":") != std::string::npos;
    if (frame) index.emplace_back(start, line.size());
    else bad_line = number;
  }
  // A bad last line after good frames is a run stopped while writing it.
  if (bad_line && index.empty())
    throw std::runtime_error(path + ":" + std::to_string(bad_line) +
                             ": not a view frame (expected one JSON frame a line, as `swarm run --record` writes)");
  if (index.empty()) throw std::runtime_error(path + ": holds no frames (expected a recording of `swarm run --record FILE`)");
  Replay replay({"{}"});
  replay.frames_.clear();
  replay.path_ = path;
  replay.index_ = std::move(index);
  replay.cut_off_line_ = bad_line;
  return replay;
}

Replay::Replay(std::vector<std::string> frames) : frames_(std::move(frames)) {
  if (frames_.empty()) throw std::invalid_argument("a replay needs at least one frame");
}

std::string Replay::current() const {
  if (path_.empty()) return frames_[cursor_];
  const auto [offset, length] = index_[cursor_];
  std::ifstream in(path_, std::ios::binary);
  std::string frame(length, '\0');
  if (!in.seekg(offset) || !in.read(frame.data(), static_cast<std::streamsize>(length)))
    throw std::runtime_error(path_ + ": cannot read frame " + std::to_string(cursor_) + " (was the file changed?)");
  return frame;
}

namespace {

double parse_number(const std::string& action, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value) || std::isspace(static_cast<unsigned char>(text[0])))
    throw std::invalid_argument(action + " '" + text + "': expected a number");
  return value;
}

}  // namespace

void Replay::control(const std::string& action, const std::string& argument) {
  if (action == "play") {
    if (cursor_ + 1 >= size()) cursor_ = 0;  // play again from the start
    playing_ = true;
  } else if (action == "pause") {
    playing_ = false;
  } else if (action == "step") {
    playing_ = false;
    if (cursor_ + 1 < size()) ++cursor_;
  } else if (action == "back") {
    playing_ = false;
    if (cursor_ > 0) --cursor_;
  } else if (action == "seek") {
    const double to = parse_number(action, argument);
    if (to < 0 || to >= static_cast<double>(size()) || to != static_cast<double>(static_cast<std::size_t>(to)))
      throw std::invalid_argument("seek " + argument + ": allowed: a frame from 0 to " + std::to_string(size() - 1));
    playing_ = false;
    cursor_ = static_cast<std::size_t>(to);
  } else if (action == "speed") {
    const double fps = parse_number(action, argument);
    if (!(fps >= 0.5 && fps <= 1000)) throw std::invalid_argument("speed " + argument + ": allowed: 0.5 to 1000 frames a second");
    speed_ = fps;
  } else {
    throw std::invalid_argument("'" + action + "': allowed: play, pause, step, back, seek, speed");
  }
}

bool Replay::advance() {
  if (!playing_) return false;
  if (cursor_ + 1 >= size()) {
    playing_ = false;
    return false;
  }
  ++cursor_;
  if (cursor_ + 1 == size()) playing_ = false;
  return true;
}

std::string Replay::state_json() const {
  char speed[32];
  std::snprintf(speed, sizeof speed, "%g", speed_);
  return std::string("{\"playing\":") + (playing_ ? "true" : "false") + ",\"cursor\":" + std::to_string(cursor_) +
         ",\"frames\":" + std::to_string(size()) + ",\"speed\":" + speed + "}";
}

}  // namespace swarm::view
