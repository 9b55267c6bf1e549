// PPO/MAPPO arithmetic on hand-worked values, the networks' contracts and
// checkpoint round trips (docs/learning.md).
// libtorch first: it brings glog, whose CHECK macro Catch's must replace.
#include "policies/actor_policy.hpp"
#include "policies/checkpoint.hpp"
#include "policies/networks.hpp"
#include "policies/ppo.hpp"
#undef CHECK

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/scenario.hpp"
#include "policies/policy.hpp"
#include "policies/rollout.hpp"
#include "policies/vector_env.hpp"

namespace learn = swarm::policies::learn;

namespace {

swarm::core::Scenario tiny() { return swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml", {}); }

learn::EncoderSpec spec_for(const swarm::core::Scenario& s, learn::EncoderKind kind = learn::EncoderKind::kCompact) {
  learn::EncoderSpec spec;
  spec.kind = kind;
  spec.layout = swarm::agents::ObservationLayout::make(s.grid_size, s.features);
  return spec;
}

std::vector<double> values_of(const torch::Tensor& t) {
  const auto c = t.to(torch::kFloat64).contiguous();
  return {c.data_ptr<double>(), c.data_ptr<double>() + c.numel()};
}

}  // namespace

TEST_CASE("GAE on a hand-built trajectory stops at episode ends", "[learning][gae]") {
  // Two columns, three steps, γ = 0.9, λ = 0.8. Column 0's episode ends with
  // step 1; column 1's with step 2, so its last value (5) is never used.
  const std::vector<double> rewards{1, 0, 2, 0, 3, 1};
  const std::vector<double> values{0.5, 0, 1.0, 0, 1.5, 0};
  const std::vector<std::uint8_t> dones{0, 0, 1, 0, 0, 1};
  const auto gae = learn::compute_gae(rewards, values, dones, {2.0, 5.0}, 3, 2, 0.9, 0.8);
  // Column 0: δ2 = 3 + 0.9·2 − 1.5 = 3.3; δ1 = 2 − 1 = 1 (done); δ0 = 1 + 0.9·1 − 0.5 = 1.4,
  // A0 = 1.4 + 0.72·1 = 2.12. Column 1: A2 = 1, A1 = 0.72·1, A0 = 0.72·0.72.
  const std::vector<double> expected{2.12, 0.5184, 1.0, 0.72, 3.3, 1.0};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK(gae.advantages[i] == Approx(expected[i]).margin(1e-12));
    CHECK(gae.returns[i] == Approx(expected[i] + values[i]).margin(1e-12));
  }
  CHECK_THROWS_WITH(learn::compute_gae(rewards, values, dones, {2.0}, 3, 2, 0.9, 0.8),
                    Catch::Contains("last_values"));
}

