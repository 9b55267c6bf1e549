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
#include "policies/vector_env.hpp"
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
  const auto obs = torch::rand({4, static_cast<std::int64_t>(spec_for(s).input().floats())});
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

TEST_CASE("The replay keeps the newest steps, draws them uniformly and cuts n-step returns at episode ends",
          "[qmix][replay]") {
  // Inputs of 1 float a UAV, 2 UAVs: step t of episode e holds 100e + t and −(100e + t).
  learn::TransitionReplay replay(25, 2, 1);
  auto add = [&](std::uint64_t e, int length) {
    std::vector<float> inputs, rewards;
    for (int t = 0; t < length; ++t) {
      const auto value = static_cast<float>(100 * e + static_cast<std::uint64_t>(t));
      inputs.push_back(value), inputs.push_back(-value);
      rewards.push_back(static_cast<float>(1 + t));
    }
    replay.add(episode(e, length, 2), inputs.data(), rewards.data());
  };
  add(0, 10), add(1, 11), add(2, 4);
  REQUIRE(replay.size() == 25);
  CHECK(replay.at(0).inputs[0] == 0.0f);  // nothing went yet
  add(3, 3);                              // 28 steps: episode 0's first 3 go
  REQUIRE(replay.size() == 25);
  CHECK(replay.at(0).inputs[0] == 3.0f);
  CHECK(replay.at(0).inputs[1] == -3.0f);
  CHECK(replay.at(6).last);                // episode 0's step 9
  CHECK(replay.at(24).inputs[0] == 302.0f);
  // n-step: from episode 1's step 0 (index 7), five rewards 1..5 and the state five on.
  const auto inside = replay.n_step(7, 5, 0.5);
  CHECK(inside.reward == Approx(1 + 0.5 * 2 + 0.25 * 3 + 0.125 * 4 + 0.0625 * 5));
  CHECK_FALSE(inside.done);
  CHECK(replay.at(inside.next).inputs[0] == 105.0f);
  // From episode 2's step 1 (index 19): rewards 2, 3, 4 and the end.
  const auto ending = replay.n_step(19, 5, 0.5);
  CHECK(ending.reward == Approx(2 + 0.5 * 3 + 0.25 * 4));
  CHECK(ending.done);
  // Uniform over steps: the 3-step episode's steps are drawn as often as the 11-step one's.
  swarm::core::Rng rng(9);
  std::vector<int> counts(25, 0);
  for (int round = 0; round < 4000; ++round)
    for (int i : replay.sample(25, rng)) ++counts[static_cast<std::size_t>(i)];
  for (int c : counts) {
    CHECK(c > 3700);
    CHECK(c < 4300);
  }
  // The old rule (an ablation): an episode first. Episode 3's steps (3 of them)
  // come 11/3 times as often as episode 1's (11): 1/12 against 1/44 of draws.
  std::vector<int> by_episode(25, 0);
  for (int round = 0; round < 4000; ++round)
    for (int i : replay.sample(25, rng, /*by_episode=*/true)) ++by_episode[static_cast<std::size_t>(i)];
  const double short_share = (by_episode[22] + by_episode[23] + by_episode[24]) / 3.0 / 100000.0;
  double long_share = 0;
  for (int i = 7; i < 18; ++i) long_share += by_episode[static_cast<std::size_t>(i)] / 11.0 / 100000.0;
  CHECK(short_share == Approx(1.0 / 12).epsilon(0.05));
  CHECK(long_share == Approx(1.0 / 44).epsilon(0.05));
  CHECK_THROWS_WITH(replay.add(episode(9, 0, 2), nullptr, nullptr), Catch::Contains("whole steps of 2 actions"));
  CHECK_THROWS_WITH(replay.add(episode(9, 26, 2), nullptr, nullptr), Catch::Contains("does not fit a replay of 25"));
  CHECK_THROWS(learn::TransitionReplay(0, 2, 1));
  learn::TransitionReplay empty(4, 2, 1);
  CHECK_THROWS_WITH(empty.sample(1, rng), Catch::Contains("empty replay"));
}

TEST_CASE("The replay's memory is what it estimates, and an oversized one is refused naming it", "[qmix][replay]") {
  const learn::TransitionReplay replay(1000, 3, 559);
  const double estimate = learn::TransitionReplay::estimate_bytes(1000, 3, 559);
  CHECK(estimate == Approx(1000.0 * (3 * (4 * 559 + 1) + 5)));
  CHECK(static_cast<double>(replay.bytes()) >= estimate);
  CHECK(static_cast<double>(replay.bytes()) < estimate * 1.01);
  // The default, 100,000 joint steps of the default compact input: 671 MB.
  CHECK(learn::TransitionReplay::estimate_bytes(100000, 3, 559) == Approx(6.713e8).epsilon(1e-3));
  CHECK_THROWS_WITH(learn::check_replay_memory(100'000'000, 3, 559), Catch::Contains("would take") &&
                                                                          Catch::Contains("GiB") &&
                                                                          Catch::Contains("smaller --replay"));
  CHECK_NOTHROW(learn::check_replay_memory(100000, 3, 559));
}

TEST_CASE("A saved replay is rebuilt exactly from its seeds and actions", "[qmix][replay]") {
  const auto s = tiny();
  learn::EncoderSpec spec = spec_for(s);
  const auto input = spec.input();
  const std::size_t per_step = 2 * input.floats();
  learn::TransitionReplay replay(150, 2, input.floats());
  swarm::sim::Env env(s);
  std::vector<swarm::policies::RandomPolicy> team(2);
  for (std::uint64_t seed : {11u, 12u, 13u}) {  // three episodes of ≤ 80 steps: the first is partly evicted
    env.reset(seed);
    for (std::size_t k = 0; k < 2; ++k) team[k].reset(seed * 10 + k);
    learn::StoredEpisode stored{seed, {}};
    std::vector<float> inputs, rewards;
    std::vector<int> joint(2);
    while (!env.done()) {
      inputs.resize(inputs.size() + per_step);
      learn::write_uav_inputs(env, input, inputs.data() + inputs.size() - per_step);
      for (int k = 0; k < 2; ++k) joint[k] = team[k].act(env.observation(k)), stored.actions.push_back(static_cast<std::uint8_t>(joint[k]));
      rewards.push_back(static_cast<float>(env.step(joint).reward * 0.01));
    }
    replay.add(std::move(stored), inputs.data(), rewards.data());
  }
  torch::serialize::OutputArchive out;
  replay.save(out);
  const std::string path = (std::filesystem::temp_directory_path() / "swarm_replay.pt").string();
  out.save_to(path);
  torch::serialize::InputArchive in;
  in.load_from(path);
  std::filesystem::remove(path);
  learn::TransitionReplay back(150, 2, input.floats());
  swarm::sim::Env rebuilder(s);
  back.load(in, rebuilder, input, 0.01);
  REQUIRE(back.size() == replay.size());
  for (int i = 0; i < replay.size(); ++i) {
    const auto a = replay.at(i), b = back.at(i);
    REQUIRE(std::equal(a.inputs, a.inputs + per_step, b.inputs));
    CHECK(a.actions[0] == b.actions[0]);
    CHECK(a.actions[1] == b.actions[1]);
    CHECK(a.reward == b.reward);
    CHECK(a.last == b.last);
  }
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
