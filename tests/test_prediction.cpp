// The prediction step (belief.prediction motion, docs/model.md §3, "A belief
// that moves with the targets"): hand-worked kernels, the Bayesian prediction
// on a Bayesian map, validity of every predicted map for random maps and
// kernels, and the lazy scales.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "evidence/ageing.hpp"
#include "evidence/belief_map.hpp"
#include "evidence/prediction.hpp"
#include "evidence/propagation.hpp"
#include "ground_station/ground_station.hpp"

using swarm::evidence::AxisStep;
using swarm::evidence::BeliefMap;
using swarm::evidence::Mass;
using swarm::evidence::Prediction;

namespace {

BeliefMap ds_map(int side) { return BeliefMap(side * side); }

// The Markov prediction of one target's distribution by brute force: every
// cell's probability sent along each of its moves, a move off the grid not made.
std::vector<double> walk_by_moves(const std::vector<double>& p, int L, double v) {
  std::vector<double> out(p.size(), 0.0);
  const int dx[] = {0, 0, -1, 1}, dy[] = {-1, 1, 0, 0};
  for (int y = 0; y < L; ++y)
    for (int x = 0; x < L; ++x) {
      const double here = p[y * L + x];
      out[y * L + x] += (1 - v) * here;
      for (int d = 0; d < 4; ++d) {
        const int nx = x + dx[d], ny = y + dy[d];
        const bool on = nx >= 0 && nx < L && ny >= 0 && ny < L;
        out[on ? ny * L + nx : y * L + x] += v / 4 * here;
      }
    }
  return out;
}

}  // namespace

TEST_CASE("The walk's kernel by hand: a quarter of v to each neighbour, the edge's share stays", "[prediction]") {
  const Prediction walk(3, 0.4, {}, {});
  BeliefMap map = ds_map(3);
  map.set(4, {0.8, 0.1, 0.1});  // the centre
  map.set(0, {0.0, 1.0, 0.0});  // a corner known empty
  map.predict(walk);
  // Centre: 0.6 of its own; (0.8, 0.1) from itself and nothing from its ignorant neighbours.
  CHECK(map.at(4).t == Approx(0.6 * 0.8));
  CHECK(map.at(4).n == Approx(0.6 * 0.1));
  // (1, 0): 0.1 of the centre, 0.1 of the corner; its own share 0.6 + 0.1 (its north side is the edge).
  CHECK(map.at(1).t == Approx(0.1 * 0.8));
  CHECK(map.at(1).n == Approx(0.1 * 0.1 + 0.1 * 1.0));
  CHECK(map.at(1).u == Approx(1.0 - 0.08 - 0.11));
  // The corner keeps 1 − v + 2·v/4 = 0.8 of its own certainty, and gets nothing from ignorant neighbours.
  CHECK(map.at(0).n == Approx(0.8));
  CHECK(map.at(0).t == 0.0);
  CHECK(map.at(8).t == 0.0);  // the far corner: nothing reaches it in one step
  CHECK(map.at(8).u == 1.0);
}

