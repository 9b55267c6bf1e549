#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/render.hpp"
#include "cli/summary.hpp"
#include "core/digest.hpp"
#include "policies/rollout.hpp"

namespace swarm::cli {

namespace {

struct EpisodeOptions {
  std::string scenario_path, policy = "coverage-greedy", episodes = "1", seed, json, render_dir, render_steps;
  std::vector<std::string> overrides;
  bool quiet = false;
};

}  // namespace

int episode_command(const std::vector<std::string>& args) {
  EpisodeOptions o;
  ArgParser parser("swarm episode <scenario.yaml> [options]",
                   "Runs episodes of the in-process environment and prints their statistics.\n"
                   "Episode i uses seed S+i, where S is --seed or the scenario's seed.");
  parser.positional("<scenario.yaml>", "the scenario file (see scenarios/)", &o.scenario_path);
  parser.option("--policy", "SPEC", std::string("the policy of every UAV (default coverage-greedy): ") + policies::kPolicyNames,
                &o.policy);
  parser.option("--episodes", "N", "how many episodes to run (default 1)", &o.episodes);
  parser.option("--seed", "S", "seed of the first episode (default: the scenario's seed key)", &o.seed);
  parser.repeated("--set", "KEY=VALUE", "override a scenario key, e.g. --set comms.downlink=ideal (repeatable)",
                  &o.overrides);
  parser.option("--json", "FILE", "write one JSON line per episode to FILE ('-' for stdout)", &o.json);
  parser.option("--render", "DIR", "write PNG pictures of chosen steps into DIR", &o.render_dir);
  parser.option("--render-steps", "T1,T2,...", "the steps to picture (default 10,100,200)", &o.render_steps);
  parser.flag("--quiet", "print no progress bar", &o.quiet);
  if (!parser.parse(args)) return 0;

  const core::Scenario scenario = core::load_scenario_file(o.scenario_path, o.overrides);
  const auto episodes = to_unsigned("--episodes", o.episodes, 1, 100000000);
  const std::uint64_t first_seed = o.seed.empty() ? scenario.seed : to_unsigned("--seed", o.seed, 0, UINT64_MAX);
  std::set<int> render_steps;
  if (!o.render_dir.empty()) {
    for (int t : to_int_list("--render-steps", o.render_steps.empty() ? "10,100,200" : o.render_steps, 0,
                             scenario.horizon))
      render_steps.insert(t);
    make_directory(o.render_dir);
  } else if (!o.render_steps.empty()) {
    throw UsageError("--render-steps needs --render DIR");
  }
  auto team = policies::make_team(o.policy, scenario);

  JsonLines json(o.json, {o.scenario_path, o.overrides, o.policy});

  sim::Env env(scenario);
  EpisodeSummary summary;
  std::vector<std::string> unrendered;
  ProgressBar progress("episodes", static_cast<long long>(episodes), !o.quiet);
  for (std::uint64_t i = 0; i < episodes; ++i) {
    const std::uint64_t seed = first_seed + i;
    std::set<int> pending = render_steps;
    policies::StepObserver observer;
    if (!render_steps.empty())
      observer = [&](const sim::Env& e) {
        if (!pending.erase(e.time())) return;
        render_step(e, o.render_dir + "/seed" + std::to_string(seed) + "_t" + std::to_string(e.time()) + ".png");
      };
    const policies::EpisodeResult result = policies::run_episode(env, team, seed, observer);
    summary.add(result);
    for (int t : pending) unrendered.push_back("seed " + std::to_string(seed) + " step " + std::to_string(t));
    json.write(result);
    progress.update(static_cast<long long>(i + 1));
  }
  progress.finish();
  json.flush();

  // With --json -, stdout holds only JSON lines.
  std::ostream& report = json.to_stdout() ? std::cerr : std::cout;
  report << "scenario " << o.scenario_path << "  policy " << o.policy << "  downlink "
            << core::to_string(scenario.downlink) << "  " << counted(static_cast<long long>(episodes), "episode") << "  seeds " << first_seed << ".."
            << first_seed + episodes - 1 << "\n\n"
            << summary.table() << "\n"
            << summary.digest_line();
  if (!unrendered.empty()) {
    std::cerr << "note: " << counted(static_cast<long long>(unrendered.size()), "chosen step was", "chosen steps were")
              << " not reached (the episode ended first), e.g. "
              << unrendered.front() << "\n";
  }
  return 0;
}

int keys_command(const std::vector<std::string>& args) {
  ArgParser parser("swarm keys", "Lists every scenario key with what it allows and its default.");
  if (!parser.parse(args)) return 0;
  const std::string defaults = core::to_yaml(core::Scenario{});
  std::printf("%-28s %s\n", "key", "allowed");
  for (const auto& [key, allowed] : core::scenario_keys()) std::printf("%-28s %s\n", key.c_str(), allowed.c_str());
  std::printf("\nDefaults (docs/model.md):\n%s", defaults.c_str());
  return 0;
}

}  // namespace swarm::cli
