// Least privilege on a secured domain: a participant holding agent 1's
// identity (swarm pki init DIR) may read its own UAV's partition and write
// its uplink, but cannot read UAV 2's partition, write a tick close or write
// claims: Cyclone's access control refuses each at creation.
//
//   swarm_security_probe_test <pki-dir> <domain>
#include <cstdio>
#include <functional>
#include <string>

#include "idl/process.hpp"
#include "idl/security.hpp"

namespace {

int failures = 0;

void expect(bool allowed, const std::string& what, const std::function<void()>& create) {
  std::string outcome = "allowed";
  try {
    create();
  } catch (const swarm::dds::Error& e) {
    if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) outcome = std::string("failed otherwise: ") + e.what();
    else outcome = "refused";
  }
  const bool ok = outcome == (allowed ? "allowed" : "refused");
  if (!ok) ++failures;
  std::printf("%s agent-1 %s: %s (expected %s)\n", ok ? "ok  " : "FAIL", what.c_str(), outcome.c_str(),
              allowed ? "allowed" : "refused");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: swarm_security_probe_test <pki-dir> <domain>\n");
    return 2;
  }
  using namespace swarm::dds;
  setenv("CYCLONEDDS_URI", loopback_config(16).c_str(), 1);
  use_identity(argv[1], "agent-1");
  Node node(std::stoi(argv[2]));
  const Topics& t = node.topics();
  expect(true, "reads its sensor frames on uav/1", [&] { node.reader(t.sensor, uav_partition(1), step_qos()); });
  expect(true, "writes its uplink on air", [&] { node.writer(t.uplink, kAirPartition, step_qos()); });
  expect(false, "reads sensor frames on uav/2", [&] { node.reader(t.sensor, uav_partition(2), step_qos()); });
  expect(false, "reads downlinks on uav/2", [&] { node.reader(t.downlink, uav_partition(2), step_qos()); });
  expect(true, "reads the map's change on map", [&] { node.reader(t.map_delta, kMapPartition, step_qos()); });
  expect(true, "reads map snapshots on map", [&] { node.reader(t.snapshot, kMapPartition, step_qos()); });
  expect(false, "reads map snapshots on ground", [&] { node.reader(t.snapshot, kGroundPartition, step_qos()); });
  expect(false, "writes the map's change on map", [&] { node.writer(t.map_delta, kMapPartition, step_qos()); });
  expect(false, "writes map snapshots on map", [&] { node.writer(t.snapshot, kMapPartition, step_qos()); });
  expect(false, "writes sensor frames on uav/1", [&] { node.writer(t.sensor, uav_partition(1), step_qos()); });
  expect(false, "writes a tick close", [&] { node.writer(t.tick_close, kGroundPartition, step_qos()); });
  expect(false, "writes claims", [&] { node.writer(t.claims, kGroundPartition, step_qos()); });
  expect(false, "writes an uplink on ground", [&] { node.writer(t.uplink, kGroundPartition, step_qos()); });
  expect(false, "writes episode starts", [&] { node.writer(t.episode_start, "", durable_qos()); });
  return failures == 0 ? 0 : 1;
}
