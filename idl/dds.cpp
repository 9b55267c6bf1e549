#include "idl/dds.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <iterator>
#include <malloc.h>
#include <memory>
#include <stdexcept>

#include "idl/security_detail.hpp"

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

namespace {
ParticipantKey key_of(const dds_guid_t& guid) {
  ParticipantKey key;
  std::copy(std::begin(guid.v), std::end(guid.v), key.begin());
  return key;
}
}  // namespace

namespace {
std::atomic<long long> written_samples{0};
}  // namespace

long long take_samples_written() { return written_samples.exchange(0, std::memory_order_relaxed); }
void count_written() { written_samples.fetch_add(1, std::memory_order_relaxed); }

namespace {
// The endpoints matched with `entity`, by `get_matched` (Cyclone's
// dds_get_matched_subscriptions or _publications, named `call`).
template <class GetMatched>
std::vector<dds_instance_handle_t> matched(dds_entity_t entity, GetMatched get_matched, const char* call) {
  const dds_return_t count = check(get_matched(entity, nullptr, 0), call);
  std::vector<dds_instance_handle_t> handles(static_cast<std::size_t>(count));
  const dds_return_t filled = check(get_matched(entity, handles.data(), handles.size()), call);
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(filled)));  // some may have gone meanwhile
  return handles;
}
}  // namespace

bool reaches(dds_entity_t writer, const ParticipantKey& participant) {
  for (const dds_instance_handle_t reader : matched(writer, dds_get_matched_subscriptions, "dds_get_matched_subscriptions")) {
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_subscription_data(writer, reader);
    if (endpoint == nullptr) continue;
    const bool same = key_of(endpoint->participant_key) == participant;
    dds_builtintopic_free_endpoint(endpoint);
    if (same) return true;
  }
  return false;
}

bool hears(dds_entity_t reader, const ParticipantKey& participant) {
  for (const dds_instance_handle_t writer : matched(reader, dds_get_matched_publications, "dds_get_matched_publications"))
    if (participant_of(reader, writer) == participant) return true;
  return false;
}

std::optional<ParticipantKey> participant_of(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, publication);
  if (endpoint == nullptr) return std::nullopt;
  const ParticipantKey key = key_of(endpoint->participant_key);
  dds_builtintopic_free_endpoint(endpoint);
  return key;
}

namespace {
// Cyclone frees a receive buffer (256 KiB, see config()) once every sample in
// it is taken. glibc's dynamic thresholds rise when the first mapped block is
// freed (mmap to its size, trim to twice that), so from then on these buffers
// came from the heap, where one freed below a live block stays resident: in
// the soak the launcher's resident size crept by 5.5% in 10 minutes while its
// live heap moved by under 0.3 MB (massif; BENCHMARKS.md). Fixed thresholds map
// such a buffer whenever the heap must grow for it, unmap it whole when freed,
// and hand a heap top over 128 KiB back. Both are set: setting one stops glibc
// adjusting either, but the trim threshold may have risen already.
void keep_receive_buffers_mapped() {
  mallopt(M_MMAP_THRESHOLD, 128 << 10);
  mallopt(M_TRIM_THRESHOLD, 128 << 10);
}

}  // namespace

// A sample over 128 KiB (a snapshot of a 128 × 128 map is 256 KiB; it is
// assembled from fragments, decoded and copied on every hop) was mapped,
// faulted in page by page and unmapped each time: on this VM's
// paravirtualised page faults that made K = 16 on large.yaml run at 200
// ticks/s instead of ~700 (BENCHMARKS.md, "Traffic"). The step processes keep
// such blocks in the heap instead, and give the heap's free pages back once
// an episode (malloc_trim), which bounds what the soak's creep was about.
void reuse_heap_for_large_samples() {
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
}

void release_free_heap() { malloc_trim(0); }

namespace {

dds_entity_t create_participant(dds_domainid_t domain) {
  keep_receive_buffers_mapped();
  const std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(dds_create_qos(), &dds_delete_qos);
  apply_identity(qos.get());  // a secured domain: this process's identity
  return check(dds_create_participant(domain, qos.get(), nullptr), "dds_create_participant");
}
}  // namespace

Participant::Participant(dds_domainid_t domain) : Entity(create_participant(domain)) {}

ParticipantKey Participant::key() const {
  dds_guid_t guid;
  check(dds_get_guid(get(), &guid), "dds_get_guid");
  return key_of(guid);
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.get()), "dds_create_waitset")) {}

bool WaitSet::wait(std::chrono::milliseconds timeout) const {
  ++wakeups_;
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
         "</Peers></Discovery>"
         // A deleted writer does not linger for acknowledgements: the
         // processes wait for their readers before they exit (with a bound),
         // and a reader that never acknowledges must not hold an exit up for
         // a second per writer.
         "<Internal><WriterLingerDuration>10ms</WriterLingerDuration></Internal>"
         // Receive buffers of 256 KiB in chunks of 32 KiB, not 1 MiB in 128 KiB:
         // a buffer is freed only when every sample in it is taken, so in real
         // time (late samples waiting in readers) whole megabytes stayed
         // resident at a time and the resident size swung by ±1.5 MB
         // (BENCHMARKS.md, the soak). Our datagrams are ≤ 14,720 B (Cyclone's
         // MaxMessageSize), far below either size.
         "<Sizing><ReceiveBufferSize>256KiB</ReceiveBufferSize><ReceiveBufferChunkSize>32KiB</ReceiveBufferChunkSize>"
         "</Sizing></Domain></CycloneDDS>";
}
}  // namespace

std::string loopback_config(int participants) {
  return config("<NetworkInterface name=\"lo\"/>", {"127.0.0.1"}, participants);
}