TEST_CASE("A current by hand: the upstream edge empties, the downstream edge gathers", "[prediction]") {
  // East at 0.5 a step, no walk: along x a target moves +1 with probability 0.5.
  const Prediction east(3, 0.0, {0.5, 0.0}, {});
  BeliefMap map = ds_map(3);
  map.set(3, {1.0, 0.0, 0.0});  // (0, 1), a target for certain, at the upstream edge
  map.set(5, {0.0, 1.0, 0.0});  // (2, 1), certainly empty, at the downstream edge
  map.predict(east);
  // (0, 1): half stayed; nothing comes from beyond the grid: (0.5, 0.5, 0), Bayes' p = 0.5.
  CHECK(map.at(3).t == Approx(0.5));
  CHECK(map.at(3).n == Approx(0.5));
  // (1, 1): half of (0, 1)'s target came; it was ignorant itself: (0.5, 0, 0.5).
  CHECK(map.at(4).t == Approx(0.5));
  CHECK(map.at(4).u == Approx(0.5));
  // (2, 1): itself (stays, its step blocked: weight 1) and (1, 1) (0.5), normalised to 2/3 and 1/3.
  CHECK(map.at(5).n == Approx(2.0 / 3.0));
  CHECK(map.at(5).u == Approx(1.0 / 3.0));
  // Rows without evidence: ignorant where something may come, empty at the upstream edge.
  CHECK(map.at(0).n == Approx(0.5));
  CHECK(map.at(1).u == 1.0);
  // A drawn direction is taken as symmetric: nothing is lost or gathered at the edges.
  swarm::core::Scenario s;
  s.belief_prediction = swarm::core::BeliefPrediction::kMotion;
  s.target_motion.model = swarm::core::TargetMotion::kDrift;
  BeliefMap round = ds_map(s.grid_size);
  round.set(0, {0.0, 1.0, 0.0});
  round.predict(Prediction::of(s));
  double n = 0.0;
  for (int c = 0; c < round.cells(); ++c) n += round.at(c).n;
  CHECK(n == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("On a Bayesian map the prediction is the Bayesian prediction", "[prediction][bayes]") {
  const int L = 7;
  const double prior = 0.02, v = 0.3;
  BeliefMap map(L * L, {true, prior, false});
  swarm::core::Rng rng(5);
  std::vector<double> p(L * L);
  for (int c = 0; c < L * L; ++c) {
    p[c] = rng.uniform() < 0.2 ? rng.uniform() : prior;
    map.set(c, {p[c], 1 - p[c], 0});
  }
  map.decay(0.9);  // a scale other than 1: the prediction acts on the stored form
  for (auto& q : p) q = prior + 0.9 * (q - prior);
  map.predict(Prediction(L, v, {}, {}));
  const auto expected = walk_by_moves(p, L, v);
  for (int c = 0; c < L * L; ++c) CHECK(map.at(c).t == Approx(expected[c]).margin(1e-12));
  // With a current: upstream, what stays is all there is (p' = (1 − u)·p at x = 0).
  BeliefMap drift(L * L, {true, prior, false});
  for (int c = 0; c < L * L; ++c) drift.set(c, {p[c], 1 - p[c], 0});
  drift.predict(Prediction(L, 0.0, {0.25, 0.0}, {}));
  for (int y = 0; y < L; ++y) {
    CHECK(drift.at(y * L).t == Approx(0.75 * p[y * L]).margin(1e-12));
    CHECK(drift.at(y * L + 3).t == Approx(0.75 * p[y * L + 3] + 0.25 * p[y * L + 2]).margin(1e-12));
  }
}

TEST_CASE("Every predicted map is valid, for random maps and kernels", "[prediction][property]") {
  swarm::core::Rng rng(2026);
  for (int trial = 0; trial < 200; ++trial) {
    const int L = 1 + static_cast<int>(rng.below(12));
    const double walk = rng.uniform();
    const double xp = 0.5 * rng.uniform(), xm = 0.5 * rng.uniform(), yp = 0.5 * rng.uniform(), ym = 0.5 * rng.uniform();
    const Prediction kernel(L, walk, {xp, xm}, {yp, ym});
    BeliefMap map = ds_map(L);
    for (int c = 0; c < L * L; ++c) {
      const double a = rng.uniform(), b = rng.uniform() * (1 - a);
      map.set(c, rng.uniform() < 0.5 ? Mass{a, b, 1 - a - b} : Mass{b, a, 1 - a - b});
    }
    for (int step = 0; step < 5; ++step) {
      map.decay(0.995);
      map.predict(kernel);
    }
    for (int c = 0; c < L * L; ++c) {
      const Mass m = map.at(c);
      INFO("trial " << trial << ", L " << L << ", cell " << c);
      CHECK(m.t >= 0.0);
      CHECK(m.n >= 0.0);
      CHECK(m.u >= 0.0);
      CHECK(m.t + m.n + m.u == Approx(1.0).margin(1e-12));
    }
  }
}

TEST_CASE("Prediction is off by default, for static targets, and refused with the law of motion", "[prediction][scenario]") {
  swarm::core::Scenario s;
  CHECK_FALSE(Prediction::of(s).active());
  s.belief_prediction = swarm::core::BeliefPrediction::kMotion;
  CHECK_FALSE(Prediction::of(s).active());  // static targets: nothing moves
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  CHECK(Prediction::of(s).active());
  CHECK(swarm::core::parse_scenario("belief: {prediction: motion}\n", "t.yaml").belief_prediction ==
        swarm::core::BeliefPrediction::kMotion);
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {prediction: motion, ageing: motion}\n", "t.yaml"),
                    Catch::Contains("belief.prediction motion") && Catch::Contains("belief.ageing: decay"));
  CHECK_THROWS_WITH(swarm::core::parse_scenario("belief: {prediction: forward}\n", "t.yaml"),
                    Catch::Contains("none or motion"));
  BeliefMap weights(4, {false, 0.0, true});
  CHECK_THROWS_AS(weights.predict(Prediction(2, 0.5, {}, {})), std::logic_error);
}

TEST_CASE("aoi.rule propagate: a-step stencils by hand", "[propagation]") {
  swarm::evidence::Propagation walk(0.4, {}, {});
  const auto& one = walk.after(1);
  CHECK(one.at(0, 0) == Approx(0.6));
  CHECK(one.at(1, 0) == Approx(0.1));
  CHECK(one.at(0, -1) == Approx(0.1));
  CHECK(one.at(1, 1) == 0.0);
  const auto& two = walk.after(2);
  CHECK(two.at(0, 0) == Approx(0.6 * 0.6 + 4 * 0.1 * 0.1));
  CHECK(two.at(1, 0) == Approx(2 * 0.6 * 0.1));
  CHECK(two.at(2, 0) == Approx(0.01));
  CHECK(two.at(1, 1) == Approx(2 * 0.1 * 0.1));
  double sum = 0;
  for (double p : walk.after(7).p) sum += p;
  CHECK(sum == Approx(1.0).epsilon(1e-12));
  // A current east at 0.5, no walk: after two steps the target is 0, 1 or 2 cells east.
  swarm::evidence::Propagation east(0.0, {0.5, 0.0}, {});
  CHECK(east.after(2).at(0, 0) == Approx(0.25));
  CHECK(east.after(2).at(1, 0) == Approx(0.5));
  CHECK(east.after(2).at(2, 0) == Approx(0.25));
  CHECK(east.after(2).at(-1, 0) == 0.0);
}

TEST_CASE("aoi.rule propagate: a late hit spreads over where its target could be, a miss weakens", "[propagation]") {
  swarm::core::Scenario s;
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = 0.4;
  s.aoi_rule = swarm::core::FreshnessRule::kPropagate;
  swarm::gs::GroundStation ground(s);
  const int L = s.grid_size, c = 10 * L + 10;
  const Mass hit{8.0 / 9.0, 0.0, 1.0 / 9.0}, miss{0.0, 0.8, 0.2};
  ground.begin_step();
  ground.deliver({c, 4, hit}, 5);  // age 1
  // Its cell and four neighbours, in ascending offset order: north, west, itself, east, south.
  CHECK(ground.propagated_cells() == std::vector<int>{c - L, c - 1, c, c + 1, c + L});
  CHECK(ground.map().at(c).t == Approx(0.6 * 8.0 / 9.0));
  CHECK(ground.map().at(c + 1).t == Approx(0.1 * 8.0 / 9.0));
  CHECK(ground.map().at(c + 2).u == 1.0);
  CHECK(ground.synced() == 1);
  // A miss two steps old: discounted by the chance of being there again, 0.40.
  const int d = 30 * L + 30;
  ground.deliver({d, 3, miss}, 5);
  CHECK(ground.propagated_cells() == std::vector<int>{d});
  CHECK(ground.map().at(d).n == Approx(0.40 * 0.8));
  // On time, a record is fused as read, wherever it is.
  ground.deliver({d + 5, 5, hit}, 5);
  CHECK(ground.map().at(d + 5).t == Approx(8.0 / 9.0));
  // At the grid's corner the offsets beyond it are dropped.
  ground.deliver({0, 4, hit}, 5);
  CHECK(ground.propagated_cells() == std::vector<int>{0, 1, L});
  // Static targets: nothing moves, a late record is fused undiscounted.
  swarm::core::Scenario still = s;
  still.target_motion.model = swarm::core::TargetMotion::kStatic;
  swarm::gs::GroundStation fixed(still);
  fixed.begin_step();
  fixed.deliver({c, 1, hit}, 9);
  CHECK(fixed.map().at(c).t == Approx(8.0 / 9.0));
  CHECK(fixed.propagated_cells() == std::vector<int>{c});
}
