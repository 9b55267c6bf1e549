// Experiment manifests: parsing with clear errors before anything runs, the
// jobs they make, what counts as done (so a rerun skips it), and Table 5's
// IQR and AUC on hand-computed curves.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli/experiment.hpp"
#include "cli/experiment_report.hpp"
#include "cli/slurm.hpp"
#include "core/stats.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
namespace ex = swarm::cli::experiment;

namespace {

// A manifest file in a scratch folder, removed with the object.
struct ScratchManifest {
  fs::path dir;
  std::string path;
  explicit ScratchManifest(const std::string& text, const std::string& name = "m") {
    dir = fs::temp_directory_path() / ("swarm_experiment_test_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    path = (dir / (name + ".yaml")).string();
    std::ofstream(path) << text;
  }
  ~ScratchManifest() { fs::remove_all(dir); }
};

const std::string kScenario = SWARM_SOURCE_DIR "/scenarios/tiny.yaml";

std::string manifest_text(const std::string& out) {
  return "name: small\nout: " + out +
         "\ntrainings:\n"
         "  - {id: mappo, algo: mappo, scenario: " + kScenario + ", features: aoi_ds, seeds: [0, 3], steps: 4096,\n"
         "     options: {lr-anneal: 4096, no-time-left: true}}\n"
         "evaluations:\n"
         "  - {id: main, scenario: " + kScenario + ", episodes: 20, seed: 100, policies: [greedy, mappo]}\n"
         "  - {id: radius, scenario: " + kScenario + ", policies: [random, mappo@3],\n"
         "     sweep: {key: sensor.radius, values: [1, 2]}}\n";
}

std::string error_of(const std::string& text) {
  ScratchManifest m(text, "bad");
  try {
    ex::load_manifest(m.path);
  } catch (const ex::ManifestError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("Quantiles, IQR and the normalised AUC by hand", "[experiment][stats]") {
  using swarm::core::quantile;
  CHECK(quantile({4, 1, 3, 2}, 0.25) == Approx(1.75));
  CHECK(quantile({4, 1, 3, 2}, 0.75) == Approx(3.25));
  CHECK(quantile({5}, 0.5) == 5);
  CHECK(swarm::core::interquartile_range({1, 2, 3, 4}) == Approx(1.5));
  // Trapezoids (2+4)/2·1 + (4+4)/2·2 = 11 over the last step 4.
  CHECK(swarm::core::normalised_auc({1, 2, 4}, {2, 4, 4}) == Approx(2.75));
  CHECK_THROWS(swarm::core::normalised_auc({1, 1}, {2, 3}));
  CHECK_THROWS(swarm::core::quantile({}, 0.5));
}

TEST_CASE("Table 5 over seeds: IQR of the final 10%, AUC of the mean curve", "[experiment][stats]") {
  // Two seeds over steps 10..100; the final 10% holds steps ≥ 90: 8, 10 and 12, 14.
  ex::Curve a, b;
  for (int s = 1; s <= 10; ++s) {
    a.emplace_back(10.0 * s, s < 9 ? 0.0 : (s == 9 ? 8.0 : 10.0));
    b.emplace_back(10.0 * s, s < 9 ? 2.0 : (s == 9 ? 12.0 : 14.0));
  }
  const auto c = ex::convergence({a, b});
  CHECK(c.seeds == 2);
  CHECK(c.iqr == Approx(swarm::core::interquartile_range({8, 10, 12, 14})));  // 3
  CHECK(c.iqr == Approx(3.0));
  // Mean curve: 1 up to step 80, 10 at 90, 12 at 100: area 70·1 + (1+10)/2·10 + (10+12)/2·10 = 235, over 100.
  CHECK(c.auc == Approx(2.35));
}

TEST_CASE("Paired p-values and the corrections for many comparisons, by hand", "[experiment][stats]") {
  // Differences {2, −1, 5}: mean 2, s = 3, se = √3, t = 1.1547 on 2 df:
  // P(|T| < t) = t / √(t² + 2) = 0.632456, so p = 0.367544.
  const auto d = swarm::core::paired_difference({10, 20, 30}, {12, 19, 35});
  CHECK(swarm::core::paired_p_value(d) == Approx(0.367544).epsilon(1e-5));
  // 200 pairs (df 199): d = 0.1 ± 0.05 half-width, t = 0.1 / (0.05 / t95(199)) = 3.9439.
  swarm::core::Interval wide{0.1, 0.05, 0.15, 200};
  CHECK(swarm::core::paired_p_value(wide) == Approx(1.11035e-4).epsilon(1e-4));  // scipy: 1.110353e-4
  CHECK(swarm::core::paired_p_value({0.0, 0.0, 0.0, 10}) == 1.0);
  CHECK(swarm::core::paired_p_value({0.5, 0.5, 0.5, 10}) == 0.0);
  CHECK(std::isnan(swarm::core::paired_p_value({1.0, 1.0, 1.0, 1})));
  // Sorted 0.01, 0.02, 0.03, 0.04: Holm 4·0.01, then max(·, 3·0.02), 2·0.03 → 0.06, 0.06; BH 0.04 each.
  const std::vector<double> p = {0.03, 0.01, 0.04, 0.02};
  const auto holm = swarm::core::holm_adjusted(p), bh = swarm::core::benjamini_hochberg_adjusted(p);
  const double holm_expected[] = {0.06, 0.04, 0.06, 0.06};
  for (int i = 0; i < 4; ++i) {
    CHECK(holm[i] == Approx(holm_expected[i]));
    CHECK(bh[i] == Approx(0.04));
  }
  const auto with_gap = swarm::core::holm_adjusted({0.01, std::nan(""), 0.02});
  CHECK(with_gap[0] == Approx(0.02));
  CHECK(std::isnan(with_gap[1]));
  const auto step_up = swarm::core::benjamini_hochberg_adjusted({0.001, 0.2, 0.21});
  CHECK(step_up[0] == Approx(0.003));
  CHECK(step_up[1] == Approx(0.21));
}

TEST_CASE("A policy's learner and training seed from its label", "[experiment][seeds]") {
  std::string learner, seed;
  REQUIRE(swarm::cli::experiment::learner_of("aoi_ds_mappo@3", learner, seed));
  CHECK((learner == "aoi_ds_mappo" && seed == "3"));
  REQUIRE(swarm::cli::experiment::learner_of("mappo@0/4096", learner, seed));
  CHECK((learner == "mappo/4096" && seed == "0"));
  CHECK_FALSE(swarm::cli::experiment::learner_of("least-visited", learner, seed));
  CHECK_FALSE(swarm::cli::experiment::learner_of("torch:policies/trained/a@b.pt", learner, seed));
  CHECK_FALSE(swarm::cli::experiment::learner_of("@1", learner, seed));
}

TEST_CASE("The Pareto front of success against false claims, by hand", "[experiment][claims]") {
  using swarm::cli::experiment::pareto_front;
  // (success, false claims): B dominates A (more success, fewer false claims);
  // C trades success for precision; D equals B (neither dominates: both kept);
  // E has C's false claims with less success.
  const std::vector<bool> front = pareto_front({{0.5, 40}, {0.9, 30}, {0.6, 5}, {0.9, 30}, {0.4, 5}, {1.0, 90}});
  CHECK(front == std::vector<bool>{false, true, true, true, false, true});
  CHECK(pareto_front({}).empty());
  CHECK(pareto_front({{0.0, 0.0}}) == std::vector<bool>{true});
}

TEST_CASE("A manifest's jobs: one training per seed, evaluations after what they play", "[experiment]") {
  ScratchManifest m(manifest_text((fs::temp_directory_path() / "swarm_experiment_out").string()));
  const auto manifest = ex::load_manifest(m.path);
  CHECK(manifest.name == "small");
  const auto jobs = ex::jobs_of(manifest, 1);
  REQUIRE(jobs.size() == 5);
  CHECK(jobs[0].id == "train/mappo/seed0");
  CHECK(jobs[1].id == "train/mappo/seed3");
  CHECK(jobs[2].id == "eval/main");
  CHECK(jobs[2].needs == std::vector<std::string>{"train/mappo/seed0", "train/mappo/seed3"});
  REQUIRE(jobs[2].policies.size() == 3);
  CHECK(jobs[2].policies[1].label == "mappo@0");
  CHECK(jobs[2].policies[1].spec == "torch:" + manifest.out + "/train/mappo/seed0");
  CHECK(jobs[3].id == "eval/radius/1");
  CHECK(jobs[3].needs == std::vector<std::string>{"train/mappo/seed3"});
  const auto& args = jobs[0].args;
  CHECK(std::find(args.begin(), args.end(), "--lr-anneal") != args.end());
  CHECK(std::find(args.begin(), args.end(), "--no-time-left") != args.end());
  CHECK(std::find(args.begin(), args.end(), "--resume") == args.end());
  CHECK(std::find(jobs[4].args.begin(), jobs[4].args.end(), "sensor.radius=2") != jobs[4].args.end());
  // A trained policy plays with its training's belief model and features (B and C: mappo@0, mappo@3).
  const auto& eval_args = jobs[2].args;
  CHECK(std::find(eval_args.begin(), eval_args.end(), "B:belief.model=ds") != eval_args.end());
  CHECK(std::find(eval_args.begin(), eval_args.end(), "B:belief.observed=ground") != eval_args.end());
  CHECK(std::find(eval_args.begin(), eval_args.end(), "C:features.aoi_weighting=true") != eval_args.end());
  CHECK(std::find(eval_args.begin(), eval_args.end(), "A:belief.model=ds") == eval_args.end());  // greedy: the scenario's
  CHECK_THROWS_WITH(ex::find_job(jobs, "train/ppo/seed0"), Contains("no job 'train/ppo/seed0'; the manifest's jobs:"));
}

TEST_CASE("A numbered checkpoint of a training: the first at or after the steps named", "[experiment]") {
  const fs::path out = fs::temp_directory_path() / "swarm_experiment_checkpoints";
  fs::remove_all(out);
  ScratchManifest m("name: small\nout: " + out.string() +
                        "\ntrainings:\n"
                        "  - {id: mappo, algo: mappo, scenario: " + kScenario + ", seeds: [0, 3], steps: 4096}\n"
                        "evaluations:\n"
                        "  - {id: budgets, scenario: " + kScenario + ", policies: [mappo@3/1000, mappo/2048, mappo@3]}\n",
                    "checkpoints");
  const auto jobs = ex::jobs_of(ex::load_manifest(m.path), 1);
  REQUIRE(jobs.size() == 3);
  const auto& policies = jobs[2].policies;
  REQUIRE(policies.size() == 4);  // mappo/2048 is both seeds
  CHECK(policies[0].label == "mappo@3/1000");
  CHECK(policies[0].at_steps == 1000);
  CHECK(policies[1].label == "mappo@0/2048");
  CHECK(policies[2].label == "mappo@3/2048");
  CHECK(policies[3].label == "mappo@3");
  CHECK(policies[3].at_steps == 0);
  CHECK(jobs[2].needs ==
        std::vector<std::string>{"train/mappo/seed3", "train/mappo/seed0", "train/mappo/seed3", "train/mappo/seed3"});
  const std::string run = out.string() + "/train/mappo/seed3";
  CHECK(ex::resolved_spec(policies[3]) == "torch:" + run);  // the final checkpoint: the run's folder
  CHECK_THROWS_WITH(ex::resolved_spec(policies[0]),
                    Contains("policy 'mappo@3/1000': " + run + " has no numbered checkpoint at or after 1000 env steps "
                             "(it has none;"));
  fs::create_directories(run);
  for (const char* name : {"checkpoint-000001024.pt", "checkpoint-000000512.pt", "checkpoint-000002560.pt",
                           "checkpoint.pt", "checkpoint-x.pt"})
    std::ofstream(run + "/" + name) << "x";
  CHECK(ex::resolved_spec(policies[0]) == "torch:" + run + "/checkpoint-000001024.pt");
  CHECK(ex::resolved_spec(policies[2]) == "torch:" + run + "/checkpoint-000002560.pt");
  ex::PolicyEntry late = policies[0];
  late.at_steps = 4096;
  CHECK_THROWS_WITH(ex::resolved_spec(late), Contains("it has checkpoint-000000512.pt, checkpoint-000001024.pt, "
                                                      "checkpoint-000002560.pt;"));
  fs::remove_all(out);
}

TEST_CASE("What is done is skipped, what was interrupted resumes", "[experiment]") {
  const fs::path out = fs::temp_directory_path() / "swarm_experiment_state";
  fs::remove_all(out);
  ScratchManifest m(manifest_text(out.string()), "state");
  const auto manifest = ex::load_manifest(m.path);
  const auto jobs = ex::jobs_of(manifest, 1);
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kPending);
  fs::create_directories(jobs[0].out);
  std::ofstream(jobs[0].out + "/checkpoint.pt") << "x";
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kPartial);  // run_job adds --resume
  // Done by the manifest's recipe, whatever --threads it ran with.
  std::ofstream(jobs[0].out + "/done.txt") << "swarm train --algo mappo --scenario " << kScenario
                                            << " --seed 0 --steps 4096 --out " << jobs[0].out
                                            << " --threads 7 --quiet --features aoi_ds --lr-anneal 4096"
                                               " --no-time-left\n";
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kDone);
  // An evaluation is done once its CSV and its episodes' JSON (which the
  // analyses read) are in place; a .partial one does not count.
  fs::create_directories(fs::path(jobs[2].out).parent_path());
  std::ofstream(jobs[2].out + ".csv.partial") << "label";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kPending);
  std::ofstream(jobs[2].out + ".csv") << "label";
  std::ofstream(jobs[2].out + ".recipe.txt") << ex::recipe_of(jobs[2]) << "\n";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kPending);  // its JSON gone: run again
  std::ofstream(jobs[2].out + ".json") << "{}";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kDone);
  // A done job runs nothing (the executable does not even exist).
  CHECK(ex::run_job(manifest, jobs[0], "/nonexistent/swarm") == 0);
  // One whose trainings are not done refuses to start.
  CHECK_THROWS_WITH(ex::run_job(manifest, jobs[3], "/nonexistent/swarm"), Contains("needs train/mappo/seed3"));
  fs::remove_all(out);
}

