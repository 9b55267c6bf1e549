#pragma once
// The scenario: every parameter of docs/model.md as a plain struct with docs/model.md's
// defaults. One loader (scenario.cpp) fills it from YAML and validates it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::core {

enum class Downlink { kGated, kIdeal };
const char* to_string(Downlink downlink);

// How the ground station holds the belief that claims are judged on
// (docs/model.md §3, belief.model): Dempster–Shafer masses (the paper's
// model), or a per-cell target probability updated by Bayes' rule, claimed
// at p ≥ verify.probability (an option of ours, not MARL-DSC: §8).
enum class BeliefModel { kDempsterShafer, kBayes };
const char* to_string(BeliefModel model);  // "ds" or "bayes"

// Which map the UAVs are sent and observe (belief.observed, docs/model.md §8):
// the ground station's own map, or MARL-DSC's Bayesian target-probability map
// kept beside it, fed the same readings without freshness weighting.
enum class ObservedBelief { kGround, kBayes };
const char* to_string(ObservedBelief observed);  // "ground" or "bayes"

// How fused evidence ages each step (belief.ageing, docs/model.md §3): by the
// paper's constant decay of every mass, or by the law derived from the
// targets' motion, on weights of evidence.
enum class BeliefAgeing { kDecay, kMotion };
const char* to_string(BeliefAgeing ageing);  // "decay" or "motion"

// Whether the maps are carried forward by the targets' motion after every step
// (belief.prediction, docs/model.md §3): not at all (the paper's: evidence only
// ages in place), or by the motion kernel, each cell becoming the mixture of
// its neighbours' mass functions that the targets' moves give it.
enum class BeliefPrediction { kNone, kMotion };
const char* to_string(BeliefPrediction prediction);  // "none" or "motion"

// How a buffered record is weighted when it is fused late (aoi.rule,
// docs/model.md §4): the paper's ψ = exp(−η·age), or the law of motion at the
// record's age, so that it counts as if fused on time and aged since.
// propagate (ours, issue 38): the record is fused where the motion model says
// its target could be now, each cell discounted by its transition probability.
enum class FreshnessRule { kExponential, kMotion, kPropagate };
const char* to_string(FreshnessRule rule);  // "exponential", "motion" or "propagate"

// How the active targets move (targets.motion, docs/model.md §1): not at all
// (the paper's world), a random walk, a common drift plus a walk, or away from
// a UAV whose coverage zone reaches them.
enum class TargetMotion { kStatic, kRandomWalk, kDrift, kEvasive };
const char* to_string(TargetMotion motion);  // "static", "random_walk", "drift" or "evasive"

struct TargetMotionConfig {
  TargetMotion model = TargetMotion::kStatic;
  double speed = 0.3;              // P(a 4-neighbour move) a step: the walk, or evasive's flight
  double drift_speed = 0.1;        // drift: the current's cells a step
  double drift_direction = -1.0;   // drift: degrees anticlockwise from east (north 90); < 0: drawn per episode
  bool moves() const { return model != TargetMotion::kStatic; }
};

// The ablation switches of docs/model.md §7.
struct Features {
  bool aoi_weighting = true;
  bool freshness_obs = true;
  bool freshness_penalty = true;
  bool belief_obs = true;
  bool evidence_reward = true;
  friend bool operator==(const Features& a, const Features& b) {
    return a.aoi_weighting == b.aoi_weighting && a.freshness_obs == b.freshness_obs &&
           a.freshness_penalty == b.freshness_penalty && a.belief_obs == b.belief_obs &&
           a.evidence_reward == b.evidence_reward;
  }
};

// The paper's ablation columns: aoi_ds (full), no_aoi, no_belief, vanilla.
// Throws std::invalid_argument naming the allowed presets.
Features features_preset(const std::string& name);
extern const char* const kFeaturePresets;  // "aoi_ds, no_aoi, no_belief, vanilla"

struct SensorConfig {
  int radius = 4;
  double p_hit = 0.9;
  double p_false = 0.1;
  double falloff = 0.5;
  double range_factor(int distance) const {
    return radius == 0 ? 1.0 : 1.0 - falloff * distance / radius;
  }
  double hit_rate(int distance) const { return p_hit * range_factor(distance); }
  double false_rate(int distance) const { return p_false * range_factor(distance); }
};

