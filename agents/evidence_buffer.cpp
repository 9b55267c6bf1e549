#include "agents/evidence_buffer.hpp"

#include <algorithm>

namespace swarm::agents {

void EvidenceBuffer::configure(std::size_t limit, std::size_t expected_peak) {
  limit_ = limit;
  const std::size_t capacity = limit == 0 ? expected_peak : std::min(limit, expected_peak);
  ring_.assign(std::max<std::size_t>(capacity, 1), evidence::EvidenceRecord{});
  clear();
}

bool EvidenceBuffer::push(const evidence::EvidenceRecord& record) {
  bool dropped = false;
  if (limit_ != 0 && count_ == limit_) {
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
