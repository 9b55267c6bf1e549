// swarm-sim: the simulator process. Owns ground truth and the clock, draws the
// sensors, and is the radio channel: it relays uplink and downlink traffic
// between partitions only while a UAV stands on an accessible cell.
//
//   swarm-sim <scenario.yaml> [--set k=v ...] [--seed S] [--episodes N] [--domain D]
//             [--agent-timeout-ms T] [--mode lockstep|realtime] [--record FILE]
#include <algorithm>
#include <functional>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "idl/evidence_msg.hpp"
#include "idl/process.hpp"
#include "idl/view_msg.hpp"
#include "sim/simulator.hpp"
#include "sim/view_tracker.hpp"

namespace {

using namespace swarm;
using std::chrono::milliseconds;
constexpr milliseconds kStepTimeout{30000};
// Viewers get at most ~30 frames a second; a recording gets every step.
constexpr milliseconds kViewPeriod{33};

class SimProcess {
 public:
  SimProcess(const core::Scenario& scenario, std::uint64_t seed, int episodes, int domain, milliseconds agent_timeout,
             bool realtime, const std::string& record_path)
      : scenario_(scenario), seed_(seed), episodes_(episodes), agent_timeout_(agent_timeout), node_(domain),
        sim_(scenario), view_(scenario), joining_(node_.participant()), acting_(node_.participant()),
        relaying_(node_.participant()), closing_(node_.participant()), ending_(node_.participant()) {
    if (!record_path.empty()) {
      record_.open(record_path, std::ios::trunc);
      if (!record_) throw std::runtime_error("--record " + record_path + ": cannot open it for writing");
    }
    realtime_ = realtime;
    period_ = realtime ? std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(1.0 / scenario.dds_tick_hz))
                       : std::chrono::steady_clock::duration::zero();
    last_heard_.assign(scenario.uav_count, std::chrono::steady_clock::now());
    alive_.assign(scenario.uav_count, 1);
    rejoiner_.assign(scenario.uav_count, std::nullopt);
    host_.assign(scenario.uav_count, std::nullopt);
    const auto& t = node_.topics();
    scenario_writer_ = node_.writer(t.scenario, "", dds::durable_qos());
    start_writer_ = node_.writer(t.episode_start, "", dds::durable_qos());
    report_writer_ = node_.writer(t.episode_report, "", dds::durable_qos());
    step_writer_ = node_.writer(t.step_report, "", dds::step_qos());
    view_writer_ = node_.writer(t.view, "", dds::view_qos());
    swaps_reader_ = node_.reader(t.policy_ack, "", dds::durable_qos());
    close_writer_ = node_.writer(t.tick_close, dds::kGroundPartition, dds::step_qos());
    for (int k = 0; k < scenario.uav_count; ++k) {
      const std::string partition = dds::uav_partition(k);
      sensor_writers_.push_back(node_.writer(t.sensor, partition, dds::step_qos()));
      downlink_writers_.push_back(node_.writer(t.downlink, partition, dds::step_qos()));
      snapshot_relays_.push_back(node_.writer(t.snapshot, partition, dds::step_qos()));
    }
    acked_.assign(scenario.uav_count, 0);
    uplink_reader_ = node_.reader(t.uplink, dds::kAirPartition, dds::step_qos());
    claims_reader_ = node_.reader(t.claims, dds::kGroundPartition, dds::step_qos());
    snapshot_reader_ = node_.reader(t.snapshot, dds::kGroundPartition, dds::step_qos());
    action_reader_ = node_.reader(t.action, "", dds::action_qos());
    hello_reader_ = node_.reader(t.hello, "", dds::durable_qos());
    ground_reports_ = node_.reader(t.episode_report, "", dds::durable_qos());
    // A waitset a phase, each on the readers that phase takes from: a sample
    // waiting in a reader the phase does not take (a late uplink while the
    // actions are collected) would keep a shared waitset triggered, and the
    // wait would return at once until the phase ends: a spin.
    joining_.attach(hello_reader_);
    acting_.attach(action_reader_);
    acting_.attach(snapshot_reader_);
    acting_.attach(hello_reader_);
    relaying_.attach(uplink_reader_);
    relaying_.attach(snapshot_reader_);
    closing_.attach(claims_reader_);
    closing_.attach(snapshot_reader_);
    closing_.attach(hello_reader_);
    ending_.attach(ground_reports_);
    ending_.attach(hello_reader_);
  }

