// `swarm bench`: throughput of the in-process environment and of DS fusion on
// one core. Figures go to BENCHMARKS.md; tests never time anything.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli/args.hpp"
#include "cli/launcher.hpp"
#include "cli/commands.hpp"
#include "core/rng.hpp"
#include "evidence/belief_map.hpp"
#include "policies/random_policy.hpp"
#include "policies/rollout.hpp"
#include "policies/torch_plugin.hpp"
#include "policies/train.hpp"
#include "sim/env.hpp"

namespace swarm::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Env steps per second under the random policy, resetting as episodes end.
double env_steps_per_second(const core::Scenario& scenario, bool observations, double budget) {
  sim::Env env(scenario, sim::EnvOptions{observations});
  std::vector<policies::RandomPolicy> team(static_cast<std::size_t>(scenario.uav_count));
  std::vector<int> actions(team.size());
  std::uint64_t seed = 0;
  env.reset(seed);
  for (std::size_t k = 0; k < team.size(); ++k) team[k].reset(core::derive_seed(seed, core::Stream::kPolicy, k));
  long long steps = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  while (elapsed < budget) {
    for (int batch = 0; batch < 1000; ++batch) {
      if (env.done()) env.reset(++seed);
      for (std::size_t k = 0; k < team.size(); ++k) actions[k] = team[k].act(env.observation(static_cast<int>(k)));
      env.step(actions);
    }
    steps += 1000;
    elapsed = seconds_since(start);
  }
  return static_cast<double>(steps) / elapsed;
}

// Dempster fusions per second into a map, with the entropy gain or without.
double fusions_per_second(int cells, bool with_gain, double budget) {
  evidence::BeliefMap map(cells);
  core::Rng rng(7);
  std::vector<evidence::Mass> evidence(4096);
  for (auto& e : evidence) {
    const double t = rng.uniform() * 0.5, n = rng.uniform() * 0.5;
    e = {t, n, 1.0 - t - n};
  }
  evidence::GainLedger ledger;
  long long fusions = 0;
  double sink = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  while (elapsed < budget) {
    for (int i = 0; i < 100000; ++i) {
      const auto cell = static_cast<int>(static_cast<unsigned>(i * 7919) % static_cast<unsigned>(cells));
      map.fuse(cell, evidence[static_cast<std::size_t>(i) & 4095], with_gain ? &ledger : nullptr);
      if ((i & 1023) == 0) {
        map.decay(0.995);
        sink += ledger.gain();
        ledger.clear();
      }
    }
    fusions += 100000;
    elapsed = seconds_since(start);
  }
  if (sink == 42.0) std::puts("");  // keep the work observable
  return static_cast<double>(fusions) / elapsed;
}

struct DecisionTimes {
  double mean_us = 0, p50_us = 0, p99_us = 0;
  long long decisions = 0;
};

// Time of one policy decision, on observations of episodes the policy itself
// plays; only the act() calls are timed.
DecisionTimes decision_times(const core::Scenario& scenario, const std::string& spec, double budget) {
  sim::Env env(scenario);
  auto team = policies::make_team(spec, scenario);
  std::vector<int> actions(team.size());
  std::vector<double> times;
  std::uint64_t seed = 0;
  env.reset(seed);
  for (std::size_t k = 0; k < team.size(); ++k) team[k]->reset(core::derive_seed(seed, core::Stream::kPolicy, k));
  const auto start = Clock::now();
  while (seconds_since(start) < budget) {
    if (env.done()) env.reset(++seed);
    for (std::size_t k = 0; k < team.size(); ++k) {
      const auto before = Clock::now();
      actions[k] = team[k]->act(env.observation(static_cast<int>(k)));
      times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - before).count());
    }
    env.step(actions);
  }
  DecisionTimes d;
  d.decisions = static_cast<long long>(times.size());
  for (double t : times) d.mean_us += t / static_cast<double>(times.size());
  std::sort(times.begin(), times.end());
  d.p50_us = times[times.size() / 2];
  d.p99_us = times[std::min(times.size() - 1, times.size() * 99 / 100)];
  return d;
}


}  // namespace

