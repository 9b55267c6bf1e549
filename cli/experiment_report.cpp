#include "cli/experiment_report.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "cli/compare.hpp"
#include "cli/summary.hpp"
#include "core/stats.hpp"

#ifndef SWARM_SOURCE_DIR
#define SWARM_SOURCE_DIR "."
#endif

namespace swarm::cli::experiment {

namespace {

namespace fs = std::filesystem;

// A CSV line's fields; "quoted, fields" with "" for a quote.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields{""};
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// Rows of a CSV file as maps from its header's names.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto fields = csv_fields(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

double number(const std::map<std::string, std::string>& row, const std::string& key) {
  const auto it = row.find(key);
  if (it == row.end() || it->second.empty()) return std::nan("");
  return std::strtod(it->second.c_str(), nullptr);
}

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

int digits_of(const std::string& metric) {
  if (metric == "success" || metric == "precision") return 3;
  return metric == "verified" || metric == "false_claims" ? 2 : 1;
}

struct Names {
  const char* key;
  const char* title;
};
const Names kMetrics[] = {{"return", "return"},
                          {"success", "success rate"},
                          {"verified", "targets found"},
                          {"length", "length (steps)"},
                          {"false_claims", "false claims"},
                          {"precision", "precision"},
                          {"first_false_claim", "first false claim (step)"},
                          {"task_return", "task return"},
                          {"blocked_steps", "blocked UAV-steps"}};

// An evaluation's rows for one swept value (or the only one): label → metric → row.
using Table = std::map<std::string, std::map<std::string, std::map<std::string, std::string>>>;

// Whether `job` is evaluation `e`'s comparison (or one of its swept values').
bool of_evaluation(const Job& job, const Evaluation& e) {
  return job.kind == Job::Kind::kEvaluate && (job.id == "eval/" + e.id || job.id.rfind("eval/" + e.id + "/", 0) == 0);
}

Table read_comparison(const Job& job) {
  Table table;
  // What swarm compare was given for each policy (a numbered checkpoint's file
  // is looked up once per job, not once per row).
  std::map<std::string, std::string> label_of;
  for (const auto& p : job.policies) label_of[resolved_spec(p)] = p.label;
  const auto rows = read_csv(job.out + ".csv");
  for (const auto& row : rows) {
    const std::string& spec = row.at("policy");
    const auto found = label_of.find(spec);
    table[found == label_of.end() ? spec : found->second][row.at("metric")] = row;
  }
  return table;
}

std::string interval_text(const std::map<std::string, std::string>& row, const std::string& prefix, int digits) {
  const double mean = number(row, prefix.empty() ? "mean" : prefix);
  if (std::isnan(mean)) return "";
  const std::string low = prefix.empty() ? "low" : prefix + "_low", high = prefix.empty() ? "high" : prefix + "_high";
  return fixed(mean, digits) + " [" + fixed(number(row, low), digits) + ", " + fixed(number(row, high), digits) + "]";
}

// An evaluation's paired comparisons (success and length of every policy
// against the first, at every swept value) as one family: each one's marks,
// "H" where it survives Holm–Bonferroni at 0.05, "B" where it survives
// Benjamini–Hochberg at 0.05.
class Family {
 public:
  void add(const std::string& job, const std::string& label, const std::string& metric,
           const std::map<std::string, std::string>& row) {
    core::Interval d;
    d.mean = number(row, "difference");
    d.low = number(row, "difference_low");
    d.high = number(row, "difference_high");
    const double n = number(row, "n");
    d.n = std::isnan(n) ? 0 : static_cast<std::size_t>(n);
    index_[job + "\n" + label + "\n" + metric] = p_.size();
    p_.push_back(core::paired_p_value(d));
  }
  void adjust() {
    holm_ = core::holm_adjusted(p_);
    bh_ = core::benjamini_hochberg_adjusted(p_);
  }
  std::size_t size() const {
    return static_cast<std::size_t>(std::count_if(p_.begin(), p_.end(), [](double p) { return !std::isnan(p); }));
  }
  std::string marks(const std::string& job, const std::string& label, const std::string& metric) const {
    const auto found = index_.find(job + "\n" + label + "\n" + metric);
    if (found == index_.end()) return "";
    const std::size_t i = found->second;
    const std::string marks = std::string(holm_[i] < 0.05 ? "H" : "") + (bh_[i] < 0.05 ? "B" : "");
    return marks.empty() ? "" : " " + marks;
  }

