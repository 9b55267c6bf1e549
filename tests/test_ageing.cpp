// The ageing law of docs/model.md §3 on hand-worked cases: weights of evidence
// against Dempster's rule, ageing commuting with fusion (a record fused late
// equals one fused on time and aged), the turnover each motion model implies,
// and the paper's constant decay, which does not commute.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "evidence/ageing.hpp"
#include "ground_station/ground_station.hpp"
#include "sim/target_motion.hpp"

using swarm::evidence::AgeingLaw;
using swarm::evidence::Mass;
using swarm::evidence::Weights;

namespace {

void check_mass(const Mass& m, double t, double n, double u, double margin = 1e-12) {
  CHECK(m.t == Approx(t).margin(margin));
  CHECK(m.n == Approx(n).margin(margin));
  CHECK(m.u == Approx(u).margin(margin));
}

const Mass kHit{8.0 / 9, 0, 1.0 / 9};   // a hit with the defaults, any distance
const Mass kMiss{0, 8.0 / 9, 1.0 / 9};  // a miss at d = 0

}  // namespace

TEST_CASE("Weights of evidence: a reading's weight is its log-likelihood ratio, fusion adds them", "[ageing]") {
  const double ln9 = std::log(9.0);
  CHECK(swarm::evidence::weights_of(kHit).t == Approx(ln9));  // ln(p_h / p_f)
  CHECK(swarm::evidence::weights_of(kHit).n == 0.0);
  CHECK(swarm::evidence::weights_of(kMiss).n == Approx(ln9));  // ln((1 − p_f)/(1 − p_h))
  check_mass(swarm::evidence::mass_of({ln9, 0}), 8.0 / 9, 0, 1.0 / 9);
  // Two hits: (80/81, 0, 1/81) by Dempster's rule, weight 2 ln 9 = ln 81.
  check_mass(swarm::evidence::combine(kHit, kHit).mass, 80.0 / 81, 0, 1.0 / 81);
  check_mass(swarm::evidence::mass_of({2 * ln9, 0}), 80.0 / 81, 0, 1.0 / 81);
  // A hit and a miss: conflict k = 64/81, so (8/17, 8/17, 1/17) either way.
  check_mass(swarm::evidence::combine(kHit, kMiss).mass, 8.0 / 17, 8.0 / 17, 1.0 / 17);
  check_mass(swarm::evidence::mass_of(swarm::evidence::weights_of(kHit) + swarm::evidence::weights_of(kMiss)), 8.0 / 17, 8.0 / 17,
             1.0 / 17);
  // Ignorance is no weight; a dogmatic mass an infinite one, and back.
  CHECK(swarm::evidence::weights_of(swarm::evidence::kIgnorance).t == 0.0);
  CHECK(std::isinf(swarm::evidence::weights_of(swarm::evidence::kCleared).n));
  check_mass(swarm::evidence::mass_of(swarm::evidence::weights_of(swarm::evidence::kCleared)), 0, 1, 0);
  // Much evidence both ways (weights past where e^{−w} underflows): the masses
  // follow the difference, m_T = 1 / (1 + e^{w_N − w_T}) as m_U vanishes.
  check_mass(swarm::evidence::mass_of({801, 800}), 1 / (1 + std::exp(-1.0)), 1 / (1 + std::exp(1.0)), 0);
  check_mass(swarm::evidence::mass_of({800, 800}), 0.5, 0.5, 0);
  check_mass(swarm::evidence::mass_of({std::numeric_limits<double>::infinity(), 3}), 1, 0, 0);
  check_mass(swarm::evidence::mass_of({std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}), 0, 0, 1);
}