TEST_CASE("The clipped surrogate, the value loss and the entropy on hand-computed tensors", "[learning][ppo]") {
  // Uniform logits: log π = −ln 5 for every action. Old log-probabilities set
  // the ratios to 1.5, 0.5 and 1.
  auto logits = torch::zeros({3, 5}, torch::requires_grad());
  const auto actions = torch::tensor({0, 1, 2}, torch::kInt64);
  const double uniform = std::log(0.2);
  const auto old_log_probs = torch::tensor({uniform - std::log(1.5), uniform - std::log(0.5), uniform});
  const auto advantages = torch::tensor({1.0f, -2.0f, 3.0f});
  const auto terms = learn::policy_terms(logits, actions, old_log_probs, advantages, 0.2);
  // min(1.5·1, 1.2·1) = 1.2; min(0.5·−2, 0.8·−2) = −1.6; min(1·3, 1·3) = 3.
  CHECK(terms.surrogate_loss.item<double>() == Approx(-(1.2 - 1.6 + 3.0) / 3.0).epsilon(1e-6));
  CHECK(terms.entropy.item<double>() == Approx(std::log(5.0)).epsilon(1e-6));
  CHECK(terms.clip_fraction == Approx(2.0 / 3.0));
  const double kl = ((0.5 - std::log(1.5)) + (-0.5 - std::log(0.5))) / 3.0;
  CHECK(terms.approx_kl == Approx(kl).epsilon(1e-5));
  // Clipped samples carry no gradient; the unclipped one does.
  terms.surrogate_loss.backward();
  const auto grad = logits.grad();
  CHECK(grad[0].abs().sum().item<double>() == 0.0);
  CHECK(grad[1].abs().sum().item<double>() == 0.0);
  // ∂/∂logit_j of −(1/3)·3·π(a=2)/π_old: −(δ_j2 − 0.2) for j = 0..4.
  CHECK(grad[2][2].item<double>() == Approx(-0.8).epsilon(1e-5));
  CHECK(grad[2][0].item<double>() == Approx(0.2).epsilon(1e-5));

  // Entropy of (1/2, 1/4, 1/8, 1/16, 1/16) is 1.875 ln 2.
  const auto skewed = torch::log(torch::tensor({{0.5, 0.25, 0.125, 0.0625, 0.0625}})).to(torch::kFloat32);
  const auto skewed_terms = learn::policy_terms(skewed, torch::tensor({0}, torch::kInt64), torch::tensor({std::log(0.5f)}),
                                                torch::tensor({1.0f}), 0.2);
  CHECK(skewed_terms.entropy.item<double>() == Approx(1.875 * std::log(2.0)).epsilon(1e-6));
  CHECK(skewed_terms.surrogate_loss.item<double>() == Approx(-1.0).epsilon(1e-6));

  const auto value = learn::value_loss(torch::tensor({1.0f, 2.0f, 3.0f}), torch::tensor({1.5f, 2.0f, 1.0f}));
  CHECK(value.item<double>() == Approx(4.25 / 3.0).epsilon(1e-6));
  const auto total = learn::total_loss(terms, value, 0.5, 0.01);
  CHECK(total.item<double>() == Approx(-(1.2 - 1.6 + 3.0) / 3.0 + 0.5 * 4.25 / 3.0 - 0.01 * std::log(5.0)).epsilon(1e-6));
}

TEST_CASE("The entropy schedule of --entropy-anneal falls linearly to 0, and only when asked", "[learning][ppo]") {
  swarm::policies::Hyperparameters hyper;
  hyper.entropy_coef = 0.5;
  CHECK(learn::entropy_coef_at(hyper, 0) == 0.5);
  CHECK(learn::entropy_coef_at(hyper, 1'000'000) == 0.5);  // no schedule: constant
  hyper.entropy_anneal_steps = 1024;
  CHECK(learn::entropy_coef_at(hyper, 0) == 0.5);
  CHECK(learn::entropy_coef_at(hyper, 256) == 0.375);  // 0.5 · (1 − 256/1024), exact in binary
  CHECK(learn::entropy_coef_at(hyper, 768) == 0.125);
  CHECK(learn::entropy_coef_at(hyper, 1024) == 0.0);
  CHECK(learn::entropy_coef_at(hyper, 4096) == 0.0);  // past the end it stays at 0, never negative
}

TEST_CASE("Imitation is the mean negative log-likelihood of the teacher's actions", "[learning][imitation]") {
  CHECK(learn::imitation_loss(torch::zeros({2, 5}), torch::tensor({0, 4}, torch::kInt64)).item<double>() ==
        Approx(std::log(5.0)).epsilon(1e-6));
  const auto skewed = torch::log(torch::tensor({{0.5, 0.25, 0.125, 0.0625, 0.0625}})).to(torch::kFloat32).repeat({2, 1});
  // −(ln 0.5 + ln 0.0625) / 2 = 2.5 ln 2
  CHECK(learn::imitation_loss(skewed, torch::tensor({0, 3}, torch::kInt64)).item<double>() ==
        Approx(2.5 * std::log(2.0)).epsilon(1e-6));
}

