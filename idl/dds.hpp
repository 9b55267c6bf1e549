#pragma once
// A thin RAII layer over the Cyclone DDS C API: move-only handles that delete
// their entity, and every negative return turned into swarm::dds::Error naming
// the call and dds_strretcode. The only hand-written header that includes
// dds/dds.h.
#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

namespace swarm::dds {

class Error : public std::runtime_error {
 public:
  Error(const std::string& call, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns `rc` when it is not negative; throws Error naming `call` otherwise.
template <class Rc>
Rc check(Rc rc, const char* call) {
  if (rc < 0) throw Error(call, static_cast<dds_return_t>(rc));
  return rc;
}

// The GUID prefix of a participant: which process an endpoint belongs to.
using ParticipantKey = std::array<std::uint8_t, 16>;

// Whether `writer` has matched a reader of `participant`. A reader's match is
// seen by the writer only once discovery has run that way too, so a reader
// that matched the writer on its own side may not be reached yet.
bool reaches(dds_entity_t writer, const ParticipantKey& participant);
// Whether `reader` has matched a writer of `participant`: only then does what
// that writer writes reach the reader (a volatile reader that matches late
// never gets what was written before).
bool hears(dds_entity_t reader, const ParticipantKey& participant);
// How many samples this process has written, on every topic, since the last
// call: each process's episode report carries them, for `swarm run`'s
// traffic figures (samples per step).
long long take_samples_written();
void count_written();
// The step processes (simulator, ground station, agents) call this after
// their participant is made: large samples then reuse heap blocks rather than
// being mapped and faulted in afresh (idl/dds.cpp). They call
// release_free_heap() at every episode's end.
void reuse_heap_for_large_samples();
void release_free_heap();
// The participant of the matched writer `publication` of `reader`, if known.
std::optional<ParticipantKey> participant_of(dds_entity_t reader, dds_instance_handle_t publication);

// An owned entity; deleting it deletes its children too.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }

  dds_entity_t get() const { return handle_; }
  void reset() noexcept {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

// Owned QoS with chainable setters.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() {
    if (qos_) dds_delete_qos(qos_);
  }
  const dds_qos_t* get() const { return qos_; }
  // A copy to adjust, e.g. a writer's side of a topic's QoS.
  Qos copy() const {
    Qos out;
    dds_copy_qos(out.qos_, qos_);
    return out;
  }

  Qos& reliable(std::chrono::milliseconds max_blocking = std::chrono::seconds(10));
  Qos& best_effort();
  Qos& keep_all();
  Qos& keep_last(int depth);
  Qos& transient_local();
  Qos& partition(const std::string& name);
  Qos& liveliness_lease(std::chrono::milliseconds lease);

 private:
  dds_qos_t* qos_;
};

class Participant : public Entity {
 public:
  explicit Participant(dds_domainid_t domain);
  ParticipantKey key() const;
};

// A topic, created on first use: under access control (docs/security.md) a
// participant may create only the topics its permissions name, and every
// process holds the whole set of Topics.
template <class T>
class Topic {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor, std::string name, Qos qos)
      : Topic(participant.get(), descriptor, std::move(name), std::move(qos)) {}
  // The same topic under another name and type descriptor of the same layout
  // (ROS 2's names, topics.hpp).
  Topic renamed(std::string name, const dds_topic_descriptor_t& descriptor) const {
    return Topic(participant_, descriptor, std::move(name), qos_.copy());
  }
  dds_entity_t get() const {
    if (!entity_.get())
      entity_ = Entity(check(dds_create_topic(participant_, descriptor_, name_.c_str(), qos_.get(), nullptr),
                             ("dds_create_topic " + name_).c_str()));
    return entity_.get();
  }
  const std::string& name() const { return name_; }
  const dds_topic_descriptor_t& descriptor() const { return *descriptor_; }

 private:
  Topic(dds_entity_t participant, const dds_topic_descriptor_t& descriptor, std::string name, Qos qos)
      : participant_(participant), descriptor_(&descriptor), name_(std::move(name)), qos_(std::move(qos)) {}
  dds_entity_t participant_;
  const dds_topic_descriptor_t* descriptor_;
  std::string name_;
  Qos qos_;
  mutable Entity entity_;
};

// A publisher or subscriber: where the partition is set.
class Publisher : public Entity {
 public:
  Publisher(const Participant& participant, const Qos& qos)
      : Entity(check(dds_create_publisher(participant.get(), qos.get(), nullptr), "dds_create_publisher")) {}
};
class Subscriber : public Entity {
 public:
  Subscriber(const Participant& participant, const Qos& qos)
      : Entity(check(dds_create_subscriber(participant.get(), qos.get(), nullptr), "dds_create_subscriber")) {}
};

template <class T>
class Writer : public Entity {
 public:
  Writer() = default;
  Writer(const Publisher& publisher, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_writer(publisher.get(), topic.get(), qos.get(), nullptr), "dds_create_writer")) {}
  void write(const T& sample) const {
    check(dds_write(get(), &sample), "dds_write");
    count_written();
  }
  // How many readers this writer has discovered and matched.
  int matched() const {
    dds_publication_matched_status_t status;
    check(dds_get_publication_matched_status(get(), &status), "dds_get_publication_matched_status");
    return static_cast<int>(status.current_count);
  }
  bool reaches(const ParticipantKey& participant) const { return dds::reaches(get(), participant); }
};