TEST_CASE("A record fused late, aged by its age, equals the record fused on time and aged since", "[ageing]") {
  // Random walk at v = 0.3, 15 targets on 50 × 50: a = 0.3, b = 0.006 · 0.3 = 0.0018.
  swarm::core::Scenario s;
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = 0.3;
  const auto law = AgeingLaw::of(swarm::evidence::turnover(s));
  CHECK(law.keep.t == Approx(0.7));
  CHECK(law.keep.n == Approx(0.9982));
  // The map holds one miss at τ = 10; a hit of τ = 10 arrives 5 steps late.
  const Weights map = swarm::evidence::weights_of(kMiss), hit = swarm::evidence::weights_of(kHit);
  const Weights on_time = law.aged(map + hit, 5);
  const Weights late = law.aged(map, 5) + law.aged(hit, 5);
  CHECK(late.t == Approx(on_time.t).epsilon(1e-15));
  CHECK(late.n == Approx(on_time.n).epsilon(1e-15));
  // By hand: w_T = ln 9 · 0.7⁵ = 0.369288, w_N = ln 9 · 0.9982⁵ = 2.177521, so
  // m = (0.048182, 0.843956, 0.107862): the hit has all but gone, the miss stands.
  CHECK(on_time.t == Approx(0.3692875347));
  CHECK(on_time.n == Approx(2.1775206182));
  check_mass(swarm::evidence::mass_of(late), 0.0481823461, 0.8439556295, 0.1078620244, 1e-9);
  // A survival of 0 leaves nothing, even of a dogmatic cell's infinite weight.
  const AgeingLaw gone{{0.0, 1.0}};
  CHECK(gone.aged(swarm::evidence::weights_of(swarm::evidence::Mass{1, 0, 0}), 1).t == 0.0);
  CHECK(gone.aged(hit, 0).t == hit.t);
}

TEST_CASE("The paper's constant decay and η do not commute with fusion", "[ageing]") {
  // The same record: fused on time, then 5 decays of 0.995; or the map decayed 5
  // times and the record discounted by ψ = e^{−0.05·5}. The two maps differ, which
  // is why fusing late cannot equal fusing on time under that rule.
  const Mass on_time = swarm::evidence::discount(swarm::evidence::combine(kMiss, kHit).mass, std::pow(0.995, 5));
  const Mass late = swarm::evidence::combine(swarm::evidence::discount(kMiss, std::pow(0.995, 5)),
                                       swarm::evidence::discount(kHit, std::exp(-0.25)))
                        .mass;
  check_mass(on_time, 0.4589405897, 0.4589405897, 0.0821188206, 1e-9);
  check_mass(late, 0.2304411607, 0.6671211542, 0.1024376851, 1e-9);
}

TEST_CASE("Each motion model's turnover: how often a target leaves a cell and one enters", "[ageing]") {
  swarm::core::Scenario s;  // 15 targets on 50 × 50: ρ = 0.006
  CHECK(swarm::evidence::turnover(s).leave == 0.0);
  CHECK(swarm::evidence::turnover(s).enter == 0.0);
  s.target_motion.speed = 0.3;
  for (const auto model : {swarm::core::TargetMotion::kRandomWalk, swarm::core::TargetMotion::kEvasive}) {
    s.target_motion.model = model;
    CHECK(swarm::evidence::turnover(s).leave == Approx(0.3));
    CHECK(swarm::evidence::turnover(s).enter == Approx(0.0018));
  }
  s.target_motion.model = swarm::core::TargetMotion::kDrift;
  s.target_motion.drift_speed = 0.1;
  s.target_motion.drift_direction = 0;  // east: the current moves a target in x only
  CHECK(swarm::evidence::turnover(s).leave == Approx(1 - 0.9 * 0.7));
  s.target_motion.drift_direction = -1;  // drawn: its mean over the circle
  CHECK(swarm::evidence::turnover(s).leave == Approx(1 - (1 - 0.4 / M_PI + 0.01 / M_PI) * 0.7));
}

