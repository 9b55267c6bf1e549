#pragma once
// The on-board buffer of evidence recorded without a link (docs/model.md §4): a ring
// that keeps records in the order they were recorded and, when a limit is set
// and reached, drops the oldest (or, by comms.buffer_drop, refuses the newest).
#include <cstddef>
#include <optional>
#include <vector>

#include "evidence/evidence.hpp"

namespace swarm::agents {

class EvidenceBuffer {
 public:
  // limit 0 means unlimited. expected_peak sizes the storage up front so that a
  // run never allocates; an unlimited buffer still grows past it if it must.
  // With `drop_newest` a full buffer refuses a new record instead of giving
  // up its oldest.
  void configure(std::size_t limit, std::size_t expected_peak, bool drop_newest = false);

  // Appends a record; returns the record dropped for it, if one was (the
  // oldest, or this one when the buffer drops the newest).
  std::optional<evidence::EvidenceRecord> push(const evidence::EvidenceRecord& record);
  // Puts a record older than every one held back in front (one sent and not
  // acknowledged in time, to be sent again); returns the record dropped for
  // it, if one was (this one, the oldest, or the newest held when the buffer
  // drops the newest).
  std::optional<evidence::EvidenceRecord> push_front(const evidence::EvidenceRecord& record);

  template <class Visit>
  void for_each(Visit&& visit) const {
    for (std::size_t i = 0; i < count_; ++i) visit(ring_[(head_ + i) % ring_.size()]);
  }
  const evidence::EvidenceRecord& operator[](std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  void clear() noexcept { head_ = count_ = 0; }
  // Forgets the `n` oldest records (those acknowledged), at most all of them.
  void drop_oldest(std::size_t n) noexcept {
    n = n < count_ ? n : count_;
    head_ = ring_.empty() ? 0 : (head_ + n) % ring_.size();
    count_ -= n;
  }
  std::size_t size() const noexcept { return count_; }
  bool empty() const noexcept { return count_ == 0; }
  std::size_t limit() const noexcept { return limit_; }

 private:
  void grow();

  std::vector<evidence::EvidenceRecord> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t limit_ = 0;
  bool drop_newest_ = false;
};

}  // namespace swarm::agents