// How a UAV's distance to the ground station bounds its link (link.range.model,
// docs/model.md §4, "The channel"): not at all (the paper's), a hard range
// where the log-distance path loss meets the receiver's threshold, or that
// threshold under Rayleigh fading (a delivery probability exp(-(d/R)^n)).
enum class RangeModel { kNone, kThreshold, kRayleigh };
const char* to_string(RangeModel model);  // "none", "threshold" or "rayleigh"

// Which record a full on-board buffer gives up (comms.buffer_drop).
enum class BufferDrop { kOldest, kNewest };
const char* to_string(BufferDrop drop);  // "oldest" or "newest"

// The channel of every UAV's link to the ground station (link.*, docs/model.md
// §4). The defaults are the paper's channel: a link wherever the cell is not
// blocked, lossless, without delay or a budget.
struct LinkConfig {
  // The ground station's position in cell coordinates; NaN: the grid's centre.
  double station_x = std::numeric_limits<double>::quiet_NaN();
  double station_y = std::numeric_limits<double>::quiet_NaN();
  RangeModel range = RangeModel::kNone;
  double range_radius = 35.0;   // R, cells: where the mean received power meets the threshold
  double range_exponent = 2.0;  // n, the path-loss exponent
  // Gilbert–Elliott burst loss: P(good → bad) and P(bad → good) a step, and
  // the probability that a step's exchange is lost in each state.
  double burst_enter = 0.0;
  double burst_leave = 1.0;
  double loss_good = 0.0;
  double loss_bad = 1.0;
  int latency = 0;        // steps an uplink takes to arrive, at least
  int jitter = 0;         // plus a uniform draw in 0 .. jitter
  int uplink_budget = 0;  // records an uplink carries at most a step; 0: no limit

  // The station's coordinate on an axis of a grid `grid_size` cells a side
  // (NaN, the default: the grid's centre).
  static double resolved(double axis, int grid_size) { return std::isnan(axis) ? (grid_size - 1) / 2.0 : axis; }
  double station_x_on(int grid_size) const { return resolved(station_x, grid_size); }
  double station_y_on(int grid_size) const { return resolved(station_y, grid_size); }

  bool bursty() const { return burst_enter > 0.0 || loss_good > 0.0; }
  bool delays() const { return latency > 0 || jitter > 0; }
  // Whether anything decides a link beyond the blockage map.
  bool gates() const { return range != RangeModel::kNone || bursty(); }
  int max_delay() const { return latency + jitter; }
};

// A faulty sensor (sensor.faults, docs/model.md §2): from step `from` on, UAV
// `uav`'s sensor raises false alarms at `rate`·f(d) (false_alarm), reports
// only misses (dead) or only hits (stuck). The UAV does not know: it forms
// its evidence with the nominal p_h and p_f.
enum class FaultKind { kFalseAlarm, kDead, kStuck };
const char* to_string(FaultKind kind);  // "false_alarm", "dead" or "stuck"

struct SensorFault {
  int uav = 0;
  FaultKind kind = FaultKind::kDead;
  double rate = 0.0;  // false_alarm: the raised peak false-alarm rate at d = 0
  int from = 1;
  friend bool operator==(const SensorFault& a, const SensorFault& b) {
    return a.uav == b.uav && a.kind == b.kind && a.rate == b.rate && a.from == b.from;
  }
};

// The ground station's answer to faulty sensors (reliability.*, docs/model.md
// §3): Shafer's discounting of each UAV's records by a reliability estimated
// online from the conflict between its readings and the map.
struct ReliabilityConfig {
  bool discount = false;
  double memory = 0.99;     // γ: the estimate's sums are multiplied by it every step
  int min_records = 50;     // a UAV's estimate is used once it rests on this many (forgotten-weighted) records
  double commitment = 0.5;  // a record counts when its cell's map is at least this committed (m_T + m_N)
  double floor = 0.01;      // ε in w = (C_ref + ε) / (C_k + ε)
};

struct RewardConfig {
  double verify = 200.0;
  double evidence = 0.25;
  double freshness = 1.0;
  double step = 1.0;
  double false_claim = 0.0;  // w_c: subtracted once per false claim (0: the paper's reward)
};