TEST_CASE("A job made by another recipe is stale: evaluations rerun, trainings are refused", "[experiment]") {
  const fs::path out = fs::temp_directory_path() / "swarm_experiment_stale";
  fs::remove_all(out);
  ScratchManifest m(manifest_text(out.string()), "stale");
  const auto jobs = ex::jobs_of(ex::load_manifest(m.path), 1);
  // The recipe leaves out --threads and names a numbered checkpoint by its steps.
  CHECK(ex::recipe_of(jobs[0]).find("--threads") == std::string::npos);
  CHECK_THAT(ex::recipe_of(jobs[0]), Contains("--seed 0 --steps 4096 --out " + jobs[0].out + " --quiet"));
  ScratchManifest edited(manifest_text(out.string()) +
                             "  - {id: late, scenario: " + kScenario + ", policies: [greedy, mappo/2048]}\n",
                         "stale_edited");
  const auto late = ex::find_job(ex::jobs_of(ex::load_manifest(edited.path), 1), "eval/late");
  CHECK_THAT(ex::recipe_of(late), Contains("--policy torch:" + jobs[0].out + "/2048 --policy torch:" + jobs[1].out + "/2048 --policy-set"));
  // An evaluation's recipe names the recipes of the trainings it plays: one
  // retrained by an edited entry makes it stale.
  CHECK_THAT(ex::recipe_of(jobs[2]), Contains(" [playing: " + ex::recipe_of(jobs[0]) + "]"));
  // An interrupted training whose start record is another recipe is stale, not resumed.
  fs::create_directories(jobs[0].out);
  std::ofstream(jobs[0].out + "/checkpoint.pt") << "x";
  std::ofstream(jobs[0].out + "/recipe.txt") << ex::recipe_of(jobs[1]) << "\n";
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kStale);
  CHECK_THAT(ex::stale_reason(jobs[0]), Contains("--seed 3"));
  std::ofstream(jobs[0].out + "/recipe.txt") << ex::recipe_of(jobs[0]) << "\n";
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kPartial);
  // A training finished by an edited entry (another budget) is stale, and run_job refuses it.
  std::ofstream(jobs[0].out + "/done.txt") << "swarm train --algo mappo --steps 8192\n";
  CHECK(ex::state_of(jobs[0]) == ex::JobState::kStale);
  // Where the recipes part (the fifth word), from three words before to four after.
  CHECK_THAT(ex::stale_reason(jobs[0]), Contains("made by:  … train --algo mappo --steps 8192\n"));
  CHECK_THAT(ex::stale_reason(jobs[0]), Contains("manifest: … train --algo mappo --scenario " + kScenario + " --seed 0 …"));
  CHECK_THROWS_WITH(ex::run_job(ex::load_manifest(m.path), jobs[0], "/nonexistent/swarm"),
                    Contains("Move or delete " + jobs[0].out));
  // An evaluation whose CSV has no record, or another one, is stale (and runs again).
  fs::create_directories(fs::path(jobs[2].out).parent_path());
  std::ofstream(jobs[2].out + ".csv") << "label";
  std::ofstream(jobs[2].out + ".json") << "{}";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kStale);
  CHECK_THAT(ex::stale_reason(jobs[2]), Contains("eval/main has no record of its recipe (an older swarm made it)"));
  std::ofstream(jobs[2].out + ".recipe.txt") << ex::recipe_of(jobs[3]) << "\n";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kStale);
  std::ofstream(jobs[2].out + ".recipe.txt") << ex::recipe_of(jobs[2]) << "\n";
  CHECK(ex::state_of(jobs[2]) == ex::JobState::kDone);
  fs::remove_all(out);
}

