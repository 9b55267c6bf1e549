#include "cli/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <functional>

#include "core/digest.hpp"

namespace swarm::cli {

Statistic summarise(const std::vector<double>& values) {
  Statistic s;
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double squares = 0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  // Sample standard deviation; 0 for a single episode.
  s.std = values.size() > 1 ? std::sqrt(squares / static_cast<double>(values.size() - 1)) : 0.0;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

namespace {

using Metric = std::function<double(const sim::EpisodeMetrics&)>;

std::string row(const char* label, const std::vector<policies::EpisodeResult>& results, const Metric& metric,
                int decimals) {
  std::vector<double> values;
  for (const auto& r : results) values.push_back(metric(r.metrics));
  const Statistic s = summarise(values);
  char line[160];
  std::snprintf(line, sizeof line, "%-22s %12.*f %12.*f %12.*f %12.*f\n", label, decimals, s.mean, decimals, s.std,
                decimals, s.min, decimals, s.max);
  return line;
}

}  // namespace

std::string summary_table(const std::vector<policies::EpisodeResult>& results) {
  char header[160];
  std::snprintf(header, sizeof header, "%-22s %12s %12s %12s %12s\n", "metric", "mean", "std", "min", "max");
  std::string out = header;
  out += row("return", results, [](const auto& m) { return m.episode_return; }, 2);
  out += row("success rate", results, [](const auto& m) { return m.success ? 1.0 : 0.0; }, 3);
  out += row("targets verified", results, [](const auto& m) { return double(m.verified); }, 2);
  out += row("length", results, [](const auto& m) { return double(m.length); }, 2);
  out += row("false claims", results, [](const auto& m) { return double(m.false_claims); }, 2);
  out += row("blocked UAV-steps", results, [](const auto& m) { return double(m.blocked_steps); }, 2);
  out += row("peak AoI (steps)", results, [](const auto& m) { return double(m.peak_freshness); }, 2);
  out += row("mean AoI (steps)", results, [](const auto& m) { return m.mean_freshness; }, 3);
  out += row("records buffered", results, [](const auto& m) { return double(m.records_buffered); }, 1);
  out += row("records synchronised", results, [](const auto& m) { return double(m.records_synced); }, 1);
  out += row("records dropped", results, [](const auto& m) { return double(m.records_dropped); }, 1);
  out += row("conflict events", results, [](const auto& m) { return double(m.conflicts); }, 2);
  return out;
}

std::string episode_json(const policies::EpisodeResult& r) {
  const auto& m = r.metrics;
  char line[640];
  std::snprintf(line, sizeof line,
                "\"seed\":%llu,\"return\":%.17g,\"success\":%s,\"verified\":%d,\"length\":%d,\"false_claims\":%d,"
                "\"blocked_steps\":%lld,\"peak_aoi\":%d,\"mean_aoi\":%.17g,\"records_buffered\":%lld,"
                "\"records_synced\":%lld,\"records_dropped\":%lld,\"conflicts\":%lld,\"digest\":\"%s\"",
                static_cast<unsigned long long>(r.seed), m.episode_return, m.success ? "true" : "false", m.verified,
                m.length, m.false_claims, m.blocked_steps, m.peak_freshness, m.mean_freshness, m.records_buffered,
                m.records_synced, m.records_dropped, m.conflicts, core::to_hex(r.digest).c_str());
  return std::string("{") + line + "}";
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

std::string combined_digest(const std::vector<policies::EpisodeResult>& results) {
  if (results.size() == 1) return core::to_hex(results.front().digest);
  core::Digest digest;
  for (const auto& r : results) digest.add(r.digest);
  return core::to_hex(digest.value());
}

std::string digest_line(const std::vector<policies::EpisodeResult>& results) {
  return "digest " + combined_digest(results) +
         (results.size() == 1 ? "  (trajectory and final belief map)\n" : "  (of every episode's digest, in seed order)\n");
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
