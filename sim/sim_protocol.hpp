#pragma once
// The simulator's side of the per-tick protocol (docs/dds.md), without DDS.
// The simulator owns ground truth and the clock, draws the sensors, and is the
// radio channel: it relays uplinks and downlinks only while a UAV stands on an
// accessible cell. This class holds that state (who hosts each UAV, who is
// lost, what the ground station has acknowledged, the step's bundle of
// uplinks) and says what each received message does to it. swarm-sim
// (sim/sim_main.cpp) is the adapter: it sequences the phases of a step, waits
// on the topics with their deadlines, and hands each sample here; tests drive
// this class directly with scripted message sequences.
//
// One step, as the adapter runs it (docs/dds.md, "One step over DDS"):
//   begin_actions(now) · on_action/on_hello … until actions_complete() or
//   the deadline · end_actions(now) · step() · on_uplink … until
//   uplinks_complete() or the deadline · end_relay() · close_tick() ·
//   on_claims/on_snapshot … until claims_complete() · finish_step().
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "protocol/messages.hpp"
#include "sim/simulator.hpp"
#include "sim/view_tracker.hpp"

namespace swarm::sim {

using Clock = std::chrono::steady_clock;
using MaybeSender = std::optional<msg::Sender>;

class SimOutbox {
 public:
  virtual ~SimOutbox() = default;
  virtual void episode_start(const msg::EpisodeStart& start) = 0;
  virtual void frame(const msg::SensorFrame& frame) = 0;
  virtual void tick_close(const msg::TickClose& close) = 0;
  virtual void downlink(const msg::Downlink& downlink) = 0;
  // The map's change of the step, once for all the UAVs it reaches (before
  // their downlinks).
  virtual void map_delta(const msg::MapDelta& delta) = 0;
  // Whether our frame, downlink and snapshot writers for UAV `uav` reach
  // `process`'s readers (all matched): a frame sent before would be lost.
  virtual bool reaches_agent(int uav, const msg::Sender& process) const = 0;
  // Whether `process` (a ground station) and we hear each other: our
  // tick-close writer reaches its reader, and our claims and snapshot readers
  // have matched its writers (an answer written before would be lost).
  virtual bool reaches_ground(const msg::Sender& process) const = 0;
  // An event of the run (a UAV lost or rejoined, the ground station back).
  virtual void note(const std::string& /*event*/) {}
};

// The simulator's episode report, less what the adapter measures (timings,
// wakeups).
struct SimReport {
  int episode = 0;
  std::uint64_t seed = 0;
  std::uint64_t digest = 0;  // of the trajectory
  EpisodeMetrics metrics;
  std::string events;  // one a line
  long long deadline_misses = 0, late_uplinks = 0;
  // Uplinks the channel held back (link.latency): how many, their records, the
  // steps they waited in all, and the wall time they waited (ms, sum and most).
  long long delayed_uplinks = 0;
  double delay_ms_sum = 0, delay_ms_max = 0;
  long long ignored_actions = 0, ignored_uplinks = 0;  // from processes that do not host their UAV
  int rejoins = 0;  // UAVs rejoined with a new agent, and ground stations started again
  std::vector<int> target_starts;  // moving targets: their cells at reset, and every move
  std::vector<TargetMove> target_moves;
  std::vector<ClaimEvent> claims;  // as judged, in order
};

class SimProtocol {
 public:
  SimProtocol(const core::Scenario& scenario, std::chrono::milliseconds agent_timeout, bool realtime, SimOutbox& out);

  // Joining, before the first episode: every hello taken, until joined().
  void on_join_hello(const msg::Hello& hello, const MaybeSender& sender);
  // A ground station and, for every UAV, a process that said hello for it,
  // each one our writers reach. Counting matched readers is not enough: a
  // watcher's reader on uav/k would count, and the first frame would go out
  // before the agent could hear it.
  bool joined();

  void start_episode(int episode, std::uint64_t seed);

  // Hellos after the start: an agent for a lost UAV (or a second one for a
  // live UAV, kept in case its host has died), or a ground station started
  // again that must be sent the open tick.
  void on_hello(const msg::Hello& hello, const MaybeSender& sender);

  // Actions for the next step. A lost UAV whose new agent can hear us rejoins here.
  void begin_actions(Clock::time_point now);
  void on_action(const msg::Action& action, const MaybeSender& sender, Clock::time_point now);
  bool actions_complete() const;
  // Lockstep: an agent without an action by now is lost (its UAV hovers).
  // Real time: a missing action is a deadline miss and means stay; an agent
  // silent for the agent timeout is lost.
  void end_actions(Clock::time_point now);

  // Moves the UAVs, draws every sensor, sends each live UAV its frame.
  void step();

  // The gate: an uplink goes on to the ground only from a UAV that had a link
  // at the step it was sent for, and with the close of the step the channel
  // says it arrives at (link.latency): held until then, behind its link's
  // earlier uplinks. `now` times what the holding applied.
  void on_uplink(const msg::Uplink& uplink, const MaybeSender& sender, Clock::time_point now = Clock::now());
  bool uplinks_complete() const;
  // Lockstep: a linked agent that sent no uplink is lost (it may die between
  // its action and its uplink). Real time: a missing uplink is late; it is
  // relayed with a later step and fused then, weighted by its age.
  void end_relay();