TEST_CASE("Bad manifests are refused before anything runs, saying what is allowed", "[experiment][errors]") {
  const std::string t = "trainings:\n  - {id: a, algo: mappo, scenario: " + kScenario + ", steps: 100";
  CHECK_THAT(error_of(t + ", stepz: 3}\n"), Contains("bad.yaml:2: unknown key 'stepz' in trainings[0]; allowed: id, algo"));
  CHECK_THAT(error_of("trainings:\n  - {id: a, algo: dqn, scenario: " + kScenario + ", steps: 100}\n"),
             Contains("'dqn' is not a learner; allowed: ppo, mappo, qmix"));
  CHECK_THAT(error_of("trainings:\n  - {id: a, algo: ppo, scenario: nowhere.yaml, steps: 100}\n"),
             Contains("scenario of trainings[0]: cannot read scenario file 'nowhere.yaml'"));
  CHECK_THAT(error_of(t + ", features: full}\n"), Contains("'full' is not a feature preset; allowed: aoi_ds"));
  CHECK_THAT(error_of(t + ", seeds: [1, x]}\n"), Contains("seed 'x' in trainings[0]; allowed: non-negative integers"));
  CHECK_THAT(error_of(t + ", options: {warp: 9}}\n"), Contains("unknown option 'warp' in trainings[0]; allowed:"));
  CHECK_THAT(error_of(t + ", set: [sensor.p_hti=0.5]}\n"), Contains("did you mean 'sensor.p_hit'"));
  CHECK_THAT(error_of(t + "}\n  - {id: a, algo: ppo, scenario: " + kScenario + ", steps: 1}\n"),
             Contains("id 'a' is given twice"));
  CHECK_THAT(error_of(t + "}\nevaluations:\n  - {id: e, scenario: " + kScenario + ", policies: [greedy, b]}\n"),
             Contains("unknown policy 'b'; allowed: least-visited"));
  CHECK_THAT(error_of(t + "}\nevaluations:\n  - {id: e, scenario: " + kScenario + ", policies: [a@7]}\n"),
             Contains("policy 'a@7': training 'a' has no seed 7"));
  for (const std::string checkpoint : {"a/0", "a@0/101", "a/", "a/1e5", "a@0/-5"})
    CHECK_THAT(error_of(t + "}\nevaluations:\n  - {id: e, scenario: " + kScenario + ", policies: [" + checkpoint + "]}\n"),
               Contains("policy '" + checkpoint + "': after '/' comes the env steps of one of the training's numbered "
                        "checkpoints, 1 to its 100 steps"));
  CHECK_THAT(error_of(t + "}\nevaluations:\n  - {id: e, scenario: " + kScenario +
                      ", policies: [greedy], sweep: {key: sensor.radius, values: [1, -1]}}\n"),
             Contains("sweep sensor.radius=-1"));
  CHECK_THAT(error_of("name: x\n"), Contains("has neither trainings nor evaluations"));
  CHECK_THAT(error_of("trainings: [\n"), Contains("not valid YAML"));
  CHECK_THROWS_WITH(ex::load_manifest("/nonexistent/m.yaml"), Contains("no manifest '/nonexistent/m.yaml'"));
}