 private:
  std::map<std::string, std::size_t> index_;
  std::vector<double> p_, holm_, bh_;
};

std::string markdown_table(const Job& job, const Table& table, const Family& family) {
  std::ostringstream out;
  out << "| policy |";
  for (const auto& m : kMetrics) out << " " << m.title << " |";
  out << " success − " << job.policies.front().label << "'s | length − " << job.policies.front().label << "'s |\n|---|";
  for (std::size_t i = 0; i < std::size(kMetrics) + 2; ++i) out << "---|";
  out << "\n";
  for (const auto& p : job.policies) {
    const auto found = table.find(p.label);
    if (found == table.end()) continue;
    const auto& metrics = found->second;
    out << "| " << p.label << " |";
    for (const auto& m : kMetrics) {
      const auto row = metrics.find(m.key);
      out << " " << (row == metrics.end() ? "" : interval_text(row->second, "", digits_of(m.key))) << " |";
    }
    for (const char* key : {"success", "length"}) {
      const auto row = metrics.find(key);
      const std::string text = row == metrics.end() ? "" : interval_text(row->second, "difference", digits_of(key));
      out << " " << text << (text.empty() ? "" : family.marks(job.id, p.label, key)) << " |";
    }
    out << "\n";
  }
  return out.str();
}

Curve read_curve(const std::string& metrics_csv) {
  Curve curve;
  for (const auto& row : read_csv(metrics_csv)) {
    if (number(row, "episodes") <= 0) continue;  // no episode has ended yet: no reward to plot
    const double steps = number(row, "env_steps"), reward = number(row, "mean_return");
    if (!std::isnan(steps) && !std::isnan(reward)) curve.emplace_back(steps, reward);
  }
  return curve;
}

std::string settings_text(const Training& t) {
  std::string text = t.algo + " on " + t.scenario + (t.features.empty() ? "" : ", features " + t.features) + ", " +
                     std::to_string(t.steps) + " env steps, seeds";
  for (auto s : t.seeds) text += " " + std::to_string(s);
  for (const auto& o : t.overrides) text += ", --set " + o;
  for (const auto& [name, value] : t.options) text += ", --" + name + (value.empty() ? "" : " " + value);
  return text;
}

// The job's per-step CSV with the manifest's labels in place of compare's letters.
void write_step_curves(const Job& job, const std::string& path) {
  std::ifstream in(job.out + ".steps.csv");
  if (!in) throw std::runtime_error("cannot read " + job.out + ".steps.csv");
  std::ofstream out(path);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    const std::string letter = line.substr(0, comma);
    const std::size_t index = policy_index(letter);
    const std::string label = index < job.policies.size() ? job.policies[index].label : letter;
    out << csv_field(label) << line.substr(comma) << "\n";
  }
}

// Runs `command`; what it prints (Markdown) goes into the README. A command
// that cannot start or fails is named on stderr, and returns 1.
int run_into_readme(const std::string& command, std::ostream& readme) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    std::fprintf(stderr, "swarm experiment report: cannot run %s\n", command.c_str());
    return 1;
  }
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    std::fprintf(stderr, "swarm experiment report: %s failed (status %d)\n", command.c_str(), status);
    return 1;
  }
  readme << text;
  return 0;
}

// The manifest's analysis script, run on the results and the jobs' outputs;
// what it prints closes the README.
int run_analysis(const Manifest& m, const std::string& dir, std::ostringstream& readme) {
  return run_into_readme("/usr/bin/python3 '" + m.analysis + "' '" + dir + "' '" + m.out + "'", readme);
}

