#pragma once
// The seqs a UAV gave up on board (a full buffer, comms.buffer_limit) that
// no acknowledgement has covered yet, kept as disjoint [first, last] ranges
// in ascending order. Every uplink carries them (msg::Uplink::given_up) until
// an acknowledgement passes them: the ground station steps over exactly these
// and waits for any other seq missing, so it never acknowledges a record it
// did not fuse (docs/dds.md, "Exactly once").
#include <algorithm>
#include <cstdint>
#include <vector>

namespace swarm::agents {

class GivenUp {
 public:
  // Records `seq` (≥ 1) as given up; merges it with the ranges beside it.
  void add(std::uint64_t seq) {
    auto at = std::lower_bound(pairs_.begin(), pairs_.end(), seq);  // first bound ≥ seq
    auto index = static_cast<std::size_t>(at - pairs_.begin());
    if (index % 2 == 1 || (at != pairs_.end() && *at == seq)) return;  // inside a range, or its first
    const bool joins_before = index > 0 && pairs_[index - 1] + 1 == seq;
    const bool joins_after = index < pairs_.size() && pairs_[index] == seq + 1;
    if (joins_before && joins_after) {
      pairs_.erase(pairs_.begin() + static_cast<std::ptrdiff_t>(index) - 1,
                   pairs_.begin() + static_cast<std::ptrdiff_t>(index) + 1);
    } else if (joins_before) {
      pairs_[index - 1] = seq;
    } else if (joins_after) {
      pairs_[index] = seq;
    } else {
      pairs_.insert(pairs_.begin() + static_cast<std::ptrdiff_t>(index), {seq, seq});
    }
  }
  // An acknowledgement up to `acked`: the ranges it covers need not be said again.
  void forget_through(std::uint64_t acked) {
    std::size_t kept = 0;
    while (kept < pairs_.size() && pairs_[kept + 1] <= acked) kept += 2;
    pairs_.erase(pairs_.begin(), pairs_.begin() + static_cast<std::ptrdiff_t>(kept));
    if (!pairs_.empty() && pairs_[0] <= acked) pairs_[0] = acked + 1;
  }
  void clear() { pairs_.clear(); }
  // [first, last] pairs, flattened, ascending.
  const std::vector<std::uint64_t>& pairs() const { return pairs_; }

 private:
  std::vector<std::uint64_t> pairs_;
};

}  // namespace swarm::agents
