#include "policies/rollout.hpp"

#include "core/rng.hpp"

namespace swarm::policies {

std::vector<std::unique_ptr<Policy>> make_team(const std::string& spec, const core::Scenario& scenario) {
  std::vector<std::unique_ptr<Policy>> team;
  for (int k = 0; k < scenario.uav_count; ++k) team.push_back(make_policy(spec, scenario, k));
  return team;
}

EpisodeResult run_episode(sim::Env& env, std::vector<std::unique_ptr<Policy>>& team, std::uint64_t seed,
                          const StepObserver& observer) {
  env.reset(seed);
  for (std::size_t k = 0; k < team.size(); ++k) team[k]->reset(core::derive_seed(seed, core::Stream::kPolicy, k));
  if (observer) observer(env);
  std::vector<int> actions(team.size());
  std::vector<int> verified_at;
  for (int t = 1; !env.done(); ++t) {
    for (std::size_t k = 0; k < team.size(); ++k) actions[k] = team[k]->act(env.observation(static_cast<int>(k)));
    const int verified = env.step(actions).verified;
    verified_at.insert(verified_at.end(), static_cast<std::size_t>(verified), t);
    if (observer) observer(env);
  }
  return {seed, env.metrics(), env.digest(), env.simulator().target_starts(), env.simulator().target_moves(),
          std::move(verified_at),
          env.scenario().reliability.discount ? env.reliability() : std::vector<double>{},
          env.simulator().claims()};
}

}  // namespace swarm::policies