  int run() {
    publish_scenario();
    await_processes();
    for (int e = 0; e < episodes_; ++e) run_episode(e, seed_ + static_cast<std::uint64_t>(e));
    flush();
    return 0;
  }

 private:
  void publish_scenario() {
    const std::string yaml = core::to_yaml(scenario_);
    swarm_ScenarioMsg msg{};
    msg.run_id = const_cast<char*>("swarm");
    msg.seed = seed_;
    msg.episodes = episodes_;
    msg.yaml = const_cast<char*>(yaml.c_str());
    scenario_writer_.write(msg);
  }

  // Every UAV hosted by some agent process, a ground station, and every
  // writer matched with a reader *of the process that said hello for it*.
  // Counting matched readers is not enough: a watcher's reader on uav/k would
  // count, and the first frame would go out before the agent could hear it.
  // A hello from a participant that never matches (a foreign one) is a
  // candidate that never comes true; the real agent's still does.
  void await_processes() {
    using Key = dds::ParticipantKey;
    std::vector<std::set<Key>> hosts(scenario_.uav_count);
    std::set<Key> ground_stations;
    dds::wait_for(
        joining_,
        [&] {
          hello_reader_.take_each([&](const swarm_Hello& h, const dds_sample_info_t& info) {
            const auto sender = hello_reader_.sender(info);
            if (!sender) return;
            if (h.role == dds::kGroundStationRole) ground_stations.insert(*sender);
            if (h.role == dds::kAgentRole)
              for (int k : hosted_uavs(h)) hosts[k].insert(*sender);
          });
        },
        [&] {
          const auto ground_ready = [&](const Key& key) { return close_writer_.reaches(key); };
          const auto ground = std::find_if(ground_stations.begin(), ground_stations.end(), ground_ready);
          if (ground == ground_stations.end()) return false;
          ground_ = *ground;
          for (int k = 0; k < scenario_.uav_count; ++k) {
            const auto agent_ready = [&](const Key& key) {
              return sensor_writers_[k].reaches(key) && downlink_writers_[k].reaches(key) && snapshot_relays_[k].reaches(key);
            };
            const auto ready = std::find_if(hosts[k].begin(), hosts[k].end(), agent_ready);
            if (ready == hosts[k].end()) return false;
            host_[k] = *ready;
          }
          return true;
        },
        kStepTimeout,
        "the ground station and agents for all " + std::to_string(scenario_.uav_count) + " UAVs to join");
  }

  // Whether a message about UAV k may be taken: only from the process that
  // hosts it (said hello for it and was joined or rejoined as its agent). Any
  // other participant's actions and uplinks for k are ignored and counted: a
  // second agent for the same UAV, or, on a secured domain, an agent that
  // names a UAV it does not host (docs/security.md). A sender no longer known
  // (its writer gone before the take) cannot be checked and is taken.
  bool from_host(int k, const std::optional<dds::ParticipantKey>& sender, long long& ignored) {
    if (!sender || !host_[k] || *sender == *host_[k]) return true;
    ++ignored;
    return false;
  }