TEST_CASE("Advantage normalisation uses the population standard deviation", "[learning][ppo]") {
  const auto normal = values_of(learn::normalise_advantages(torch::tensor({1.0f, 2.0f, 3.0f, 4.0f})));
  const double sd = std::sqrt(1.25);
  const std::vector<double> expected{-1.5 / sd, -0.5 / sd, 0.5 / sd, 1.5 / sd};
  for (std::size_t i = 0; i < 4; ++i) CHECK(normal[i] == Approx(expected[i]).epsilon(1e-6));
}

TEST_CASE("Gradient clipping takes effect above the limit and only there", "[learning][ppo]") {
  auto a = torch::zeros({2}, torch::requires_grad());
  auto b = torch::zeros({1}, torch::requires_grad());
  ((a * torch::tensor({3.0f, 0.0f})).sum() + (b * 4.0f).sum()).backward();  // gradients (3, 0) and (4): norm 5
  CHECK(learn::clip_gradients({a, b}, 1.0) == Approx(5.0));
  CHECK(values_of(a.grad())[0] == Approx(0.6).epsilon(1e-6));
  CHECK(values_of(a.grad())[1] == 0.0);
  CHECK(values_of(b.grad())[0] == Approx(0.8).epsilon(1e-6));
  CHECK(learn::clip_gradients({a, b}, 10.0) == Approx(1.0).epsilon(1e-6));  // already within: unchanged
  CHECK(values_of(b.grad())[0] == Approx(0.8).epsilon(1e-6));
}

TEST_CASE("The window encoder sees the UAV's surroundings, zero beyond the border", "[learning][networks]") {
  const auto s = tiny();
  learn::Encoder encoder(spec_for(s, learn::EncoderKind::kWindow));
  const auto& layout = spec_for(s).layout;
  auto obs = torch::zeros({1, layout.channels, layout.size, layout.size});
  obs[0][layout.position][0][1] = 1.0f;  // row 0, column 1
  obs[0][layout.blockage][2][3] = 1.0f;  // two rows down, two columns right of the UAV
  const auto window = encoder->window(obs);
  const int r = 7;
  REQUIRE(window.sizes() == std::vector<std::int64_t>{1, layout.channels + 1, 2 * r + 1, 2 * r + 1});
  CHECK(window[0][layout.position][r][r].item<float>() == 1.0f);
  CHECK(window[0][layout.blockage][r + 2][r + 2].item<float>() == 1.0f);
  const int mask = layout.channels;
  CHECK(window[0][mask][r][r].item<float>() == 1.0f);       // inside the grid
  CHECK(window[0][mask][r - 1][r].item<float>() == 0.0f);   // the row above row 0
  CHECK(window[0][mask][r][r - 2].item<float>() == 0.0f);   // left of column 0
  CHECK(window.sum().item<double>() == Approx(2.0 + 8.0 * 9.0));  // mask: rows 0..7 × columns 0..8 in view
  CHECK(encoder->forward(obs).sizes() == std::vector<std::int64_t>{1, encoder->features()});
  learn::Encoder paper(spec_for(s, learn::EncoderKind::kPaper));
  CHECK(paper->forward(obs).sizes() == std::vector<std::int64_t>{1, 256});
  CHECK_THROWS_WITH(encoder->forward(torch::zeros({1, 2, 12, 12})), Catch::Contains("expects inputs [B, 6, 12, 12]"));
  learn::Encoder compact(spec_for(s));
  const auto d = static_cast<std::int64_t>(spec_for(s).input().floats());
  CHECK(compact->forward(torch::zeros({3, d})).sizes() == std::vector<std::int64_t>{3, 64});
  CHECK_THROWS_WITH(compact->forward(obs), Catch::Contains("compact encoder expects inputs [B, " + std::to_string(d) + "]"));
}