namespace {
constexpr const char* kWireLossVariable = "SWARM_DDS_WIRE_LOSS";

int parse_wire_loss(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  int permille = -1;
  try {
    permille = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || permille < 0 || permille > 1000)
    throw std::invalid_argument(what + " '" + text +
                                "': expected datagrams lost per mille, an integer in [0, 1000] (50: 5%)");
  return permille;
}

std::string internal_fragment(const std::string& elements) {
  return ",<CycloneDDS><Domain id=\"any\"><Internal>" + elements + "</Internal></Domain></CycloneDDS>";
}

// `config` with the wire loss and the recovery timing in force, each unless
// it has its own (a configuration a caller brought, or one made already).
std::string with_loss_settings(std::string config) {
  const int permille = wire_loss_permille();
  if (permille > 0 && config.find("XmitLossiness") == std::string::npos)
    config += internal_fragment("<Test><XmitLossiness>" + std::to_string(permille) + "</XmitLossiness></Test>");
  if (recovery() == Recovery::kFast && config.find("HeartbeatInterval") == std::string::npos)
    config += internal_fragment(
        // A writer with samples not acknowledged by every reader sends a
        // heartbeat asking for acknowledgements 1 ms after it wrote (and
        // with the sample itself when it writes again after 0.8 ms or more),
        // not after 100 ms: a reader learns of a lost datagram within ~1 ms
        // and asks for it again.
        "<HeartbeatInterval min=\"500us\" minsched=\"500us\">1ms</HeartbeatInterval>"
        // A reader asks again for a sample still missing at each heartbeat
        // (every ~1 ms while it is missing), not 100 ms after it last asked:
        // the answer to its first request may have been lost too.
        "<NackDelay>0ms</NackDelay>"
        // Without heartbeats (a writer that stopped sending them) it asks
        // again after 5 ms, not 3 s.
        "<AutoReschedNackDelay>5ms</AutoReschedNackDelay>");
  return config;
}
}  // namespace

Recovery recovery() {
  const char* chosen = std::getenv("SWARM_DDS_RECOVERY");
  if (chosen && *chosen) {
    const std::string value = chosen;
    if (value == "fast") return Recovery::kFast;
    if (value == "lazy") return Recovery::kLazy;
    throw std::invalid_argument("SWARM_DDS_RECOVERY '" + value + "': allowed: fast or lazy");
  }
  const char* interface = std::getenv("SWARM_DDS_INTERFACE");
  return wire_loss_permille() > 0 || (interface && *interface) ? Recovery::kFast : Recovery::kLazy;
}

int wire_loss_permille() {
  const char* value = std::getenv(kWireLossVariable);
  return value && *value ? parse_wire_loss(value, kWireLossVariable) : 0;
}

void use_wire_loss(const std::string& text) {
  const int permille = parse_wire_loss(text, "--wire-loss");
  setenv(kWireLossVariable, std::to_string(permille).c_str(), 1);
  const char* given = std::getenv("CYCLONEDDS_URI");
  if (given && *given) setenv("CYCLONEDDS_URI", with_loss_settings(given).c_str(), 1);
}

std::string ensure_local_config(int participants) {
  const char* given = std::getenv("CYCLONEDDS_URI");
  if (given && *given) {
    const std::string config = with_loss_settings(given);
    setenv("CYCLONEDDS_URI", config.c_str(), 1);
    return config;
  }
  const char* interface = std::getenv("SWARM_DDS_INTERFACE");
  const char* peers = std::getenv("SWARM_DDS_PEERS");
  const std::string config = with_loss_settings(
      interface && *interface
          ? interface_config(interface, parse_network(interface, peers ? peers : "").peers, participants)
          : loopback_config(participants));
  setenv("CYCLONEDDS_URI", config.c_str(), 1);
  return config;
}

std::string interface_config(const std::string& interface, const std::vector<std::string>& peers, int participants) {
  return config("<NetworkInterface name=\"" + interface + "\"/>", peers, participants);
}

namespace {
// Names that go into the XML configuration as they are.
bool plain_name(const std::string& text) {
  return !text.empty() && text.size() <= 253 &&
         text.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789.-_:[]") == std::string::npos;
}
}  // namespace

Network parse_network(const std::string& interface, const std::string& peers) {
  if (!plain_name(interface))
    throw std::invalid_argument("--interface '" + interface +
                                "': expected a network interface's name, e.g. eth0 (letters, digits, . - _ :)");
  Network network{interface, {}};
  std::size_t start = 0;
  while (start <= peers.size()) {
    const std::size_t end = std::min(peers.find(',', start), peers.size());
    const std::string peer = peers.substr(start, end - start);
    if (!peer.empty()) {
      if (!plain_name(peer))
        throw std::invalid_argument("--peers: '" + peer + "' is not an address or host name (e.g. 10.0.0.2 or node2)");
      network.peers.push_back(peer);
    }
    start = end + 1;
  }
  if (network.peers.empty())
    throw std::invalid_argument("--interface " + interface +
                                " needs --peers A,B,...: the address of every host of the run (discovery is unicast: "
                                "multicast stays off)");
  return network;
}

void use_network(const Network& network, int participants) {
  std::string peers;
  for (const auto& peer : network.peers) peers += (peers.empty() ? "" : ",") + peer;
  setenv("SWARM_DDS_INTERFACE", network.interface.c_str(), 1);
  setenv("SWARM_DDS_PEERS", peers.c_str(), 1);
  setenv("CYCLONEDDS_URI", with_loss_settings(interface_config(network.interface, network.peers, participants)).c_str(), 1);
}

}  // namespace swarm::dds
