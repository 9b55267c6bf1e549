#include "cli/compare.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "cli/summary.hpp"

namespace swarm::cli {

namespace {


std::string fixed(double value, int decimals, bool sign = false) {
  char text[64];
  std::snprintf(text, sizeof text, sign ? "%+.*f" : "%.*f", decimals, value);
  return text;
}

std::string bracket(const core::Interval& interval, int decimals, bool sign = false) {
  return "[" + fixed(interval.low, decimals, sign) + ", " + fixed(interval.high, decimals, sign) + "]";
}

std::string seeds_text(const ComparisonSetting& setting) {
  return std::to_string(setting.first_seed) + ".." + std::to_string(setting.first_seed + setting.episodes - 1);
}

std::vector<double> values_of(const PolicyEpisodes& policy, const CompareMetric& metric) {
  std::vector<double> values;
  values.reserve(policy.episodes.size());
  for (const auto& episode : policy.episodes) values.push_back(metric.of(episode.metrics, policy));
  return values;
}

// The values an episode has: precision and the first false claim's step are
// NaN in an episode without a claim or without a false one, and left out.
std::vector<double> present(const std::vector<double>& values) {
  std::vector<double> kept;
  kept.reserve(values.size());
  for (double v : values)
    if (!std::isnan(v)) kept.push_back(v);
  return kept;
}

// NaN, n = 0: no episode has the figure.
core::Interval no_interval() {
  const double nan = std::nan("");
  core::Interval none;
  none.mean = none.low = none.high = nan;
  none.n = 0;
  return none;
}

core::Interval interval_of(const std::vector<double>& values, const CompareMetric& metric) {
  if (!metric.rate) {
    const auto kept = present(values);
    return kept.empty() ? no_interval() : core::mean_interval(kept);
  }
  std::size_t successes = 0;
  for (double v : values) successes += v > 0.5 ? 1 : 0;
  return core::wilson_interval(successes, values.size());
}

void check_paired(const std::vector<PolicyEpisodes>& policies) {
  if (policies.empty()) throw std::invalid_argument("a comparison needs at least one policy");
  const auto& first = policies.front();
  if (first.episodes.empty()) throw std::invalid_argument("policy '" + first.spec + "' has no episodes");
  for (const auto& policy : policies) {
    if (policy.episodes.size() != first.episodes.size())
      throw std::invalid_argument("policy '" + policy.spec + "' has " + std::to_string(policy.episodes.size()) +
                                  " episodes, '" + first.spec + "' " + std::to_string(first.episodes.size()));
    for (std::size_t i = 0; i < policy.episodes.size(); ++i)
      if (policy.episodes[i].seed != first.episodes[i].seed)
        throw std::invalid_argument("policy '" + policy.spec + "' played seed " +
                                    std::to_string(policy.episodes[i].seed) + " where '" + first.spec + "' played " +
                                    std::to_string(first.episodes[i].seed) + ": the episodes are not paired");
  }
}

std::string interval_json(const core::Interval& interval) {
  if (std::isnan(interval.mean)) return "null";  // no episode has the figure
  std::ostringstream out;
  out.precision(17);
  out << "{\"mean\":" << interval.mean << ",\"low\":" << interval.low << ",\"high\":" << interval.high
      << ",\"n\":" << interval.n << "}";
  return out.str();
}

}  // namespace

std::string policy_letter(std::size_t index) {
  std::string name;
  for (std::size_t i = index + 1; i > 0; i = (i - 1) / 26) name.insert(name.begin(), static_cast<char>('A' + (i - 1) % 26));
  return name;
}

std::size_t policy_index(const std::string& letters) {
  if (letters.empty()) return SIZE_MAX;
  std::size_t number = 0;
  for (char c : letters) {
    if (c < 'A' || c > 'Z') return SIZE_MAX;
    number = number * 26 + static_cast<std::size_t>(c - 'A' + 1);
  }
  return number - 1;
}

const std::vector<CompareMetric>& compare_metrics() {
  static const std::vector<CompareMetric> metrics = {
      {"return", "return", 1, false, [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return m.episode_return; }},
      {"success", "success rate", 3, true,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return m.success ? 1.0 : 0.0; }},
      {"verified", "targets found", 2, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return double(m.verified); }},
      {"length", "length", 1, false, [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return double(m.length); }},
      {"false_claims", "false claims", 1, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return double(m.false_claims); }},
      {"task_return", "task return", 1, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes& p) {
         return p.reward.verify * m.verified - p.reward.step * m.length;
       }},
      {"blocked_steps", "blocked UAV-steps", 1, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return double(m.blocked_steps); }},
      {"precision", "precision", 3, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return sim::claim_precision(m); }},
      {"first_false_claim", "first false claim", 1, false,
       [](const sim::EpisodeMetrics& m, const PolicyEpisodes&) { return sim::first_false_claim_step(m); }},
  };
  return metrics;
}