TEST_CASE("The law's T rate against the walk: exact for one step, a lower bound after (returns)", "[ageing]") {
  // The probability that a walking target is still on its cell Δ steps later: 1 − v
  // after one step; after more, (1 − v)^Δ plus the chance it has come back.
  swarm::core::Scenario s;
  s.grid_size = 101;
  s.uav_count = 1;
  s.target_count = 1;
  s.mission = 1;
  s.zone_count = 0;
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = 0.3;
  const int episodes = 20000;
  int home_after_1 = 0, home_after_5 = 0;
  std::vector<swarm::sim::TargetMove> moves;
  for (int e = 0; e < episodes; ++e) {
    auto world = swarm::sim::make_world(s, {}, {{50, 50}}, {{0, 0}});
    swarm::sim::TargetMover mover(s);
    mover.reset(static_cast<std::uint64_t>(e));
    for (int t = 1; t <= 5; ++t) {
      mover.step(t, world, {{0, 0}}, moves);
      if (t == 1) home_after_1 += world.target_cells[0] == world.grid.flat({50, 50});
    }
    home_after_5 += world.target_cells[0] == world.grid.flat({50, 50});
  }
  // 4σ of a proportion near 0.7 over 20000 draws is 0.013.
  CHECK(home_after_1 / double(episodes) == Approx(0.7).margin(0.013));
  CHECK(home_after_5 / double(episodes) > std::pow(0.7, 5));
}

namespace {

swarm::core::Scenario walking(double speed = 0.3) {
  swarm::core::Scenario s;  // 15 targets on 50 × 50: ρ = 0.006
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = speed;
  s.belief_ageing = swarm::core::BeliefAgeing::kMotion;
  s.aoi_rule = swarm::core::FreshnessRule::kMotion;
  return s;
}

}  // namespace

TEST_CASE("Under belief.ageing motion a map ages weights: a hit keeps 0.7 a step, a miss 0.9982", "[ageing][belief_map]") {
  const auto s = walking();
  const auto model = swarm::evidence::claims_model(s);
  REQUIRE(model.weights);
  const auto step = swarm::evidence::map_ageing(s, model);
  CHECK(step.t == Approx(0.7));
  CHECK(step.n == Approx(0.9982));
  swarm::evidence::BeliefMap map(4, model);
  map.fuse(0, kHit);
  map.fuse(1, kMiss);
  check_mass(map.at(0), 8.0 / 9, 0, 1.0 / 9);
  for (int i = 0; i < 5; ++i) map.age(step);
  // w_T = ln 9 · 0.7⁵ = 0.369288: m = (1 − e^{−w_T}, 0, e^{−w_T}); the miss: ln 9 · 0.9982⁵.
  check_mass(map.at(0), 0.3087733698, 0, 0.6912266302, 1e-9);
  check_mass(map.at(1), 0, 0.8866778485, 0.1133221515, 1e-9);
  check_mass(map.at(2), 0, 0, 1);  // ignorance does not age
  // The planes the UAVs observe are those masses.
  std::vector<float> planes(12);
  map.write_planes(planes.data());
  CHECK(planes[0] == Approx(0.3087733698f));
  CHECK(planes[4 + 1] == Approx(0.8866778485f));
  CHECK(planes[8 + 0] == Approx(0.6912266302f));
  CHECK(planes[8 + 2] == 1.0f);
}

TEST_CASE("A map of weights fuses as Dempster's rule does on masses", "[ageing][belief_map][property]") {
  swarm::evidence::BeliefMap masses(20), weights(20, {false, 0.0, true});
  swarm::core::Rng rng(7);
  for (int i = 0; i < 400; ++i) {
    const int cell = static_cast<int>(rng.below(20));
    const double strength = 0.05 + 0.9 * rng.uniform();
    const Mass e = rng.uniform() < 0.5 ? Mass{strength, 0, 1 - strength} : Mass{0, strength, 1 - strength};
    masses.fuse(cell, e);
    weights.fuse(cell, e);
  }
  for (int cell = 0; cell < 20; ++cell) check_mass(weights.at(cell), masses.at(cell).t, masses.at(cell).n, masses.at(cell).u, 1e-9);
}

