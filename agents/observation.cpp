#include "agents/observation.hpp"

#include <algorithm>

namespace swarm::agents {

ObservationLayout ObservationLayout::make(const core::Scenario& scenario) {
  const bool bayes = scenario.observes_probability();
  ObservationLayout layout = make(scenario.grid_size, scenario.features, bayes ? 1 : 3);
  if (bayes) layout.prior = scenario.target_prior();
  return layout;
}

ObservationLayout ObservationLayout::make(int size, const core::Features& features, int belief_channels) {
  ObservationLayout layout;
  layout.size = size;
  layout.belief_channels = belief_channels;
  int next = 0;
  if (features.belief_obs) layout.belief = next, next += belief_channels;
  layout.blockage = next++;
  layout.position = next++;
  if (features.freshness_obs) layout.freshness = next++;
  layout.channels = next;
  return layout;
}

void ObservationView::copy_to(float* out) const {
  const std::size_t plane = layout->plane();
  for (int c = 0; c < layout->channels; ++c) std::copy(channel(c), channel(c) + plane, out + plane * static_cast<std::size_t>(c));
}

const float* ObservationView::contiguous(std::vector<float>& scratch) const {
  if (!belief) return data;
  scratch.resize(layout->floats());
  copy_to(scratch.data());
  return scratch.data();
}

int ObservationView::own_cell() const {
  if (cell >= 0) return cell;
  const float* plane = channel(layout->position);
  const auto count = static_cast<std::ptrdiff_t>(layout->plane());
  return static_cast<int>(std::find(plane, plane + count, 1.0f) - plane);
}

void Observation::configure(const ObservationLayout& layout) {
  layout_ = layout;
  data_.assign(layout.floats(), 0.0f);
  position_ = -1;
  freshness_ = -1.0f;
}

void Observation::set_blockage(const std::vector<std::uint8_t>& blocked) {
  float* plane = data_.data() + layout_.plane() * layout_.blockage;
  for (std::size_t i = 0; i < layout_.plane(); ++i) plane[i] = blocked[i] ? 1.0f : 0.0f;
}

void Observation::set_position(int cell) {
  float* plane = data_.data() + layout_.plane() * layout_.position;
  if (position_ >= 0) plane[position_] = 0.0f;
  plane[cell] = 1.0f;
  position_ = cell;
}

void Observation::set_freshness(float value) {
  if (layout_.freshness < 0 || value == freshness_) return;
  float* plane = data_.data() + layout_.plane() * layout_.freshness;
  std::fill(plane, plane + layout_.plane(), value);
  freshness_ = value;
}

}  // namespace swarm::agents
