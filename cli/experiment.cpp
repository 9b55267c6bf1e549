#include "cli/experiment.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli/compare.hpp"
#include "cli/launcher.hpp"
#include "cli/summary.hpp"
#include "core/scenario.hpp"
#include "policies/policy.hpp"
#include "policies/train.hpp"

namespace swarm::cli::experiment {

namespace {

namespace fs = std::filesystem;

// `swarm train` flags a training may set under options (the others are the
// manifest's own keys). Their values are checked by swarm train itself.
const std::set<std::string> kTrainOptions = {
    "envs",  "init",         "encoder", "checkpoint-every", "time-limit", "imitate",       "lr",
    "lr-anneal", "rollout",  "epochs",  "batch",            "entropy-coef", "entropy-anneal", "gamma", "gae-lambda",
    "hidden", "max-grad-norm", "replay", "epsilon-steps",   "target-interval", "n-step"};
// Flags without a value: given as `name: true`.
const std::set<std::string> kTrainSwitches = {"no-dueling", "joint-clip", "no-time-left", "replay-by-episode",
                                              "no-double-q"};

std::string listed(const std::vector<std::string>& items) { return joined(items, ", "); }
std::string listed(const std::set<std::string>& items) { return listed(std::vector<std::string>(items.begin(), items.end())); }

// Reads one YAML mapping, refusing keys it does not know.
class Section {
 public:
  Section(const Manifest& manifest, const YAML::Node& node, std::string where)
      : manifest_(manifest), node_(node), where_(std::move(where)) {
    if (!node_.IsMap()) fail(node_, where_ + " must be a mapping of keys");
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    const auto mark = at.Mark();
    throw ManifestError(manifest_.path + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "") + ": " + message);
  }

  void allow(const std::vector<std::string>& keys) const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (std::find(keys.begin(), keys.end(), key) == keys.end())
        fail(entry.first, "unknown key '" + key + "' in " + where_ + "; allowed: " + listed(keys));
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node node(const std::string& key) const { return node_[key]; }

  std::string text(const std::string& key, const std::string& fallback = "", bool required = false) const {
    const YAML::Node value = node_[key];
    if (!value) {
      if (required) fail(node_, where_ + " lacks '" + key + "'");
      return fallback;
    }
    if (!value.IsScalar()) fail(value, "'" + key + "' in " + where_ + " must be a single value");
    return value.Scalar();
  }

  // A switch: true or false.
  bool flag(const std::string& key, bool fallback) const {
    const std::string given = text(key, fallback ? "true" : "false");
    if (given != "true" && given != "false")
      fail(node_[key], "'" + key + "' in " + where_ + " is '" + given + "'; allowed: true or false");
    return given == "true";
  }

