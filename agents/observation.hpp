#pragma once
// The observation of one UAV (docs/model.md §6): L×L float planes, channel-major.
// Order: m_T, m_N, m_U (feature belief_obs; p alone when the UAVs observe a
// Bayesian map: belief.model or belief.observed bayes),
// blockage B, own-cell one-hot, freshness min(Δ/Δmax, 1) (feature
// freshness_obs).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/scenario.hpp"

namespace swarm::agents {

struct ObservationLayout {
  int size = 0;       // L
  int channels = 0;   // C
  int belief = -1;    // first of the belief planes, or −1 when absent
  int belief_channels = 3;  // m_T, m_N, m_U; 1 (p) for a Bayesian map
  double prior = 0.0;       // a Bayesian map's p before any reading
  int blockage = -1;
  int position = -1;
  int freshness = -1;  // −1 when absent

  // The scenario's layout: its features and belief model.
  static ObservationLayout make(const core::Scenario& scenario);
  // A Dempster–Shafer layout (belief_channels 1 for a Bayesian map's p).
  static ObservationLayout make(int size, const core::Features& features, int belief_channels = 3);
  std::size_t plane() const { return static_cast<std::size_t>(size) * size; }
  std::size_t floats() const { return plane() * channels; }
};

// A read-only view handed to policies.
struct ObservationView {
  const float* data = nullptr;
  const ObservationLayout* layout = nullptr;
  // (T_max − t) / T_max: what is left of the episode. Not one of docs/model.md
  // §6's planes; the compact network input carries it (docs/learning.md).
  float time_left = 1.0f;
  // The UAV's own cell when the view's maker knows it (an Observation does), else −1.
  int cell = -1;
  // The belief channels where they lie, when they are not in `data` (an
  // agent process's UAVs that hold one map read its planes, not a copy
  // each); null when `data` holds every channel.
  const float* belief = nullptr;
  const float* channel(int c) const {
    if (belief && c >= layout->belief && c < layout->belief + layout->belief_channels)
      return belief + layout->plane() * static_cast<std::size_t>(c - layout->belief);
    return data + layout->plane() * static_cast<std::size_t>(c);
  }
  // Every channel in order into `out` (layout->floats() floats).
  void copy_to(float* out) const;
  // The channels in one block: `data` when it holds them all, else `scratch`, filled.
  const float* contiguous(std::vector<float>& scratch) const;
  // The UAV's own cell: `cell`, or read off the one-hot plane.
  int own_cell() const;
};

// One UAV's observation buffer, updated in place: the static and slowly
// changing planes are rewritten only when they change.
class Observation {
 public:
  void configure(const ObservationLayout& layout);
  void set_blockage(const std::vector<std::uint8_t>& blocked);
  void set_position(int cell);
  void set_freshness(float value);
  void set_time_left(float value) { time_left_ = value; }
  // Where the belief planes are written; the view reads them there again.
  float* belief_planes() {
    shared_belief_ = nullptr;
    return data_.data() + layout_.plane() * layout_.belief;
  }
  // The view reads the belief planes at `planes` instead, without a copy: they
  // must stay as they are while the view is read (Agent::observe).
  void share_belief(const float* planes) { shared_belief_ = planes; }
  ObservationView view() const { return {data_.data(), &layout_, time_left_, position_, shared_belief_}; }
  const std::vector<float>& data() const { return data_; }

 private:
  ObservationLayout layout_;
  std::vector<float> data_;
  int position_ = -1;
  float freshness_ = -1.0f;
  const float* shared_belief_ = nullptr;
  float time_left_ = 1.0f;
};

}  // namespace swarm::agents
