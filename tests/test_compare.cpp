// Confidence intervals and `swarm compare`'s paired comparison, on values
// worked by hand (t quantiles from the exact t distribution).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "cli/compare.hpp"
#include "cli/summary.hpp"
#include "core/stats.hpp"

using swarm::core::Interval;

TEST_CASE("Student's t quantiles match the tables", "[stats]") {
  CHECK(swarm::core::student_t95(1) == Approx(12.7062047362).epsilon(1e-10));
  CHECK(swarm::core::student_t95(2) == Approx(4.3026527297).epsilon(1e-10));
  CHECK(swarm::core::student_t95(3) == Approx(3.1824463053).epsilon(1e-10));
  CHECK(swarm::core::student_t95(10) == Approx(2.2281388520).epsilon(1e-10));
  CHECK(swarm::core::student_t95(30) == Approx(2.0422724563).epsilon(1e-10));
  CHECK(swarm::core::student_t95(199) == Approx(1.9719565442).epsilon(1e-10));
  CHECK(swarm::core::student_t95(1000) == Approx(1.9623390808).epsilon(1e-10));
  // Past 1000 the expansion takes over: continuous at the seam, and tends to z.
  CHECK(swarm::core::student_t95(1001) == Approx(1.9623367053).epsilon(1e-9));
  CHECK(swarm::core::student_t95(1000000) == Approx(1.9599663568).epsilon(1e-9));
  CHECK_THROWS_AS(swarm::core::student_t95(0), std::invalid_argument);
}

TEST_CASE("A mean's interval is mean ± t·s/√n", "[stats]") {
  // {1, 2, 3, 6}: mean 3, s = √(14/3), t(3) = 3.1824463: half-width 3.4374349.
  const Interval i = swarm::core::mean_interval({1.0, 2.0, 3.0, 6.0});
  CHECK(i.mean == 3.0);
  CHECK(i.low == Approx(3.0 - 3.4374348819).epsilon(1e-9));
  CHECK(i.high == Approx(3.0 + 3.4374348819).epsilon(1e-9));
  CHECK(i.n == 4);
  const Interval one = swarm::core::mean_interval({7.5});
  CHECK((one.low == 7.5 && one.high == 7.5));
  const Interval same = swarm::core::mean_interval({2.0, 2.0, 2.0});
  CHECK((same.low == 2.0 && same.high == 2.0));
  CHECK_THROWS_AS(swarm::core::mean_interval({}), std::invalid_argument);
}

TEST_CASE("Wilson's interval of a success rate", "[stats]") {
  const Interval i = swarm::core::wilson_interval(197, 200);
  CHECK(i.mean == Approx(0.985));
  CHECK(i.low == Approx(0.9568342712).epsilon(1e-9));
  CHECK(i.high == Approx(0.9948857622).epsilon(1e-9));
  // At 0 and n successes it is not degenerate, and stays inside [0, 1].
  const Interval none = swarm::core::wilson_interval(0, 10);
  CHECK(none.low == 0.0);
  CHECK(none.high == Approx(0.2775327999).epsilon(1e-9));
  const Interval all = swarm::core::wilson_interval(10, 10);
  CHECK(all.low == Approx(0.7224672001).epsilon(1e-9));
  CHECK(all.high <= 1.0);
  CHECK(all.high == Approx(1.0));
  CHECK_THROWS_AS(swarm::core::wilson_interval(3, 2), std::invalid_argument);
  CHECK_THROWS_AS(swarm::core::wilson_interval(0, 0), std::invalid_argument);
}

TEST_CASE("A paired difference is the interval of the seed-by-seed differences", "[stats]") {
  // Differences {2, −1, 5}: mean 2, s = 3, t(2) = 4.3026527: half-width 7.4524131.
  const Interval d = swarm::core::paired_difference({10, 20, 30}, {12, 19, 35});
  CHECK(d.mean == Approx(2.0));
  CHECK(d.low == Approx(2.0 - 7.4524131353).epsilon(1e-9));
  CHECK(d.high == Approx(2.0 + 7.4524131353).epsilon(1e-9));
  // Pairing removes what the seeds share: a constant shift has a zero-width interval.
  const Interval shift = swarm::core::paired_difference({100, 250, 175}, {90, 240, 165});
  CHECK((shift.mean == -10.0 && shift.low == -10.0 && shift.high == -10.0));
  CHECK_THROWS_AS(swarm::core::paired_difference({1, 2}, {1}), std::invalid_argument);
}