  long long integer(const std::string& key, long long fallback, long long lo, long long hi, bool required = false) const {
    const std::string given = text(key, "", required);
    if (given.empty()) return fallback;
    std::size_t used = 0;
    long long value = 0;
    try {
      value = std::stoll(given, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != given.size() || value < lo || value > hi)
      fail(node_[key], "'" + key + "' in " + where_ + " is '" + given + "'; allowed: an integer in [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return value;
  }

  std::vector<std::string> list(const std::string& key) const {
    const YAML::Node value = node_[key];
    std::vector<std::string> out;
    if (!value) return out;
    if (value.IsScalar()) return {value.Scalar()};
    if (!value.IsSequence()) fail(value, "'" + key + "' in " + where_ + " must be a list");
    for (const auto& item : value) {
      if (!item.IsScalar()) fail(item, "every item of '" + key + "' in " + where_ + " must be a single value");
      out.push_back(item.Scalar());
    }
    return out;
  }

  const std::string& where() const { return where_; }

 private:
  const Manifest& manifest_;
  YAML::Node node_;
  std::string where_;
};

void check_id(const Section& section, const std::string& id, std::set<std::string>& seen) {
  if (id.empty() || id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
                        std::string::npos)
    section.fail(section.node("id"), "id '" + id + "' in " + section.where() +
                                         "; allowed: letters, digits, '_', '-' and '.'");
  if (!seen.insert(id).second) section.fail(section.node("id"), "id '" + id + "' is given twice");
}

// The scenario as the job will load it, so a bad file or key fails now.
void check_scenario(const Section& section, const std::string& path, std::vector<std::string> overrides,
                    const std::string& features = "") {
  if (!features.empty()) overrides.push_back("features=" + features);
  try {
    core::load_scenario_file(path, overrides);
  } catch (const std::exception& e) {
    section.fail(section.node("scenario"), "scenario of " + section.where() + ": " + e.what());
  }
}

Training read_training(const Manifest& manifest, const YAML::Node& node, std::size_t index, std::set<std::string>& ids) {
  const Section s(manifest, node, "trainings[" + std::to_string(index) + "]");
  s.allow({"id", "algo", "scenario", "features", "set", "seeds", "steps", "options"});
  Training t;
  t.id = s.text("id", "", true);
  check_id(s, t.id, ids);
  t.algo = s.text("algo", "", true);
  if (t.algo != "ppo" && t.algo != "mappo" && t.algo != "qmix")
    s.fail(s.node("algo"), "'" + t.algo + "' is not a learner; allowed: " + policies::kAlgorithms);
  t.scenario = s.text("scenario", "", true);
  t.features = s.text("features");
  if (!t.features.empty()) {
    try {
      core::features_preset(t.features);
    } catch (const std::invalid_argument&) {
      s.fail(s.node("features"), "'" + t.features + "' is not a feature preset; allowed: " + core::kFeaturePresets);
    }
  }
  t.overrides = s.list("set");
  check_scenario(s, t.scenario, t.overrides, t.features);
  if (s.has("seeds")) {
    t.seeds.clear();
    for (const auto& text : s.list("seeds")) {
      std::size_t used = 0;
      unsigned long long seed = 0;
      try {
        seed = std::stoull(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text[0] == '-')
        s.fail(s.node("seeds"), "seed '" + text + "' in " + s.where() + "; allowed: non-negative integers");
      t.seeds.push_back(seed);
    }
    if (t.seeds.empty()) s.fail(s.node("seeds"), "'seeds' in " + s.where() + " is empty");
  }
  t.steps = s.integer("steps", 0, 1, 1LL << 40, true);
  if (s.has("options")) {
    const YAML::Node options = s.node("options");
    if (!options.IsMap()) s.fail(options, "'options' in " + s.where() + " must map swarm train flags to values");
    for (const auto& entry : options) {
      const std::string name = entry.first.as<std::string>();
      const bool is_switch = kTrainSwitches.count(name) != 0;
      if (!is_switch && !kTrainOptions.count(name))
        s.fail(entry.first, "unknown option '" + name + "' in " + s.where() + "; allowed: " + listed(kTrainOptions) +
                                ", and the switches " + listed(kTrainSwitches));
      if (!entry.second.IsScalar()) s.fail(entry.second, "option '" + name + "' must be a single value");
      const std::string value = entry.second.Scalar();
      if (is_switch && value != "true" && value != "false")
        s.fail(entry.second, "switch '" + name + "' is '" + value + "'; allowed: true or false");
      if (is_switch && value == "false") continue;
      t.options.emplace_back(name, is_switch ? "" : value);
    }
  }
  return t;
}

// A training's policy as an evaluation names it: ID, ID@SEED (one seed of
// it), either followed by /STEPS (a numbered checkpoint instead of the final).
struct TrainedName {
  std::string id;
  std::string seed;   // empty: every seed
  std::string steps;  // empty: the final checkpoint
};

TrainedName parse_trained_name(const std::string& policy) {
  TrainedName name;
  const auto slash = policy.find('/');
  const std::string head = policy.substr(0, slash);
  if (slash != std::string::npos) name.steps = policy.substr(slash + 1);
  const auto at = head.find('@');
  name.id = head.substr(0, at);
  if (at != std::string::npos) name.seed = head.substr(at + 1);
  return name;
}

bool all_digits(const std::string& text, std::size_t max_length) {
  return !text.empty() && text.size() <= max_length && text.find_first_not_of("0123456789") == std::string::npos;
}

// A policy of an evaluation: a baseline, a file, or trainings of this manifest.
void check_policy(const Section& s, const Manifest& manifest, const std::string& policy) {
  const TrainedName name = parse_trained_name(policy);
  for (const auto& t : manifest.trainings) {
    if (t.id != name.id) continue;
    if (!name.seed.empty() && std::none_of(t.seeds.begin(), t.seeds.end(),
                                           [&](std::uint64_t k) { return std::to_string(k) == name.seed; }))
      s.fail(s.node("policies"), "policy '" + policy + "': training '" + name.id + "' has no seed " + name.seed);
    if (policy.find('/') != std::string::npos &&
        (!all_digits(name.steps, 12) || std::stoll(name.steps) < 1 || std::stoll(name.steps) > t.steps))
      s.fail(s.node("policies"), "policy '" + policy + "': after '/' comes the env steps of one of the training's "
                                 "numbered checkpoints, 1 to its " + std::to_string(t.steps) + " steps");
    return;
  }
  try {
    policies::resolve_policy_spec(policy);
  } catch (const std::invalid_argument& e) {
    std::vector<std::string> ids;
    for (const auto& t : manifest.trainings) ids.push_back(t.id);
    s.fail(s.node("policies"), std::string(e.what()) + ", or a training of this manifest (" +
                                   (ids.empty() ? std::string("none") : listed(ids)) +
                                   ", optionally @seed, then optionally /steps for a numbered checkpoint)");
  }
}

Evaluation read_evaluation(const Manifest& manifest, const YAML::Node& node, std::size_t index,
                           std::set<std::string>& ids) {
  const Section s(manifest, node, "evaluations[" + std::to_string(index) + "]");
  s.allow({"id", "scenario", "set", "policies", "episodes", "seed", "sweep", "per_step", "figure"});
  Evaluation e;
  e.id = s.text("id", "", true);
  check_id(s, e.id, ids);
  e.scenario = s.text("scenario", "", true);
  e.overrides = s.list("set");
  check_scenario(s, e.scenario, e.overrides);
  e.policies = s.list("policies");
  if (e.policies.empty()) s.fail(node, s.where() + " lacks 'policies'");
  for (const auto& p : e.policies) check_policy(s, manifest, p);
  e.episodes = static_cast<int>(s.integer("episodes", 200, 2, 1000000));
  e.seed = static_cast<std::uint64_t>(s.integer("seed", 0, 0, 1LL << 62));
  e.per_step = s.flag("per_step", false);
  for (const auto& step : s.list("figure")) {
    if (!all_digits(step, 7) || std::stoi(step) < 1)
      s.fail(s.node("figure"), "step '" + step + "' in " + s.where() + ".figure; allowed: steps 1, 2, …");
    e.figure_steps.push_back(std::stoi(step));
  }
  if (s.has("sweep")) {
    const Section sweep(manifest, s.node("sweep"), s.where() + ".sweep");
    sweep.allow({"key", "values"});
    e.sweep_key = sweep.text("key", "", true);
    e.sweep_values = sweep.list("values");
    if (e.sweep_values.empty()) sweep.fail(s.node("sweep"), s.where() + ".sweep lacks 'values'");
    for (const auto& value : e.sweep_values) {
      auto overrides = e.overrides;
      overrides.push_back(e.sweep_key + "=" + value);
      try {
        core::load_scenario_file(e.scenario, overrides);
      } catch (const std::exception& error) {
        sweep.fail(s.node("sweep"), s.where() + ".sweep " + e.sweep_key + "=" + value + ": " + error.what());
      }
    }
  }
  return e;
}

bool file_exists(const std::string& path) {
  std::error_code error;
  return fs::exists(path, error);
}

std::string training_folder(const Manifest& m, const std::string& id, std::uint64_t seed) {
  return m.out + "/train/" + id + "/seed" + std::to_string(seed);
}

// What a trained policy takes from its training into an evaluation: the
// belief models (the ground station's and the one its UAVs observed) and the
// five feature switches of its resolved scenario.
std::vector<std::string> trained_overrides(const Training& t) {
  auto overrides = t.overrides;
  if (!t.features.empty()) overrides.push_back("features=" + t.features);
  const core::Scenario s = core::load_scenario_file(t.scenario, overrides);
  const auto flag = [](bool on) { return std::string(on ? "true" : "false"); };
  return {"belief.model=" + std::string(core::to_string(s.belief_model)),
          "belief.observed=" + std::string(core::to_string(s.observed_belief)),
          "features.aoi_weighting=" + flag(s.features.aoi_weighting),
          "features.freshness_obs=" + flag(s.features.freshness_obs),
          "features.freshness_penalty=" + flag(s.features.freshness_penalty),
          "features.belief_obs=" + flag(s.features.belief_obs),
          "features.evidence_reward=" + flag(s.features.evidence_reward)};
}

std::vector<PolicyEntry> policy_entries(const Manifest& m, const Evaluation& e, std::vector<std::string>& needs) {
  std::vector<PolicyEntry> entries;
  for (const auto& policy : e.policies) {
    const TrainedName name = parse_trained_name(policy);
    const Training* trained = nullptr;
    for (const auto& t : m.trainings)
      if (t.id == name.id) trained = &t;
    if (!trained) {
      entries.push_back({policy, policy, {}, 0});
      continue;
    }
    for (auto seed : trained->seeds) {
      if (!name.seed.empty() && name.seed != std::to_string(seed)) continue;
      PolicyEntry entry{name.id + "@" + std::to_string(seed), "torch:" + training_folder(m, name.id, seed),
                        trained_overrides(*trained)};
      if (!name.steps.empty()) {
        entry.label += "/" + name.steps;
        entry.at_steps = std::stoll(name.steps);
      }
      entries.push_back(entry);
      needs.push_back("train/" + name.id + "/seed" + std::to_string(seed));
    }
  }
  return entries;
}

const char* const kDoneMarker = "/done.txt";

}  // namespace

Manifest load_manifest(const std::string& path) {
  Manifest m;
  m.path = path;
  if (!file_exists(path)) throw ManifestError("no manifest '" + path + "'");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ManifestError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const Section top(m, root, "the manifest");
  top.allow({"name", "description", "out", "analysis", "evaluation_figures", "pareto", "trainings", "evaluations"});
  m.name = top.text("name", fs::path(path).stem().string());
  m.description = top.text("description");
  m.out = top.text("out", "runs/experiments/" + m.name);
  m.analysis = top.text("analysis");
  m.evaluation_figures = top.flag("evaluation_figures", true);
  m.pareto = top.flag("pareto", false);
  if (!m.analysis.empty() && !file_exists(m.analysis))
    top.fail(top.node("analysis"), "analysis script '" + m.analysis + "' does not exist (paths are taken from where "
                                   "the command runs)");
  std::set<std::string> ids;
  if (top.has("trainings")) {
    if (!top.node("trainings").IsSequence()) top.fail(top.node("trainings"), "'trainings' must be a list");
    std::size_t i = 0;
    for (const auto& node : top.node("trainings")) m.trainings.push_back(read_training(m, node, i++, ids));
  }
  if (top.has("evaluations")) {
    if (!top.node("evaluations").IsSequence()) top.fail(top.node("evaluations"), "'evaluations' must be a list");
    std::size_t i = 0;
    for (const auto& node : top.node("evaluations")) m.evaluations.push_back(read_evaluation(m, node, i++, ids));
  }
  if (m.trainings.empty() && m.evaluations.empty())
    throw ManifestError(path + ": the manifest has neither trainings nor evaluations");
  return m;
}

std::string resolved_spec(const PolicyEntry& policy) {
  if (policy.at_steps <= 0) return policy.spec;
  const std::string folder = policy.spec.substr(std::string("torch:").size());
  const std::string prefix = "checkpoint-", suffix = ".pt";
  std::vector<std::string> numbered;
  std::string chosen;
  long long chosen_steps = -1;
  std::error_code error;
  for (const auto& file : fs::directory_iterator(folder, error)) {
    const std::string name = file.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (!all_digits(digits, 15)) continue;
    numbered.push_back(name);
    const long long steps = std::stoll(digits);
    if (steps >= policy.at_steps && (chosen_steps < 0 || steps < chosen_steps)) {
      chosen_steps = steps;
      chosen = name;
    }
  }
  if (chosen.empty()) {
    std::sort(numbered.begin(), numbered.end());
    throw ManifestError("policy '" + policy.label + "': " + folder + " has no numbered checkpoint at or after " +
                        std::to_string(policy.at_steps) + " env steps (it has " +
                        (numbered.empty() ? std::string("none") : listed(numbered)) +
                        "; the training's checkpoint-every option sets them)");
  }
  return "torch:" + folder + "/" + chosen;
}

std::vector<Job> jobs_of(const Manifest& m, int threads) {
  std::vector<Job> jobs;
  for (const auto& t : m.trainings) {
    for (auto seed : t.seeds) {
      Job job;
      job.kind = Job::Kind::kTrain;
      job.id = "train/" + t.id + "/seed" + std::to_string(seed);
      job.out = training_folder(m, t.id, seed);
      job.steps = t.steps;
      job.args = {"train", "--algo", t.algo, "--scenario", t.scenario, "--seed", std::to_string(seed), "--steps",
                  std::to_string(t.steps), "--out", job.out, "--threads", std::to_string(threads), "--quiet"};
      if (!t.features.empty()) job.args.insert(job.args.end(), {"--features", t.features});
      for (const auto& o : t.overrides) job.args.insert(job.args.end(), {"--set", o});
      for (const auto& [name, value] : t.options) {
        job.args.push_back("--" + name);
        if (!value.empty()) job.args.push_back(value);
      }
      jobs.push_back(job);
    }
  }
  for (const auto& e : m.evaluations) {
    const std::vector<std::string> values = e.sweep_values.empty() ? std::vector<std::string>{""} : e.sweep_values;
    for (const auto& value : values) {
      Job job;
      job.kind = Job::Kind::kEvaluate;
      job.id = "eval/" + e.id + (value.empty() ? "" : "/" + value);
      job.out = m.out + "/eval/" + e.id + (value.empty() ? "" : "/" + value);
      job.policies = policy_entries(m, e, job.needs);
      job.sweep_value = value;
      job.per_step = e.per_step;
      job.figure_steps = e.figure_steps;
      job.args = {"compare", e.scenario, "--episodes", std::to_string(e.episodes), "--seed", std::to_string(e.seed),
                  "--quiet"};
      for (const auto& p : job.policies) job.args.insert(job.args.end(), {"--policy", p.spec});
      for (std::size_t p = 0; p < job.policies.size(); ++p)
        for (const auto& o : job.policies[p].overrides)
          job.args.insert(job.args.end(), {"--policy-set", policy_letter(p) + ":" + o});
      for (const auto& o : e.overrides) job.args.insert(job.args.end(), {"--set", o});
      if (!value.empty()) job.args.insert(job.args.end(), {"--set", e.sweep_key + "=" + value});
      if (!e.figure_steps.empty()) {
        std::string steps;
        for (int t : e.figure_steps) steps += (steps.empty() ? "" : ",") + std::to_string(t);
        job.args.insert(job.args.end(), {"--figure-steps", steps});
      }
      jobs.push_back(job);
    }
  }
  // An evaluation's recipe names the recipes of the trainings it plays, so a
  // policy trained again by an edited entry makes its evaluations stale.
  for (auto& job : jobs)
    for (const auto& need : job.needs) job.needed_recipes.push_back(recipe_of(find_job(jobs, need)));
  return jobs;
}

const Job& find_job(const std::vector<Job>& jobs, const std::string& id) {
  for (const auto& job : jobs)
    if (job.id == id) return job;
  std::vector<std::string> ids;
  for (const auto& job : jobs) ids.push_back(job.id);
  throw ManifestError("no job '" + id + "'; the manifest's jobs: " + listed(ids));
}

namespace {

const char* const kRecipeSuffix = ".recipe.txt";

std::string recipe_file(const Job& job) {
  return job.kind == Job::Kind::kTrain ? job.out + kDoneMarker : job.out + kRecipeSuffix;
}

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// The line's words, --threads and its value left out, one space apart: what
// recipes are compared as (an argument's own spaces never make a job stale).
std::string normalised(const std::string& line) {
  const auto words = words_of(line);
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i] == "--threads" && i + 1 < words.size()) {
      ++i;
      continue;
    }
    out += (out.empty() ? "" : " ") + words[i];
  }
  return out;
}

// The first line of the job's record, normalised ("" if none).
std::string recorded_recipe(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return normalised(line);
}

std::string recorded_recipe(const Job& job) { return recorded_recipe(recipe_file(job)); }

// A training records its recipe when it starts, so an interrupted one edited
// since is stale too, rather than resumed under two recipes.
std::string started_file(const Job& job) { return job.out + "/recipe.txt"; }

bool write_recipe(const std::string& file, const Job& job) {
  std::ofstream out(file);
  out << recipe_of(job) << '\n';
  return static_cast<bool>(out);
}

}  // namespace

