#pragma once
// The emulation's topics, partitions and QoS, chosen in one place.
//
// | topic            | partition(s)            | QoS                                   |
// |------------------|-------------------------|---------------------------------------|
// | ScenarioMsg      | (default)               | durable: reliable, transient-local    |
// | EpisodeStart     | (default)               | durable                               |
// | Hello            | (default)               | durable                               |
// | EpisodeReport    | (default)               | durable                               |
// | SensorBundle     | uav/F (a host's first)  | step: reliable, keep-all              |
// | UplinkBundle     | air (foreign: ground)   | step                                  |
// | TickClose        | ground (uplinks bundled)| step                                  |
// | Claims           | ground (acks, delta)    | step                                  |
// | DownlinkBundle   | uav/F                   | step                                  |
// | MapDelta         | map                     | step                                  |
// | BeliefSnapshot   | ground, then map        | step                                  |
// | StepReport       | (default)               | step                                  |
// | ActionBundle     | (default)               | step + liveliness lease (dead agents) |
// | PolicyCommand    | (default)               | durable (reaches agents matched late) |
// | PolicyAck        | (default)               | durable                               |
// | ViewFrame        | (default)               | view: best effort, keep-last 1        |
//
// A tick's messages are bundled per agent process, not per UAV: the frames
// and downlinks of the UAVs one process hosts travel in one message on the
// partition of its first UAV, its uplinks and actions in one each, and the
// map's change (and a snapshot) goes once to the `map` partition for every
// UAV the channel reaches. So a tick costs a few messages per process, and
// the bytes grow with K, not K² (docs/dds.md, "Traffic").
// Step traffic is reliable; readers keep all: in lockstep nothing may be lost
// or overwritten. Writers keep the last kWriterDepth samples (writer_side), so
// that no reader can hold a writer back. Durable topics let late joiners (a restarted agent,
// the launcher) read what was said before they came. Messages are bundled so
// that a tick costs one message per UAV and hop: every DDS delivery wakes a
// receive thread and a reader, and those wake-ups bound the tick rate.
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "idl/dds.hpp"
#include "swarm.h"

namespace swarm::dds {

inline Qos step_qos() { return std::move(Qos().reliable().keep_all()); }
inline Qos durable_qos() { return std::move(Qos().reliable().keep_all().transient_local()); }
// What viewers and other tools watch: a writer with this QoS never waits for
// a reader, so a stalled watcher cannot slow the run.
inline Qos view_qos() { return std::move(Qos().best_effort().keep_last(1)); }
inline Qos action_qos() { return std::move(Qos().reliable().keep_all().liveliness_lease(std::chrono::seconds(2))); }

inline std::string uav_partition(int uav) { return "uav/" + std::to_string(uav); }
constexpr const char* kAirPartition = "air";
constexpr const char* kGroundPartition = "ground";
constexpr const char* kMapPartition = "map";

enum Role : int { kSimulatorRole = 0, kGroundStationRole = 1, kAgentRole = 2 };

// How topics and types are named on the wire (docs/dds.md, "ROS 2 names"):
// ours (swarm_view of swarm::ViewFrame, partitions uav/k, map, air, ground),
// or ROS 2's, so that ROS 2 tools over rmw_cyclonedds can read a run: topic
// rt/swarm/[<partition, / as _>/]<name> in the default partition (ROS 2 uses none),
// type swarm_msgs::msg::dds_::<Type>_ (ros2/swarm_msgs/msg/<Type>.msg). Every
// process of a run must use the same: SWARM_DDS_NAMING, or --ros2-names.
enum class Naming { kSwarm, kRos2 };
// SWARM_DDS_NAMING: unset or "swarm", or "ros2"; throws std::invalid_argument
// naming what is allowed.
Naming naming();
// A topic's name on the wire: `name` (swarm_<topic>) as it is, or ROS 2's.
std::string wire_topic_name(const std::string& name, const std::string& partition, Naming naming);
// The ROS 2-named descriptor of one of our topics' types.
const dds_topic_descriptor_t& ros2_descriptor(const dds_topic_descriptor_t& ours);

struct Topics {
  explicit Topics(const Participant& p)
      : scenario(p, swarm_ScenarioMsg_desc, "swarm_scenario", durable_qos()),
        episode_start(p, swarm_EpisodeStart_desc, "swarm_episode_start", durable_qos()),
        hello(p, swarm_Hello_desc, "swarm_hello", durable_qos()),
        episode_report(p, swarm_EpisodeReport_desc, "swarm_episode_report", durable_qos()),
        sensor(p, swarm_SensorBundle_desc, "swarm_sensor", step_qos()),
        uplink(p, swarm_UplinkBundle_desc, "swarm_uplink", step_qos()),
        tick_close(p, swarm_TickClose_desc, "swarm_tick_close", step_qos()),
        claims(p, swarm_Claims_desc, "swarm_claims", step_qos()),
        downlink(p, swarm_DownlinkBundle_desc, "swarm_downlink", step_qos()),
        map_delta(p, swarm_MapDelta_desc, "swarm_map_delta", step_qos()),
        snapshot(p, swarm_BeliefSnapshot_desc, "swarm_belief_snapshot", step_qos()),
        step_report(p, swarm_StepReport_desc, "swarm_step_report", step_qos()),
        action(p, swarm_ActionBundle_desc, "swarm_action", action_qos()),
        policy_command(p, swarm_PolicyCommand_desc, "swarm_policy_command", durable_qos()),
        policy_ack(p, swarm_PolicyAck_desc, "swarm_policy_ack", durable_qos()),
        view(p, swarm_ViewFrame_desc, "swarm_view", view_qos()) {}

