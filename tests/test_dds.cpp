// The RAII layer over Cyclone's C API.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <thread>

#include "idl/process.hpp"

using namespace swarm::dds;

namespace {
void loopback_only() { setenv("CYCLONEDDS_URI", loopback_config(8).c_str(), 1); }
}  // namespace

TEST_CASE("Negative returns become errors naming the call", "[dds]") {
  REQUIRE(check(5, "dds_anything") == 5);
  REQUIRE_THROWS_WITH(check(DDS_RETCODE_BAD_PARAMETER, "dds_create_thing"),
                      Catch::Contains("dds_create_thing failed: Bad Parameter"));
  try {
    check(DDS_RETCODE_TIMEOUT, "dds_wait");
    FAIL("no error");
  } catch (const Error& e) {
    REQUIRE(e.code() == DDS_RETCODE_TIMEOUT);
  }
}

TEST_CASE("Creating an entity on a bad handle throws; handles move and close once", "[dds]") {
  loopback_only();
  Participant participant(71);
  const dds_entity_t handle = participant.get();
  REQUIRE(handle > 0);
  Participant moved = std::move(participant);
  REQUIRE(participant.get() == 0);
  REQUIRE(moved.get() == handle);
  moved.reset();
  moved.reset();  // closing twice is safe
  REQUIRE(moved.get() == 0);
  REQUIRE_THROWS_WITH(Publisher(moved, Qos()), Catch::Contains("dds_create_publisher failed"));
}

TEST_CASE("A sample written on a partition is taken on it, and only on it", "[dds]") {
  loopback_only();
  Node node(72);
  auto writer = node.writer(node.topics().step_report, "uav/3", step_qos());
  auto same = node.reader(node.topics().step_report, "uav/3", step_qos());
  auto other = node.reader(node.topics().step_report, "uav/4", step_qos());
  WaitSet waitset(node.participant());
  waitset.attach(same);
  wait_for(waitset, [] {}, [&] { return writer.matched() == 1; }, std::chrono::seconds(10), "the match");
  writer.write(swarm_StepReport{2, 17, -1.5, 1, 0, false, false});
  int taken = 0;
  wait_for(
      waitset,
      [&] {
        taken += same.take_each([](const swarm_StepReport& r) {
          CHECK(r.episode == 2);
          CHECK(r.t == 17);
          CHECK(r.reward == -1.5);
        });
      },
      [&] { return taken == 1; }, std::chrono::seconds(10), "the sample");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(other.take_each([](const swarm_StepReport&) {}) == 0);
}

TEST_CASE("A writer tells which participants it reaches; a sample names its sender", "[dds]") {
  loopback_only();
  Node sender(77), receiver(77), bystander(77);
  auto writer = sender.writer(sender.topics().step_report, "uav/1", step_qos());
  auto reader = receiver.reader(receiver.topics().step_report, "uav/1", step_qos());
  REQUIRE(sender.participant().key() != receiver.participant().key());
  WaitSet waitset(receiver.participant());
  waitset.attach(reader);
  wait_for(waitset, [] {}, [&] { return writer.reaches(receiver.participant().key()); }, std::chrono::seconds(10),
           "the writer to reach the receiver");
  REQUIRE_FALSE(writer.reaches(bystander.participant().key()));  // it has no reader
  REQUIRE_FALSE(writer.reaches(sender.participant().key()));
  writer.write(swarm_StepReport{0, 1, 0.0, 0, 0, false, false});
  std::optional<ParticipantKey> from;
  wait_for(
      waitset,
      [&] { reader.take_each([&](const swarm_StepReport&, const dds_sample_info_t& info) { from = reader.sender(info); }); },
      [&] { return from.has_value(); }, std::chrono::seconds(10), "the sample");
  REQUIRE(*from == sender.participant().key());
}

TEST_CASE("Waiting past a deadline names what was awaited", "[dds]") {
  loopback_only();
  Participant participant(73);
  WaitSet waitset(participant);
  REQUIRE_THROWS_WITH(wait_for(waitset, [] {}, [] { return false; }, std::chrono::milliseconds(50), "Godot"),
                      Catch::Contains("timed out after 50 ms waiting for Godot"));
}