std::string recipe_of(const Job& job) {
  std::string recipe = "swarm";  // normalised below, which leaves out --threads
  for (std::size_t i = 0, k = 0; i < job.args.size(); ++i) {
    recipe += " " + job.args[i];
    if (i > 0 && job.args[i - 1] == "--policy" && k < job.policies.size()) {
      const auto steps = job.policies[k++].at_steps;
      if (steps > 0) recipe += "/" + std::to_string(steps);
    }
  }
  if (job.per_step) recipe += " --steps-csv";  // added at run time, so named here
  for (const auto& training : job.needed_recipes) recipe += " [playing: " + training + "]";
  return normalised(recipe);
}

namespace {

// Words [from, to) of `words`, with "…" where the line goes on either side.
std::string excerpt(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
  std::string out = from > 0 ? "…" : "";
  for (std::size_t i = from; i < std::min(to, words.size()); ++i) out += (out.empty() ? "" : " ") + words[i];
  return out + (to < words.size() ? " …" : "");
}

}  // namespace

std::string stale_reason(const Job& job) {
  // A training not finished was started by the recipe its start record names.
  const bool finished = job.kind != Job::Kind::kTrain || file_exists(job.out + kDoneMarker);
  const std::string recorded = finished ? recorded_recipe(job) : recorded_recipe(started_file(job));
  if (recorded.empty()) return job.id + " has no record of its recipe (an older swarm made it)";
  // Where the two command lines first part, a few words either side.
  const auto made = words_of(recorded), wanted = words_of(recipe_of(job));
  std::size_t first = 0;
  while (first < made.size() && first < wanted.size() && made[first] == wanted[first]) ++first;
  const std::size_t from = first > 3 ? first - 3 : 0;
  std::string reason = job.id + " was made by another recipe than the manifest's:\n  made by:  " +
                       excerpt(made, from, first + 4) + "\n  manifest: " + excerpt(wanted, from, first + 4);
  if (job.kind == Job::Kind::kTrain)
    reason += "\nMove or delete " + job.out + " to train it again, or restore the manifest's entry.";
  return reason;
}