TEST_CASE("The ground station under the law: a record fused late equals it fused on time and aged", "[ageing][ground_station]") {
  const auto s = walking();
  const int cell = 1234;
  // On time: a miss and a hit of step 10 fused at 10, then 5 steps of ageing.
  swarm::gs::GroundStation on_time(s), late(s);
  on_time.reset();
  late.reset();
  on_time.begin_step();
  on_time.deliver({cell, 10, kMiss}, 10);
  on_time.deliver({cell, 10, kHit}, 10);
  late.begin_step();
  late.deliver({cell, 10, kMiss}, 10);
  for (int t = 10; t < 15; ++t) {
    on_time.age();
    late.age();
  }
  // Late: the hit was buffered on board and arrives at step 15, 5 steps old.
  late.begin_step();
  late.deliver({cell, 10, kHit}, 15);
  CHECK(late.synced() == 1);
  const Mass expected = on_time.map().at(cell);
  check_mass(late.map().at(cell), expected.t, expected.n, expected.u);
  check_mass(expected, 0.0481823461, 0.8439556295, 0.1078620244, 1e-9);  // as worked out above
  // The paper's decay and η (belief.ageing decay, aoi.rule exponential) give another map.
  auto paper = s;
  paper.belief_ageing = swarm::core::BeliefAgeing::kDecay;
  paper.aoi_rule = swarm::core::FreshnessRule::kExponential;
  swarm::gs::GroundStation decayed(paper);
  decayed.reset();
  decayed.begin_step();
  decayed.deliver({cell, 10, kMiss}, 10);
  for (int t = 10; t < 15; ++t) decayed.age();
  decayed.begin_step();
  decayed.deliver({cell, 10, kHit}, 15);
  check_mass(decayed.map().at(cell), 0.2304411607, 0.6671211542, 0.1024376851, 1e-9);
}

TEST_CASE("A claimed cell holds a finite certainty, which the law weakens", "[ageing][belief_map]") {
  const auto s = walking();
  swarm::evidence::BeliefMap map(1, swarm::evidence::claims_model(s));
  map.set(0, swarm::evidence::kCleared);
  CHECK(map.at(0).u == Approx(std::ldexp(1.0, -52)));  // 2^−52: the weight 52 ln 2
  CHECK(map.at(0).t == 0.0);
  const auto step = swarm::evidence::map_ageing(s, map.model());
  for (int i = 0; i < 385; ++i) map.age(step);  // N's half-life at b = 0.0018
  // w_N = 52 ln 2 · 0.9982³⁸⁵ = 18.0132: m_U = e^{−18.0132}.
  CHECK(map.at(0).u == Approx(1.5029851860e-08).epsilon(1e-6));
  // Under the paper's decay a claimed cell's m_U grows from 0 as 1 − 0.995^t.
  swarm::evidence::BeliefMap paper(1);
  paper.set(0, swarm::evidence::kCleared);
  paper.decay(0.995);
  CHECK(paper.at(0).u == Approx(0.005));
}

TEST_CASE("The ageing each scenario gives its maps", "[ageing]") {
  swarm::core::Scenario s;
  const auto ds = swarm::evidence::claims_model(s);
  CHECK_FALSE(ds.weights);
  CHECK(swarm::evidence::map_ageing(s, ds) == swarm::evidence::AgeStep{0.995, 0.995});  // the paper's decay
  s.belief_ageing = swarm::core::BeliefAgeing::kMotion;  // static targets: nothing ages
  CHECK(swarm::evidence::map_ageing(s, swarm::evidence::claims_model(s)) == swarm::evidence::AgeStep{1.0, 1.0});
  // MARL-DSC's Bayesian map moves p toward the prior by 1 − a − b = 1 − 0.3 − 0.0018.
  auto marl_dsc = walking();
  marl_dsc.observed_belief = swarm::core::ObservedBelief::kBayes;
  const auto bayes = swarm::evidence::observed_model(marl_dsc);
  REQUIRE(bayes.bayes);
  CHECK(swarm::evidence::map_ageing(marl_dsc, bayes).t == Approx(0.6982));
  CHECK(swarm::evidence::claims_model(marl_dsc).weights);  // the station's own map stays DS, of weights
  swarm::evidence::BeliefMap p(1, bayes);
  p.set(0, {0.5, 0.5, 0.0});
  p.age(swarm::evidence::map_ageing(marl_dsc, bayes));
  CHECK(p.at(0).t == Approx(0.006 + 0.6982 * (0.5 - 0.006)));
}
