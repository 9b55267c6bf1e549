#pragma once
// What a network of the learners reads for one UAV (docs/learning.md): the
// compact input (default encoder) or the observation planes (the `window` and
// `paper` encoders). Free of libtorch, so that the environments and policies
// write inputs without its headers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "agents/compact_input.hpp"
#include "agents/observation.hpp"

namespace swarm::policies::learn {

enum class EncoderKind {
  kCompact,  // default: an MLP over the compact input built in C++
  kWindow,   // a CNN over a full-resolution window and a pooled map, cut from the planes
  kPaper,    // the paper's CNN over the whole L×L observation
};
EncoderKind parse_encoder(const std::string& name);  // "compact" | "window" | "paper"; throws std::invalid_argument
std::string encoder_name(EncoderKind kind);
extern const char* const kEncoderNames;  // "compact, window, paper"

struct InputSpec {
  EncoderKind kind = EncoderKind::kCompact;
  agents::ObservationLayout planes;
  agents::CompactLayout compact;  // kCompact only

  bool is_compact() const { return kind == EncoderKind::kCompact; }
  // Floats per UAV and the shape of one UAV's input: {D} or {C, L, L}.
  std::size_t floats() const { return is_compact() ? compact.floats() : planes.floats(); }
  std::vector<std::int64_t> shape() const;
  // Writes floats() values for one observation.
  void write(const agents::ObservationView& view, float* out) const;
};

// The input spec of an encoder on a scenario's observations.
InputSpec make_input_spec(EncoderKind kind, const agents::ObservationLayout& planes, int window_radius, int pooled,
                          bool time_left = true);

}  // namespace swarm::policies::learn