int bench_command(const std::vector<std::string>& args) {
  std::string scenario_path, seconds_text = "3", train_algorithm, threads_text = "2", rounds_text = "5",
              domain_text = "97";
  bool startup = false;
  std::vector<std::string> overrides, policy_specs;
  ArgParser parser("swarm bench [options]",
                   "Measures, on the calling thread (one core): env steps/s with the random policy with and\n"
                   "without observations, Dempster fusions/s, and the time of a decision of each --policy.");
  parser.repeated("--policy", "SPEC", std::string("also time the decisions of this policy (repeatable): ") + policies::kPolicyNames,
                  &policy_specs);
  parser.option("--train", "ALGO",
                std::string("instead: end-to-end training env steps/s of ") + policies::kAlgorithms +
                    " at the default settings (both cores), and where the time goes",
                &train_algorithm);
  parser.option("--threads", "N", "with --train: update workers (default 2)", &threads_text);
  parser.flag("--startup",
              "instead: start-up time and peak memory of swarm --help, swarm keys and a swarm-agent joining a\n"
              "      one-episode run over DDS, coverage-greedy and with each --policy",
              &startup);
  parser.option("--rounds", "N", "with --startup: measurements of each (default 5)", &rounds_text);
  parser.option("--domain", "D", "with --startup: the DDS domain of its runs (default 97)", &domain_text);
  parser.option("--scenario", "FILE", "scenario to step (default scenarios/default.yaml)", &scenario_path);
  parser.option("--seconds", "S", "time spent on each measurement (default 3)", &seconds_text);
  parser.repeated("--set", "KEY=VALUE", "override a scenario key (repeatable)", &overrides);
  if (!parser.parse(args)) return 0;
  const double seconds = to_real("--seconds", seconds_text, 0.1, 3600);
  if (scenario_path.empty()) scenario_path = default_scenario_path();
  const core::Scenario scenario = core::load_scenario_file(scenario_path, overrides);
  if (startup) {
    const int rounds = static_cast<int>(to_unsigned("--rounds", rounds_text, 1, 1000));
    const int domain = static_cast<int>(to_unsigned("--domain", domain_text, 0, 232));
    return startup_benchmark(scenario_path, scenario.uav_count, policy_specs, rounds, domain);
  }
  if (!train_algorithm.empty()) {
    const int threads = static_cast<int>(to_unsigned("--threads", threads_text, 1, 64));
    return policies::torch_plugin("swarm bench --train")
        .train_benchmark(train_algorithm, scenario, scenario_path, seconds, threads);
  }

  std::printf("scenario %s (L=%d, K=%d), %.1f s per figure, one thread\n\n", scenario_path.c_str(),
              scenario.grid_size, scenario.uav_count, seconds);
  std::printf("%-44s %14s\n", "measurement", "per second");
  std::printf("%-44s %14.0f\n", "env steps, random policy, observations built",
              env_steps_per_second(scenario, true, seconds));
  std::printf("%-44s %14.0f\n", "env steps, random policy, no observations", env_steps_per_second(scenario, false, seconds));
  const int cells = scenario.grid_size * scenario.grid_size;
  std::printf("%-44s %14.0f\n", "Dempster fusions into the map, with gain", fusions_per_second(cells, true, seconds));
  std::printf("%-44s %14.0f\n", "Dempster fusions into the map, no gain", fusions_per_second(cells, false, seconds));
  if (!policy_specs.empty()) std::printf("\n%-44s %10s %10s %10s %10s\n", "decision of policy", "mean us", "p50 us", "p99 us", "decisions");
  for (const auto& spec : policy_specs) {
    const auto d = decision_times(scenario, spec, seconds);
    std::printf("%-44s %10.1f %10.1f %10.1f %10lld\n", spec.c_str(), d.mean_us, d.p50_us, d.p99_us, d.decisions);
  }
  return 0;
}

}  // namespace swarm::cli
