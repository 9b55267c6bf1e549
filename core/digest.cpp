#include "core/digest.hpp"

#include <cstdio>

namespace swarm::core {

std::string to_hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

}  // namespace swarm::core