  void close_tick();
  // Whether a snapshot the ground station sent is to be relayed: the first
  // for the open step (for the UAVs newly in range) is, and counted; a second
  // (a restarted ground station answering again) or a stale one is not.
  bool on_snapshot(int episode, int t);
  void on_claims(const msg::Claims& claims);
  bool claims_complete() const;
  // A ground station started again that can hear us is sent the open tick
  // close again (or the episode's end, after close_episode).
  void resend_to_new_ground();
  // The step's outcome: the map's change once for the UAVs the channel
  // reaches, and each live UAV its downlink.
  msg::StepReport finish_step();

  // The episode's end for the ground station; its report is waited for.
  void close_episode();
  void on_ground_report(int episode);
  bool ground_reported() const { return ground_reported_; }
  SimReport episode_report();

  const Simulator& simulator() const { return sim_; }
  ViewTracker& view() { return view_; }
  const std::vector<std::uint8_t>& alive() const { return alive_; }
  // The UAV on whose partition UAV `uav`'s bundles go: the first UAV its host
  // said hello for (which that process reads), or `uav` itself without a host.
  int bundle_uav(int uav) const;
  const std::vector<std::uint64_t>& acked() const { return acked_; }
  // Per UAV, the records of its uplinks the channel holds (link.latency).
  const std::vector<int>& in_flight();
  bool linked_now(int uav) const { return linked_now_[static_cast<std::size_t>(uav)] != 0; }
  long long deadline_misses() const { return deadline_misses_; }
  int time() const { return sim_.time(); }
  int step_now() const { return t_; }
  bool done() const { return sim_.done(); }

  // The UAVs of this run a hello says its agent hosts: its range clamped to
  // 0 .. uavs.count − 1, in 64-bit arithmetic, so that a bad hello (a foreign
  // participant's, or a huge count) can neither overflow nor loop for long.
  std::vector<int> hosted_uavs(const msg::Hello& hello) const;

 private:
  bool valid_uav(int uav) const { return uav >= 0 && uav < scenario_.uav_count; }
  bool from_host(int uav, const MaybeSender& sender, long long& ignored) const;
  void note_first_uav(const msg::Hello& hello, const msg::Sender& sender);
  void heard_from_lost(int uav, const MaybeSender& sender);
  bool reaches_rejoiner(int uav) const;
  bool snapshot_due() const;
  void lose(int uav, const std::string& why);
  void shelve_uplinks();
  void relay(const msg::Uplink& uplink);
  void relay_due(Clock::time_point now);
  void release_uplink_storage();
  void note(const std::string& event);

  core::Scenario scenario_;
  std::chrono::milliseconds agent_timeout_;
  bool realtime_;
  SimOutbox& out_;
  Simulator sim_;
  ViewTracker view_;
  int episode_ = 0;
  std::uint64_t seed_ = 0;
  int t_ = 0;             // the step being run
  bool closing_ = false;  // between close_tick and finish_step: the claims are awaited
  std::vector<int> actions_;
  std::vector<std::uint8_t> have_;  // per UAV: its action (or uplink) of the phase came
  std::vector<int> synced_;         // per UAV: its replica holds the map up to this step (its uplink says)
  std::vector<std::uint8_t> alive_;
  std::vector<Clock::time_point> last_heard_;
  std::vector<MaybeSender> rejoiner_;  // who spoke for a lost UAV
  std::vector<MaybeSender> host_;      // the process each UAV's messages come from
  std::vector<std::set<msg::Sender>> candidates_;  // joining: who said hello for each UAV
  std::set<msg::Sender> ground_candidates_;
  std::map<msg::Sender, int> first_uav_;  // per agent process: the first UAV of its hello
  MaybeSender ground_, new_ground_;  // the ground station, and one started again
  std::vector<std::uint8_t> linked_now_, linked_before_;
  std::vector<std::vector<std::uint8_t>> link_history_;  // per UAV and step of the episode: linked?
  std::vector<std::vector<int>> arrival_history_;        // per UAV and step: when its uplink arrives
  struct Held {
    int arrival;
    Clock::time_point received;
    msg::Uplink uplink;
  };
  std::vector<std::deque<Held>> held_;  // per UAV: uplinks the channel delays, in the order sent
  std::vector<int> in_flight_;          // scratch of in_flight()
  std::vector<std::uint64_t> acked_;  // per UAV: the highest seq the ground station fused
  msg::TickClose close_;              // the open tick's close, kept to send again
  std::size_t relayed_ = 0;           // its uplinks so far
  std::vector<msg::Uplink> spare_uplinks_;  // slots not needed this step, kept with their storage
  msg::SensorFrame frame_;            // scratch, reused: every tick's messages
  msg::Downlink downlink_;            // would otherwise churn the heap
  msg::MapDelta delta_;               // the map's change of the step, from the claims
  bool have_claims_ = false;
  bool snapshot_seen_ = false;
  double evidence_gain_ = 0;
  bool ground_reported_ = false;
  std::string events_;
  long long deadline_misses_ = 0, late_uplinks_ = 0;
  long long delayed_uplinks_ = 0, records_delayed_ = 0, delay_steps_ = 0;
  double delay_ms_sum_ = 0, delay_ms_max_ = 0;
  long long ignored_actions_ = 0, ignored_uplinks_ = 0;
  int rejoins_ = 0;
};

}  // namespace swarm::sim