  void run_episode(int episode, std::uint64_t seed) {
    sim_.reset(seed);
    view_.start_episode(episode, seed);
    episode_now_ = episode;
    linked_now_.assign(scenario_.uav_count, 1);  // every UAV starts in range
    acked_.assign(scenario_.uav_count, 0);       // the ground station starts a new count too
    link_history_.assign(scenario_.uav_count, std::vector<std::uint8_t>(scenario_.horizon + 2, 0));
    latencies_ms_.clear();
    deadline_misses_ = late_uplinks_ = 0;
    publish_start(episode, seed);
    std::vector<int> actions(scenario_.uav_count);
    auto tick_start = std::chrono::steady_clock::now() + period_;
    std::chrono::steady_clock::time_point first_step{};
    while (!sim_.done()) {
      const int t = sim_.time() + 1;
      // Lockstep waits for every live agent; real time takes what came by the tick.
      if (realtime_) collect_actions(episode, t, actions, tick_start, true);
      else collect_actions(episode, t, actions, std::chrono::steady_clock::now() + agent_timeout_, false);
      const auto started = realtime_ ? tick_start : std::chrono::steady_clock::now();
      if (t == 1) first_step = started;
      sim_.begin_step(actions);
      linked_before_ = linked_now_;
      // A UAV whose agent is lost is out of the protocol: no uplink, no claims.
      for (int k = 0; k < scenario_.uav_count; ++k) {
        linked_now_[k] = sim_.linked(k) && alive_[k];
        link_history_[k][t] = linked_now_[k];
      }
      for (int k = 0; k < scenario_.uav_count; ++k) {
        const auto& readings = sim_.sense(k);  // drawn for every UAV: the streams stay aligned
        if (!alive_[k]) continue;
        send_frame(k, t, readings);
        view_.drew(k, readings.size());
      }
      relay_uplinks(episode, t, realtime_ ? started + period_ / 2 : std::chrono::steady_clock::now() + agent_timeout_);
      close_tick(episode, t);
      const swarm_StepReport report = finish_step(episode, t);
      send_downlinks(report);
      step_writer_.write(report);
      publish_view(report.done);
      latencies_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
      tick_start += period_;
    }
    stepping_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - first_step).count();
    close_episode(episode);
    if (ignored_actions_ + ignored_uplinks_ > 0)
      note("ignored " + std::to_string(ignored_actions_) + " actions and " + std::to_string(ignored_uplinks_) +
           " uplinks from processes that do not host their UAV");
    ignored_actions_ = ignored_uplinks_ = 0;
    publish_report(episode, seed);
    if (record_.is_open()) record_.flush();
  }

  // The step for viewers (sampled) and for the recording (every step).
  void publish_view(bool last) {
    swaps_reader_.take_each([&](const swarm_PolicyAck& a) {
      view_.note("step " + std::to_string(sim_.time()) + ": UAV " + std::to_string(a.uav) + " " +
                 (a.ok ? "swapped its policy: " : "refused a policy swap: ") + a.message);
    });
    const auto now = std::chrono::steady_clock::now();
    const bool sample = last || now - last_view_ >= kViewPeriod;
    if (record_.is_open() || sample) {
      view::Frame& frame = view_.frame(sim_, alive_, acked_, realtime_, deadline_misses_);
      frame.events = view_.step_events();
      // Flushed a line at a time, so that a run stopped mid-episode leaves
      // whole frames behind.
      if (record_.is_open() && !(record_ << view::to_json(frame) << '\n' << std::flush))
        throw std::runtime_error("--record: cannot write the recording (disk full?)");
      if (sample) {
        frame.events = view_.take_unsent_events();
        dds::write_view(view_writer_, frame);
        last_view_ = now;
      }
    }
    view_.end_step();
  }

  void publish_start(int episode, std::uint64_t seed) {
    const auto& world = sim_.world();
    std::vector<std::uint8_t> blocked = world.blocked;
    std::vector<std::int32_t> starts;
    for (const auto c : world.starts) starts.push_back(world.grid.flat(c));
    swarm_EpisodeStart msg{};
    msg.episode = episode;
    msg.seed = seed;
    dds::borrow(msg.blocked, blocked);
    dds::borrow(msg.start_cells, starts);
    start_writer_.write(msg);
  }

  // Relays the ground station's snapshots to the UAVs the channel reaches, and
  // counts those that arrived for step `t`.
  void pump_downlink(int t = -1) {
    snapshot_reader_.take_each([&](const swarm_BeliefSnapshot& s) {
      if (valid_uav(s.uav) && linked_now_[s.uav]) snapshot_relays_[s.uav].write(s);
      snapshots_seen_ += s.t == t ? 1 : 0;
    });
  }

  // The ground station snapshots its map for each UAV newly in range.
  int expected_snapshots() const {
    int expected = 0;
    for (int k = 0; k < scenario_.uav_count; ++k) expected += linked_now_[k] && !linked_before_[k];
    return expected;
  }

  // One message per live UAV: the step's outcome, and the ack and the map's
  // change where the channel reaches it (every UAV with an ideal downlink).
  void send_downlinks(const swarm_StepReport& report) {
    const bool gated = scenario_.downlink == core::Downlink::kGated;
    for (int k = 0; k < scenario_.uav_count; ++k) {
      if (!alive_[k]) continue;
      swarm_Downlink d{};
      d.episode = report.episode;
      d.t = report.t;
      d.uav = k;
      d.reward = report.reward;
      d.done = report.done;
      d.success = report.success;
      d.has_ack = linked_now_[k];
      d.acked = acked_[k];
      d.has_delta = !gated || linked_now_[k];
      d.snapshot = linked_now_[k] && !linked_before_[k];  // as the ground station decides (expected_snapshots)
      d.decay = delta_decay_;
      if (d.has_delta) dds::borrow(d.changed, delta_cells_);
      downlink_writers_[k].write(d);
    }
  }

  bool valid_uav(int uav) const { return uav >= 0 && uav < scenario_.uav_count; }

  // Actions for step t. Lockstep: every live agent's, and an agent silent
  // until `deadline` (the agent timeout) is lost: its UAV hovers until a new
  // agent for it says hello. Real time: whatever came by `deadline` (the tick);
  // a missing action means stay and counts as a deadline miss, and an agent
  // silent for the agent timeout is lost.
  void collect_actions(int episode, int t, std::vector<int>& actions, std::chrono::steady_clock::time_point deadline,
                       bool realtime) {
    std::vector<std::uint8_t> have(scenario_.uav_count, 0);
    take_hellos();
    for (int k = 0; k < scenario_.uav_count; ++k) {
      actions[k] = core::kStay;
      if (!alive_[k] && reaches_rejoiner(k)) {
        alive_[k] = 1, have[k] = 1;  // it acts from the next step
        host_[k] = rejoiner_[k];
        rejoiner_[k].reset();
        last_heard_[k] = std::chrono::steady_clock::now();
        view_.rejoined(k, acked_[k]);
        note("UAV " + std::to_string(k) + " rejoined at step " + std::to_string(t));
      }
      if (!alive_[k]) have[k] = 1;
    }
    auto missing = [&] {
      int count = 0;
      for (int k = 0; k < scenario_.uav_count; ++k) count += have[k] ? 0 : 1;
      return count;
    };
    dds::pump_until(
        acting_,
        [&] {
          pump_downlink();
          take_hellos();
          action_reader_.take_each([&](const swarm_Action& a, const dds_sample_info_t& info) {
            if (!valid_uav(a.uav) || a.episode != episode) return;
            const auto sender = action_reader_.sender(info);
            if (!alive_[a.uav]) return heard_from_lost(a.uav, sender);  // declared lost, yet it speaks
            if (!from_host(a.uav, sender, ignored_actions_)) return;
            last_heard_[a.uav] = std::chrono::steady_clock::now();
            if (a.t != t || have[a.uav]) return;
            actions[a.uav] = (a.move >= 0 && a.move < core::kActionCount) ? a.move : core::kStay;
            have[a.uav] = 1;
          });
        },
        [&] { return !realtime && missing() == 0; }, deadline);  // real time waits for the tick
    const auto now = std::chrono::steady_clock::now();
    std::string late;
    for (int k = 0; k < scenario_.uav_count; ++k) {
      if (have[k]) continue;
      if (realtime) {
        ++deadline_misses_;
        late += (late.empty() ? "" : ", ") + std::to_string(k);
      }
      if (!realtime || now - last_heard_[k] > agent_timeout_) {
        alive_[k] = 0;
        note("UAV " + std::to_string(k) + " lost at step " + std::to_string(t) + ": no action within " +
             std::to_string(agent_timeout_.count()) + " ms; it hovers");
      }
    }
    if (!late.empty()) view_.note("step " + std::to_string(t) + ": deadline missed by UAV " + late + " (it stays)");
  }

  // The UAVs of this run a hello says its agent hosts: its range clamped to
  // 0 .. uavs.count − 1, in 64-bit arithmetic, so that a bad hello (a foreign
  // participant's, or a huge count) can neither overflow nor loop for long.
  std::vector<int> hosted_uavs(const swarm_Hello& h) const {
    const long long first = std::max<long long>(0, h.uav);
    const long long last = std::min<long long>(scenario_.uav_count, static_cast<long long>(h.uav) + h.uav_count);
    std::vector<int> out;
    for (long long k = first; k < last; ++k) out.push_back(static_cast<int>(k));
    return out;
  }

  // Hellos after the start: an agent for a lost UAV, or a ground station
  // started again (swarm run --respawn) that must be sent the open tick.
  void take_hellos() {
    hello_reader_.take_each([&](const swarm_Hello& h, const dds_sample_info_t& info) {
      const auto sender = hello_reader_.sender(info);
      if (h.role == dds::kGroundStationRole && sender && sender != ground_) new_ground_ = sender;
      if (h.role != dds::kAgentRole) return;
      // A hello for a live UAV from another process is kept too: if the host
      // has died (in real time it is declared lost only after the agent
      // timeout), its UAV comes back with this process as soon as it is lost.
      for (int k : hosted_uavs(h))
        if (!alive_[k] || sender != host_[k]) heard_from_lost(k, sender);
    });
  }

  // A restarted ground station recovers from its journal the ticks it had
  // processed (ground_station/journal.hpp) and answers the last again; a tick
  // close it never received is sent again once it can hear us (`resend`).
  void resend_to_new_ground(const std::function<void()>& resend, const std::string& what) {
    take_hellos();
    if (!new_ground_ || !close_writer_.reaches(*new_ground_)) return;
    ground_ = new_ground_;
    new_ground_.reset();
    resend();
    note("the ground station rejoined at " + what + "; its tick close was sent again");
  }

  // The episode's end for the ground station, and its report waited for: a
  // ground station killed then would otherwise never report the episode (the
  // last of the run in particular), and a restarted one needs the end again.
  void close_episode(int episode) {
    swarm_TickClose over{};
    over.episode = episode;
    over.t = sim_.time() + 1;
    over.episode_over = true;
    close_writer_.write(over);
    bool reported = false;
    dds::wait_for(
        ending_,
        [&] {
          ground_reports_.take_each([&](const swarm_EpisodeReport& r) {
            reported = reported || (r.role == dds::kGroundStationRole && r.episode == episode);
          });
          resend_to_new_ground([&] { close_writer_.write(over); }, "the end of episode " + std::to_string(episode));
        },
        [&] { return reported; }, kStepTimeout, "the ground station's report of episode " + std::to_string(episode));
  }

  // A writer already gone (unknown sender) cannot take the UAV back.
  void heard_from_lost(int k, const std::optional<dds::ParticipantKey>& sender) {
    if (sender) rejoiner_[k] = sender;
  }

  // A lost UAV comes back once the process that spoke for it can hear us: our
  // frame, downlink and snapshot writers have matched its readers. Counting
  // matches is not enough: a killed agent's readers stay matched until its
  // lease runs out, and a frame sent before the new reader is matched is lost.
  bool reaches_rejoiner(int k) const {
    const auto& key = rejoiner_[k];
    return key && sensor_writers_[k].reaches(*key) && downlink_writers_[k].reaches(*key) &&
           snapshot_relays_[k].reaches(*key);
  }

  void note(const std::string& event) {
    std::fprintf(stderr, "swarm-sim: %s\n", event.c_str());
    events_ += event + "\n";
    view_.note(event);
  }

  void send_frame(int k, int t, const sim::Readings& readings) {
    frame_records_.clear();
    for (const auto& r : readings) frame_records_.push_back(dds::to_message(r));  // seq 0: the agent numbers them
    swarm_SensorFrame frame{};
    frame.episode = episode_now_;
    frame.uav = k;
    frame.t = t;
    frame.cell = sim_.world().grid.flat(sim_.position(k));
    frame.linked = sim_.linked(k);
    frame.acked = acked_[k];
    dds::borrow(frame.readings, frame_records_);
    sensor_writers_[k].write(frame);
  }

  // The gate: an uplink goes on to the ground only from a UAV with a link.
  // Waits until `deadline` for the linked UAVs' uplinks of step t. Lockstep: an
  // agent that sends none is lost (it may die between its action and its
  // uplink). Real time: a missing uplink is late; it is relayed with a later
  // step and fused then, weighted by its age.
  void relay_uplinks(int episode, int t, std::chrono::steady_clock::time_point deadline) {
    std::vector<std::uint8_t> have(scenario_.uav_count, 0);
    bundle_.clear();
    auto missing = [&] {
      int count = 0;
      for (int k = 0; k < scenario_.uav_count; ++k) count += linked_now_[k] && !have[k];
      return count;
    };
    dds::pump_until(
        relaying_,
        [&] {
          pump_downlink();
          uplink_reader_.take_each([&](const swarm_Uplink& u, const dds_sample_info_t& info) {
            // The link that counts is the one the UAV had when it sent (a late
            // uplink may arrive while the UAV is already in a blocked zone).
            if (!valid_uav(u.uav) || u.episode != episode || u.t < 1 || u.t > t || !link_history_[u.uav][u.t]) return;
            const auto sender = uplink_reader_.sender(info);
            if (!alive_[u.uav]) heard_from_lost(u.uav, sender);  // lost for being late, yet it speaks
            if (!from_host(u.uav, sender, ignored_uplinks_)) return;
            bundle_.push_back({u.uav, u.t, {u.records._buffer, u.records._buffer + u.records._length}});
            if (u.t == t) have[u.uav] = 1;
            else ++late_uplinks_;
          });
        },
        [&] { return missing() == 0; }, deadline);
    if (realtime_) return;
    for (int k = 0; k < scenario_.uav_count; ++k)
      if (linked_now_[k] && !have[k]) {
        alive_[k] = 0;
        linked_now_[k] = 0;
        note("UAV " + std::to_string(k) + " lost at step " + std::to_string(t) + ": no uplink within " +
             std::to_string(agent_timeout_.count()) + " ms; it hovers");
      }
  }

  void close_tick(int episode, int t) {
    std::vector<std::int32_t> uavs, cells;
    for (int k = 0; k < scenario_.uav_count; ++k)
      if (linked_now_[k]) {
        uavs.push_back(k);
        cells.push_back(sim_.world().grid.flat(sim_.position(k)));
      }
    std::vector<swarm_Uplink> uplinks(bundle_.size());
    for (std::size_t i = 0; i < bundle_.size(); ++i) {
      uplinks[i].episode = episode;
      uplinks[i].uav = bundle_[i].uav;
      uplinks[i].t = bundle_[i].t;
      dds::borrow(uplinks[i].records, bundle_[i].records);
    }
    swarm_TickClose msg{};
    msg.episode = episode;
    msg.t = t;
    dds::borrow(msg.linked_uavs, uavs);
    dds::borrow(msg.linked_cells, cells);
    dds::borrow(msg.uplinks, uplinks);
    close_writer_.write(msg);
  }

  swarm_StepReport finish_step(int episode, int t) {
    bool have = false;
    double gain = 0;
    snapshots_seen_ = 0;
    const int expected = expected_snapshots();
    dds::wait_for(
        closing_,
        [&] {
          pump_downlink(t);
          resend_to_new_ground([&] { close_tick(episode, t); }, "step " + std::to_string(t));
          claims_reader_.take_each([&](const swarm_Claims& c) {
            if (c.episode != episode || c.t != t || have) return;
            const int cells = scenario_.grid_size * scenario_.grid_size;
            for (std::uint32_t i = 0; i < c.cells._length; ++i)
              if (c.cells._buffer[i] >= 0 && c.cells._buffer[i] < cells) {
                view_.claimed(sim_, c.cells._buffer[i]);
                sim_.judge(c.cells._buffer[i]);
              }
            for (std::uint32_t i = 0; i < c.acks._length; ++i)
              if (valid_uav(c.acks._buffer[i].uav)) acked_[c.acks._buffer[i].uav] = c.acks._buffer[i].upto;
            delta_cells_.assign(c.changed._buffer, c.changed._buffer + c.changed._length);
            delta_decay_ = c.decay;
            for (const auto& d : delta_cells_)
              if (d.cell >= 0 && d.cell < cells) view_.changed(d.cell, d.t, d.n);
            view_.decay(c.decay);
            view_.synced(c.synced);
            gain = c.evidence_gain;
            have = true;
          });
        },
        [&] { return have && snapshots_seen_ >= expected; }, kStepTimeout,
        "the ground station's claims and downlink of step " + std::to_string(t));
    const auto& r = sim_.finish_step(gain);
    return {episode, t, r.reward, r.verified, r.false_claims, r.done, r.success};
  }

  void publish_report(int episode, std::uint64_t seed) {
    const auto& m = sim_.metrics();
    swarm_EpisodeReport report{};
    report.role = dds::kSimulatorRole;
    report.episode = episode;
    report.seed = seed;
    report.digest = sim_.trajectory().value();
    report.episode_return = m.episode_return;
    report.success = m.success;
    report.verified = m.verified;
    report.length = m.length;
    report.false_claims = m.false_claims;
    report.blocked_steps = m.blocked_steps;
    report.peak_freshness = m.peak_freshness;
    report.mean_freshness = m.mean_freshness;
    report.events = const_cast<char*>(events_.c_str());
    std::vector<double> sorted = latencies_ms_;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty()) {
      report.latency_p50_ms = sorted[sorted.size() / 2];
      report.latency_p99_ms = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    }
    report.deadline_misses = deadline_misses_;
    const long long wakeups =
        joining_.wakeups() + acting_.wakeups() + relaying_.wakeups() + closing_.wakeups() + ending_.wakeups();
    report.wakeups = wakeups - wakeups_reported_;
    wakeups_reported_ = wakeups;
    report.late_uplinks = late_uplinks_;
    report.seconds = stepping_seconds_;
    report_writer_.write(report);
    events_.clear();
  }

  // Lets reliable writers deliver what is queued before the process exits:
  // waits, 2 s at most in all, for every reader to acknowledge what was
  // written. A writer whose readers have not is named: a reader that never
  // acknowledges (a stalled watcher, or a process that is gone) must not keep
  // the simulator from exiting.
  void flush() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    const auto settle = [deadline](dds_entity_t writer, const std::string& what) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      const dds_return_t rc = dds_wait_for_acks(writer, DDS_MSECS(std::max<long long>(0, left.count())));
      if (rc != DDS_RETCODE_OK)
        std::fprintf(stderr, "swarm-sim: note: the %s were not all acknowledged before exit (%s): a reader "
                     "that does not acknowledge is attached\n", what.c_str(), dds_strretcode(rc));
    };
    settle(step_writer_.get(), "step reports");
    settle(report_writer_.get(), "episode reports");
    settle(close_writer_.get(), "tick closes");
    settle(start_writer_.get(), "episode starts");
    for (int k = 0; k < scenario_.uav_count; ++k) {
      settle(downlink_writers_[k].get(), "downlinks of UAV " + std::to_string(k));
      settle(snapshot_relays_[k].get(), "snapshots of UAV " + std::to_string(k));
    }
  }

  core::Scenario scenario_;
  std::uint64_t seed_;
  int episodes_;
  milliseconds agent_timeout_;
  std::vector<std::uint8_t> alive_;
  std::vector<std::optional<dds::ParticipantKey>> rejoiner_;  // who spoke for a lost UAV
  std::vector<std::optional<dds::ParticipantKey>> host_;      // the process each UAV's messages come from
  std::optional<dds::ParticipantKey> ground_, new_ground_;    // the ground station, and one started again
  long long ignored_actions_ = 0, ignored_uplinks_ = 0;  // from a process that does not host their UAV
  std::vector<std::chrono::steady_clock::time_point> last_heard_;
  bool realtime_;
  std::chrono::steady_clock::duration period_;
  std::vector<double> latencies_ms_;
  long long deadline_misses_ = 0, late_uplinks_ = 0;
  long long wakeups_reported_ = 0;  // the waits' returns up to the last episode report
  double stepping_seconds_ = 0;
  std::string events_;
  dds::Node node_;
  sim::Simulator sim_;
  sim::ViewTracker view_;
  std::ofstream record_;
  std::chrono::steady_clock::time_point last_view_{};
  // await_processes, collect_actions, relay_uplinks, finish_step, close_episode
  dds::WaitSet joining_, acting_, relaying_, closing_, ending_;
  std::vector<std::uint8_t> linked_now_, linked_before_;
  int snapshots_seen_ = 0;
  int episode_now_ = 0;
  std::vector<std::uint64_t> acked_;            // per UAV: the highest seq the ground station fused
  std::vector<std::vector<std::uint8_t>> link_history_;  // per UAV and step of the episode: linked?
  std::vector<swarm_StoredCell> delta_cells_;   // the map's change of the step
  double delta_decay_ = 1.0;
  struct Relayed {
    int uav;
    int t;
    std::vector<swarm_EvidenceMsg> records;
  };
  std::vector<Relayed> bundle_;                 // uplinks relayed this step
  std::vector<swarm_EvidenceMsg> frame_records_;
  dds::Writer<swarm_ScenarioMsg> scenario_writer_;
  dds::Writer<swarm_EpisodeStart> start_writer_;
  dds::Writer<swarm_EpisodeReport> report_writer_;
  dds::Writer<swarm_StepReport> step_writer_;
  dds::Writer<swarm_ViewFrame> view_writer_;
  dds::Reader<swarm_PolicyAck> swaps_reader_;
  dds::Writer<swarm_TickClose> close_writer_;
  std::vector<dds::Writer<swarm_SensorFrame>> sensor_writers_;
  std::vector<dds::Writer<swarm_Downlink>> downlink_writers_;
  std::vector<dds::Writer<swarm_BeliefSnapshot>> snapshot_relays_;
  dds::Reader<swarm_Uplink> uplink_reader_;
  dds::Reader<swarm_Claims> claims_reader_;
  dds::Reader<swarm_BeliefSnapshot> snapshot_reader_;
  dds::Reader<swarm_Action> action_reader_;
  dds::Reader<swarm_Hello> hello_reader_;
  dds::Reader<swarm_EpisodeReport> ground_reports_;  // every process's; the ground station's end an episode
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::dds::guarded_main("swarm-sim", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help") {
      std::puts("usage: swarm-sim <scenario.yaml> [--set key=value ...] [--seed S] [--episodes N] [--domain D] "
                "[--agent-timeout-ms T] [--mode lockstep|realtime] [--record FILE] [--secure DIR]");
      return args.empty() ? 2 : 0;
    }
    std::vector<std::string> overrides;
    for (std::size_t i = 1; i + 1 < args.size(); ++i)
      if (args[i] == "--set") overrides.push_back(args[i + 1]);
    const auto scenario = swarm::core::load_scenario_file(args[0], overrides);
    using swarm::dds::integer_option;
    const std::string seed_text = swarm::dds::option(args, "--seed", std::to_string(scenario.seed));
    if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--seed '" + seed_text + "': expected a non-negative integer");
    const auto seed = std::stoull(seed_text);
    const int episodes = static_cast<int>(integer_option(args, "--episodes", 1, 1, 1000000));
    const int domain = static_cast<int>(integer_option(args, "--domain", scenario.dds_domain, 0, 232));
    const std::chrono::milliseconds agent_timeout(integer_option(args, "--agent-timeout-ms", 2000, 50, 600000));
    const std::string mode = swarm::dds::option(args, "--mode", "lockstep");
    if (mode != "lockstep" && mode != "realtime")
      throw std::invalid_argument("--mode " + mode + ": allowed: lockstep or realtime");
    const std::string record = swarm::dds::option(args, "--record", "");
    swarm::dds::secure_if_asked(args, "simulator");
    return SimProcess(scenario, seed, episodes, domain, agent_timeout, mode == "realtime", record).run();
  });
}
