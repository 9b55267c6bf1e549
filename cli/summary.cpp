#include "cli/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <iterator>
#include <stdexcept>


namespace swarm::cli {

void RunningStatistic::add(double value) {
  ++count_;
  sum_ += value;
  const double delta = value - running_mean_;
  running_mean_ += delta / static_cast<double>(count_);
  squared_deviations_ += delta * (value - running_mean_);
  min_ = count_ == 1 ? value : std::min(min_, value);
  max_ = count_ == 1 ? value : std::max(max_, value);
}

Statistic RunningStatistic::value() const {
  Statistic s;
  if (count_ == 0) return s;
  s.mean = sum_ / static_cast<double>(count_);
  // Sample standard deviation; 0 for a single value.
  s.std = count_ > 1 ? std::sqrt(std::max(0.0, squared_deviations_) / static_cast<double>(count_ - 1)) : 0.0;
  s.min = min_;
  s.max = max_;
  return s;
}

namespace {

struct MetricRow {
  const char* label;
  double (*metric)(const sim::EpisodeMetrics&);
  int decimals;
  bool channel = false;  // a figure of link.*: shown only when some episode has it
};

// The rows of the summary table, in order.
const MetricRow kMetricRows[] = {
    {"return", [](const sim::EpisodeMetrics& m) { return m.episode_return; }, 2},
    {"success rate", [](const sim::EpisodeMetrics& m) { return m.success ? 1.0 : 0.0; }, 3},
    {"targets verified", [](const sim::EpisodeMetrics& m) { return double(m.verified); }, 2},
    {"length", [](const sim::EpisodeMetrics& m) { return double(m.length); }, 2},
    {"false claims", [](const sim::EpisodeMetrics& m) { return double(m.false_claims); }, 2},
    // Over the episodes that claimed anything / made a false claim (NaN: left out).
    {"precision", [](const sim::EpisodeMetrics& m) { return claim_precision(m); }, 3},
    {"first false claim", [](const sim::EpisodeMetrics& m) { return first_false_claim_step(m); }, 2},
    {"blocked UAV-steps", [](const sim::EpisodeMetrics& m) { return double(m.blocked_steps); }, 2},
    {"peak AoI (steps)", [](const sim::EpisodeMetrics& m) { return double(m.peak_freshness); }, 2},
    {"mean AoI (steps)", [](const sim::EpisodeMetrics& m) { return m.mean_freshness; }, 3},
    {"records buffered", [](const sim::EpisodeMetrics& m) { return double(m.records_buffered); }, 1},
    {"records synchronised", [](const sim::EpisodeMetrics& m) { return double(m.records_synced); }, 1},
    {"records dropped", [](const sim::EpisodeMetrics& m) { return double(m.records_dropped); }, 1},
    {"conflict events", [](const sim::EpisodeMetrics& m) { return double(m.conflicts); }, 2},
    {"outage UAV-steps", [](const sim::EpisodeMetrics& m) { return double(m.outage_steps); }, 2, true},
    {"records delayed", [](const sim::EpisodeMetrics& m) { return double(m.records_delayed); }, 1, true},
    {"delay (steps)",
     [](const sim::EpisodeMetrics& m) { return m.records_delayed > 0 ? double(m.delay_steps) / double(m.records_delayed) : 0.0; },
     2, true},
};

}  // namespace

EpisodeSummary::EpisodeSummary() : metrics_(std::size(kMetricRows)) {}

void EpisodeSummary::add(const policies::EpisodeResult& result) {
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const double value = kMetricRows[i].metric(result.metrics);
    if (!std::isnan(value)) metrics_[i].add(value);  // a figure the episode does not have
  }
  if (episodes_ == 0) first_digest_ = result.digest;
  combined_.add(result.digest);
  ++episodes_;
}

std::string EpisodeSummary::table() const {
  char line[160];
  std::snprintf(line, sizeof line, "%-22s %12s %12s %12s %12s\n", "metric", "mean", "std", "min", "max");
  std::string out = line;
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const Statistic s = metrics_[i].value();
    if (kMetricRows[i].channel && s.max == 0) continue;
    const int d = kMetricRows[i].decimals;
    std::snprintf(line, sizeof line, "%-22s %12.*f %12.*f %12.*f %12.*f\n", kMetricRows[i].label, d, s.mean, d, s.std,
                  d, s.min, d, s.max);
    out += line;
  }
  return out;
}

std::string EpisodeSummary::digest() const {
  return core::to_hex(episodes_ == 1 ? first_digest_ : combined_.value());
}