// A script of the project's scripts/: beside the sources swarm was built
// from, else from where the command runs.
std::string project_script(const std::string& name) {
  const std::string beside_sources = std::string(SWARM_SOURCE_DIR) + "/scripts/" + name;
  return fs::exists(beside_sources) ? beside_sources : "scripts/" + name;
}

int draw_figures(const std::string& dir, bool evaluation_figures) {
  const std::string script = project_script("plot_experiment.py");
  if (!fs::exists(script)) {
    std::fprintf(stderr, "swarm experiment report: no scripts/plot_experiment.py here or in %s; figures not drawn\n",
                 SWARM_SOURCE_DIR);
    return 1;
  }
  const std::string command =
      "/usr/bin/python3 '" + script + "' '" + dir + "'" + (evaluation_figures ? "" : " --no-evaluations");
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::fprintf(stderr, "swarm experiment report: %s failed (python3-matplotlib installed?)\n", command.c_str());
    return 1;
  }
  return 0;
}

// Copies an evaluation's Figure 2 pictures (compare --figure) into the report
// as <stem>_<label>.png and shows them in its README.
void copy_figures(const Job& job, std::uint64_t seed, const std::string& dir, const std::string& stem,
                  std::ostream& readme) {
  if (job.figure_steps.empty()) return;
  for (std::size_t p = 0; p < job.policies.size(); ++p) {
    const std::string from = job.out + "_figures/figure_" + policy_letter(p) + ".png";
    std::string label = job.policies[p].label;
    for (char& c : label)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '@') c = '_';
    const std::string name = stem + "_" + label + ".png";
    std::error_code error;
    fs::copy_file(from, dir + "/" + name, fs::copy_options::overwrite_existing, error);
    if (error) throw std::runtime_error("cannot copy " + from + " into the report: " + error.message());
    readme << "**" << job.policies[p].label << "**, its first episode (seed " << seed
           << "): ![" << job.policies[p].label << "](" << name << ")\n\n";
  }
}

}  // namespace

Convergence convergence(const std::vector<Curve>& curves) {
  Convergence c;
  c.seeds = curves.size();
  std::vector<double> final_rewards;
  std::size_t shortest = SIZE_MAX;
  for (const auto& curve : curves) {
    if (curve.empty()) throw std::invalid_argument("convergence: a run has no reward curve");
    const double total = curve.back().first;
    for (const auto& [steps, reward] : curve)
      if (steps >= 0.9 * total) final_rewards.push_back(reward);
    shortest = std::min(shortest, curve.size());
  }
  if (curves.empty()) throw std::invalid_argument("convergence: no runs");
  c.iqr = core::interquartile_range(final_rewards);
  std::vector<double> steps, mean;
  for (std::size_t i = 0; i < shortest; ++i) {
    double sum = 0;
    for (const auto& curve : curves) sum += curve[i].second;
    steps.push_back(curves.front()[i].first);
    mean.push_back(sum / static_cast<double>(curves.size()));
  }
  c.auc = shortest >= 2 ? core::normalised_auc(steps, mean) : mean.front();
  return c;
}

std::vector<bool> pareto_front(const std::vector<TradeOff>& settings) {
  std::vector<bool> front(settings.size(), true);
  for (std::size_t i = 0; i < settings.size(); ++i)
    for (std::size_t j = 0; j < settings.size() && front[i]; ++j) {
      const auto& a = settings[i];
      const auto& b = settings[j];
      const bool dominated = b.success >= a.success && b.false_claims <= a.false_claims &&
                             (b.success > a.success || b.false_claims < a.false_claims);
      if (dominated) front[i] = false;
    }
  return front;
}

