#include "core/scenario.hpp"

#include "core/field.hpp"
#include "core/json.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <unistd.h>

namespace swarm::core {

const char* const kFeaturePresets = "aoi_ds, no_aoi, no_belief, vanilla";

const char* to_string(Downlink downlink) {
  return downlink == Downlink::kGated ? "gated" : "ideal";
}

const char* to_string(TargetMotion motion) {
  switch (motion) {
    case TargetMotion::kRandomWalk: return "random_walk";
    case TargetMotion::kDrift: return "drift";
    case TargetMotion::kEvasive: return "evasive";
    case TargetMotion::kStatic: break;
  }
  return "static";
}

const char* to_string(BeliefModel model) { return model == BeliefModel::kBayes ? "bayes" : "ds"; }

const char* to_string(BeliefAgeing ageing) { return ageing == BeliefAgeing::kMotion ? "motion" : "decay"; }

const char* to_string(FreshnessRule rule) {
  return rule == FreshnessRule::kMotion ? "motion" : rule == FreshnessRule::kPropagate ? "propagate" : "exponential";
}

const char* to_string(RangeModel model) {
  switch (model) {
    case RangeModel::kThreshold: return "threshold";
    case RangeModel::kRayleigh: return "rayleigh";
    case RangeModel::kNone: break;
  }
  return "none";
}

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kFalseAlarm: return "false_alarm";
    case FaultKind::kStuck: return "stuck";
    case FaultKind::kDead: break;
  }
  return "dead";
}

const char* to_string(BufferDrop drop) { return drop == BufferDrop::kNewest ? "newest" : "oldest"; }
const char* to_string(BeliefPrediction prediction) { return prediction == BeliefPrediction::kMotion ? "motion" : "none"; }
const char* to_string(ClaimJudge judge) { return judge == ClaimJudge::kObserved ? "observed" : "now"; }
const char* to_string(ClaimWhere where) { return where == ClaimWhere::kFused ? "fused" : "covered"; }

const char* to_string(ObservedBelief observed) { return observed == ObservedBelief::kBayes ? "bayes" : "ground"; }

Features features_preset(const std::string& name) {
  // Columns of docs/model.md §7.
  if (name == "aoi_ds") return Features{true, true, true, true, true};
  if (name == "no_aoi") return Features{false, false, false, true, true};
  if (name == "no_belief") return Features{true, true, true, false, false};
  if (name == "vanilla") return Features{false, false, false, false, false};
  throw std::invalid_argument("unknown feature preset '" + name + "'; allowed: " + kFeaturePresets);
}

