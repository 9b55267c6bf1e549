#pragma once
// Records on their way to the ground station (docs/model.md §4, latency): each
// with the step it arrives at. A link delivers in order, so arrivals never
// decrease from front to back and the due records are always a prefix. A ring
// sized once, to a power of two so that wrapping is a mask (a division per
// record was a tenth of a delayed step), and allocating nothing unless a
// blockage's worth of records is in flight at once.
#include <cstddef>
#include <vector>

#include "evidence/evidence.hpp"

namespace swarm::sim {

class DelayLine {
 public:
  void configure(std::size_t expected_peak) {
    std::size_t capacity = 1;
    while (capacity < expected_peak) capacity *= 2;
    ring_.assign(capacity, Entry{});
    clear();
  }
  void clear() noexcept { head_ = count_ = 0; }

  // `arrival` is at least that of every record already in the line.
  void push(int arrival, const evidence::EvidenceRecord& record) {
    if (count_ == ring_.size()) grow();
    Entry& entry = ring_[(head_ + count_) & (ring_.size() - 1)];
    entry.arrival = arrival;
    entry.record = record;
    ++count_;
  }

  // Hands every record due by step t to deliver(record), in the order sent.
  template <class Deliver>
  void deliver_due(int t, Deliver&& deliver) {
    while (count_ > 0 && ring_[head_].arrival <= t) {
      deliver(ring_[head_].record);
      head_ = (head_ + 1) & (ring_.size() - 1);
      --count_;
    }
  }

  std::size_t size() const noexcept { return count_; }

 private:
  struct Entry {
    int arrival = 0;
    evidence::EvidenceRecord record;
  };

  void grow() {
    std::vector<Entry> larger;
    larger.reserve(ring_.size() * 2);
    for (std::size_t i = 0; i < count_; ++i) larger.push_back(ring_[(head_ + i) & (ring_.size() - 1)]);
    larger.resize(ring_.size() * 2);
    ring_.swap(larger);
    head_ = 0;
  }

  std::vector<Entry> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace swarm::sim