namespace {

// pareto.csv and the README's table of the front: every setting's success and
// false claims per episode (means, 95% intervals) and precision.
void write_pareto(const Manifest& m, const std::vector<Job>& jobs, const std::string& dir, std::ostream& readme) {
  struct Point {
    std::string evaluation, sweep_value, label;
    std::map<std::string, std::map<std::string, std::string>> metrics;
  };
  std::vector<Point> points;
  for (const auto& e : m.evaluations)
    for (const auto& job : jobs) {
      if (!of_evaluation(job, e)) continue;
      const Table table = read_comparison(job);
      for (const auto& p : job.policies) {
        const auto found = table.find(p.label);
        if (found != table.end() && found->second.count("success") && found->second.count("false_claims"))
          points.push_back({e.id, job.sweep_value, p.label, found->second});
      }
    }
  std::vector<TradeOff> trade_offs;
  for (const auto& p : points)
    trade_offs.push_back({number(p.metrics.at("success"), "mean"), number(p.metrics.at("false_claims"), "mean")});
  const auto front = pareto_front(trade_offs);
  std::ofstream csv(dir + "/pareto.csv");
  csv << "evaluation,value,label,success,success_low,success_high,false_claims,false_claims_low,false_claims_high,"
         "precision,front\n";
  readme << "## Success against false claims\n\nOne point per setting (evaluation, swept value, policy): the success "
            "rate against the false claims an episode, 95% intervals; the Pareto front (no other setting has at "
            "least the success with at most the false claims) in `pareto.csv`, drawn in `pareto.png`. On the "
            "front:\n\n| evaluation | value | policy | success | false claims / episode | precision |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const auto& s = p.metrics.at("success");
    const auto& f = p.metrics.at("false_claims");
    const auto precision = p.metrics.find("precision");
    const std::string prec = precision == p.metrics.end() ? "" : precision->second.at("mean");
    csv << p.evaluation << "," << csv_field(p.sweep_value) << "," << p.label << "," << s.at("mean") << "," << s.at("low")
        << "," << s.at("high") << "," << f.at("mean") << "," << f.at("low") << "," << f.at("high") << "," << prec << ","
        << (front[i] ? 1 : 0) << "\n";
    if (front[i])
      readme << "| " << p.evaluation << " | " << p.sweep_value << " | " << p.label << " | " << interval_text(s, "", 3)
             << " | " << interval_text(f, "", 1) << " | "
             << (precision == p.metrics.end() ? "" : interval_text(precision->second, "", 3)) << " |\n";
  }
  readme << "\n![success against false claims](pareto.png)\n\n";
}

}  // namespace

// The learner and training seed of a policy labelled id@seed or
// id@seed/STEPS (learner id, or id/STEPS); false for any other label.
bool learner_of(const std::string& label, std::string& learner, std::string& seed) {
  const auto at = label.rfind('@');
  if (at == std::string::npos || at == 0) return false;
  const auto slash = label.find('/', at);
  seed = label.substr(at + 1, slash == std::string::npos ? std::string::npos : slash - at - 1);
  if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos) return false;
  learner = label.substr(0, at) + (slash == std::string::npos ? "" : label.substr(slash));
  return true;
}

namespace {

// seeds_index.csv, then scripts/seed_report.py when a learner of an
// evaluation has two or more training seeds: the report over training runs.
int report_seeds(const Manifest& m, const std::vector<Job>& jobs, const std::string& dir, std::ostream& readme) {
  std::ofstream index(dir + "/seeds_index.csv");
  index << "evaluation,value,label,learner,seed,letter,json\n";
  bool several = false;
  for (const auto& e : m.evaluations) {
    for (const auto& job : jobs) {
      if (!of_evaluation(job, e)) continue;
      std::map<std::string, int> runs;
      for (std::size_t p = 0; p < job.policies.size(); ++p) {
        std::string learner, seed;
        if (!learner_of(job.policies[p].label, learner, seed)) continue;
        several |= ++runs[learner] >= 2;
        index << e.id << "," << csv_field(job.sweep_value) << "," << csv_field(job.policies[p].label) << ","
              << csv_field(learner) << "," << seed << "," << policy_letter(p) << ","
              << csv_field(job.out + ".json") << "\n";  // from where the report runs, as every path
      }
    }
  }
  index.close();
  if (!several) {
    fs::remove(dir + "/seeds_index.csv");
    return 0;
  }
  return run_into_readme("/usr/bin/python3 '" + project_script("seed_report.py") + "' '" + dir + "'", readme);
}

}  // namespace