std::vector<std::vector<MetricResult>> compare(const std::vector<PolicyEpisodes>& policies) {
  check_paired(policies);
  const auto& metrics = compare_metrics();
  std::vector<std::vector<MetricResult>> results(policies.size(), std::vector<MetricResult>(metrics.size()));
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    const auto baseline = values_of(policies.front(), metrics[m]);
    for (std::size_t p = 0; p < policies.size(); ++p) {
      const auto values = values_of(policies[p], metrics[m]);
      results[p][m].value = interval_of(values, metrics[m]);
      if (p == 0) continue;
      // Paired over the seeds on which both policies have the figure.
      std::vector<double> base, treated;
      for (std::size_t e = 0; e < values.size(); ++e)
        if (!std::isnan(baseline[e]) && !std::isnan(values[e])) base.push_back(baseline[e]), treated.push_back(values[e]);
      results[p][m].difference = base.empty() ? no_interval() : core::paired_difference(base, treated);
      results[p][m].has_difference = true;
    }
  }
  return results;
}

std::string comparison_table(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                             const std::vector<std::vector<MetricResult>>& results) {
  std::ostringstream out;
  out << "scenario " << setting.scenario << "  overrides " << (setting.overrides.empty() ? "none" : joined(setting.overrides, " "))
      << "  " << counted(setting.episodes, "episode") << "  seeds " << seeds_text(setting) << " (every policy the same)\n\n";
  for (std::size_t p = 0; p < policies.size(); ++p)
    out << "  " << policy_letter(p) << "  " << policies[p].spec
        << (policies[p].overrides.empty() ? "" : "  with " + joined(policies[p].overrides, " ")) << "\n     "
        << policies[p].description << "\n";
  out << "\n95% intervals: Student's t for means, Wilson's for the success rate; differences paired by seed.\n"
         "task return: w_v·targets found − c_s·length, the reward terms every feature set shares.\n";
  const auto& metrics = compare_metrics();
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    char line[256];
    std::snprintf(line, sizeof line, "%-16s %12s  %-26s %s", metrics[m].label, "mean", "95% interval",
                  policies.size() > 1 ? ("− " + policy_letter(0) + ", paired").c_str() : "");
    std::string header = line;
    header.erase(header.find_last_not_of(' ') + 1);
    out << "\n" << header << "\n";
    for (std::size_t p = 0; p < policies.size(); ++p) {
      const auto& r = results[p][m];
      const int d = metrics[m].decimals;
      std::string difference;
      // A figure no episode (or no pair of episodes) has: a dash.
      if (r.has_difference)
        difference = std::isnan(r.difference.mean) ? "—" : fixed(r.difference.mean, d, true) + " " + bracket(r.difference, d, true);
      const bool none = std::isnan(r.value.mean);
      std::snprintf(line, sizeof line, "  %-14s %12s  %-26s %s", policy_letter(p).c_str(),
                    none ? "—" : fixed(r.value.mean, d).c_str(), none ? "" : bracket(r.value, d).c_str(),
                    difference.c_str());
      std::string text = line;
      text.erase(text.find_last_not_of(' ') + 1);
      out << text << "\n";
    }
  }
  return out.str();
}