JobState state_of(const Job& job) {
  // An evaluation's JSON is what the analyses read: without it the job is not done.
  const bool made = job.kind == Job::Kind::kTrain ? file_exists(job.out + kDoneMarker)
                                                  : file_exists(job.out + ".csv") && file_exists(job.out + ".json");
  if (made) return recorded_recipe(job) == recipe_of(job) ? JobState::kDone : JobState::kStale;
  if (job.kind == Job::Kind::kTrain && file_exists(job.out + "/checkpoint.pt")) {
    // A start record of another recipe: stale. None (an older swarm): it resumes.
    const std::string started = recorded_recipe(started_file(job));
    return started.empty() || started == recipe_of(job) ? JobState::kPartial : JobState::kStale;
  }
  return JobState::kPending;
}

long long steps_done(const Job& job) {
  std::ifstream in(job.out + "/metrics.csv");
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const auto comma = last.find(',');
  if (comma == std::string::npos) return 0;
  try {
    return std::stoll(last.substr(comma + 1));
  } catch (const std::exception&) {
    return 0;
  }
}

namespace {

volatile sig_atomic_t g_stop_signals = 0;
extern "C" void on_stop_signal(int) { g_stop_signals = g_stop_signals + 1; }

// Runs `swarm args…` with stdout and stderr appended to `log`; its exit code.
// A SIGINT or SIGTERM to this process (from `swarm experiment run`, or from
// whoever stops a planned job: kill, timeout, a batch scheduler) is passed on
// to the command as SIGINT, on which `swarm train` saves a checkpoint, and the
// command is waited for: a stopped job never leaves its training running on,
// orphaned, where a resumed run would train into the same folder beside it.
int run_logged(const std::string& swarm, const std::vector<std::string>& args, const std::string& log) {
  fs::create_directories(fs::path(log).parent_path());
  struct sigaction forward {};
  forward.sa_handler = on_stop_signal;
  sigemptyset(&forward.sa_mask);
  forward.sa_flags = 0;  // no SA_RESTART: the wait below returns on a signal
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &forward, &old_int);
  sigaction(SIGTERM, &forward, &old_term);
  const pid_t pid = spawn_with_output(swarm, args, log, /*with_stderr=*/true);
  int status = 0;
  sig_atomic_t forwarded = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
    if (g_stop_signals != forwarded) {
      forwarded = g_stop_signals;
      kill(pid, SIGINT);
    }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string log_path(const Manifest& m, const Job& job) {
  std::string name = job.id;
  std::replace(name.begin(), name.end(), '/', '_');
  return m.out + "/logs/" + name + ".log";
}

}  // namespace

