#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#include <chrono>
#include <string>

namespace swarm::cli {

class ProgressBar {
 public:
  // `initial` is what was done before this bar started (a resumed run), left
  // out of the rate.
  ProgressBar(std::string unit, long long total, bool enabled, long long initial = 0);
  bool enabled() const { return enabled_; }
  ~ProgressBar();
  void update(long long done, const std::string& note = "");
  void finish();

 private:
  void draw(long long done, const std::string& note);

  std::string unit_;
  long long total_;
  long long initial_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace swarm::cli
