// The ageing law of docs/model.md §3 on hand-worked cases: weights of evidence
// against Dempster's rule, ageing commuting with fusion (a record fused late
// equals one fused on time and aged), the turnover each motion model implies,
// and the paper's constant decay, which does not commute.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/scenario.hpp"
#include "evidence/ageing.hpp"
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
}

TEST_CASE("A record fused late, aged by its age, equals the record fused on time and aged since", "[ageing]") {
  // Random walk at v = 0.3, 15 targets on 50 × 50: a = 0.3, b = 0.006 · 0.3 = 0.0018.
  swarm::core::Scenario s;
  s.target_motion.model = swarm::core::TargetMotion::kRandomWalk;
  s.target_motion.speed = 0.3;
  const auto law = AgeingLaw::of(swarm::evidence::turnover(s));
  CHECK(law.keep_t == Approx(0.7));
  CHECK(law.keep_n == Approx(0.9982));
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
  const AgeingLaw gone{0.0, 1.0};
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