  Topic<swarm_ScenarioMsg> scenario;
  Topic<swarm_EpisodeStart> episode_start;
  Topic<swarm_Hello> hello;
  Topic<swarm_EpisodeReport> episode_report;
  Topic<swarm_SensorBundle> sensor;
  Topic<swarm_UplinkBundle> uplink;
  Topic<swarm_TickClose> tick_close;
  Topic<swarm_Claims> claims;
  Topic<swarm_DownlinkBundle> downlink;
  Topic<swarm_MapDelta> map_delta;
  Topic<swarm_BeliefSnapshot> snapshot;
  Topic<swarm_StepReport> step_report;
  Topic<swarm_ActionBundle> action;
  Topic<swarm_PolicyCommand> policy_command;
  Topic<swarm_PolicyAck> policy_ack;
  Topic<swarm_ViewFrame> view;
};

// How many samples a writer keeps for a reader that has not acknowledged them.
// A reliable keep-all writer would keep them all and, once its history is
// full, block until that reader takes (up to max_blocking_time): a watcher
// that never takes would stall the run. With keep-last, a sample that
// reader has not acknowledged is overwritten after kWriterDepth newer ones
// (it gets a gap). The run's own readers acknowledge within the step (a
// writer has at most a few samples in flight to them), so they lose nothing;
// readers keep all (what they have received waits until taken).
constexpr int kWriterDepth = 8;
Qos writer_side(const Qos& topic_qos);

// A participant with the swarm's topics and one publisher and subscriber per
// partition it uses.
class Node {
 public:
  explicit Node(dds_domainid_t domain) : participant_(domain), topics_(participant_), naming_(naming()) {}
  const Participant& participant() const { return participant_; }
  const Topics& topics() const { return topics_; }

  // A writer with the topic's QoS but a bounded history (writer_side): it
  // never waits for a reader that does not acknowledge.
  // Errors name the topic and partition: under access control, a writer or
  // reader the permissions do not grant is refused here.
  template <class T>
  Writer<T> writer(const Topic<T>& topic, const std::string& partition, const Qos& qos) {
    try {
      if (naming_ == Naming::kRos2) return Writer<T>(publisher(""), ros2_topic(topic, partition), writer_side(qos));
      return Writer<T>(publisher(partition), topic, writer_side(qos));
    } catch (const Error& e) {
      throw Error("writing " + topic.name() + " in partition '" + partition + "': dds_create_writer", e.code());
    }
  }
  template <class T>
  Reader<T> reader(const Topic<T>& topic, const std::string& partition, const Qos& qos) {
    try {
      if (naming_ == Naming::kRos2) return Reader<T>(subscriber(""), ros2_topic(topic, partition), qos);
      return Reader<T>(subscriber(partition), topic, qos);
    } catch (const Error& e) {
      throw Error("reading " + topic.name() + " in partition '" + partition + "': dds_create_reader", e.code());
    }
  }

 private:
  const Publisher& publisher(const std::string& partition);
  const Subscriber& subscriber(const std::string& partition);
  // ROS 2 names fold the partition into the topic's name: a topic per partition.
  template <class T>
  const Topic<T>& ros2_topic(const Topic<T>& topic, const std::string& partition) {
    const std::string name = wire_topic_name(topic.name(), partition, Naming::kRos2);
    auto& slot = ros2_topics_[name];
    if (!slot) slot = std::make_shared<Topic<T>>(topic.renamed(name, ros2_descriptor(topic.descriptor())));
    return *static_cast<const Topic<T>*>(slot.get());
  }

  Participant participant_;
  Topics topics_;
  Naming naming_;
  std::map<std::string, std::shared_ptr<void>> ros2_topics_;
  std::vector<std::pair<std::string, Publisher>> publishers_;
  std::vector<std::pair<std::string, Subscriber>> subscribers_;
};

}  // namespace swarm::dds