int write_report(const Manifest& m, const std::string& dir) {
  const auto jobs = jobs_of(m, 1);
  std::vector<std::string> missing;
  for (const auto& job : jobs) {
    const JobState state = state_of(job);
    if (state == JobState::kStale) missing.push_back(job.id + " (made by another recipe than the manifest's)");
    else if (state != JobState::kDone) missing.push_back(job.id);
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& id : missing) list += (list.empty() ? "" : ", ") + id;
    std::fprintf(stderr, "swarm experiment report: %zu of the jobs not done: %s (swarm experiment run %s)\n",
                 missing.size(), list.c_str(), m.path.c_str());
    return 1;
  }
  fs::create_directories(dir);
  std::ostringstream readme;
  readme << "# " << m.name << "\n\n";
  if (!m.description.empty()) readme << m.description << "\n\n";
  readme << "Made by `swarm experiment run " << m.path << "` and `swarm experiment report " << m.path
         << "`; every figure below is drawn from the CSVs beside this file. Intervals are 95%: Student's t for "
            "means, Wilson's for success rates; differences are paired by seed against the first policy.\n\n";

  // Trainings: curves and Table 5.
  if (!m.trainings.empty()) {
    std::ofstream curves(dir + "/curves.csv"), table5(dir + "/convergence.csv");
    curves << "training,seed,env_steps,mean_return,success_rate,mean_length\n";
    table5 << "training,algo,seeds,steps,iqr_final10,auc_normalised\n";
    readme << "## Trainings\n\n| training | settings | wall time (min, per seed) | IQR, final 10% | AUC / steps |\n"
              "|---|---|---|---|---|\n";
    for (const auto& t : m.trainings) {
      std::vector<Curve> runs;
      std::string minutes;
      for (auto seed : t.seeds) {
        const Job& job = find_job(jobs, "train/" + t.id + "/seed" + std::to_string(seed));
        const auto rows = read_csv(job.out + "/metrics.csv");
        for (const auto& row : rows)
          curves << t.id << "," << seed << "," << row.at("env_steps") << "," << row.at("mean_return") << ","
                 << row.at("success_rate") << "," << row.at("mean_length") << "\n";
        if (!rows.empty()) minutes += (minutes.empty() ? "" : ", ") + fixed(number(rows.back(), "wall_seconds") / 60, 1);
        runs.push_back(read_curve(job.out + "/metrics.csv"));
      }
      bool curves_ok = true;
      for (const auto& r : runs) curves_ok &= !r.empty();
      const Convergence c = curves_ok ? convergence(runs) : Convergence{std::nan(""), std::nan(""), runs.size()};
      table5 << t.id << "," << t.algo << "," << c.seeds << "," << t.steps << "," << fixed(c.iqr, 4) << ","
             << fixed(c.auc, 4) << "\n";
      readme << "| " << t.id << " | " << settings_text(t) << " | " << minutes << " | " << fixed(c.iqr, 2) << " | "
             << fixed(c.auc, 2) << " |\n";
    }
    readme << "\nIQR and AUC as the paper's Table 5 defines them: the interquartile range of the reward (mean return "
              "of the recent episodes in metrics.csv) over the final 10% of training steps, pooled across seeds; "
              "the area under the seeds' mean reward curve divided by the training steps. Curves: "
              "![training curves](curves.png)\n\n";
  }

  // Evaluations: a table each (one per swept value), one CSV each.
  for (const auto& e : m.evaluations) {
    std::ofstream csv(dir + "/" + e.id + ".csv");
    csv << "evaluation,sweep_key,value,label,policy,metric,n,mean,low,high,difference,difference_low,difference_high\n";
    readme << "## " << e.id << "\n\n" << e.scenario;
    for (const auto& o : e.overrides) readme << " --set " << o;
    readme << ", " << e.episodes << " episodes on seeds " << e.seed << ".." << e.seed + e.episodes - 1 << "\n\n";
    // Each comparison read once: its differences form the evaluation's family
    // before its tables are written with their marks.
    std::vector<std::pair<const Job*, Table>> comparisons;
    for (const auto& job : jobs)
      if (of_evaluation(job, e)) comparisons.emplace_back(&job, read_comparison(job));
    Family family;
    for (const auto& [job_ptr, table] : comparisons) {
      const Job& job = *job_ptr;
      for (std::size_t p = 1; p < job.policies.size(); ++p) {
        const auto found = table.find(job.policies[p].label);
        if (found == table.end()) continue;
        for (const char* key : {"success", "length"})
          if (found->second.count(key)) family.add(job.id, job.policies[p].label, key, found->second.at(key));
      }
    }
    family.adjust();
    if (family.size() > 1)
      readme << family.size() << " paired comparisons below (success and length against " << e.policies.front()
             << ", every row" << (e.sweep_key.empty() ? "" : " and swept value")
             << "), one family: H marks a difference that survives Holm–Bonferroni at 0.05 (is there any effect), "
                "B one that survives Benjamini–Hochberg at 0.05 (a 5% rate of false discoveries).\n\n";
    for (const auto& [job_ptr, table] : comparisons) {
      const Job& job = *job_ptr;
      for (const auto& p : job.policies) {
        const auto found = table.find(p.label);
        if (found == table.end()) continue;
        for (const auto& [metric, row] : found->second)
          csv << e.id << "," << e.sweep_key << "," << csv_field(job.sweep_value) << "," << p.label << ","
              << csv_field(p.spec) << "," << metric << "," << row.at("n") << "," << row.at("mean") << ","
              << row.at("low") << "," << row.at("high") << "," << row.at("difference") << ","
              << row.at("difference_low") << "," << row.at("difference_high") << "\n";
      }
      if (!job.sweep_value.empty()) readme << "### " << e.sweep_key << " = " << job.sweep_value << "\n\n";
      readme << markdown_table(job, table, family) << "\n";
      copy_figures(job, e.seed, dir, e.id + (job.sweep_value.empty() ? "" : "_" + job.sweep_value), readme);
      if (job.per_step) write_step_curves(job, dir + "/" + e.id + (job.sweep_value.empty() ? "" : "_" + job.sweep_value) +
                                                    "_steps.csv");
    }
    if (m.evaluation_figures) readme << "![" << e.id << "](" << e.id << ".png)\n\n";
    if (e.per_step)
      readme << "Against the step budget t (the paper's Figure 3: the return, success rate and targets found an "
                "episode has reached by step t, 95% bands): ![" << e.id << " per step](" << e.id << "_steps.png)\n\n";
  }
  if (m.pareto) write_pareto(m, jobs, dir, readme);
  const int over_seeds = report_seeds(m, jobs, dir, readme);
  const int figures = draw_figures(dir, m.evaluation_figures);
  const int analysed = m.analysis.empty() ? 0 : run_analysis(m, dir, readme);
  {
    std::ofstream out(dir + "/README.md");
    out << readme.str();
  }
  std::printf("%s: report in %s (README.md, CSVs%s%s%s)\n", m.name.c_str(), dir.c_str(),
              figures == 0 ? ", figures" : "; figures NOT drawn", analysed == 0 ? "" : "; analysis FAILED",
              over_seeds == 0 ? "" : "; the report over training seeds FAILED");
  return figures != 0 ? figures : analysed != 0 ? analysed : over_seeds;
}

}  // namespace swarm::cli::experiment