std::string EpisodeSummary::digest_line() const {
  return "digest " + digest() +
         (episodes_ == 1 ? "  (trajectory and final belief map)\n" : "  (of every episode's digest, in seed order)\n");
}

// [a,b,…]
std::string json_integers(const std::vector<int>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? "," : "") + std::to_string(values[i]);
  return out + "]";
}

// Moving targets' tracks: ,"targets":{"starts":[cell…],"moves":[[t,target,cell]…]}; "" for static ones.
std::string targets_json(const policies::EpisodeResult& r) {
  if (r.target_starts.empty()) return "";
  std::string out = ",\"targets\":{\"starts\":" + json_integers(r.target_starts) + ",\"moves\":[";
  for (std::size_t i = 0; i < r.target_moves.size(); ++i) {
    const auto& move = r.target_moves[i];
    out += (i ? "," : "") + json_integers({move.t, move.target, move.cell});
  }
  return out + "]}";
}

// ,"reliability":[w…] with reliability.discount; "" without.
std::string reliability_json(const policies::EpisodeResult& r) {
  if (r.reliability.empty()) return "";
  std::string out = ",\"reliability\":[";
  char number[32];
  for (std::size_t k = 0; k < r.reliability.size(); ++k) {
    std::snprintf(number, sizeof number, "%.17g", r.reliability[k]);
    out += (k ? "," : "") + std::string(number);
  }
  return out + "]";
}

// ,"claims":[[t,cell,observed,target]…]: every claim in the order judged, its
// observation step and the target it verified (-1: a false claim).
std::string claims_json(const policies::EpisodeResult& r) {
  std::string out = ",\"claims\":[";
  for (std::size_t i = 0; i < r.claims.size(); ++i) {
    const auto& c = r.claims[i];
    out += (i ? "," : "") + json_integers({c.t, c.cell, c.observed, c.target});
  }
  return out + "]";
}

std::string episode_json(const policies::EpisodeResult& r, EpisodeJson kind) {
  const auto& m = r.metrics;
  char line[800];
  std::snprintf(line, sizeof line,
                "\"seed\":%llu,\"return\":%.17g,\"success\":%s,\"verified\":%d,\"length\":%d,\"false_claims\":%d,"
                "\"first_false_claim\":%d,\"false_claims_exceeded\":%s,"
                "\"blocked_steps\":%lld,\"peak_aoi\":%d,\"mean_aoi\":%.17g,\"records_buffered\":%lld,"
                "\"records_synced\":%lld,\"records_dropped\":%lld,\"conflicts\":%lld,\"outage_steps\":%lld,"
                "\"records_delayed\":%lld,\"delay_steps\":%lld,\"digest\":\"%s\"",
                static_cast<unsigned long long>(r.seed), m.episode_return, m.success ? "true" : "false", m.verified,
                m.length, m.false_claims, m.first_false_claim, m.false_claims_exceeded ? "true" : "false", m.blocked_steps, m.peak_freshness, m.mean_freshness, m.records_buffered,
                m.records_synced, m.records_dropped, m.conflicts, m.outage_steps, m.records_delayed, m.delay_steps,
                core::to_hex(r.digest).c_str());
  return std::string("{") + line + reliability_json(r) +
         (kind == EpisodeJson::kEpisode ? targets_json(r) + claims_json(r)
                                        : ",\"verified_at\":" + json_integers(r.verified_at)) +
         "}";
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string run_context_json(const RunContext& context) {
  std::string out = "\"scenario\":" + json_string(context.scenario) + ",\"overrides\":[";
  for (std::size_t i = 0; i < context.overrides.size(); ++i) out += (i ? "," : "") + json_string(context.overrides[i]);
  return out + "],\"policy\":" + json_string(context.policy);
}

std::string counted(long long n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural.empty() ? singular + "s" : plural);
}

JsonLines::JsonLines(const std::string& target, const RunContext& context) : context_(run_context_json(context)) {
  if (target == "-") {
    out_ = &std::cout;
  } else if (!target.empty()) {
    file_.open(target);
    if (!file_) throw std::runtime_error("cannot write '" + target + "': " + std::strerror(errno));
    out_ = &file_;
  }
}

void JsonLines::write(const policies::EpisodeResult& result, const std::string& extra) {
  if (!out_) return;
  const std::string episode = episode_json(result);
  *out_ << '{' << context_ << ',' << episode.substr(1, episode.size() - 2) << (extra.empty() ? "" : ",") << extra
        << "}\n";
}

void JsonLines::flush() {
  if (out_) out_->flush();
}

}  // namespace swarm::cli
