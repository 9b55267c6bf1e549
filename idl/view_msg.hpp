#pragma once
// View frames on and off the wire (topic swarm_view, docs/view.md).
#include <string>

#include "idl/dds.hpp"
#include "swarm.h"
#include "view/frame.hpp"

namespace swarm::dds {

// Writes `frame`; its vectors are lent to the message, not copied.
void write_view(const Writer<swarm_ViewFrame>& writer, view::Frame& frame);
view::Frame from_message(const swarm_ViewFrame& message);

}  // namespace swarm::dds
