#pragma once
// Between idl/security.cpp and the participant it secures (idl/dds.cpp).
#include <dds/dds.h>

namespace swarm::dds {

// Adds the security properties of the identity set by use_identity to a
// participant's QoS; nothing when none is set.
void apply_identity(dds_qos_t* qos);

}  // namespace swarm::dds
