#pragma once
// The one JSON string escaper: summaries, reports and view frames use it.
#include <string>

namespace swarm::core {

// `text` as a JSON string literal, quotes included.
std::string json_string(const std::string& text);

}  // namespace swarm::core