namespace {

swarm::policies::EpisodeResult episode(std::uint64_t seed, double ret, bool success, int verified, int length) {
  swarm::policies::EpisodeResult r;
  r.seed = seed;
  r.metrics.episode_return = ret;
  r.metrics.success = success;
  r.metrics.verified = verified;
  r.metrics.length = length;
  r.metrics.false_claims = length / 10;
  return r;
}

std::vector<swarm::cli::PolicyEpisodes> two_policies() {
  return {{"greedy", "the baseline",
           {episode(5, 10, true, 12, 100), episode(6, 20, false, 9, 300), episode(7, 30, true, 12, 200),
            episode(8, 40, true, 12, 150)}},
          {"torch:x.pt", "a \"quoted\" file",
           {episode(5, 12, true, 12, 90), episode(6, 19, true, 12, 250), episode(7, 35, false, 11, 300),
            episode(8, 42, true, 12, 140)}}};
}

}  // namespace

TEST_CASE("swarm compare: intervals per policy and paired differences against the first", "[cli][compare]") {
  const auto policies = two_policies();
  const auto results = swarm::cli::compare(policies);
  REQUIRE(results.size() == 2);
  const auto& metrics = swarm::cli::compare_metrics();
  REQUIRE(metrics.size() == 9);
  CHECK(std::string(metrics[0].key) == "return");
  CHECK(std::string(metrics[1].key) == "success");
  CHECK(std::string(metrics[5].key) == "task_return");
  // Task return 200·found − length: {2300, 1500, 2200, 2250} for the first, mean 2062.5.
  CHECK(results[0][5].value.mean == Approx(2062.5));
  // The second: {2310, 2150, 1900, 2260}; differences {10, 650, −300, 10}, mean 92.5.
  CHECK(results[1][5].difference.mean == Approx(92.5));
  // Return of the first: {10, 20, 30, 40}, mean 25, s = √(500/3), t(3): half 20.5427.
  CHECK(results[0][0].value.mean == 25.0);
  CHECK(results[0][0].value.high - 25.0 == Approx(3.1824463053 * std::sqrt(500.0 / 3.0) / 2.0));
  CHECK(!results[0][0].has_difference);
  // Return differences {2, −1, 5, 2}: mean 2.
  CHECK(results[1][0].has_difference);
  CHECK(results[1][0].difference.mean == Approx(2.0));
  // Success 3 of 4 for both (Wilson), differences {0, +1, −1, 0}: mean 0.
  CHECK(results[0][1].value.mean == 0.75);
  CHECK(results[0][1].value.low == Approx(0.3006418426).epsilon(1e-9));
  CHECK(results[1][1].difference.mean == 0.0);
  // Length differences {−10, −50, +100, −10}: mean 7.5.
  CHECK(results[1][3].difference.mean == Approx(7.5));
  CHECK(results[1][3].value.mean == Approx(195.0));
}

TEST_CASE("swarm compare: precision and the first false claim over the episodes that have them",
          "[cli][compare][claims]") {
  auto policies = two_policies();
  const auto& metrics = swarm::cli::compare_metrics();
  REQUIRE(std::string(metrics[7].key) == "precision");
  REQUIRE(std::string(metrics[8].key) == "first_false_claim");
  // First policy: found {12, 9, 12, 12}, false {10, 30, 20, 15} (length / 10).
  // The second's third episode claims nothing: its precision is left out, and
  // so is that seed from the paired difference.
  auto& silent = policies[1].episodes[2].metrics;
  silent.verified = 0;
  silent.false_claims = 0;
  for (auto& p : policies)
    for (std::size_t e = 0; e < p.episodes.size(); ++e) p.episodes[e].metrics.first_false_claim = e == 1 ? 0 : int(e) + 3;
  const auto results = swarm::cli::compare(policies);
  const double a[] = {12.0 / 22, 9.0 / 39, 12.0 / 32, 12.0 / 27};
  CHECK(results[0][7].value.n == 4);
  CHECK(results[0][7].value.mean == Approx((a[0] + a[1] + a[2] + a[3]) / 4));
  // Second: found {12, 12, -, 12}, false {9, 25, -, 14}.
  const double b[] = {12.0 / 21, 12.0 / 37, 12.0 / 26};
  CHECK(results[1][7].value.n == 3);
  CHECK(results[1][7].value.mean == Approx((b[0] + b[1] + b[2]) / 3));
  CHECK(results[1][7].difference.n == 3);
  CHECK(results[1][7].difference.mean == Approx((b[0] - a[0] + b[1] - a[1] + b[2] - a[3]) / 3));
  // The first false claim: steps {3, -, 5, 6} (episode 1 has none).
  CHECK(results[0][8].value.n == 3);
  CHECK(results[0][8].value.mean == Approx(14.0 / 3));
  // No episode with the figure: no interval, written as null.
  for (auto& p : policies)
    for (auto& e : p.episodes) e.metrics.first_false_claim = 0;
  const auto none = swarm::cli::compare(policies);
  CHECK(none[0][8].value.n == 0);
  CHECK(std::isnan(none[0][8].value.mean));
  const auto json = swarm::cli::comparison_json({"s.yaml", {}, 5, 4}, policies, none);
  CHECK_THAT(json, Catch::Contains("\"first_false_claim\":null"));
}

