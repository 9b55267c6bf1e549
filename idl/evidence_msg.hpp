#pragma once
// Evidence records on and off the wire: one conversion, used by every process.
#include "evidence/evidence.hpp"
#include "swarm.h"

namespace swarm::dds {

inline swarm_EvidenceMsg to_message(const evidence::EvidenceRecord& r) {
  return {r.seq, r.cell, r.t_obs, {r.evidence.t, r.evidence.n, r.evidence.u}};
}

inline evidence::EvidenceRecord to_record(const swarm_EvidenceMsg& m) {
  return {m.cell, m.t_obs, {m.e.t, m.e.n, m.e.u}, m.seq};
}

}  // namespace swarm::dds
