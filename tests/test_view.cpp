// swarm view's frames, feed and replay (docs/view.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "view/feed.hpp"
#include "view/frame.hpp"

using namespace swarm::view;

TEST_CASE("base64 is RFC 4648's, padding included", "[view]") {
  CHECK(base64({}) == "");
  CHECK(base64({'M'}) == "TQ==");
  CHECK(base64({'M', 'a'}) == "TWE=");
  CHECK(base64({'M', 'a', 'n'}) == "TWFu");
  CHECK(base64({0xff, 0x00, 0x80, 0x7f}) == "/wCAfw==");
}

TEST_CASE("a mass becomes round(255 m), clamped to a byte", "[view]") {
  CHECK(quantise(0.0) == 0);
  CHECK(quantise(1.0) == 255);
  CHECK(quantise(0.5) == 128);  // 127.5 rounds away from zero
  CHECK(quantise(0.1) == 26);   // 25.5
  CHECK(quantise(-0.2) == 0);
  CHECK(quantise(1.7) == 255);
}

namespace {
Frame two_by_two() {
  Frame f;
  f.episode = 1;
  f.seed = 8;
  f.t = 3;
  f.horizon = 10;
  f.grid = 2;
  f.reward = 249.5;
  f.episode_return = 247.25;
  f.verified = 1;
  f.mission = 1;
  f.done = true;
  f.success = true;
  f.synced = 4;
  f.blocked_cells = {3};
  f.uav_cells = {0, 3};
  f.uav_state = {0, 1};
  f.freshness = {0, 2};
  f.buffered = {0, 5};
  f.in_flight = {7, 0};
  f.burst_bad = {0, 1};
  f.target_cells = {1};
  f.target_verified = {1};
  f.m_t = {0, 255, 0, 0};
  f.m_u = {255, 0, 255, 128};
  f.events = {"step 3: claim at (1, 0): target \"verified\""};
  return f;
}
}  // namespace

TEST_CASE("a frame's JSON holds every field, the maps as base64", "[view]") {
  CHECK(to_json(two_by_two()) ==
        "{\"episode\":1,\"seed\":\"8\",\"t\":3,\"horizon\":10,\"grid\":2,\"mode\":\"lockstep\",\"belief\":\"ds\","
        "\"reward\":249.5,\"return\":247.25,\"verified\":1,\"mission\":1,\"false_claims\":0,\"done\":true,"
        "\"success\":true,\"synced\":4,\"deadline_misses\":0,\"blocked\":[3],"
        "\"uavs\":[{\"cell\":0,\"state\":\"linked\",\"freshness\":0,\"buffered\":0,\"in_flight\":7,"
        "\"channel\":\"good\"},{\"cell\":3,\"state\":\"blocked\",\"freshness\":2,\"buffered\":5,\"in_flight\":0,"
        "\"channel\":\"bad\"}],"
        "\"targets\":[{\"cell\":1,\"verified\":true}],\"m_t\":\"AP8AAA==\",\"m_u\":\"/wD/gA==\","
        "\"events\":[{\"episode\":1,\"t\":3,\"text\":\"step 3: claim at (1, 0): target \\\"verified\\\"\"}]}");
}

TEST_CASE("the feed hands out only newer frames and keeps the last 300 events", "[view]") {
  FrameFeed feed;
  CHECK_FALSE(feed.next(0, std::chrono::milliseconds(0)));
  Frame f = two_by_two();
  for (int i = 0; i < 301; ++i) {
    f.events = {"event " + std::to_string(i)};
    feed.show(f);
  }
  CHECK(feed.shown() == 301);
  const auto item = feed.next(300, std::chrono::milliseconds(0));
  REQUIRE(item);
  CHECK(item->sequence == 301);
  CHECK_FALSE(feed.next(301, std::chrono::milliseconds(0)));
  const std::string history = feed.event_history();
  CHECK(history.find("\"event 0\"") == std::string::npos);  // the oldest fell out
  CHECK(history.find("\"event 1\"") != std::string::npos);
  CHECK(history.rfind("\"event 300\"}]") == history.size() - 13);
  feed.close();
  CHECK_FALSE(feed.next(0, std::chrono::milliseconds(1000)));  // closed: no waiting
}

TEST_CASE("the events of frames a page skipped reach it with the next one", "[view]") {
  FrameFeed feed;
  Frame f = two_by_two();
  for (int t = 1; t <= 4; ++t) {
    f.t = t;
    f.events = {"event at " + std::to_string(t)};
    feed.show(f);
  }
  // A page that saw frame 1 and is handed frame 4 missed frames 2 and 3.
  CHECK(feed.skipped_events(1, 4) ==
        "[{\"episode\":1,\"t\":2,\"text\":\"event at 2\"},{\"episode\":1,\"t\":3,\"text\":\"event at 3\"}]");
  CHECK(feed.skipped_events(3, 4) == "[]");
  feed.show_json("{\"t\":9,\"events\":[{\"episode\":0,\"t\":9,\"text\":\"replayed\"}]}");
  feed.show_json("{\"t\":10,\"events\":[]}");
  CHECK(feed.skipped_events(4, 6) == "[{\"episode\":0,\"t\":9,\"text\":\"replayed\"}]");
}

