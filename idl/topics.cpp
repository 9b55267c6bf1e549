#include "idl/topics.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "swarm_ros2.h"

namespace swarm::dds {

namespace {
Qos partition_qos(const std::string& partition) {
  Qos qos;
  if (!partition.empty()) qos.partition(partition);
  return qos;
}
}  // namespace

Naming naming() {
  const char* text = std::getenv("SWARM_DDS_NAMING");
  const std::string value = text ? text : "";
  if (value.empty() || value == "swarm") return Naming::kSwarm;
  if (value == "ros2") return Naming::kRos2;
  throw std::invalid_argument("SWARM_DDS_NAMING '" + value + "': allowed: swarm (the default) or ros2");
}

std::string wire_topic_name(const std::string& name, const std::string& partition, Naming naming) {
  if (naming == Naming::kSwarm) return name;
  const std::string prefix = "swarm_";
  const std::string topic = name.compare(0, prefix.size(), prefix) == 0 ? name.substr(prefix.size()) : name;
  // A ROS 2 name's tokens may not start with a digit: partition uav/3 is uav_3.
  std::string part = partition;
  std::replace(part.begin(), part.end(), '/', '_');
  return "rt/swarm/" + (part.empty() ? "" : part + "/") + topic;
}

namespace {
// Our type and its ROS 2-named twin, generated from the same IDL text: the
// same members in the same order, so one C sample serves both descriptors.
template <class Ours, class Ros2>
constexpr std::pair<const dds_topic_descriptor_t*, const dds_topic_descriptor_t*> twin(
    const dds_topic_descriptor_t& ours, const dds_topic_descriptor_t& ros2) {
  static_assert(sizeof(Ours) == sizeof(Ros2) && alignof(Ours) == alignof(Ros2), "the twins have one layout");
  return {&ours, &ros2};
}
#define SWARM_TWIN(T) twin<swarm_##T, swarm_msgs_msg_dds__##T##_>(swarm_##T##_desc, swarm_msgs_msg_dds__##T##__desc)
}  // namespace

const dds_topic_descriptor_t& ros2_descriptor(const dds_topic_descriptor_t& ours) {
  static const std::pair<const dds_topic_descriptor_t*, const dds_topic_descriptor_t*> twins[] = {
      SWARM_TWIN(ScenarioMsg),    SWARM_TWIN(EpisodeStart),  SWARM_TWIN(Hello),      SWARM_TWIN(EpisodeReport),
      SWARM_TWIN(SensorBundle),   SWARM_TWIN(UplinkBundle),  SWARM_TWIN(TickClose),  SWARM_TWIN(Claims),
      SWARM_TWIN(DownlinkBundle), SWARM_TWIN(MapDelta),      SWARM_TWIN(BeliefSnapshot), SWARM_TWIN(StepReport),
      SWARM_TWIN(ActionBundle),   SWARM_TWIN(PolicyCommand), SWARM_TWIN(PolicyAck),  SWARM_TWIN(ViewFrame)};
  for (const auto& [swarm, ros2] : twins)
    if (swarm == &ours) return *ros2;
  throw std::logic_error(std::string("no ROS 2 name for the type ") + ours.m_typename);
}
#undef SWARM_TWIN

Qos writer_side(const Qos& topic_qos) {
  Qos qos = topic_qos.copy();
  dds_history_kind_t kind = DDS_HISTORY_KEEP_LAST;
  int32_t depth = 1;
  if (dds_qget_history(qos.get(), &kind, &depth) && kind == DDS_HISTORY_KEEP_ALL) qos.keep_last(kWriterDepth);
  return qos;
}

const Publisher& Node::publisher(const std::string& partition) {
  for (const auto& [name, publisher] : publishers_)
    if (name == partition) return publisher;
  publishers_.emplace_back(partition, Publisher(participant_, partition_qos(partition)));
  return publishers_.back().second;
}

const Subscriber& Node::subscriber(const std::string& partition) {
  for (const auto& [name, subscriber] : subscribers_)
    if (name == partition) return subscriber;
  subscribers_.emplace_back(partition, Subscriber(participant_, partition_qos(partition)));
  return subscribers_.back().second;
}

}  // namespace swarm::dds