TEST_CASE("Slurm gets the jobs not done in waves, each after the one it needs", "[experiment][slurm]") {
  using swarm::cli::experiment::Job;
  std::vector<Job> jobs(5);
  jobs[0].id = "train/a/seed0";
  jobs[1].id = "train/a/seed1";
  jobs[2].id = "eval/main";
  jobs[2].needs = {"train/a/seed0", "train/a/seed1"};
  jobs[3].id = "eval/baselines";  // needs nothing: the first wave
  jobs[4].id = "eval/late";
  jobs[4].needs = {"eval/main"};
  const auto waves = swarm::cli::slurm_waves(jobs, {"train/a/seed0"});
  REQUIRE(waves.size() == 3);
  const auto ids = [](const std::vector<const Job*>& wave) {
    std::vector<std::string> out;
    for (const Job* job : wave) out.push_back(job->id);
    return out;
  };
  CHECK(ids(waves[0]) == std::vector<std::string>{"train/a/seed1", "eval/baselines"});
  CHECK(ids(waves[1]) == std::vector<std::string>{"eval/main"});
  CHECK(ids(waves[2]) == std::vector<std::string>{"eval/late"});
  // Everything done: nothing to submit.
  CHECK(swarm::cli::slurm_waves(jobs, {"train/a/seed0", "train/a/seed1", "eval/main", "eval/baselines", "eval/late"})
            .empty());
}
