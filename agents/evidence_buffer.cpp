#include "agents/evidence_buffer.hpp"

#include <algorithm>

namespace swarm::agents {

void EvidenceBuffer::configure(std::size_t limit, std::size_t expected_peak, bool drop_newest) {
  limit_ = limit;
  drop_newest_ = drop_newest;
  const std::size_t capacity = limit == 0 ? expected_peak : std::min(limit, expected_peak);
  ring_.assign(std::max<std::size_t>(capacity, 1), evidence::EvidenceRecord{});
  clear();
}

std::optional<evidence::EvidenceRecord> EvidenceBuffer::push(const evidence::EvidenceRecord& record) {
  std::optional<evidence::EvidenceRecord> dropped;
  if (limit_ != 0 && count_ == limit_) {
    if (drop_newest_) return record;
    dropped = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
  } else if (count_ == ring_.size()) {
    grow();
  }
  ring_[(head_ + count_) % ring_.size()] = record;
  ++count_;
  return dropped;
}

std::optional<evidence::EvidenceRecord> EvidenceBuffer::push_front(const evidence::EvidenceRecord& record) {
  std::optional<evidence::EvidenceRecord> dropped;
  if (limit_ != 0 && count_ == limit_) {
    if (!drop_newest_) return record;  // it is the oldest
    dropped = (*this)[count_ - 1];     // the newest makes room
    --count_;
  } else if (count_ == ring_.size()) {
    grow();
  }
  head_ = (head_ + ring_.size() - 1) % ring_.size();
  ring_[head_] = record;
  ++count_;
  return dropped;
}

void EvidenceBuffer::grow() {
  std::vector<evidence::EvidenceRecord> larger;
  std::size_t capacity = ring_.size() * 2;
  if (limit_ != 0) capacity = std::min(capacity, limit_);
  larger.reserve(capacity);
  for_each([&](const evidence::EvidenceRecord& r) { larger.push_back(r); });
  larger.resize(capacity);
  ring_.swap(larger);
  head_ = 0;
}

}  // namespace swarm::agents
