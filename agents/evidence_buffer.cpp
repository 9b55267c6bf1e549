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

bool EvidenceBuffer::push(const evidence::EvidenceRecord& record) {
  bool dropped = false;
  if (limit_ != 0 && count_ == limit_) {
    if (drop_newest_) return true;
    head_ = (head_ + 1) % ring_.size();
    --count_;
    dropped = true;
  } else if (count_ == ring_.size()) {
    grow();
  }
  ring_[(head_ + count_) % ring_.size()] = record;
  ++count_;
  return dropped;
}

bool EvidenceBuffer::push_front(const evidence::EvidenceRecord& record) {
  bool dropped = false;
  if (limit_ != 0 && count_ == limit_) {
    if (!drop_newest_) return true;  // it is the oldest
    --count_;                        // the newest makes room
    dropped = true;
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