int run_job(const Manifest& m, const Job& job, const std::string& swarm) {
  const JobState state = state_of(job);
  if (state == JobState::kDone) return 0;
  if (!job.needs.empty()) {
    const std::vector<Job> all = jobs_of(m, 1);
    for (const auto& need : job.needs)
      if (state_of(find_job(all, need)) != JobState::kDone)
        throw ManifestError("job " + job.id + " needs " + need + ", which is not done yet");
  }
  const std::string log = log_path(m, job);
  if (job.kind == Job::Kind::kTrain) {
    if (state == JobState::kStale) throw ManifestError(stale_reason(job));
    std::vector<std::string> args = job.args;
    if (state == JobState::kPartial) args.push_back("--resume");
    fs::create_directories(job.out);
    if (!write_recipe(started_file(job), job)) throw ManifestError("cannot write " + started_file(job));
    const int rc = run_logged(swarm, args, log);
    if (rc != 0) return rc;
    return write_recipe(job.out + kDoneMarker, job) ? 0 : 1;
  }
  fs::create_directories(fs::path(job.out).parent_path());
  // A stale evaluation's old results go first, so that a rerun killed midway
  // never leaves them beside the new recipe.
  fs::remove(job.out + ".csv");
  fs::remove(job.out + kRecipeSuffix);
  std::vector<std::string> args = job.args;
  // The k-th --policy is job.policies[k]; a numbered checkpoint is named now
  // that its training is done.
  for (std::size_t i = 0, k = 0; i + 1 < args.size() && k < job.policies.size(); ++i)
    if (args[i] == "--policy") args[i + 1] = resolved_spec(job.policies[k++]);
  args.insert(args.end(), {"--json", job.out + ".json.partial", "--csv", job.out + ".csv.partial"});
  if (job.per_step) args.insert(args.end(), {"--steps-csv", job.out + ".steps.csv.partial"});
  const std::string figures = job.out + "_figures";
  if (!job.figure_steps.empty()) {
    fs::remove_all(figures + ".partial");
    args.insert(args.end(), {"--figure", figures + ".partial"});
  }
  const int rc = run_logged(swarm, args, log);
  if (rc != 0) return rc;
  if (!job.figure_steps.empty()) {
    fs::remove_all(figures);
    fs::rename(figures + ".partial", figures);
  }
  // The recipe, then the CSV last: it is what marks the evaluation done.
  fs::rename(job.out + ".json.partial", job.out + ".json");
  if (job.per_step) fs::rename(job.out + ".steps.csv.partial", job.out + ".steps.csv");
  if (!write_recipe(job.out + kRecipeSuffix, job)) throw ManifestError("cannot write " + job.out + kRecipeSuffix);
  fs::rename(job.out + ".csv.partial", job.out + ".csv");
  return 0;
}

std::string job_command(const Manifest& m, const Job& job, const std::string& swarm, int threads) {
  return swarm + " experiment job " + m.path + " " + job.id +
         (job.kind == Job::Kind::kTrain ? " --threads " + std::to_string(threads) : "");
}

}  // namespace swarm::cli::experiment