TEST_CASE("The central critic reads the UAVs' inputs stacked in UAV order, the global state once", "[learning][mappo]") {
  const auto s = tiny();
  // The trainer's layout [E, K, D], straight from the environments.
  learn::VectorEnv envs(s, 2, 7, 0);
  const auto input = spec_for(s).input();
  const auto d = static_cast<std::int64_t>(input.floats());
  auto joint = torch::zeros({2, s.uav_count, d});
  envs.write_inputs(input, joint.data_ptr<float>());
  std::vector<float> own(input.floats());
  for (int e = 0; e < 2; ++e)
    for (int k = 0; k < s.uav_count; ++k) {
      swarm::agents::write_compact_input(envs.env(e).observation(k), input.compact, own.data());
      CHECK(torch::equal(joint[e][k], torch::from_blob(own.data(), {d})));
    }
  torch::manual_seed(3);
  learn::CentralCritic critic(spec_for(s), s.uav_count);
  CHECK_FALSE(critic->per_uav_encoder());
  torch::NoGradGuard no_grad;
  const auto value = critic->forward(joint);
  REQUIRE(value.sizes() == std::vector<std::int64_t>{2});
  // One MLP over the K inputs side by side.
  const auto by_hand = critic->head()->forward(torch::cat({joint.select(1, 0), joint.select(1, 1)}, 1));
  CHECK(torch::allclose(value, by_hand.squeeze(1)));
  // Order matters: swapping the UAVs gives another input.
  const auto swapped = torch::stack({joint.select(1, 1), joint.select(1, 0)}, 1);
  CHECK_FALSE(torch::allclose(critic->forward(swapped), value));
  CHECK_THROWS_WITH(critic->forward(joint.select(1, 0)),
                    Catch::Contains("stacked inputs [B, 2, " + std::to_string(d) + "]"));
  // The plane encoders keep a per-UAV encoder whose features go side by side.
  const auto planes = spec_for(s, learn::EncoderKind::kWindow);
  const auto& layout = planes.layout;
  auto observations = torch::zeros({2, s.uav_count, layout.channels, layout.size, layout.size});
  envs.write_inputs(planes.input(), observations.data_ptr<float>());
  learn::CentralCritic window(planes, s.uav_count);
  const auto plane_value = window->forward(observations);
  const auto plane_by_hand = window->head()->forward(torch::cat(
      {window->encoder()->forward(observations.select(1, 0)), window->encoder()->forward(observations.select(1, 1))}, 1));
  CHECK(torch::allclose(plane_value, plane_by_hand.squeeze(1)));
}

