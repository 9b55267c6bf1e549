#include "policies/lawnmower_policy.hpp"

#include <algorithm>
#include <cmath>

#include "core/grid.hpp"
#include "policies/baseline_moves.hpp"

namespace swarm::policies {

LawnmowerPolicy::LawnmowerPolicy(int sensor_radius) : radius_(sensor_radius) {}

std::vector<int> LawnmowerPolicy::lanes(int size) const {
  if (size < 3) return {};
  const int spacing = 2 * radius_ + 1;
  int count = std::max(2, (size + spacing - 1) / spacing);
  count += count % 2;  // even: the last lane runs west, toward the return column
  // The first lane r rows from the top, the last r from the bottom (or the
  // edges on a grid too small for that), the others evenly between.
  const int first = std::min(radius_, (size - 1) / 2), last = size - 1 - first;
  std::vector<int> rows;
  for (int j = 0; j < count; ++j)
    rows.push_back(first + static_cast<int>(std::lround(double(j) * (last - first) / (count - 1))));
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  if (rows.size() % 2 == 1) rows.pop_back();  // a grid with fewer distinct rows than lanes
  return rows;
}

int LawnmowerPolicy::act(const agents::ObservationView& observation) {
  const Whereabouts at = whereabouts(observation, "lawnmower");
  const int size = observation.layout->size;
  if (size != size_) lanes_ = lanes(size), size_ = size;
  if (lanes_.size() < 2) return core::kStay;
  const int x = at.here.x, y = at.here.y;
  const int last = static_cast<int>(lanes_.size()) - 1;
  // Lane j's direction and the column where it ends.
  auto east = [](int j) { return j % 2 == 0; };
  auto end_of = [&](int j) { return east(j) ? size - 1 : 1; };
  if (x == 0) {  // the return column
    if (y > lanes_[0]) return core::kNorth;
    return y < lanes_[0] ? core::kSouth : core::kEast;
  }
  if (y < lanes_[0]) return core::kSouth;
  if (y > lanes_[last]) return core::kNorth;
  const int j = static_cast<int>(std::upper_bound(lanes_.begin(), lanes_.end(), y) - lanes_.begin()) - 1;
  if (y == lanes_[j]) {
    if (x != end_of(j)) return east(j) ? core::kEast : core::kWest;
    return j < last ? core::kSouth : core::kWest;
  }
  if (x == end_of(j)) return core::kSouth;  // between lane j and the next, on the way down
  return y - lanes_[j] < lanes_[j + 1] - y ? core::kNorth : core::kSouth;
}

}  // namespace swarm::policies