// Which target positions a claim is judged against (claims.judge,
// docs/model.md §3): the targets' positions at the claim's step (the paper's),
// or at the observation step of the newest record fused into the claimed cell
// ("target at c, seen at τ": the link delays the report, not the detection).
enum class ClaimJudge { kNow, kObserved };
const char* to_string(ClaimJudge judge);  // "now" or "observed"

// Which cells the ground station judges (claims.where, docs/model.md §5.5):
// those in the coverage zones of the linked UAVs (the paper's), or every cell
// a record was fused into this step, covered or not.
enum class ClaimWhere { kCovered, kFused };
const char* to_string(ClaimWhere where);  // "covered" or "fused"

struct ClaimConfig {
  ClaimJudge judge = ClaimJudge::kNow;
  ClaimWhere where = ClaimWhere::kCovered;
  int max_false = -1;  // targets.max_false_claims: an episode fails once it has more; < 0: no limit
};

// Blocked fields from files (docs/model.md §1): a map of blocked cells, and
// the radio shadow of a heightmap seen from the station (link.station.x/y).
// Their cells are blocked on top of the zones.count random discs of each
// episode. Paths as resolved (against the scenario file's folder).
struct ZoneFiles {
  std::string map;      // "": none
  std::string terrain;  // "": none
  double terrain_scale = 1.0;  // metres a grey level of a PGM heightmap
  double antenna = 10.0;       // metres above the ground under the station
  double altitude = 30.0;      // the UAVs' flight altitude, metres above the ground under them
};

struct Scenario {
  std::string source = "<defaults>";  // where it was loaded from, for messages
  int grid_size = 50;
  int uav_count = 3;
  int target_count = 15;
  int mission = 12;
  TargetMotionConfig target_motion;
  int horizon = 300;
  int zone_count = 2;
  int zone_radius = 4;
  ZoneFiles zone_files;               // zones.map, zones.terrain and their settings
  std::vector<std::uint8_t> field;    // cells blocked by those files (B, one per cell); empty: none
                                      // (given inline, zones.field, the files are not read)
  std::uint64_t seed = 0;
  SensorConfig sensor;
  std::vector<SensorFault> faults;  // at most one per UAV, in UAV order
  ReliabilityConfig reliability;
  BeliefModel belief_model = BeliefModel::kDempsterShafer;
  ObservedBelief observed_belief = ObservedBelief::kGround;
  double belief_decay = 0.995;
  BeliefAgeing belief_ageing = BeliefAgeing::kDecay;
  BeliefPrediction belief_prediction = BeliefPrediction::kNone;
  double verify_belief = 0.8;
  double verify_undetermined = 0.1;
  double verify_probability = 0.95;  // bayes: a cell is claimed at p >= this
  double aoi_rate = 0.05;
  double aoi_max = 20.0;
  FreshnessRule aoi_rule = FreshnessRule::kExponential;
  Downlink downlink = Downlink::kGated;
  int buffer_limit = 0;  // 0: unlimited
  BufferDrop buffer_drop = BufferDrop::kOldest;
  LinkConfig link;
  ClaimConfig claims;
  RewardConfig reward;
  Features features;
  int dds_domain = 0;      // DDS domain id of the emulation (swarm run)
  // Whether the UAVs observe a Bayesian target probability p (belief.model
  // bayes, or belief.observed bayes) rather than Dempster–Shafer masses.
  bool observes_probability() const {
    return belief_model == BeliefModel::kBayes || observed_belief == ObservedBelief::kBayes;
  }
  // bayes: the probability of a target in a cell before any reading, H / L².
  double target_prior() const {
    return static_cast<double>(target_count) / (static_cast<double>(grid_size) * grid_size);
  }
  double dds_tick_hz = 50; // simulator clock in real-time mode
  std::string dds_security;  // swarm run --secure's default: a `swarm pki init` directory, "" for none
};

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a YAML scenario file. Each override is "key=value" with a dotted key
// (e.g. "sensor.p_hit=0.8"), applied on top of the file. Throws ScenarioError
// naming the file, the key, the bad value and what is allowed.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<std::string>& overrides = {});

// Checks the relations between keys; throws ScenarioError.
void validate(const Scenario& scenario);

// The fully resolved scenario as YAML: every key, defaults included.
std::string to_yaml(const Scenario& scenario);

// Every accepted key with what it allows, for --help and the docs.
std::vector<std::pair<std::string, std::string>> scenario_keys();

}  // namespace swarm::core