template <class T>
class Reader : public Entity {
 public:
  Reader() = default;
  Reader(const Subscriber& subscriber, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_reader(subscriber.get(), topic.get(), qos.get(), nullptr), "dds_create_reader")) {}

  // Takes every available sample and hands each valid one to visit(const T&),
  // or to visit(const T&, const dds_sample_info_t&), while it is on loan from
  // Cyclone. Returns how many were visited.
  template <class Visit>
  int take_each(Visit&& visit) const {
    constexpr int kBatch = 64;
    int visited = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = check(dds_take(get(), samples, infos, kBatch, kBatch), "dds_take");
      if (n == 0) return visited;
      for (dds_return_t i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          if constexpr (std::is_invocable_v<Visit, const T&, const dds_sample_info_t&>)
            visit(*static_cast<const T*>(samples[i]), infos[i]);
          else
            visit(*static_cast<const T*>(samples[i]));
          ++visited;
        }
      check(dds_return_loan(get(), samples, n), "dds_return_loan");
      if (n < kBatch) return visited;
    }
  }
  // The participant that wrote a sample, from its info; empty when that
  // writer is no longer matched.
  std::optional<ParticipantKey> sender(const dds_sample_info_t& info) const {
    return participant_of(get(), info.publication_handle);
  }
  int matched() const {
    dds_subscription_matched_status_t status;
    check(dds_get_subscription_matched_status(get(), &status), "dds_get_subscription_matched_status");
    return static_cast<int>(status.current_count);
  }
  bool hears(const ParticipantKey& participant) const { return dds::hears(get(), participant); }
  // Writers of this topic whose liveliness has been lost so far.
  int not_alive_writers() const {
    dds_liveliness_changed_status_t status;
    check(dds_get_liveliness_changed_status(get(), &status), "dds_get_liveliness_changed_status");
    return static_cast<int>(status.not_alive_count);
  }
};

// Waits on data arriving at any attached reader.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  template <class T>
  void attach(const Reader<T>& reader) {
    conditions_.emplace_back(check(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "dds_create_readcondition"));
    check(dds_waitset_attach(waitset_.get(), conditions_.back().get(), 0), "dds_waitset_attach");
  }
  // Returns false on timeout.
  bool wait(std::chrono::milliseconds timeout) const;
  // How often wait returned: a wait that returns at once, again and again,
  // is a spin (a sample no one takes keeps its condition triggered).
  long long wakeups() const { return wakeups_; }

 private:
  Entity waitset_;
  std::vector<Entity> conditions_;
  mutable long long wakeups_ = 0;
};

// Points a C sequence at a vector's storage for writing; nothing is copied.
template <class Sequence, class Element>
void borrow(Sequence& sequence, std::vector<Element>& values) {
  sequence._buffer = values.data();
  sequence._length = static_cast<uint32_t>(values.size());
  sequence._maximum = static_cast<uint32_t>(values.size());
  sequence._release = false;
}

// A Cyclone configuration that keeps all traffic on the loopback interface
// with unicast discovery (no multicast on lo), for up to `participants`
// participants on the machine.
std::string loopback_config(int participants);
// Every swarm process's configuration unless the caller brought one in
// CYCLONEDDS_URI: loopback_config(participants), or with SWARM_DDS_INTERFACE
// and SWARM_DDS_PEERS set (use_network) interface_config on that interface and
// peers, set in the environment (so children inherit it). Because every
// process derives the same one, an agent or viewer started by hand from any
// shell (of any host, given the same two variables) meets a `swarm run` on its
// domain. Returns the configuration in force.
constexpr int kLocalParticipants = 64;
std::string ensure_local_config(int participants = kLocalParticipants);
// Same, on the named network interface, with the given peers for discovery.
std::string interface_config(const std::string& interface, const std::vector<std::string>& peers, int participants);

// A run over several hosts (docs/dds.md, "Several hosts"): the interface every
// process uses and the address of every host, for unicast discovery
// (multicast stays off).
struct Network {
  std::string interface;
  std::vector<std::string> peers;
};
// --interface and --peers (A,B,...), checked: throws std::invalid_argument
// naming what is wrong and what is allowed.
Network parse_network(const std::string& interface, const std::string& peers);
// This process, and the children it starts, use `network`: SWARM_DDS_INTERFACE
// and SWARM_DDS_PEERS are set and CYCLONEDDS_URI is made for it, for up to
// `participants` participants on each host.
void use_network(const Network& network, int participants = kLocalParticipants);

// Datagram loss on the wire (docs/dds.md, "Loss on the wire"): Cyclone drops
// this many per mille of every datagram its participants send (discovery,
// data, heartbeats and acknowledgements alike: Internal/Test/XmitLossiness).
// It neither delays nor reorders. `text` is checked (an integer in
// [0, 1000]; throws std::invalid_argument naming what is allowed); this
// process and its children then run with it: SWARM_DDS_WIRE_LOSS is set, and
// the configuration in CYCLONEDDS_URI gets the loss, now or when
// ensure_local_config or use_network makes it. A configuration the caller
// brought gets it appended as another fragment (Cyclone merges them).
void use_wire_loss(const std::string& text);
// The loss in force, per mille (SWARM_DDS_WIRE_LOSS; 0 when unset).
int wire_loss_permille();

// How a reliable writer's lost datagram is found and sent again (docs/dds.md,
// "Loss on the wire"). kLazy is Cyclone's default timing, made for
// throughput: a writer asks its readers for acknowledgements 100 ms after it
// wrote, so a lost datagram costs ~100 ms, and a lockstep chain of hops stalls
// that long. kFast asks after 1 ms (and a reader answers a heartbeat's news of
// a loss at once): a lost datagram costs ~1 ms, for an acknowledgement per
// sample and reader. SWARM_DDS_RECOVERY=fast|lazy chooses; unset, it is kFast
// where datagrams can be lost (a wire loss, or a named network interface) and
// kLazy on the loopback, which loses none.
enum class Recovery { kLazy, kFast };
Recovery recovery();

}  // namespace swarm::dds