TEST_CASE("a frame's JSON writes a reward that is not finite as null", "[view]") {
  Frame f = two_by_two();
  f.reward = std::nan("");
  CHECK(to_json(f).find("\"reward\":null,") != std::string::npos);
}

TEST_CASE("a replay plays, pauses at the end, steps, goes back and seeks", "[view]") {
  Replay replay({"{\"t\":1}", "{\"t\":2}", "{\"t\":3}"});
  CHECK(replay.cursor() == 0);
  CHECK_FALSE(replay.advance());  // paused
  replay.control("play");
  CHECK(replay.advance());
  CHECK(replay.current() == "{\"t\":2}");
  CHECK(replay.advance());
  CHECK_FALSE(replay.playing());  // the last frame pauses it
  CHECK_FALSE(replay.advance());
  replay.control("play");  // from the end: again from the start
  CHECK(replay.cursor() == 0);
  replay.control("step");
  CHECK_FALSE(replay.playing());
  CHECK(replay.cursor() == 1);
  replay.control("back");
  replay.control("back");  // stays at the first
  CHECK(replay.cursor() == 0);
  replay.control("seek", "2");
  CHECK(replay.cursor() == 2);
  replay.control("step");  // stays at the last
  CHECK(replay.cursor() == 2);
  replay.control("speed", "120");
  CHECK(replay.speed() == 120);
  CHECK(replay.state_json() == "{\"playing\":false,\"cursor\":2,\"frames\":3,\"speed\":120}");
}

TEST_CASE("a replay refuses bad controls, saying what is allowed", "[view]") {
  Replay replay({"{\"t\":1}", "{\"t\":2}"});
  CHECK_THROWS_WITH(replay.control("rewind"), "'rewind': allowed: play, pause, step, back, seek, speed");
  CHECK_THROWS_WITH(replay.control("seek", "2"), "seek 2: allowed: a frame from 0 to 1");
  CHECK_THROWS_WITH(replay.control("seek", "1.5"), "seek 1.5: allowed: a frame from 0 to 1");
  CHECK_THROWS_WITH(replay.control("seek", "x"), "seek 'x': expected a number");
  CHECK_THROWS_WITH(replay.control("seek", "nan"), "seek 'nan': expected a number");
  CHECK_THROWS_WITH(replay.control("seek", " 1"), "seek ' 1': expected a number");
  CHECK_THROWS_WITH(replay.control("speed", "0"), "speed 0: allowed: 0.5 to 1000 frames a second");
  CHECK(replay.cursor() == 0);
}

TEST_CASE("a recording that is missing, empty or not frames is refused, naming the line", "[view]") {
  const std::string path = "test_view_recording.jsonl";
  CHECK_THROWS_WITH(Replay::load("no/such/recording.jsonl"),
                    "no/such/recording.jsonl: cannot read it (expected a recording of `swarm run --record FILE`)");
  std::ofstream(path) << "\n";
  CHECK_THROWS_WITH(Replay::load(path), path + ": holds no frames (expected a recording of `swarm run --record FILE`)");
  std::ofstream(path) << "{\"t\":1}\nepisodes: 3\n{\"t\":2}\n";
  CHECK_THROWS_WITH(Replay::load(path),
                    path + ":2: not a view frame (expected one JSON frame a line, as `swarm run --record` writes)");
  std::ofstream(path) << "episodes: 3\n";
  CHECK_THROWS_WITH(Replay::load(path),
                    path + ":1: not a view frame (expected one JSON frame a line, as `swarm run --record` writes)");
  std::ofstream(path) << "{\"t\":1}\n{\"t\":2}\n";
  CHECK(Replay::load(path).size() == 2);
  CHECK(Replay::load(path).cut_off_line() == 0);
  std::ofstream(path) << "{\"t\":1}\n{\"t\":2}\n{\"t\":3,\"m_t\":\"AAB";  // a run stopped while writing
  const Replay cut = Replay::load(path);
  CHECK(cut.size() == 2);
  CHECK(cut.cut_off_line() == 3);
  std::remove(path.c_str());
}

TEST_CASE("a loaded recording reads each frame from the file when it is shown", "[view]") {
  const std::string path = "test_view_streamed.jsonl";
  std::ofstream(path) << "{\"t\":1,\"a\":\"x\"}\n\n{\"t\":2}\n{\"t\":3,\"b\":[1,2]}\n";  // a blank line is skipped
  Replay replay = Replay::load(path);
  REQUIRE(replay.size() == 3);
  CHECK(replay.current() == "{\"t\":1,\"a\":\"x\"}");
  replay.control("seek", "2");
  CHECK(replay.current() == "{\"t\":3,\"b\":[1,2]}");
  replay.control("back");
  CHECK(replay.current() == "{\"t\":2}");
  std::remove(path.c_str());
  CHECK_THROWS_WITH(replay.current(), path + ": cannot read frame 1 (was the file changed?)");
}
