#pragma once
// Grid geometry: cells, flat indices, Manhattan balls.
#include <algorithm>
#include <cstdlib>
#include <vector>

namespace swarm::core {

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(Cell a, Cell b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(Cell a, Cell b) { return !(a == b); }
};

inline int manhattan(Cell a, Cell b) { return std::abs(a.x - b.x) + std::abs(a.y - b.y); }

// The five actions of docs/model.md §1, in their numeric order.
enum Action : int { kStay = 0, kNorth = 1, kSouth = 2, kWest = 3, kEast = 4 };
constexpr int kActionCount = 5;
constexpr int kActionDx[kActionCount] = {0, 0, 0, -1, 1};
constexpr int kActionDy[kActionCount] = {0, -1, 1, 0, 0};

class Grid {
 public:
  explicit Grid(int size = 0) : size_(size) {}
  int size() const { return size_; }
  int cells() const { return size_ * size_; }
  bool contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < size_ && c.y < size_; }
  int flat(Cell c) const { return c.y * size_ + c.x; }
  Cell cell(int flat_index) const { return {flat_index % size_, flat_index / size_}; }
  // A move off the grid leaves the UAV where it is (docs/model.md §1).
  Cell moved(Cell c, int action) const {
    const Cell next{c.x + kActionDx[action], c.y + kActionDy[action]};
    return contains(next) ? next : c;
  }

 private:
  int size_;
};

// Calls visit(cell, distance) for every cell of the Manhattan ball of `radius`
// around `centre`, clipped to the grid, in ascending flat index (row by row,
// so there is no per-cell bounds test).
template <class Visit>
void for_each_in_ball(const Grid& grid, Cell centre, int radius, Visit&& visit) {
  const int size = grid.size();
  const int y_first = std::max(0, centre.y - radius), y_last = std::min(size - 1, centre.y + radius);
  for (int y = y_first; y <= y_last; ++y) {
    const int dy = std::abs(y - centre.y), reach = radius - dy;
    const int x_first = std::max(0, centre.x - reach), x_last = std::min(size - 1, centre.x + reach);
    for (int x = x_first; x <= x_last; ++x) visit(y * size + x, dy + std::abs(x - centre.x));
  }
}

// Offsets of a Manhattan ball, ordered so that adding them to any centre visits
// the covered cells in ascending flat index (rows top to bottom, then x).
struct BallOffset {
  int dx;
  int dy;
  int distance;
};

inline std::vector<BallOffset> manhattan_ball(int radius) {
  std::vector<BallOffset> offsets;
  for (int dy = -radius; dy <= radius; ++dy) {
    const int reach = radius - std::abs(dy);
    for (int dx = -reach; dx <= reach; ++dx) offsets.push_back({dx, dy, std::abs(dx) + std::abs(dy)});
  }
  return offsets;
}

}  // namespace swarm::core