std::string comparison_json(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                            const std::vector<std::vector<MetricResult>>& results) {
  std::ostringstream out;
  out << "{\"scenario\":" << json_string(setting.scenario) << ",\"overrides\":[";
  for (std::size_t i = 0; i < setting.overrides.size(); ++i) out << (i ? "," : "") << json_string(setting.overrides[i]);
  out << "],\"first_seed\":" << setting.first_seed << ",\"episodes\":" << setting.episodes
      << ",\"interval\":\"95%: Student's t for means, Wilson's for success; differences paired by seed against the "
         "first policy\",\"policies\":[";
  const auto& metrics = compare_metrics();
  for (std::size_t p = 0; p < policies.size(); ++p) {
    out << (p ? "," : "") << "{\"label\":\"" << policy_letter(p) << "\",\"spec\":" << json_string(policies[p].spec)
        << ",\"overrides\":[";
    for (std::size_t i = 0; i < policies[p].overrides.size(); ++i)
      out << (i ? "," : "") << json_string(policies[p].overrides[i]);
    out << "],\"description\":" << json_string(policies[p].description) << ",\"metrics\":{";
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      out << (m ? "," : "") << "\"" << metrics[m].key << "\":" << interval_json(results[p][m].value);
    }
    out << "},\"difference\":";
    if (p == 0) {
      out << "null";
    } else {
      out << "{";
      for (std::size_t m = 0; m < metrics.size(); ++m)
        out << (m ? "," : "") << "\"" << metrics[m].key << "\":" << interval_json(results[p][m].difference);
      out << "}";
    }
    out << ",\"episodes\":[";
    for (std::size_t e = 0; e < policies[p].episodes.size(); ++e)
      out << (e ? "," : "") << episode_json(policies[p].episodes[e], EpisodeJson::kComparison);
    out << "]}";
  }
  out << "]}\n";
  return out.str();
}

std::string comparison_csv(const ComparisonSetting& setting, const std::vector<PolicyEpisodes>& policies,
                           const std::vector<std::vector<MetricResult>>& results) {
  std::ostringstream out;
  out.precision(10);
  out << "label,policy,metric,n,mean,low,high,difference,difference_low,difference_high,scenario,overrides,seeds,"
         "policy_overrides\n";
  const auto& metrics = compare_metrics();
  for (std::size_t p = 0; p < policies.size(); ++p) {
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const auto& r = results[p][m];
      out << policy_letter(p) << "," << csv_field(policies[p].spec) << "," << metrics[m].key << "," << r.value.n << ","
          << r.value.mean << "," << r.value.low << "," << r.value.high << ",";
      if (r.has_difference) out << r.difference.mean << "," << r.difference.low << "," << r.difference.high;
      else out << ",,";
      out << "," << csv_field(setting.scenario) << "," << csv_field(joined(setting.overrides, ";")) << ","
          << seeds_text(setting) << "," << csv_field(joined(policies[p].overrides, ";")) << "\n";
    }
  }
  return out.str();
}

std::string step_curves_csv(const std::vector<PolicyEpisodes>& policies,
                            const std::vector<std::vector<std::vector<StepPoint>>>& curves, int horizon) {
  if (curves.size() != policies.size()) throw std::invalid_argument("step curves: one set per policy expected");
  std::ostringstream out;
  out.precision(10);
  out << "label,policy,t,n,return,return_low,return_high,success,success_low,success_high,verified,verified_low,"
         "verified_high\n";
  for (std::size_t p = 0; p < policies.size(); ++p) {
    for (const auto& episode : curves[p])
      if (episode.size() != static_cast<std::size_t>(horizon) + 1)
        throw std::invalid_argument("step curves: an episode of policy '" + policies[p].spec + "' has " +
                                    std::to_string(episode.size()) + " points, not horizon + 1");
    std::vector<double> returns(curves[p].size()), verified(curves[p].size());
    for (int t = 1; t <= horizon; ++t) {
      std::size_t successes = 0;
      for (std::size_t e = 0; e < curves[p].size(); ++e) {
        const StepPoint& point = curves[p][e][static_cast<std::size_t>(t)];
        returns[e] = point.episode_return;
        verified[e] = point.verified;
        successes += point.success ? 1 : 0;
      }
      const auto r = core::mean_interval(returns), v = core::mean_interval(verified);
      const auto s = core::wilson_interval(successes, curves[p].size());
      out << policy_letter(p) << "," << csv_field(policies[p].spec) << "," << t << "," << r.n << "," << r.mean << "," << r.low
          << "," << r.high << "," << s.mean << "," << s.low << "," << s.high << "," << v.mean << "," << v.low << ","
          << v.high << "\n";
    }
  }
  return out.str();
}

}  // namespace swarm::cli