namespace {

// One scalar from the YAML tree (or from a --set override).
struct Leaf {
  std::string key;
  std::string text;
  std::string where;  // "file:line" or "--set"
};

[[noreturn]] void fail(const Leaf& leaf, const std::string& problem, const std::string& allowed) {
  throw ScenarioError(leaf.where + ": key '" + leaf.key + "': " + problem + "; allowed: " + allowed);
}

std::string format_number(double value) {
  char text[32];
  // Whole numbers as written in a scenario: 20, 250, not 2e+01.
  if (std::isfinite(value) && value == std::trunc(value) && std::fabs(value) < 1e15) {
    std::snprintf(text, sizeof text, "%.0f", value);
    return text;
  }
  std::snprintf(text, sizeof text, "%.17g", value);
  // Prefer the shortest text that reads back exactly.
  for (int precision = 1; precision < 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, value);
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return text;
}

bool parse_integer(const std::string& text, long long& out) {
  if (text.empty()) return false;
  std::size_t start = (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (start == text.size()) return false;
  for (std::size_t i = start; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  errno = 0;
  out = std::strtoll(text.c_str(), nullptr, 10);
  return errno == 0;
}

bool parse_unsigned(const std::string& text, unsigned long long& out) {
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  errno = 0;
  out = std::strtoull(text.c_str(), nullptr, 10);
  return errno == 0;
}

bool parse_real(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(out);
}

bool parse_bool(const std::string& text, bool& out) {
  if (text == "true" || text == "True" || text == "TRUE") return out = true, true;
  if (text == "false" || text == "False" || text == "FALSE") return out = false, true;
  return false;
}

struct FieldSpec {
  std::string key;
  std::string allowed;
  std::function<void(Scenario&, const Leaf&)> apply;
  std::function<std::string(const Scenario&)> show;
};

template <class Get>
FieldSpec integer_field(std::string key, Get get, long long lo, long long hi) {
  std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return {key, allowed,
          [get, lo, hi, allowed](Scenario& s, const Leaf& leaf) {
            long long value = 0;
            if (!parse_integer(leaf.text, value)) {
              const bool digits = leaf.text.find_first_not_of("+-0123456789") == std::string::npos && !leaf.text.empty();
              fail(leaf, digits ? "value " + leaf.text + " is out of range" : "'" + leaf.text + "' is not an integer",
                   allowed);
            }
            if (value < lo || value > hi) fail(leaf, "value " + leaf.text + " is out of range", allowed);
            get(s) = static_cast<std::remove_reference_t<decltype(get(s))>>(value);
          },
          [get](const Scenario& s) { return std::to_string(get(const_cast<Scenario&>(s))); }};
}

FieldSpec seed_field() {
  const std::string allowed = "an integer in [0, 18446744073709551615]";
  return {"seed", allowed,
          [allowed](Scenario& s, const Leaf& leaf) {
            unsigned long long value = 0;
            if (!parse_unsigned(leaf.text, value)) {
              const bool digits = !leaf.text.empty() && leaf.text.find_first_not_of("0123456789") == std::string::npos;
              fail(leaf, digits ? "value " + leaf.text + " is out of range" : "'" + leaf.text + "' is not a non-negative integer",
                   allowed);
            }
            s.seed = value;
          },
          [](const Scenario& s) { return std::to_string(s.seed); }};
}

// A finite real in [lo, hi]; lo_open excludes lo itself.
template <class Get>
FieldSpec real_field(std::string key, Get get, double lo, double hi, bool lo_open = false) {
  std::string allowed = "a number in " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
                        (std::isinf(hi) ? std::string("inf)") : format_number(hi) + "]");
  return {key, allowed,
          [get, lo, hi, lo_open, allowed](Scenario& s, const Leaf& leaf) {
            double value = 0;
            if (!parse_real(leaf.text, value)) fail(leaf, "'" + leaf.text + "' is not a finite number", allowed);
            if (value < lo || (lo_open && value == lo) || value > hi)
              fail(leaf, "value " + leaf.text + " is out of range", allowed);
            get(s) = value;
          },
          [get](const Scenario& s) { return format_number(get(const_cast<Scenario&>(s))); }};
}

// One of a few names, each a value of an enum. `what` names the kind, with its
// article, in an error ("'x' is not <what>"); `meaning` explains the names for --help and
// the docs (the names themselves when empty).
template <class Enum, class Get>
FieldSpec choice_field(std::string key, std::string what, std::vector<std::pair<std::string, Enum>> choices, Get get,
                       std::string meaning = "") {
  std::string names;
  for (std::size_t i = 0; i < choices.size(); ++i)
    names += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].first;
  return {key, meaning.empty() ? names : meaning,
          [get, what, choices, names](Scenario& s, const Leaf& leaf) {
            for (const auto& [name, value] : choices)
              if (leaf.text == name) {
                get(s) = value;
                return;
              }
            fail(leaf, "'" + leaf.text + "' is not " + what, names);
          },
          [get, choices](const Scenario& s) {
            for (const auto& [name, value] : choices)
              if (get(const_cast<Scenario&>(s)) == value) return name;
            return std::string();
          }};
}

template <class Get>
FieldSpec bool_field(std::string key, Get get) {
  const std::string allowed = "true or false";
  return {key, allowed,
          [get, allowed](Scenario& s, const Leaf& leaf) {
            bool value = false;
            if (!parse_bool(leaf.text, value)) fail(leaf, "'" + leaf.text + "' is not a boolean", allowed);
            get(s) = value;
          },
          [get](const Scenario& s) { return get(const_cast<Scenario&>(s)) ? "true" : "false"; }};
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// `text` without its leading and trailing blanks.
std::string trimmed(const std::string& text) {
  const auto b = text.find_first_not_of(" \t");
  const auto e = text.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : text.substr(b, e - b + 1);
}

// sensor.faults: "none", or items "UAV:KIND[=RATE][@STEP]" separated by commas,
// e.g. "1:stuck@50, 2:false_alarm=0.4" (docs/model.md §2).
SensorFault parse_fault(const Leaf& leaf, const std::string& item, const std::string& allowed) {
  const auto bad = [&](const std::string& why) { fail(leaf, "fault '" + item + "': " + why, allowed); };
  const auto colon = item.find(':');
  if (colon == std::string::npos) bad("expected UAV:KIND");
  SensorFault fault;
  long long number = 0;
  if (!parse_integer(trimmed(item.substr(0, colon)), number) || number < 0 || number > 4095)
    bad("the UAV is not an integer in [0, 4095]");
  fault.uav = static_cast<int>(number);
  std::string rest = item.substr(colon + 1);
  const auto at = rest.find('@');
  if (at != std::string::npos) {
    if (!parse_integer(trimmed(rest.substr(at + 1)), number) || number < 1 || number > 100000000)
      bad("the step after @ is not an integer in [1, 100000000]");
    fault.from = static_cast<int>(number);
    rest = rest.substr(0, at);
  }
  const auto eq = rest.find('=');
  const std::string kind = trimmed(rest.substr(0, eq));
  if (kind == "false_alarm") fault.kind = FaultKind::kFalseAlarm;
  else if (kind == "dead") fault.kind = FaultKind::kDead;
  else if (kind == "stuck") fault.kind = FaultKind::kStuck;
  else bad("'" + kind + "' is not a fault kind (false_alarm, dead or stuck)");
  if (fault.kind == FaultKind::kFalseAlarm) {
    if (eq == std::string::npos) bad("false_alarm needs its rate, e.g. false_alarm=0.4");
    if (!parse_real(trimmed(rest.substr(eq + 1)), fault.rate) || fault.rate < 0 || fault.rate > 1)
      bad("the rate after = is not a number in [0, 1]");
  } else if (eq != std::string::npos) {
    bad(kind + " takes no rate");
  }
  return fault;
}

std::string fault_text(const SensorFault& fault) {
  std::string text = std::to_string(fault.uav) + ":" + to_string(fault.kind);
  if (fault.kind == FaultKind::kFalseAlarm) text += "=" + format_number(fault.rate);
  if (fault.from != 1) text += "@" + std::to_string(fault.from);
  return text;
}

FieldSpec faults_field() {
  const std::string allowed =
      "none, or faulty sensors UAV:KIND[=RATE][@STEP] separated by commas, KIND false_alarm=RATE (false alarms at "
      "RATE*f(d)), dead (only misses) or stuck (only hits), from STEP (1 when left out), one per UAV; e.g. "
      "\"1:stuck@50, 2:false_alarm=0.4\"";
  return {"sensor.faults", allowed,
          [allowed](Scenario& s, const Leaf& leaf) {
            s.faults.clear();
            if (trimmed(leaf.text) == "none") return;
            std::size_t start = 0;
            while (start <= leaf.text.size()) {
              const auto comma = leaf.text.find(',', start);
              const std::string item = trimmed(leaf.text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
              if (item.empty()) fail(leaf, "an empty fault in '" + leaf.text + "'", allowed);
              const SensorFault fault = parse_fault(leaf, item, allowed);
              for (const auto& other : s.faults)
                if (other.uav == fault.uav) fail(leaf, "UAV " + std::to_string(fault.uav) + " has two faults", allowed);
              s.faults.push_back(fault);
              if (comma == std::string::npos) break;
              start = comma + 1;
            }
            std::sort(s.faults.begin(), s.faults.end(), [](const SensorFault& a, const SensorFault& b) { return a.uav < b.uav; });
          },
          [](const Scenario& s) {
            if (s.faults.empty()) return std::string("none");
            std::string text;
            for (const auto& fault : s.faults) text += (text.empty() ? "" : ", ") + fault_text(fault);
            return json_string(text);  // quoted: YAML reads JSON strings
          }};
}

// The ground station's coordinate on one axis: "centre" (of the grid, the
// default) or a number of cells, inside the grid or not.
FieldSpec station_field(std::string key, double LinkConfig::*axis) {
  const std::string allowed = "centre (of the grid) or a number of cells in [-1000000, 1000000]";
  return {key, allowed,
          [axis, allowed](Scenario& s, const Leaf& leaf) {
            if (leaf.text == "centre") {
              s.link.*axis = std::numeric_limits<double>::quiet_NaN();
              return;
            }
            double value = 0;
            if (!parse_real(leaf.text, value)) fail(leaf, "'" + leaf.text + "' is not centre or a finite number", allowed);
            if (value < -1e6 || value > 1e6) fail(leaf, "value " + leaf.text + " is out of range", allowed);
            s.link.*axis = value;
          },
          [axis](const Scenario& s) { return std::isnan(s.link.*axis) ? std::string("centre") : format_number(s.link.*axis); }};
}

// zones.map, zones.terrain: "none" or a file, resolved against the folder of
// the scenario file that names it (a --set path: against the working folder).
FieldSpec zone_file_field(std::string key, std::string ZoneFiles::*path, std::string what) {
  const std::string allowed = "none, or " + what + ": a PGM image (P2 or P5) or a CSV table of grid.size x grid.size "
                              "values, its path relative to the scenario file";
  return {key, allowed,
          [path](Scenario& s, const Leaf& leaf) {
            const std::string text = trimmed(leaf.text);
            if (text == "none" || text.empty()) {
              s.zone_files.*path = "";
              return;
            }
            std::filesystem::path file(text);
            if (file.is_relative() && leaf.where != "--set") {
              const std::filesystem::path folder = std::filesystem::path(s.source).parent_path();
              file = folder / file;
            }
            s.zone_files.*path = file.lexically_normal().string();
          },
          [path](const Scenario& s) {
            return s.zone_files.*path == "" ? std::string("none") : json_string(s.zone_files.*path);
          }};
}

// zones.field: the blocked cells of the files inline, as swarm-sim publishes
// the scenario to the other processes of a run (which may run where the
// files are not); given, the files are not read again.
FieldSpec zone_field_field() {
  const std::string allowed = "none, or SIZExSIZE: and a hex digit for every 4 cells (written by swarm-sim; give "
                              "zones.map or zones.terrain instead)";
  return {"zones.field", allowed,
          [allowed](Scenario& s, const Leaf& leaf) {
            const std::string text = trimmed(leaf.text);
            if (text == "none") {
              s.field.clear();
              return;
            }
            s.field = decode_field(text, s.grid_size, leaf.where);
          },
          [](const Scenario& s) { return s.field.empty() ? std::string("none") : encode_field(s.field, s.grid_size); }};
}

// targets.max_false_claims: "none" (the default: false claims never end an
// episode) or N, an episode failing at the step its false claims exceed N.
FieldSpec max_false_claims_field() {
  const std::string allowed = "none (no limit) or an integer in [0, 16777216]: the episode fails once it has more false claims";
  return {"targets.max_false_claims", allowed,
          [allowed](Scenario& s, const Leaf& leaf) {
            if (trimmed(leaf.text) == "none") {
              s.claims.max_false = -1;
              return;
            }
            long long value = 0;
            if (!parse_integer(leaf.text, value)) fail(leaf, "'" + leaf.text + "' is not none or an integer", allowed);
            if (value < 0 || value > (1 << 24)) fail(leaf, "value " + leaf.text + " is out of range", allowed);
            s.claims.max_false = static_cast<int>(value);
          },
          [](const Scenario& s) { return s.claims.max_false < 0 ? std::string("none") : std::to_string(s.claims.max_false); }};
}

const std::vector<FieldSpec>& schema() {
  static const std::vector<FieldSpec> fields = {
      integer_field("grid.size", [](Scenario& s) -> int& { return s.grid_size; }, 1, 4096),
      integer_field("uavs.count", [](Scenario& s) -> int& { return s.uav_count; }, 1, 4096),
      integer_field("targets.count", [](Scenario& s) -> int& { return s.target_count; }, 1, 1 << 24),
      integer_field("targets.mission", [](Scenario& s) -> int& { return s.mission; }, 1, 1 << 24),
      choice_field<TargetMotion>(
          "targets.motion", "a target motion",
          {{"static", TargetMotion::kStatic}, {"random_walk", TargetMotion::kRandomWalk},
           {"drift", TargetMotion::kDrift}, {"evasive", TargetMotion::kEvasive}},
          [](Scenario& s) -> TargetMotion& { return s.target_motion.model; },
          "static (targets never move: the paper's world), random_walk (a uniform 4-neighbour move with probability "
          "targets.speed a step), drift (a common current, targets.drift.*, plus that walk) or evasive (a target a "
          "coverage zone reaches flees the nearest UAV with probability targets.speed, otherwise it walks)"),
      real_field("targets.speed", [](Scenario& s) -> double& { return s.target_motion.speed; }, 0, 1),
      real_field("targets.drift.speed", [](Scenario& s) -> double& { return s.target_motion.drift_speed; }, 0, 1),
      {"targets.drift.direction",
       "random (drawn per episode, uniform) or degrees anticlockwise from east (north is 90), a number in [0, 360)",
       [](Scenario& s, const Leaf& leaf) {
         const std::string allowed = "random or a number in [0, 360)";
         if (leaf.text == "random") {
           s.target_motion.drift_direction = -1.0;
           return;
         }
         double value = 0;
         if (!parse_real(leaf.text, value)) fail(leaf, "'" + leaf.text + "' is not random or a finite number", allowed);
         if (value < 0 || value >= 360) fail(leaf, "value " + leaf.text + " is out of range", allowed);
         s.target_motion.drift_direction = value;
       },
       [](const Scenario& s) {
         return s.target_motion.drift_direction < 0 ? std::string("random")
                                                    : format_number(s.target_motion.drift_direction);
       }},
      max_false_claims_field(),
      integer_field("horizon", [](Scenario& s) -> int& { return s.horizon; }, 1, 100000000),
      integer_field("zones.count", [](Scenario& s) -> int& { return s.zone_count; }, 0, 100000),
      integer_field("zones.radius", [](Scenario& s) -> int& { return s.zone_radius; }, 0, 8192),
      zone_file_field("zones.map", &ZoneFiles::map, "a map of blocked cells (a table: 1 blocked, 0 open; an image: "
                                                    "dark pixels blocked)"),
      zone_file_field("zones.terrain", &ZoneFiles::terrain,
                      "a heightmap (metres; an image's grey levels times zones.terrain_scale): cells hidden from "
                      "the station (link.station.x/y) by the terrain are blocked"),
      real_field("zones.terrain_scale", [](Scenario& s) -> double& { return s.zone_files.terrain_scale; }, 0, 1e6, true),
      real_field("zones.antenna", [](Scenario& s) -> double& { return s.zone_files.antenna; }, 0, 1e6),
      real_field("zones.altitude", [](Scenario& s) -> double& { return s.zone_files.altitude; }, 0, 1e6),
      zone_field_field(),
      seed_field(),
      integer_field("sensor.radius", [](Scenario& s) -> int& { return s.sensor.radius; }, 0, 512),
      real_field("sensor.p_hit", [](Scenario& s) -> double& { return s.sensor.p_hit; }, 0, 1),
      real_field("sensor.p_false", [](Scenario& s) -> double& { return s.sensor.p_false; }, 0, 1),
      real_field("sensor.falloff", [](Scenario& s) -> double& { return s.sensor.falloff; }, 0, 1),
      faults_field(),
      choice_field<BeliefModel>(
          "belief.model", "a belief model", {{"ds", BeliefModel::kDempsterShafer}, {"bayes", BeliefModel::kBayes}},
          [](Scenario& s) -> BeliefModel& { return s.belief_model; },
          "ds (Dempster-Shafer masses, claims at verify.belief and verify.undetermined) or bayes (a target "
          "probability per cell, claims at verify.probability; not MARL-DSC, see belief.observed)"),
      choice_field<ObservedBelief>(
          "belief.observed", "an observed belief", {{"ground", ObservedBelief::kGround}, {"bayes", ObservedBelief::kBayes}},
          [](Scenario& s) -> ObservedBelief& { return s.observed_belief; },
          "ground (the UAVs are sent and observe the ground station's map) or bayes (MARL-DSC: they observe a "
          "Bayesian target probability per cell, fed the same readings without freshness weighting; claims stay on "
          "belief.model)"),
      real_field("belief.decay", [](Scenario& s) -> double& { return s.belief_decay; }, 0, 1),
      choice_field<BeliefAgeing>(
          "belief.ageing", "a belief ageing", {{"decay", BeliefAgeing::kDecay}, {"motion", BeliefAgeing::kMotion}},
          [](Scenario& s) -> BeliefAgeing& { return s.belief_ageing; },
          "decay (the paper's: every mass is discounted by belief.decay a step) or motion (each cell's weights of "
          "evidence age at the rates the targets' motion implies, docs/model.md §3; static targets: no ageing)"),
      choice_field<BeliefPrediction>(
          "belief.prediction", "a belief prediction",
          {{"none", BeliefPrediction::kNone}, {"motion", BeliefPrediction::kMotion}},
          [](Scenario& s) -> BeliefPrediction& { return s.belief_prediction; },
          "none (the paper's: evidence ages in place) or motion (after every step each map is carried forward by the "
          "targets' motion kernel: every cell becomes the mixture of its neighbours' mass functions the moves give "
          "it, docs/model.md §3; needs belief.ageing: decay)"),
      bool_field("reliability.discount", [](Scenario& s) -> bool& { return s.reliability.discount; }),
      real_field("reliability.memory", [](Scenario& s) -> double& { return s.reliability.memory; }, 0, 1, true),
      integer_field("reliability.min_records", [](Scenario& s) -> int& { return s.reliability.min_records; }, 1, 1000000000),
      real_field("reliability.commitment", [](Scenario& s) -> double& { return s.reliability.commitment; }, 0, 1),
      real_field("reliability.floor", [](Scenario& s) -> double& { return s.reliability.floor; }, 0, 1, true),
      choice_field<ClaimJudge>(
          "claims.judge", "a claim judgement", {{"now", ClaimJudge::kNow}, {"observed", ClaimJudge::kObserved}},
          [](Scenario& s) -> ClaimJudge& { return s.claims.judge; },
          "now (the paper's: a claim is judged against where the targets are at the claim's step) or observed (against "
          "where they were at the observation step of the newest record fused into the claimed cell)"),
      choice_field<ClaimWhere>(
          "claims.where", "a claim area", {{"covered", ClaimWhere::kCovered}, {"fused", ClaimWhere::kFused}},
          [](Scenario& s) -> ClaimWhere& { return s.claims.where; },
          "covered (the paper's: only cells in the coverage zone of a linked UAV are judged) or fused (every cell a "
          "record was fused into this step, covered or not)"),
      real_field("verify.belief", [](Scenario& s) -> double& { return s.verify_belief; }, 0, 1),
      real_field("verify.undetermined", [](Scenario& s) -> double& { return s.verify_undetermined; }, 0, 1),
      real_field("verify.probability", [](Scenario& s) -> double& { return s.verify_probability; }, 0, 1, true),
      real_field("aoi.rate", [](Scenario& s) -> double& { return s.aoi_rate; }, 0, kInf),
      real_field("aoi.max", [](Scenario& s) -> double& { return s.aoi_max; }, 0, kInf, true),
      choice_field<FreshnessRule>(
          "aoi.rule", "a freshness rule",
          {{"exponential", FreshnessRule::kExponential}, {"motion", FreshnessRule::kMotion},
           {"propagate", FreshnessRule::kPropagate}},
          [](Scenario& s) -> FreshnessRule& { return s.aoi_rule; },
          "exponential (the paper's: a buffered record is discounted by exp(-aoi.rate * age)), motion (it is aged "
          "by the law of belief.ageing motion at its age) or propagate (a hit is fused into every cell its target "
          "could have reached, each discounted by its transition probability; a miss discounted by the chance of "
          "being there again), docs/model.md §4"),
      choice_field<Downlink>("comms.downlink", "a downlink mode",
                             {{"gated", Downlink::kGated}, {"ideal", Downlink::kIdeal}},
                             [](Scenario& s) -> Downlink& { return s.downlink; }),
      integer_field("comms.buffer_limit", [](Scenario& s) -> int& { return s.buffer_limit; }, 0, 1000000000),
      choice_field<BufferDrop>(
          "comms.buffer_drop", "a drop policy", {{"oldest", BufferDrop::kOldest}, {"newest", BufferDrop::kNewest}},
          [](Scenario& s) -> BufferDrop& { return s.buffer_drop; },
          "oldest (a full buffer gives up its oldest record for the new one) or newest (it refuses the new one); "
          "either way the record is counted as dropped"),
      station_field("link.station.x", &LinkConfig::station_x),
      station_field("link.station.y", &LinkConfig::station_y),
      choice_field<RangeModel>(
          "link.range.model", "a range model",
          {{"none", RangeModel::kNone}, {"threshold", RangeModel::kThreshold}, {"rayleigh", RangeModel::kRayleigh}},
          [](Scenario& s) -> RangeModel& { return s.link.range; },
          "none (distance does not matter: the paper's), threshold (log-distance path loss: a link within "
          "link.range.radius cells of the station) or rayleigh (that path loss under Rayleigh fading: a step's "
          "exchange gets through with probability exp(-(d/radius)^exponent))"),
      real_field("link.range.radius", [](Scenario& s) -> double& { return s.link.range_radius; }, 0, 1e6, true),
      real_field("link.range.exponent", [](Scenario& s) -> double& { return s.link.range_exponent; }, 1, 10),
      real_field("link.burst.enter", [](Scenario& s) -> double& { return s.link.burst_enter; }, 0, 1),
      real_field("link.burst.leave", [](Scenario& s) -> double& { return s.link.burst_leave; }, 0, 1, true),
      real_field("link.burst.loss_good", [](Scenario& s) -> double& { return s.link.loss_good; }, 0, 1),
      real_field("link.burst.loss_bad", [](Scenario& s) -> double& { return s.link.loss_bad; }, 0, 1),
      integer_field("link.latency.steps", [](Scenario& s) -> int& { return s.link.latency; }, 0, 10000),
      integer_field("link.latency.jitter", [](Scenario& s) -> int& { return s.link.jitter; }, 0, 10000),
      integer_field("link.uplink_budget", [](Scenario& s) -> int& { return s.link.uplink_budget; }, 0, 1000000000),
      real_field("reward.verify", [](Scenario& s) -> double& { return s.reward.verify; }, 0, kInf),
      real_field("reward.evidence", [](Scenario& s) -> double& { return s.reward.evidence; }, 0, kInf),
      real_field("reward.freshness", [](Scenario& s) -> double& { return s.reward.freshness; }, 0, kInf),
      real_field("reward.step", [](Scenario& s) -> double& { return s.reward.step; }, 0, kInf),
      real_field("reward.false_claim", [](Scenario& s) -> double& { return s.reward.false_claim; }, 0, kInf),
      // A preset name; the five switches below refine it.
      {"features", std::string("a preset name (") + kFeaturePresets + ") or a map of the switches",
       [](Scenario& s, const Leaf& leaf) {
         try {
           s.features = features_preset(leaf.text);
         } catch (const std::invalid_argument&) {
           fail(leaf, "'" + leaf.text + "' is not a feature preset", kFeaturePresets);
         }
       },
       nullptr},
      bool_field("features.aoi_weighting", [](Scenario& s) -> bool& { return s.features.aoi_weighting; }),
      bool_field("features.freshness_obs", [](Scenario& s) -> bool& { return s.features.freshness_obs; }),
      bool_field("features.freshness_penalty", [](Scenario& s) -> bool& { return s.features.freshness_penalty; }),
      bool_field("features.belief_obs", [](Scenario& s) -> bool& { return s.features.belief_obs; }),
      bool_field("features.evidence_reward", [](Scenario& s) -> bool& { return s.features.evidence_reward; }),
      integer_field("dds.domain", [](Scenario& s) -> int& { return s.dds_domain; }, 0, 232),
      real_field("dds.tick_hz", [](Scenario& s) -> double& { return s.dds_tick_hz; }, 0, 100000, true),
      {"dds.security", "a directory made by `swarm pki init` (relative to the scenario file), or empty: not secured",
       [](Scenario& s, const Leaf& leaf) { s.dds_security = leaf.text; },
       [](const Scenario& s) { return json_string(s.dds_security); }},  // quoted: YAML reads JSON strings
  };
  return fields;
}

const FieldSpec* find_field(const std::string& key) {
  for (const auto& field : schema())
    if (field.key == key) return &field;
  return nullptr;
}

// Edits between two names: insertions, deletions, substitutions and swaps of
// neighbours ("gird" is one edit from "grid"): the optimal string alignment distance.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

std::vector<std::string> keys_under(const std::string& prefix) {
  std::vector<std::string> keys;
  for (const auto& field : schema())
    if (field.key.rfind(prefix + ".", 0) == 0) keys.push_back(field.key);
  return keys;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// The names a key of `key`'s depth could have been: "sensr" is compared with
// sections and top-level keys ("sensor", "seed"), "sensor.radus" with full keys.
// "a.b.c" cut to its first `count` components ("a.b" for 2); the whole key when it has fewer.
std::string first_components(const std::string& key, std::ptrdiff_t count) {
  std::size_t end = 0;
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    end = key.find('.', i == 0 ? 0 : end + 1);
    if (end == std::string::npos) return key;
  }
  return key.substr(0, end);
}

std::vector<std::string> names_at_depth_of(const std::string& key) {
  const auto dots = std::count(key.begin(), key.end(), '.');
  std::vector<std::string> names;
  for (const auto& field : schema()) {
    const std::string name = first_components(field.key, dots + 1);
    if (std::count(name.begin(), name.end(), '.') == dots && std::find(names.begin(), names.end(), name) == names.end())
      names.push_back(name);
  }
  return names;
}

[[noreturn]] void fail_unknown(const std::string& where, const std::string& key) {
  std::string best;
  // Suggest only close matches: at most 3 edits, and at most a third of the name.
  std::size_t best_distance = std::min<std::size_t>(4, key.size() / 3 + 1);
  for (const auto& name : names_at_depth_of(key)) {
    const std::size_t d = edit_distance(key, name);
    if (d < best_distance) best_distance = d, best = name;
  }
  std::string message = where + ": unknown key '" + key + "'";
  if (!best.empty()) message += "; did you mean '" + best + "'?";
  else {
    std::vector<std::string> all;
    for (const auto& field : schema()) all.push_back(field.key);
    message += "; allowed keys: " + join(all);
  }
  throw ScenarioError(message);
}

std::string where_of(const std::string& source, const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? source + ":" + std::to_string(mark.line + 1) : source;
}

using LeafMap = std::map<std::string, Leaf>;

void flatten(const YAML::Node& node, const std::string& prefix, const std::string& source, LeafMap& leaves) {
  for (const auto& entry : node) {
    const std::string where = where_of(source, entry.first);
    if (!entry.first.IsScalar()) throw ScenarioError(where + ": a key must be a plain name");
    const std::string key = prefix.empty() ? entry.first.Scalar() : prefix + "." + entry.first.Scalar();
    const YAML::Node& value = entry.second;
    const bool is_section = !keys_under(key).empty();
    if (value.IsMap()) {
      if (!is_section) {
        if (find_field(key)) fail({key, "", where}, "a map was given", find_field(key)->allowed);
        fail_unknown(where, key);
      }
      flatten(value, key, source, leaves);
      continue;
    }
    const FieldSpec* field = find_field(key);
    if (!field) {
      if (is_section) throw ScenarioError(where + ": key '" + key + "' must be a map of: " + join(keys_under(key)));
      fail_unknown(where, key);
    }
    if (value.IsSequence()) fail({key, "", where}, "a list was given", field->allowed);
    if (value.IsNull() || !value.IsDefined()) fail({key, "", where}, "no value was given", field->allowed);
    if (leaves.count(key)) throw ScenarioError(where + ": key '" + key + "' is given twice");
    leaves[key] = Leaf{key, value.Scalar(), where};
  }
}

void apply_override(const std::string& text, LeafMap& leaves) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set '" + text + "': expected key=value, for example sensor.p_hit=0.8");
  const std::string key = trimmed(text.substr(0, eq));
  const std::string value = trimmed(text.substr(eq + 1));
  const FieldSpec* field = find_field(key);
  if (!field) {
    if (!keys_under(key).empty())
      throw ScenarioError("--set: key '" + key + "' is a section; set one of: " + join(keys_under(key)));
    fail_unknown("--set", key);
  }
  if (value.empty()) fail({key, "", "--set"}, "no value was given", field->allowed);
  // A preset replaces any switches the file set one by one.
  if (key == "features")
    for (const auto& sub : keys_under("features")) leaves.erase(sub);
  leaves[key] = Leaf{key, value, "--set"};
}

constexpr int kMostTerrainGrid = 1024;

// The cells zones.map and zones.terrain block, into scenario.field.
void load_zone_files(Scenario& s) {
  const ZoneFiles& files = s.zone_files;
  if (files.map.empty() && files.terrain.empty()) return;
  s.field.assign(static_cast<std::size_t>(s.grid_size) * static_cast<std::size_t>(s.grid_size), 0);
  if (!files.map.empty()) {
    const auto blocked = blocked_from_map(read_field_file(files.map, s.grid_size, "zones.map"), s.grid_size, files.map);
    for (std::size_t i = 0; i < blocked.size(); ++i) s.field[i] |= blocked[i];
  }
  if (!files.terrain.empty()) {
    // The line of sight to every cell is O(grid.size³): 0.2 s at 256, 11 s at 1,024 (BENCHMARKS.md).
    if (s.grid_size > kMostTerrainGrid)
      throw ScenarioError(s.source + ": zones.terrain on a grid of " + std::to_string(s.grid_size) +
                          " cells a side: tracing the line of sight to every cell would take minutes; allowed: "
                          "grid.size <= " + std::to_string(kMostTerrainGrid) +
                          ", or a viewshed computed elsewhere (a GIS tool) given as zones.map");
    const auto heights = heights_from_terrain(read_field_file(files.terrain, s.grid_size, "zones.terrain"),
                                              files.terrain_scale);
    const auto shadow = terrain_shadow(heights, s.grid_size, s.link.station_x_on(s.grid_size),
                                       s.link.station_y_on(s.grid_size), files.antenna, files.altitude);
    for (std::size_t i = 0; i < shadow.size(); ++i) s.field[i] |= shadow[i];
  }
}

Scenario build(const LeafMap& leaves, const std::string& source) {
  Scenario scenario;
  scenario.source = source;
  // Schema order puts the preset before the individual switches.
  for (const auto& field : schema()) {
    const auto it = leaves.find(field.key);
    if (it != leaves.end()) field.apply(scenario, it->second);
  }
  if (scenario.field.empty()) load_zone_files(scenario);  // unless zones.field gave the cells
  validate(scenario);
  return scenario;
}

}  // namespace

namespace {

// Bytes the in-process run of a scenario needs, by what grows with the grid:
// the ground station's map (two doubles a cell), ground truth (blockage byte
// and target index), and per UAV its own copy of the map and its observation
// (at most 6 float planes). An estimate from below: buffers and the learners'
// batches come on top.
double memory_estimate(const Scenario& s) {
  const double cells = static_cast<double>(s.grid_size) * s.grid_size;
  constexpr double kGroundMap = 16, kWorld = 5, kPerUavMap = 16, kPerUavObservation = 6 * 4;
  const double ground = kGroundMap * (s.observed_belief == ObservedBelief::kBayes ? 2 : 1);
  return cells * (ground + kWorld + s.uav_count * (kPerUavMap + kPerUavObservation));
}

double machine_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string gigabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  return text;
}

}  // namespace

void validate(const Scenario& s) {
  auto fail_relation = [&](const std::string& message) { throw ScenarioError(s.source + ": " + message); };
  const long long cells = static_cast<long long>(s.grid_size) * s.grid_size;
  if (s.target_count > cells)
    fail_relation("targets.count = " + std::to_string(s.target_count) + " is more than the " +
                  std::to_string(cells) + " cells of the grid; allowed: 1 <= targets.count <= grid.size^2");
  const double needed = memory_estimate(s), available = machine_memory();
  if (available > 0 && needed > 0.8 * available)
    fail_relation("this scenario needs at least " + gigabytes(needed) + " of memory (grid.size^2 = " +
                  std::to_string(cells) + " cells, each held by the ground station and by every one of uavs.count = " +
                  std::to_string(s.uav_count) + " UAVs: ~" + std::to_string(static_cast<long long>(needed / static_cast<double>(cells))) +
                  " bytes a cell), more than 80% of this machine's " + gigabytes(available) +
                  "; allowed: a smaller grid.size or uavs.count");
  if (s.mission > s.target_count)
    fail_relation("targets.mission = " + std::to_string(s.mission) + " is more than targets.count = " +
                  std::to_string(s.target_count) + "; allowed: 1 <= targets.mission <= targets.count");
  if (s.belief_model == BeliefModel::kBayes && s.features.aoi_weighting)
    fail_relation("belief.model bayes (MARL-DSC) fuses buffered readings without freshness weighting, but "
                  "features.aoi_weighting is on; allowed: features.aoi_weighting: false with bayes (e.g. features: "
                  "no_aoi, or --features no_aoi)");
  if (s.belief_model == BeliefModel::kBayes && s.observed_belief == ObservedBelief::kBayes)
    fail_relation("belief.observed bayes keeps a Bayesian map beside a Dempster-Shafer ground station, but "
                  "belief.model is bayes already (the UAVs observe its p); allowed: belief.observed: ground with "
                  "belief.model: bayes, or belief.model: ds with belief.observed: bayes (MARL-DSC)");
  if (s.observes_probability() && s.target_count == cells)
    fail_relation("a Bayesian map (belief.model or belief.observed bayes) needs a target prior below 1, but "
                  "targets.count = grid.size^2 = " + std::to_string(cells) +
                  "; allowed: targets.count < grid.size^2 with bayes");
  for (const auto& fault : s.faults)
    if (fault.uav >= s.uav_count)
      fail_relation("sensor.faults names UAV " + std::to_string(fault.uav) + " but uavs.count = " +
                    std::to_string(s.uav_count) + "; allowed: UAVs 0 .. uavs.count - 1");
  if (s.belief_prediction == BeliefPrediction::kMotion && s.belief_ageing == BeliefAgeing::kMotion)
    fail_relation("belief.prediction motion mixes each cell's masses with its neighbours', but belief.ageing motion "
                  "holds weights of evidence, whose mixture is not the mixture of the masses; allowed: "
                  "belief.prediction: motion with belief.ageing: decay, or belief.prediction: none");
  if (s.reliability.discount && s.belief_model == BeliefModel::kBayes)
    fail_relation("reliability.discount discounts Dempster-Shafer evidence, but belief.model is bayes; allowed: "
                  "reliability.discount: false with bayes, or belief.model: ds");
  for (int d = 0; d <= s.sensor.radius; ++d) {
    const double hit = s.sensor.hit_rate(d), false_alarm = s.sensor.false_rate(d);
    if (!(hit > false_alarm))
      fail_relation("the sensor's hit rate " + format_number(hit) + " is not above its false-alarm rate " +
                    format_number(false_alarm) + " at distance " + std::to_string(d) +
                    " (sensor.p_hit = " + format_number(s.sensor.p_hit) + ", sensor.p_false = " +
                    format_number(s.sensor.p_false) + ", sensor.falloff = " + format_number(s.sensor.falloff) +
                    "); allowed: p_hit > p_false, and falloff < 1 when sensor.radius > 0");
  }
}

namespace {

bool holds_no_keys(const std::string& yaml_text) {
  try {
    return YAML::Load(yaml_text).IsNull();
  } catch (const YAML::Exception&) {
    return false;  // parse_scenario reports the syntax error with its line
  }
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  LeafMap leaves;
  if (root.IsMap()) flatten(root, "", source, leaves);
  else if (!root.IsNull())
    throw ScenarioError(source + ": the scenario must be a map of keys (for example 'grid: {size: 50}')");
  for (const auto& text : overrides) apply_override(text, leaves);
  return build(leaves, source);
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw ScenarioError("'" + path + "' is a directory, not a scenario file (e.g. scenarios/default.yaml)");
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot read scenario file '" + path + "': " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError("cannot read scenario file '" + path + "': read error");
  if (holds_no_keys(text.str()))
    throw ScenarioError(path + ": the file sets no key (it is empty or only comments); a scenario names at least "
                        "one key, e.g. 'grid: {size: 50}' (scenarios/default.yaml spells out every key)");
  return parse_scenario(text.str(), path, overrides);
}

std::string to_yaml(const Scenario& scenario) {
  std::string out;
  std::vector<std::string> sections;  // the map the previous key was written in, outermost first
  for (const auto& field : schema()) {
    if (!field.show) continue;
    std::vector<std::string> path;
    for (std::size_t start = 0;;) {
      const auto dot = field.key.find('.', start);
      path.push_back(field.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    // Keep the enclosing maps this key shares with the previous one; open the rest.
    std::size_t shared = 0;
    while (shared < sections.size() && shared + 1 < path.size() && sections[shared] == path[shared]) ++shared;
    sections.resize(shared);
    for (std::size_t level = shared; level + 1 < path.size(); ++level) {
      out += std::string(2 * level, ' ') + path[level] + ":\n";
      sections.push_back(path[level]);
    }
    out += std::string(2 * (path.size() - 1), ' ') + path.back() + ": " + field.show(scenario) + "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> scenario_keys() {
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& field : schema()) keys.emplace_back(field.key, field.allowed);
  return keys;
}

}  // namespace swarm::core
