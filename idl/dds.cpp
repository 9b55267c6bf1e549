#include "idl/dds.hpp"

namespace swarm::dds {

Error::Error(const std::string& call, dds_return_t code)
    : std::runtime_error(call + " failed: " + dds_strretcode(code)), code_(code) {}

Qos& Qos::reliable(std::chrono::milliseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(max_blocking.count()));
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
  return *this;
}
Qos& Qos::keep_last(int depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::partition(const std::string& name) {
  dds_qset_partition1(qos_, name.c_str());
  return *this;
}
Qos& Qos::liveliness_lease(std::chrono::milliseconds lease) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(lease.count()));
  return *this;
}

Participant::Participant(dds_domainid_t domain)
    : Entity(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.get()), "dds_create_waitset")) {}

bool WaitSet::wait(std::chrono::milliseconds timeout) const {
  return check(dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(timeout.count())), "dds_waitset_wait") > 0;
}

namespace {
std::string config(const std::string& interface_xml, const std::vector<std::string>& peers, int participants) {
  std::string peer_xml;
  for (const auto& peer : peers) peer_xml += "<Peer address=\"" + peer + "\"/>";
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces>" + interface_xml +
         "</Interfaces><AllowMulticast>false</AllowMulticast></General>"
         // A short lease: a killed process's readers are dropped within 2 s, so
         // reliable writers stop waiting on them.
         "<Discovery><LeaseDuration>2s</LeaseDuration><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
         std::to_string(participants) + "</MaxAutoParticipantIndex><Peers>" + peer_xml +
         "</Peers></Discovery></Domain></CycloneDDS>";
}
}  // namespace

std::string loopback_config(int participants) {
  return config("<NetworkInterface name=\"lo\"/>", {"127.0.0.1"}, participants);
}

std::string interface_config(const std::string& interface, const std::vector<std::string>& peers, int participants) {
  return config("<NetworkInterface name=\"" + interface + "\"/>", peers, participants);
}

}  // namespace swarm::dds
