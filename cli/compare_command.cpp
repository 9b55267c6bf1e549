// `swarm compare`: every policy on the same seeds, with 95% intervals and
// paired differences against the first (cli/compare.hpp).
#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/compare.hpp"
#include "cli/progress.hpp"
#include "cli/render.hpp"
#include "policies/policy.hpp"

namespace swarm::cli {

namespace {

struct CompareOptions {
  std::string scenario_path, episodes = "200", seed, json, csv, jobs = "1", steps_csv, figure_dir, figure_steps;
  std::vector<std::string> policies, overrides, policy_sets;
  bool quiet = false;
};

// --policy-set A:KEY=VALUE, one list per policy (A the first, B the second, …).
std::vector<std::vector<std::string>> policy_overrides(const std::vector<std::string>& given, std::size_t count) {
  std::vector<std::vector<std::string>> out(count);
  for (const auto& text : given) {
    const auto colon = text.find(':');
    const std::size_t index = colon == std::string::npos ? SIZE_MAX : policy_index(text.substr(0, colon));
    if (index >= count)
      throw UsageError("--policy-set " + text + ": expected LETTER:KEY=VALUE with LETTER one of the policies, A to " +
                       policy_letter(count - 1));
    out[index].push_back(text.substr(colon + 1));
  }
  return out;
}

// Episodes are played in chunks, each on a worker's own environment and team,
// so the results do not depend on --jobs.
constexpr std::size_t kChunk = 10;

struct Chunk {
  std::size_t policy, first, count;
};

// --figure: each policy's first episode pictured at these steps.
struct FigureRequest {
  std::string dir;
  std::vector<int> steps;
  std::string scenario_path;
};

class EpisodeRunner {
 public:
  // `curves`, when given, receives every episode's StepPoint after each step;
  // `figures`, when given, pictures each policy's first episode.
  EpisodeRunner(const std::vector<core::Scenario>& scenarios, std::vector<PolicyEpisodes>& policies,
                std::uint64_t first_seed, std::vector<std::vector<std::vector<StepPoint>>>* curves = nullptr,
                const FigureRequest* figures = nullptr)
      : scenarios_(scenarios), policies_(policies), first_seed_(first_seed), curves_(curves), figures_(figures) {
    for (std::size_t p = 0; p < policies.size(); ++p)
      for (std::size_t first = 0; first < policies[p].episodes.size(); first += kChunk)
        chunks_.push_back({p, first, std::min(kChunk, policies[p].episodes.size() - first)});
  }

