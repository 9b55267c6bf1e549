#include "idl/topics.hpp"

namespace swarm::dds {

namespace {
Qos partition_qos(const std::string& partition) {
  Qos qos;
  if (!partition.empty()) qos.partition(partition);
  return qos;
}
}  // namespace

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
