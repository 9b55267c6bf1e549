#include "policies/network_input.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarm::policies::learn {

const char* const kEncoderNames = "compact, window, paper";

EncoderKind parse_encoder(const std::string& name) {
  if (name == "compact") return EncoderKind::kCompact;
  if (name == "window") return EncoderKind::kWindow;
  if (name == "paper") return EncoderKind::kPaper;
  throw std::invalid_argument("unknown encoder '" + name + "'; allowed: " + kEncoderNames);
}

std::string encoder_name(EncoderKind kind) {
  switch (kind) {
    case EncoderKind::kCompact: return "compact";
    case EncoderKind::kWindow: return "window";
    case EncoderKind::kPaper: return "paper";
  }
  return "?";
}

std::vector<std::int64_t> InputSpec::shape() const {
  if (is_compact()) return {static_cast<std::int64_t>(compact.floats())};
  return {planes.channels, planes.size, planes.size};
}

void InputSpec::write(const agents::ObservationView& view, float* out) const {
  if (is_compact()) {
    agents::write_compact_input(view, compact, out);
    return;
  }
  if (!view.data) throw std::invalid_argument("the network input needs observations, but none are built");
  view.copy_to(out);
}

InputSpec make_input_spec(EncoderKind kind, const agents::ObservationLayout& planes, int window_radius, int pooled,
                          bool time_left) {
  InputSpec spec;
  spec.kind = kind;
  spec.planes = planes;
  if (spec.is_compact()) spec.compact = agents::CompactLayout::make(planes, window_radius, pooled, time_left);
  return spec;
}

}  // namespace swarm::policies::learn