  void run(std::size_t workers, ProgressBar& progress) {
    std::vector<std::thread> threads;
    for (std::size_t w = 0; w < workers; ++w) threads.emplace_back([this] { work(); });
    long long total = 0;
    for (const auto& c : chunks_) total += static_cast<long long>(c.count);
    while (finished_workers_.load() < workers) {
      progress.update(done_.load());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& t : threads) t.join();
    progress.update(total);
    progress.finish();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  void work() {
    try {
      std::map<std::size_t, std::unique_ptr<sim::Env>> envs;
      std::map<std::size_t, std::vector<std::unique_ptr<policies::Policy>>> teams;
      for (std::size_t next; (next = next_chunk_++) < chunks_.size() && !failed_.load();) {
        const Chunk& chunk = chunks_[next];
        const core::Scenario& scenario = scenarios_[chunk.policy];
        auto& env = envs[chunk.policy];
        if (!env) env = std::make_unique<sim::Env>(scenario);
        auto& team = teams[chunk.policy];
        if (team.empty()) team = policies::make_team(policies_[chunk.policy].spec, scenario);
        for (std::size_t i = chunk.first; i < chunk.first + chunk.count; ++i) {
          std::vector<StepPoint>* points = curves_ ? &(*curves_)[chunk.policy][i] : nullptr;
          if (points) points->assign(static_cast<std::size_t>(scenario.horizon) + 1, StepPoint{});
          std::unique_ptr<FigureSheet> sheet;
          if (figures_ && i == 0)
            sheet = std::make_unique<FigureSheet>(figures_->steps, policies_[chunk.policy].spec + " on " +
                                                                       figures_->scenario_path + ", seed " +
                                                                       std::to_string(first_seed_),
                                                  scenario.belief_model == core::BeliefModel::kBayes);
          policies::StepObserver observer;
          if (points || sheet)
            observer = [points, &sheet](const sim::Env& e) {
              if (sheet) sheet->observe(e);
              if (!points) return;
              const auto& m = e.metrics();
              (*points)[static_cast<std::size_t>(e.time())] = {m.episode_return, double(m.verified), m.success};
            };
          policies_[chunk.policy].episodes[i] = policies::run_episode(*env, team, first_seed_ + i, observer);
          if (sheet) sheet->finish(*env);
          if (sheet) sheet->write(figures_->dir + "/figure_" + policy_letter(chunk.policy) + ".png");
          if (points) {  // an episode that ended early keeps its final values for every later step budget
            const auto length = static_cast<std::size_t>(policies_[chunk.policy].episodes[i].metrics.length);
            for (std::size_t t = length + 1; t < points->size(); ++t) (*points)[t] = (*points)[length];
          }
          ++done_;
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
      failed_ = true;
    }
    ++finished_workers_;
  }

  const std::vector<core::Scenario>& scenarios_;
  std::vector<PolicyEpisodes>& policies_;
  std::uint64_t first_seed_;
  std::vector<std::vector<std::vector<StepPoint>>>* curves_;
  const FigureRequest* figures_;
  std::vector<Chunk> chunks_;
  std::atomic<std::size_t> next_chunk_{0}, finished_workers_{0};
  std::atomic<long long> done_{0};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr failure_;
};

void write_output(const std::string& target, const std::string& text, const char* what) {
  if (target.empty()) return;
  if (target == "-") {
    std::cout << text << std::flush;
    return;
  }
  std::ofstream file(target);
  if (!(file << text)) throw std::runtime_error(std::string("cannot write the ") + what + " to '" + target + "'");
}

}  // namespace

int compare_command(const std::vector<std::string>& args) {
  CompareOptions o;
  ArgParser parser("swarm compare <scenario.yaml> --policy A --policy B ... [options]",
                   "Plays every policy on the same seeds S, S+1, ... and prints, per policy, the mean and 95%\n"
                   "interval of return, success rate, targets found, length and false claims (Student's t;\n"
                   "Wilson's for the success rate), and each policy's difference from the first, paired by seed.");
  parser.positional("<scenario.yaml>", "the scenario file (see scenarios/)", &o.scenario_path);
  parser.repeated("--policy", "SPEC",
                  "a policy of every UAV (repeat, two or more to compare): " + std::string(policies::kPolicyNames),
                  &o.policies);
  parser.option("--episodes", "N", "episodes per policy (default 200)", &o.episodes);
  parser.option("--seed", "S", "seed of the first episode (default: the scenario's seed key)", &o.seed);
  parser.repeated("--set", "KEY=VALUE", "override a scenario key, e.g. --set zones.count=3 (repeatable)", &o.overrides);
  parser.repeated("--policy-set", "P:KEY=VALUE",
                  "override a key for policy P only (A the first --policy, B the second, ...), after the --set\n"
                  "      ones: e.g. B:features=vanilla for a policy trained without the AoI-DS features",
                  &o.policy_sets);
  parser.option("--json", "FILE", "write the comparison as one JSON object to FILE ('-': stdout, the table to stderr)",
                &o.json);
  parser.option("--csv", "FILE", "write a row per policy and metric to FILE ('-': stdout, the table to stderr)", &o.csv);
  parser.option("--steps-csv", "FILE",
                "also write, per policy and step budget t = 1 ... horizon, the return, success rate and targets\n"
                "      found so far with 95% intervals (the paper's Figure 3)",
                &o.steps_csv);
  parser.option("--figure", "DIR",
                "also picture each policy's first episode as the paper's Figure 2 (rows scene / m_T / m_U,\n"
                "      a column per --figure-steps step): DIR/figure_A.png for the first policy, and so on",
                &o.figure_dir);
  parser.option("--figure-steps", "T1,T2,...", "the steps --figure pictures (default 10,100,200)", &o.figure_steps);
  parser.option("--jobs", "N", "worker threads (default 1; the results are the same for any N)", &o.jobs);
  parser.flag("--quiet", "print no progress bar", &o.quiet);
  if (!parser.parse(args)) return 0;
  if (o.policies.empty()) throw UsageError("name at least one --policy (allowed: " + std::string(policies::kPolicyNames) + ")");
  if ((o.json == "-") + (o.csv == "-") + (o.steps_csv == "-") > 1)
    throw UsageError("only one of --json, --csv and --steps-csv can write to stdout ('-')");

  const core::Scenario scenario = core::load_scenario_file(o.scenario_path, o.overrides);
  ComparisonSetting setting;
  setting.scenario = o.scenario_path;
  setting.overrides = o.overrides;
  setting.episodes = to_unsigned("--episodes", o.episodes, 1, 10000000);
  setting.first_seed = o.seed.empty() ? scenario.seed : to_unsigned("--seed", o.seed, 0, UINT64_MAX - setting.episodes);
  const auto jobs = to_unsigned("--jobs", o.jobs, 1, 256);

  // Every policy is built and described before any episode runs, so a bad one fails at once.
  const auto own_overrides = policy_overrides(o.policy_sets, o.policies.size());
  std::vector<PolicyEpisodes> policies;
  std::vector<core::Scenario> scenarios;
  for (std::size_t p = 0; p < o.policies.size(); ++p) {
    auto overrides = o.overrides;
    overrides.insert(overrides.end(), own_overrides[p].begin(), own_overrides[p].end());
    scenarios.push_back(own_overrides[p].empty() ? scenario : core::load_scenario_file(o.scenario_path, overrides));
    policies::make_team(o.policies[p], scenarios.back());
    policies.push_back({o.policies[p], policies::describe_policy(o.policies[p]),
                        std::vector<policies::EpisodeResult>(setting.episodes), own_overrides[p],
                        scenarios.back().reward});
  }
  FigureRequest figures{o.figure_dir, {}, o.scenario_path};
  if (!o.figure_dir.empty()) {
    figures.steps = to_int_list("--figure-steps", o.figure_steps.empty() ? "10,100,200" : o.figure_steps, 1, 1000000);
    if (figures.steps.size() > 12)
      throw UsageError("--figure-steps: " + std::to_string(figures.steps.size()) + " steps; allowed: at most 12 columns");
    make_directory(o.figure_dir);
  } else if (!o.figure_steps.empty()) {
    throw UsageError("--figure-steps needs --figure DIR");
  }
  std::vector<std::vector<std::vector<StepPoint>>> curves;
  if (!o.steps_csv.empty()) {
    for (const auto& s : scenarios)
      if (s.horizon != scenario.horizon)
        throw UsageError("--steps-csv needs one horizon for every policy; a --policy-set changes it");
    curves.assign(policies.size(), std::vector<std::vector<StepPoint>>(setting.episodes));
  }
  ProgressBar progress("episodes", static_cast<long long>(setting.episodes * policies.size()), !o.quiet);
  EpisodeRunner(scenarios, policies, setting.first_seed, o.steps_csv.empty() ? nullptr : &curves,
                o.figure_dir.empty() ? nullptr : &figures)
      .run(std::min<std::size_t>(jobs, policies.size() * setting.episodes), progress);

  const auto results = compare(policies);
  const bool table_to_stderr = o.json == "-" || o.csv == "-" || o.steps_csv == "-";
  (table_to_stderr ? std::cerr : std::cout) << comparison_table(setting, policies, results);
  write_output(o.json, comparison_json(setting, policies, results), "JSON");
  write_output(o.csv, comparison_csv(setting, policies, results), "CSV");
  if (!o.steps_csv.empty()) write_output(o.steps_csv, step_curves_csv(policies, curves, scenario.horizon), "step curves");
  return 0;
}

}  // namespace swarm::cli
