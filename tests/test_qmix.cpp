// QMIX: the monotonic mixer, TD targets, target sync, the ε schedule and the
// episode replay (docs/learning.md).
// libtorch first: it brings glog, whose CHECK macro Catch's must replace.
#include "policies/qmix.hpp"
#undef CHECK

#include <catch2/catch.hpp>
#include <filesystem>
#include <set>

#include "core/scenario.hpp"
#include "policies/policy.hpp"
#include "policies/random_policy.hpp"
#include "policies/train.hpp"
#include "sim/env.hpp"

namespace learn = swarm::policies::learn;

namespace {

swarm::core::Scenario tiny() { return swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml", {}); }

learn::EncoderSpec spec_for(const swarm::core::Scenario& s) {
  learn::EncoderSpec spec;
  spec.layout = swarm::agents::ObservationLayout::make(s.grid_size, s.features);
  return spec;
}

learn::StoredEpisode episode(std::uint64_t seed, int steps, int uavs) {
  return {seed, std::vector<std::uint8_t>(static_cast<std::size_t>(steps * uavs), 1)};
}

}  // namespace

TEST_CASE("The mixer is monotonic in every UAV's utility", "[qmix][mixer]") {
  const auto s = tiny();
  torch::manual_seed(5);
  learn::Mixer mixer(spec_for(s), 3, 8);
  const auto state = torch::randn({64, mixer->state_size()});
  const auto [w1, w2] = mixer->weights(state);
  CHECK(w1.min().item<float>() >= 0.0f);
  CHECK(w2.min().item<float>() >= 0.0f);
  auto q = torch::randn({64, 3}) * 5.0;
  q.requires_grad_(true);
  const auto total = mixer->mix(q, state);
  total.sum().backward();
  CHECK(q.grad().min().item<float>() >= 0.0f);  // ∂Q_tot/∂Q_k ≥ 0 on every sample
  torch::NoGradGuard no_grad;
  for (int k = 0; k < 3; ++k)
    for (double step : {0.01, 0.5, 3.0}) {
      auto raised = q.detach().clone();
      raised.select(1, k) += step;
      CHECK((mixer->mix(raised, state) - total.detach()).min().item<float>() >= 0.0f);
    }
}

TEST_CASE("TD targets stop at terminal steps; double Q picks with the online net", "[qmix][td]") {
  const auto y = learn::td_targets(torch::tensor({1.0f, 0.5f, -0.1f}), torch::tensor({0.0f, 1.0f, 0.0f}),
                                   torch::tensor({2.0f, 100.0f, -1.0f}), 0.9);
  CHECK(y[0].item<float>() == Approx(2.8f));
  CHECK(y[1].item<float>() == Approx(0.5f));  // terminal: the 100 is never seen
  CHECK(y[2].item<float>() == Approx(-1.0f));
  // One transition, two UAVs.
  const auto online = torch::tensor({0.f, 3.f, 1.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 9.f}).view({1, 2, 5});
  const auto target = torch::tensor({5.f, 1.f, 2.f, 0.f, 0.f, 1.f, 2.f, 3.f, 4.f, 7.f}).view({1, 2, 5});
  const auto doubled = learn::next_utilities(online, target, true);
  CHECK(doubled[0][0].item<float>() == 1.0f);  // online argmax 1, target's value of action 1
  CHECK(doubled[0][1].item<float>() == 7.0f);
  const auto single = learn::next_utilities(online, target, false);
  CHECK(single[0][0].item<float>() == 5.0f);  // the target's own max
  CHECK(single[0][1].item<float>() == 7.0f);
}

TEST_CASE("Target sync copies the online networks exactly", "[qmix][target]") {
  const auto s = tiny();
  torch::manual_seed(1);
  learn::Utility online(spec_for(s), 2);
  learn::Utility target(spec_for(s), 2);
  const auto obs = torch::rand({4, 6, 12, 12});
  const auto ids = torch::tensor({0, 1, 0, 1}, torch::kInt64);
  CHECK_FALSE(torch::equal(online->forward(obs, ids), target->forward(obs, ids)));
  learn::copy_parameters(*online, *target);
  CHECK(torch::equal(online->forward(obs, ids), target->forward(obs, ids)));
  // A step of the online network leaves the target where it was.
  torch::optim::SGD sgd(online->parameters(), 0.1);
  online->forward(obs, ids).sum().backward();
  sgd.step();
  CHECK_FALSE(torch::equal(online->forward(obs, ids), target->forward(obs, ids)));
}

TEST_CASE("ε falls linearly over epsilon_steps and then stays", "[qmix][epsilon]") {
  swarm::policies::Hyperparameters h;
  h.epsilon_start = 1.0;
  h.epsilon_end = 0.05;
  h.epsilon_steps = 1000;
  CHECK(learn::epsilon_at(h, 0) == 1.0);
  CHECK(learn::epsilon_at(h, 500) == Approx(0.525));
  CHECK(learn::epsilon_at(h, 999) == Approx(1.0 - 0.95 * 0.999));
  CHECK(learn::epsilon_at(h, 1000) == 0.05);
  CHECK(learn::epsilon_at(h, 1'000'000) == 0.05);
  h.epsilon_steps = 0;
  CHECK(learn::epsilon_at(h, 0) == 0.05);
}

TEST_CASE("The replay keeps the newest episodes and samples within them", "[qmix][replay]") {
  learn::EpisodeReplay replay(3, 2);
  for (std::uint64_t seed = 0; seed < 5; ++seed) replay.add(episode(seed, 10 + static_cast<int>(seed), 2));
  REQUIRE(replay.size() == 3);
  CHECK(replay.at(0).seed == 2);  // 0 and 1 went first
  CHECK(replay.length(2) == 14);
  swarm::core::Rng rng(9);
  for (int round = 0; round < 50; ++round) {
    const auto picks = replay.sample(2, 64, rng);
    REQUIRE(picks.size() == 64);
    std::set<int> episodes;
    for (const auto& [i, t] : picks) {
      episodes.insert(i);
      CHECK(i >= 0);
      CHECK(i < replay.size());
      CHECK(t >= 0);
      CHECK(t < replay.length(i));
    }
    CHECK(episodes.size() <= 2);
    CHECK(std::is_sorted(picks.begin(), picks.end()));
  }
  // Asking for more episodes than are kept draws from all of them; every step is reachable.
  std::set<std::pair<int, int>> seen;
  for (int round = 0; round < 200; ++round)
    for (const auto& pick : replay.sample(10, 64, rng)) seen.insert(pick);
  CHECK(seen.size() == 12 + 13 + 14);
  CHECK_THROWS_WITH(replay.add(episode(9, 0, 2)), Catch::Contains("whole steps of 2 actions"));
  CHECK_THROWS(learn::EpisodeReplay(0, 2));
  learn::EpisodeReplay empty(4, 2);
  CHECK_THROWS_WITH(empty.sample(1, 1, rng), Catch::Contains("empty replay"));
  // The default size: 5000 episodes of 300 steps × 3 UAVs stay under 6 MB.
  learn::EpisodeReplay full(5000, 3);
  for (std::uint64_t seed = 0; seed < 5000; ++seed) full.add(episode(seed, 300, 3));
  CHECK(full.bytes() < 6u * 1024 * 1024);
}

TEST_CASE("A seed and the joint actions rebuild every observation and reward exactly", "[qmix][replay]") {
  // What the replay relies on: the environment is a function of them.
  const auto s = tiny();
  swarm::sim::Env original(s), rebuilt(s);
  std::vector<swarm::policies::RandomPolicy> team(2);
  for (std::size_t k = 0; k < 2; ++k) team[k].reset(k + 100);
  original.reset(77);
  rebuilt.reset(77);
  std::vector<int> actions(2);
  while (!original.done()) {
    for (int k = 0; k < 2; ++k) {
      const auto a = original.observation(k), b = rebuilt.observation(k);
      REQUIRE(std::equal(a.data, a.data + a.layout->floats(), b.data));
      actions[k] = team[k].act(a);
    }
    const double reward = original.step(actions).reward;
    CHECK(rebuilt.step(actions).reward == reward);
  }
  CHECK(rebuilt.done());
  CHECK(original.digest() == rebuilt.digest());
}

TEST_CASE("A QMIX checkpoint acts greedily as a policy and refuses another fleet size", "[qmix][checkpoint]") {
  const auto dir = std::filesystem::temp_directory_path() / "swarm_qmix_policy";
  std::filesystem::remove_all(dir);
  swarm::policies::TrainOptions o;
  o.algorithm = "qmix";
  o.scenario = tiny();
  o.steps = 256;
  o.envs = 2;
  o.out = dir.string();
  o.hyper.rollout = 128;
  const auto result = swarm::policies::train(o, {});
  CHECK(result.env_steps == 256);
  auto a = swarm::policies::make_policy("torch:" + dir.string(), o.scenario, 1);
  auto b = swarm::policies::make_policy("torch:" + dir.string(), o.scenario, 1);
  swarm::sim::Env env(o.scenario);
  env.reset(3);
  a->reset(1);
  b->reset(2);  // greedy: the seed does not matter
  CHECK(a->act(env.observation(1)) == b->act(env.observation(1)));
  auto three = o.scenario;
  three.uav_count = 3;
  CHECK_THROWS_WITH(swarm::policies::make_policy("torch:" + dir.string(), three),
                    Catch::Contains("UAVs (ids QMIX was trained on): checkpoint 2, scenario 3"));
  std::filesystem::remove_all(dir);
}