TEST_CASE("swarm compare refuses episodes that are not paired", "[cli][compare][errors]") {
  auto policies = two_policies();
  policies[1].episodes[2].seed = 99;
  CHECK_THROWS_WITH(swarm::cli::compare(policies), Catch::Contains("played seed 99 where 'greedy' played 7"));
  policies = two_policies();
  policies[1].episodes.pop_back();
  CHECK_THROWS_WITH(swarm::cli::compare(policies), Catch::Contains("has 3 episodes"));
  CHECK_THROWS_AS(swarm::cli::compare({}), std::invalid_argument);
}

TEST_CASE("swarm compare writes its setting and every policy into JSON and CSV", "[cli][compare]") {
  auto policies = two_policies();
  policies[1].overrides = {"features=vanilla", "belief.model=ds"};
  const auto results = swarm::cli::compare(policies);
  const swarm::cli::ComparisonSetting setting{"scenarios/default.yaml", {"zones.count=3", "sensor.radius=5"}, 5, 4};
  const std::string json = swarm::cli::comparison_json(setting, policies, results);
  CHECK_THAT(json, Catch::StartsWith("{\"scenario\":\"scenarios/default.yaml\",\"overrides\":[\"zones.count=3\","
                                     "\"sensor.radius=5\"],\"first_seed\":5,\"episodes\":4,"));
  CHECK_THAT(json, Catch::Contains("\"description\":\"a \\\"quoted\\\" file\""));
  CHECK_THAT(json, Catch::Contains("\"difference\":null"));
  CHECK_THAT(json, Catch::Contains("\"return\":{\"mean\":25,"));
  CHECK_THAT(json, Catch::Contains("{\"seed\":8,\"return\":42,"));
  const std::string csv = swarm::cli::comparison_csv(setting, policies, results);
  CHECK_THAT(csv, Catch::StartsWith("label,policy,metric,n,mean,low,high,difference,difference_low,difference_high,"
                                    "scenario,overrides,seeds,policy_overrides\n"));
  CHECK_THAT(csv, Catch::Contains("\nA,greedy,return,4,25,"));
  CHECK_THAT(csv, Catch::Contains(",,,scenarios/default.yaml,zones.count=3;sensor.radius=5,5..8,\n"));
  CHECK_THAT(csv, Catch::Contains(",5..8,features=vanilla;belief.model=ds\n"));
  CHECK_THAT(json, Catch::Contains("\"spec\":\"torch:x.pt\",\"overrides\":[\"features=vanilla\",\"belief.model=ds\"]"));
  CHECK_THAT(csv, Catch::Contains("\nB,torch:x.pt,length,4,195,"));
  const std::string table = swarm::cli::comparison_table(setting, policies, results);
  CHECK_THAT(table, Catch::Contains("seeds 5..8"));
  CHECK_THAT(table, Catch::Contains("B  torch:x.pt  with features=vanilla belief.model=ds"));
  CHECK(swarm::cli::json_string("a\\b\n") == "\"a\\\\b\\u000a\"");
}

TEST_CASE("swarm compare's step curves: what the episodes had reached by each step budget", "[cli][compare]") {
  // Two episodes, horizon 3: one succeeds at t = 2 (and keeps its values), one
  // fails; targets found by t: {1, 1}, {2, 1}, {2, 2}.
  using swarm::cli::StepPoint;
  const std::vector<swarm::cli::PolicyEpisodes> policies{{"greedy", "", {}}};
  const std::vector<std::vector<std::vector<StepPoint>>> curves{
      {{{0, 0, false}, {10, 1, false}, {20, 2, true}, {20, 2, true}},
       {{0, 0, false}, {4, 1, false}, {6, 1, false}, {8, 2, false}}}};
  const std::string csv = swarm::cli::step_curves_csv(policies, curves, 3);
  CHECK_THAT(csv, Catch::StartsWith("label,policy,t,n,return,return_low,return_high,success,success_low,"
                                    "success_high,verified,verified_low,verified_high\n"));
  CHECK_THAT(csv, Catch::Contains("\nA,greedy,1,2,7,"));     // returns {10, 4}
  CHECK_THAT(csv, Catch::Contains("\nA,greedy,2,2,13,"));    // {20, 6}
  CHECK_THAT(csv, Catch::Contains(",0.5,"));                 // success 1 of 2 from t = 2
  CHECK_THAT(csv, Catch::Contains("\nA,greedy,3,2,14,"));    // {20, 8}
  const auto rows = std::count(csv.begin(), csv.end(), '\n');
  CHECK(rows == 4);  // the header and t = 1, 2, 3
  CHECK_THROWS_WITH(swarm::cli::step_curves_csv(policies, curves, 4), Catch::Contains("not horizon + 1"));
}