TEST_CASE("A checkpoint round trip gives identical actions, and a misfit is refused", "[learning][checkpoint]") {
  const auto s = tiny();
  const auto spec = spec_for(s);
  const std::string path = (std::filesystem::temp_directory_path() / "swarm_roundtrip.pt").string();
  for (const std::string algorithm : {"mappo", "ppo"}) {
    torch::manual_seed(11);
    learn::ActorCriticSet nets(algorithm, spec, s.uav_count);
    torch::serialize::OutputArchive archive;
    learn::write_meta(archive, learn::describe(algorithm, "compact", s));
    nets.save(archive);
    learn::save_atomically(archive, path);

    swarm::sim::Env env_a(s), env_b(s);
    std::vector<std::unique_ptr<swarm::policies::Policy>> in_memory;
    for (int k = 0; k < s.uav_count; ++k)
      in_memory.push_back(std::make_unique<swarm::policies::ActorPolicy>(nets.actor(k), "memory", spec.input()));
    auto loaded = swarm::policies::make_team("torch:" + path, s);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const auto a = swarm::policies::run_episode(env_a, in_memory, seed);
      const auto b = swarm::policies::run_episode(env_b, loaded, seed);
      CHECK(a.digest == b.digest);
      CHECK(a.metrics.length == b.metrics.length);
    }
    // torch-argmax: the most likely action, whatever the policy's seed.
    auto argmax = swarm::policies::make_team("torch-argmax:" + path, s);
    CHECK(argmax[0]->name() == "torch-argmax:" + path);
    env_a.reset(5);
    argmax[0]->reset(1);
    const int first = argmax[0]->act(env_a.observation(0));
    argmax[0]->reset(2);
    CHECK(argmax[0]->act(env_a.observation(0)) == first);
    torch::NoGradGuard no_grad;
    std::vector<float> buffer;
    const auto logits = nets.actor(0)->forward(swarm::policies::input_batch(env_a.observation(0), spec.input(), buffer, "test"));
    CHECK(first == logits.argmax(1).item<std::int64_t>());
    // Another grid: the message says what differs.
    const auto big = swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/default.yaml", {});
    CHECK_THROWS_WITH(swarm::policies::make_policy("torch:" + path, big),
                      Catch::Contains("does not fit") && Catch::Contains("grid size: checkpoint 12, scenario 50"));
    auto no_belief = s;
    no_belief.features = swarm::core::features_preset("no_belief");
    CHECK_THROWS_WITH(swarm::policies::make_policy("torch:" + path, no_belief),
                      Catch::Contains("observation channels: checkpoint m_T,m_N,m_U,B,position,freshness, scenario B,position,freshness"));
  }
  auto three = s;
  three.uav_count = 3;
  CHECK_THROWS_WITH(swarm::policies::make_policy("torch:" + path, three), Catch::Contains("UAVs (one PPO actor each): checkpoint 2, scenario 3"));
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(swarm::policies::make_policy("torch:" + path, s), Catch::Contains("no policy file"));
}

TEST_CASE("A checkpoint's swarm record reads back as written, init included", "[learning][checkpoint]") {
  auto meta = learn::describe("mappo", "paper", tiny());
  meta.env_steps = 123456, meta.updates = 241, meta.episodes = 77, meta.started = 85, meta.seconds = 61.5;
  meta.seed = 9, meta.envs = 4, meta.init = "runs/teacher/checkpoint.pt";
  meta.hyper.learning_rate = 3e-5, meta.hyper.rollout = 256, meta.hyper.dueling = false;
  torch::serialize::OutputArchive out;
  learn::write_meta(out, meta);
  const std::string path = (std::filesystem::temp_directory_path() / "swarm_meta.pt").string();
  learn::save_atomically(out, path);
  torch::serialize::InputArchive in;
  in.load_from(path);
  learn::CheckpointMeta back;
  REQUIRE(learn::read_meta(in, back));
  std::filesystem::remove(path);
  CHECK(back.algorithm == "mappo");
  CHECK(back.encoder == "paper");
  CHECK(back.channels == meta.channels);
  CHECK(back.features == meta.features);
  CHECK(back.grid_size == 12);
  CHECK(back.uavs == 2);
  CHECK(back.env_steps == 123456);
  CHECK(back.updates == 241);
  CHECK(back.episodes == 77);
  CHECK(back.started == 85);
  CHECK(back.seconds == 61.5);
  CHECK(back.seed == 9u);
  CHECK(back.envs == 4);
  CHECK(back.init == "runs/teacher/checkpoint.pt");
  CHECK(back.hyper.learning_rate == 3e-5);
  CHECK(back.hyper.rollout == 256);
  CHECK_FALSE(back.hyper.dueling);
}

TEST_CASE("Vectorised environments draw episode k's world from the run seed", "[learning][determinism]") {
  const auto s = tiny();
  learn::VectorEnv a(s, 3, 42, 0), b(s, 3, 42, 0), resumed(s, 1, 42, 2);
  for (int e = 0; e < 3; ++e) CHECK(a.env(e).digest() == b.env(e).digest());
  CHECK(resumed.env(0).digest() == a.env(2).digest());  // episode 2 is the same world whoever begins it
  CHECK(a.env(0).digest() != a.env(1).digest());
  CHECK(a.started() == 3);
}
