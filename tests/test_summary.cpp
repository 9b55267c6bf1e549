#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cli/args.hpp"
#include "cli/summary.hpp"

namespace {
swarm::cli::Statistic summarise(const std::vector<double>& values) {
  swarm::cli::RunningStatistic running;
  for (double v : values) running.add(v);
  return running.value();
}
}  // namespace

TEST_CASE("Summary statistics use the sample standard deviation", "[cli]") {
  const auto s = summarise({1.0, 2.0, 3.0, 6.0});
  CHECK(s.mean == 3.0);
  CHECK(s.std == Approx(std::sqrt(14.0 / 3.0)));
  CHECK(s.min == 1.0);
  CHECK(s.max == 6.0);
  CHECK(summarise({4.0}).std == 0.0);
}

TEST_CASE("The running statistic keeps its spread on values far from zero", "[cli]") {
  // A naive sum of squares loses every digit of the spread here; Welford's
  // update keeps it.
  const auto s = summarise({1e9 + 1, 1e9 + 2, 1e9 + 3, 1e9 + 6});
  CHECK(s.mean == 1e9 + 3);
  CHECK(s.std == Approx(std::sqrt(14.0 / 3.0)).epsilon(1e-9));
  CHECK(s.min == 1e9 + 1);
  CHECK(s.max == 1e9 + 6);
  CHECK(summarise({}).mean == 0.0);
}

TEST_CASE("An episode summary tabulates and digests the episodes it was given, in order", "[cli]") {
  swarm::policies::EpisodeResult a, b;
  a.digest = 0x1111;
  a.metrics.length = 100;
  a.metrics.success = true;
  a.metrics.episode_return = 10.5;
  b.digest = 0x2222;
  b.metrics.length = 300;
  b.metrics.episode_return = -4.5;
  swarm::cli::EpisodeSummary one;
  one.add(a);
  CHECK(one.digest() == "0000000000001111");  // one episode: its own digest
  CHECK_THAT(one.digest_line(), Catch::Contains("(trajectory and final belief map)"));

  swarm::cli::EpisodeSummary both;
  both.add(a);
  both.add(b);
  CHECK(both.episodes() == 2);
  swarm::core::Digest expected;
  expected.add(std::uint64_t{0x1111});
  expected.add(std::uint64_t{0x2222});
  CHECK(both.digest() == swarm::core::to_hex(expected.value()));
  swarm::cli::EpisodeSummary reversed;
  reversed.add(b);
  reversed.add(a);
  CHECK(reversed.digest() != both.digest());

  const std::string table = both.table();
  // length: mean 200, sample std sqrt(20000) = 141.42, min 100, max 300.
  CHECK_THAT(table, Catch::Contains("length                       200.00       141.42       100.00       300.00\n"));
  CHECK_THAT(table, Catch::Contains("success rate                  0.500        0.707        0.000        1.000\n"));
  CHECK_THAT(table, Catch::Contains("return                         3.00        10.61        -4.50        10.50\n"));
}

TEST_CASE("Episode JSON lines carry the required fields", "[cli]") {
  swarm::policies::EpisodeResult r;
  r.seed = 12;
  r.digest = 0xabcdef;
  r.metrics.episode_return = -2.5;
  r.metrics.success = true;
  r.metrics.verified = 12;
  r.metrics.length = 140;
  r.metrics.false_claims = 3;
  const std::string line = swarm::cli::episode_json(r);
  CHECK_THAT(line, Catch::Contains("\"seed\":12,\"return\":-2.5,\"success\":true,\"verified\":12,\"length\":140,"
                                   "\"false_claims\":3"));
  CHECK_THAT(line, Catch::Contains("\"digest\":\"0000000000abcdef\""));
}

TEST_CASE("Each JSON line carries the scenario, the overrides and the policy", "[cli]") {
  const std::string path = (std::filesystem::temp_directory_path() / "swarm_json_lines_test.jsonl").string();
  {
    swarm::cli::JsonLines json(path, {"scenarios/a \"b\".yaml", {"grid.size=20", "seed=3"}, "torch:x.pt"});
    CHECK_FALSE(json.to_stdout());
    swarm::policies::EpisodeResult r;
    r.seed = 7;
    json.write(r, "\"mode\":\"lockstep\"");
    json.write(r);
  }
  std::ifstream in(path);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  CHECK(first.rfind("{\"scenario\":\"scenarios/a \\\"b\\\".yaml\",\"overrides\":[\"grid.size=20\",\"seed=3\"],"
                    "\"policy\":\"torch:x.pt\",\"seed\":7,", 0) == 0);
  CHECK_THAT(first, Catch::EndsWith(",\"mode\":\"lockstep\"}"));
  CHECK_THAT(second, Catch::EndsWith("\"digest\":\"0000000000000000\",\"claims\":[]}"));
  std::filesystem::remove(path);
}

TEST_CASE("Counts agree with their nouns", "[cli]") {
  CHECK(swarm::cli::counted(1, "episode") == "1 episode");
  CHECK(swarm::cli::counted(0, "episode") == "0 episodes");
  CHECK(swarm::cli::counted(3, "agent process", "agent processes") == "3 agent processes");
  CHECK(swarm::cli::counted(1, "agent process", "agent processes") == "1 agent process");
}

TEST_CASE("Command-line options are checked", "[cli][errors]") {
  using swarm::cli::UsageError;
  CHECK(swarm::cli::to_unsigned("--episodes", "12", 1, 100) == 12);
  CHECK_THROWS_WITH(swarm::cli::to_unsigned("--episodes", "0", 1, 100), Catch::Contains("expected an integer in [1, 100]"));
  CHECK_THROWS_AS(swarm::cli::to_unsigned("--episodes", "-3", 1, 100), UsageError);
  CHECK(swarm::cli::to_int_list("--render-steps", "10,100,200", 0, 300) == std::vector<int>{10, 100, 200});
  CHECK_THROWS_WITH(swarm::cli::to_int_list("--render-steps", "10,x", 0, 300), Catch::Contains("'x'"));
  std::string value;
  bool flag = false;
  swarm::cli::ArgParser parser("t", "test");
  parser.option("--a", "A", "a", &value);
  parser.flag("--quiet", "q", &flag);
  CHECK_THROWS_WITH(parser.parse({"--b"}), Catch::Contains("unknown option '--b'"));
  CHECK_THROWS_WITH(parser.parse({"--a"}), Catch::Contains("needs a value"));
  CHECK(parser.parse({"--a=5", "--quiet"}));
  CHECK(value == "5");
  CHECK(flag);
}
